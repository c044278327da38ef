// Riemannian metric machinery: AD derivatives vs finite differences,
// metric compatibility, torsion-freeness, curvature of known spaces,
// Laplace–Beltrami eigenfunctions on S², Riemann symmetries and both Bianchi
// identities, validation errors naming the point.
#include <gtest/gtest.h>

#include <string>

#include "fd.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry;
using nhdiff::test::fd_jacobian;
using nhdiff::test::kFdTol;
using nhdiff::test::rel_err;

namespace {
// Algebraic identities among O(1) quantities made with μ⁻¹ (κ ≤ 20) from at
// most n³ ≤ 216 products: rounding ≤ n³κε ≈ 1e-12.
constexpr double kAlg = 1e-12;

VecX flatten(const Tensor3<double>& T) {
  const int n = T.dim();
  VecX v(n * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) v((i * n + j) * n + k) = T(i, j, k);
  return v;
}
}  // namespace

TEST(Metric, DerivativesChristoffelRiemannMatchFiniteDifferences) {
  std::mt19937_64 rng(21);
  for (int n = 2; n <= 6; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    for (int t = 0; t < 3; ++t) {
      VecX q = random_point(n, rng);
      // ∂_k μ_ij vs FD of μ.
      Tensor3<double> d = metric_derivatives(g, q);
      MatX Jmu = fd_jacobian(
          [&](const VecX& p) {
            MatX m = g(p);
            return VecX(Eigen::Map<VecX>(m.data(), n * n));
          },
          q);
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) EXPECT_NEAR(d(k, i, j), Jmu(j * n + i, k), kFdTol);
      // Christoffel from FD metric derivatives by the defining formula.
      Tensor3<double> G = christoffel(g, q);
      MatX mi = g(q).inverse();
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            double s = 0;
            for (int l = 0; l < n; ++l)
              s += 0.5 * mi(i, l) * (Jmu(k * n + l, j) + Jmu(j * n + l, k) - Jmu(k * n + j, l));
            EXPECT_NEAR(G(i, j, k), s, kFdTol);
          }
      // Riemann with ∂Γ by FD of the AD Christoffel symbols.
      MatX dG = fd_jacobian([&](const VecX& p) { return flatten(christoffel(g, p)); }, q);
      Tensor4<double> R = riemann(g, q);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k)
            for (int l = 0; l < n; ++l) {
              double r = dG((i * n + l) * n + j, k) - dG((i * n + k) * n + j, l);
              for (int m = 0; m < n; ++m) r += G(i, k, m) * G(m, l, j) - G(i, l, m) * G(m, k, j);
              EXPECT_NEAR(R(i, j, k, l), r, kFdTol);
            }
    }
  }
}

TEST(Metric, GradientDivergenceLaplacianCovariantDerivativeMatchFD) {
  std::mt19937_64 rng(22);
  for (int n = 2; n <= 5; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    RandomVectorField X = RandomVectorField::sample(n, rng), Y = RandomVectorField::sample(n, rng);
    auto f = [](const auto& q) {
      using std::sin;
      auto s = sin(q(0)) * q(q.size() - 1);
      for (int i = 0; i < q.size(); ++i) s += 0.3 * q(i) * q(i) * (i + 1);
      return s;
    };
    auto fv = [&](const VecX& p) {
      VecX o(1);
      o(0) = f(p);
      return o;
    };
    for (int t = 0; t < 3; ++t) {
      VecX q = random_point(n, rng);
      MatX mi = g(q).inverse();
      // grad f = μ⁻¹ df with df by FD.
      VecX gr = gradient(g, f, q);
      VecX df = fd_jacobian(fv, q).row(0).transpose();
      EXPECT_LT(rel_err(gr, mi * df), kFdTol);
      // div X = (det μ)^{-1/2} ∂_i((det μ)^{1/2} X^i), the divergence
      // theorem form, by FD (independent of the Γ^j_ji formula used).
      auto sqrtdetX = [&](const VecX& p) { return VecX(std::sqrt(g(p).determinant()) * X(p)); };
      MatX JdX = fd_jacobian(sqrtdetX, q);
      const double div_fd = JdX.trace() / std::sqrt(g(q).determinant());
      EXPECT_NEAR(divergence(g, X, q), div_fd, kFdTol * (1 + std::abs(div_fd)));
      // Δf = div grad f with the divergence by FD of √det μ · grad f.
      auto sg = [&](const VecX& p) {
        return VecX(std::sqrt(g(p).determinant()) * gradient(g, f, p));
      };
      const double lap_fd = fd_jacobian(sg, q).trace() / std::sqrt(g(q).determinant());
      EXPECT_NEAR(laplace_beltrami(g, f, q), lap_fd, kFdTol * (1 + std::abs(lap_fd)));
      // ∇_X Y = DY·X + Γ(X, Y) with DY by FD.
      MatX DY = fd_jacobian([&](const VecX& p) { return Y(p); }, q);
      VecX ref = DY * X(q) + contract(christoffel(g, q), VecX(X(q)), VecX(Y(q)));
      EXPECT_LT(rel_err(covariant_derivative(g, X, Y, q), ref), kFdTol);
    }
  }
}

