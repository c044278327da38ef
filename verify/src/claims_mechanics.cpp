// Checks of the claims owned by the mechanics layer: the G-Chaplygin
// identities of Section 2 (evaluated on the robot, the rolling disk and
// seeded random abelian Chaplygin systems) and the robot of Section 5.1.
// Every quantity is computed by the general machinery (mechanics/chaplygin.hpp)
// from the metric, the connection and the group action; the paper's closed
// forms are compared only at the end.
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"
#include "structured_points.hpp"

namespace nhdiff::verify {

void register_mechanics_section2_claims(Registry& r);  // claims_mechanics_nh.cpp
void register_mechanics_examples_claims(Registry& r);  // claims_mechanics_examples.cpp

namespace {

using namespace nhdiff::mechanics;

VecX rand_vec(std::mt19937_64& rng, int n, double a) {
  std::uniform_real_distribution<double> U(-a, a);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = U(rng);
  return v;
}

/// Random robot parameters around the defaults (factors in [0.5, 2]); l of
/// either sign, l = 0 in one set of `zero_every`.
RobotParams rand_robot(std::mt19937_64& rng, int index, int zero_every = 5) {
  std::uniform_real_distribution<double> U(0.5, 2.0), L(-0.3, 0.3);
  RobotParams p;
  p.m0 *= U(rng);
  p.mw *= U(rng);
  p.Jw *= U(rng);
  p.R *= U(rng);
  p.c *= U(rng);
  p.l = (zero_every > 0 && index % zero_every == 0) ? 0.0 : L(rng);
  // J0 large enough for a positive definite metric: J0 m > (m0 l)².
  p.J0 = (p.m0 * p.m0 * p.l * p.l / p.m()) + 0.3 * U(rng);
  return p;
}

std::string robot_str(const RobotParams& p) {
  std::ostringstream os;
  os << "(m0=" << p.m0 << ", mw=" << p.mw << ", Jw=" << p.Jw << ", J0=" << p.J0 << ", l=" << p.l
     << ", R=" << p.R << ", c=" << p.c << ")";
  return os.str();
}

/// The paper's printed b (e:b-rob), coefficient of ∂ψ1 + ∂ψ2.
double printed_b_rob(const RobotParams& p) {
  const double m = p.m(), R = p.R, c = p.c;
  return p.l * p.m0 * std::pow(R, 3) /
         (p.Jw * (4 * c * c * p.Jw + m * 2 * c * c * R * R + 2 * p.J0 * R * R) + m * p.J0 * std::pow(R, 4));
}

/// A mixed population of Chaplygin systems for the Section-2 identities:
/// robots (non-abelian SE(2), some with l = 0), the rolling disk, and random
/// abelian systems on T² × R² (generic, non-diagonal, β not closed).
struct Population {
  std::vector<std::unique_ptr<ChaplyginModel>> models;
  std::vector<std::string> names;
  std::vector<int> group_dim;
  std::vector<bool> abelian;
};

Population population(std::mt19937_64& rng, int n_robot, int n_random) {
  Population pop;
  for (int i = 0; i < n_robot; ++i) {
    RobotParams p = rand_robot(rng, i);
    auto m = make_robot_model(p);
    m->set_fibre_point(rand_vec(rng, 3, 2.0));
    pop.models.push_back(std::move(m));
    pop.names.push_back("robot" + robot_str(p));
    pop.abelian.push_back(false);
  }
  {
    std::uniform_real_distribution<double> U(0.5, 2.0);
    RollingDiskParams d{U(rng), U(rng) * 0.5, U(rng) * 0.1, U(rng) * 0.05};
    pop.models.push_back(make_rolling_disk_model(d));
    pop.names.push_back("rolling_disk");
    pop.abelian.push_back(true);
  }
  for (int i = 0; i < n_random; ++i) {
    auto m = make_random_chaplygin_model(rng());
    m->set_fibre_point(rand_vec(rng, 2, 2.0));
    pop.models.push_back(std::move(m));
    pop.names.push_back("random_chaplygin");
    pop.abelian.push_back(true);
  }
  return pop;
}

// ---------------------------------------------------------------------------
Result check_xi_i(const Context& ctx) {
  // D = ker A = span{ξ1, ξ2}: A ξ_i = 0, A has full rank 3 (so ker A has
  // dimension 2), and the horizontal lift built from A alone reproduces ξ_i.
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res = Extremum::max("|A xi_i|, |hl(d_psi_i) - xi_i|");
  auto min_sv = Extremum::min("smallest singular value of A", 1e300);
  for (int s = 0; s < npts; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 4.0);
    MatX A = m->connection(q);
    VecX x1 = robot_xi1(p, q), x2 = robot_xi2(p, q);
    res.add(max_abs(A * x1));
    res.add(max_abs(A * x2));
    MatX H = m->horizontal_lift(q);
    res.add(max_abs(H.col(0) - x1));
    res.add(max_abs(H.col(1) - x2));
    Eigen::JacobiSVD<MatX> svd(A);
    min_sv.add(svd.singularValues()(2));
  }
  std::ostringstream os;
  os << npts << " random (parameter set, q) pairs, " << ctx.seed_line()
     << "; residual = max |A xi_i| and max |hl^A(d_psi_i) - xi_i| (entries O(1), |x|,|y| <= 4, a few"
        " flops each: rounding ~1e-15, tolerance 1e-12); rank A = 3 everywhere (min singular value "
     << min_sv << "), so ker A = span{xi1, xi2} has rank 2";
  if (!(min_sv > 1e-3)) return identity_result(1.0, 0.0, os.str() + " — rank drop");
  return identity_result(res, 1e-12, os.str());
}

Result check_robot_JK(const Context& ctx) {
  // ⟨J(q, v¹ξ1 + v²ξ2), Curv(∂ψ1, ∂ψ2)⟩ with Curv(X, Y) = −A([hor X, hor Y])
  // computed by AD, against the printed m0 l R³/(4c²)(v² − v¹).
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res_printed = Extremum::max("printed <J, Curv> error");
  auto res_corr = Extremum::max("corrected <J, Curv> residual");
  auto scale = Extremum::max("|printed <J, Curv>|");
  for (int s = 0; s < npts; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 4.0);
    VecX v = rand_vec(rng, 2, 1.0);
    VecX J = m->momentum(q, v(0) * robot_xi1(p, q) + v(1) * robot_xi2(p, q));
    auto C = m->curvature(q);
    double pair = 0.0;
    for (int a = 0; a < 3; ++a) pair += J(a) * C[a](0, 1);
    const double printed = p.m0 * p.l * std::pow(p.R, 3) / (4 * p.c * p.c) * (v(1) - v(0));
    res_printed.add(std::abs(pair - printed));
    res_corr.add(std::abs(pair + printed));
    scale.add(std::abs(printed));
  }
  std::ostringstream os;
  os << npts << " random (parameters, q, v), 1 in 5 with l = 0, " << ctx.seed_line()
     << "; Curv by AD of the bracket of horizontal lifts (CLAIMS.md convention Curv = -A([hor X, hor Y]))."
        " Printed value: max error "
     << res_printed << " (values up to " << scale << "); corrected value m0 l R^3/(4c^2)(v1 - v2): residual "
     << res_corr << ", tolerance 1e-12 (O(1) quantities through ~10^3 flops of AD)."
        " The sign is decided on the convention-free drift b (see e:b-rob), whose printed sign is also wrong;"
        " l = 0 sets give 0.";
  return identity_result(res_corr, 1e-12, os.str(), /*corrected=*/res_printed > 1e-6);
}

