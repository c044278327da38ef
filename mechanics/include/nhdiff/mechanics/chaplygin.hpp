#pragma once
// G-Chaplygin systems in coordinates (paper, Sections 2.2–2.5 and 4.3).
//
// A Chaplygin system `Sys` is described in a trivialising chart
// q = (x, f) ∈ R^m × R^k of Q, where x are coordinates of the base M = Q/G
// and f of the fibre, so that the bundle projection is π(x, f) = x and its
// tangent map Tπ(δx, δf) = δx.  Sys provides (all generic in the scalar S):
//
//   int dim_q() const, dim_base() const, dim_group() const;     // n, m, k
//   Mat<S> metric(const Vec<S>& q) const;        // μ(q), n×n
//   Mat<S> connection(const Vec<S>& q) const;    // A(q), k×n, g ≅ R^k-valued
//   Mat<S> generators(const Vec<S>& q) const;    // n×k, column a = (e_a)_Q(q)
//
// G acts by isometries of μ, A is a principal connection (A(ξ_Q) = ξ,
// equivariant) and D = ker A.  Everything else — the horizontal lift hl^A,
// the curvature, the momentum map, μ0, Ξ, the non-holonomic field on TM, β,
// b — is computed here from these data by automatic differentiation.
//
// Conventions (CLAIMS.md): Curv^A(X, Y) = −A([hor X, hor Y]); Ω = −dθ;
// i_X Ω = dH, i.e. Wᵀ X = dH for the matrix W_ab = Ω(e_a, e_b).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/mechanics/adapters.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::mechanics {

namespace detail {
template <class S>
Vec<S> cast_vec(const VecX& v) {
  Vec<S> out(v.size());
  for (int i = 0; i < v.size(); ++i) out(i) = S(v(i));
  return out;
}
template <class S>
VecX values(const Vec<S>& v) {
  VecX out(v.size());
  for (int i = 0; i < v.size(); ++i) out(i) = ad::value(v(i));
  return out;
}
/// Scalar type of a generic vector argument.
template <class V>
using scalar_of = typename std::decay_t<V>::Scalar;
}  // namespace detail

/// A Chaplygin system whose connection is BUILT from the constraint
/// distribution and the action: Base provides metric, generators, dims and
/// `constraint_fields` (n×r, r = n − k spanning D).  When D is a complement
/// of the vertical space, T_qQ = D_q ⊕ V_q and A(q) is the V-component in
/// the generator basis: the last k rows of [B | Z]^{-1}.  A singular
/// [B | Z] (D meets the vertical space) is a DomainError naming the point.
template <class Base>
struct ConnectionFromDistribution : Base {
  explicit ConnectionFromDistribution(Base b) : Base(std::move(b)) {}
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    const int n = this->dim_q(), k = this->dim_group();
    Mat<S> M(n, n);
    M << this->template constraint_fields<S>(q), this->template generators<S>(q);
    MatX Mv(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) Mv(i, j) = ad::value(M(i, j));
    Eigen::FullPivLU<MatX> lu(Mv);
    if (lu.rank() < n) {
      VecX qv(q.size());
      for (int i = 0; i < q.size(); ++i) qv(i) = ad::value(q(i));
      throw DomainError("connection: D is not a complement of the vertical space at q = " +
                        format_point(qv));
    }
    return Mat<S>(linalg::inverse(M).bottomRows(k));
  }
};

/// q = (x, f).
template <class S>
Vec<S> lift_point(const Vec<S>& x, const Vec<S>& f) {
  return geometry::join<S>(x, f);
}