TEST(Metric, LeviCivitaIsMetricCompatibleAndTorsionFree) {
  std::mt19937_64 rng(23);
  for (int n = 2; n <= 6; ++n)
    for (int t = 0; t < 10; ++t) {
      RandomMetric g = RandomMetric::sample(n, rng);
      VecX q = random_point(n, rng);
      MatX mu = g(q);
      Tensor3<double> d = metric_derivatives(g, q), G = christoffel(g, q);
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            // (∇_k μ)_ij = ∂_k μ_ij − Γ^l_ki μ_lj − Γ^l_kj μ_il = 0
            double nab = d(k, i, j);
            for (int l = 0; l < n; ++l) nab -= G(l, k, i) * mu(l, j) + G(l, k, j) * mu(i, l);
            EXPECT_NEAR(nab, 0.0, kAlg);
            EXPECT_EQ(G(k, i, j), G(k, j, i));  // torsion-free
          }
      // ∇ of vector fields is torsion-free: ∇_X Y − ∇_Y X = [X, Y].
      RandomVectorField X = RandomVectorField::sample(n, rng),
                        Y = RandomVectorField::sample(n, rng);
      MatX DX = ad::jacobian(X, q), DY = ad::jacobian(Y, q);
      VecX bracket = DY * X(q) - DX * Y(q);
      VecX tors = covariant_derivative(g, X, Y, q) - covariant_derivative(g, Y, X, q) - bracket;
      EXPECT_LT(tors.cwiseAbs().maxCoeff(), kAlg * (1 + bracket.cwiseAbs().maxCoeff()));
    }
}

TEST(Metric, RiemannSymmetriesAndBianchi) {
  std::mt19937_64 rng(24);
  for (int n = 2; n <= 4; ++n)
    for (int t = 0; t < 3; ++t) {
      RandomMetric g = RandomMetric::sample(n, rng);
      VecX q = random_point(n, rng);
      MatX mu = g(q);
      Tensor4<double> R = riemann(g, q);
      Tensor3<double> G = christoffel(g, q);
      auto low = [&](int a, int j, int k, int l) {
        double s = 0;
        for (int i = 0; i < n; ++i) s += mu(a, i) * R(i, j, k, l);
        return s;
      };
      // ∂_m R^i_jkl by AD (third derivatives of μ through Dual nesting).
      std::vector<Tensor4<double>> dR;
      for (int m = 0; m < n; ++m) {
        Tensor4<ad::Dual<double>> Rm = riemann(g, ad::seed(q, m));
        Tensor4<double> t4(n);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
              for (int l = 0; l < n; ++l) t4(i, j, k, l) = Rm(i, j, k, l).d;
        dR.push_back(t4);
      }
      auto nablaR = [&](int m, int i, int j, int k, int l) {
        double s = dR[m](i, j, k, l);
        for (int p = 0; p < n; ++p)
          s += G(i, m, p) * R(p, j, k, l) - G(p, m, j) * R(i, p, k, l) -
               G(p, m, k) * R(i, j, p, l) - G(p, m, l) * R(i, j, k, p);
        return s;
      };
      // Curvature of O(1) metrics with O(1) frequencies: entries O(1-10);
      // tolerance 1e-11 = 10·kAlg for the extra derivative level.
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k)
            for (int l = 0; l < n; ++l) {
              EXPECT_NEAR(R(i, j, k, l), -R(i, j, l, k), 1e-11);
              EXPECT_NEAR(low(i, j, k, l), -low(j, i, k, l), 1e-11);
              EXPECT_NEAR(low(i, j, k, l), low(k, l, i, j), 1e-11);
              EXPECT_NEAR(R(i, j, k, l) + R(i, k, l, j) + R(i, l, j, k), 0.0,
                          1e-11);          // 1st Bianchi
              for (int m = 0; m < n; ++m)  // 2nd Bianchi
                EXPECT_NEAR(nablaR(m, i, j, k, l) + nablaR(k, i, j, l, m) + nablaR(l, i, j, m, k),
                            0.0, 1e-10);
            }
      MatX Ric = ricci(g, q);
      EXPECT_LT((Ric - Ric.transpose()).cwiseAbs().maxCoeff(), 1e-11);
    }
}

