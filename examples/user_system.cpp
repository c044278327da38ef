// Your own non-holonomic system, from one description to the whole command
// line, `user_system systems | drift | measure | simulate sinh_particle ...`,
// and to Python: built with nhdiff_add_system_module, the same file is a
// module that nhdiff.load_systems("sinh_particle.so") loads.
//
// A particle in Q = R³ ∋ (x, y, z) with the Euclidean metric and the
// constraint ż = c·sinh(y)·ẋ (not one of nhdiff's systems).  G = R acts by
// translating z, which preserves metric and constraint, so this is a
// G-Chaplygin system with base M = R² ∋ (x, y) (neither coordinate is
// periodic).  Expected (verify/symbolic/user_system.py derives them):
// μ0 = (1 + c² sinh²y) dx² + dy², β = d(−½ log(1 + c² sinh²y)), so a
// measure is preserved, N = (1 + c² sinh²y)^(−1/2); b = μ0⁻¹β; and under
// constrained Brownian motion y is a standard Brownian motion: E[y_t] = y_0.
#include <nhdiff/cli/run.hpp>
#include <nhdiff/mechanics/system_info.hpp>
#include <nhdiff/mechanics/system_module.hpp>

using namespace nhdiff;

struct SinhParticle {
  static constexpr bool simd_lanes = true;  // no branch on q: simulate runs on SIMD lanes
  double c = 1.0;
  int dim_q() const { return 3; }
  int dim_base() const { return 2; }
  int dim_group() const { return 1; }
  template <class S>
  Mat<S> metric(const Vec<S>&) const {
    return Mat<S>::Identity(3, 3);
  }
  // The connection A = dz − c sinh(y) dx; its kernel D is the constraint.
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    using std::sinh;
    Mat<S> A(1, 3);
    A << -c * sinh(q(1)), S(0.0), S(1.0);
    return A;
  }
  // The infinitesimal generator of the z-translations: ∂z.
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(3, 1);
    Z(2, 0) = S(1.0);
    return Z;
  }
};

static mechanics::SystemInfo sinh_particle() {
  return mechanics::chaplygin_system_info(
      {.name = "sinh_particle",
       .description = "particle in R^3 with z' = c sinh(y) x' (examples/user_system.cpp)",
       .params = {{"c", 1.0, "strength of the constraint"}},
       .coords = {"x", "y", "z"},
       .base = mechanics::BaseTopology::plane(2),
       .group = "R"},
      [](const mechanics::ParamMap& p) { return SinhParticle{p.at("c")}; });
}

NHDIFF_SYSTEM_MODULE(sinh_particle());  // what Python loads

int main(int argc, char** argv) { return cli::run(argc, argv, {sinh_particle()}); }
