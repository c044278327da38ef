// The element types SO3Element / SE2Element (lie/so3.hpp, lie/se2.hpp):
// exp∘log = id, log∘exp = id below π, the four Jacobians of exp against AD
// of the defining relations, their inverses, the small-angle series (values
// and derivatives across the switch θ² = 1e-2), near-π logs, the group
// invariant under many products, quaternion round trips, Adjoint, and the
// instantiation with ceres::Jet.
//
// Tolerances: every quantity below is O(1) and computed by O(10) floating
// operations from O(1) data, so a correct formula agrees to a few ulps;
// 1e-13 (≈ 450 ε) leaves room for the conditioning of atan2/sqrt in log
// and for the ≤ 1e-13 relative error of D(θ²) just above the switch
// (lie/series.hpp).  Near π the log axis is read from a square root of
// quantities O(δ²), so there its error is ε/δ-ish: checked via exp(log R)=R.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/geometry/lie/se2.hpp"
#include "nhdiff/geometry/lie/so3.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry::lie;

template class nhdiff::geometry::lie::SO3Element<ceres::Jet<double, 4>>;
template class nhdiff::geometry::lie::SE2Element<ceres::Jet<double, 4>>;
template class nhdiff::geometry::lie::SO3Element<ad::Dual<double>>;
template class nhdiff::geometry::lie::SE2Element<ad::Dual<double>>;

namespace {
constexpr double kPi = 3.141592653589793;
using V3 = Eigen::Vector3d;
using D = ad::Dual<double>;
using V3D = Eigen::Matrix<D, 3, 1>;

V3 random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  V3 v(N(rng), N(rng), N(rng));
  return v / v.norm();
}
const double kAngles[] = {0.0, 1e-9, 1e-5, 3e-3, 0.0999, 0.1, 0.1001, 0.5, 1.7, 3.0, kPi - 1e-3};

/// Column k of d/dε F(ε e_k) at 0 for F: R³ (Dual) → R³ (Dual).
template <class F>
Eigen::Matrix3d jac(const F& f) {
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    V3D e = V3D::Zero();
    e(k) = D(0.0, 1.0);
    const V3D y = f(e);
    for (int i = 0; i < 3; ++i) J(i, k) = y(i).d;
  }
  return J;
}
V3D lift(const V3& v) { return V3D(D(v(0)), D(v(1)), D(v(2))); }
}  // namespace

TEST(SO3Element, ExpLogRoundTrips) {
  std::mt19937_64 rng(11);
  for (double ang : kAngles)
    for (int rep = 0; rep < 5; ++rep) {
      const V3 w = random_axis(rng) * ang;
      const SO3d R = SO3d::exp(w);
      EXPECT_LT(R.defect(), 1e-15 * 10);
      EXPECT_LT((R.log() - w).norm(), 1e-13) << "angle " << ang;  // log∘exp = id below π
      EXPECT_LT((SO3d::exp(R.log()).matrix() - R.matrix()).norm(), 1e-13);  // exp∘log = id
    }
  // Near π (and at π) log is two-valued / ill-conditioned: exp∘log = id.
  for (double d : {1e-4, 1e-8, 0.0})
    for (int rep = 0; rep < 5; ++rep) {
      const V3 w = random_axis(rng) * (kPi - d);
      const SO3d R = SO3d::exp(w);
      const V3 l = R.log();
      EXPECT_LE(l.norm(), kPi + 1e-15);
      EXPECT_LT((SO3d::exp(l).matrix() - R.matrix()).norm(), 1e-12) << "pi - " << d;
      if (d > 0) {
        EXPECT_LT((l - w).norm(), 1e-12 / d + 1e-12) << "pi - " << d;
      }
    }
}

