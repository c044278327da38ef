// Lie groups: exp∘log and log∘exp round trips (generic, near the identity,
// near angle π, at π), derivatives of exp/log by AD vs FD (including at the
// identity, where the Taylor branch must keep them), closed-form Ad/ad vs
// conjugation/commutator, invariant fields, actions, generators, matrix_exp,
// the so(3) hat basis.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "fd.hpp"
#include "nhdiff/geometry/lie_group.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry;
using namespace nhdiff::geometry::lie;

namespace {
constexpr double kPi = 3.141592653589793;

// Rotation part of ξ: SO2 [0,1), SO3 [0,3), SE2 [2,3), SE3 [3,6).
template <class G>
VecX random_xi(const G& grp, std::mt19937_64& rng, double rot_angle) {
  std::normal_distribution<double> N(0, 1);
  VecX xi(grp.dof());
  for (int i = 0; i < xi.size(); ++i) xi(i) = N(rng);
  int r0 = 0, rn = 1;
  if (std::is_same_v<G, SO3>) rn = 3;
  if (std::is_same_v<G, SE2>) r0 = 2;
  if (std::is_same_v<G, SE3>) {
    r0 = 3;
    rn = 3;
  }
  VecX w = xi.segment(r0, rn);
  xi.segment(r0, rn) = w / w.norm() * rot_angle;
  return xi;
}

template <class G>
void round_trips(const G& grp, std::mt19937_64& rng) {
  for (double ang : {1e-9, 1e-5, 3e-3, 0.2, 1.0, 2.5, kPi - 1e-3, kPi - 1e-7}) {
    VecX xi = random_xi(grp, rng, ang);
    MatX g = grp.exp(xi);
    // log∘exp = id for angles in [0, π); relative accuracy limited near π by
    // the conditioning of the axis (≈ ε/(π − θ)); 1e-8 covers π − 1e-7.
    EXPECT_LT((grp.log(g) - xi).cwiseAbs().maxCoeff(), 1e-8 * (1 + xi.norm())) << ang;
    // exp∘log = id on the group, all angles.
    EXPECT_LT((grp.exp(grp.log(g)) - g).cwiseAbs().maxCoeff(), 1e-12 * (1 + g.norm())) << ang;
    // closed form vs general matrix exponential
    EXPECT_LT((matrix_exp<double>(grp.hat(xi)) - g).cwiseAbs().maxCoeff(), 1e-12 * (1 + g.norm()));
    EXPECT_LT((grp.vee(grp.hat(xi)) - xi).cwiseAbs().maxCoeff(), 1e-15 * (1 + xi.norm()));
    EXPECT_LT((grp.inverse(g) * g - MatX::Identity(g.rows(), g.cols())).cwiseAbs().maxCoeff(),
              1e-12);
    // Ad and ad closed forms
    EXPECT_LT((grp.Ad(g) - Ad_by_conjugation(grp, g)).cwiseAbs().maxCoeff(),
              1e-12 * (1 + g.norm()));
    EXPECT_LT((grp.ad(xi) - ad_by_commutator(grp, xi)).cwiseAbs().maxCoeff(),
              1e-14 * (1 + xi.norm()));
  }
  // Exactly at angle π: log is two-valued; the round trip exp(log g) = g holds.
  VecX xi = random_xi(grp, rng, kPi);
  MatX g = grp.exp(xi);
  EXPECT_LT((grp.exp(grp.log(g)) - g).cwiseAbs().maxCoeff(), 1e-10 * (1 + g.norm()));
}

template <class G>
void derivatives(const G& grp, std::mt19937_64& rng) {
  for (double ang : {0.0, 1e-6, 0.05, 1.0, kPi - 0.1}) {
    VecX xi = random_xi(grp, rng, ang == 0.0 ? 1.0 : ang);
    if (ang == 0.0) xi.setZero();
    auto fexp = [&](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      Mat<S> m = grp.exp(x);
      return Vec<S>(Eigen::Map<const Vec<S>>(m.data(), m.size()));
    };
    MatX J = ad::jacobian(fexp, xi);
    MatX Jfd = test::fd_jacobian([&](const VecX& y) { return fexp(y); }, xi);
    EXPECT_LT(test::rel_err(J, Jfd), test::kFdTol) << ang;
    // At the identity d exp = hat (the Taylor branch keeps the derivative).
    if (ang == 0.0)
      for (int k = 0; k < grp.dof(); ++k) {
        MatX Ek = grp.hat(VecX(VecX::Unit(grp.dof(), k)));
        EXPECT_LT((J.col(k) - Eigen::Map<VecX>(Ek.data(), Ek.size())).cwiseAbs().maxCoeff(), 1e-15);
      }
    // d log ∘ d exp = id (below π − δ), and second derivatives (Dual
    // nesting) of exp through the Taylor branch agree with FD of the AD
    // Jacobian.
    auto flog = [&](const auto& x) { return grp.log(grp.exp(x)); };
    MatX Jl = ad::jacobian(flog, xi);
    EXPECT_LT((Jl - MatX::Identity(grp.dof(), grp.dof())).cwiseAbs().maxCoeff(), 1e-9) << ang;
    auto jcol = [&](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      Mat<S> Jx = ad::jacobian(fexp, x);
      return Vec<S>(Jx.col(0));
    };
    MatX H = ad::jacobian(jcol, xi);
    MatX Hfd = test::fd_jacobian([&](const VecX& y) { return jcol(y); }, xi);
    EXPECT_LT(test::rel_err(H, Hfd), test::kFdTol) << ang;
  }
}
}  // namespace

