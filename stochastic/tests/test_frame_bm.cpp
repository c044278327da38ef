// Tests of the frame-bundle Brownian motion (e:SL) fast path.
#include <gtest/gtest.h>

#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

// The fixed-size Christoffel symbols (one Jet evaluation) agree with the
// generic geometry::christoffel (Dual seeds) on random metrics.  Both are
// exact derivatives; the difference is rounding of O(30) flops on O(1)
// numbers with a metric inverse of condition ≤ ~20: 1e-12 is ~ 50 ulp·cond.
TEST(FrameBM, FixedChristoffelMatchesGeometry) {
  std::mt19937_64 rng(11);
  for (int rep = 0; rep < 20; ++rep) {
    auto g = geometry::RandomMetric::sample(2, rng);
    VecX q = geometry::random_point(2, rng);
    Eigen::Matrix2d mu;
    std::array<Eigen::Matrix2d, 2> G;
    fixed_christoffel<2>(g, Eigen::Vector2d(q), mu, G);
    Tensor3<double> Gr = geometry::christoffel(g, q);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) EXPECT_NEAR(G[i](j, k), Gr(i, j, k), 1e-12);
  }
}

TEST(FrameBM, FieldsMatchGeometryCanonicalFields) {
  std::mt19937_64 rng(12);
  for (int rep = 0; rep < 20; ++rep) {
    auto g = geometry::RandomMetric::sample(3, rng);
    VecX q = geometry::random_point(3, rng);
    MatX e = geometry::random_frame(g, q, rng);
    FramePoint<3> x;
    x.q = q;
    x.e = e;
    std::array<FramePoint<3>, 3> L;
    frame_fields<3>(g, x, L);
    MatX Lr = geometry::canonical_horizontal_fields(g, geometry::frame_join<double>(q, e));
    for (int i = 0; i < 3; ++i) {
      VecX mine = geometry::frame_join<double>(VecX(L[i].q), MatX(L[i].e));
      EXPECT_LT((mine - Lr.col(i)).norm(), 1e-12);
    }
  }
}

// L_i preserves eᵀμe exactly; the Heun step does so to O(|dW|³) per step,
// and the polar projection restores it to rounding.
TEST(FrameBM, ReorthonormalisationRestoresFrame) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> N01;
  auto g = geometry::RandomMetric::sample(2, rng);
  FramePoint<2> x;
  VecX q = geometry::random_point(2, rng);
  x.q = q;
  x.e = geometry::random_frame(g, q, rng);
  const double h = 1e-3;
  double worst = 0;
  for (int s = 0; s < 200; ++s) {
    frame_step<2>(g, x, Eigen::Vector2d(std::sqrt(h) * N01(rng), std::sqrt(h) * N01(rng)));
    worst = std::max(worst, frame_reorthonormalize<2>(g, x));
    EXPECT_LT(frame_defect_fixed<2>(g, x), 1e-13);
  }
  // Defect per Heun step: O(h^{3/2}) with O(1) constants: ≈ 3e-5 · C.
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(worst, 0.0);  // the projection had something to do
}

TEST(FrameBM, SphereChartSwitchKeepsPointAndFrame) {
  SphereFrameState s = sphere_bm_start(Eigen::Vector3d(0.6, 0.0, 0.8), 0.3);
  EXPECT_EQ(s.pole, -1);
  Eigen::Vector3d X = sphere_bm_embed(s);
  EXPECT_LT((X - Eigen::Vector3d(0.6, 0.0, 0.8)).norm(), 1e-14);
  // Frame vectors as vectors of R³ (push forward by the embedding) must
  // survive the chart switch.
  auto push = [](const SphereFrameState& st) {
    geometry::SphereStereographic g{st.pole};
    VecX u = st.x.q;
    MatX J = ad::jacobian_jet([&](const auto& v) { return g.embed(v); }, u);
    return MatX(J * st.x.e);
  };
  MatX E0 = push(s);
  sphere_switch_chart(s);
  EXPECT_EQ(s.pole, +1);
  EXPECT_LT((sphere_bm_embed(s) - X).norm(), 1e-14);
  EXPECT_LT((push(s) - E0).norm(), 1e-13);
  geometry::SphereStereographic g{s.pole};
  EXPECT_LT(frame_defect_fixed<2>(g, s.x), 1e-13);
  // orthonormal in R³ too
  EXPECT_LT((E0.transpose() * E0 - MatX::Identity(2, 2)).norm(), 1e-13);
}

TEST(FrameBM, SphereStepsStayOnSphereAndSwitch) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> N01;
  SphereFrameState s = sphere_bm_start(Eigen::Vector3d(0, 0, -1));
  const double h = 1e-2;
  for (int k = 0; k < 2000; ++k) sphere_bm_step(s, std::sqrt(h) * N01(rng), std::sqrt(h) * N01(rng));
  EXPECT_GT(s.switches, 0);
  EXPECT_LE(s.x.q.norm(), 1.5);
  EXPECT_NEAR(sphere_bm_embed(s).norm(), 1.0, 1e-14);
  EXPECT_THROW(sphere_bm_start(Eigen::Vector3d(0, 0, 2)), InputError);
}

TEST(FrameBM, HyperbolicDistanceFormula) {
  // cosh d between (0,1) and (0,e^a) is cosh a (vertical geodesic).
  const double a = 0.7;
  EXPECT_NEAR(hyperbolic_cosh_distance(Eigen::Vector2d(0, std::exp(a)), Eigen::Vector2d(0, 1)),
              std::cosh(a), 1e-14);
  HyperbolicFrameState s = hyperbolic_bm_start(Eigen::Vector2d(0.2, 1.3));
  geometry::HyperbolicHalfPlane g;
  EXPECT_LT(frame_defect_fixed<2>(g, s.x), 1e-14);
}
