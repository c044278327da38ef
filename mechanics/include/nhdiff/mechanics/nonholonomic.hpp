#pragma once
// Non-holonomic systems (Q, D, L) in coordinates (paper, Section 2.1).
//
// A system `Sys` provides, generic in the scalar S:
//   int dim_q() const;  int rank() const;          // n, r = rank D
//   Mat<S> metric(const Vec<S>& q) const;          // μ(q), L = ½|v|²_μ
//   Mat<S> constraint_forms(const Vec<S>& q) const; // Φ(q), (n−r)×n, D = ker Φ
// (the `FieldsSystem` adapter turns spanning vector fields B(q), n×r, into
// the same interface through the orthogonal projection).
//
// Points of TQ are z = (q, v) ∈ R^{2n}; tangent vectors of TQ are (δq, δq̇).
// D ⊂ TQ is the submanifold (I − Π(q)) v = 0 with Π the μ-orthogonal
// projection onto D; its tangent space at (q, v) ∈ D is
//   T D = {(δq, δq̇) : (I − Π) δq̇ = (∂Π[δq]) v}
// and C = {X ∈ T D : δq ∈ D}.  Since Π(∂Π[δq] v) = 0 for v ∈ D,
//   C = span{(b_i, ∂Π[b_i] v)} ⊕ span{(0, b_j)},  (b_i) a basis of D_q.
#include <boost/numeric/odeint.hpp>
#include <sstream>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/mechanics/adapters.hpp"
#include "nhdiff/mechanics/concepts.hpp"

