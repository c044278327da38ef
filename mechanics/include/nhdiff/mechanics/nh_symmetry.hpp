#pragma once
// Non-holonomic systems with a symmetry group that is NOT of Chaplygin type
// (D ∩ V ≠ 0, V the tangent spaces of the orbits), on a trivial bundle
// Q = M × G in coordinates q = (base coordinates, group coordinates): the
// set-up of the snakeboard (paper Section 5.3; Cendra–Marsden–Ratiu's
// "nonholonomic connection").
//
// A system `Sys` here has, besides metric(q) and constraint_forms(q) of
// nonholonomic.hpp,
//   template <class S> Mat<S> action_generators(const Vec<S>& q) const;
//       n × m, column i the infinitesimal generator (E_i)_Q(q) of the left
//       action for the basis E_i of the Lie algebra;
//   std::vector<int> base_indices() const;  // the coordinates of M in q.
//
// Horizontal space.  The principal connection A of Section 5.3 has the
// horizontal space H_q = D_q ∩ (D_q ∩ V_q)^⊥ (μ-orthogonal complement of the
// vertical constraint directions inside D; the paper's span{u1, u2}).  We
// compute the horizontal lift without any basis of D ∩ V: for X ∈ T_xM,
//   hl_q(X) = argmin { μ(v, v) : Φ(q) v = 0, Tπ v = X },
// because the minimiser of a quadratic form over the affine space
// {v ∈ D : Tπ v = X} is μ-orthogonal to its direction space
// D ∩ ker Tπ = D ∩ V.  With C = [Φ; Tπ] the KKT conditions give
//   hl_q(X) = μ⁻¹Cᵀ (C μ⁻¹ Cᵀ)⁻¹ (0, X),
// an SPD solve (linalg::spd_solve, branch-free, valid for every AD scalar)
// as long as C has full row rank, i.e. D + V = TQ (the dimension assumption
// of CMR01; it fails on the snakeboard's singular set cos φ = 0).
// Connection form: v − hl(Tπ v) ∈ V, so A_q(v) = ξ with ξ_Q(q) = v −
// hl(Tπ v), ξ = (VᵀμV)⁻¹Vᵀμ (v − hl(Tπ v)) for the generator matrix V.
#include <vector>

#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

/// Tπ as a k × n selection matrix (k = dim M).
template <class S, class Sys>
Mat<S> base_projection_matrix(const Sys& sys) {
  const std::vector<int> b = sys.base_indices();
  Mat<S> T = Mat<S>::Zero(static_cast<int>(b.size()), sys.dim_q());
  for (std::size_t i = 0; i < b.size(); ++i) T(static_cast<int>(i), b[i]) = S(1.0);
  return T;
}

/// Columns hl_q(∂_{x^i}) of the horizontal lift of the base coordinate
/// fields (n × k): hl_q(X) = (this matrix)·X.
template <class S, class Sys>
Mat<S> nh_horizontal_lift_matrix(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q();
  Mat<S> Phi = sys.template constraint_forms<S>(q);
  Mat<S> Tpi = base_projection_matrix<S>(sys);
  const int kc = static_cast<int>(Phi.rows()), kb = static_cast<int>(Tpi.rows());
  Mat<S> C(kc + kb, n);
  C.topRows(kc) = Phi;
  C.bottomRows(kb) = Tpi;
  Mat<S> mi = linalg::spd_inverse(sys.template metric<S>(q));
  Mat<S> G = C * mi * C.transpose();
  Mat<S> rhs = Mat<S>::Zero(kc + kb, kb);
  rhs.bottomRows(kb) = Mat<S>::Identity(kb, kb);
  return Mat<S>(mi * C.transpose() * linalg::spd_solve(G, rhs));
}

/// hl_q(X) for X ∈ T_{π(q)}M in base coordinates.
template <class S, class Sys>
Vec<S> nh_horizontal_lift(const Sys& sys, const Vec<S>& q, const Vec<S>& X) {
  return Vec<S>(nh_horizontal_lift_matrix<S>(sys, q) * X);
}

/// The connection form A_q as an m × n matrix: A_q(v) = (this)·v ∈ R^m, the
/// coordinates of the Lie-algebra element in the basis of action_generators.
template <class S, class Sys>
Mat<S> nh_connection_matrix(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q();
  Mat<S> mu = sys.template metric<S>(q);
  Mat<S> V = sys.template action_generators<S>(q);
  Mat<S> vert = Mat<S>::Identity(n, n) -
                nh_horizontal_lift_matrix<S>(sys, q) * base_projection_matrix<S>(sys);
  Mat<S> VtMu = V.transpose() * mu;
  Mat<S> G = VtMu * V;
  return Mat<S>(linalg::spd_solve(G, Mat<S>(VtMu * vert)));
}

template <class S, class Sys>
Vec<S> nh_connection_form(const Sys& sys, const Vec<S>& q, const Vec<S>& v) {
  return Vec<S>(nh_connection_matrix<S>(sys, q) * v);
}

}  // namespace nhdiff::mechanics
