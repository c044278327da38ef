// Mechanics claims of Section 2.1–2.4 on general non-holonomic systems:
// e:C, second_c, e:Pi, sec2:nh-dynamics, e:C-G, prop:comp.  Systems: the
// robot (random parameters), the rolling disk, the snakeboard (sampled away
// from its singular set cos φ = 0), a random non-Chaplygin system on R^4
// with geometry's RandomMetric, and random abelian Chaplygin systems.
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "claims_mechanics_common.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
using namespace mcheck;

VecX rvec(std::mt19937_64& rng, int n, double a) {
  std::uniform_real_distribution<double> U(-a, a);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = U(rng);
  return v;
}

RobotParams rand_robot(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.5, 2.0), L(-0.3, 0.3);
  RobotParams p;
  p.m0 *= U(rng);
  p.mw *= U(rng);
  p.Jw *= U(rng);
  p.R *= U(rng);
  p.c *= U(rng);
  p.l = L(rng);
  p.J0 = (p.m0 * p.m0 * p.l * p.l / p.m()) + 0.3 * U(rng);
  return p;
}

SnakeboardParams rand_snake(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.5, 2.0);
  SnakeboardParams p;
  p.m *= U(rng);
  p.Jphi *= U(rng);
  p.Jpsi *= U(rng);
  p.Jtheta *= U(rng);
  p.r *= U(rng);
  return p;
}

struct NHPop {
  std::vector<std::unique_ptr<NonholonomicModel>> models;
  std::vector<std::string> names;
};

NHPop nh_population(std::mt19937_64& rng, int reps) {
  NHPop pop;
  for (int i = 0; i < reps; ++i) {
    pop.models.push_back(make_robot_nh_model(rand_robot(rng)));
    pop.names.push_back("robot");
    pop.models.push_back(make_snakeboard_nh_model(rand_snake(rng)));
    pop.names.push_back("snakeboard");
    pop.models.push_back(make_random_nh_model(rng()));
    pop.names.push_back("random_nh");
  }
  pop.models.push_back(make_rolling_disk_nh_model(RollingDiskParams{}));
  pop.names.push_back("rolling_disk");
  return pop;
}

/// A random point of Q (snakeboard: |cos φ| ≥ 0.2, away from the singular
/// set) and a random v ∈ D_q.
void sample_point(std::mt19937_64& rng, const NonholonomicModel& m, const std::string& name,
                  VecX& q, VecX& v) {
  for (;;) {
    q = rvec(rng, m.dim_q(), 3.0);
    if (name != "snakeboard" || snakeboard_singular_distance(q) >= 0.2) break;
  }
  v = m.distribution_basis(q) * rvec(rng, m.rank(), 1.0);
}

/// Orthonormal basis of the column span.
MatX orth(const MatX& A) {
  Eigen::HouseholderQR<MatX> qr(A);
  return qr.householderQ() * MatX::Identity(A.rows(), A.cols());
}

/// Sine of the largest principal angle between the spans of A and B (equal
/// dimension): 0 iff the spans agree.
double subspace_distance(const MatX& A, const MatX& B) {
  MatX QA = orth(A), QB = orth(B);
  MatX R = QB - QA * (QA.transpose() * QB);
  return Eigen::JacobiSVD<MatX>(R).singularValues()(0);
}

/// Smallest singular value of [orth(A) | orth(B)]: 0 iff the spans meet.
double transversality(const MatX& A, const MatX& B) {
  MatX M(A.rows(), A.cols() + B.cols());
  M << orth(A), orth(B);
  auto s = Eigen::JacobiSVD<MatX>(M).singularValues();
  return s(s.size() - 1);
}

// ---- sub-check helpers (issue #8 items 3 and 6) ----------------------------

/// Guards on subspaces: a zero singular value of orthonormalised bases with
/// O(1) entries shows as ~1e-16; these floors leave many decades of margin
/// and still reject a rank drop.
constexpr double kTransversalityFloor = 1e-6;
constexpr double kNondegeneracyFloor = 1e-8;

/// K∘P_ver in coordinates at (q, v): K(δq, δv) = δv + Γ(v, δq), n×2n.
MatX connector(const NonholonomicModel& m, const VecX& q, const VecX& v) {
  const int n = m.dim_q();
  MatX K(n, 2 * n);
  K << geometry::contract_first(m.christoffel(q), v), MatX::Identity(n, n);
  return K;
}