Result check_u_i(const Context& ctx) {
  // Gram–Schmidt of ∂ψ1, ∂ψ2 for μ0 (μ0 built from μ and hl^A) against the
  // printed u1, u2 (e:u_i, e:u_i a).
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res = Extremum::max("u_a residual");
  for (int s = 0; s < npts; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    m->set_fibre_point(rand_vec(rng, 3, 3.0));
    VecX x = rand_vec(rng, 2, 4.0);
    MatX U = m->frame(x);
    const double Jw = p.Jw, M = p.m(), R = p.R, c = p.c, J0 = p.J0;
    const double d1 = Jw + M * R * R / 4 + J0 * R * R / (4 * c * c);
    VecX u1(2), u2(2);
    u1 << 1.0 / std::sqrt(d1), 0.0;
    const double n2 =
        (Jw * (Jw + M * R * R / 2 + J0 * R * R / (2 * c * c)) + M * J0 * std::pow(R, 4) / (4 * c * c)) / d1;
    const double k = (M * R * R / 4 - J0 * R * R / (4 * c * c)) / d1;
    u2 << -k / std::sqrt(n2), 1.0 / std::sqrt(n2);
    res.add(max_abs(U.col(0) - u1) * std::sqrt(d1));
    res.add(max_abs(U.col(1) - u2) * std::sqrt(n2));
  }
  std::ostringstream os;
  os << npts << " random (parameters, x, fibre point), " << ctx.seed_line()
     << "; residual = max |u_a(machinery) - u_a(printed)| relative to |u_a|; tolerance 1e-12 (rounding of a"
        " 2x2 Gram-Schmidt of O(1) entries)";
  return identity_result(res, 1e-12, os.str());
}

