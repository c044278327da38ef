// Checks of the Section 4 claims on constrained Brownian motion of a
// general non-holonomic system: `e:nabla-nh`, `cor:nh-diff`,
// `prop:Gamma-nh`, `e:equ`, `e:Pi-Pi`.  Test systems: random non-constant,
// non-diagonal metrics on R^n (n = 3, 4) with k = n − 2 or 1 random
// non-integrable constraint forms.
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "condition_number.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/finite_difference.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using geometry::RandomMetric;
using namespace nhdiff::mechanics;

/// k one-forms α_a = dq^{n−k+a} − Σ_{j<n−k} c_aj sin(κ_aj·q + φ_aj) dq^j:
/// full rank everywhere (identity block), not integrable for generic c.
struct RandomForms {
  int n = 0, k = 0;
  MatX c, phi;
  std::vector<VecX> kappa;
  int dim() const { return n; }
  int rank_codim() const { return k; }
  static RandomForms sample(int n, int k, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> ph(0, 6.283185307179586);
    RandomForms f;
    f.n = n;
    f.k = k;
    f.c.resize(k, n - k);
    f.phi.resize(k, n - k);
    for (int a = 0; a < k; ++a)
      for (int j = 0; j < n - k; ++j) {
        f.c(a, j) = 0.8 * sampling::normal(rng);
        f.phi(a, j) = ph(rng);
        VecX kk = sampling::normal_vector(rng, n);
        f.kappa.push_back(kk);
      }
    return f;
  }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::sin;
    Mat<S> a = Mat<S>::Zero(k, n);
    for (int r = 0; r < k; ++r) {
      a(r, n - k + r) = S(1.0);
      for (int j = 0; j < n - k; ++j) {
        const VecX& kk = kappa[static_cast<size_t>(r) * (n - k) + j];
        S arg = S(phi(r, j));
        for (int l = 0; l < n; ++l) arg += kk(l) * q(l);
        a(r, j) = -c(r, j) * sin(arg);
      }
    }
    return a;
  }
};

/// Smooth test function f(q) = Σ_i a_i sin(b_i·q + c_i).
struct TestFunction {
  std::vector<VecX> b;
  VecX a, c;
  static TestFunction sample(int n, std::mt19937_64& rng) {
    TestFunction f;
    f.a.resize(3);
    f.c.resize(3);
    for (int i = 0; i < 3; ++i) {
      f.a(i) = sampling::normal(rng);
      f.c(i) = sampling::normal(rng);
      VecX bb = 0.8 * sampling::normal_vector(rng, n);
      f.b.push_back(bb);
    }
    return f;
  }
  template <class S>
  S operator()(const Vec<S>& q) const {
    using std::sin;
    S s(0.0);
    for (int i = 0; i < 3; ++i) s += a(i) * sin(b[i].dot(q.template cast<S>()) + c(i));
    return s;
  }
};

struct Sample {
  RandomMetric g;
  RandomForms alpha;
  VecX q;
};

Sample draw(std::mt19937_64& rng, int idx) {
  const int n = idx % 2 ? 4 : 3;
  const int k = idx % 4 == 3 ? 2 : 1;
  Sample s{RandomMetric::sample(n, rng), RandomForms::sample(n, k, rng), VecX(n)};
  s.q = sampling::normal_vector(rng, n);
  return s;
}

MatX random_rotation(int n, std::mt19937_64& rng) { return geometry::random_orthogonal(n, rng); }

// ---- independent ingredients (no Π, no library Christoffel symbols) --------

/// κ of the solves inside Π = I − μ^{-1}αᵀ(αμ^{-1}αᵀ)^{-1}α at q:
/// cond(μ) · cond(αμ^{-1}αᵀ).
double projection_kappa(const Sample& s, const VecX& q) {
  const MatX mu = geometry::metric_matrix(s.g, q);
  const MatX a = s.alpha(q);
  return condition_number(mu) * condition_number(MatX(a * mu.inverse() * a.transpose()));
}

/// The explicit frame of D = ker α, built from the forms alone: α's last k
/// columns are the identity, so E_j = e_j − Σ_a α_a(e_j) e_{n−k+a}
/// (j < r = n − k) satisfies α(E_j) = 0 and the E_j are independent.
template <class S>
Mat<S> d_frame(const RandomForms& al, const Vec<S>& q) {
  const int n = al.n, k = al.k, r = n - k;
  const Mat<S> a = al(q);
  Mat<S> E = Mat<S>::Zero(n, r);
  for (int j = 0; j < r; ++j) {
    E(j, j) = S(1.0);
    for (int b = 0; b < k; ++b) E(r + b, j) = -a(b, j);
  }
  return E;
}

/// Central-difference step of the finite-difference routes below (an
/// algorithm parameter: near ε^{1/3}, where truncation h² and rounding ε/h
/// balance for O(1) data).
constexpr double kFdStep = 1e-5;

/// Jacobian of a vector field F (double) by central differences of step h.
template <class F>
MatX fd_jacobian(const F& field, const VecX& q, double h) {
  const int n = static_cast<int>(q.size());
  MatX J(field(q).size(), n);
  for (int l = 0; l < n; ++l) {
    VecX e = VecX::Unit(n, l) * h;
    J.col(l) = (field(VecX(q + e)) - field(VecX(q - e))) / (2 * h);
  }
  return J;
}

/// Christoffel symbols by the Koszul formula from central differences of the
/// metric matrix (verify/finite_difference.hpp; not the library's AD
/// christoffel).  G[i](j, k) = Γ^i_jk.
std::vector<MatX> fd_christoffel(const RandomMetric& g, const VecX& q, double h) {
  return christoffel_fd([&](const VecX& p) { return MatX(geometry::metric_matrix(g, p)); }, q, h);
}

