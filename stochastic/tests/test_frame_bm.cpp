// Tests of the frame-bundle Brownian motion (e:SL) fast path.
#include <gtest/gtest.h>

#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"
#include "nhdiff/stochastic/schemes.hpp"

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
  for (int k = 0; k < 2000; ++k)
    sphere_bm_step(s, std::sqrt(h) * N01(rng), std::sqrt(h) * N01(rng));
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

// ---------------------------------------------- the engine Systems
// sphere_frame_system / hyperbolic_frame_system / frame_bundle_system under
// the scheme euler-heun (plus post_step) reproduce the fast-path integrators
// step by step: the same Heun predictor/corrector, the same projection and
// chart switch.  Differences are rounding of one step (~1e-16 per step,
// 300 steps; 1e-12 leaves a factor 30 for growth).
TEST(FrameSystems, SphereSystemIsTheSphereIntegrator) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> N01;
  const Eigen::Vector3d X0(0.6, 0.0, 0.8);
  const System sys = sphere_frame_system();
  const auto heun = make_scheme("euler-heun");
  heun->check(sys);
  SphereFrameState s = sphere_bm_start(X0, 0.37);
  VecX x = sphere_frame_state(X0, 0.37);
  Workspace ws;
  Increment inc;
  inc.resize(2, false, false);
  const double h = 1e-2;
  for (int k = 0; k < 300; ++k) {
    inc.dW << std::sqrt(h) * N01(rng), std::sqrt(h) * N01(rng);
    sphere_bm_step(s, inc.dW(0), inc.dW(1));
    heun->step(sys, {}, k * h, h, inc, x, ws);
    sys.post_step((k + 1) * h, x);
  }
  EXPECT_GT(s.switches, 0);
  EXPECT_EQ(x(6), double(s.pole));
  EXPECT_LT((sphere_frame_embed(x) - sphere_bm_embed(s)).norm(), 1e-12);
  EXPECT_LT((VecX(x.segment(2, 4)) - Eigen::Map<const VecX>(s.x.e.data(), 4)).norm(), 1e-12);
  // The variants: no connection → the frame rows of the noise vanish;
  // flipped → they change sign.
  FrameSystemOptions none, flip;
  none.connection = FrameConnection::none;
  flip.connection = FrameConnection::flipped;
  MatX B, Bn, Bf;
  sys.noise(0.0, x, B);
  sphere_frame_system(none).noise(0.0, x, Bn);
  sphere_frame_system(flip).noise(0.0, x, Bf);
  EXPECT_EQ(Bn.middleRows(2, 4).norm(), 0.0);
  EXPECT_GT(B.middleRows(2, 4).norm(), 0.0);
  EXPECT_LT((Bf.middleRows(2, 4) + B.middleRows(2, 4)).norm(), 1e-15);
  EXPECT_EQ((Bf.topRows(2) - B.topRows(2)).norm(), 0.0);
  EXPECT_EQ(B.row(6).norm(), 0.0);
  // The AD correction erase provides is consistent with the fast noise
  // (so Itô schemes run the same diffusion): ½Σ(DX_i)X_i by central
  // differences of the fast noise, step 1e-5 → error O(1e-10).
  VecX corr, fd = VecX::Zero(7);
  sys.correction(0.0, x, corr);
  for (int i = 0; i < 2; ++i) {
    const double e = 1e-5;
    MatX Bp, Bm;
    VecX xp = x + e * B.col(i), xm = x - e * B.col(i);
    sys.noise(0.0, xp, Bp);
    sys.noise(0.0, xm, Bm);
    fd += 0.5 * (Bp.col(i) - Bm.col(i)) / (2 * e);
  }
  EXPECT_LT((corr - fd).norm(), 1e-8);
}

TEST(FrameSystems, HyperbolicSystemIsTheHalfPlaneIntegratorAndStops) {
  std::mt19937_64 rng(22);
  std::normal_distribution<double> N01;
  const Eigen::Vector2d q0(0.3, 1.5);
  const System sys = hyperbolic_frame_system();
  const auto heun = make_scheme("euler-heun");
  HyperbolicFrameState s = hyperbolic_bm_start(q0, 0.37);
  VecX x = hyperbolic_frame_state(q0, 0.37);
  Workspace ws;
  Increment inc;
  inc.resize(2, false, false);
  const double h = 1e-2;
  for (int k = 0; k < 100; ++k) {
    inc.dW << std::sqrt(h) * N01(rng), std::sqrt(h) * N01(rng);
    hyperbolic_bm_step(s, inc.dW(0), inc.dW(1));
    heun->step(sys, {}, k * h, h, inc, x, ws);
    sys.post_step((k + 1) * h, x);
  }
  ASSERT_FALSE(s.stopped);
  EXPECT_LT((VecX(x.head(2)) - VecX(s.x.q)).norm(), 1e-12 * (1 + s.x.q.norm()));
  EXPECT_TRUE(sys.in_domain(0.0, x));
  // A state below the boundary: the metric throws, the noise turns NaN, and
  // the domain test says no — the engine stops such a path.
  VecX bad = x;
  bad(1) = -0.5;
  MatX B;
  sys.noise(0.0, bad, B);
  EXPECT_FALSE(B.allFinite());
  EXPECT_FALSE(sys.in_domain(0.0, bad));
}