Result check_lem_b(const Context& ctx) {
  // b of e:AM (convention free: Σ ∇^{μ0}_{u_a}u_a − ∇^M_{u_a}u_a with ∇^M
  // from Π∇^μ on horizontal lifts) against μ0^{-1}β (β by e:beta2).
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 10 : 30, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 7 : 20;
  auto res = Extremum::max("b vs mu0^-1 beta residual");
  auto scale = Extremum::max("|b|");
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, 2, 4.0);
      VecX b = m->drift(x), bb = m->drift_from_beta(x);
      res.add(max_abs(b - bb) / (1.0 + max_abs(b)));
      scale.add(max_abs(b));
      ++n;
    }
  std::ostringstream os;
  os << n << " points over " << pop.models.size()
     << " systems (robots with random parameters incl. l = 0, rolling disk, random abelian Chaplygin"
        " systems with non-closed beta), "
     << ctx.seed_line() << "; |b| up to " << scale
     << "; residual relative to 1+|b|; tolerance 1e-10 (both sides AD through second derivatives of mu,"
        " ~10^4 flops on O(1) data)";
  return identity_result(res, 1e-10, os.str());
}

Result check_b_rob(const Context& ctx) {
  // The robot's drift by e:AM against the printed e:b-rob; and no preserved
  // measure for l ≠ 0 (β closed with non-zero periods), b = 0 for l = 0.
  auto rng = ctx.rng();
  const int nsets = ctx.quick ? 100 : 500;
  auto res_printed = Extremum::max("printed b error");
  auto res_corr = Extremum::max("corrected b residual");
  auto b_l0 = Extremum::max("|b| at l = 0");
  auto scale = Extremum::max("|printed b|");
  int verdict_errors = 0, n_measure = 0;
  for (int s = 0; s < nsets; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    m->set_fibre_point(rand_vec(rng, 3, 3.0));
    VecX x = rand_vec(rng, 2, 4.0);
    VecX b = m->drift(x);
    const double pb = printed_b_rob(p);
    for (int i = 0; i < 2; ++i) {
      res_printed.add(std::abs(b(i) - pb) / (1 + std::abs(pb)));
      res_corr.add(std::abs(b(i) + pb) / (1 + std::abs(pb)));
    }
    scale.add(std::abs(pb));
    if (p.l == 0.0) b_l0.add(max_abs(b));
    if (s < (ctx.quick ? 10 : 40)) {
      MeasureOptions mo;
      mo.closed_samples = 4;
      mo.div_samples = 2;
      MeasureResult mr = measure_on_torus(*m, {}, mo);
      ++n_measure;
      const bool expect = (p.l == 0.0);
      if (mr.preserved_measure != expect || !mr.beta_closed) ++verdict_errors;
    }
  }
  std::ostringstream os;
  os << nsets << " random parameter sets (1 in 5 with l = 0) at random (x, fibre point), " << ctx.seed_line()
     << ". Printed b: max relative error " << res_printed << " (|b| up to " << scale
     << "); corrected b = -(printed): residual " << res_corr
     << ", tolerance 1e-10 (AD through second derivatives, ~10^4 flops). max |b| at l = 0: " << b_l0
     << ". Measure verdict (beta closed, periods zero iff l = 0) on " << n_measure
     << " sets: " << verdict_errors << " wrong.";
  if (verdict_errors > 0 || b_l0 > 1e-12) return identity_result(1.0, 0.0, os.str());
  return identity_result(res_corr, 1e-10, os.str(), /*corrected=*/res_printed > 1e-6);
}

Result check_beta2(const Context& ctx) {
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res = Extremum::max("beta1 vs beta2 residual");
  auto scale = Extremum::max("|beta|");
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, 2, 4.0);
      VecX b1 = m->beta_by_divergence(x), b2 = m->beta(x);
      res.add(max_abs(b1 - b2) / (1.0 + max_abs(b2)));
      scale.add(max_abs(b2));
      ++n;
    }
  // Structured points (exact zeros; the particle with constant metric).
  auto res_s = Extremum::max("beta1 vs beta2 residual at structured points");
  int n_s = 0;
  const int nsys_s = structured::for_each_model(pop.models, [&](const ChaplyginModel& m) {
    for (const VecX& x : structured::base_points()) {
      VecX b1 = m.beta_by_divergence(x), b2 = m.beta(x);
      res_s.add(max_abs(b1 - b2) / (1.0 + max_abs(b2)));
      ++n_s;
    }
  });
  res.add(res_s);
  std::ostringstream os;
  os << n << " random points over " << pop.models.size() << " systems and " << n_s
     << " structured points (origin, axes, zero fibre point) over " << nsys_s
     << " systems including the non-holonomic particle (structured residual " << res_s << "), " << ctx.seed_line()
     << "; beta by e:beta1 (-div of X^nh for the Sasaki volume, by AD through geometry::SasakiMetric) vs"
        " e:beta2 (orthonormal-frame formula with J and Curv); |beta| up to "
     << scale << "; relative residual, tolerance 1e-10 (AD, ~10^4 flops)";
  return identity_result(res, 1e-10, os.str());
}