/// The n×m matrix H(q) whose column i is hl^A_q(∂_{x^i}): the unique vector
/// in D_q = ker A(q) with Tπ-image ∂_{x^i}.  Writing A = [A_M | A_F],
/// H = [I; −A_F^{-1} A_M].  A singular A_F (D not transverse to the fibre
/// in this chart) is a DomainError naming the point.
template <class S, class Sys>
Mat<S> horizontal_lift_matrix(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q(), m = sys.dim_base(), k = sys.dim_group();
  Mat<S> A = sys.template connection<S>(q);
  Mat<S> AF = A.rightCols(k);
  const MatX AFv = geometry::detail::values(AF);
  Eigen::FullPivLU<MatX> lu(AFv);
  if (lu.rank() < k) {
    throw DomainError("horizontal_lift: the connection is degenerate on the fibre at q = " +
                      format_point(detail::values(q)));
  }
  Mat<S> H(n, m);
  H.topRows(m).setIdentity();
  H.bottomRows(k) = -linalg::solve(AF, A.leftCols(m));
  if (NHDIFF_MUTANT("horizontal_lift_fibre_dropped")) H.bottomRows(k).setZero();
  return H;
}

/// hl^A_q(u) for u ∈ T_{π(q)}M.
template <class S, class Sys>
Vec<S> horizontal_lift_A(const Sys& sys, const Vec<S>& q, const Vec<S>& u) {
  return horizontal_lift_matrix(sys, q) * u;
}

/// The orthogonal projection Π(q): T_qQ → D_q (e:Pi) for D = ker A:
/// Π = H (Hᵀ μ H)^{-1} Hᵀ μ.
template <class S, class Sys>
Mat<S> orthogonal_projection_D(const Sys& sys, const Vec<S>& q) {
  Mat<S> H = horizontal_lift_matrix(sys, q);
  Mat<S> mu = sys.template metric<S>(q);
  Mat<S> G = H.transpose() * mu * H;
  return H * linalg::spd_solve(G, Mat<S>(H.transpose() * mu));
}

/// Reduced metric μ0(x) = Hᵀ μ H at q = (x, f) (sec2:mu0-isometry).
template <class S, class Sys>
Mat<S> reduced_metric_at(const Sys& sys, const Vec<S>& q) {
  Mat<S> H = horizontal_lift_matrix(sys, q);
  return H.transpose() * sys.template metric<S>(q) * H;
}

/// μ0 as a metric object on M, evaluated on the section x ↦ (x, f0).
/// (That μ0 does not depend on f0 is checked, not assumed.)
template <class Sys>
struct ReducedMetric {
  const Sys& sys;
  VecX f0;
  int dim() const { return sys.dim_base(); }
  template <class S>
  Mat<S> operator()(const Vec<S>& x) const {
    return reduced_metric_at(sys, lift_point<S>(x, detail::cast_vec<S>(f0)));
  }
};

/// Curvature on horizontal lifts of the coordinate fields:
/// result[a](i, j) = Curv^A(∂_i^h, ∂_j^h)^a = −A([H_i, H_j])^a with
/// H_i = hl^A(∂_{x^i}) as vector fields on Q; the bracket by AD.
template <class S, class Sys>
std::vector<Mat<S>> curvature_coordinate(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q(), m = sys.dim_base(), k = sys.dim_group();
  Mat<S> H = horizontal_lift_matrix(sys, q);
  std::vector<Mat<S>> dH(n);
  for (int l = 0; l < n; ++l)
    dH[l] = ad::partial_matrix([&](const auto& p) { return horizontal_lift_matrix(sys, p); }, q, l);
  Mat<S> A = sys.template connection<S>(q);
  std::vector<Mat<S>> out(k, Mat<S>::Zero(m, m));
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      Vec<S> br = Vec<S>::Zero(n);  // [H_i, H_j] = DH_j·H_i − DH_i·H_j
      for (int l = 0; l < n; ++l) br += dH[l].col(j) * H(l, i) - dH[l].col(i) * H(l, j);
      Vec<S> c = -(A * br);
      if (NHDIFF_MUTANT("curvature_sign")) c = -c;
      for (int a = 0; a < k; ++a) {
        out[a](i, j) = c(a);
        out[a](j, i) = -c(a);
      }
    }
  return out;
}

/// Curv^A(hl w1, hl w2) ∈ g ≅ R^k for w1, w2 ∈ T_xM.
template <class S>
Vec<S> curvature_apply(const std::vector<Mat<S>>& C, const Vec<S>& w1, const Vec<S>& w2) {
  Vec<S> out(static_cast<int>(C.size()));
  for (size_t a = 0; a < C.size(); ++a) out(static_cast<int>(a)) = w1.dot(C[a] * w2);
  return out;
}

