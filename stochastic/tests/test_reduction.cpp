// Tests of the equivariant-reduction helpers (prop:S-equiv,
// sec3:calogero-moser) and the Lie-group construction (e:mot-G).
#include <gtest/gtest.h>

#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/stochastic/lie_group_bm.hpp"
#include "nhdiff/stochastic/reduction.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {
struct Flat {
  int n;
  template <class S>
  Mat<S> operator()(const Vec<S>& x) const {
    Mat<S> F = Mat<S>::Zero(x.size(), n + 1);
    for (int i = 0; i < n; ++i) F(i, i + 1) = S(1.0);
    return F;
  }
};
// A non-equivariant operator: noise fields scaled by (1 + x_0²).
struct Scaled {
  int n;
  template <class S>
  Mat<S> operator()(const Vec<S>& x) const {
    Mat<S> F = Mat<S>::Zero(x.size(), n + 1);
    for (int i = 0; i < n; ++i) F(i, i + 1) = S(1.0) + x(0) * x(0);
    return F;
  }
};
}  // namespace

// ½Δ|x|² = n exactly (AD of a polynomial: rounding only).
TEST(Reduction, GeneratorOfFlatBM) {
  VecX x(3);
  x << 0.3, -1.2, 0.5;
  auto f = [](const auto& y) { return y.dot(y); };
  EXPECT_NEAR(generator_apply(Flat{3}, 3, f, x), 3.0, 1e-13);
}

TEST(Reduction, EquivarianceResidualDetectsBrokenSymmetry) {
  std::mt19937_64 rng(3);
  MatX g = geometry::random_orthogonal(3, rng);
  VecX x(3);
  x << 0.7, 0.1, -0.4;
  auto act = [](const MatX& G, const auto& y) {
    using Sc = typename std::decay_t<decltype(y)>::Scalar;
    return Vec<Sc>(G.cast<Sc>() * y);
  };
  EXPECT_LT(equivariance_residual(Flat{3}, act, g, g, x), 1e-14);
  EXPECT_GT(equivariance_residual(Scaled{3}, act, g, g, x), 1e-3);
}

TEST(Reduction, BesselImplicitStepSolvesItsEquation) {
  for (double R : {0.01, 0.5, 2.0})
    for (double dB : {-0.3, 0.0, 0.2}) {
      const double h = 0.01;
      const double Rn = bessel_implicit_step(3, R, dB, h);
      EXPECT_GT(Rn, 0.0);
      EXPECT_NEAR(Rn - (R + dB) - 2.0 * h / (2.0 * Rn), 0.0, 1e-14);
    }
  // ½ f'' + (n−1)/(2r) f' at f = r² is n.
  EXPECT_NEAR(bessel_generator(
                  4, [](const auto& r) { return r * r; }, 0.8),
              4.0, 1e-14);
}

TEST(Reduction, HermitianBasisIsOrthonormalAndEigenvaluesMatch) {
  HermitianBasis B(3);
  for (int a = 0; a < B.size(); ++a)
    for (int b = 0; b < B.size(); ++b) {
      VecX ea = VecX::Unit(B.size(), a), eb = VecX::Unit(B.size(), b);
      MatX Ma = B.real_form(ea), Mb = B.real_form(eb);
      // the real form doubles traces: tr(T_a T_b) = ½ tr(M_a M_b)
      EXPECT_NEAR(0.5 * (Ma * Mb).trace(), a == b ? 1.0 : 0.0, 1e-14);
    }
  std::mt19937_64 rng(4);
  std::normal_distribution<double> N01;
  VecX x = VecX::NullaryExpr(B.size(), [&]() { return N01(rng); });
  VecX lam = B.eigenvalues(x);
  Eigen::SelfAdjointEigenSolver<MatX> es(B.real_form(x));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(es.eigenvalues()(2 * i), lam(i), 1e-12);
  // generator on p_2: ½·2n + Σ_{i≠j} 2λ_i/(λ_i−λ_j) = n + n(n−1) = n²
  auto p2 = [](const auto& l) { return l.dot(l); };
  EXPECT_NEAR(calogero_generator(p2, lam), 9.0, 1e-11);
}