Result check_lem_div(const Context& ctx) {
  // (1) div_σ X is fibre linear; (2) it equals −Σ_i Ξ(u_i)(X(u), u_i^h),
  // with Ξ the correction form and X the reduced field (Tτ u_i^h = u_i).
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_lin = Extremum::max("fibre-linearity residual of div");
  auto res_formula = Extremum::max("div formula residual");
  auto scale = Extremum::max("|div|");
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, 2, 4.0);
      VecX u = rand_vec(rng, 2, 1.5), w = rand_vec(rng, 2, 1.5);
      std::uniform_real_distribution<double> U(-2, 2);
      const double a = U(rng), c = U(rng);
      auto div = [&](const VecX& v) {
        VecX z(4);
        z << x, v;
        return m->sasaki_divergence(z);
      };
      const double du = div(u), dw = div(w), dmix = div(a * u + c * w);
      res_lin.add(std::abs(dmix - a * du - c * dw) / (1 + std::abs(dmix)));
      // formula side
      VecX z(4);
      z << x, u;
      VecX X = m->nonholonomic_field(z);
      MatX Ufr = m->frame(x);
      double f = 0.0;
      for (int i = 0; i < 2; ++i) {
        MatX Xi = m->correction(m->lift(x), Ufr.col(i));  // Ξ(u_i), 4×4 on T_{(x,·)}TM
        VecX uh(4);  // horizontal lift of u_i at (x, u): (u_i, −Γ(u, u_i))
        Tensor3<double> G = m->christoffel_base(x);
        uh.head(2) = Ufr.col(i);
        uh.tail(2) = -geometry::contract(G, u, VecX(Ufr.col(i)));
        f -= X.dot(Xi * uh);
      }
      res_formula.add(std::abs(du - f) / (1 + std::abs(du)));
      scale.add(std::abs(du));
      ++n;
    }
  // Structured points: velocities with exact zeros at base points with exact
  // zeros; linearity is tested on pairs of them (u, w) with a = 2, c = −3.
  auto res_s = Extremum::max("div linearity and formula residual at structured points");
  int n_s = 0;
  const int nsys_s = structured::for_each_model(pop.models, [&](const ChaplyginModel& m) {
    const auto us = structured::velocities();
    for (const VecX& x : structured::base_points())
      for (size_t i = 0; i < us.size(); ++i) {
        const VecX& u = us[i];
        const VecX& w = us[(i + 1) % us.size()];
        auto div = [&](const VecX& v) {
          VecX z(4);
          z << x, v;
          return m.sasaki_divergence(z);
        };
        const double du = div(u), dmix = div(2.0 * u - 3.0 * w);
        res_s.add(std::abs(dmix - 2.0 * du + 3.0 * div(w)) / (1 + std::abs(dmix)));
        VecX z(4);
        z << x, u;
        VecX X = m.nonholonomic_field(z);
        MatX Ufr = m.frame(x);
        Tensor3<double> G = m.christoffel_base(x);
        double f = 0.0;
        for (int k = 0; k < 2; ++k) {
          MatX Xi = m.correction(m.lift(x), Ufr.col(k));
          VecX uh(4);
          uh.head(2) = Ufr.col(k);
          uh.tail(2) = -geometry::contract(G, u, VecX(Ufr.col(k)));
          f -= X.dot(Xi * uh);
        }
        res_s.add(std::abs(du - f) / (1 + std::abs(du)));
        ++n_s;
      }
  });
  res_formula.add(res_s);
  std::ostringstream os;
  os << n << " random points (x, u, w, a, c) over " << pop.models.size() << " systems and " << n_s
     << " structured (x, u) with exact zeros over " << nsys_s
     << " systems including the non-holonomic particle (structured residual " << res_s << "), " << ctx.seed_line()
     << "; div_sigma X by AD of the Sasaki metric's Christoffel symbols (geometry layer) vs -sum_i"
        " Xi(u_i)(X(u), u_i^h) with Xi from J and Curv; |div| up to "
     << scale << "; fibre-linearity residual " << res_lin << ", formula residual " << res_formula
     << ", both relative to 1+|div|, tolerance 1e-10 (AD, ~10^4 flops)";
  return identity_result(max_of({res_lin, res_formula}), 1e-10, os.str());
}