TEST(Metric, KnownCurvatures) {
  std::mt19937_64 rng(25);
  // Round S² in both stereographic charts: K = 1, scalar curvature 2;
  // hyperbolic half-plane K = −1.  Exact values, rounding of O(1) terms.
  for (int pole : {+1, -1}) {
    SphereStereographic s{pole};
    for (int t = 0; t < 10; ++t) {
      VecX u = random_point(2, rng, 2.0);
      VecX X = random_vector(2, rng), Y = random_vector(2, rng);
      EXPECT_NEAR(sectional_curvature(s, u, X, Y), 1.0, 1e-12);
      EXPECT_NEAR(scalar_curvature(s, u), 2.0, 1e-12);
    }
  }
  HyperbolicHalfPlane h;
  for (int t = 0; t < 10; ++t) {
    VecX q = random_point(2, rng, 1.0);
    q(1) = 0.2 + std::abs(q(1)) * 2;
    VecX X = random_vector(2, rng), Y = random_vector(2, rng);
    EXPECT_NEAR(sectional_curvature(h, q, X, Y), -1.0, 1e-12);
    EXPECT_NEAR(scalar_curvature(h, q), -2.0, 1e-12);
  }
  // Flat space: Riemann identically zero.
  EuclideanMetric e{3};
  Tensor4<double> R = riemann(e, VecX(VecX::Ones(3)));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(R(i, 0, 1, 2), 0.0);
}

TEST(Metric, SphereLaplacianEigenfunctions) {
  // Δz = −2z, Δx = −2x on the unit sphere (degree-1 spherical harmonics),
  // in both charts; O(1) quantities, tolerance 1e-12.
  std::mt19937_64 rng(26);
  for (int pole : {+1, -1}) {
    SphereStereographic s{pole};
    for (int c = 0; c < 3; ++c) {
      auto f = [&](const auto& u) { return s.embed(u)(c); };
      for (int t = 0; t < 10; ++t) {
        VecX u = random_point(2, rng, 1.5);
        EXPECT_NEAR(laplace_beltrami(s, f, u), -2.0 * f(u), 1e-12);
      }
    }
    // Degree 2: Δ(xy) = −6xy.
    auto f2 = [&](const auto& u) {
      auto X = s.embed(u);
      return X(0) * X(1);
    };
    VecX u = random_point(2, rng, 1.0);
    EXPECT_NEAR(laplace_beltrami(s, f2, u), -6.0 * f2(u), 1e-12);
  }
}

namespace {
struct Singular {
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> m(2, 2);
    m << q(0) * q(0), q(0), q(0), S(1.0);  // det = 0
    return m;
  }
};
struct NonSymmetric {
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> m(2, 2);
    m << S(2.0), q(0), S(0.0), S(2.0);
    return m;
  }
};
}  // namespace

TEST(Metric, ValidationErrorsNameThePoint) {
  VecX q(2);
  q << 0.75, -0.5;
  try {
    christoffel(Singular{}, q);
    FAIL() << "singular metric accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(0.75, -0.5)"), std::string::npos) << e.what();
  }
  try {
    metric_matrix(NonSymmetric{}, q);
    FAIL() << "non-symmetric metric accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("symmetric"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(0.75, -0.5)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(metric_matrix(EuclideanMetric{3}, q), InputError);  // wrong dimension
}