/// Ω(X_i, Y_j) = μ(Tτ X_i, K Y_j) − μ(Tτ Y_j, K X_i) (Omega_expression),
/// written here from the model's metric and Christoffel symbols: a second
/// route to Ω, independent of riemannian_omega's coordinate formula
/// ∂_j μ_ik v^k dq^i∧dq^j + μ_ij dq^i∧dv^j that C^Ω is computed from.
MatX omega_by_connector(const NonholonomicModel& m, const VecX& q, const VecX& v, const MatX& X,
                        const MatX& Y) {
  const int n = m.dim_q();
  const MatX mu = m.metric(q), K = connector(m, q, v);
  return MatX(X.topRows(n).transpose() * mu * (K * Y) - (K * X).transpose() * mu * Y.topRows(n));
}

/// Null space of (W C)ᵀ: the Ω-orthogonal complement of span C for the
/// 2n×2n form matrix W (as c_omega_basis does for the model's Ω).
MatX omega_complement(const MatX& W, const MatX& C) {
  Eigen::JacobiSVD<MatX> svd(MatX((W * C).transpose()), Eigen::ComputeFullV);
  return svd.matrixV().rightCols(W.rows() - C.cols());
}

/// Central step of the finite differences along curves in D (an algorithm
/// parameter): truncation ~ C h² = 1e-8 C, rounding ~ |g| ε / h = 2e-12 |g|.
constexpr double kFdStep = 1e-4;

/// (g(h) − g(−h))/(2h) for g(t) = Φ(q + t δq)(v + t δv): the derivative of
/// the constraint along the curve with velocity X = (δq, δv); zero iff X is
/// tangent to D = {Φ(q) v = 0} (v ∈ D_q).
VecX fd_constraint(const NonholonomicModel& m, const VecX& q, const VecX& v, const VecX& X,
                   double h) {
  const int n = m.dim_q();
  const VecX dq = X.head(n), dv = X.tail(n);
  return (m.constraint_forms(q + h * dq) * (v + h * dv) -
          m.constraint_forms(q - h * dq) * (v - h * dv)) /
         (2 * h);
}