Result check_JK(const Context& ctx) {
  // Ξ(u) does not depend on q ∈ π^{-1}(x) (non-abelian robot and abelian
  // systems); for abelian G it equals correction_form_abelian with
  // Curv_0 = dA on horizontal lifts (dA by AD of the connection matrix —
  // an independent route from the bracket of horizontal lifts).
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_fib = Extremum::max("fibre-independence residual of Xi");
  auto res_ab = Extremum::max("abelian-form residual of Xi");
  auto scale = Extremum::max("|Xi|");
  int n = 0;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = pop.models[k];
    const int nq = m->dim_q(), mb = m->dim_base(), kg = m->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, mb, 4.0), u = rand_vec(rng, mb, 1.5);
      VecX q1 = lift_point<double>(x, rand_vec(rng, kg, 4.0));
      VecX q2 = lift_point<double>(x, rand_vec(rng, kg, 4.0));
      MatX X1 = m->correction(q1, u), X2 = m->correction(q2, u);
      res_fib.add(max_abs(X1 - X2) / (1 + max_abs(X1)));
      scale.add(max_abs(X1));
      if (pop.abelian[k]) {
        auto dA = m->connection_derivative(q1);  // dA[l](a, j) = ∂_l A^a_j
        MatX H = m->horizontal_lift(q1);
        VecX J = m->momentum(q1, H * u);
        MatX Xab = MatX::Zero(mb, mb);
        for (int i = 0; i < mb; ++i)
          for (int j = 0; j < mb; ++j)
            for (int a = 0; a < kg; ++a) {
              double c = 0.0;  // dA^a(H_i, H_j) = Σ (∂_l A^a_r − ∂_r A^a_l) H_i^l H_j^r
              for (int l = 0; l < nq; ++l)
                for (int rr = 0; rr < nq; ++rr) c += (dA[l](a, rr) - dA[rr](a, l)) * H(l, i) * H(rr, j);
              Xab(i, j) += J(a) * c;
            }
        res_ab.add(max_abs(Xab - X1.topLeftCorner(mb, mb)) / (1 + max_abs(X1)));
      }
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " (system, x, u, two fibre points) samples over " << pop.models.size()
     << " systems (robots: SE(2) non-abelian; rolling disk and random systems: abelian R^2), " << ctx.seed_line()
     << "; |Xi| up to " << scale << "; fibre-independence residual " << res_fib
     << ", abelian-form residual (J . dA(hl, hl)) " << res_ab
     << ", relative to 1+|Xi|, tolerance 1e-11 (AD first derivatives, ~10^3 flops)";
  return identity_result(max_of({res_fib, res_ab}), 1e-11, os.str());
}

Result check_mu0_isometry(const Context& ctx) {
  // For d ∈ D_q spanned WITHOUT hl (ξ-fields for the robot, the null space
  // of A by SVD for the others): μ(d, d) = μ0(Tπ d, Tπ d), and μ0 is the
  // same at two points of the fibre.
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 10 : 30;
  auto res_iso = Extremum::max("mu0 isometry residual");
  auto res_well = Extremum::max("mu0 well-definedness residual");
  int n = 0;
  for (auto& m : pop.models) {
    const int mb = m->dim_base(), kg = m->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, mb, 4.0);
      VecX q = lift_point<double>(x, rand_vec(rng, kg, 4.0));
      VecX q2 = lift_point<double>(x, rand_vec(rng, kg, 4.0));
      Eigen::JacobiSVD<MatX> svd(m->connection(q), Eigen::ComputeFullV);
      MatX N = svd.matrixV().rightCols(mb);  // basis of ker A
      VecX d = N * rand_vec(rng, mb, 1.0);
      const double lhs = d.dot(m->metric(q) * d);
      VecX dx = d.head(mb);
      MatX mu0 = m->reduced_metric(q), mu0b = m->reduced_metric(q2);
      const double rhs = dx.dot(mu0 * dx);
      res_iso.add(std::abs(lhs - rhs) / (1 + std::abs(lhs)));
      res_well.add(max_abs(mu0 - mu0b) / (1 + max_abs(mu0)));
      ++n;
    }
  }
  std::ostringstream os;
  os << n << " samples over " << pop.models.size() << " systems, " << ctx.seed_line()
     << "; isometry residual |mu(d,d) - mu0(Tpi d, Tpi d)| " << res_iso << ", well-definedness residual "
     << res_well << " (relative); tolerance 1e-12 (rounding of 5x5 products and an SVD)";
  return identity_result(max_of({res_iso, res_well}), 1e-12, os.str());
}

