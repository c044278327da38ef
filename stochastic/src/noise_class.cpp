// Noise classes, the Lie-group helpers and System::drift_for.
#include <unsupported/Eigen/MatrixFunctions>

#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/noise_class.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::stochastic {

const char* to_string(NoiseClass c) {
  switch (c) {
    case NoiseClass::additive:
      return "additive";
    case NoiseClass::scalar:
      return "scalar";
    case NoiseClass::diagonal:
      return "diagonal";
    case NoiseClass::commutative:
      return "commutative";
    case NoiseClass::general:
      return "general";
  }
  return "?";
}

const char* to_string(Calculus c) { return c == Calculus::ito ? "ito" : "stratonovich"; }

NoiseClass parse_noise_class(const std::string& s, const std::string& what) {
  for (NoiseClass c : kAllNoiseClasses)
    if (s == to_string(c)) return c;
  throw InputError(what + ": unknown noise class '" + s +
                   "' (additive, scalar, diagonal, commutative, general)");
}

bool is_subclass(NoiseClass a, NoiseClass b) {
  if (a == b || b == NoiseClass::general) return true;
  if (b == NoiseClass::commutative) return a != NoiseClass::general;
  return false;
}

void System::drift_for(Calculus target, double t, const VecX& x, VecX& out) const {
  drift(t, x, out);
  if (target == calculus) return;
  if (NHDIFF_MUTANT("ito_as_stratonovich")) return;  // the conversion skipped
  if (!correction)
    throw InputError("system " + name + " has no Stratonovich correction; cannot convert to " +
                     to_string(target));
  VecX c;
  correction(t, x, c);
  if (NHDIFF_MUTANT("strat_correction_sign")) c = -c;
  if (NHDIFF_MUTANT("strat_correction_half")) c *= 2.0;  // ½ Σ (DX_i)X_i without its ½
  if (target == Calculus::ito)
    out += c;
  else
    out -= c;
}

MatX lie_exp(const MatX& A) {
  if (A.rows() == 3 && A.cols() == 3) {
    const double scale = A.cwiseAbs().maxCoeff();
    if ((A + A.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + scale))
      // so(3): Rodrigues of the one SO(3) implementation (geometry/lie/so3.hpp).
      return geometry::lie::SO3d::exp(geometry::lie::SO3d::vee(Eigen::Matrix3d(A))).matrix();
  }
  return A.exp();
}

double orthogonality_defect(const MatX& g) {
  return (g.transpose() * g - MatX::Identity(g.cols(), g.cols())).norm();
}

std::vector<MatX> so3_basis() {
  return {hat(1.0, 0.0, 0.0), hat(0.0, 1.0, 0.0), hat(0.0, 0.0, 1.0)};
}

}  // namespace nhdiff::stochastic