TEST(LieGroup, SO2) {
  std::mt19937_64 rng(51);
  SO2 g;
  round_trips(g, rng);
  derivatives(g, rng);
}
TEST(LieGroup, SO3) {
  std::mt19937_64 rng(52);
  SO3 g;
  round_trips(g, rng);
  derivatives(g, rng);
}
TEST(LieGroup, SE2) {
  std::mt19937_64 rng(53);
  SE2 g;
  round_trips(g, rng);
  derivatives(g, rng);
}
TEST(LieGroup, SE3) {
  std::mt19937_64 rng(54);
  SE3 g;
  round_trips(g, rng);
  derivatives(g, rng);
}

TEST(LieGroup, So3HatBasis) {
  auto E = so3_basis();
  MatX sum = MatX::Zero(3, 3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(0.5 * (E[i].transpose() * E[j]).trace(), i == j ? 1.0 : 0.0, 1e-15);
    sum += E[i] * E[i];
  }
  EXPECT_LT((sum + 2 * MatX::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-15);
  // hat(a) b = a × b
  Eigen::Vector3d a(1, 2, 3), b(-1, 0.5, 2);
  EXPECT_LT((SO3().hat<double>(VecX(a)) * b - a.cross(b)).norm(), 1e-15);
}

TEST(LieGroup, InvariantFieldsActionsGenerators) {
  std::mt19937_64 rng(55);
  SE3 G;
  VecX xi = random_xi(G, rng, 0.7), eta = random_xi(G, rng, 1.3);
  MatX g = G.exp(eta);
  // Left-invariant field = velocity of t ↦ g exp(tξ); right-invariant of exp(tξ) g (AD in t).
  auto curve_l = [&](const auto& t) {
    using S = std::decay_t<decltype(t)>;
    Vec<S> txi = xi.cast<S>() * t;
    Mat<S> m = g.cast<S>() * G.exp(txi);
    return Vec<S>(Eigen::Map<const Vec<S>>(m.data(), m.size()));
  };
  auto curve_r = [&](const auto& t) {
    using S = std::decay_t<decltype(t)>;
    Vec<S> txi = xi.cast<S>() * t;
    Mat<S> m = G.exp(txi) * g.cast<S>();
    return Vec<S>(Eigen::Map<const Vec<S>>(m.data(), m.size()));
  };
  VecX t0 = VecX::Zero(1);
  auto wrap = [](auto c) { return [c](const auto& tv) { return c(tv(0)); }; };
  MatX vl = ad::jacobian(wrap(curve_l), t0), vr = ad::jacobian(wrap(curve_r), t0);
  MatX Xl = left_invariant_field(G, g, xi), Xr = right_invariant_field(G, g, xi);
  EXPECT_LT((vl - Eigen::Map<VecX>(Xl.data(), 16)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((vr - Eigen::Map<VecX>(Xr.data(), 16)).cwiseAbs().maxCoeff(), 1e-14);
  // Ad relates them: ξ̂ g = g (Ad_{g⁻¹}ξ)^.
  VecX xi2 = G.Ad(G.inverse(g)) * xi;
  EXPECT_LT(
      (right_invariant_field(G, g, xi) - left_invariant_field(G, g, xi2)).cwiseAbs().maxCoeff(),
      1e-12);
  // Actions: left action is a homomorphism, right action an anti-homomorphism.
  MatX h = G.exp(xi);
  VecX p = VecX::Random(3);
  EXPECT_LT((left_action(G, MatX(g * h), p) - left_action(G, g, left_action(G, h, p))).norm(),
            1e-13);
  EXPECT_LT((right_action(G, p, MatX(g * h)) - right_action(G, right_action(G, p, g), h)).norm(),
            1e-13);
  // Generator of the point action: ξ_Q(p) = ω × p + v.
  VecX gen = infinitesimal_generator(G, xi, p);
  Eigen::Vector3d w = xi.tail(3), v = xi.head(3), pp = p;
  EXPECT_LT((gen - VecX(w.cross(pp) + v)).norm(), 1e-15);
  // Generator of left translation on the group: ξ̂ g (right-invariant field).
  auto lt = [&](const auto& a, const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    Mat<S> m = a * Eigen::Map<const Mat<S>>(x.data(), 4, 4);
    return Vec<S>(Eigen::Map<const Vec<S>>(m.data(), 16));
  };
  VecX gvec = Eigen::Map<VecX>(g.data(), 16);
  VecX gen2 = infinitesimal_generator(G, lt, xi, gvec);
  EXPECT_LT((gen2 - Eigen::Map<VecX>(Xr.data(), 16)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LieGroup, GeneralMatrixGroupAndMatrixExp) {
  // so(3) as a MatrixGroup reproduces SO3; matrix_exp of a nilpotent and of
  // a diagonal matrix are exact; large norms go through squaring.
  auto E = so3_basis();
  MatrixGroup M{{E[0], E[1], E[2]}};
  SO3 R;
  VecX w(3);
  w << 0.3, -1.2, 2.0;
  EXPECT_LT((M.exp(w) - R.exp(w)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((M.vee(M.hat(w)) - w).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((Ad_by_conjugation(M, R.exp(w)) - R.exp(w)).cwiseAbs().maxCoeff(), 1e-13);
  MatX N = MatX::Zero(3, 3);
  N(0, 1) = 2;
  N(1, 2) = 3;
  MatX eN = matrix_exp<double>(N), ref = MatX::Identity(3, 3) + N + 0.5 * N * N;
  EXPECT_LT((eN - ref).cwiseAbs().maxCoeff(), 1e-14);
  MatX D = VecX((VecX(3) << 5.0, -3.0, 0.5).finished()).asDiagonal();
  MatX eD = matrix_exp<double>(D);
  EXPECT_NEAR(eD(0, 0), std::exp(5.0), 1e-12 * std::exp(5.0));
  EXPECT_NEAR(eD(1, 1), std::exp(-3.0), 1e-14);
}