/// Koszul formula by central differences of step h:
///   2μ(∇_X Y, Z) = X μ(Y,Z) + Y μ(X,Z) − Z μ(X,Y) + μ([X,Y],Z) − μ([X,Z],Y) − μ([Y,Z],X),
/// with [A,B] = DB·A − DA·B from difference Jacobians and the directional
/// derivatives as differences along the field's value at q.  Only the
/// metric matrix and the fields are evaluated (in double).
template <class FX, class FY, class FZ>
double koszul(const RandomMetric& g, const FX& X, const FY& Y, const FZ& Z, const VecX& q,
              double h) {
  auto mu = [&](const VecX& p) { return MatX(geometry::metric_matrix(g, p)); };
  auto pair = [&](const auto& A, const auto& B) {
    return [&, A, B](const VecX& p) { return VecX(A(p)).dot(mu(p) * VecX(B(p))); };
  };
  auto along = [&](const auto& phi, const VecX& v) {
    return (phi(VecX(q + h * v)) - phi(VecX(q - h * v))) / (2 * h);
  };
  const VecX x = X(q), y = Y(q), z = Z(q);
  const MatX m = mu(q);
  const MatX JX = fd_jacobian(X, q, h), JY = fd_jacobian(Y, q, h), JZ = fd_jacobian(Z, q, h);
  const VecX XY = JY * x - JX * y, XZ = JZ * x - JX * z, YZ = JZ * y - JY * z;
  const double twice = along(pair(Y, Z), x) + along(pair(X, Z), y) - along(pair(X, Y), z) +
                       XY.dot(m * z) - XZ.dot(m * y) - YZ.dot(m * x);
  return 0.5 * twice;
}

// ---- e:nabla-nh ------------------------------------------------------------
// Independent evidence: ∇^nh_X Y (Y a section of D) is characterised by
//   (a) ∇^nh_X Y ∈ D, i.e. α(∇^nh_X Y) = 0, and
//   (b) μ(∇^nh_X Y, Z) = μ(∇_X Y, Z) for every Z ∈ D
// (∇^nh = Π∇ with Π μ-orthogonal).  The n numbers Λ(v) = (μ(v, E_j), α_a(v))
// determine v, so Λ(∇^nh_X Y) is compared with (K_j, 0), K_j the right side
// of (b) for Z = E_j by the Koszul formula from finite differences of the
// metric and the fields — no Π, no AD, no library Christoffel symbols.  Y is
// built on the explicit frame E of D (Y = Σ_j z_j E_j), not with Π.
Result check_nabla_nh(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  const double h = kFdStep;
  auto res_k = Extremum::max("|Lambda(nabla^nh_X Y) - (Koszul, 0)|");
  auto trunc = Extremum::max("step-doubling change of the Koszul values");
  auto fscale = Extremum::max("size of the differenced values");
  auto res_c = Extremum::max("|nabla^nh_X Y - Pi nabla_X Y| / (1 + |nabla_X Y|)");
  auto kappa = Extremum::max("cond(mu) cond(alpha mu^-1 alpha^T)");
  auto miss_lc = Extremum::max("Levi-Civita nabla_X Y (no projection)");
  auto miss_eu = Extremum::max("Euclidean projection of nabla_X Y");
  auto miss_sg = Extremum::max("nabla_X Y + (nabla_X Pi) Y (sign flipped)");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    const int n = s.g.dim(), r = n - s.alpha.rank_codim();
    auto X = geometry::RandomVectorField::sample(n, rng);
    auto Z = geometry::RandomVectorField::sample(n, rng);
    auto Y = [&](const auto& p) {  // a section of D on the explicit frame
      using S = typename std::decay_t<decltype(p)>::Scalar;
      const Vec<S> zc = Z(p);
      return Vec<S>(d_frame(s.alpha, p) * Vec<S>(zc.head(r)));
    };
    auto Xf = [&](const auto& p) { return X(p); };
    const VecX lib = nonholonomic_connection(s.g, s.alpha, Xf, Y, s.q);
    const VecX lc = geometry::covariant_derivative(s.g, Xf, Y, s.q);
    const MatX P = orthogonal_projection(s.g, s.alpha, s.q);
    res_c.add((lib - P * lc).norm() / (1 + lc.norm()));
    kappa.add(projection_kappa(s, s.q));
    // Λ(v) = (μ(v, E_j))_j ⊕ α(v) and its independent target (K_j, 0).
    const MatX mu = geometry::metric_matrix(s.g, s.q), al = s.alpha(s.q), E = d_frame(s.alpha, s.q);
    auto Lambda = [&](const VecX& v) {
      VecX out(n);
      out.head(r) = E.transpose() * (mu * v);
      out.tail(n - r) = al * v;
      return out;
    };
    VecX target = VecX::Zero(n), target2 = VecX::Zero(n);
    for (int j = 0; j < r; ++j) {
      auto Ej = [&](const VecX& p) { return VecX(d_frame(s.alpha, p).col(j)); };
      auto Xd = [&](const VecX& p) { return VecX(X(p)); };
      auto Yd = [&](const VecX& p) { return VecX(Y(p)); };
      target(j) = koszul(s.g, Xd, Yd, Ej, s.q, h);
      target2(j) = koszul(s.g, Xd, Yd, Ej, s.q, 2 * h);
    }
    res_k.add(max_abs(Lambda(lib) - target));
    trunc.add(max_abs(target2 - target));
    // Differenced values: products μ(A, B) of two fields and the fields
    // themselves paired with μ: bounded by |μ| (|X||Y| + |X||E| + |Y||E|).
    const double ex = VecX(X(s.q)).norm(), ey = VecX(Y(s.q)).norm(), ee = E.norm();
    fscale.add(mu.norm() * (ex * ey + ex * ee + ey * ee));
    // Plausible mistakes, judged by the same Λ against the same target.
    const MatX Pe = MatX::Identity(n, n) - al.transpose() * (al * al.transpose()).inverse() * al;
    miss_lc.add(max_abs(Lambda(lc) - target));
    miss_eu.add(max_abs(Lambda(VecX(Pe * lc)) - target));
    miss_sg.add(max_abs(Lambda(VecX(2 * lc - lib)) - target));
  }
  // Central differences are O(h²) accurate; the truncation constant is
  // measured by step doubling, |K(2h) − K(h)| ≈ 3 C h², so D = that / (3h²).
  const tol::Tol tol_fd = tol::finite_difference(2, h, double(trunc) / (3 * h * h), fscale);
  // Π∇ and ∇ − (∇Π) agree for Y ∈ D by algebra; their rounding is that of
  // the two solves inside Π (n ≤ 4), with κ measured.
  const tol::Tol tol_c = tol::algebraic(4, kappa);
  Checks c;
  std::ostringstream ev;
  ev << "Lambda(v) = (mu(v, E_j), alpha(v)) with E_j the explicit frame of D; targets (Koszul by "
        "central "
        "differences of mu and the fields, 0); max |Lambda difference| over samples (step doubling "
        "change "
     << trunc << ", differenced values up to " << fscale << ")";
  c.evidence("defining properties: in D and mu-pairing with D = Koszul (finite differences)",
             Method::finite_differences, res_k, tol_fd, ev.str());
  c.consistency(
      "nabla^nh_X Y = Pi nabla_X Y for Y in D", res_c, tol_c,
      "holds by algebra of the coded formula nabla - (nabla Pi), both sides through the library's "
      "Christoffel symbols and Pi");
  c.power("Levi-Civita nabla_X Y (projection dropped) rejected", miss_lc, tol_fd,
          "leaves D: alpha(nabla_X Y) != 0");
  c.power("Euclidean projection of nabla_X Y rejected", miss_eu, tol_fd,
          "in D but the mu-pairing with D is wrong");
  c.power("sign of (nabla_X Pi) Y flipped rejected", miss_sg, tol_fd, "nabla_X Y + (nabla_X Pi) Y");
  std::ostringstream os;
  os << N
     << " random (μ, D, X, Y = Σ_j z_j E_j on the explicit frame of D) in dims 3–4 with 1–2 "
        "constraints, "
     << ctx.seed_line() << "; central-difference step h = " << h;
  c.printed_as("defining properties: in D and mu-pairing with D = Koszul (finite differences)");
  return c.result(os.str());
}