Result check_N1(const Context& ctx) {
  // div_σ(N X) = N (⟨d log N, X⟩ + div_σ X) for random positive densities
  // N = exp(trig polynomial), both sides by AD (product through the
  // divergence vs separate gradient and divergence).
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 6 : 20, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 9 : 20;
  auto res = Extremum::max("div(N X) residual");
  auto scale = Extremum::max("|div(N X)|");
  int n = 0;
  std::uniform_real_distribution<double> U(-1, 1), P(0, 6.283185307179586);
  std::uniform_int_distribution<int> K(-2, 2);
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      MatX modes(3, 4);
      for (int r = 0; r < 3; ++r) modes.row(r) << 0.7 * U(rng), P(rng), K(rng), K(rng);
      VecX x = rand_vec(rng, 2, 4.0), u = rand_vec(rng, 2, 1.5);
      VecX z(4);
      z << x, u;
      const double lhs = m->trig_density_divergence(z, modes);
      const double N = std::exp(ChaplyginModel::trig_log_density(x, modes));
      VecX X = m->nonholonomic_field(z);
      const double rhs =
          N * (ChaplyginModel::trig_log_density_gradient(x, modes).dot(X.head(2)) + m->sasaki_divergence(z));
      res.add(std::abs(lhs - rhs) / (1 + std::abs(lhs)));
      scale.add(std::abs(lhs));
      ++n;
    }
  // Structured z = (x, u) with exact zeros, one random N each.
  auto res_s = Extremum::max("div(N X) residual at structured points");
  int n_s = 0;
  const int nsys_s = structured::for_each_model(pop.models, [&](const ChaplyginModel& m) {
    for (const VecX& x : structured::base_points())
      for (const VecX& u : structured::velocities()) {
        MatX modes(3, 4);
        for (int r = 0; r < 3; ++r) modes.row(r) << 0.7 * U(rng), P(rng), K(rng), K(rng);
        VecX z(4);
        z << x, u;
        const double lhs = m.trig_density_divergence(z, modes);
        const double N = std::exp(ChaplyginModel::trig_log_density(x, modes));
        VecX X = m.nonholonomic_field(z);
        const double rhs =
            N * (ChaplyginModel::trig_log_density_gradient(x, modes).dot(X.head(2)) + m.sasaki_divergence(z));
        res_s.add(std::abs(lhs - rhs) / (1 + std::abs(lhs)));
        ++n_s;
      }
  });
  res.add(res_s);
  std::ostringstream os;
  os << n << " random (system, z, random N) samples over " << pop.models.size() << " systems and " << n_s
     << " structured z with exact zeros over " << nsys_s
     << " systems including the non-holonomic particle (structured residual " << res_s << "), " << ctx.seed_line()
     << "; |div(N X)| up to " << scale << "; relative residual, tolerance 1e-10 (AD, ~10^4 flops)."
        " Hence L_X(N vol_sigma) = div(N X) vol_sigma vanishes iff <d log N, X> + div X = 0.";
  return identity_result(res, 1e-10, os.str());
}

