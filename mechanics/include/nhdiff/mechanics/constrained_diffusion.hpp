#pragma once
// Constrained Brownian motion of a general non-holonomic system (Q, μ, D)
// (paper, Section 4, `sec:CBM`): the orthogonal projection Π onto D, the
// non-holonomic connection ∇^nh (`e:nabla-nh`), the generator of
// constrained Brownian motion (`prop:Gamma-nh`) in three independent forms,
// and the Stratonovich fields Π_F L_i = hl^ω(Π u_i) on the orthonormal frame
// bundle whose projection is constrained Brownian motion.
//
// D is given by k annihilating one-forms, the rows of a k×n matrix α(q):
// D_q = ker α(q).  Then D^⊥ = μ^{-1} span(αᵀ) and
//     Π = I − μ^{-1} αᵀ (α μ^{-1} αᵀ)^{-1} α.
// α must have full rank k everywhere; a rank drop is reported with the
// point where it happens.
#include <cmath>
#include <sstream>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::mechanics {

/// A constraint given by annihilating forms: any object with
///   int dim() const; int rank_codim() const;                // n, k
///   template <class S> Mat<S> operator()(const Vec<S>& q) const;  // k×n
template <class S, class C>
Mat<S> constraint_forms(const C& alpha, const Vec<S>& q) {
  Mat<S> a = alpha(q);
  if (a.rows() != alpha.rank_codim() || a.cols() != alpha.dim())
    throw InputError("constraint forms: matrix must be k x n");
  return a;
}

/// Orthogonal projection Π: TQ → D (n×n matrix).
template <class S, class M, class C>
Mat<S> orthogonal_projection(const M& g, const C& alpha, const Vec<S>& q) {
  const int n = g.dim();
  Mat<S> mi = geometry::metric_inverse(g, q);
  Mat<S> a = constraint_forms(alpha, q);
  Mat<S> gram = a * mi * a.transpose();
  // Rank test on the values: the Gram matrix of the forms in μ^{-1} must be
  // positive definite; eigenvalues at rounding level mean rank drop.
  MatX gv = geometry::detail::values(gram);
  Eigen::SelfAdjointEigenSolver<MatX> es(gv, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 1e-12 * std::max(1.0, es.eigenvalues().maxCoeff()))) {
    std::ostringstream os;
    os << "constraint distribution: the " << a.rows()
       << " annihilating forms drop rank at q = " << format_point(geometry::detail::values(q));
    throw DomainError(os.str());
  }
  Mat<S> P = Mat<S>::Identity(n, n) - mi * a.transpose() * linalg::spd_solve(gram, a);
  if (NHDIFF_MUTANT("pi_identity")) P = Mat<S>::Identity(n, n);
  return P;
}

/// (∇_X Π)Y = ∇_X(ΠY) − Π∇_X Y in coordinates:
/// (∇_XΠ)^i_j = X^k ∂_kΠ^i_j + Γ^i_kl X^k Π^l_j − Π^i_l Γ^l_kj X^k.
template <class S, class M, class C>
Mat<S> projection_derivative(const M& g, const C& alpha, const Vec<S>& q, const Vec<S>& X) {
  const int n = g.dim();
  Mat<S> P = orthogonal_projection(g, alpha, q);
  Tensor3<S> G = geometry::christoffel(g, q);
  Mat<S> out = Mat<S>::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    Mat<S> dP =
        ad::partial_matrix([&](const auto& p) { return orthogonal_projection(g, alpha, p); }, q, k);
    out += X(k) * dP;
  }
  Mat<S> GX = geometry::contract_first(G, X);  // GX(i,l) = Γ^i_kl X^k
  out += GX * P - P * GX;
  return out;
}

/// Non-holonomic connection ∇^nh_X Y = ∇_X Y − (∇_X Π)Y, `e:nabla-nh`.
template <class S, class M, class C, class FX, class FY>
Vec<S> nonholonomic_connection(const M& g, const C& alpha, const FX& X, const FY& Y,
                               const Vec<S>& q) {
  Vec<S> x = X(q), y = Y(q);
  return Vec<S>(geometry::covariant_derivative(g, X, Y, q) -
                projection_derivative(g, alpha, q, x) * y);
}

/// Gram–Schmidt orthonormal frame field of μ from the coordinate fields
/// permuted/rotated by a fixed matrix R (columns are u_i): different R give
/// different smooth local orthonormal frames.
template <class S, class M>
Mat<S> orthonormal_frame_field(const M& g, const Vec<S>& q, const MatX& R) {
  using std::sqrt;
  const int n = g.dim();
  Mat<S> mu = geometry::metric_matrix(g, q);
  Mat<S> u = R.cast<S>();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      S c = Vec<S>(u.col(j)).dot(mu * Vec<S>(u.col(i)));
      u.col(i) -= c * u.col(j);
    }
    S nrm = sqrt(Vec<S>(u.col(i)).dot(mu * Vec<S>(u.col(i))));
    u.col(i) /= nrm;
  }
  return u;
}