// ---- prop:Gamma-nh (identity part) and cor:nh-diff ------------------------
struct GeneratorForms {
  double paper_R1, paper_R2, hessian, frame_bundle, nh_hessian, naive;
};

/// The generator of constrained BM at s.q on f in all its forms.
GeneratorForms generator_forms(const Sample& s, const TestFunction& f, std::mt19937_64& rng) {
  const int n = s.g.dim();
  MatX R1 = MatX::Identity(n, n), R2 = random_rotation(n, rng);
  GeneratorForms out{};
  out.paper_R1 = constrained_generator_paper(s.g, s.alpha, f, s.q, R1);
  out.paper_R2 = constrained_generator_paper(s.g, s.alpha, f, s.q, R2);
  MatX u = orthonormal_frame_field(s.g, s.q, R2);
  out.hessian = constrained_generator_hessian(s.g, s.alpha, f, s.q, u);
  MatX e = geometry::random_frame(s.g, s.q, rng);
  out.frame_bundle =
      constrained_generator_frame_bundle(s.g, s.alpha, f, geometry::frame_join<double>(s.q, e));
  // ½ Σ_a Hess^nh f(u_a, u_a) with u_a an orthonormal frame field of D:
  // Gram–Schmidt of Π∂_1, …, Π∂_r (r = n − k).
  const int r = n - s.alpha.rank_codim();
  auto ua = [&](const auto& p, int a) {
    using S = typename std::decay_t<decltype(p)>::Scalar;
    using std::sqrt;
    Mat<S> P = orthogonal_projection(s.g, s.alpha, p);
    Mat<S> mu = geometry::metric_matrix(s.g, p);
    Mat<S> U = P.leftCols(r);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < i; ++j)
        U.col(i) -= Vec<S>(U.col(j)).dot(mu * Vec<S>(U.col(i))) * U.col(j);
      U.col(i) /= sqrt(Vec<S>(U.col(i)).dot(mu * Vec<S>(U.col(i))));
    }
    return Vec<S>(U.col(a));
  };
  double nh = 0;
  for (int a = 0; a < r; ++a) {
    auto field = [&](const auto& p) { return ua(p, a); };
    auto uf = [&](const auto& p) {
      return field(p).dot(ad::gradient([&](const auto& z) { return f(z); }, p));
    };
    VecX u0 = field(s.q);
    VecX df = ad::gradient([&](const auto& z) { return f(z); }, s.q);
    VecX nab = nonholonomic_connection(s.g, s.alpha, field, field, s.q);
    nh += 0.5 * (u0.dot(ad::gradient(uf, s.q)) - nab.dot(df));
  }
  out.nh_hessian = nh;
  // A wrong alternative for the power test: the same second-order part
  // without the first-order correction −½ΣΠ∇_{Πu_i}u_i.
  double naive = 0;
  for (int i = 0; i < n; ++i) {
    auto Pu = [&](const auto& p) {
      using S = typename std::decay_t<decltype(p)>::Scalar;
      Mat<S> uu = orthonormal_frame_field(s.g, p, R1);
      return Vec<S>(orthogonal_projection(s.g, s.alpha, p) * Vec<S>(uu.col(i)));
    };
    auto Puf = [&](const auto& p) {
      return Pu(p).dot(ad::gradient([&](const auto& z) { return f(z); }, p));
    };
    naive += 0.5 * Pu(s.q).dot(ad::gradient(Puf, s.q));
  }
  out.naive = naive;
  return out;
}