Result check_C(const Context& ctx) {
  // T(TQ)|D = C ⊕ C^Ω.  C^Ω is computed (c_omega_basis) as the null space of
  // (W C)ᵀ with W = riemannian_omega, so Ω(C, C^Ω) = 0 in that W holds by
  // construction (consistency).  Independent evidence: (1) C ⊂ T D by finite
  // differences of the constraint forms along curves with velocity c_i;
  // (2) Ω(C, C^Ω) = 0 with Ω by the connector formula (Omega_expression),
  // not by riemannian_omega.  Power: C^Ω computed for the Ω without its ∂μ
  // term fails (2); C without its ∂Π term fails (1).
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 4 : 12);
  const int per = ctx.quick ? 10 : 30;
  auto res = Extremum::max("|C^T Omega C^Omega|");
  auto res_expr = Extremum::max("|Omega_expression(C, C^Omega)|");
  auto miss_expr = Extremum::max("|Omega_expression(C, C^Omega_flat)|");
  auto res_fd = Extremum::max("finite-difference constraint derivative along C");
  auto trunc = Extremum::max("measured third-derivative constant (step doubling)");
  auto fd_scale = Extremum::max("size of the differenced constraint values", 1.0);
  auto miss_fd = Extremum::max("finite-difference constraint derivative along C without dPi");
  auto res_proj = Extremum::max("|Phi T tau C|");
  auto min_trans = Extremum::min("transversality of C and C^Omega", 1e300);
  auto min_nondeg = Extremum::min("smallest singular value of Omega on C", 1e300);
  auto kappa = Extremum::max("cond of (W C)^T on its row space, of Pi's solves", 1.0);
  int n = 0, rank_errors = 0;
  const double h = kFdStep;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q(), r = m.rank();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      MatX C = m.c_basis(q, v), CO = m.c_omega_basis(q, v), W = m.omega(q, v);
      Eigen::FullPivLU<MatX> luC(C);
      if (luC.rank() != 2 * r || CO.cols() != 2 * nq - 2 * r) ++rank_errors;
      const double wsc = 1 + max_abs(W);
      res.add(max_abs(C.transpose() * W * CO) / wsc);
      res_expr.add(max_abs(omega_by_connector(m, q, v, C, CO)) / wsc);
      // The Ω without its ∂μ term (μ_ij dq^i∧dv^j only): a plausible slip.
      const MatX mu = m.metric(q);
      MatX W0 = MatX::Zero(2 * nq, 2 * nq);
      W0.topRightCorner(nq, nq) = mu;
      W0.bottomLeftCorner(nq, nq) = -mu;
      miss_expr.add(max_abs(omega_by_connector(m, q, v, C, omega_complement(W0, C))) / wsc);
      // C ⊂ T D by finite differences; C without ∂Π[b] v as the alternative.
      const MatX Phi = m.constraint_forms(q);
      const double psc = max_abs(Phi);
      MatX C0 = C;
      C0.block(nq, 0, nq, r).setZero();
      for (int i = 0; i < 2 * r; ++i) {
        const VecX X = C.col(i);
        const double w = 1 + psc * max_abs(X);
        const VecX d1 = fd_constraint(m, q, v, X, h), d2 = fd_constraint(m, q, v, X, 2 * h);
        res_fd.add(max_abs(d1) / w);
        trunc.add(max_abs(d2 - d1) / (3 * h * h) / w);  // C h² at h, 4 C h² at 2h
        fd_scale.add(nq * psc * (max_abs(v) + h * max_abs(X)) / w);
        miss_fd.add(max_abs(fd_constraint(m, q, v, C0.col(i), h)) / w);
      }
      res_proj.add(max_abs(Phi * C.topRows(nq)) / (1 + psc));
      min_trans.add(transversality(C, CO));
      MatX Qc = orth(C);
      auto sv = Eigen::JacobiSVD<MatX>(Qc.transpose() * W * Qc).singularValues();
      min_nondeg.add(sv(sv.size() - 1) / (1 + W.norm()));
      kappa.add(
          max_of({cond_rank(MatX((W * C).transpose()), 2 * r), cond(mu), cond_gram(Phi, mu)}));
      ++n;
    }
  }
  // SVD null space of (W C)ᵀ (size 2n ≤ 10, measured condition) of AD entries
  // (~10^3 flops on O(1) data); relative to 1+|W|.
  const tol::Tol t = ad_tol(1e3, 10, kappa);
  const tol::Tol t_fd = plus(tol::finite_difference(2, h, trunc, fd_scale), t);
  Checks c;
  c.guard("rank C = 2r and dim C^Omega = 2n - 2r", rank_errors == 0,
          std::to_string(rank_errors) + " errors");
  c.guard("C and C^Omega transverse", min_trans > kTransversalityFloor,
          "smallest singular value of [C, C^Omega] (orthonormalised) " + num(min_trans) + " > " +
              num(kTransversalityFloor) + ": C ∩ C^Omega = 0");
  c.guard("Omega|C non-degenerate", min_nondeg > kNondegeneracyFloor,
          "smallest relative singular value " + num(min_nondeg) + " > " + num(kNondegeneracyFloor));
  c.evidence("Omega(C, C^Omega) = 0 with Omega by the connector formula", Method::other_formula,
             res_expr, t,
             "Omega(X, Y) = mu(T tau X, K Y) - mu(T tau Y, K X) (Omega_expression, Christoffel "
             "symbols) against "
             "C^Omega from riemannian_omega; relative to 1+|W|");
  c.evidence("C is tangent to D (finite differences of the constraint forms)",
             Method::finite_differences, res_fd, t_fd,
             "d/dt Phi(q + t dq)(v + t dv) at t = 0 by central differences, h = " + num(h) +
                 ", for every column (dq, dv) of C (built from dPi by AD); third-derivative "
                 "constant measured "
                 "by step doubling; relative to 1 + |Phi||X|");
  c.consistency("Omega(C, C^Omega) = 0 in riemannian_omega", res, t,
                "C^Omega is the SVD null space of (W C)^T for this W: holds by construction");
  c.consistency("T tau C in D", res_proj, t,
                "T tau C spanned by the SVD null space of Phi: by construction");
  c.power("C^Omega for Omega without its d mu term is rejected", miss_expr, kPowerMargin * t.value,
          "null space of (W0 C)^T, W0 = mu dq^i ^ dv^j only, tested with the connector formula");
  c.power("C without its dPi[b] v term is rejected", miss_fd, kPowerMargin * t_fd.value,
          "columns (b_i, 0): not tangent to D where Pi varies");
  std::ostringstream os;
  os << n << " points (q, v in D) over " << pop.models.size()
     << " systems (robot, snakeboard away from cos(phi)=0, random non-Chaplygin on R^4, rolling "
        "disk), "
     << ctx.seed_line();
  c.printed_as("Omega(C, C^Omega) = 0 with Omega by the connector formula");
  return c.result(os.str());
}