TEST(Reduction, CalogeroImplicitStepSolvesItsEquationAndKeepsOrder) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N01;
  VecX lam(4);
  lam << -1.0, -0.98, 0.3, 1.0;
  const double h = 0.01;
  for (int s = 0; s < 50; ++s) {
    VecX dB = VecX::NullaryExpr(4, [&]() { return std::sqrt(h) * N01(rng); });
    VecX old = lam;
    calogero_implicit_step(lam, dB, h);
    for (int i = 0; i + 1 < 4; ++i) EXPECT_LT(lam(i), lam(i + 1));
    for (int i = 0; i < 4; ++i) {
      double d = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) d += 1.0 / (lam(i) - lam(j));
      EXPECT_NEAR(lam(i) - old(i) - dB(i) - h * d, 0.0, 1e-10);
    }
  }
  EXPECT_THROW(calogero_implicit_step(lam, VecX::Zero(4), h, -1.0), InputError);
}

TEST(LieGroupBM, ModularVector) {
  MatX Gm(2, 2);
  Gm << 0.8, 0.3, 0.3, 1.1;
  auto aff = make_left_invariant_group(affine_matrix_group(), Gm, AffineChart{});
  VecX V = aff.modular_vector();
  VecX expect = Gm.inverse().col(0);  // Gm V = (tr ad_E1, tr ad_E2) = (1, 0)
  EXPECT_LT((V - expect).norm(), 1e-14);
  MatX I3 = MatX::Identity(3, 3);
  I3(0, 1) = I3(1, 0) = 0.2;
  auto so3 = make_left_invariant_group(so3_matrix_group(), I3, SO3ExpChart{});
  EXPECT_LT(so3.modular_vector().norm(), 1e-15);
}