Result check_cor_nh_diff(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("nh Hessian vs Hessian form residual");
  auto naive = Extremum::max("form without the first-order correction vs Hessian form");
  auto kappa = Extremum::max("cond(mu) cond(alpha mu^-1 alpha^T)");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    TestFunction f = TestFunction::sample(s.g.dim(), rng);
    GeneratorForms gf = generator_forms(s, f, rng);
    res.add(std::abs(gf.nh_hessian - gf.hessian) / (1 + std::abs(gf.hessian)));
    naive.add(std::abs(gf.naive - gf.hessian) / (1 + std::abs(gf.hessian)));
    kappa.add(projection_kappa(s, s.q));
  }
  // Both sides are AD (exact up to rounding) through the two solves inside
  // Π (n ≤ 4): the solves' backward error n³κε dominates, κ measured.
  const tol::Tol tol_id = tol::algebraic(4, kappa);
  Checks c;
  c.evidence("½Σ_a Hess^nh f(u_a,u_a) = frame-free generator", Method::other_formula, res, tol_id,
             "left: Gram–Schmidt frame u_a of D and ∇^nh (nonholonomic_connection); right: "
             "½Σ[Hess f(Πu_i,Πu_i) + df((∇_{Πu_i}Π)u_i)] in an orthonormal basis of T_qQ; relative "
             "to 1+|A f|");
  c.power("purely second-order form without −½ΣΠ∇_{Πu_i}u_i rejected", naive, tol_id,
          "½Σ(Πu_i)(Πu_i)f: the first-order correction dropped");
  std::ostringstream os;
  os << N << " random (μ, D, f) in dims 3–4, " << ctx.seed_line()
     << ": generator of constrained BM vs ½Σ_a Hess^nh f(u_a,u_a) (u_a orthonormal frame field of "
        "D), purely "
        "second order w.r.t. ∇^nh";
  c.printed_as("½Σ_a Hess^nh f(u_a,u_a) = frame-free generator");
  return c.result(os.str());
}

// Frame-bundle Monte Carlo for prop:Gamma-nh.
//
// y(t) = (f(ρΓ_t) − f(q) − Z_t)/t with Z a mean-zero control variate, at
// t = T/4, T/2, T, on three Heun discretisations of the same Brownian path
// (h/2 fine, h and 2h by coarsened members).  E y(t) = A f + a t + b t² +
// c h + d h² + …: Richardson in t, R = 2y(T/4) − y(T/2), removes a t and
// leaves −b T²/8; Richardson in h, E = 2R_fine − R_coarse, removes c h.
// Remainders from the third level of each (the standard Richardson error
// estimate): R' = 2y(T/2) − y(T) = A − b T²/2, so R's t-remainder is
// (R' − R)/3; E' = 2R_coarse − R_coarsest has 4× E's d h² term, so E's
// h-remainder is (E' − E)/3.
struct McOut {
  double estimate, se;       // E = 2R_fine − R_coarse
  double t_bias, t_bias_se;  // mean of R' − R on the fine path
  double h_bias, h_bias_se;  // mean of E' − E = 3R_coarse − R_coarsest − 2R_fine
  bool alive;                // every path reached T
};