Result check_second_c(const Context& ctx) {
  // Printed: C^Ω = {X : Tτ(P_hor X) ∈ D^⊥, K(P_ver X) ∈ D^⊥}.  Derived from
  // Omega_expression and the description of C as a subspace of T D:
  // C^Ω = {X : Tτ X ∈ D^⊥,  μ(b, K X) = μ(Tτ X, II(b, v)) ∀ b ∈ D_q} with
  // II(b, v) = (I − Π)(∂Π[b] v + Γ(v, b)) the second fundamental form of D.
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 4 : 12);
  const int per = ctx.quick ? 10 : 30;
  auto res = Extremum::max("|L C^Omega|");
  auto res_printed = Extremum::max("printed |L C^Omega|");
  auto kappa = Extremum::max("cond of (W C)^T on its row space, of mu", 1.0);
  int n = 0, dim_errors = 0;
  // Rank threshold of the dimension count (an algorithm parameter): the
  // entries are O(1), a zero pivot is rounding ~1e-15.
  constexpr double kLuThreshold = 1e-10;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q(), r = m.rank();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      MatX CO = m.c_omega_basis(q, v);
      MatX Pi = m.projection(q), mu = m.metric(q), B = m.distribution_basis(q);
      auto dPi = m.projection_derivative(q);
      Tensor3<double> G = m.christoffel(q);
      MatX Gt = geometry::contract_first(G, v);  // K∘P_ver = [Γ̃(v) | I]
      MatX IIm(r, nq);                           // row j: (μ II(b_j, v))ᵀ
      for (int j = 0; j < r; ++j) {
        MatX dP = MatX::Zero(nq, nq);
        for (int l = 0; l < nq; ++l) dP += B(l, j) * dPi[l];
        VecX II =
            (MatX::Identity(nq, nq) - Pi) * (dP * v + geometry::contract(G, v, VecX(B.col(j))));
        IIm.row(j) = (mu * II).transpose();
      }
      MatX L(nq + r, 2 * nq);
      L.topRows(nq) << Pi, MatX::Zero(nq, nq);
      L.bottomRows(r) << B.transpose() * mu * Gt - IIm, B.transpose() * mu;
      const double sc = 1 + max_abs(mu);
      res.add(max_abs(L * CO) / sc);
      MatX Lp(r, 2 * nq);  // printed: μ(b_j, K X) = 0
      Lp << B.transpose() * mu * Gt, B.transpose() * mu;
      res_printed.add(max_abs(Lp * CO) / sc);
      Eigen::FullPivLU<MatX> lu(L);
      lu.setThreshold(kLuThreshold);
      if (2 * nq - lu.rank() != 2 * nq - 2 * r) ++dim_errors;
      const MatX C = m.c_basis(q, v), W = m.omega(q, v);
      kappa.add(max_of({cond_rank(MatX((W * C).transpose()), 2 * r), cond(mu)}));
      ++n;
    }
  }
  // C^Ω an SVD null space (size 2n ≤ 10, measured condition); Π and the
  // Christoffel symbols by AD (~10^3 flops on O(1) data); relative to 1+|μ|.
  const tol::Tol t = ad_tol(1e3, 10, kappa);
  Checks c;
  c.guard("the corrected set has dimension 2n - 2r", dim_errors == 0,
          std::to_string(dim_errors) + " errors (LU rank threshold " + num(kLuThreshold) + ")");
  c.evidence("corrected description: T tau X in D^perp, mu(b, K X) = mu(T tau X, II(b, v))",
             Method::other_formula, res, t,
             "C^Omega = Omega-orthogonal complement of C (riemannian_omega, C = {X in T D : T tau "
             "X in D}) "
             "against the conditions derived from Omega_expression with II the second fundamental "
             "form of D");
  c.printed("printed description (K P_ver X in D^perp)", res_printed, t.value,
            kPowerMargin * t.value, "max violation of mu(b_j, K X) = 0 on C^Omega");
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line();
  return c.result(os.str());
}