namespace nhdiff::mechanics {

/// Old name of SystemMetric (adapters.hpp), kept for one release.
template <class Sys>
using NHMetric = SystemMetric<Sys>;

/// Π(q) = I − μ^{-1}Φᵀ(Φ μ^{-1} Φᵀ)^{-1} Φ: the μ-orthogonal projection onto
/// D = ker Φ (e:Pi); I − Π projects onto D^⊥.
template <class S, class Sys>
Mat<S> nh_projection(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q();
  Mat<S> Phi = sys.template constraint_forms<S>(q);
  Mat<S> mi = linalg::spd_inverse(sys.template metric<S>(q));
  Mat<S> G = Phi * mi * Phi.transpose();
  return Mat<S>(Mat<S>::Identity(n, n) - mi * Phi.transpose() * linalg::spd_solve(G, Phi));
}

/// Constant-rank check of D at q: Φ(q) must have rank n − r (singular values
/// above 1e-8 of the largest).  A drop is a DomainError naming the point.
template <class Sys>
void check_constraint_rank(const Sys& sys, const VecX& q) {
  MatX Phi = sys.template constraint_forms<double>(q);
  Eigen::JacobiSVD<MatX> svd(Phi);
  const auto& s = svd.singularValues();
  const int need = sys.dim_q() - sys.rank();
  int rk = 0;
  for (int i = 0; i < s.size(); ++i)
    if (s(i) > 1e-8 * std::max(1.0, s(0))) ++rk;
  if (rk != need) {
    std::ostringstream os;
    os << "constraint distribution drops rank at q = " << format_point(q)
       << ": rank D = " << sys.dim_q() - rk << ", declared " << sys.rank();
    throw DomainError(os.str());
  }
}

/// A basis of D_q (n×r, orthonormal for the Euclidean inner product).
template <class Sys>
MatX distribution_basis(const Sys& sys, const VecX& q) {
  check_constraint_rank(sys, q);
  MatX Phi = sys.template constraint_forms<double>(q);
  Eigen::JacobiSVD<MatX> svd(Phi, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(sys.rank());
}

/// ∂_l Π(q) for l = 0..n−1, by AD.
template <class Sys>
std::vector<MatX> nh_projection_derivative(const Sys& sys, const VecX& q) {
  std::vector<MatX> out;
  for (int l = 0; l < q.size(); ++l)
    out.push_back(ad::partial_matrix([&](const auto& p) { return nh_projection(sys, p); }, q, l));
  return out;
}

/// Basis of C at (q, v), v ∈ D_q: a 2n×2r matrix (def_c).
template <class Sys>
MatX c_basis(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q(), r = sys.rank();
  MatX B = distribution_basis(sys, q);
  auto dPi = nh_projection_derivative(sys, q);
  MatX C = MatX::Zero(2 * n, 2 * r);
  for (int i = 0; i < r; ++i) {
    MatX dP = MatX::Zero(n, n);
    for (int l = 0; l < n; ++l) dP += B(l, i) * dPi[l];
    C.col(i).head(n) = B.col(i);
    C.col(i).tail(n) = dP * v;
    C.col(r + i).tail(n) = B.col(i);
  }
  return C;
}

/// Basis of T_{(q,v)} D (2n×(n+r)): (e_l, ∂Π[e_l] v) and (0, b_j).
template <class Sys>
MatX tangent_D_basis(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q(), r = sys.rank();
  MatX B = distribution_basis(sys, q);
  auto dPi = nh_projection_derivative(sys, q);
  MatX T = MatX::Zero(2 * n, n + r);
  for (int l = 0; l < n; ++l) {
    T(l, l) = 1.0;
    T.col(l).tail(n) = dPi[l] * v;
  }
  for (int j = 0; j < r; ++j) T.col(n + j).tail(n) = B.col(j);
  return T;
}

/// Ω = −dθ at (q, v) (geometry's riemannian_omega).
template <class Sys>
MatX omega_TQ(const Sys& sys, const VecX& q, const VecX& v) {
  return geometry::riemannian_omega(SystemMetric<Sys>{sys}, q, v);
}

/// Basis of C^Ω at (q, v): the Ω-orthogonal complement of C in T_{(q,v)}TQ,
/// i.e. the null space of (W C)ᵀ (W = Ω matrix).  2n×(2n−2r).
template <class Sys>
MatX c_omega_basis(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q(), r = sys.rank();
  MatX C = c_basis(sys, q, v);
  MatX W = omega_TQ(sys, q, v);
  MatX M = (W * C).transpose();  // rows: Ω(c_i, ·)ᵀ up to sign
  Eigen::JacobiSVD<MatX> svd(M, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(2 * n - 2 * r);
}

/// P: T(TQ)|D → C along C^Ω (e:P), as a 2n×2n matrix at (q, v).
template <class Sys>
MatX nonholonomic_projection(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q(), r = sys.rank();
  MatX C = c_basis(sys, q, v), CO = c_omega_basis(sys, q, v);
  MatX Bm(2 * n, 2 * n);
  Bm << C, CO;
  MatX coef = Bm.fullPivLu().inverse();  // rows 0..2r−1: C coefficients
  return C * coef.topRows(2 * r);
}

/// Hamiltonian vector field of H = ½ vᵀμv on TQ (i_X Ω = dH): the geodesic
/// spray, by solving Wᵀ X = dH.
template <class Sys>
VecX hamiltonian_field_TQ(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q();
  VecX z(2 * n);
  z << q, v;
  VecX dh = ad::gradient(
      [&](const auto& y) {
        using T = typename std::decay_t<decltype(y)>::Scalar;
        Vec<T> qq = y.head(n), vv = y.tail(n);
        return T(0.5) * vv.dot(sys.template metric<T>(qq) * vv);
      },
      z);
  return linalg::solve(omega_TQ(sys, q, v).transpose(), dh);
}

/// X^C_H = P X_H (sec2:nh-dynamics).
template <class Sys>
VecX constrained_field(const Sys& sys, const VecX& q, const VecX& v) {
  return nonholonomic_projection(sys, q, v) * hamiltonian_field_TQ(sys, q, v);
}

/// Lagrange–d'Alembert acceleration by Lagrange multipliers, independent of
/// C, C^Ω and P: solve
///   [ μ  Φᵀ ] [ q̈ ]   [ −μ Γ(q̇, q̇)      ]
///   [ Φ  0  ] [ −λ ] = [ −(∂Φ[q̇]) q̇      ].
template <class Sys>
VecX lagrange_multiplier_acceleration(const Sys& sys, const VecX& q, const VecX& v) {
  const int n = sys.dim_q(), c = n - sys.rank();
  SystemMetric<Sys> g{sys};
  MatX mu = geometry::metric_matrix(g, q);
  MatX Phi = sys.template constraint_forms<double>(q);
  MatX dPhi = MatX::Zero(c, n);
  for (int l = 0; l < n; ++l)
    dPhi += v(l) * ad::partial_matrix([&](const auto& p) { return sys.constraint_forms(p); }, q, l);
  VecX Gvv = geometry::contract(geometry::christoffel(g, q), v, v);
  MatX K = MatX::Zero(n + c, n + c);
  K.topLeftCorner(n, n) = mu;
  K.topRightCorner(n, c) = Phi.transpose();
  K.bottomLeftCorner(c, n) = Phi;
  VecX rhs(n + c);
  rhs << -mu * Gvv, -dPhi * v;
  VecX sol = K.fullPivLu().solve(rhs);
  return sol.head(n);
}

/// Frobenius test: max |(I − Π)[Y_i, Y_j]| over the fields Y_i = Π e_i
/// spanning D (0 iff D is integrable near q, for constant rank).
template <class Sys>
double frobenius_defect(const Sys& sys, const VecX& q) {
  const int n = sys.dim_q();
  MatX Pi = nh_projection(sys, q);
  auto dPi = nh_projection_derivative(sys, q);
  double out = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      VecX br = VecX::Zero(n);  // [Y_i, Y_j] = DY_j Y_i − DY_i Y_j, DY_j(·, l) = ∂_lΠ e_j
      for (int l = 0; l < n; ++l) br += dPi[l].col(j) * Pi(l, i) - dPi[l].col(i) * Pi(l, j);
      out = std::max(out, ((MatX::Identity(n, n) - Pi) * br).cwiseAbs().maxCoeff());
    }
  return out;
}

/// Integrate the Lagrange–d'Alembert equations (multiplier form) from
/// (q0, v0) over [0, T] with an error-controlled Dormand–Prince stepper
/// (abs/rel tolerance tol).  Returns the state (q, v) at the requested
/// times (including 0).
template <class Sys>
std::vector<VecX> integrate_lagrange_dalembert(const Sys& sys, const VecX& q0, const VecX& v0,
                                               const std::vector<double>& times, double tol = 1e-10,
                                               bool use_projection_field = false) {
  namespace odeint = boost::numeric::odeint;
  const int n = sys.dim_q();
  using State = std::vector<double>;
  State x(2 * n);
  for (int i = 0; i < n; ++i) {
    x[i] = q0(i);
    x[n + i] = v0(i);
  }
  auto rhs = [&](const State& s, State& ds, double) {
    VecX q(n), v(n);
    for (int i = 0; i < n; ++i) {
      q(i) = s[i];
      v(i) = s[n + i];
    }
    VecX a = use_projection_field ? VecX(constrained_field(sys, q, v).tail(n))
                                  : lagrange_multiplier_acceleration(sys, q, v);
    for (int i = 0; i < n; ++i) {
      ds[i] = v(i);
      ds[n + i] = a(i);
    }
  };
  std::vector<VecX> out;
  auto obs = [&](const State& s, double) {
    VecX z(2 * n);
    for (int i = 0; i < 2 * n; ++i) z(i) = s[i];
    out.push_back(z);
  };
  auto stepper = odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_times(stepper, rhs, x, times.begin(), times.end(), 1e-3, obs);
  return out;
}

/// Chaplygin systems as non-holonomic systems: Φ = A (concepts.hpp's
/// AsNonholonomic; the old name is kept for its callers).
template <class Sys>
using ChaplyginAsNH = AsNonholonomic<Sys>;

}  // namespace nhdiff::mechanics