McOut frame_bundle_monte_carlo(const Sample& s, const TestFunction& f, const MatX& e0, double T,
                               int steps, int paths, std::uint64_t seed, FiniteCheck& fin) {
  const int n = s.g.dim();
  VecX x0 = geometry::frame_join<double>(s.q, e0);
  auto fields = [&](const VecX& x) {
    geometry::Frame<double> fr = geometry::frame_split(x);
    MatX P = orthogonal_projection(s.g, s.alpha, fr.q);
    Tensor3<double> G = geometry::christoffel(s.g, fr.q);
    MatX F(x.size(), n);
    for (int i = 0; i < n; ++i) {
      VecX w = P * fr.e.col(i);
      MatX de = -(geometry::contract_first(G, w) * fr.e);
      F.col(i) = geometry::frame_join<double>(w, de);
    }
    return F;
  };
  const MatX F0 = fields(x0);
  // Control variate with mean zero: the Stratonovich–Taylor terms of
  // f(ρΓ_t) − f(q) up to second order, Σ L_i f W_i + ½ Σ_ij L_iL_j f (W_iW_j − δ_ij t)
  // + ½ Σ_{i<j} [L_i, L_j] f · 2·Area_ij, all coefficients at x₀ (L_i = Π_F L_i,
  // f∘ρ), leaving a remainder of variance O(t³).
  VecX df0 = ad::gradient([&](const auto& z) { return f(z); }, s.q);
  VecX c0 = F0.topRows(n).transpose() * df0;
  const MatX LL = constrained_frame_second_derivatives(s.g, s.alpha, f, x0);
  auto control = [&](const VecX& W, const MatX& area, double t) {
    double z = c0.dot(W);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        z += 0.5 * LL(i, j) * (W(i) * W(j) - (i == j ? t : 0.0));
        if (i < j) z += (LL(i, j) - LL(j, i)) * area(i, j);
      }
    return z;
  };
  // The frame-bundle SDE δΓ = Σ_i Π_F L_i(Γ) ∘ δW^i (drift 0, Stratonovich,
  // general noise) as an engine System, fine (2·steps) and coarse (steps,
  // coarsen 2: the summed increments of the same path) Heun members.
  stochastic::System sys;
  sys.name = "constrained frame-bundle BM";
  sys.dim = static_cast<int>(x0.size());
  sys.noise_dim = n;
  sys.noise_class = stochastic::NoiseClass::general;
  sys.calculus = stochastic::Calculus::stratonovich;
  sys.drift = [](double, const VecX& x, VecX& out) { out = VecX::Zero(x.size()); };
  sys.noise = [&fields](double, const VecX& x, MatX& out) { out = fields(x); };
  const int fine = 2 * steps;
  const double f0 = f(s.q);
  const double t_lev[2] = {T / 4, T / 2};
  const double eps_t = 1e-9 * T;  // grid points are sums of equal steps: exact to rounding
  // Path integrals.  Fine member: acc = (W (n), Lévy area (n×n, column-major),
  // f(ρΓ_t) and the control z_t at t = T/4, T/2 (4 entries, recorded when
  // the step ending there is taken)).  Coarse member: f(ρΓ_t) at T/4, T/2.
  const int nW = n, nA = n * n, snap = nW + nA;
  auto fine_integral = [&, n, nW, snap](double t, double h, const VecX&,
                                        const stochastic::Increment& inc, const VecX& after,
                                        VecX& acc) {
    Eigen::Map<MatX> area(acc.data() + nW, n, n);
    const VecX W = acc.head(n);
    area += 0.5 * (W * inc.dW.transpose() - inc.dW * W.transpose());
    acc.head(n) += inc.dW;
    for (int lev = 0; lev < 2; ++lev)
      if (std::abs(t + h - t_lev[lev]) <= eps_t) {
        acc(snap + 2 * lev) = f(VecX(after.head(n)));
        acc(snap + 2 * lev + 1) = control(VecX(acc.head(n)), MatX(area), t_lev[lev]);
      }
  };
  auto coarse_integral = [&, n](double t, double h, const VecX&, const stochastic::Increment&,
                                const VecX& after, VecX& acc) {
    for (int lev = 0; lev < 2; ++lev)
      if (std::abs(t + h - t_lev[lev]) <= eps_t) acc(lev) = f(VecX(after.head(n)));
  };
  auto heun = stochastic::make_scheme("euler-heun");
  stochastic::CoupledMember mf{sys, *heun, x0}, mc{sys, *heun, x0, 2}, mcc{sys, *heun, x0, 4};
  mf.integral_dim = snap + 4;
  mf.integral = fine_integral;
  mc.integral_dim = 2;
  mc.integral = coarse_integral;
  mcc.integral_dim = 2;  // T/4 and T/2 are points of its grid: steps is a multiple of 4
  mcc.integral = coarse_integral;
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = fine;
  o.t_end = T;
  o.seed = seed;
  o.threads = 1;
  // y(t) = (f(ρΓ_t) − f(q) − z_t)/t at t = T/4, T/2, T (fine) and T/4, T/2
  // (coarse and coarsest, same z); observables E = 2R_fine − R_coarse,
  // R'_fine − R_fine and E' − E, with R = 2y(T/4) − y(T/2), R' = 2y(T/2) − y(T).
  const auto observe = [&, n, nW, snap](double, const std::vector<VecX>& x,
                                        const std::vector<VecX>& a, VecX& y) {
    const VecX& af = a[0];
    const MatX area = Eigen::Map<const MatX>(af.data() + nW, n, n);
    const double zT = control(VecX(af.head(n)), area, T);
    double yf[3], yc[2], ycc[2];
    for (int lev = 0; lev < 2; ++lev) {
      yf[lev] = (af(snap + 2 * lev) - f0 - af(snap + 2 * lev + 1)) / t_lev[lev];
      yc[lev] = (a[1](lev) - f0 - af(snap + 2 * lev + 1)) / t_lev[lev];
      ycc[lev] = (a[2](lev) - f0 - af(snap + 2 * lev + 1)) / t_lev[lev];
    }
    yf[2] = (f(VecX(x[0].head(n))) - f0 - zT) / T;
    const double Rf = 2 * yf[0] - yf[1], Rf2 = 2 * yf[1] - yf[2], Rc = 2 * yc[0] - yc[1],
                 Rcc = 2 * ycc[0] - ycc[1];
    y.resize(3);
    y << 2 * Rf - Rc, Rf2 - Rf, 3 * Rc - Rcc - 2 * Rf;
  };
  if (steps % 2 != 0)
    throw std::logic_error("frame_bundle_monte_carlo: steps must be even (coarsest member)");
  const stochastic::EnsembleResult r =
      stochastic::run_coupled_ensemble({mf, mc, mcc}, observe, 3, o);
  McOut out{};
  out.estimate = fin.pass(r.mean(0, 0));
  out.se = fin.pass(r.stderr_(0, 0));
  out.t_bias = fin.pass(r.mean(0, 1));
  out.t_bias_se = fin.pass(r.stderr_(0, 1));
  out.h_bias = fin.pass(r.mean(0, 2));
  out.h_bias_se = fin.pass(r.stderr_(0, 2));
  out.alive = r.survivors.back() == paths;
  if (!out.alive) out.estimate = fin.pass(std::numeric_limits<double>::quiet_NaN());
  return out;
}

