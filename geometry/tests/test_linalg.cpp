// nhdiff::linalg: solves and decompositions that keep every derivative.
//
// The regression at the heart of this file: Eigen 3.4's vector triangular
// solve skips a right-hand-side entry whose value is exactly 0, and autodiff
// scalars compare by value, so Eigen drops the derivative of such an entry.
// Each routine of linalg.hpp is checked, for ceres::Jet, Dual and nested
// Dual, against derivatives computed independently in double (the
// closed-form derivative of the operation, or central finite differences),
// at matrices and right-hand sides with exact zeros.
#include <gtest/gtest.h>

#include <random>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/linalg.hpp"

namespace {

using nhdiff::MatX;
using nhdiff::VecX;
using nhdiff::ad::Dual;
using Jet1 = ceres::Jet<double, 1>;
template <class S>
using MatS = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using VecS = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// The reproducer: upper-triangular W, b = (1, 2, 3, 0 + ε).
MatX reproducer_W() {
  MatX W(4, 4);
  W << 6, 1, 1, 0.5, 0, 3, 0.2, 1, 0, 0, 4, 0.3, 0, 0, 0, 5;
  return W;
}

double deriv(const Jet1& x) { return x.v(0); }
double deriv(const Dual<double>& x) { return x.d; }

template <class S>
S with_derivative(double a, double d) {
  if constexpr (std::is_same_v<S, Jet1>) {
    S x(a);
    x.v(0) = d;
    return x;
  } else {
    return S(a, d);
  }
}

template <class S>
class LinalgAD : public ::testing::Test {};
using ADTypes = ::testing::Types<Jet1, Dual<double>>;
TYPED_TEST_SUITE(LinalgAD, ADTypes);

TYPED_TEST(LinalgAD, ReproducerKeepsDerivativeOfZeroEntry) {
  using S = TypeParam;
  const MatX W = reproducer_W();
  MatS<S> Ws = W.cast<S>();
  VecS<S> b(4);
  b << S(1.0), S(2.0), S(3.0), with_derivative<S>(0.0, 1.0);
  // Exact derivative: d(W^{-1} b)/dε = W^{-1} e_4, computed in double.
  const VecX expect = W.inverse() * VecX::Unit(4, 3);
  const VecS<S> xs[] = {
      nhdiff::linalg::solve(Ws, b), nhdiff::linalg::lu_solve(nhdiff::linalg::lu_factor(Ws), b),
      nhdiff::linalg::upper_solve(Ws, b), VecS<S>(nhdiff::linalg::inverse(Ws) * b)};
  for (const auto& x : xs)
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(deriv(x(i)), expect(i), 1e-15) << "row " << i;
  // The printed numbers of the issue, as a second anchor.
  EXPECT_NEAR(deriv(xs[0](0)), -0.0032222222, 1e-9);
  EXPECT_NEAR(deriv(xs[0](1)), -0.0656666667, 1e-9);
  EXPECT_NEAR(deriv(xs[0](2)), -0.015, 1e-12);
  EXPECT_NEAR(deriv(xs[0](3)), 0.2, 1e-12);
}

// A matrix family A(t) = A0 + t A1 and rhs b(t) = b0 + t b1, both with exact
// zeros in A0, A1, b0, b1 (the structure that triggers the Eigen shortcut).
struct Family {
  MatX A0, A1;
  VecX b0, b1;
};

Family sparse_family(int n, std::mt19937_64& rng, bool spd) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution zero(0.4);
  Family f;
  f.A0 = MatX::Zero(n, n);
  f.A1 = MatX::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (!zero(rng)) f.A0(i, j) = u(rng);
      if (!zero(rng)) f.A1(i, j) = u(rng);
    }
  if (spd) {
    f.A0 = (f.A0 * f.A0.transpose()).eval() + MatX::Identity(n, n);
    f.A1 = (f.A1 + f.A1.transpose()).eval();
    f.A1(0, n - 1) = f.A1(n - 1, 0) = 0.0;  // keep an exact zero off the diagonal
  } else {
    f.A0 += 3.0 * MatX::Identity(n, n);  // well conditioned
  }
  f.b0 = VecX::Zero(n);
  f.b1 = VecX::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 1) f.b0(i) = u(rng);  // even rows: value exactly 0 ...
    f.b1(i) = u(rng);                  // ... with a non-zero derivative
  }
  return f;
}

template <class S>
MatS<S> lift(const MatX& a, const MatX& d) {
  MatS<S> out(a.rows(), a.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) out(i, j) = with_derivative<S>(a(i, j), d(i, j));
  return out;
}