TEST(SO3Element, JacobiansAgainstAD) {
  std::mt19937_64 rng(12);
  for (double ang : kAngles) {
    if (ang > 3.0) continue;  // the log in the relations is taken near 0, fine; J_l⁻¹ fine below π
    const V3 w = random_axis(rng) * ang;
    const SO3Element<D> E = SO3Element<D>::exp(lift(w));
    // J_r: exp(w)⁻¹ exp(w + δ) = exp(J_r δ + O(δ²)).
    const Eigen::Matrix3d Jr = jac(
        [&](const V3D& e) { return (E.inverse() * SO3Element<D>::exp(V3D(lift(w) + e))).log(); });
    const Eigen::Matrix3d Jl = jac(
        [&](const V3D& e) { return (SO3Element<D>::exp(V3D(lift(w) + e)) * E.inverse()).log(); });
    EXPECT_LT((SO3d::right_jacobian(w) - Jr).norm(), 1e-13) << ang;
    EXPECT_LT((SO3d::left_jacobian(w) - Jl).norm(), 1e-13) << ang;
    EXPECT_LT((SO3d::right_jacobian(w) - SO3d::left_jacobian(w).transpose()).norm(), 1e-15);
    EXPECT_LT(
        (SO3d::left_jacobian_inverse(w) * SO3d::left_jacobian(w) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-13);
    EXPECT_LT(
        (SO3d::right_jacobian_inverse(w) * SO3d::right_jacobian(w) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-13);
    // d log at R = exp(w): log(R exp(δ)) = w + J_r⁻¹ δ.
    const Eigen::Matrix3d dlog =
        jac([&](const V3D& e) { return (E * SO3Element<D>::exp(e)).log(); });
    EXPECT_LT((SO3d::right_jacobian_inverse(w) - dlog).norm(), 1e-12) << ang;
  }
}

TEST(SO3Element, SeriesKeepDerivatives) {
  // Second derivative of exp(t ω) at t = 0 is ω̂² (only if the series branch
  // keeps the θ² term): nested duals.
  using DD = ad::Dual<D>;
  const V3 w(0.3, -0.5, 0.8);
  Eigen::Matrix<DD, 3, 1> tw;
  for (int i = 0; i < 3; ++i) tw(i) = DD(D(0.0, w(i)), D(w(i), 0.0));
  const auto R = SO3Element<DD>::exp(tw).matrix();
  const Eigen::Matrix3d W = SO3d::hat(w);
  Eigen::Matrix3d d1, d2;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      d1(i, j) = R(i, j).a.d;
      d2(i, j) = R(i, j).d.d;
    }
  EXPECT_LT((d1 - W).norm(), 1e-15);
  EXPECT_LT((d2 - W * W).norm(), 1e-15);
  // Continuity across the switch points (A, B at x = 1e-2; C, D at x = 1):
  // one ulp apart, the two branches agree to rounding (≤ 4 ε of O(1)).
  for (double xs : {detail::kSeriesTheta2, detail::kSeriesTheta2Long}) {
    const double x0 = std::nextafter(xs, 0.0), x1 = xs;
    EXPECT_NEAR(detail::sinc_x(x0), detail::sinc_x(x1), 1e-15);
    EXPECT_NEAR(detail::cosc_x(x0), detail::cosc_x(x1), 1e-15);
    EXPECT_NEAR(detail::sinc3_x(x0), detail::sinc3_x(x1), 1e-15);
    EXPECT_NEAR(detail::dcoef_x(x0), detail::dcoef_x(x1), 1e-15);
  }
  // Series against 40-digit references (mpmath, closed forms): one ulp of
  // the values (≤ 2.8e-17) plus the Horner rounding, bound 6e-17.
  const double ref[3][3] = {{0.01, 0.08334722552992745749767, 0.16658335317184769318580},
                            {0.3, 0.08375299868230038227928, 0.16418444960729430478266},
                            {0.999, 0.08475468158660720090228, 0.15853696005812259638804}};
  for (const auto& r : ref) {
    EXPECT_NEAR(detail::dcoef_x(r[0]), r[1], 6e-17) << r[0];
    EXPECT_NEAR(detail::sinc3_x(r[0]), r[2], 6e-17) << r[0];
  }
}

TEST(SO3Element, InvariantUnderProducts) {
  // 1e5 products of random rotations: the defect of a product of n exact
  // rotations grows at most like n · c ε; we bound by 1e5 · 10 ε = 2e-10 and
  // expect (random rounding) far less; normalized() restores ≤ 10 ε.
  std::mt19937_64 rng(13);
  std::normal_distribution<double> N(0, 1);
  SO3d R;
  for (int i = 0; i < 100000; ++i) R *= SO3d::exp(V3(N(rng), N(rng), N(rng)));
  EXPECT_LT(R.defect(), 2e-10);
  EXPECT_LT(R.normalized().defect(), 1e-14);
  EXPECT_LT((R.normalized().matrix() - R.matrix()).norm(), 10 * R.defect() + 1e-14);
  EXPECT_THROW(SO3d::from_matrix(2.0 * Eigen::Matrix3d::Identity()), InputError);
  EXPECT_THROW(SO3d::from_matrix(-Eigen::Matrix3d::Identity()), InputError);
  EXPECT_THROW(SO3d::from_quaternion(0, 0, 0, 0), InputError);
}

TEST(SO3Element, QuaternionsAndAdjoint) {
  std::mt19937_64 rng(14);
  // Rotations near each of Shepperd's four branches: identity, π about x, y, z.
  for (int b = 0; b < 4; ++b)
    for (int rep = 0; rep < 5; ++rep) {
      V3 w = 0.3 * random_axis(rng);
      if (b > 0) w(b - 1) += kPi - 0.2;
      const SO3d R = SO3d::exp(w);
      const auto q = R.quaternion();
      EXPECT_GE(q[0], 0.0);
      EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15);
      EXPECT_LT((SO3d::from_quaternion(q[0], q[1], q[2], q[3]).matrix() - R.matrix()).norm(),
                1e-14);
      // Scaled quaternions give the same rotation.
      EXPECT_LT(
          (SO3d::from_quaternion(3 * q[0], 3 * q[1], 3 * q[2], 3 * q[3]).matrix() - R.matrix())
              .norm(),
          1e-14);
      // Ad_R ω = vee(R ω̂ Rᵀ), and R exp(ω) Rᵀ = exp(Ad_R ω).
      const V3 v = random_axis(rng);
      EXPECT_LT(
          (R.Adjoint() * v - SO3d::vee(R.matrix() * SO3d::hat(v) * R.matrix().transpose())).norm(),
          1e-14);
      EXPECT_LT(
          ((R * SO3d::exp(v) * R.inverse()).matrix() - SO3d::exp(R.Adjoint() * v).matrix()).norm(),
          1e-14);
    }
}