Result check_gamma_nh(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = ctx.quick ? 40 : 100;
  auto r_frames = Extremum::max("paper form in two frames");
  auto r_hess = Extremum::max("paper form vs Hessian form");
  auto r_fb = Extremum::max("frame-bundle generator vs Hessian form");
  auto kappa = Extremum::max("cond(mu) cond(alpha mu^-1 alpha^T)");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    TestFunction f = TestFunction::sample(s.g.dim(), rng);
    GeneratorForms gf = generator_forms(s, f, rng);
    const double sc = 1 + std::abs(gf.hessian);
    r_frames.add(std::abs(gf.paper_R1 - gf.paper_R2) / sc);
    r_hess.add(std::abs(gf.paper_R1 - gf.hessian) / sc);
    r_fb.add(std::abs(gf.frame_bundle - gf.hessian) / sc);
    kappa.add(projection_kappa(s, s.q));
  }
  // AD through the solves of Π (n ≤ 4): n³κε with κ measured (cor:nh-diff).
  const tol::Tol tol_id = tol::algebraic(4, kappa);
  // Simulation on the frame bundle at one random system/point/frame.
  // Among 12 seeded candidates take the one where the first-order term
  // −½ΣΠ∇_{Πu_i}u_i is largest, so that the power test is sharp.
  Sample s = draw(rng, 1);
  TestFunction f = TestFunction::sample(s.g.dim(), rng);
  GeneratorForms gf = generator_forms(s, f, rng);
  for (int c = 0; c < 12; ++c) {
    Sample s2 = draw(rng, c);
    TestFunction f2 = TestFunction::sample(s2.g.dim(), rng);
    GeneratorForms g2 = generator_forms(s2, f2, rng);
    if (std::abs(g2.hessian - g2.naive) > std::abs(gf.hessian - gf.naive)) {
      s = s2;
      f = f2;
      gf = g2;
    }
  }
  MatX e0 = geometry::random_frame(s.g, s.q, rng);
  const int paths = ctx.quick ? 8000 : 40000;
  const double T = 0.04;
  const int steps = 8;
  FiniteCheck fin("Monte Carlo means and standard errors of A f");
  McOut mc = frame_bundle_monte_carlo(s, f, e0, T, steps, paths, ctx.seed ^ 0x5a5a, fin);
  // Bias budget, measured on the same paths (McOut): the t-remainder of the
  // extrapolation is (R' − R)/3 and its h-remainder (E' − E)/3, each with two
  // of its own paired standard errors.
  const double bias =
      (std::abs(mc.t_bias) + 2 * mc.t_bias_se) / 3 + (std::abs(mc.h_bias) + 2 * mc.h_bias_se) / 3;
  const double k = tol::kSigma;  // two-sided 4σ: false-failure probability 6e-5
  const double target = gf.hessian;
  const double wrong_gap = std::abs(mc.estimate - gf.naive);
  Checks c;
  c.evidence("paper's form in a second frame", Method::other_formula, r_frames, tol_id,
             "two unrelated orthonormal frame fields (identity and a random rotation); relative to "
             "1+|A f|");
  c.evidence("paper's form = frame-free Hessian form", Method::other_formula, r_hess, tol_id,
             "relative to 1+|A f|");
  c.evidence("frame-bundle generator ½Σ(Π_F L_i)² = Hessian form", Method::other_formula, r_fb,
             tol_id, "second derivatives along the frame-bundle fields by AD; relative to 1+|A f|");
  std::ostringstream mt;
  mt << "Stratonovich Heun on (q, e), T = " << T << ", " << steps / 2 << ", " << steps << " and "
     << 2 * steps << " steps on the same Brownian paths, " << paths << " paths, seed "
     << (ctx.seed ^ 0x5a5a)
     << ", mean-zero control variate from the Stratonovich–Taylor terms to second order incl. Lévy "
        "areas, Richardson in t (levels T/4, T/2) and in h ("
     << 2 * steps << " and " << steps
     << " steps); bias budget from the third level of each, (R' − R)/3 with R' − R = " << mc.t_bias
     << " ± " << mc.t_bias_se << " and (E' − E)/3 with E' − E = " << mc.h_bias << " ± "
     << mc.h_bias_se << " (each with 2 of its paired standard errors)";
  c.evidence_stat("frame-bundle Monte Carlo of A f", Method::monte_carlo, mc.estimate, target,
                  mc.se, k, bias, mt.str());
  // Power: the wrong alternative lies beyond 3 acceptance bands (the rule
  // by which a printed form is rejected, checks.hpp).
  std::ostringstream pw;
  pw << "the form without −½ΣΠ∇_{Πu_i}u_i gives " << gf.naive << "; required gap > 3 × (kσ + bias)";
  c.guard("every path reached T", mc.alive, std::to_string(paths) + " paths started");
  c.power("purely second-order form rejected by the simulation", wrong_gap, 3 * (k * mc.se + bias),
          pw.str());
  std::ostringstream os;
  os << "identities at " << N << " random (μ, D, f, frame) in dims 3–4, " << ctx.seed_line()
     << "; frame-bundle simulation at the candidate (of 12 seeded) with the largest first-order "
        "term";
  c.printed_as("paper's form = frame-free Hessian form");
  c.printed_as("frame-bundle Monte Carlo of A f");
  return c.result(os.str());
}