TYPED_TEST(LinalgAD, EveryRoutineDifferentiatesExactlyAtSparsePoints) {
  using S = TypeParam;
  std::mt19937_64 rng(20261217);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 6;
    for (bool spd : {false, true}) {
      const Family f = sparse_family(n, rng, spd);
      const MatS<S> A = lift<S>(f.A0, f.A1);
      const MatS<S> b = lift<S>(f.b0, f.b1);
      const MatX Ai = f.A0.inverse();
      // Closed-form derivatives of the operations, in double.
      const VecX x0 = Ai * f.b0;
      const VecX dx = Ai * (f.b1 - f.A1 * x0);  // d(A^{-1}b)
      const MatX dAi = -Ai * f.A1 * Ai;         // d(A^{-1})
      const double det0 = f.A0.determinant();
      const double ddet = det0 * (Ai * f.A1).trace();  // Jacobi's formula
      // Rounding of an n ≤ 7, condition ≲ 1e2 elimination: 1e-12 is ~5000 ulp.
      const double tol = 1e-12;
      auto check_vec = [&](const MatS<S>& got, const VecX& v, const VecX& d, const char* what) {
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(nhdiff::ad::value(got(i, 0)), v(i), tol) << what << " value " << i;
          EXPECT_NEAR(deriv(got(i, 0)), d(i), tol) << what << " derivative " << i;
        }
      };
      check_vec(nhdiff::linalg::solve(A, b), x0, dx, "solve");
      const MatS<S> inv = nhdiff::linalg::inverse(A);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) EXPECT_NEAR(deriv(inv(i, j)), dAi(i, j), tol) << "inverse";
      EXPECT_NEAR(deriv(nhdiff::linalg::determinant(A)), ddet, tol * (1 + std::abs(ddet)));
      if (spd) {
        check_vec(nhdiff::linalg::spd_solve(A, b), x0, dx, "spd_solve");
        const MatS<S> sinv = nhdiff::linalg::spd_inverse(A);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            EXPECT_NEAR(deriv(sinv(i, j)), dAi(i, j), tol) << "spd_inverse";
            EXPECT_EQ(nhdiff::ad::value(sinv(i, j)), nhdiff::ad::value(sinv(j, i)));
          }
        // d sqrt(det) = ½ sqrt(det) tr(A^{-1} A1).
        const double dsq = 0.5 * std::sqrt(det0) * (Ai * f.A1).trace();
        EXPECT_NEAR(deriv(nhdiff::linalg::spd_sqrt_determinant(A)), dsq, tol * (1 + std::abs(dsq)));
        // L Lᵀ = A including derivatives.
        const MatS<S> L = nhdiff::linalg::cholesky(A);
        const MatS<S> R = L * L.transpose() - A;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            EXPECT_NEAR(nhdiff::ad::value(R(i, j)), 0.0, tol);
            EXPECT_NEAR(deriv(R(i, j)), 0.0, tol);
          }
        // Triangular solves against the closed form with the factor L(t).
        const MatX L0 = f.A0.llt().matrixL();
        MatX dL(n, n);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) dL(i, j) = deriv(L(i, j));
        const MatX L0i = L0.inverse();
        const VecX y0 = L0i * f.b0;
        check_vec(nhdiff::linalg::lower_solve(L, b), y0, L0i * (f.b1 - dL * y0), "lower_solve");
      }
    }
  }
}

TEST(LinalgNested, SecondDerivativeOfSolveMatchesFiniteDifferences) {
  // x(t) = A(t)^{-1} b(t) with A(t) = A0 + t A1, b(t) = b0 + t b1 + t² b2:
  // second derivative by Dual<Dual<double>> against central differences of
  // the first derivative computed in double (closed form).
  std::mt19937_64 rng(7);
  const Family f = sparse_family(5, rng, true);
  VecX b2 = VecX::Zero(5);
  b2(0) = 0.7;
  using DD = Dual<Dual<double>>;
  auto first = [&](double t) {
    const MatX A = f.A0 + t * f.A1;
    const VecX x = A.inverse() * (f.b0 + t * f.b1 + t * t * b2);
    return VecX(A.inverse() * (f.b1 + 2 * t * b2 - f.A1 * x));
  };
  const double h = 1e-5;
  const VecX fd2 = (first(h) - first(-h)) / (2 * h);
  for (int which = 0; which < 2; ++which) {
    MatS<DD> A(5, 5);
    VecS<DD> b(5);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j)
        A(i, j) = DD(Dual<double>(f.A0(i, j), f.A1(i, j)), Dual<double>(f.A1(i, j), 0.0));
      b(i) = DD(Dual<double>(f.b0(i), f.b1(i)), Dual<double>(f.b1(i), 2 * b2(i)));
    }
    const VecS<DD> x = which == 0 ? VecS<DD>(nhdiff::linalg::solve(A, b))
                                  : VecS<DD>(nhdiff::linalg::spd_solve(A, b));
    // Central difference error ~ h² |x''''| ≈ 1e-10 here; rounding ~ 1e-16/h = 1e-11.
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(x(i).d.d, fd2(i), 1e-8) << "row " << i;
  }
}

TEST(LinalgFixed, FixedSizeMatricesAndSingularFlag) {
  Eigen::Matrix<Jet1, 3, 3> A;
  A << Jet1(2.0), Jet1(0.0), Jet1(0.0), Jet1(0.0), Jet1(3.0), Jet1(0.0), Jet1(0.0), Jet1(0.0),
      Jet1(4.0);
  Eigen::Matrix<Jet1, 3, 1> b(Jet1(0.0), Jet1(0.0), Jet1(0.0));
  b(1).v(0) = 1.0;
  const Eigen::Matrix<Jet1, 3, 1> x = nhdiff::linalg::spd_solve(A, b);
  EXPECT_DOUBLE_EQ(x(1).v(0), 1.0 / 3.0);
  EXPECT_FALSE(nhdiff::linalg::lu_factor(A).singular);
  MatX Z = MatX::Zero(2, 2);
  Z(0, 0) = 1.0;
  EXPECT_TRUE(nhdiff::linalg::lu_factor(Z).singular);
  // A singular matrix is not hidden: the solution is not finite.
  EXPECT_FALSE(nhdiff::linalg::solve(Z, VecX::Ones(2)).allFinite());
}

}  // namespace
