// Derivatives that pass through linear solves, at structured points: exact
// zeros in velocities, coordinates and metric entries.  Eigen's vector
// triangular solves skip zero-valued right-hand-side entries and so drop
// autodiff derivatives there (geometry/linalg.hpp explains); these tests
// pin the geometry and mechanics objects at such points against closed forms,
// against finite differences, and against the same point moved by 1e-9.
//
// The main example is the non-holonomic particle (systems/nh_particle.hpp,
// f(y) = y), a system built only from a metric, a connection and generators:
// Q = R³ ∋ (x, y, z), μ = dx² + dy² + dz²,
// constraint ż = y ẋ, G = R translating z.  Its closed forms (derived by
// hand, see below) are
//   hl ∂x = ∂x + y ∂z, hl ∂y = ∂y,  μ0 = (1 + y²) dx² + dy²,
//   β = −y/(1 + y²) dy,  b = μ0^{-1}β = −y/(1 + y²) ∂y,
//   div_σ X(x, u) = −β(u) = y u_y/(1 + y²),  N = (1 + y²)^{−1/2},
//   Gaussian curvature of μ0: K = −1/(1 + y²)².
// The constrained generator on Q: with the μ-orthonormal frame of D,
// X1 = (∂x + y∂z)/√(1+y²), X2 = ∂y, one has ∇_{X_a}X_a = 0 (μ is flat and
// X1's coefficients depend on y only, which X1 does not move), so
//   A f = ½ [(f_xx + 2y f_xz + y² f_zz)/(1 + y²) + f_yy].
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {

// The same constraint as annihilating forms, for constrained_diffusion.hpp.
struct ParticleForms {
  int dim() const { return 3; }
  int rank_codim() const { return 1; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> a(1, 3);
    a << -q(1), S(0.0), S(1.0);
    return a;
  }
};
struct Euclid3 {
  int dim() const { return 3; }
  template <class S>
  Mat<S> operator()(const Vec<S>&) const {
    return Mat<S>::Identity(3, 3);
  }
};

VecX v2(double a, double b) { return (VecX(2) << a, b).finished(); }
VecX v3(double a, double b, double c) { return (VecX(3) << a, b, c).finished(); }
VecX v4(double a, double b, double c, double d) { return (VecX(4) << a, b, c, d).finished(); }

const double kYs[] = {-1.0, 0.0, 0.5, 2.0};
const double kXs[] = {0.0, 0.3};

// The closed forms are O(1) expressions evaluated through AD of a few
// hundred flops: 1e-12 is rounding with a wide margin.  Moving the point by
// 1e-9 changes every quantity here by at most |∂/∂u| · 1e-9 ≤ 1e-9, so the
// structured and perturbed values must agree to 1e-8 (the bar).
constexpr double kExact = 1e-12;
constexpr double kMoved = 1e-8;

TEST(StructuredPoints, ParticleSasakiDivergenceAtZeroVelocityComponents) {
  auto m = make_nh_particle_model();
  for (double x : kXs)
    for (double y : kYs) {
      const double exact = y / (1 + y * y);
      EXPECT_NEAR(m->sasaki_divergence(v4(x, y, 0.0, 1.0)), exact, kExact) << "y = " << y;
      EXPECT_NEAR(m->sasaki_divergence(v4(x, y, 0.0, 1.0)),
                  m->sasaki_divergence(v4(x, y, 1e-9, 1.0)), kMoved);
      EXPECT_NEAR(m->sasaki_divergence(v4(x, y, 1.0, 0.0)), 0.0, kExact);
      EXPECT_NEAR(m->sasaki_divergence(v4(x, y, 0.0, 0.0)), 0.0, kExact);
    }
}

TEST(StructuredPoints, ParticleBetaByBothRoutesAndDrift) {
  // f(y) = a y + ε sin y; β = −f f′/(1 + f²) dy, b = μ0^{-1}β (g^{yy} = 1).
  for (const auto& [a, eps] : {std::pair{1.0, 0.0}, std::pair{0.0, 0.8}, std::pair{0.5, 0.3}}) {
    auto m = make_nh_particle_model(a, eps);
    for (double x : kXs)
      for (double y : {-1.0, 0.0, 0.5, 2.0, M_PI / 2, M_PI}) {
        const double f = a * y + eps * std::sin(y), fp = a + eps * std::cos(y);
        const VecX expect = v2(0.0, -f * fp / (1 + f * f));
        const VecX x0 = v2(x, y);
        EXPECT_LT((m->beta(x0) - expect).norm(), kExact) << "e:beta2 route, y = " << y;
        EXPECT_LT((m->beta_by_divergence(x0) - expect).norm(), kExact) << "e:beta1, y = " << y;
        EXPECT_LT((m->drift(x0) - expect).norm(), kExact) << "b (e:AM), y = " << y;
        EXPECT_LT((m->drift_from_beta(x0) - expect).norm(), kExact) << "mu0^{-1} beta, y = " << y;
        EXPECT_LT(m->dbeta(x0).norm(), kExact) << "beta is closed";
      }
  }
}

TEST(StructuredPoints, ParticleDensityDivergenceVanishes) {
  // N = exp(F), F the line integral of β from x0: div_σ(N X) = 0 everywhere
  // (prop:pm).  The 20-point Gauss rule integrates the analytic β on an O(1)
  // segment to ~1e-15 relative, so 1e-11 is rounding of the AD chain.
  auto m = make_nh_particle_model();
  for (const VecX& base : {v2(0.0, 0.0), v2(0.3, 0.5)})
    for (double x : kXs)
      for (double y : kYs)
        for (const VecX& u : {v2(0.0, 1.0), v2(1.0, 0.0), v2(0.0, 0.0), v2(0.7, -0.2)}) {
          const VecX z = v4(x, y, u(0), u(1));
          EXPECT_NEAR(m->density_divergence(z, base), 0.0, 1e-11) << "z = " << z.transpose();
        }
}

// μ0 of the particle with f(y) = y, as a metric on the base.
struct Mu0 {
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> g = Mat<S>::Zero(2, 2);
    g(0, 0) = S(1.0) + q(1) * q(1);
    g(1, 1) = S(1.0);
    return g;
  }
};