TEST(SE2Element, ExpLogJacobians) {
  std::mt19937_64 rng(15);
  std::normal_distribution<double> N(0, 1);
  using S2D = SE2Element<D>;
  for (double ang : kAngles) {
    const V3 xi(N(rng), N(rng), (rng() % 2 ? 1 : -1) * ang);
    const SE2d g = SE2d::exp(xi);
    EXPECT_LT(g.defect(), 1e-15);
    EXPECT_LT((g.log() - xi).norm(), 1e-13) << ang;
    EXPECT_LT((SE2d::exp(g.log()).matrix() - g.matrix()).norm(), 1e-13);
    const S2D E = S2D::exp(lift(xi));
    const Eigen::Matrix3d Jr =
        jac([&](const V3D& e) { return (E.inverse() * S2D::exp(V3D(lift(xi) + e))).log(); });
    const Eigen::Matrix3d Jl =
        jac([&](const V3D& e) { return (S2D::exp(V3D(lift(xi) + e)) * E.inverse()).log(); });
    EXPECT_LT((SE2d::right_jacobian(xi) - Jr).norm(), 1e-13) << ang;
    EXPECT_LT((SE2d::left_jacobian(xi) - Jl).norm(), 1e-13) << ang;
    EXPECT_LT(
        (SE2d::left_jacobian_inverse(xi) * SE2d::left_jacobian(xi) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-13);
    EXPECT_LT(
        (SE2d::right_jacobian_inverse(xi) * SE2d::right_jacobian(xi) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-13);
    // Adjoint: g exp(η) g⁻¹ = exp(Ad_g η); homogeneous matrices agree.
    const V3 eta(N(rng), N(rng), N(rng));
    EXPECT_LT(((g * SE2d::exp(eta) * g.inverse()).matrix() - SE2d::exp(g.Adjoint() * eta).matrix())
                  .norm(),
              1e-13);
    EXPECT_LT(((g * g.inverse()).matrix() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  // Invariant |z| = 1 under 1e5 products (bound as for SO(3)).
  SE2d h;
  for (int i = 0; i < 100000; ++i) h = h * SE2d::exp(V3(0.1 * N(rng), 0.1 * N(rng), N(rng)));
  EXPECT_LT(h.defect(), 2e-10);
  EXPECT_LT(h.normalized().defect(), 1e-15);
}