// ---- e:equ ---------------------------------------------------------------
// Independent evidence: S^DF(u, w) = hl^ω_u(Π u w), rebuilt from the metric
// and the explicit frame E of D alone — Π_E = E(EᵀμE)^{-1}Eᵀμ (the
// μ-orthogonal projection onto span E, no α-formula) and the vertical part
// −Γ(Π_E u w)·u with Γ by central differences of μ — at (u, k w), pushed by
// the right action (δq, δe) ↦ (δq, δe·k), against the library's S^DF at u·k.
VecX independent_sdf(const Sample& s, const MatX& e, const VecX& w, double h) {
  const int n = s.g.dim();
  const MatX mu = geometry::metric_matrix(s.g, s.q), E = d_frame(s.alpha, s.q);
  const MatX PE = E * (E.transpose() * mu * E).inverse() * E.transpose() * mu;
  const VecX v = PE * (e * w);
  const std::vector<MatX> G = fd_christoffel(s.g, s.q, h);
  MatX Gv = MatX::Zero(n, n);  // Gv(i, l) = Γ^i_kl v^k
  for (int i = 0; i < n; ++i) Gv.row(i) = v.transpose() * G[i];
  return geometry::frame_join<double>(v, MatX(-(Gv * e)));
}

Result check_equ(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  const double h = kFdStep;
  auto res = Extremum::max("|S^DF(u k, w) - [independent S^DF(u, k w)] k| / (1+|S|)");
  auto trunc = Extremum::max("step-doubling change of the independent S^DF / (1+|S|)");
  auto fscale = Extremum::max("cond(mu) |v| |e| / (1+|S|)");
  auto res_c = Extremum::max("|S^DF(u k, w) - S^DF(u, k w) k| / (1+|S|) (library both sides)");
  auto miss_side = Extremum::max("wrong side: k^T for k");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    const int n = s.g.dim();
    MatX e = geometry::random_frame(s.g, s.q, rng);
    MatX k = geometry::random_orthogonal(n, rng);
    if (t % 2) k.col(0) *= -1;  // include reflections: K = O(d)
    VecX w = sampling::normal_vector(rng, n);
    VecX x = geometry::frame_join<double>(s.q, e);
    VecX xk = geometry::frame_join<double>(s.q, MatX(e * k));
    // S(u·k, w') and S(u, k w')·k, the latter pushed by the right action.
    VecX lhs = VecX::Zero(x.size()), rhs0 = VecX::Zero(x.size());
    VecX kw = k * w;
    for (int i = 0; i < n; ++i) {
      lhs += constrained_frame_field(s.g, s.alpha, xk, i) * w(i);
      rhs0 += constrained_frame_field(s.g, s.alpha, x, i) * kw(i);
    }
    auto push = [&](const VecX& xi, const MatX& kk) {
      geometry::Frame<double> d = geometry::frame_split(xi);
      return geometry::frame_join<double>(d.q, MatX(d.e * kk));
    };
    const double sc = 1 + lhs.norm();
    res_c.add((lhs - push(rhs0, k)).norm() / sc);
    const VecX ind = independent_sdf(s, e, kw, h), ind2 = independent_sdf(s, e, kw, 2 * h);
    res.add((lhs - push(ind, k)).norm() / sc);
    trunc.add((ind2 - ind).norm() / sc);
    const MatX mu = geometry::metric_matrix(s.g, s.q);
    fscale.add(condition_number(mu) * (e * kw).norm() * e.norm() / sc);
    miss_side.add((lhs - push(independent_sdf(s, e, VecX(k.transpose() * w), h), k)).norm() / sc);
  }
  // Γ by central differences: O(h²) truncation, constant measured by step
  // doubling (|Γ(2h) − Γ(h)| ≈ 3 C h²); rounding |μ|ε/h amplified by μ^{-1}
  // and the contraction with v and e (the cond(μ)|v||e| scale).
  const tol::Tol tol_fd = tol::finite_difference(2, h, double(trunc) / (3 * h * h), fscale);
  Checks c;
  c.evidence(
      "S^DF(u k, w) = S^DF(u, k w)·k against an independent S^DF", Method::finite_differences, res,
      tol_fd,
      "right side: Π_E = E(EᵀμE)^{-1}Eᵀμ on the explicit frame E of D and Christoffel symbols by "
      "central differences of μ");
  c.consistency(
      "equivariance of the library's S^DF with itself", res_c, tol::rounding(100, 1.0),
      "S^DF is linear in the frame's columns in the code: both sides evaluate the same products, "
      "O(10²) operations on O(1) numbers");
  c.power("wrong side of the action (kᵀ w for k w) rejected", miss_side, tol_fd,
          "S^DF(u, kᵀ w)·k, the left-action reading");
  std::ostringstream os;
  os << N << " random (μ, D, frame u, k ∈ O(d) incl. reflections, w) in dims 3–4, "
     << ctx.seed_line() << "; central-difference step h = " << h;
  c.printed_as("S^DF(u k, w) = S^DF(u, k w)·k against an independent S^DF");
  return c.result(os.str());
}