/// Momentum map of the tangent-lifted action: ⟨J(v), e_a⟩ = μ(v, (e_a)_Q).
template <class S, class Sys>
Vec<S> momentum_map(const Sys& sys, const Vec<S>& q, const Vec<S>& v) {
  return sys.template generators<S>(q).transpose() * (sys.template metric<S>(q) * v);
}

/// The dq–dq block of Ξ at u ∈ T_xM, evaluated at q = (x, f) (e:JK):
/// Ξ_ij = ⟨J(hl u), Curv(hl ∂_i, hl ∂_j)⟩.  Ξ has no dq̇ components.
template <class S, class Sys>
Mat<S> correction_block(const Sys& sys, const Vec<S>& q, const Vec<S>& u) {
  const int m = sys.dim_base();
  Vec<S> J = momentum_map(sys, q, Vec<S>(horizontal_lift_matrix(sys, q) * u));
  std::vector<Mat<S>> C = curvature_coordinate(sys, q);
  Mat<S> X = Mat<S>::Zero(m, m);
  for (size_t a = 0; a < C.size(); ++a) X += J(static_cast<int>(a)) * C[a];
  return X;
}

/// Ξ as a 2m×2m matrix on T_{(x,u)}TM (e:JK / correction_form_abelian).
template <class S, class Sys>
Mat<S> chaplygin_correction(const Sys& sys, const Vec<S>& q, const Vec<S>& u) {
  const int m = sys.dim_base();
  Mat<S> X = Mat<S>::Zero(2 * m, 2 * m);
  X.topLeftCorner(m, m) = correction_block(sys, q, u);
  return X;
}

/// Hamiltonian vector field of h0 = ½|u|²_{μ0} for the 2-form W on TM:
/// solve Wᵀ X = dh0.
template <class S, class G0>
Vec<S> hamiltonian_field_for(const G0& g0, const Mat<S>& W, const Vec<S>& z) {
  const int m = g0.dim();
  Vec<S> dh = ad::gradient(
      [&](const auto& y) {
        using T = detail::scalar_of<decltype(y)>;
        Vec<T> x = y.head(m), u = y.tail(m);
        return T(0.5) * u.dot(g0(x) * u);
      },
      z);
  return linalg::solve(W.transpose(), dh);
}

/// The standard Hamiltonian field X0 of the reduced kinetic energy on TM
/// (the geodesic spray of μ0), z = (x, u).
template <class S, class Sys>
Vec<S> reduced_hamiltonian_field(const Sys& sys, const VecX& f0, const Vec<S>& z) {
  const int m = sys.dim_base();
  ReducedMetric<Sys> g0{sys, f0};
  Vec<S> x = z.head(m), u = z.tail(m);
  Mat<S> W = geometry::riemannian_omega(g0, x, u);
  return hamiltonian_field_for(g0, W, z);
}

/// The reduced non-holonomic field X = X^nh on TM: i_X (Ω_M − Ξ) = dh0
/// (prop:comp, lm:nh-vf), z = (x, u).
template <class S, class Sys>
Vec<S> nonholonomic_field(const Sys& sys, const VecX& f0, const Vec<S>& z) {
  const int m = sys.dim_base();
  ReducedMetric<Sys> g0{sys, f0};
  Vec<S> x = z.head(m), u = z.tail(m);
  Vec<S> q = lift_point<S>(x, detail::cast_vec<S>(f0));
  Mat<S> W = geometry::riemannian_omega(g0, x, u) - chaplygin_correction(sys, q, u);
  return hamiltonian_field_for(g0, W, z);
}