Result check_prop_pm(const Context& ctx) {
  // Verdicts: robot l ≠ 0 (β closed, non-zero periods → no measure); robot
  // l = 0 and rolling disk (β exact → N = e^F, div(N X) = 0); random systems
  // (β not closed → no measure).  The exact case with a NON-trivial N is the
  // Chaplygin ball (ex:chaplygin-ball).
  auto rng = ctx.rng();
  const int nsets = ctx.quick ? 6 : 20;
  int wrong = 0, n_with = 0, n_without = 0;
  auto div_res = Extremum::max("|div(N X)| with beta exact");
  auto min_period = Extremum::min("max period of beta", 1e300);
  auto min_dbeta = Extremum::min("max |d beta|", 1e300);
  MeasureOptions mo;
  mo.closed_samples = ctx.quick ? 6 : 24;
  mo.div_samples = ctx.quick ? 3 : 8;
  mo.seed = rng();
  for (int s = 0; s < nsets; ++s) {
    RobotParams p = rand_robot(rng, s, 2);
    auto m = make_robot_model(p);
    MeasureResult r = measure_on_torus(*m, {VecX::Zero(2)}, mo);
    const bool expect = p.l == 0.0;
    if (r.preserved_measure != expect || !r.beta_closed) ++wrong;
    if (r.preserved_measure) {
      ++n_with;
      div_res.add(r.div_residual.value_or(1.0));
    } else {
      ++n_without;
      min_period.add(max_of({std::abs(r.periods[0]), std::abs(r.periods[1])}));
    }
  }
  {
    auto d = make_rolling_disk_model(RollingDiskParams{});
    MeasureResult r = measure_on_torus(*d, {VecX::Zero(2)}, mo);
    if (!r.preserved_measure) ++wrong;
    ++n_with;
    div_res.add(r.div_residual.value_or(1.0));
  }
  for (int s = 0; s < nsets; ++s) {
    auto m = make_random_chaplygin_model(rng());
    MeasureResult r = measure_on_torus(*m, {}, mo);
    if (r.preserved_measure || r.beta_closed) ++wrong;
    ++n_without;
    min_dbeta.add(r.closed_residual);
  }
  // A system with an exact, NON-zero beta: Chaplygin's ball (base SO(3)).
  double ball_div = 1.0;
  {
    const SystemInfo& ball = system_registry().at("chaplygin_ball");
    MeasureResult r = ball.measure(resolve_params(ball, {}), {});
    if (!r.preserved_measure) ++wrong;
    ++n_with;
    ball_div = r.div_residual.value_or(1.0);
    div_res.add(ball_div);
  }
  // The measure-exists branch at structured points, with β ≠ 0: the
  // non-holonomic particles (N = (1 + f²)^{-1/2}), plus the robot with l = 0
  // and the rolling disk; div_σ(N X) with N = e^F, F by line integration of
  // β from the origin, at z with exact zeros.
  auto div_s = Extremum::max("|div(N X)| at structured points");
  int n_s = 0;
  {
    std::vector<std::unique_ptr<ChaplyginModel>> exact;
    RobotParams p0;
    p0.l = 0.0;
    exact.push_back(make_robot_model(p0));
    exact.push_back(make_rolling_disk_model(RollingDiskParams{}));
    structured::for_each_model(exact, [&](const ChaplyginModel& m) {
      for (const VecX& x : structured::base_points())
        for (const VecX& u : structured::velocities()) {
          VecX z(4);
          z << x, u;
          div_s.add(std::abs(m.density_divergence(z, VecX::Zero(2))));
          ++n_s;
        }
    });
  }
  div_res.add(div_s);
  std::ostringstream os;
  os << ctx.seed_line() << "; " << n_s
     << " structured points of TM (exact zeros) on the non-holonomic particles f = y and f = 0.8 sin y"
        " (beta != 0, N = (1 + f^2)^(-1/2)), the robot with l = 0 and the rolling disk: max |div(N X)| "
     << div_s << "; " << n_with
     << " systems with beta exact (robot l = 0, rolling disk: beta = 0; Chaplygin ball: beta != 0, N non-constant,"
        " max |div(N X)| "
     << ball_div << "): max |div(N X)| "
     << div_res << " at sampled points of TM (tolerance 1e-10, AD); " << n_without
     << " without (robot l != 0: beta closed, smallest max period " << min_period
     << "; random Chaplygin systems: smallest max |d beta| " << min_dbeta
     << "); wrong verdicts: " << wrong
     << ". Without exactness no N exists: <d log N, X> + div X = (d log N - beta)(u) cannot vanish when beta"
        " has a non-zero period or d beta != 0.";
  if (wrong > 0) return identity_result(1.0, 0.0, os.str());
  return identity_result(div_res, 1e-10, os.str());
}