TEST(StructuredPoints, ReducedMetricChristoffelAndCurvature) {
  auto m = make_nh_particle_model();
  for (double x : kXs)
    for (double y : kYs) {
      const VecX p = v2(x, y);
      const MatX mu0 = m->reduced_metric_base(p);
      EXPECT_NEAR(mu0(0, 0), 1 + y * y, kExact);
      EXPECT_NEAR(mu0(0, 1), 0.0, kExact);
      EXPECT_NEAR(mu0(1, 1), 1.0, kExact);
      const Tensor3<double> G = m->christoffel_base(p);
      // Γ^y_xx = −y, Γ^x_xy = Γ^x_yx = y/(1+y²), the others 0.
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          for (int k = 0; k < 2; ++k) {
            double e = 0.0;
            if (i == 1 && j == 0 && k == 0) e = -y;
            if (i == 0 && j + k == 1) e = y / (1 + y * y);
            EXPECT_NEAR(G(i, j, k), e, kExact) << i << j << k;
          }
    }
  // Curvature goes through derivatives of μ0^{-1}, i.e. a solve on Dual.
  for (double y : kYs) {
    const VecX p = v2(0.0, y);
    const double K = geometry::sectional_curvature(Mu0{}, p, v2(1.0, 0.0), v2(0.0, 1.0));
    EXPECT_NEAR(K, -1.0 / ((1 + y * y) * (1 + y * y)), kExact) << "y = " << y;
    const double Km =
        geometry::sectional_curvature(Mu0{}, v2(1e-9, y + 1e-9), v2(1.0, 0.0), v2(0.0, 1.0));
    EXPECT_NEAR(K, Km, kMoved);
  }
}

// A 3-D metric with exact zero off-diagonal entries and entries that vanish
// on the coordinate axes.  Christoffel symbols and the Riemann tensor at
// axis points against central finite differences of the double routines:
// Γ from FD of μ (step h = 1e-5, error ~h²|μ'''| + ε/h ≈ 1e-10) and R from FD
// of Γ (same step, error ≈ 1e-9 relative to O(1) entries).
struct AxisMetric {
  int dim() const { return 3; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    Mat<S> g = Mat<S>::Zero(3, 3);
    g(0, 0) = S(1.0) + q(1) * q(1);
    g(1, 1) = S(2.0) + sin(q(0)) * q(2);
    g(2, 2) = S(1.5) + q(0) * q(1) * cos(q(2));
    g(0, 2) = g(2, 0) = S(0.3) * q(1);  // zero on the plane y = 0
    return g;
  }
};