/// Gram–Schmidt orthonormalisation of the coordinate fields ∂_1..∂_m for the
/// metric g: column a of the result is u_a(x) (e:u_i).
template <class S, class G0>
Mat<S> gram_schmidt_frame(const G0& g, const Vec<S>& x) {
  using std::sqrt;
  Mat<S> mu = g(x);
  const int m = static_cast<int>(mu.rows());
  Mat<S> U = Mat<S>::Identity(m, m);
  for (int a = 0; a < m; ++a) {
    Vec<S> v = U.col(a);
    if (!NHDIFF_MUTANT("mu0_gram_schmidt_skipped"))  // only normalised, not orthogonalised
      for (int b = 0; b < a; ++b) {
        Vec<S> ub = U.col(b);
        v -= (v.dot(mu * ub)) * ub;
      }
    U.col(a) = v / sqrt(v.dot(mu * v));
  }
  return U;
}

/// β by e:beta2: β(u) = Σ_a ⟨J(hl u_a), Curv(hl u, hl u_a)⟩ in an orthonormal
/// frame (u_a) of μ0; returned as the component vector β_j = β(∂_j) at x,
/// evaluated with fibre point f0.
template <class S, class Sys>
Vec<S> beta_form(const Sys& sys, const VecX& f0, const Vec<S>& x) {
  const int m = sys.dim_base();
  ReducedMetric<Sys> g0{sys, f0};
  Vec<S> q = lift_point<S>(x, detail::cast_vec<S>(f0));
  Mat<S> U = gram_schmidt_frame(g0, x);
  Mat<S> H = horizontal_lift_matrix(sys, q);
  std::vector<Mat<S>> C = curvature_coordinate(sys, q);
  Vec<S> beta = Vec<S>::Zero(m);
  for (int a = 0; a < m; ++a) {
    Vec<S> ua = U.col(a);
    Vec<S> J = momentum_map(sys, q, Vec<S>(H * ua));
    for (int j = 0; j < m; ++j) {
      Vec<S> ej = Vec<S>::Zero(m);
      ej(j) = S(1.0);
      beta(j) += J.dot(curvature_apply(C, ej, ua));
    }
  }
  if (NHDIFF_MUTANT("beta_sign")) beta = -beta;
  return beta;
}

/// Divergence of the reduced non-holonomic field with respect to the Sasaki
/// volume of μ0 (lem:div), by AD through geometry's SasakiMetric.
template <class S, class Sys>
S sasaki_divergence_nh(const Sys& sys, const VecX& f0, const Vec<S>& z) {
  ReducedMetric<Sys> g0{sys, f0};
  geometry::SasakiMetric<ReducedMetric<Sys>> sig{g0};
  return geometry::divergence(
      sig, [&](const auto& y) { return nonholonomic_field(sys, f0, y); }, z);
}

/// β by e:beta1: β = −Φ(div_σ X), β_j = −div_σ X(x, ∂_j)  (div X is fibre
/// linear by lem:div, which is checked separately).
template <class S, class Sys>
Vec<S> beta_form_by_divergence(const Sys& sys, const VecX& f0, const Vec<S>& x) {
  const int m = sys.dim_base();
  Vec<S> beta(m);
  for (int j = 0; j < m; ++j) {
    Vec<S> z = Vec<S>::Zero(2 * m);
    z.head(m) = x;
    z(m + j) = S(1.0);
    beta(j) = -sasaki_divergence_nh(sys, f0, z);
  }
  return beta;
}

/// The convention-free drift of e:AM:
/// b = Σ_a (∇^{μ0}_{u_a}u_a − ∇^M_{u_a}u_a), ∇^M_X Y = Tπ(Π ∇^μ_{hl X} hl Y).
template <class S, class Sys>
Vec<S> drift_convention_free(const Sys& sys, const VecX& f0, const Vec<S>& x) {
  const int m = sys.dim_base();
  ReducedMetric<Sys> g0{sys, f0};
  SystemMetric<Sys> g{sys};
  Vec<S> q = lift_point<S>(x, detail::cast_vec<S>(f0));
  Mat<S> Pi = orthogonal_projection_D(sys, q);
  Vec<S> b = Vec<S>::Zero(m);
  for (int a = 0; a < m; ++a) {
    auto ua = [&](const auto& y) {
      using T = detail::scalar_of<decltype(y)>;
      return Vec<T>(gram_schmidt_frame(g0, Vec<T>(y)).col(a));
    };
    auto hla = [&](const auto& p) {
      using T = detail::scalar_of<decltype(p)>;
      Vec<T> y = p.head(m);
      return Vec<T>(horizontal_lift_matrix(sys, Vec<T>(p)) * gram_schmidt_frame(g0, y).col(a));
    };
    b += geometry::covariant_derivative(g0, ua, ua, x);
    Vec<S> nab = geometry::covariant_derivative(g, hla, hla, q);
    b -= Vec<S>((Pi * nab).head(m));
  }
  return b;
}