Result check_lm_nh_vf(const Context& ctx) {
  // Tτ X = Tτ X0 = u and K(X − X0) = −Σ_i Ξ(u)(X, u_i^h) u_i, i.e.
  // P_ver(X − X0) = −Σ Ξ(u)(X, u_i^h) u_i^v.
  auto rng = ctx.rng();
  Population pop = population(rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_t = Extremum::max("|T tau X - u|");
  auto res_v = Extremum::max("vertical-part residual");
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = rand_vec(rng, 2, 4.0), u = rand_vec(rng, 2, 1.5);
      VecX z(4);
      z << x, u;
      VecX X = m->nonholonomic_field(z), X0 = m->hamiltonian_field(z);
      res_t.add(max_abs(X.head(2) - u));
      res_t.add(max_abs(X0.head(2) - u));
      Tensor3<double> G = m->christoffel_base(x);
      VecX D = X - X0;
      VecX K = D.tail(2) + geometry::contract(G, u, VecX(D.head(2)));
      MatX Ufr = m->frame(x);
      MatX Xi = m->correction(m->lift(x), u);
      VecX rhs = VecX::Zero(2);
      for (int i = 0; i < 2; ++i) {
        VecX uh(4);
        uh.head(2) = Ufr.col(i);
        uh.tail(2) = -geometry::contract(G, u, VecX(Ufr.col(i)));
        rhs -= X.dot(Xi * uh) * Ufr.col(i);
      }
      res_v.add(max_abs(K - rhs) / (1 + max_abs(K)));
      ++n;
    }
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line()
     << "; X from i_X(Omega_M - Xi) = dH, X0 from i_X0 Omega_M = dH (Omega_M = geometry's riemannian_omega);"
        " |T tau X - u| residual "
     << res_t << ", vertical-part residual " << res_v << " (relative); tolerance 1e-11 (linear solve of a"
        " 4x4 system of O(1) entries)";
  return identity_result(max_of({res_t, res_v}), 1e-11, os.str());
}

}  // namespace

void register_mechanics_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check("e:xi_i", Kind::identity, check_xi_i, F);
  r.add_check("sec5:robot-JK", Kind::identity, check_robot_JK, F,
              Erratum{"<J(q, v^1 xi_1 + v^2 xi_2), Curv^A(d_psi1, d_psi2)> = m0 l R^3/(4c^2) (v^2 - v^1)",
                      "<J(q, v^1 xi_1 + v^2 xi_2), Curv^A(d_psi1, d_psi2)> = m0 l R^3/(4c^2) (v^1 - v^2) "
                      "with Curv^A(X,Y) = -A([hor X, hor Y]) (CLAIMS.md); the printed sign would need the "
                      "opposite curvature convention, but then lem:b (b = mu0^{-1} beta) fails by a sign, and "
                      "the convention-free drift b of e:AM has the sign opposite to e:b-rob as printed",
                      "AD of the bracket of horizontal lifts built from A alone, at random parameter sets and "
                      "points (residual in the claim detail); the convention-free b agrees with mu0^{-1}beta "
                      "under this convention (lem:b) and with the SymPy derivation verify/symbolic/robot_chaplygin.py "
                      "(out/robot_chaplygin.json: pairing = m0 l R^3 (v1 - v2)/(4c^2), ratio to the print -1)"});
  r.add_check("e:u_i", Kind::identity, check_u_i, F);
  r.add_check("lem:b", Kind::identity, check_lem_b, F);
  r.add_check("e:b-rob", Kind::identity, check_b_rob, F,
              Erratum{"b = l m0 R^3 (Jw(4c^2 Jw + 2c^2 m R^2 + 2 J0 R^2) + m J0 R^4)^{-1} (d_psi1 + d_psi2)",
                      "b = - l m0 R^3 (Jw(4c^2 Jw + 2c^2 m R^2 + 2 J0 R^2) + m J0 R^4)^{-1} (d_psi1 + d_psi2): "
                      "the magnitude is right, the sign is wrong. With the paper's orientation (the robot moves "
                      "along +(cos theta, sin theta) when the wheels turn backwards) and the centre of mass at "
                      "(x, y) + l (cos theta, sin theta), the noisy cart drifts towards the side of its centre "
                      "of mass. No preserved measure for l != 0 holds as stated",
                      "b computed by the convention-free expression of e:AM (Levi-Civita of mu0 minus the "
                      "non-holonomic connection Pi nabla^mu on horizontal lifts) at random parameter sets; "
                      "equals mu0^{-1}beta (lem:b); the SymPy derivation from the same metric, A and SE(2) action "
                      "(verify/symbolic/robot_chaplygin.py, out/robot_chaplygin.json, ratio to the print -1) "
                      "gives the same b, and mechanics/tests/test_chaplygin.cpp checks the machinery against it"});
  r.add_check("e:beta2", Kind::identity, check_beta2, F);
  r.add_check("lem:div", Kind::identity, check_lem_div, F);
  r.add_check("e:JK", Kind::identity, check_JK, F);
  r.add_check("sec2:mu0-isometry", Kind::identity, check_mu0_isometry, F);
  r.add_check("e:N1", Kind::identity, check_N1, F);
  r.add_check("prop:pm", Kind::identity, check_prop_pm, F);
  r.add_check("lm:nh-vf", Kind::identity, check_lm_nh_vf, F);
  register_mechanics_section2_claims(r);
  register_mechanics_examples_claims(r);
}

}  // namespace nhdiff::verify