TEST(StructuredPoints, ChristoffelAndRiemannOnCoordinateAxes) {
  const AxisMetric g;
  const double h = 1e-5;
  auto fd_gamma = [&](const VecX& q) {  // Γ^i_jk from FD of μ, in double
    Tensor3<double> dmu(3);
    for (int k = 0; k < 3; ++k) {
      VecX a = q, b = q;
      a(k) += h;
      b(k) -= h;
      const MatX d = (g(a) - g(b)) / (2 * h);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) dmu(k, i, j) = d(i, j);
    }
    const MatX mi = g(q).inverse();
    Tensor3<double> G(3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          double s = 0;
          for (int l = 0; l < 3; ++l)
            s += 0.5 * mi(i, l) * (dmu(j, l, k) + dmu(k, l, j) - dmu(l, j, k));
          G(i, j, k) = s;
        }
    return G;
  };
  for (const VecX& q :
       {v3(0, 0, 0), v3(0.4, 0, 0), v3(0, 0.5, 0), v3(0, 0, -0.7), v3(0.2, 0, 0.3)}) {
    const Tensor3<double> G = geometry::christoffel(g, q);
    const Tensor3<double> Gfd = fd_gamma(q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(G(i, j, k), Gfd(i, j, k), 1e-8);
    // R^i_jkl = ∂_k Γ^i_lj − ∂_l Γ^i_kj + Γ^i_km Γ^m_lj − Γ^i_lm Γ^m_kj, with
    // ∂Γ by FD of the AD Christoffel symbols (a different code path from the
    // Dual-through-inverse that riemann() uses).
    std::vector<Tensor3<double>> dG;
    for (int k = 0; k < 3; ++k) {
      VecX a = q, b = q;
      a(k) += h;
      b(k) -= h;
      Tensor3<double> Ga = geometry::christoffel(g, a), Gb = geometry::christoffel(g, b);
      Tensor3<double> d(3);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int l = 0; l < 3; ++l) d(i, j, l) = (Ga(i, j, l) - Gb(i, j, l)) / (2 * h);
      dG.push_back(d);
    }
    const Tensor4<double> R = geometry::riemann(g, q);
    const Tensor4<double> Rm = geometry::riemann(g, VecX(q.array() + 1e-9));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) {
            double e = dG[k](i, l, j) - dG[l](i, k, j);
            for (int mm = 0; mm < 3; ++mm)
              e += G(i, k, mm) * G(mm, l, j) - G(i, l, mm) * G(mm, k, j);
            EXPECT_NEAR(R(i, j, k, l), e, 1e-7) << "R^" << i << "_" << j << k << l;
            EXPECT_NEAR(R(i, j, k, l), Rm(i, j, k, l), kMoved);
          }
  }
}

TEST(StructuredPoints, ConstrainedGeneratorOfTheParticle) {
  // Test function with non-zero second derivatives in every direction used.
  auto f = [](const auto& q) {
    using std::cos;
    using std::sin;
    return sin(q(0)) * cos(q(2)) + q(1) * q(1) * q(1) + q(0) * q(1) * q(2) + q(2) * q(2);
  };
  auto exact = [](const VecX& q) {
    const double x = q(0), y = q(1), z = q(2);
    const double fxx = -std::sin(x) * std::cos(z), fzz = -std::sin(x) * std::cos(z) + 2.0;
    const double fxz = -std::cos(x) * std::sin(z) + y, fyy = 6 * y;
    return 0.5 * ((fxx + 2 * y * fxz + y * y * fzz) / (1 + y * y) + fyy);
  };
  const Euclid3 g;
  const ParticleForms alpha;
  const MatX R = MatX::Identity(3, 3);
  MatX Rrot(3, 3);  // a second frame field (rotation about the z axis by 0.5)
  Rrot << std::cos(0.5), -std::sin(0.5), 0, std::sin(0.5), std::cos(0.5), 0, 0, 0, 1;
  for (const VecX& q : {v3(0, 0, 0), v3(0.3, 0, 0), v3(0, 0.5, 0), v3(0, 0, 0.7), v3(0.3, -1, 0)}) {
    const double e = exact(q);
    EXPECT_NEAR(constrained_generator_paper(g, alpha, f, q, R), e, 1e-11) << q.transpose();
    EXPECT_NEAR(constrained_generator_paper(g, alpha, f, q, Rrot), e, 1e-11) << q.transpose();
    EXPECT_NEAR(constrained_generator_hessian(g, alpha, f, q, Rrot), e, 1e-11) << q.transpose();
    EXPECT_NEAR(constrained_generator_paper(g, alpha, f, q, R),
                constrained_generator_paper(g, alpha, f, VecX(q.array() + 1e-9), R), kMoved);
  }
}

}  // namespace