/// dβ as the m×m matrix (dβ)_ij = ∂_i β_j − ∂_j β_i (no ½, CLAIMS.md).
template <class Sys>
MatX beta_exterior_derivative(const Sys& sys, const VecX& f0, const VecX& x) {
  MatX Jb =
      ad::jacobian([&](const auto& y) { return beta_form(sys, f0, y); }, x);  // Jb(j,i)=∂_iβ_j
  return Jb.transpose() - Jb;
}

/// Gauss–Legendre nodes/weights on [0, 1] (20 points: exact for polynomials
/// of degree 39).
void gauss_legendre_01(int npts, std::vector<double>& t, std::vector<double>& w);

/// Potential F(x) = ∫_0^1 β(x0 + s(x − x0))·(x − x0) ds along the straight
/// coordinate segment (line integration from the base point x0).  On a
/// torus this is the potential on the universal cover; it is periodic when
/// the periods vanish.
///
/// Composite rule: the segment is cut into pieces of coordinate length ≤ 1
/// (max norm), each integrated with npts-point Gauss–Legendre.  For β
/// analytic in a strip |Im| < δ around the segment, the error of an n-point
/// rule on a piece of length ℓ decays like ρ^{−2n}, ρ = a + √(a² + 1),
/// a = 2δ/ℓ.  A single rule on a long segment is not enough: for the particle
/// ż = 1.5 sin(y) ẋ (β has poles at Im y = ±asinh(1/1.5) = ±0.63) one 20-point
/// rule on [0, 6.2] is off by ≈ 1e-3 (ρ ≈ 1.3); with ℓ ≤ 1, ρ ≥ 3.4 and
/// ρ^{−40} ≈ 1e-21.
template <class S, class BetaFn>
S line_integral_potential(const BetaFn& beta, const VecX& x0, const Vec<S>& x, int npts = 20) {
  std::vector<double> t, w;
  gauss_legendre_01(npts, t, w);
  Vec<S> d = x - detail::cast_vec<S>(x0);
  double len = 0.0;
  for (int i = 0; i < d.size(); ++i) {
    const double a = std::abs(ad::value(d(i)));
    if (!(a <= len)) len = a;  // a NaN propagates into len (and the piece count below)
  }
  if (!std::isfinite(len)) return S(std::numeric_limits<double>::quiet_NaN());
  const int pieces = std::max(1, static_cast<int>(std::ceil(len)));
  S F(0.0);
  for (int p = 0; p < pieces; ++p)
    for (size_t i = 0; i < t.size(); ++i) {
      const double s = (p + t[i]) / pieces;
      Vec<S> y = detail::cast_vec<S>(x0) + s * d;
      F += (w[i] / pieces) * beta(y).dot(d);
    }
  return F;
}

/// Periods of β over the generating cycles s ↦ x0 + s e_i (s ∈ [0, 2π]) of
/// a torus whose coordinates all have period 2π; trapezoidal rule, which is
/// spectrally accurate for smooth periodic integrands.
template <class BetaFn>
VecX torus_periods(const BetaFn& beta, const VecX& x0, int npts = 64) {
  const int m = static_cast<int>(x0.size());
  VecX P = VecX::Zero(m);
  const double h = 2.0 * M_PI / npts;
  for (int i = 0; i < m; ++i)
    for (int s = 0; s < npts; ++s) {
      VecX y = x0;
      y(i) += s * h;
      P(i) += h * beta(y)(i);
    }
  return P;
}

}  // namespace nhdiff::mechanics
