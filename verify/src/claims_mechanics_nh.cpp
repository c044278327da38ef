// Mechanics claims of Section 2.1–2.4 on general non-holonomic systems:
// e:C, second_c, e:Pi, sec2:nh-dynamics, e:C-G, prop:comp.  Systems: the
// robot (random parameters), the rolling disk, the snakeboard (sampled away
// from its singular set cos φ = 0), a random non-Chaplygin system on R^4
// with geometry's RandomMetric, and random abelian Chaplygin systems.
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;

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
void sample_point(std::mt19937_64& rng, const NonholonomicModel& m, const std::string& name, VecX& q,
                  VecX& v) {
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

Result check_C(const Context& ctx) {
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 4 : 12);
  const int per = ctx.quick ? 10 : 30;
  auto res = Extremum::max("|C^T Omega C^Omega|");
  auto min_trans = Extremum::min("transversality of C and C^Omega", 1e300);
  auto min_nondeg = Extremum::min("smallest singular value of Omega on C", 1e300);
  int n = 0, rank_errors = 0;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q(), r = m.rank();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      MatX C = m.c_basis(q, v), CO = m.c_omega_basis(q, v), W = m.omega(q, v);
      Eigen::FullPivLU<MatX> luC(C);
      if (luC.rank() != 2 * r || CO.cols() != 2 * nq - 2 * r) ++rank_errors;
      res.add(max_abs(C.transpose() * W * CO) / (1 + max_abs(W)));
      min_trans.add(transversality(C, CO));
      MatX Qc = orth(C);
      auto sv = Eigen::JacobiSVD<MatX>(Qc.transpose() * W * Qc).singularValues();
      min_nondeg.add(sv(sv.size() - 1) / (1 + W.norm()));
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " points (q, v in D) over " << pop.models.size()
     << " systems (robot, snakeboard away from cos(phi)=0, random non-Chaplygin on R^4, rolling disk), "
     << ctx.seed_line() << "; rank C = 2r and dim C^Omega = 2n-2r at every point (" << rank_errors
     << " errors); C ∩ C^Omega = 0: smallest singular value of [C | C^Omega] (orthonormalised) " << min_trans
     << "; Omega|C non-degenerate: smallest relative singular value " << min_nondeg
     << ". Residual = max |Omega(C, C^Omega)| relative to |Omega| (Omega = geometry's riemannian_omega),"
        " tolerance 1e-12 (rounding of an SVD null space)";
  if (rank_errors > 0 || !(min_trans > 1e-6) || !(min_nondeg > 1e-8))
    return identity_result(1.0, 0.0, os.str());
  return identity_result(res, 1e-12, os.str());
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
  int n = 0, dim_errors = 0;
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
        VecX II = (MatX::Identity(nq, nq) - Pi) * (dP * v + geometry::contract(G, v, VecX(B.col(j))));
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
      lu.setThreshold(1e-10);
      if (2 * nq - lu.rank() != 2 * nq - 2 * r) ++dim_errors;
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line()
     << "; C^Omega = Omega-orthogonal complement of C (C = {X in T D : T tau X in D}). Printed description"
        " (K P_ver X in D^perp): max violation "
     << res_printed
     << ". Corrected description (T tau X in D^perp and mu(b, K X) = mu(T tau X, II(b, v)) for b in D,"
        " II the second fundamental form of D): residual "
     << res << ", and that set has dimension 2n-2r at every point (" << dim_errors
     << " errors); tolerance 1e-11 (rounding, Pi and Christoffel symbols by AD)";
  if (dim_errors > 0) return identity_result(1.0, 0.0, os.str());
  return identity_result(res, 1e-11, os.str(), /*corrected=*/res_printed > 1e-6);
}

Result check_Pi(const Context& ctx) {
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 4 : 12);
  const int per = ctx.quick ? 10 : 30;
  auto res = Extremum::max("P vs Pi residual");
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
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " (q, v, X) samples over " << pop.models.size() << " systems, " << ctx.seed_line()
     << "; T tau(P X) vs Pi(T tau X), P built from bases of C and C^Omega, Pi = mu-orthogonal projection from"
        " the constraint forms; relative residual, tolerance 1e-11 (LU of a 2n x 2n basis matrix)";
  return identity_result(res, 1e-11, os.str());
}

