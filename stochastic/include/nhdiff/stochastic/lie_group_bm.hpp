#pragma once
// The Hamiltonian construction of a diffusion on a Lie group with a
// left-invariant metric (paper, Section 1, `e:mot-G`): the base part of
// δΓ = Σ X_{h^i}(Γ) δW^i, h^i(q, p) = ⟨p, u_i(q)⟩, is δg = Σ u_i(g) δW^i
// with u_i the left-invariant extension of an orthonormal basis c_i of the
// Lie algebra, i.e. δg = g Σ ĉ_i δW^i for a matrix group.  Its generator
// is ½ Σ u_i u_i = ½ Δ + ½ Σ ∇_{u_i} u_i; the drift Σ ∇_{u_i} u_i is the
// left-invariant field V with ⟨V, Z⟩ = tr(ad_Z) (the modular vector), so it
// vanishes iff G is unimodular — whether or not each u_i is a geodesic field.
//
// The group is a matrix group with a chart q ↦ g(q) (a generic callable), so
// the metric in coordinates μ(q) = J(q)ᵀ Gm J(q), J(q) columns
// vee(g⁻¹ ∂_k g), plugs into geometry's metric machinery.
#include <cmath>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::stochastic {

/// A matrix Lie group (basis of its algebra), a left-invariant metric (Gram
/// matrix Gm of the basis) and a chart `Chart` (q ↦ g(q), generic).
template <class Chart>
struct LeftInvariantGroup {
  geometry::lie::MatrixGroup group;
  MatX Gm;
  Chart chart;

  int dim() const { return group.dof(); }

  /// J(q): column k = vee(g(q)⁻¹ ∂_k g(q)) (body velocity of ∂_k).
  template <class S>
  Mat<S> body_jacobian(const Vec<S>& q) const {
    const int k = dim();
    Mat<S> g = chart(q);
    Mat<S> gi = linalg::inverse(g);
    Mat<S> J(k, k);
    for (int c = 0; c < k; ++c) {
      Mat<S> dg = ad::partial_matrix([&](const auto& p) { return chart(p); }, q, c);
      J.col(c) = group.vee(Mat<S>(gi * dg));
    }
    return J;
  }
  /// The left-invariant metric in the chart: μ(q) = Jᵀ Gm J.
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> J = body_jacobian(q);
    Mat<S> G = Gm.template cast<S>();
    return Mat<S>(J.transpose() * G * J);
  }
  /// Left-invariant field of algebra vector c (coordinates in the basis) in
  /// the chart: J(q)⁻¹ c.
  template <class S>
  Vec<S> left_field(const Vec<S>& q, const VecX& c) const {
    Mat<S> J = body_jacobian(q);
    Vec<S> cs = c.template cast<S>();
    return linalg::solve(J, cs);
  }
  /// An Gm-orthonormal basis of the algebra: the columns of Gm^{-1/2} O
  /// (O orthogonal).
  MatX orthonormal_basis(const MatX& O) const {
    Eigen::SelfAdjointEigenSolver<MatX> es(Gm);
    MatX isq = es.eigenvectors() * es.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal() *
               es.eigenvectors().transpose();
    return isq * O;
  }
  /// The modular vector V (algebra coordinates): ⟨V, Z⟩ = tr(ad_Z).
  VecX modular_vector() const {
    const int k = dim();
    if (NHDIFF_MUTANT("modular_vector_dropped")) return VecX::Zero(k);
    VecX tr(k);
    for (int a = 0; a < k; ++a) {
      VecX e = VecX::Unit(k, a);
      tr(a) = geometry::lie::ad_by_commutator(group, e).trace();
    }
    return Gm.ldlt().solve(tr);
  }
};

template <class Chart>
LeftInvariantGroup<Chart> make_left_invariant_group(geometry::lie::MatrixGroup grp, MatX Gm,
                                                    Chart chart) {
  return LeftInvariantGroup<Chart>{std::move(grp), std::move(Gm), std::move(chart)};
}

/// Chart of SO(3) by the rotation vector: q ↦ exp(q̂) (|q| < π).
struct SO3ExpChart {
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    return geometry::lie::SO3().exp(q);
  }
};

/// Chart of the ax+b group {[[a, b], [0, 1]] : a > 0}: q = (s, b), a = e^s.
struct AffineChart {
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::exp;
    Mat<S> g = Mat<S>::Zero(2, 2);
    g(0, 0) = exp(q(0));
    g(0, 1) = q(1);
    g(1, 1) = S(1.0);
    return g;
  }
};

/// Basis of so(3) (hat basis) and of the ax+b algebra (E1 = diag(1, 0),
/// E2 = e_12; [E1, E2] = E2, so tr ad_{E1} = 1: not unimodular).
geometry::lie::MatrixGroup so3_matrix_group();
geometry::lie::MatrixGroup affine_matrix_group();

/// One Lie–Euler step of δg = g Σ ĉ_i δW^i:  g ← g exp(Σ ĉ_i ΔW^i)
/// (weak order 1; keeps g in the group to rounding).  `C` holds the c_i as
/// columns (algebra coordinates).
MatX group_bm_step(const geometry::lie::MatrixGroup& grp, const MatX& C, const MatX& g,
                   const VecX& dW);

/// δg = g Σ ĉ_i δW^i as an engine System on vec g (column major): a Lie
/// system (System::lie: ξ_0 = 0, ξ_i = ĉ_i, exp = matrix_exp, defect =
/// ‖gᵀg − I‖ when `orthogonal`), so lie-euler runs exactly group_bm_step;
/// the flattened noise vec(g ĉ_i) is set too, so euler-maruyama with
/// SchemeOptions::raw_drift runs the Itô reading in the embedding,
/// g ← g (I + Σ ĉ_i ΔW^i).  No System::correction (Itô schemes need
/// raw_drift).
System group_bm_system(const geometry::lie::MatrixGroup& grp, const MatX& C,
                       bool orthogonal = false, std::string name = "group-bm");

}  // namespace nhdiff::stochastic