Result check_Pi(const Context& ctx) {
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 4 : 12);
  const int per = ctx.quick ? 10 : 30;
  auto res = Extremum::max("P vs Pi residual");
  auto miss = Extremum::max("P vs Euclidean projection onto D");
  auto kappa = Extremum::max("cond [C, C^Omega], cond of Pi's solves", 1.0);
  int n = 0;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      VecX X = rvec(rng, 2 * nq, 1.0);
      VecX lhs = (m.projection_P(q, v) * X).head(nq);
      VecX rhs = m.projection(q) * X.head(nq);
      res.add(max_abs(lhs - rhs) / (1 + max_abs(rhs)));
      const MatX B = m.distribution_basis(q);  // Euclidean-orthonormal basis of D_q
      miss.add(max_abs(lhs - B * (B.transpose() * X.head(nq))) / (1 + max_abs(rhs)));
      MatX Bm(2 * nq, 2 * nq);
      Bm << m.c_basis(q, v), m.c_omega_basis(q, v);
      const MatX mu = m.metric(q), Phi = m.constraint_forms(q);
      kappa.add(max_of({cond(Bm), cond(mu), cond_gram(Phi, mu)}));
      ++n;
    }
  }
  // P from the LU inverse of [C | C^Ω] (size 2n ≤ 10, measured condition),
  // Π from solves with μ and Φμ^{-1}Φᵀ; relative residual.
  const tol::Tol t = ad_tol(1e3, 10, kappa);
  Checks c;
  c.evidence("T tau (P X) = Pi (T tau X)", Method::other_formula, res, t,
             "P built from bases of C and C^Omega, Pi = mu-orthogonal projection from the "
             "constraint forms");
  c.power("the Euclidean orthogonal projection onto D is rejected", miss, kPowerMargin * t.value,
          "B B^T with B a Euclidean-orthonormal basis of D_q in place of Pi");
  std::ostringstream os;
  os << n << " (q, v, X) samples over " << pop.models.size() << " systems, " << ctx.seed_line();
  c.printed_as("T tau (P X) = Pi (T tau X)");
  return c.result(os.str());
}

Result check_nh_dynamics(const Context& ctx) {
  // (a) P X_H = (v, q̈) with q̈ from the Lagrange-multiplier equations, at
  // random points; (b) trajectories by Odeint (Dormand–Prince, tol 1e-10):
  // P X_H vs multipliers, energy and constraints preserved.
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 3 : 10);
  const int per = ctx.quick ? 12 : 40;
  auto res_field = Extremum::max("field residual |P X_H - (v, qddot)|");
  auto miss = Extremum::max("|X_H - (v, qddot)| (P dropped)");
  auto res_traj = Extremum::max("trajectory difference");
  auto res_energy = Extremum::max("relative energy drift");
  auto res_constr = Extremum::max("constraint violation");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0, ntraj = 0;
  const double tol = 1e-10;  // Odeint's abs/rel step tolerance (an algorithm parameter)
  // Accepted Dormand–Prince steps on [0, 2] at tolerance 1e-10 for these O(1)
  // systems: O(100) (estimated; the integrator does not report its count).
  constexpr double kSteps = 100;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q(), nc = nq - m.rank();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      VecX XC = m.constrained_field(q, v);
      VecX a = m.multiplier_acceleration(q, v);
      res_field.add(max_abs(XC.head(nq) - v));
      res_field.add(max_abs(XC.tail(nq) - a) / (1 + max_abs(a)));
      miss.add(max_abs(m.hamiltonian_field(q, v).tail(nq) - a) / (1 + max_abs(a)));
      const MatX mu = m.metric(q), Phi = m.constraint_forms(q);
      MatX Kkt = MatX::Zero(nq + nc, nq + nc);
      Kkt.topLeftCorner(nq, nq) = mu;
      Kkt.topRightCorner(nq, nc) = Phi.transpose();
      Kkt.bottomLeftCorner(nc, nq) = Phi;
      MatX Bm(2 * nq, 2 * nq);
      Bm << m.c_basis(q, v), m.c_omega_basis(q, v);
      kappa.add(max_of({cond(Kkt), cond(Bm), cond(m.omega(q, v))}));
      ++n;
    }
    if (pop.names[k] == "snakeboard") continue;  // trajectories could reach cos(phi) = 0
    VecX q, v;
    sample_point(rng, m, pop.names[k], q, v);
    std::vector<double> times = {0.0, 0.5, 1.0, 1.5, 2.0};
    auto A = m.integrate(q, v, times, tol, false);
    auto B = m.integrate(q, v, times, tol, true);
    const double E0 = 0.5 * v.dot(m.metric(q) * v);
    for (size_t i = 0; i < A.size() && i < B.size(); ++i) {
      VecX qa = A[i].head(nq), va = A[i].tail(nq);
      res_traj.add(max_abs(A[i] - B[i]));
      res_energy.add(std::abs(0.5 * va.dot(m.metric(qa) * va) - E0) / E0);
      res_constr.add(max_abs(m.constraint_forms(qa) * va) / va.norm());
    }
    ++ntraj;
  }
  // Two independent solves (KKT system; Ω and [C | C^Ω]) of AD entries
  // (~10^4 flops through the Christoffel symbols), size ≤ 2n = 10.
  const tol::Tol t = ad_tol(1e4, 10, kappa);
  const tol::Tol t_ode = tol::ode(tol, kSteps);
  // The trajectory comparison differences two solves, each within t_ode.
  const tol::Tol t_ode2 = tol::ode(tol, 2 * kSteps);
  Checks c;
  c.evidence("P X_H = (v, qddot of the Lagrange multipliers)", Method::other_formula, res_field, t,
             "P from C and C^Omega vs the multiplier equations (independent of C, C^Omega and P)");
  c.evidence("trajectories of P X_H = multiplier trajectories", Method::ode, res_traj, t_ode2,
             std::to_string(ntraj) +
                 " trajectories on [0, 2] by Odeint runge_kutta_dopri5, abs/rel tolerance " +
                 num(tol) + " (snakeboard excluded: it could reach cos(phi) = 0)");
  c.evidence("energy preserved", Method::ode, res_energy, t_ode,
             "relative energy drift along P X_H");
  c.evidence("constraints preserved", Method::ode, res_constr, t_ode, "|Phi v|/|v| along P X_H");
  c.power("the unconstrained field X_H is rejected", miss, kPowerMargin * t.value,
          "geodesic spray without P against the multiplier acceleration");
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line();
  c.printed_as("P X_H = (v, qddot of the Lagrange multipliers)");
  return c.result(os.str());
}

