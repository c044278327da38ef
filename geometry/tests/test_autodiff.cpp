// AD core: Dual and Jet against analytic derivatives and finite differences,
// nesting (second derivatives), agreement of Jet and Dual drivers, AD
// through Eigen's inverse and LLT.
#include <gtest/gtest.h>

#include <cmath>

#include "fd.hpp"
#include "nhdiff/geometry/autodiff.hpp"

using namespace nhdiff;
using nhdiff::test::fd_jacobian;
using nhdiff::test::kFdTol;
using nhdiff::test::rel_err;

namespace {
// A smooth R^3 → R^3 map exercising every elementary function of Dual.
struct TestMap {
  template <class S>
  Vec<S> operator()(const Vec<S>& x) const {
    using std::acos;
    using std::asin;
    using std::atan;
    using std::atan2;
    using std::cos;
    using std::cosh;
    using std::exp;
    using std::log;
    using std::pow;
    using std::sin;
    using std::sinh;
    using std::sqrt;
    using std::tan;
    using std::tanh;
    Vec<S> y(3);
    y(0) = sin(x(0)) * exp(0.3 * x(1)) + sqrt(2.0 + x(2) * x(2)) - log(3.0 + cos(x(1)));
    y(1) = tan(0.3 * x(0)) / (1.5 + tanh(x(2))) + atan(x(1)) * cosh(0.2 * x(0)) +
           atan2(x(1), 2.0 + x(0) * x(0)) + pow(2.0 + x(0) * x(0), 1.5);
    y(2) = asin(0.3 * sin(x(2))) + acos(0.2 * cos(x(0) * x(1))) + sinh(0.5 * x(1)) * x(2);
    return y;
  }
};
}  // namespace

TEST(Autodiff, DualJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  TestMap f;
  for (int t = 0; t < 20; ++t) {
    VecX x(3);
    for (int i = 0; i < 3; ++i) x(i) = U(rng);
    MatX J = ad::jacobian(f, x);
    MatX Jfd = fd_jacobian([&](const VecX& y) { return f(y); }, x);
    EXPECT_LT(rel_err(J, Jfd), kFdTol);
  }
}

TEST(Autodiff, JetAndDualJacobiansAgree) {
  // Same arithmetic in different orders: agreement to a few ulp of O(1)
  // entries; 1e-14 allows for the longer expressions.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(-1, 1);
  TestMap f;
  // A 10-dimensional input so that jacobian_jet needs two Jet chunks.
  auto g = [&](const auto& x) {
    using S = typename std::decay_t<decltype(x)>::Scalar;
    Vec<S> out(6);
    Vec<S> a = x.head(3), b = x.segment(3, 3);
    Vec<S> fa = f(a), fb = f(b);
    for (int i = 0; i < 3; ++i) {
      out(i) = fa(i) * x(6 + i % 4);
      out(3 + i) = fb(i) + x(9) * x(6);
    }
    return out;
  };
  for (int t = 0; t < 10; ++t) {
    VecX x(10);
    for (int i = 0; i < 10; ++i) x(i) = U(rng);
    MatX Jd = ad::jacobian(g, x);
    MatX Jj = ad::jacobian_jet(g, x);
    EXPECT_LT(rel_err(Jj, Jd), 1e-14);
    MatX Jfd = fd_jacobian([&](const VecX& y) { return g(y); }, x);
    EXPECT_LT(rel_err(Jd, Jfd), kFdTol);
  }
}

TEST(Autodiff, NestedDualGivesHessian) {
  // f(x) = sin(x0 x1) + exp(x1) x2²: Hessian by Dual<Dual<double>> vs FD of
  // the AD gradient.
  auto f = [](const auto& x) {
    using std::exp;
    using std::sin;
    return sin(x(0) * x(1)) + exp(x(1)) * x(2) * x(2);
  };
  auto grad = [&](const auto& x) { return ad::gradient(f, x); };
  VecX x(3);
  x << 0.3, -0.7, 1.1;
  MatX H = ad::jacobian(grad, x);
  MatX Hfd = fd_jacobian([&](const VecX& y) { return grad(y); }, x);
  EXPECT_LT(rel_err(H, Hfd), kFdTol);
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  // Analytic entry ∂²f/∂x0∂x1 = cos(x0x1) − x0x1 sin(x0x1).
  const double p = x(0) * x(1);
  EXPECT_NEAR(H(0, 1), std::cos(p) - p * std::sin(p), 1e-15);
}

TEST(Autodiff, DualOverJetAndThroughInverseAndLLT) {
  // d/dt of A(t)^{-1} = −A⁻¹ A' A⁻¹; d/dt log det A = tr(A⁻¹A'), via LLT.
  MatX A0(3, 3), A1(3, 3);
  A0 << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2;
  A1 << 0.3, 0.1, 0, 0.1, -0.2, 0.4, 0, 0.4, 0.1;
  using D = ad::Dual<double>;
  Mat<D> A(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) = D(A0(i, j), A1(i, j));
  Mat<D> Ai = A.inverse();
  MatX dAi(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) dAi(i, j) = Ai(i, j).d;
  MatX ref = -A0.inverse() * A1 * A0.inverse();
  EXPECT_LT((dAi - ref).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::LLT<Mat<D>> llt(A);
  Mat<D> L = llt.matrixL();
  D logdet(0.0);
  for (int i = 0; i < 3; ++i) logdet += 2.0 * log(L(i, i));
  EXPECT_NEAR(logdet.d, (A0.inverse() * A1).trace(), 1e-14);
  // Dual over Jet: mixed second derivative of x·y² is 2y.
  using J = ad::Jet;
  J x(1.5, 0), y(0.7, 1);
  ad::Dual<J> xd(x, J(1.0)), yd(y, J(0.0));
  ad::Dual<J> z = xd * yd * yd;
  EXPECT_NEAR(z.d.v(1), 2 * 0.7, 1e-15);
  EXPECT_DOUBLE_EQ(ad::value(z), 1.5 * 0.49);
}