// ---- e:Pi-Pi ---------------------------------------------------------------
Result check_pi_pi(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("|Pi T rho xi - T rho Pi_F xi|");
  auto res_bad = Extremum::min("defect with Hor and Ver coupled");
  auto res_id = Extremum::min("defect with Pi replaced by the identity");
  auto kappa = Extremum::max("cond(B^T nu B) cond(e) cond(mu) cond(alpha mu^-1 alpha^T)");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    const int n = s.g.dim();
    const int nv = n * (n - 1) / 2;
    MatX e = geometry::random_frame(s.g, s.q, rng);
    Tensor3<double> G = geometry::christoffel(s.g, s.q);
    MatX mu = geometry::metric_matrix(s.g, s.q);
    // Basis of T_uF in ambient coordinates: hl(∂_k), then vertical e·E_ab.
    MatX E(n + n * n, n + nv);
    for (int kk = 0; kk < n; ++kk)
      E.col(kk) = geometry::frame_horizontal_lift<double>(s.g, s.q, e, VecX::Unit(n, kk));
    int c = n;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b, ++c) {
        MatX Eab = MatX::Zero(n, n);
        Eab(a, b) = 1;
        Eab(b, a) = -1;
        E.col(c) = geometry::frame_join<double>(VecX::Zero(n), MatX(e * Eab));
      }
    // ν(ξ, η) = μ(Tρξ, Tρη) + ½ tr(ω(ξ)ᵀ ω(η)), ω(δq, δe) = e^{-1}(δe + Γ̃(δq)e),
    // evaluated from the ambient components (not from the basis' structure).
    auto omega = [&](const VecX& xi) {
      geometry::Frame<double> d = geometry::frame_split(xi);
      return MatX(e.inverse() * (d.e + geometry::contract_first(G, d.q) * e));
    };
    auto nu_gram = [&](double coupling) {
      MatX Ng(n + nv, n + nv);
      for (int i = 0; i < n + nv; ++i)
        for (int j = 0; j < n + nv; ++j) {
          VecX xi = E.col(i), eta = E.col(j);
          MatX wi = omega(xi), wj = omega(eta);
          Ng(i, j) = xi.head(n).dot(mu * eta.head(n)) + 0.5 * (wi.transpose() * wj).trace() +
                     coupling * (xi.head(n).sum() * wj(0, 1) + eta.head(n).sum() * wi(0, 1));
        }
      return Ng;
    };
    // DF = hl(D) ⊕ Ver in basis coordinates, D spanned by the explicit frame
    // of ker α (not by Π's range).
    MatX P = orthogonal_projection(s.g, s.alpha, s.q);
    const int r = n - s.alpha.rank_codim();
    MatX B = MatX::Zero(n + nv, r + nv);
    B.topLeftCorner(n, r) = d_frame(s.alpha, s.q);
    B.bottomRightCorner(nv, nv).setIdentity();
    for (int variant = 0; variant < 2; ++variant) {
      MatX Ng = nu_gram(variant == 0 ? 0.0 : 0.3);
      const MatX BNB = B.transpose() * Ng * B;
      MatX PF = B * BNB.inverse() * B.transpose() * Ng;
      VecX cvec = sampling::normal_vector(rng, n + nv);
      VecX xi = E * cvec, xiP = E * (PF * cvec);
      const double sc = 1 + xi.head(n).norm();
      const double d = (P * xi.head(n) - xiP.head(n)).norm() / sc;
      if (variant == 0) {
        res.add(d);
        res_id.add((xi.head(n) - xiP.head(n)).norm() / sc);
        kappa.add(condition_number(BNB) * condition_number(e) * projection_kappa(s, s.q));
      } else {
        res_bad.add(d);
      }
    }
  }
  // Two small solves on each side (Π: μ and the k×k Gram; Π_F: e^{-1} and
  // the (r+nv)² Gram BᵀνB, size ≤ 9): n³κε with the product of the measured
  // condition numbers and n = 9.
  const tol::Tol tol_id = tol::algebraic(9, kappa);
  Checks c;
  c.evidence("Π Tρ ξ = Tρ Π_F ξ", Method::other_formula, res, tol_id,
             "left: the library's Π; right: Π_F as the ν-orthogonal projection onto hl(D) ⊕ Ver by "
             "linear algebra "
             "(ν = μ∘Tρ + ½tr(ωᵀω) from ambient components, D on the explicit frame of ker α); "
             "relative to 1+|Tρξ|");
  c.power("Π replaced by the identity rejected (at every sample)", res_id, tol_id,
          "min over samples of |Tρξ − TρΠ_Fξ|/(1+|Tρξ|)");
  c.power("ν coupling Hor and Ver (hypothesis violated) rejected (at every sample)", res_bad,
          tol_id, "coupling 0.3 between the q-components and ω_01; min over samples");
  std::ostringstream os;
  os << N << " random (μ, D, frame u, ξ ∈ T_uF) in dims 3–4, " << ctx.seed_line()
     << "; ρ a Riemannian submersion for ν, Hor ⊥ Ver";
  c.printed_as("Π Tρ ξ = Tρ Π_F ξ");
  return c.result(os.str());
}

}  // namespace

void register_constrained_claims(Registry& r) {
  r.add_check("e:nabla-nh", Kind::identity, check_nabla_nh, __FILE__);
  r.add_check("cor:nh-diff", Kind::identity, check_cor_nh_diff, __FILE__);
  r.add_check("prop:Gamma-nh", Kind::statistical, check_gamma_nh, __FILE__);
  r.mark_general("prop:Gamma-nh", false,
                 "its generator forms differentiate the metric and the constraint forms on Q to "
                 "second order by AD and simulate on the frame bundle of Q, through the typed "
                 "system; a system under test gives its Chaplygin model only");
  r.add_check("e:equ", Kind::identity, check_equ, __FILE__);
  r.add_check("e:Pi-Pi", Kind::identity, check_pi_pi, __FILE__);
}

}  // namespace nhdiff::verify