/// Chaplygin pairs (ChaplyginModel + NonholonomicModel of the same data).
struct ChapPair {
  std::unique_ptr<ChaplyginModel> ch;
  std::unique_ptr<NonholonomicModel> nh;
  std::string name;
};

std::vector<ChapPair> chap_pairs(std::mt19937_64& rng, int reps) {
  std::vector<ChapPair> out;
  for (int i = 0; i < reps; ++i) {
    RobotParams p = rand_robot(rng);
    out.push_back({make_robot_model(p), make_robot_nh_model(p), "robot"});
  }
  out.push_back({make_rolling_disk_model(RollingDiskParams{}),
                 make_rolling_disk_nh_model(RollingDiskParams{}), "rolling_disk"});
  for (int i = 0; i < reps / 2; ++i) {
    const std::uint64_t sd = rng();
    out.push_back(
        {make_random_chaplygin_model(sd), make_random_chaplygin_nh_model(sd), "random_chaplygin"});
  }
  return out;
}

Result check_C_G(const Context& ctx) {
  // C = {X ∈ T D : A(Tτ X) = 0} (horizontal space of ι*τ*A) and C is a
  // complement in T D of the tangent-lifted G-orbit directions.
  auto rng = ctx.rng();
  auto pairs = chap_pairs(rng, ctx.quick ? 8 : 25);
  const int per = ctx.quick ? 12 : 30;
  auto res = Extremum::max("distance of ker and C");
  auto miss = Extremum::max("distance of ker and C without dPi");
  auto min_trans = Extremum::min("transversality of C and V", 1e300);
  auto kappa = Extremum::max("cond of A T on its row space, of [C], of Pi's solves", 1.0);
  int n = 0, dim_err = 0;
  // Step of the central differences of the generators (an algorithm
  // parameter): the generators of these actions are affine in q, so the
  // differences are exact up to rounding |ξ| ε / h.
  constexpr double kGenStep = 1e-3;
  for (auto& pr : pairs) {
    const int nq = pr.nh->dim_q(), r = pr.nh->rank(), kg = pr.ch->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX q = rvec(rng, nq, 3.0);
      VecX v = pr.nh->distribution_basis(q) * rvec(rng, r, 1.0);
      MatX T = pr.nh->tangent_D_basis(q, v);  // 2n×(n+r)
      MatX A = pr.ch->connection(q);
      MatX AT = A * T.topRows(nq);  // k×(n+r)
      Eigen::JacobiSVD<MatX> svd(AT, Eigen::ComputeFullV);
      MatX ker = T * svd.matrixV().rightCols(T.cols() - kg);
      if (ker.cols() != 2 * r) ++dim_err;
      MatX C = pr.nh->c_basis(q, v);
      res.add(subspace_distance(ker, C));
      MatX C0 = C;
      C0.block(nq, 0, nq, r).setZero();  // (b_i, 0): the ∂Π[b_i] v term dropped
      miss.add(subspace_distance(ker, C0));
      // lifted generators (ξ_Q, Dξ_Q v); Dξ_Q by central differences
      MatX Z = pr.ch->generators(q), V(2 * nq, kg);
      const double h = kGenStep;
      for (int a = 0; a < kg; ++a) {
        VecX dz = VecX::Zero(nq);
        for (int l = 0; l < nq; ++l) {
          VecX e = VecX::Zero(nq);
          e(l) = h;
          dz +=
              (pr.ch->generators(q + e).col(a) - pr.ch->generators(q - e).col(a)) / (2 * h) * v(l);
        }
        V.col(a) << Z.col(a), dz;
      }
      min_trans.add(transversality(C, V));
      const MatX mu = pr.nh->metric(q), Phi = pr.nh->constraint_forms(q);
      kappa.add(max_of({cond_rank(AT, kg), cond(C), cond(T), cond(mu), cond_gram(Phi, mu)}));
      ++n;
    }
  }
  // Two SVD/QR constructions of the same 2r-dimensional subspace (size
  // 2n ≤ 10, measured condition) from AD entries (~10^3 flops).
  const tol::Tol t = ad_tol(1e3, 10, kappa);
  Checks c;
  c.guard("ker((tau o iota)^*A) has dimension 2r", dim_err == 0,
          std::to_string(dim_err) + " errors");
  c.guard("C transverse to the lifted orbit directions", min_trans > kTransversalityFloor,
          "smallest singular value " + num(min_trans) + " > " + num(kTransversalityFloor));
  c.evidence(
      "C = ker((tau o iota)^*A) in T D", Method::other_formula, res, t,
      "sine of the largest principal angle between the kernel of A o T tau on T D (SVD) and C "
      "(from dPi by AD)");
  c.power("C without its dPi[b] v term is rejected", miss, kPowerMargin * t.value,
          "columns (b_i, 0), (0, b_j)");
  std::ostringstream os;
  os << n << " points over " << pairs.size()
     << " Chaplygin systems (robots with random parameters, rolling"
     << " disk, random abelian systems), " << ctx.seed_line();
  c.printed_as("C = ker((tau o iota)^*A) in T D");
  return c.result(os.str());
}

