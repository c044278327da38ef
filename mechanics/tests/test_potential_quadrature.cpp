// The line-integral potential F = ∫β (prop:pm, measure.hpp) on long
// segments with nearby complex singularities of β: the particle
// ż = ε sin(y) ẋ on T² (nh_particle.hpp, a = 0) against the SymPy anchor
// verify/symbolic/nh_particle_torus.py (committed out/nh_particle_torus.json),
// log N = −½ log(1 + ε² sin² y).  A single 20-point Gauss–Legendre rule on
// [0, 6.2] was off by ≈ 1e-3 for ε = 1.5; the composite rule (pieces of
// length ≤ 1) is accurate to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

TEST(Potential, ParticleOnTorusMatchesSymbolicAnchor) {
  std::ifstream in(std::string(NHDIFF_SYMBOLIC_DIR) + "/nh_particle_torus.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  int checked = 0;
  for (const auto& ps : j.at("numbers").at("param_sets")) {
    auto m = make_nh_particle_model(0.0, ps.at("params").at("eps").get<double>());
    const auto& pts = ps.at("points");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      VecX x(2);
      x << pts[i].at(0).get<double>(), pts[i].at(1).get<double>();
      const double F = m->potential(x, VecX::Zero(2));
      // composite 20-point Gauss–Legendre, pieces ≤ 1: error ≲ 1e-20 by the
      // Bernstein-ellipse bound (chaplygin.hpp); 1e-12 is rounding of the
      // ≤ 140 O(1) terms and of the anchor's 17 digits
      EXPECT_NEAR(F, ps.at("log_density").at(i).get<double>(), 1e-12)
          << "at x = (" << x(0) << ", " << x(1) << ")";
      ++checked;
    }
  }
  EXPECT_GE(checked, 16);
}