/// Generator of constrained Brownian motion in the paper's form
/// (`prop:Gamma-nh`), in the local orthonormal frame field built from R:
///   A f = ½ Σ (Πu_i)(Πu_i) f − ½ Σ (Π∇_{Πu_i}u_i) f.
template <class M, class C, class F>
double constrained_generator_paper(const M& g, const C& alpha, const F& f, const VecX& q,
                                   const MatX& R) {
  const int n = g.dim();
  double A = 0;
  for (int i = 0; i < n; ++i) {
    auto Pu = [&](const auto& p) {
      using S = typename std::decay_t<decltype(p)>::Scalar;
      Mat<S> u = orthonormal_frame_field(g, p, R);
      return Vec<S>(orthogonal_projection(g, alpha, p) * Vec<S>(u.col(i)));
    };
    auto ui = [&](const auto& p) {
      using S = typename std::decay_t<decltype(p)>::Scalar;
      return Vec<S>(orthonormal_frame_field(g, p, R).col(i));
    };
    // (Πu_i) f as a function, then differentiated along Πu_i.
    auto Puf = [&](const auto& p) {
      auto df = ad::gradient([&](const auto& r) { return f(r); }, p);
      return Pu(p).dot(df);
    };
    VecX pu = Pu(q);
    const double second = pu.dot(ad::gradient(Puf, q));
    VecX nab = geometry::covariant_derivative(g, Pu, ui, q);
    VecX corr = orthogonal_projection(g, alpha, q) * nab;
    const double first = corr.dot(ad::gradient([&](const auto& r) { return f(r); }, q));
    A += 0.5 * second - 0.5 * first;
  }
  return A;
}

/// The generator of constrained Brownian motion on Q at q as a second-order
/// operator in coordinates, A f = ½ Σ_jk a^jk ∂_j∂_k f + Σ_k c^k ∂_k f.
struct GeneratorCoefficients {
  MatX a;  ///< n×n, symmetric positive semi-definite of rank dim D: Σ_i (Πu_i)(Πu_i)ᵀ
  VecX c;  ///< n
};

/// The frame-free form (our derivation through parallel frames along
/// horizontal curves): for any μ-orthonormal basis u_i of T_qQ (the columns
/// of `u`),
///   A f = ½ Σ_i [Hess f(Πu_i, Πu_i) + df((∇_{Πu_i}Π) u_i)],
/// so that, with Hess f = ∂²f − Γ^k ∂_k f,
///   a = Σ_i (Πu_i)(Πu_i)ᵀ,   c = ½ Σ_i [(∇_{Πu_i}Π) u_i − Γ(Πu_i, Πu_i)].
template <class M, class C>
GeneratorCoefficients constrained_generator_coefficients(const M& g, const C& alpha, const VecX& q,
                                                         const MatX& u) {
  const int n = g.dim();
  Tensor3<double> G = geometry::christoffel(g, q);
  MatX P = orthogonal_projection(g, alpha, q);
  GeneratorCoefficients out{MatX::Zero(n, n), VecX::Zero(n)};
  for (int i = 0; i < n; ++i) {
    VecX pu = P * u.col(i);
    out.a += pu * pu.transpose();
    out.c += 0.5 * (projection_derivative(g, alpha, q, pu) * u.col(i));
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) out.c(k) -= 0.5 * G(k, j, l) * pu(j) * pu(l);
  }
  return out;
}

/// The frame-free generator applied to f at q (constrained_generator_coefficients
/// with ∂f and ∂²f by AD).
template <class M, class C, class F>
double constrained_generator_hessian(const M& g, const C& alpha, const F& f, const VecX& q,
                                     const MatX& u) {
  auto grad = [&](const auto& p) { return ad::gradient([&](const auto& r) { return f(r); }, p); };
  const MatX H = ad::jacobian(grad, q);
  const VecX df = grad(q);
  const GeneratorCoefficients gc = constrained_generator_coefficients(g, alpha, q, u);
  return 0.5 * gc.a.cwiseProduct(H).sum() + gc.c.dot(df);
}

/// Stratonovich noise fields on the frame bundle F: the i-th field at
/// x = (q, vec(e)) is Π_F L_i(x) = hl^ω_x(Π e_i) (`e:SDF`).
template <class S, class M, class C>
Vec<S> constrained_frame_field(const M& g, const C& alpha, const Vec<S>& x, int i) {
  geometry::Frame<S> fr = geometry::frame_split(x);
  Mat<S> P = orthogonal_projection(g, alpha, fr.q);
  return geometry::frame_horizontal_lift<S>(g, fr.q, fr.e, Vec<S>(P * Vec<S>(fr.e.col(i))));
}

/// Second derivatives along the constrained frame fields, by automatic
/// differentiation: LL(i, j) = (Π_F L_i)(Π_F L_j)(f∘ρ)(x).
template <class M, class C, class F>
MatX constrained_frame_second_derivatives(const M& g, const C& alpha, const F& f, const VecX& x) {
  const int n = g.dim();
  MatX LL(n, n);
  for (int j = 0; j < n; ++j) {
    auto Ljf = [&](const auto& y) {
      using S = typename std::decay_t<decltype(y)>::Scalar;
      auto fr = [&](const auto& z) {
        using T = typename std::decay_t<decltype(z)>::Scalar;
        return f(Vec<T>(z.head(n)));
      };
      Vec<S> d = ad::gradient(fr, y);
      return constrained_frame_field(g, alpha, y, j).dot(d);
    };
    VecX gj = ad::gradient(Ljf, x);
    for (int i = 0; i < n; ++i) LL(i, j) = constrained_frame_field(g, alpha, x, i).dot(gj);
  }
  return LL;
}

/// Generator on the frame bundle applied to f∘ρ:
/// ½ Σ (Π_F L_i)(Π_F L_i)(f∘ρ)(x) = ½ tr LL.
template <class M, class C, class F>
double constrained_generator_frame_bundle(const M& g, const C& alpha, const F& f, const VecX& x) {
  return 0.5 * constrained_frame_second_derivatives(g, alpha, f, x).trace();
}

}  // namespace nhdiff::mechanics