Result check_prop_comp(const Context& ctx) {
  // (1)-(2): Ω(X, Y) = (Ω_M − Ξ)(T(Tπ)X, T(Tπ)Y) for X, Y ∈ C at (q, hl u);
  // (3): T(Tπ) P X_H(q, hl u) = X^nh(x, u).
  auto rng = ctx.rng();
  const int per = ctx.quick ? 12 : 30;
  auto res_form = Extremum::max("form residual");
  auto res_field = Extremum::max("field residual");
  auto miss = Extremum::max("form residual with Xi dropped");
  auto sep = Extremum::max("|Xi on C| (what dropping it changes)");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  // One sample at q = (x, f) with the model's section through the fibre
  // point f (the base-level objects are evaluated there).
  auto sample = [&](const ChaplyginModel& ch, const NonholonomicModel& nh, const VecX& x,
                    const VecX& f, const VecX& u) {
    const int nq = nh.dim_q(), mb = ch.dim_base(), kg = ch.dim_group();
    VecX q(nq);
    q << x, f;
    VecX v = ch.horizontal_lift(q) * u;
    MatX C = nh.c_basis(q, v), W = nh.omega(q, v);
    VecX z(2 * mb);
    z << x, u;
    MatX Wnh = ch.omega_nh(z);
    MatX TTpi = MatX::Zero(2 * mb, 2 * nq);
    TTpi.block(0, 0, mb, mb).setIdentity();
    TTpi.block(mb, nq, mb, mb).setIdentity();
    MatX lhs = C.transpose() * W * C;
    MatX rhs = (TTpi * C).transpose() * Wnh * (TTpi * C);
    res_form.add(max_abs(lhs - rhs) / (1 + max_abs(lhs)));
    const MatX Xi = ch.correction(q, u);
    const MatX WM = Wnh + Xi;  // Ω_M alone
    miss.add(max_abs(lhs - (TTpi * C).transpose() * WM * (TTpi * C)) / (1 + max_abs(lhs)));
    sep.add(max_abs(MatX((TTpi * C).transpose() * Xi * (TTpi * C))) / (1 + max_abs(lhs)));
    VecX XC = nh.constrained_field(q, v);
    VecX Xnh = ch.nonholonomic_field(z);
    res_field.add(max_abs(TTpi * XC - Xnh) / (1 + max_abs(Xnh)));
    MatX Bm(2 * nq, 2 * nq);
    Bm << C, nh.c_omega_basis(q, v);
    kappa.add(max_of({cond(Bm), cond(W), cond(Wnh), cond(ch.connection(q).rightCols(kg)),
                      cond(ch.metric(q)), cond(ch.reduced_metric_base(x))}));
    ++n;
  };
  std::string population;
  if (ctx.system) {
    const SystemUnderTest& st = *ctx.system;
    if (!st.nh_model)
      throw NotApplicable(
          "the entry of " + st.name +
          " has no model on TQ (SystemInfo::nh_model) to compare the reduction with");
    // The shared model's fibre point stays as it is: q = (x, its fibre point).
    for (int s = 0; s < per; ++s) {
      const VecX x = st.random_base_point(rng), u = rvec(rng, st.model->dim_base(), 1.0);
      sample(*st.model, *st.nh_model, x, st.model->fibre_point(), u);
    }
    population = "1 system (" + st.name + ")";
  } else {
    auto pairs = chap_pairs(rng, ctx.quick ? 8 : 25);
    for (auto& pr : pairs) {
      const int mb = pr.ch->dim_base(), kg = pr.ch->dim_group();
      for (int s = 0; s < per; ++s) {
        VecX x = rvec(rng, mb, 3.0), f = rvec(rng, kg, 3.0), u = rvec(rng, mb, 1.0);
        pr.ch->set_fibre_point(f);
        sample(*pr.ch, *pr.nh, x, f, u);
      }
    }
    population = std::to_string(pairs.size()) + " Chaplygin systems";
  }
  // Independent constructions on Q and on M: AD (~10^4 flops on O(1) data)
  // and solves of size ≤ 2n = 10 with measured condition; relative.
  const tol::Tol t = ad_tol(1e4, 10, kappa);
  Checks c;
  c.evidence(
      "Omega^C = pull-back of Omega_nh = Omega_M - Xi", Method::other_formula, res_form, t,
      "Omega on C at (q, hl u) by riemannian_omega on TQ vs Omega_M - Xi on TM (Xi by e:JK)");
  c.evidence("T(T pi) X^C_H = X^nh", Method::other_formula, res_field, t,
             "P X_H on TQ vs the reduced field from i_X Omega_nh = dh0");
  c.power_unless_degenerate("the pull-back of Omega_M alone (Xi dropped) is rejected", miss,
                            kPowerMargin * t.value, sep, ctx.system != nullptr,
                            "robots and random systems have Xi != 0");
  std::ostringstream os;
  os << n << " points over " << population << ", " << ctx.seed_line();
  c.printed_as("Omega^C = pull-back of Omega_nh = Omega_M - Xi");
  c.printed_as("T(T pi) X^C_H = X^nh");
  return c.result(os.str());
}

}  // namespace

