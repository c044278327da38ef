// The Stratonovich SDE of constrained Brownian motion of a Chaplygin system
// (constrained_brownian.hpp) has the constrained generator of
// prop:Gamma-nh: its generator, computed by stochastic::generator (nested AD
// of the SDE's fields), equals constrained_generator_hessian and
// constrained_generator_paper (constrained_diffusion.hpp, independent code
// working from the annihilating forms A) at random points, for random test
// functions.  The same comparison with the drift dropped or its sign flipped
// must fail, so the test sees the drift correction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {

/// f(q) = Σ_r a_r sin(k_r·q + φ_r) + ½ qᵀ C q: random, generic in the scalar.
struct TestFunction {
  MatX k;  // r×n
  VecX a, phi;
  MatX C;  // n×n symmetric
  template <class V>
  auto operator()(const V& q) const {
    using S = typename std::decay_t<V>::Scalar;
    using std::sin;
    S out(0.0);
    for (int r = 0; r < k.rows(); ++r) {
      S arg(phi(r));
      for (int i = 0; i < q.size(); ++i) arg += k(r, i) * q(i);
      out += a(r) * sin(arg);
    }
    for (int i = 0; i < q.size(); ++i)
      for (int j = 0; j < q.size(); ++j) out += 0.5 * C(i, j) * q(i) * q(j);
    return out;
  }
  static TestFunction sample(std::mt19937_64& rng, int n) {
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    TestFunction f;
    f.k = MatX(3, n);
    f.a = VecX(3);
    f.phi = VecX(3);
    for (int r = 0; r < 3; ++r) {
      f.a(r) = U(rng);
      f.phi(r) = 3.0 * U(rng);
      for (int i = 0; i < n; ++i) f.k(r, i) = 1.5 * U(rng);
    }
    MatX c(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) c(i, j) = U(rng);
    f.C = 0.5 * (c + c.transpose());
    return f;
  }
};

/// Drift scaled by s (s = 1: the SDE under test; 0, −1: mutants).
template <class Sys>
struct ScaledDrift {
  Sys sys;
  double s;
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& q) const {
    return Vec<S>(s * constrained_brownian_drift(sys, q));
  }
};

template <class Sys>
double sde_generator(const Sys& sys, double scale, const TestFunction& f, const VecX& q) {
  auto sde = stochastic::make_sde(sys.dim_q(), sys.dim_base(), stochastic::NoiseClass::general,
                                  stochastic::Calculus::stratonovich, ScaledDrift<Sys>{sys, scale},
                                  ConstrainedBrownianNoise<Sys>{sys});
  return stochastic::generator(sde, f, 0.0, q);
}

/// Runs the comparison on `npts` random points, one fresh test function each.
/// `drift_vanishes`: the system's X_0 is identically zero (then dropping or
/// flipping it changes nothing, and we check X_0 = 0 instead of the mutants).
/// Observed (≤ 6e-16 at the points of this test): X_0 = 0 for the robot with
/// l = 0 and for the rolling disk, where the lifted frame fields satisfy
/// Π∇_{X_a}X_a = 0 (both have constant μ0 and b = 0, e:AM); X_0 ≠ 0
/// (|X_0|_∞ ≈ 0.36, resp. 0.02–0.2) for the robot with l ≠ 0 and the random
/// system.
template <class Sys>
void check_generator(const Sys& sys, std::uint64_t seed, double box, bool drift_vanishes) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-box, box);
  const int n = sys.dim_q();
  SystemMetric<Sys> g{sys};
  ConnectionForms<Sys> alpha{sys};
  const MatX R = MatX::Identity(n, n);
  int mutants_seen = 0;
  for (int s = 0; s < 6; ++s) {
    VecX q(n);
    for (int i = 0; i < n; ++i) q(i) = U(rng);
    TestFunction f = TestFunction::sample(rng, n);
    // The SDE's own noise fields: orthonormal in μ and tangent to D = ker A.
    MatX B = constrained_brownian_noise(sys, q);
    MatX gram = B.transpose() * sys.template metric<double>(q) * B;
    EXPECT_LE((gram - MatX::Identity(B.cols(), B.cols())).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((sys.template connection<double>(q) * B).cwiseAbs().maxCoeff(), 1e-12);

    const double L = sde_generator(sys, 1.0, f, q);
    const MatX u = orthonormal_frame_field(g, q, R);
    const double Ah = constrained_generator_hessian(g, alpha, f, q, u);
    const double Ap = constrained_generator_paper(g, alpha, f, q, R);
    // All three are O(1) sums of products of AD derivatives (no finite
    // differences): agreement to rounding, 1e-12 relative to scale 1 + |A|.
    const double tol = 1e-12 * (1.0 + std::abs(Ah));
    ASSERT_TRUE(std::isfinite(L) && std::isfinite(Ah) && std::isfinite(Ap));
    EXPECT_NEAR(L, Ah, tol) << "at point " << s;
    EXPECT_NEAR(Ap, Ah, tol) << "at point " << s;
    // Mutants: without the drift, or with it reversed, the generator is
    // off by (∓) df(X_0), which is non-zero at a generic point.
    const double x0n = constrained_brownian_drift(sys, q).cwiseAbs().maxCoeff();
    if (drift_vanishes) {
      EXPECT_LE(x0n, 1e-12);
      continue;
    }
    const double L0 = sde_generator(sys, 0.0, f, q);
    const double Lm = sde_generator(sys, -1.0, f, q);
    if (std::abs(L0 - Ah) > 1e-6 && std::abs(Lm - Ah) > 1e-6) ++mutants_seen;
  }
  // Every point should expose both mutants (df(X_0) = 0 only on a
  // measure-zero set); allow one accidental near-miss.
  if (!drift_vanishes) {
    EXPECT_GE(mutants_seen, 5);
  }
}

}  // namespace

TEST(ConstrainedBrownianSde, GeneratorRobotL0) {
  RobotParams p;
  p.l = 0.0;
  check_generator(RobotSystem{p}, 11, 3.0, true);
}

TEST(ConstrainedBrownianSde, GeneratorRobotL) {
  RobotParams p;
  p.l = 0.15;
  p.J0 = 0.4;
  check_generator(RobotSystem{p}, 12, 3.0, false);
}

TEST(ConstrainedBrownianSde, GeneratorRollingDisk) {
  check_generator(RollingDiskSystem{RollingDiskParams{}}, 13, 3.0, true);
}

TEST(ConstrainedBrownianSde, GeneratorRandomChaplygin) {
  check_generator(RandomChaplyginSystem::sample(7, 0.4), 14, 3.0, false);
}

TEST(ConstrainedBrownianSde, DeclaredShape) {
  auto sde = constrained_brownian_sde(RobotSystem{RobotParams{}});
  EXPECT_EQ(sde.dim, 5);
  EXPECT_EQ(sde.noise_dim, 2);
  EXPECT_EQ(sde.calculus, stochastic::Calculus::stratonovich);
}