// J(q) of the ax+b chart is diag(1, e^{-s}) (g⁻¹∂_s g = E1, g⁻¹∂_b g = e^{-s}E2);
// AD against finite differences of the chart.
TEST(LieGroupBM, BodyJacobianMatchesFiniteDifferences) {
  MatX Gm = MatX::Identity(3, 3);
  auto so3 = make_left_invariant_group(so3_matrix_group(), Gm, SO3ExpChart{});
  VecX q(3);
  q << 0.3, -0.5, 0.8;
  MatX J = so3.body_jacobian(q);
  const double eps = 1e-6;
  geometry::lie::SO3 G;
  MatX R = G.exp<double>(q);
  for (int k = 0; k < 3; ++k) {
    VecX qp = q, qm = q;
    qp(k) += eps;
    qm(k) -= eps;
    MatX dR = (G.exp<double>(qp) - G.exp<double>(qm)) / (2 * eps);
    VecX col = G.vee<double>(MatX(R.transpose() * dR));
    EXPECT_LT((col - J.col(k)).norm(), 1e-8);  // central FD error ~ eps²
  }
  auto aff = make_left_invariant_group(affine_matrix_group(), MatX::Identity(2, 2), AffineChart{});
  VecX p(2);
  p << 0.4, 2.0;
  MatX Ja = aff.body_jacobian(p);
  EXPECT_NEAR(Ja(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(Ja(1, 1), std::exp(-0.4), 1e-15);
  EXPECT_NEAR(Ja(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(Ja(1, 0), 0.0, 1e-15);
}

TEST(LieGroupBM, LieEulerStaysOnSO3) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> N01;
  auto grp = so3_matrix_group();
  MatX C = MatX::Identity(3, 3) * 0.7;
  MatX R = MatX::Identity(3, 3);
  for (int s = 0; s < 1000; ++s) {
    VecX dW = VecX::NullaryExpr(3, [&]() { return 0.1 * N01(rng); });
    R = group_bm_step(grp, C, R, dW);
  }
  // 1000 products of rotations: rounding walk ~ sqrt(1000)·1e-16 per entry.
  EXPECT_LT((R.transpose() * R - MatX::Identity(3, 3)).norm(), 1e-12);
  EXPECT_THROW(group_bm_step(grp, C, R, VecX::Zero(2)), InputError);
}

// group_bm_system: lie-euler is group_bm_step (the same g exp(Σĉ_iΔW^i) up
// to the rounding of forming Σ ΔW^i ĉ_i vs hat(CΔW)); euler-maruyama with
// raw drift is the Itô reading g(I + Σĉ_iΔW^i) exactly.
TEST(LieGroupBM, GroupSystemRunsTheLieEulerStep) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N01;
  auto grp = so3_matrix_group();
  MatX C(3, 3);
  C << 0.7, 0.1, 0.0, -0.2, 0.5, 0.3, 0.1, 0.0, 0.9;
  const System sys = group_bm_system(grp, C, true);
  const auto lie = make_scheme("lie-euler"), em = make_scheme("euler-maruyama");
  lie->check(sys);
  SchemeOptions raw;
  raw.raw_drift = true;
  em->check(sys, raw);
  MatX R = MatX::Identity(3, 3), Ri = R;
  VecX x = Eigen::Map<const VecX>(R.data(), 9), xi = x;
  Workspace ws;
  Increment inc;
  inc.resize(3, false, false);
  for (int s = 0; s < 100; ++s) {
    inc.dW = VecX::NullaryExpr(3, [&]() { return 0.1 * N01(rng); });
    R = group_bm_step(grp, C, R, inc.dW);
    lie->step(sys, {}, 0.0, 0.01, inc, x, ws);
    Ri = Ri * (MatX::Identity(3, 3) + grp.hat<double>(VecX(C * inc.dW)));
    em->step(sys, raw, 0.0, 0.01, inc, xi, ws);
  }
  // 100 steps, rounding ~1e-16 each on O(1) entries.
  EXPECT_LT((Eigen::Map<const MatX>(x.data(), 3, 3) - R).norm(), 1e-13);
  EXPECT_LT((Eigen::Map<const MatX>(xi.data(), 3, 3) - Ri).norm(), 1e-13 * (1 + Ri.norm()));
  EXPECT_LT(sys.lie->defect(R), 1e-13);
  EXPECT_THROW(group_bm_system(grp, MatX::Identity(2, 2)), InputError);
}

// The reduced Systems under the engine's schemes reproduce the step
// functions: drift-implicit Euler = bessel_implicit_step /
// calogero_implicit_step; Euler–Maruyama on the flipped, reflected Bessel
// System = bessel_em_step (to rounding: the sum is formed in another order).
TEST(ReducedSystems, EngineStepsAreTheStepFunctions) {
  const int n = 3;
  const double h = 0.01;
  Workspace ws;
  Increment inc;
  inc.resize(1, false, false);
  const System bes = bessel_system(n), flip = bessel_system(n, -1.0, true);
  const auto imp = drift_implicit_euler(bessel_implicit_solve(n));
  const auto em = make_scheme("euler-maruyama");
  imp->check(bes);
  em->check(flip);
  VecX R = VecX::Constant(1, 0.3), Rw = R;
  double r = 0.3, rw = 0.3;
  for (int s = 0; s < 50; ++s) {
    inc.dW(0) = 0.1 * std::sin(1.7 * s);
    r = bessel_implicit_step(n, r, inc.dW(0), h);
    // the flipped drift pushes towards 0, where the reflected map is
    // chaotic: compare one step at a time from the same state
    Rw(0) = rw;
    rw = bessel_em_step(n, rw, inc.dW(0), h, -1.0);
    imp->step(bes, {}, s * h, h, inc, R, ws);
    em->step(flip, {}, s * h, h, inc, Rw, ws);
    flip.post_step((s + 1) * h, Rw);
    EXPECT_NEAR(Rw(0), rw, 1e-14 * (1 + std::abs(rw)));
  }
  EXPECT_EQ(R(0), r);
  EXPECT_FALSE(bes.in_domain(0.0, VecX::Constant(1, -0.1)));
  // Calogero–Moser, n = 3
  const System cm = calogero_system(3), cmw = calogero_system(3, -1.0);
  const auto cimp = drift_implicit_euler(calogero_implicit_solve());
  inc.resize(3, false, false);
  VecX l(3), lw(3);
  l << -1.0, 0.2, 1.3;
  lw = l;
  VecX L = l, Lw = l;
  for (int s = 0; s < 20; ++s) {
    inc.dW << 0.1 * std::sin(s), 0.1 * std::cos(2.0 * s), -0.05;
    calogero_implicit_step(l, inc.dW, h);
    calogero_em_step(lw, inc.dW, h, -1.0);
    cimp->step(cm, {}, s * h, h, inc, L, ws);
    em->step(cmw, {}, s * h, h, inc, Lw, ws);
  }
  EXPECT_EQ((L - l).norm(), 0.0);
  EXPECT_LT((Lw - lw).norm(), 1e-14);
  EXPECT_THROW(bessel_system(1), InputError);
  EXPECT_THROW(calogero_implicit_solve(0.0), InputError);
}