void register_mechanics_section2_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check("e:C", Kind::identity, check_C, F);
  r.add_check(
      "second_c", Kind::identity, check_second_c, F,
      Erratum{
          "C^Omega = {X : K(P_ver X) in D^perp, T tau(P_hor X) in D^perp} (and, before it, "
          "first_c: "
          "C = hl^mu(D) + vl(D))",
          "C^Omega = {X : T tau X in D^perp, mu(K X, b) = mu(T tau X, II(b, u)) for all b in D_q}, "
          "II(b, u) = (nabla_b U)^perp the second fundamental form of D (U a section of D with "
          "U(q) = u). The printed set is right only where II(., u) = 0. The slip is in first_c: "
          "hl^mu_u(b) is tangent to D only if II(b, u) = 0, so C is {(b, dPi[b]u + d) : b, d in "
          "D}, "
          "not hl^mu(D) + vl(D). C^Omega is still isomorphic to D^perp + vl(D^perp) (by X -> "
          "(T tau X, (K X)^perp)), and e:C and e:Pi hold",
          "C built as a subspace of T D, C^Omega as its Omega-orthogonal complement (Omega by "
          "geometry's riemannian_omega), at random points of the robot, snakeboard, rolling disk "
          "and "
          "random systems: the printed conditions fail by O(1), the corrected ones hold to "
          "rounding "
          "(claim detail)"});
  r.add_check("e:Pi", Kind::identity, check_Pi, F);
  r.add_check("sec2:nh-dynamics", Kind::identity, check_nh_dynamics, F);
  r.add_check("e:C-G", Kind::identity, check_C_G, F);
  r.add_check("prop:comp", Kind::identity, check_prop_comp, F);
  r.mark_general("prop:comp");
}

}  // namespace nhdiff::verify