Result check_nh_dynamics(const Context& ctx) {
  // (a) P X_H = (v, q̈) with q̈ from the Lagrange-multiplier equations, at
  // random points; (b) trajectories by Odeint (Dormand–Prince, tol 1e-10):
  // P X_H vs multipliers, energy and constraints preserved.
  auto rng = ctx.rng();
  NHPop pop = nh_population(rng, ctx.quick ? 3 : 10);
  const int per = ctx.quick ? 12 : 40;
  auto res_field = Extremum::max("field residual |P X_H - (v, qddot)|");
  auto res_traj = Extremum::max("trajectory difference");
  auto res_energy = Extremum::max("relative energy drift");
  auto res_constr = Extremum::max("constraint violation");
  int n = 0, ntraj = 0;
  const double tol = 1e-10;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = *pop.models[k];
    const int nq = m.dim_q();
    for (int s = 0; s < per; ++s) {
      VecX q, v;
      sample_point(rng, m, pop.names[k], q, v);
      VecX XC = m.constrained_field(q, v);
      VecX a = m.multiplier_acceleration(q, v);
      res_field.add(max_abs(XC.head(nq) - v));
      res_field.add(max_abs(XC.tail(nq) - a) / (1 + max_abs(a)));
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
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line()
     << "; field residual |P X_H - (v, qddot_multiplier)| " << res_field
     << " (tolerance 1e-10: two independent linear solves through AD Christoffel symbols); " << ntraj
     << " trajectories on [0, 2] by Odeint runge_kutta_dopri5, abs/rel tolerance " << tol
     << ": P X_H vs multiplier trajectory max difference " << res_traj << ", relative energy drift "
     << res_energy << ", constraint violation |Phi v|/|v| " << res_constr
     << " (tolerance 1e-7 = 1000 x the per-step tolerance, the number of accepted steps being O(100))";
  const double worst = max_of({res_traj, res_energy, res_constr});
  if (worst > 1e-7) return identity_result(worst, 1e-7, os.str());
  return identity_result(res_field, 1e-10, os.str());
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
  out.push_back({make_rolling_disk_model(RollingDiskParams{}), make_rolling_disk_nh_model(RollingDiskParams{}),
                 "rolling_disk"});
  for (int i = 0; i < reps / 2; ++i) {
    const std::uint64_t sd = rng();
    out.push_back({make_random_chaplygin_model(sd), make_random_chaplygin_nh_model(sd), "random_chaplygin"});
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
  auto min_trans = Extremum::min("transversality of C and V", 1e300);
  int n = 0, dim_err = 0;
  for (auto& pr : pairs) {
    const int nq = pr.nh->dim_q(), r = pr.nh->rank(), kg = pr.ch->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX q = rvec(rng, nq, 3.0);
      VecX v = pr.nh->distribution_basis(q) * rvec(rng, r, 1.0);
      MatX T = pr.nh->tangent_D_basis(q, v);  // 2n×(n+r)
      MatX A = pr.ch->connection(q);
      MatX AT = A * T.topRows(nq);            // k×(n+r)
      Eigen::JacobiSVD<MatX> svd(AT, Eigen::ComputeFullV);
      MatX ker = T * svd.matrixV().rightCols(T.cols() - kg);
      if (ker.cols() != 2 * r) ++dim_err;
      MatX C = pr.nh->c_basis(q, v);
      res.add(subspace_distance(ker, C));
      // lifted generators (ξ_Q, Dξ_Q v); Dξ_Q by central differences (the
      // generators of these actions are affine in q, so differences are exact
      // up to rounding).
      MatX Z = pr.ch->generators(q), V(2 * nq, kg);
      const double h = 1e-3;
      for (int a = 0; a < kg; ++a) {
        VecX dz = VecX::Zero(nq);
        for (int l = 0; l < nq; ++l) {
          VecX e = VecX::Zero(nq);
          e(l) = h;
          dz += (pr.ch->generators(q + e).col(a) - pr.ch->generators(q - e).col(a)) / (2 * h) * v(l);
        }
        V.col(a) << Z.col(a), dz;
      }
      min_trans.add(transversality(C, V));
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " points over " << pairs.size() << " Chaplygin systems (robots with random parameters, rolling"
     << " disk, random abelian systems), " << ctx.seed_line()
     << "; residual = sine of the largest principal angle between ker((tau o iota)^*A) in T D and C;"
        " dimension 2r at every point ("
     << dim_err << " errors); C transverse to the lifted orbit directions (smallest singular value " << min_trans
     << "); tolerance 1e-11 (SVD null spaces)";
  if (dim_err > 0 || !(min_trans > 1e-6)) return identity_result(1.0, 0.0, os.str());
  return identity_result(res, 1e-11, os.str());
}

Result check_prop_comp(const Context& ctx) {
  // (1)-(2): Ω(X, Y) = (Ω_M − Ξ)(T(Tπ)X, T(Tπ)Y) for X, Y ∈ C at (q, hl u);
  // (3): T(Tπ) P X_H(q, hl u) = X^nh(x, u).
  auto rng = ctx.rng();
  auto pairs = chap_pairs(rng, ctx.quick ? 8 : 25);
  const int per = ctx.quick ? 12 : 30;
  auto res_form = Extremum::max("form residual");
  auto res_field = Extremum::max("field residual");
  int n = 0;
  for (auto& pr : pairs) {
    const int nq = pr.nh->dim_q(), mb = pr.ch->dim_base(), kg = pr.ch->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX x = rvec(rng, mb, 3.0), f = rvec(rng, kg, 3.0), u = rvec(rng, mb, 1.0);
      VecX q(nq);
      q << x, f;
      pr.ch->set_fibre_point(f);
      VecX v = pr.ch->horizontal_lift(q) * u;
      MatX C = pr.nh->c_basis(q, v), W = pr.nh->omega(q, v);
      VecX z(2 * mb);
      z << x, u;
      MatX Wnh = pr.ch->omega_nh(z);
      MatX TTpi = MatX::Zero(2 * mb, 2 * nq);
      TTpi.block(0, 0, mb, mb).setIdentity();
      TTpi.block(mb, nq, mb, mb).setIdentity();
      MatX lhs = C.transpose() * W * C;
      MatX rhs = (TTpi * C).transpose() * Wnh * (TTpi * C);
      res_form.add(max_abs(lhs - rhs) / (1 + max_abs(lhs)));
      VecX XC = pr.nh->constrained_field(q, v);
      VecX Xnh = pr.ch->nonholonomic_field(z);
      res_field.add(max_abs(TTpi * XC - Xnh) / (1 + max_abs(Xnh)));
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " points over " << pairs.size() << " Chaplygin systems, " << ctx.seed_line()
     << "; Omega^C vs pull-back of Omega_nh = Omega_M - Xi (Xi by e:JK): residual " << res_form
     << "; T(T pi) X^C_H vs X^nh (reduced field from i_X Omega_nh = dh0): residual " << res_field
     << " (relative); tolerance 1e-10 (independent constructions on Q and on M, AD + linear solves)";
  return identity_result(max_of({res_form, res_field}), 1e-10, os.str());
}

}  // namespace

void register_mechanics_section2_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check("e:C", Kind::identity, check_C, F);
  r.add_check("second_c", Kind::identity, check_second_c, F,
              Erratum{"C^Omega = {X : K(P_ver X) in D^perp, T tau(P_hor X) in D^perp} (and, before it, first_c: "
                      "C = hl^mu(D) + vl(D))",
                      "C^Omega = {X : T tau X in D^perp, mu(K X, b) = mu(T tau X, II(b, u)) for all b in D_q}, "
                      "II(b, u) = (nabla_b U)^perp the second fundamental form of D (U a section of D with "
                      "U(q) = u). The printed set is right only where II(., u) = 0. The slip is in first_c: "
                      "hl^mu_u(b) is tangent to D only if II(b, u) = 0, so C is {(b, dPi[b]u + d) : b, d in D}, "
                      "not hl^mu(D) + vl(D). C^Omega is still isomorphic to D^perp + vl(D^perp) (by X -> "
                      "(T tau X, (K X)^perp)), and e:C and e:Pi hold",
                      "C built as a subspace of T D, C^Omega as its Omega-orthogonal complement (Omega by "
                      "geometry's riemannian_omega), at random points of the robot, snakeboard, rolling disk and "
                      "random systems: the printed conditions fail by O(1), the corrected ones hold to rounding "
                      "(claim detail)"});
  r.add_check("e:Pi", Kind::identity, check_Pi, F);
  r.add_check("sec2:nh-dynamics", Kind::identity, check_nh_dynamics, F);
  r.add_check("e:C-G", Kind::identity, check_C_G, F);
  r.add_check("prop:comp", Kind::identity, check_prop_comp, F);
}

}  // namespace nhdiff::verify
