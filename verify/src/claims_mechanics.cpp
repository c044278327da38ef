// Checks of the claims owned by the mechanics layer: the G-Chaplygin
// identities of Section 2 (evaluated on the robot, the rolling disk and
// seeded random abelian Chaplygin systems) and the robot of Section 5.1.
// Every quantity is computed by the general machinery (mechanics/chaplygin.hpp)
// from the metric, the connection and the group action; the paper's closed
// forms are compared only at the end.
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "claims_mechanics_common.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"
#include "structured_points.hpp"
#include "symbolic_anchors.hpp"

namespace nhdiff::verify {

void register_mechanics_section2_claims(Registry& r);  // claims_mechanics_nh.cpp
void register_mechanics_examples_claims(Registry& r);  // claims_mechanics_examples.cpp

namespace {

using namespace nhdiff::mechanics;
using namespace mcheck;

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
         (p.Jw * (4 * c * c * p.Jw + m * 2 * c * c * R * R + 2 * p.J0 * R * R) +
          m * p.J0 * std::pow(R, 4));
}

/// A mixed population of Chaplygin systems for the Section-2 identities:
/// robots (non-abelian SE(2), some with l = 0), the rolling disk, and random
/// abelian systems on T² × R² (generic, non-diagonal, β not closed).
struct Population {
  /// The models the checks evaluate (const: a system under test's model is
  /// shared with its registry entry).
  std::vector<std::shared_ptr<const ChaplyginModel>> models;
  /// The built-in population's models, mutable (the structured points set
  /// their fibre point); empty for a system under test.
  std::vector<std::unique_ptr<ChaplyginModel>> owned;
  std::vector<std::string> names;
  std::vector<int> group_dim;
  std::vector<bool> abelian;
};

/// The claim's own population, or (verify --system) the system under test
/// alone.  The models are in `models` and, for the built-in population, in
/// `owned` too (the same objects).
Population population(const Context& ctx, std::mt19937_64& rng, int n_robot, int n_random) {
  Population pop;
  if (ctx.system) {
    pop.models.push_back(ctx.system->model);
    pop.names.push_back(ctx.system->name);
    pop.abelian.push_back(false);  // not used by the general checks that take a system
    return pop;
  }
  for (int i = 0; i < n_robot; ++i) {
    RobotParams p = rand_robot(rng, i);
    auto m = make_robot_model(p);
    m->set_fibre_point(rand_vec(rng, 3, 2.0));
    pop.owned.push_back(std::move(m));
    pop.names.push_back("robot" + robot_str(p));
    pop.abelian.push_back(false);
  }
  {
    std::uniform_real_distribution<double> U(0.5, 2.0);
    RollingDiskParams d{U(rng), U(rng) * 0.5, U(rng) * 0.1, U(rng) * 0.05};
    pop.owned.push_back(make_rolling_disk_model(d));
    pop.names.push_back("rolling_disk");
    pop.abelian.push_back(true);
  }
  for (int i = 0; i < n_random; ++i) {
    auto m = make_random_chaplygin_model(rng());
    m->set_fibre_point(rand_vec(rng, 2, 2.0));
    pop.owned.push_back(std::move(m));
    pop.names.push_back("random_chaplygin");
    pop.abelian.push_back(true);
  }
  // The checks read `models`; a shared_ptr that does not own (the
  // population's unique_ptrs do, and outlive the check's loops).
  for (auto& m : pop.owned)
    pop.models.emplace_back(std::shared_ptr<const ChaplyginModel>(), m.get());
  return pop;
}

/// The system under test's model (verify --system), or nullptr.
const ChaplyginModel* system_model(const Context& ctx) {
  return ctx.system ? ctx.system->model.get() : nullptr;
}

/// A random base point: the system under test's, by its declared topology
/// (verify --system), or uniform in the claims' own box [−4, 4]^m.
VecX base_point(const Context& ctx, std::mt19937_64& rng, int mb) {
  return ctx.system ? ctx.system->random_base_point(rng) : rand_vec(rng, mb, 4.0);
}
/// A random fibre point, likewise ([−box, box]^k or [−4, 4]^k).
VecX fibre_point(const Context& ctx, std::mt19937_64& rng, int kg) {
  return ctx.system ? ctx.system->random_fibre_point(rng) : rand_vec(rng, kg, 4.0);
}

/// "N systems", or "1 system (NAME)" under verify --system.
std::string systems_line(const Context& ctx, const Population& pop) {
  if (ctx.system) return "1 system (" + ctx.system->name + ")";
  return std::to_string(pop.models.size()) + " systems";
}

/// "N systems including the non-holonomic particles", or the system under test.
std::string structured_systems(const Context& ctx, int nsys) {
  if (ctx.system) return "the system under test (" + ctx.system->name + ")";
  return std::to_string(nsys) + " systems including the non-holonomic particles";
}

// ---------------------------------------------------------------------------
// Sub-check helpers (issue #8 items 3 and 6).

/// Rank floor of the guards: a singular value below this (the matrices
/// have O(1) entries, rounding puts ~1e-16 in a zero singular value)
/// would mean a rank drop, not rounding.
constexpr double kRankFloor = 1e-3;

/// Condition of the solves an AD evaluation of a Chaplygin model goes
/// through at x (fibre point f0): the fibre block A_F of the connection
/// (horizontal lift), μ and μ0 (inverse metrics, Christoffel symbols).
double chap_kappa(const ChaplyginModel& m, const VecX& x) {
  const VecX q = m.lift(x);
  const int k = m.dim_group();
  return max_of(
      {cond(m.connection(q).rightCols(k)), cond(m.metric(q)), cond(m.reduced_metric_base(x))});
}

/// The committed SymPy derivation of the robot (verify/symbolic/robot_chaplygin.py,
/// out/robot_chaplygin.json): b and the J·Curv pairing at three parameter sets.
struct RobotAnchorCase {
  RobotParams p;
  double b = 0, b_printed = 0, pairing_v10 = 0, pairing_v01 = 0;
};

const std::vector<RobotAnchorCase>& robot_anchor() {
  static const std::vector<RobotAnchorCase> cases = [] {
    const auto j = nlohmann::json::parse(symbolic_anchor_json("robot_chaplygin"));
    std::vector<RobotAnchorCase> out;
    for (const auto& c : j.at("numbers").at("cases")) {
      RobotAnchorCase a;
      const auto& q = c.at("params");
      a.p.m0 = q.at("m0").get<double>();
      a.p.mw = q.at("mw").get<double>();
      a.p.Jw = q.at("Jw").get<double>();
      a.p.J0 = q.at("J0").get<double>();
      a.p.l = q.at("l").get<double>();
      a.p.R = q.at("R").get<double>();
      a.p.c = q.at("c").get<double>();
      a.b = c.at("b").at(0).get<double>();
      if (c.at("b").at(1).get<double>() != a.b)
        throw std::runtime_error("robot_chaplygin anchor: b must have equal components");
      a.b_printed = c.at("b_printed").get<double>();
      a.pairing_v10 = c.at("pairing_v10").get<double>();
      a.pairing_v01 = c.at("pairing_v01").get<double>();
      out.push_back(a);
    }
    if (out.empty()) throw std::runtime_error("robot_chaplygin anchor: no cases");
    return out;
  }();
  return cases;
}

/// μ0 of the robot in (ψ1, ψ2) by the closed form of the SymPy derivation
/// (out/robot_chaplygin.json, closed_forms.mu0), typed here: constant,
/// with equal diagonal entries.
MatX robot_mu0_closed_form(const RobotParams& p) {
  const double R2 = p.R * p.R, c2 = p.c * p.c;
  const double d = p.J0 * R2 / (4 * c2) + p.Jw + R2 * p.m0 / 4 + R2 * p.mw / 2;
  const double o = R2 * (-p.J0 + c2 * (p.m0 + 2 * p.mw)) / (4 * c2);
  MatX M(2, 2);
  M << d, o, o, d;
  return M;
}

// ---------------------------------------------------------------------------
Result check_xi_i(const Context& ctx) {
  // D = ker A = span{ξ1, ξ2}: A ξ_i = 0, A has full rank 3 (so ker A has
  // dimension 2), and the horizontal lift built from A alone reproduces ξ_i.
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res_A = Extremum::max("|A xi_i|");
  auto res_H = Extremum::max("|hl(d_psi_i) - xi_i|");
  auto miss = Extremum::max("|A xi_1| with the d_theta coefficient flipped");
  auto min_sv = Extremum::min("smallest singular value of A", 1e300);
  auto kappa = Extremum::max("cond(A_F)", 1.0);
  auto scale = Extremum::max("|A| |xi|", 1.0);
  for (int s = 0; s < npts; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 4.0);
    MatX A = m->connection(q);
    VecX x1 = robot_xi1(p, q), x2 = robot_xi2(p, q);
    res_A.add(max_abs(A * x1));
    res_A.add(max_abs(A * x2));
    MatX H = m->horizontal_lift(q);
    res_H.add(max_abs(H.col(0) - x1));
    res_H.add(max_abs(H.col(1) - x2));
    VecX x1f = x1;
    x1f(4) = -x1f(4);
    miss.add(max_abs(A * x1f));
    Eigen::JacobiSVD<MatX> svd(A);
    min_sv.add(svd.singularValues()(2));
    kappa.add(cond(A.rightCols(3)));
    scale.add(max_abs(A) * max_of({max_abs(x1), max_abs(x2)}));
  }
  // A ξ: 5 products and 4 sums per entry plus the trigonometric entries of A
  // and ξ (a few roundings each): 20 operations on numbers of size |A||ξ|.
  const tol::Tol tA = tol::rounding(20, scale);
  // hl = (I; −A_F^{-1} A_M): a 3×3 solve with measured cond(A_F).
  const tol::Tol tH = tol::algebraic(3, kappa, scale);
  Checks c;
  c.guard("rank A = 3", min_sv > kRankFloor,
          "smallest singular value of A " + num(min_sv) + " > " + num(kRankFloor) +
              ", so ker A = span{xi1, xi2} has rank 2");
  c.evidence("A xi_i = 0 with the printed xi_i", Method::closed_form, res_A, tA,
             "A from the robot's constraint one-form, xi_i the printed fields of e:xi_i");
  c.evidence("hl^A(d_psi_i) = xi_i", Method::closed_form, res_H, tH,
             "horizontal lift built from A alone against the printed xi_i");
  c.power("xi_1 with its d_theta coefficient's sign flipped is rejected", miss,
          kPowerMargin * tA.value, "the orientation slip +R/(2c) d_theta must leave ker A");
  std::ostringstream os;
  os << npts << " random (parameter set, q) pairs, 1 in 5 with l = 0, |x|, |y| <= 4, "
     << ctx.seed_line();
  c.printed_as("A xi_i = 0 with the printed xi_i");
  c.printed_as("hl^A(d_psi_i) = xi_i");
  return c.result(os.str());
}

Result check_robot_JK(const Context& ctx) {
  // ⟨J(q, v¹ξ1 + v²ξ2), Curv(∂ψ1, ∂ψ2)⟩ with Curv(X, Y) = −A([hor X, hor Y])
  // computed by AD, against the printed m0 l R³/(4c²)(v² − v¹).
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res_printed = Extremum::max("printed <J, Curv> error");
  auto res_corr = Extremum::max("corrected <J, Curv> residual");
  auto scale = Extremum::max("|printed <J, Curv>|");
  auto terms = Extremum::max("sum |J_a Curv^a|", 1.0);
  auto kappa = Extremum::max("cond(A_F)", 1.0);
  for (int s = 0; s < npts; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 4.0);
    VecX v = rand_vec(rng, 2, 1.0);
    VecX J = m->momentum(q, v(0) * robot_xi1(p, q) + v(1) * robot_xi2(p, q));
    auto C = m->curvature(q);
    double pair = 0.0, t = 0.0;
    for (int a = 0; a < 3; ++a) {
      pair += J(a) * C[a](0, 1);
      t += std::abs(J(a) * C[a](0, 1));
    }
    const double printed = p.m0 * p.l * std::pow(p.R, 3) / (4 * p.c * p.c) * (v(1) - v(0));
    res_printed.add(std::abs(pair - printed));
    res_corr.add(std::abs(pair + printed));
    scale.add(std::abs(printed));
    terms.add(t);
    kappa.add(cond(m->connection(q).rightCols(3)));
  }
  // The committed SymPy derivation at its three parameter sets, v = (1, 0), (0, 1).
  auto res_sym = Extremum::max("<J, Curv> vs SymPy anchor");
  for (const auto& a : robot_anchor()) {
    auto m = make_robot_model(a.p);
    VecX q = rand_vec(rng, 5, 4.0);
    auto C = m->curvature(q);
    for (int i = 0; i < 2; ++i) {
      VecX J = m->momentum(q, i == 0 ? robot_xi1(a.p, q) : robot_xi2(a.p, q));
      double pair = 0.0;
      for (int k = 0; k < 3; ++k) pair += J(k) * C[k](0, 1);
      res_sym.add(std::abs(pair - (i == 0 ? a.pairing_v10 : a.pairing_v01)));
    }
  }
  // Curv by AD of the bracket of horizontal lifts (~10^3 flops through the
  // 3×3 solve of hl), J = μ(v, ξ_Q): rounding on the size of the terms plus
  // the solve's error (measured cond(A_F)).
  const tol::Tol t = plus(tol::rounding(1e3, terms), tol::algebraic(3, kappa, terms));
  Checks c;
  c.evidence("corrected pairing m0 l R^3/(4c^2)(v1 - v2)", Method::closed_form, res_corr, t,
             "AD pairing against the sign-corrected closed form; l = 0 sets give 0");
  c.evidence(
      "pairing vs the SymPy anchor", Method::symbolic, res_sym, t,
      std::to_string(robot_anchor().size()) +
          " parameter sets of verify/symbolic/robot_chaplygin.py (out/robot_chaplygin.json), "
          "v = (1,0) and (0,1), at a random q");
  c.printed(
      "printed pairing m0 l R^3/(4c^2)(v2 - v1)", res_printed, t.value, kPowerMargin * t.value,
      "printed values up to " + num(scale) +
          "; the sign is decided on the convention-free drift b (e:b-rob), whose printed sign "
          "is also wrong");
  std::ostringstream os;
  os << npts << " random (parameters, q, v), 1 in 5 with l = 0, " << ctx.seed_line()
     << "; Curv by AD of the bracket of horizontal lifts (docs/conventions.md: Curv = -A([hor X, "
        "hor Y]))";
  return c.result(os.str());
}

Result check_u_i(const Context& ctx) {
  // Gram–Schmidt of ∂ψ1, ∂ψ2 for μ0 (μ0 built from μ and hl^A) against the
  // printed u1, u2 (e:u_i, e:u_i a).
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 200 : 2000;
  auto res = Extremum::max("u_a residual");
  auto miss = Extremum::max("u_a of mu restricted to the base coordinates");
  auto kappa = Extremum::max("cond(A_F)", 1.0);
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
    const double n2 = (Jw * (Jw + M * R * R / 2 + J0 * R * R / (2 * c * c)) +
                       M * J0 * std::pow(R, 4) / (4 * c * c)) /
                      d1;
    const double k = (M * R * R / 4 - J0 * R * R / (4 * c * c)) / d1;
    u2 << -k / std::sqrt(n2), 1.0 / std::sqrt(n2);
    res.add(max_abs(U.col(0) - u1) * std::sqrt(d1));
    res.add(max_abs(U.col(1) - u2) * std::sqrt(n2));
    // Alternative: Gram–Schmidt for the base block of μ (the lift forgotten).
    const MatX G = m->metric(m->lift(x)).topLeftCorner(2, 2);
    VecX w1(2), w2(2);
    w1 << 1.0 / std::sqrt(G(0, 0)), 0.0;
    const double g = G(0, 1) / G(0, 0), nn = std::sqrt(G(1, 1) - G(0, 1) * G(0, 1) / G(0, 0));
    w2 << -g / nn, 1.0 / nn;
    miss.add(max_of({max_abs(w1 - u1) * std::sqrt(d1), max_abs(w2 - u2) * std::sqrt(n2)}));
    kappa.add(cond(m->connection(m->lift(x)).rightCols(3)));
  }
  // 2×2 Gram–Schmidt and the printed formulas: ~50 flops of O(1) relative
  // size; μ0 = Hᵀ μ H through the 3×3 solve of hl (measured cond(A_F)).
  const tol::Tol t = ad_tol(50, 3, kappa);
  Checks c;
  c.evidence("u_a (Gram-Schmidt of mu0) = printed u_a", Method::closed_form, res, t,
             "relative to |u_a|");
  c.power("Gram-Schmidt of the base block of mu (lift forgotten) is rejected", miss,
          kPowerMargin * t.value, "mu0 = mu on horizontal lifts, not mu on d_psi");
  std::ostringstream os;
  os << npts << " random (parameters, x, fibre point), " << ctx.seed_line();
  c.printed_as("u_a (Gram-Schmidt of mu0) = printed u_a");
  return c.result(os.str());
}

Result check_lem_b(const Context& ctx) {
  // b of e:AM (convention free: Σ ∇^{μ0}_{u_a}u_a − ∇^M_{u_a}u_a with ∇^M
  // from Π∇^μ on horizontal lifts) against μ0^{-1}β (β by e:beta2).
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 10 : 30, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 7 : 20;
  auto res = Extremum::max("b vs mu0^-1 beta residual");
  auto miss = Extremum::max("b vs -mu0^-1 beta");
  auto sep = Extremum::max("2 |mu0^-1 beta|");
  auto scale = Extremum::max("|b|");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = base_point(ctx, rng, m->dim_base());
      VecX b = m->drift(x), bb = m->drift_from_beta(x);
      res.add(max_abs(b - bb) / (1.0 + max_abs(b)));
      miss.add(max_abs(b + bb) / (1.0 + max_abs(b)));
      sep.add(2 * max_abs(bb) / (1.0 + max_abs(b)));
      scale.add(max_abs(b));
      kappa.add(chap_kappa(*m, x));
      ++n;
    }
  // Both sides AD through second derivatives of μ (~10^4 flops on O(1) data),
  // through the solves of hl, μ^{-1}, μ0^{-1} (measured condition).
  const tol::Tol t = ad_tol(1e4, 5, kappa);
  Checks c;
  c.evidence("b (e:AM, convention free) = mu0^-1 beta (e:beta2)", Method::other_formula, res, t,
             "relative to 1+|b|; |b| up to " + num(scale));
  c.power_unless_degenerate("b = -mu0^-1 beta (curvature sign convention flipped) is rejected",
                            miss, kPowerMargin * t.value, sep, ctx.system != nullptr,
                            "random systems have beta != 0");
  std::ostringstream os;
  os << n << " points over " << pop.models.size()
     << (ctx.system ? " system (" + ctx.system->name + ")"
                    : std::string(" systems (robots with random parameters incl. l = 0, rolling "
                                  "disk, random abelian Chaplygin systems with non-closed beta)"))
     << ", " << ctx.seed_line();
  c.printed_as("b (e:AM, convention free) = mu0^-1 beta (e:beta2)");
  return c.result(os.str());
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
  auto kappa = Extremum::max("cond of the solves", 1.0);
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
    kappa.add(chap_kappa(*m, x));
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
  // The committed SymPy derivation at its three parameter sets.
  auto res_sym = Extremum::max("b vs SymPy anchor");
  auto miss_sym = Extremum::max("b vs the anchor's printed b");
  for (const auto& a : robot_anchor()) {
    auto m = make_robot_model(a.p);
    m->set_fibre_point(rand_vec(rng, 3, 3.0));
    VecX x = rand_vec(rng, 2, 4.0);
    VecX b = m->drift(x);
    kappa.add(chap_kappa(*m, x));
    for (int i = 0; i < 2; ++i) {
      res_sym.add(std::abs(b(i) - a.b) / (1 + std::abs(a.b)));
      miss_sym.add(std::abs(b(i) - a.b_printed) / (1 + std::abs(a.b)));
    }
  }
  // AD through second derivatives of μ (~10^4 flops) and the solves of hl
  // and μ0^{-1} (measured condition); relative to 1+|b|.
  const tol::Tol t = ad_tol(1e4, 5, kappa);
  Checks c;
  c.evidence("b = -(printed e:b-rob)", Method::closed_form, res_corr, t,
             "relative to 1+|b|, |b| up to " + num(scale));
  c.evidence("b vs the SymPy anchor", Method::symbolic, res_sym, t,
             std::to_string(robot_anchor().size()) +
                 " parameter sets of verify/symbolic/robot_chaplygin.py (out/robot_chaplygin.json) "
                 "at random "
                 "(x, fibre point)");
  c.evidence("b = 0 at l = 0", Method::closed_form, b_l0, t, "max |b| over the l = 0 sets");
  c.evidence(
      "measure verdict: beta closed, periods zero iff l = 0", Method::closed_form, verdict_errors,
      tol::fixed(0.5, "a count of wrong verdicts: none allowed (any count >= 1 exceeds 0.5)"),
      std::to_string(verdict_errors) + " wrong of " + std::to_string(n_measure) +
          " sets (b is proportional to l)");
  c.printed("printed e:b-rob (its sign)", res_printed, t.value, kPowerMargin * t.value,
            "relative error of the print");
  c.power("the anchor's printed b is rejected by the machinery", miss_sym, kPowerMargin * t.value,
          "b_printed of out/robot_chaplygin.json");
  std::ostringstream os;
  os << nsets << " random parameter sets (1 in 5 with l = 0) at random (x, fibre point), "
     << ctx.seed_line();
  return c.result(os.str());
}

Result check_beta2(const Context& ctx) {
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res = Extremum::max("beta1 vs beta2 residual");
  auto miss = Extremum::max("beta1 vs -beta2");
  auto sep = Extremum::max("2 |beta2|");
  auto scale = Extremum::max("|beta|");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      VecX x = base_point(ctx, rng, m->dim_base());
      VecX b1 = m->beta_by_divergence(x), b2 = m->beta(x);
      res.add(max_abs(b1 - b2) / (1.0 + max_abs(b2)));
      miss.add(max_abs(b1 + b2) / (1.0 + max_abs(b2)));
      sep.add(2 * max_abs(b2) / (1.0 + max_abs(b2)));
      scale.add(max_abs(b2));
      kappa.add(chap_kappa(*m, x));
      ++n;
    }
  // Structured points (exact zeros; the particle with constant metric):
  // the origin and the axes of the base of the population or of the system
  // under test.
  auto res_s = Extremum::max("beta1 vs beta2 residual at structured points");
  int n_s = 0;
  auto structured_at = [&](const ChaplyginModel& m) {
    for (const VecX& x : structured::base_points(m.dim_base())) {
      VecX b1 = m.beta_by_divergence(x), b2 = m.beta(x);
      res_s.add(max_abs(b1 - b2) / (1.0 + max_abs(b2)));
      kappa.add(chap_kappa(m, x));
      ++n_s;
    }
  };
  const int nsys_s =
      structured::for_each_model_or_system(system_model(ctx), pop.owned, structured_at);
  // AD through second derivatives (~10^4 flops on O(1) data) and the solves
  // of hl, μ^{-1}, μ0^{-1}; relative to 1+|β|.
  const tol::Tol t = ad_tol(1e4, 5, kappa);
  Checks c;
  c.evidence("e:beta1 (-div X^nh, Sasaki volume) = e:beta2 (frame formula)", Method::other_formula,
             res, t, "random points, relative to 1+|beta|, |beta| up to " + num(scale));
  c.evidence("e:beta1 = e:beta2 at structured points", Method::other_formula, res_s, t,
             std::to_string(n_s) + " points (origin, axes, zero fibre point) over " +
                 structured_systems(ctx, nsys_s));
  c.power_unless_degenerate("beta2 with its sign flipped is rejected", miss, kPowerMargin * t.value,
                            sep, ctx.system != nullptr, "random systems have beta != 0");
  std::ostringstream os;
  os << n << " random points over "
     << (ctx.system ? "1 system (" + ctx.system->name + ")"
                    : std::to_string(pop.models.size()) + " systems")
     << ", " << ctx.seed_line()
     << "; beta by e:beta1 (by AD through geometry::SasakiMetric) vs e:beta2 (orthonormal frame, J "
        "and Curv)";
  c.printed_as("e:beta1 (-div X^nh, Sasaki volume) = e:beta2 (frame formula)");
  return c.result(os.str());
}

Result check_lem_div(const Context& ctx) {
  // (1) div_σ X is fibre linear; (2) it equals −Σ_i Ξ(u_i)(X(u), u_i^h),
  // with Ξ the correction form and X the reduced field (Tτ u_i^h = u_i).
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_lin = Extremum::max("fibre-linearity residual of div");
  auto res_formula = Extremum::max("div formula residual");
  auto miss = Extremum::max("div vs +sum Xi(u_i)(X, u_i^h)");
  auto sep = Extremum::max("2 |sum Xi(u_i)(X, u_i^h)|");
  auto scale = Extremum::max("|div|");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  auto formula = [](const ChaplyginModel& m, const VecX& x, const VecX& u) {
    const int mb = m.dim_base();
    VecX z(2 * mb);
    z << x, u;
    VecX X = m.nonholonomic_field(z);
    MatX Ufr = m.frame(x);
    Tensor3<double> G = m.christoffel_base(x);
    double f = 0.0;
    for (int k = 0; k < mb; ++k) {
      MatX Xi = m.correction(m.lift(x), Ufr.col(k));  // Ξ(u_k), 2m×2m on T_{(x,·)}TM
      VecX uh(2 * mb);  // horizontal lift of u_k at (x, u): (u_k, −Γ(u, u_k))
      uh.head(mb) = Ufr.col(k);
      uh.tail(mb) = -geometry::contract(G, u, VecX(Ufr.col(k)));
      f -= X.dot(Xi * uh);
    }
    return f;
  };
  auto div_at = [](const ChaplyginModel& m, const VecX& x, const VecX& v) {
    VecX z(2 * m.dim_base());
    z << x, v;
    return m.sasaki_divergence(z);
  };
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      const int mb = m->dim_base();
      VecX x = base_point(ctx, rng, mb);
      VecX u = rand_vec(rng, mb, 1.5), w = rand_vec(rng, mb, 1.5);
      std::uniform_real_distribution<double> U(-2, 2);
      const double a = U(rng), c = U(rng);
      auto div = [&](const VecX& v) { return div_at(*m, x, v); };
      const double du = div(u), dw = div(w), dmix = div(a * u + c * w);
      res_lin.add(std::abs(dmix - a * du - c * dw) / (1 + std::abs(dmix)));
      const double f = formula(*m, x, u);
      res_formula.add(std::abs(du - f) / (1 + std::abs(du)));
      miss.add(std::abs(du + f) / (1 + std::abs(du)));
      sep.add(2 * std::abs(f) / (1 + std::abs(du)));
      scale.add(std::abs(du));
      kappa.add(chap_kappa(*m, x));
      ++n;
    }
  // Structured points: velocities with exact zeros at base points with exact
  // zeros; linearity is tested on pairs of them (u, w) with a = 2, c = −3.
  auto res_s = Extremum::max("div linearity and formula residual at structured points");
  int n_s = 0;
  const int nsys_s = structured::for_each_model_or_system(
      system_model(ctx), pop.owned, [&](const ChaplyginModel& m) {
        const auto us = structured::velocities(m.dim_base());
        for (const VecX& x : structured::base_points(m.dim_base())) {
          kappa.add(chap_kappa(m, x));
          for (size_t i = 0; i < us.size(); ++i) {
            const VecX& u = us[i];
            const VecX& w = us[(i + 1) % us.size()];
            auto div = [&](const VecX& v) { return div_at(m, x, v); };
            const double du = div(u), dmix = div(2.0 * u - 3.0 * w);
            res_s.add(std::abs(dmix - 2.0 * du + 3.0 * div(w)) / (1 + std::abs(dmix)));
            res_s.add(std::abs(du - formula(m, x, u)) / (1 + std::abs(du)));
            ++n_s;
          }
        }
      });
  // Both sides AD of the Sasaki metric's Christoffel symbols resp. J and
  // Curv (~10^4 flops on O(1) data) through the solves of hl, μ^{-1},
  // μ0^{-1}; relative to 1+|div|.
  const tol::Tol t = ad_tol(1e4, 5, kappa);
  Checks c;
  c.evidence("div_sigma X is fibre linear", Method::closed_form, res_lin, t,
             "div(a u + c w) = a div(u) + c div(w) exactly, at random (x, u, w, a, c)");
  c.evidence(
      "div_sigma X = -sum_i Xi(u_i)(X(u), u_i^h)", Method::other_formula, res_formula, t,
      "AD of the Sasaki metric (geometry layer) vs Xi from J and Curv; |div| up to " + num(scale));
  c.evidence(
      "linearity and formula at structured points", Method::other_formula, res_s, t,
      std::to_string(n_s) + " (x, u) with exact zeros over " + structured_systems(ctx, nsys_s));
  c.power_unless_degenerate("the formula with the opposite sign is rejected", miss,
                            kPowerMargin * t.value, sep, ctx.system != nullptr,
                            "div = +sum Xi(u_i)(X, u_i^h)");
  std::ostringstream os;
  os << n << " random points (x, u, w, a, c) over " << systems_line(ctx, pop) << ", "
     << ctx.seed_line();
  c.printed_as("div_sigma X = -sum_i Xi(u_i)(X(u), u_i^h)");
  return c.result(os.str());
}

/// Step of the central differences of the generators in the abelian test
/// below (an algorithm parameter): truncation h²|∂³ξ||ξ| ~ 1e-8 against
/// rounding ε|ξ|/h ~ 1e-12 for O(1) data.
constexpr double kBracketStep = 1e-4;
/// Largest |[ξ_a, ξ_b]| / (1 + |ξ|²) over 8 random points of Q: the brackets
/// of the fundamental fields (central differences of the generators).  For
/// a connected group acting effectively they vanish iff G is abelian.
double generator_bracket(const ChaplyginModel& m, const SystemUnderTest& st, std::mt19937_64& rng) {
  const int n = m.dim_q(), k = m.dim_group();
  auto out = Extremum::max("max |[xi_a, xi_b]| / (1 + |xi|^2)");
  for (int s = 0; s < 8; ++s) {
    const VecX q = lift_point<double>(st.random_base_point(rng), st.random_fibre_point(rng));
    const MatX Z = m.generators(q);
    std::vector<MatX> dZ;  // dZ[l] = ∂_l Z
    for (int l = 0; l < n; ++l) {
      const VecX e = kBracketStep * VecX::Unit(n, l);
      dZ.push_back((m.generators(q + e) - m.generators(q - e)) / (2 * kBracketStep));
    }
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        VecX br = VecX::Zero(n);  // [ξ_a, ξ_b]^i = ξ_a^l ∂_l ξ_b^i − ξ_b^l ∂_l ξ_a^i
        for (int l = 0; l < n; ++l) br += Z(l, a) * dZ[l].col(b) - Z(l, b) * dZ[l].col(a);
        out.add(max_abs(br) / (1 + max_abs(Z) * max_abs(Z)));
      }
  }
  return out;
}

/// Above this the generators do not commute (the bracket of a non-abelian
/// group's fields is of the size of its structure constants, O(1) here; the
/// differences put ~1e-8 into a zero bracket).
constexpr double kBracketFloor = 1e-6;

Result check_JK(const Context& ctx) {
  // Ξ(u) does not depend on q ∈ π^{-1}(x) (non-abelian robot and abelian
  // systems); for abelian G it equals correction_form_abelian with
  // Curv_0 = dA on horizontal lifts (dA by AD of the connection matrix —
  // an independent route from the bracket of horizontal lifts).
  if (ctx.system) {  // the run decides whether G is abelian: do its generators commute?
    auto brng = ctx.rng();
    const double br = generator_bracket(*ctx.system->model, *ctx.system, brng);
    if (!(br <= kBracketFloor))
      throw NotApplicable("the group of " + ctx.system->name +
                          " is not abelian: its generators do not commute (max |[xi_a, xi_b]| "
                          "relative to 1 + |xi|^2 is " +
                          num(br) + " > " + num(kBracketFloor) +
                          " at random points), and the check evaluates the printed form through "
                          "the abelian formula Xi = J . dA(hl, hl)");
  }
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_fib = Extremum::max("fibre-independence residual of Xi");
  auto res_ab = Extremum::max("abelian-form residual of Xi");
  auto miss = Extremum::max("abelian form with Curv = +dA");
  auto sep = Extremum::max("2 |J . dA(hl, hl)|");
  auto scale = Extremum::max("|Xi|");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  for (size_t k = 0; k < pop.models.size(); ++k) {
    auto& m = pop.models[k];
    const int nq = m->dim_q(), mb = m->dim_base(), kg = m->dim_group();
    // A system under test reaches here only with commuting generators.
    const bool abelian = ctx.system ? true : static_cast<bool>(pop.abelian[k]);
    for (int s = 0; s < per; ++s) {
      VecX x = base_point(ctx, rng, mb), u = rand_vec(rng, mb, 1.5);
      VecX q1 = lift_point<double>(x, fibre_point(ctx, rng, kg));
      VecX q2 = lift_point<double>(x, fibre_point(ctx, rng, kg));
      MatX X1 = m->correction(q1, u), X2 = m->correction(q2, u);
      res_fib.add(max_abs(X1 - X2) / (1 + max_abs(X1)));
      scale.add(max_abs(X1));
      for (const VecX* q : {&q1, &q2})
        kappa.add(max_of({cond(m->connection(*q).rightCols(kg)), cond(m->metric(*q))}));
      if (abelian) {
        auto dA = m->connection_derivative(q1);  // dA[l](a, j) = ∂_l A^a_j
        MatX H = m->horizontal_lift(q1);
        VecX J = m->momentum(q1, H * u);
        MatX Xab = MatX::Zero(mb, mb);
        for (int i = 0; i < mb; ++i)
          for (int j = 0; j < mb; ++j)
            for (int a = 0; a < kg; ++a) {
              double c = 0.0;  // dA^a(H_i, H_j) = Σ (∂_l A^a_r − ∂_r A^a_l) H_i^l H_j^r
              for (int l = 0; l < nq; ++l)
                for (int rr = 0; rr < nq; ++rr)
                  c += (dA[l](a, rr) - dA[rr](a, l)) * H(l, i) * H(rr, j);
              Xab(i, j) += J(a) * c;
            }
        res_ab.add(max_abs(Xab - X1.topLeftCorner(mb, mb)) / (1 + max_abs(X1)));
        miss.add(max_abs(Xab + X1.topLeftCorner(mb, mb)) / (1 + max_abs(X1)));
        sep.add(2 * max_abs(Xab) / (1 + max_abs(X1)));
      }
      ++n;
    }
  }
  // AD first derivatives (~10^3 flops) through the 3×3 (or 2×2) solve of hl.
  const tol::Tol t = ad_tol(1e3, 5, kappa);
  Checks c;
  c.evidence(
      "Xi(u) independent of the point of the fibre", Method::other_formula, res_fib, t,
      "Xi from J and Curv at two random points of pi^-1(x), robots (SE(2) non-abelian) included; "
      "relative to 1+|Xi|, |Xi| up to " +
          num(scale));
  c.evidence("abelian G: Xi = J . dA(hl, hl)", Method::other_formula, res_ab, t,
             "dA by AD of the connection matrix vs the bracket of horizontal lifts");
  c.power_unless_degenerate("abelian form with the opposite curvature sign is rejected", miss,
                            kPowerMargin * t.value, sep, ctx.system != nullptr,
                            "Xi = -J . dA(hl, hl)");
  std::ostringstream os;
  os << n << " (system, x, u, two fibre points) samples over " << pop.models.size()
     << (ctx.system ? " system (" + ctx.system->name + ")"
                    : std::string(" systems (robots: SE(2) non-abelian; rolling disk and random "
                                  "systems: abelian R^2)"))
     << ", " << ctx.seed_line();
  c.printed_as("abelian G: Xi = J . dA(hl, hl)");
  return c.result(os.str());
}

Result check_mu0_isometry(const Context& ctx) {
  // For d ∈ D_q spanned WITHOUT hl (the null space of A by SVD): μ(d, d) =
  // μ0(Tπ d, Tπ d), and μ0 is the same at two points of the fibre.  Since
  // μ0 = Hᵀ μ H is built from the horizontal lift H, the isometry on hl(u)
  // holds by construction (a consistency check); on the SVD null space it
  // tests hl = (Tπ|D)^{-1}; the robot's μ0 is compared with the closed form
  // of the SymPy derivation, and the invariance of μ and A gives the
  // well-definedness.
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 10 : 30;
  auto res_iso = Extremum::max("mu0 isometry residual");
  auto res_well = Extremum::max("mu0 well-definedness residual");
  auto res_hl = Extremum::max("mu(hl u, hl u) - mu0(u, u)");
  auto miss = Extremum::max("isometry with mu restricted to the base coordinates");
  auto sep = Extremum::max("|mu0(dx, dx) - mu(dx, dx)|");
  auto kappa = Extremum::max("cond(A), cond(A_F)", 1.0);
  int n = 0;
  for (auto& m : pop.models) {
    const int mb = m->dim_base(), kg = m->dim_group();
    for (int s = 0; s < per; ++s) {
      VecX x = base_point(ctx, rng, mb);
      VecX q = lift_point<double>(x, fibre_point(ctx, rng, kg));
      VecX q2 = lift_point<double>(x, fibre_point(ctx, rng, kg));
      const MatX A = m->connection(q);
      Eigen::JacobiSVD<MatX> svd(A, Eigen::ComputeFullV);
      MatX N = svd.matrixV().rightCols(mb);  // basis of ker A
      VecX d = N * rand_vec(rng, mb, 1.0);
      const MatX mu = m->metric(q);
      const double lhs = d.dot(mu * d);
      VecX dx = d.head(mb);
      MatX mu0 = m->reduced_metric(q), mu0b = m->reduced_metric(q2);
      const double rhs = dx.dot(mu0 * dx);
      res_iso.add(std::abs(lhs - rhs) / (1 + std::abs(lhs)));
      res_well.add(max_abs(mu0 - mu0b) / (1 + max_abs(mu0)));
      const double alt = dx.dot(mu.topLeftCorner(mb, mb) * dx);
      miss.add(std::abs(lhs - alt) / (1 + std::abs(lhs)));
      sep.add(std::abs(rhs - alt) / (1 + std::abs(lhs)));
      const VecX hu = m->horizontal_lift(q) * dx;
      res_hl.add(std::abs(hu.dot(mu * hu) - rhs) / (1 + std::abs(rhs)));
      kappa.add(max_of({cond(A), cond(A.rightCols(kg)), cond(m->connection(q2).rightCols(kg))}));
      ++n;
    }
  }
  // The robot: μ0 against the closed form of verify/symbolic/robot_chaplygin.py
  // (not under verify --system: it is the robot's anchor, not the system's).
  const int nrob = ctx.system ? 0 : ctx.quick ? 20 : 100;
  auto res_cf = Extremum::max("robot mu0 vs closed form");
  for (int s = 0; s < nrob; ++s) {
    RobotParams p = rand_robot(rng, s);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 4.0);
    const MatX mu0 = m->reduced_metric(q), ref = robot_mu0_closed_form(p);
    res_cf.add(max_abs(mu0 - ref) / (1 + max_abs(ref)));
    kappa.add(cond(m->connection(q).rightCols(3)));
  }
  // 5×5 products (~10^2 flops), an SVD null space and the solve of hl, with
  // measured condition; relative residuals.
  const tol::Tol t = plus(tol::rounding(100, 1.0), tol::algebraic(5, kappa));
  Checks c;
  c.evidence("mu(d, d) = mu0(T pi d, T pi d), d in ker A by SVD", Method::other_formula, res_iso, t,
             "d from the SVD null space of A, not from hl: tests hl = (T pi|D)^-1 and mu0");
  c.evidence("mu0 is the same at two points of the fibre", Method::other_formula, res_well, t,
             "mu0 = H^T mu H evaluated at q and at a second random q2 over the same x "
             "(G-invariance of mu, A)");
  if (nrob > 0)
    c.evidence(
        "robot: mu0 = closed form of the SymPy derivation", Method::closed_form, res_cf, t,
        std::to_string(nrob) +
            " random robots at random q; closed_forms.mu0 of out/robot_chaplygin.json, typed in");
  c.consistency("mu(hl u, hl u) = mu0(u, u)", res_hl, t,
                "mu0 is defined as H^T mu H: holds by construction");
  c.power_unless_degenerate("mu0 = mu restricted to the base coordinates is rejected", miss,
                            kPowerMargin * t.value, sep, ctx.system != nullptr,
                            "the lift forgotten: mu(d_x, d_x) instead of mu(hl, hl)");
  std::ostringstream os;
  os << n << " samples over " << systems_line(ctx, pop) << ", " << ctx.seed_line();
  c.printed_as("mu(d, d) = mu0(T pi d, T pi d), d in ker A by SVD");
  return c.result(os.str());
}

/// One random positive density N = exp(trig polynomial) with 3 modes on an
/// m-dimensional base: row r is (a_r, φ_r, k_r) with integer k_r ∈ [−2, 2]^m
/// (periodic on the torus; on R^m any smooth positive N serves).
MatX rand_modes(std::mt19937_64& rng, int m = 2) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 6.283185307179586);
  std::uniform_int_distribution<int> K(-2, 2);
  MatX modes(3, 2 + m);
  for (int r = 0; r < 3; ++r) {
    modes(r, 0) = 0.7 * U(rng);
    modes(r, 1) = P(rng);
    for (int i = 0; i < m; ++i) modes(r, 2 + i) = K(rng);
  }
  return modes;
}

/// Central step of the finite-difference divergence in e:N1 (an algorithm
/// parameter): truncation C h² ~ 1e-8 C against rounding |g| ε / h ~ 2e-12 |g|.
constexpr double kFdStep = 1e-4;

/// div_σ(N X) at z by central differences of the coordinate formula
/// (1/ρ) Σ_i ∂_i(ρ N X^i), ρ = √det σ = det μ0(x) (the Sasaki volume on TM
/// in (x, u)); `flat` drops ρ (the mistake of the power test).  `mag`
/// returns max_i |ρ N X^i| / ρ at z (the size of the differenced values).
double fd_div_NX(const ChaplyginModel& m, const VecX& z, const MatX& modes, double h, bool flat,
                 double* mag = nullptr) {
  const int mb = m.dim_base();
  auto rho = [&](const VecX& y) {
    return flat ? 1.0 : m.reduced_metric_base(VecX(y.head(mb))).determinant();
  };
  auto g = [&](const VecX& y) {
    const VecX x = y.head(mb);
    return VecX(rho(y) * std::exp(ChaplyginModel::trig_log_density(x, modes)) *
                m.nonholonomic_field(y));
  };
  double s = 0.0;
  for (int i = 0; i < 2 * mb; ++i) {
    VecX e = VecX::Zero(2 * mb);
    e(i) = h;
    s += (g(z + e)(i) - g(z - e)(i)) / (2 * h);
  }
  const double r0 = rho(z);
  if (mag) *mag = max_abs(g(z)) / r0;
  return s / r0;
}

Result check_N1(const Context& ctx) {
  // div_σ(N X) = N (⟨d log N, X⟩ + div_σ X) for random positive densities
  // N = exp(trig polynomial).  Both sides by AD (product through the
  // divergence vs separate gradient and divergence) share geometry's
  // divergence, so their agreement is the Leibniz rule of that code
  // (consistency); the evidence is div_σ(N X) by central differences of the
  // coordinate formula with the volume density det μ0, against the right
  // side.
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 6 : 20, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 9 : 20;
  auto res = Extremum::max("div(N X) residual");
  auto res_fd = Extremum::max("finite-difference div(N X) vs N(<d log N, X> + div X)");
  auto trunc = Extremum::max("measured third-derivative constant (step doubling)");
  auto fd_scale = Extremum::max("size of the differenced values", 1.0);
  auto miss = Extremum::max("flat divergence vs N(<d log N, X> + div X)");
  auto sep = Extremum::max("flat vs volume-weighted finite differences");
  auto scale = Extremum::max("|div(N X)|");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  int n = 0;
  const double h = kFdStep;
  auto sample = [&](const ChaplyginModel& m, const VecX& x, const VecX& u, const MatX& modes,
                    Extremum& leibniz) {
    const int mb = m.dim_base();
    VecX z(2 * mb);
    z << x, u;
    const double lhs = m.trig_density_divergence(z, modes);
    const double N = std::exp(ChaplyginModel::trig_log_density(x, modes));
    VecX X = m.nonholonomic_field(z);
    const double rhs = N * (ChaplyginModel::trig_log_density_gradient(x, modes).dot(X.head(mb)) +
                            m.sasaki_divergence(z));
    leibniz.add(std::abs(lhs - rhs) / (1 + std::abs(lhs)));
    double mag = 0.0;
    const double fd = fd_div_NX(m, z, modes, h, false, &mag),
                 fd2 = fd_div_NX(m, z, modes, 2 * h, false);
    const double w = 1 + std::abs(rhs);
    res_fd.add(std::abs(fd - rhs) / w);
    // Richardson: the error C h² at h and 4 C h² at 2h differ by 3 C h².
    trunc.add(std::abs(fd2 - fd) / (3 * h * h) / w);
    // 8 values of size mag (4 differences), each /(2h): 4 mag ε / h.
    fd_scale.add(4 * mag / w);
    const double fd_flat = fd_div_NX(m, z, modes, h, true);
    miss.add(std::abs(fd_flat - rhs) / w);
    sep.add(std::abs(fd_flat - fd) / w);
    scale.add(std::abs(lhs));
    kappa.add(chap_kappa(m, x));
  };
  for (auto& m : pop.models)
    for (int s = 0; s < per; ++s) {
      const int mb = m->dim_base();
      const MatX modes = rand_modes(rng, mb);
      VecX x = base_point(ctx, rng, mb), u = rand_vec(rng, mb, 1.5);
      sample(*m, x, u, modes, res);
      ++n;
    }
  // Structured z = (x, u) with exact zeros, one random N each.
  auto res_s = Extremum::max("div(N X) residual at structured points");
  int n_s = 0;
  const int nsys_s = structured::for_each_model_or_system(
      system_model(ctx), pop.owned, [&](const ChaplyginModel& m) {
        for (const VecX& x : structured::base_points(m.dim_base()))
          for (const VecX& u : structured::velocities(m.dim_base())) {
            const MatX modes = rand_modes(rng, m.dim_base());
            sample(m, x, u, modes, res_s);
            ++n_s;
          }
      });
  const tol::Tol t_ad = ad_tol(1e4, 5, kappa);
  const tol::Tol t_fd = plus(tol::finite_difference(2, h, trunc, fd_scale), t_ad);
  Checks c;
  c.evidence("div_sigma(N X) by finite differences = N(<d log N, X> + div_sigma X)",
             Method::finite_differences, res_fd, t_fd,
             "central differences (h = " + num(h) +
                 ") of det(mu0) N X^i, divided by det(mu0) = sqrt det sigma, "
                 "at " +
                 std::to_string(n) + " random and " + std::to_string(n_s) +
                 " structured points; relative to 1+|rhs|; third-derivative constant measured by "
                 "step doubling");
  c.consistency(
      "Leibniz rule of the AD divergence at random points", res, t_ad,
      "div(N X) and div X both by geometry::divergence: agreement is that code's product rule");
  c.consistency(
      "Leibniz rule of the AD divergence at structured points", res_s, t_ad,
      std::to_string(n_s) + " z with exact zeros over " + structured_systems(ctx, nsys_s));
  c.power_unless_degenerate(
      "the flat divergence sum_i d_i(N X^i) (volume density dropped) is rejected", miss,
      kPowerMargin * t_fd.value, sep, ctx.system != nullptr, "same differences without det(mu0)");
  c.info("consequence",
         "L_X(N vol_sigma) = div(N X) vol_sigma vanishes iff <d log N, X> + div X = 0; "
         "|div(N X)| up to " +
             num(scale));
  std::ostringstream os;
  os << n << " random (system, z, random N) samples over " << systems_line(ctx, pop) << " and "
     << n_s << " structured z, " << ctx.seed_line();
  c.printed_as("div_sigma(N X) by finite differences = N(<d log N, X> + div_sigma X)");
  return c.result(os.str());
}

/// prop:pm on the system under test: the mechanics layer's verdict
/// (measure_verdict on the declared topology) against the claim's own test
/// of exactness at its own points (dβ by AD, the periods ∮β by Gauss–Legendre
/// line integration along the coordinate cycles, where the verdict uses the
/// trapezoidal rule), and, where a measure is preserved, div_σ(e^F X) = 0 at
/// random and structured points of TM with F the line integral of β.
Result prop_pm_on_system(const Context& ctx) {
  const SystemUnderTest& st = *ctx.system;
  const ChaplyginModel& m = *st.model;
  const int mb = m.dim_base();
  auto rng = ctx.rng();
  BaseTopology topo;
  topo.periods =
      st.periods.empty() ? std::vector<double>(static_cast<std::size_t>(mb), 0.0) : st.periods;
  MeasureOptions mo;
  mo.closed_samples = ctx.quick ? 6 : 24;
  mo.div_samples = ctx.quick ? 3 : 8;
  mo.seed = rng();
  const MeasureResult r = measure_verdict(m, topo, {}, mo);
  const int npts = ctx.quick ? 12 : 40;
  auto dbeta = Extremum::max("max |d beta| at the claim's points");
  auto period = Extremum::max("max |line-integral period|");
  auto period_diff = Extremum::max("verdict's periods vs line-integral periods");
  auto div_res = Extremum::max("|div(e^F X)| / (e^F (1 + |div X|))");
  auto div_flat = Extremum::max("|div X| / (1 + |div X|) (N = 1)");
  auto kappa = Extremum::max("cond of the solves", 1.0);
  std::vector<VecX> xs;
  for (int i = 0; i < npts; ++i) xs.push_back(st.random_base_point(rng));
  for (const VecX& x : xs) {
    dbeta.add(max_abs(m.dbeta(x)) / (1 + max_abs(m.beta(x))));
    kappa.add(chap_kappa(m, x));
  }
  // The periods: F(x + P e_i) − F(x) along the cycle of coordinate i, at the
  // first few points (for a closed β it does not depend on x).
  int ip = 0;
  for (int i = 0; i < mb; ++i) {
    const double P = topo.periods[static_cast<std::size_t>(i)];
    if (!(P > 0)) continue;
    for (int k = 0; k < 3; ++k) {  // npts >= 12
      const VecX& x = xs[static_cast<std::size_t>(k)];
      const double line = m.potential(x + P * VecX::Unit(mb, i), x);
      period.add(std::abs(line) / (1 + P));
      if (r.beta_closed && ip < static_cast<int>(r.periods.size()))
        period_diff.add(std::abs(line - r.periods[static_cast<std::size_t>(ip)]) / (1 + P));
    }
    ++ip;
  }
  // div(e^F X), F from the origin, at random and structured z = (x, u).
  auto div_at = [&](const VecX& x, const VecX& u) {
    VecX z(2 * mb);
    z << x, u;
    const double N = std::exp(m.potential(x, VecX::Zero(mb)));
    const double dX = m.sasaki_divergence(z);
    div_res.add(std::abs(m.density_divergence(z, VecX::Zero(mb))) / (N * (1 + std::abs(dX))));
    div_flat.add(std::abs(dX) / (1 + std::abs(dX)));
  };
  int n_div = 0;
  for (const VecX& x : xs) {
    div_at(x, rand_vec(rng, mb, 1.5));
    ++n_div;
  }
  if (r.preserved_measure) {
    for (const VecX& x : structured::base_points(mb))
      for (const VecX& u : structured::velocities(mb)) {
        div_at(x, u);
        ++n_div;
      }
  }
  // AD of β, dβ and div_σ(e^F X) (~10^4 flops on O(1) data) through the
  // solves of hl, μ^{-1}, μ0^{-1}; the 20-point Gauss–Legendre and 64-point
  // trapezoidal rules are exact to rounding for these analytic integrands.
  const tol::Tol t = ad_tol(1e4, 5, kappa);
  const double obstruction = max_of({double(dbeta), double(period)});
  const bool own_exact = dbeta <= t.value && period <= t.value;
  Checks c;
  c.evidence("the verdict's exactness test agrees with the claim's own", Method::other_formula,
             std::isfinite(obstruction) && r.preserved_measure == own_exact ? 0.0 : 1.0,
             tol::fixed(0.5, "a disagreement of the two exactness tests counts 1: none allowed"),
             "measure_verdict: beta closed " + std::string(r.beta_closed ? "yes" : "no") +
                 ", exact " + (r.beta_exact ? "yes" : "no") + "; the claim: max |d beta| " +
                 num(dbeta) + ", max |period| " + num(period) + " at " + std::to_string(npts) +
                 " points of its own");
  if (r.beta_closed && !r.periods.empty())
    c.evidence("periods: trapezoidal rule (verdict) = line integrals (claim)",
               Method::other_formula, period_diff, t,
               "64-point trapezoidal rule vs 20-point Gauss-Legendre along the same cycles");
  std::string printed;
  if (r.preserved_measure) {
    printed = "beta exact => div(N X) = 0 with N = e^F";
    c.evidence(printed, Method::other_formula, div_res, t,
               std::to_string(n_div) +
                   " points of TM (random, and structured: origin, axes, unit velocities); F "
                   "the line integral of beta from the origin, div by AD of the Sasaki metric; "
                   "relative to e^F (1 + |div X|)");
    c.power_unless_degenerate("N = 1 (the volume, beta ignored) is rejected", div_flat,
                              kPowerMargin * t.value, div_flat, true,
                              "max |div_sigma X| at the same points");
  } else {
    printed = "no preserved measure => beta not exact (d beta != 0 or a period != 0)";
    c.evidence(printed, Method::other_formula, 3 * t.value / obstruction, 1.0,
               "3 x tolerance / max(|d beta|, |period|): <= 1 when the obstruction is beyond 3 "
               "bands of the rounding level");
    // With d beta != 0 the candidate N = e^F fails pointwise; with beta
    // closed the obstruction is global (F is not periodic) and the candidate
    // preserves the volume on the covering space: the test is then degenerate.
    c.power_unless_degenerate(
        "N = e^F (F the line integral of beta) preserving the volume is rejected", div_res,
        kPowerMargin * t.value, div_res, true,
        "max |div(e^F X)| at " + std::to_string(n_div) + " random points of TM");
  }
  c.printed_as(printed);
  std::ostringstream os;
  os << "1 system (" << st.name << "), base periods (";
  for (int i = 0; i < mb; ++i) os << (i ? ", " : "") << topo.periods[static_cast<std::size_t>(i)];
  os << "), verdict: " << (r.preserved_measure ? "preserved measure" : "no preserved measure")
     << ", " << ctx.seed_line();
  return c.result(os.str());
}

Result check_prop_pm(const Context& ctx) {
  if (ctx.system) return prop_pm_on_system(ctx);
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
  auto miss_flat = Extremum::max("|div X| (N = 1) at structured points");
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
          miss_flat.add(std::abs(m.sasaki_divergence(z)));  // N = 1
          ++n_s;
        }
    });
  }
  // div_σ(e^F X) by AD through the Sasaki metric, F by 20-point
  // Gauss–Legendre line integration of β (analytic integrands: quadrature
  // error below rounding), ~10^4 flops on O(1) data.
  const tol::Tol t = tol::rounding(1e4, 1.0);
  Checks c;
  c.evidence(
      "measure verdicts", Method::closed_form, wrong,
      tol::fixed(0.5, "a count of wrong verdicts: none allowed (any count >= 1 exceeds 0.5)"),
      std::to_string(wrong) + " wrong over " + std::to_string(n_with) +
          " systems with beta exact and " + std::to_string(n_without) +
          " without (robot l != 0: beta closed with periods; random systems: d beta != 0); the "
          "expected "
          "verdicts follow from b proportional to l (e:b-rob) and the construction of the random "
          "systems");
  c.evidence("div(N X) = 0 with N = e^F, beta exact", Method::other_formula, div_res, t,
             "robot l = 0, rolling disk (beta = 0), Chaplygin ball (beta != 0, N non-constant, max "
             "|div(N X)| " +
                 num(ball_div) +
                 ") at sampled points of TM; N from the line integral of beta, div by AD");
  c.evidence("div(N X) = 0 at structured points", Method::other_formula, div_s, t,
             std::to_string(n_s) +
                 " points of TM with exact zeros on the non-holonomic particles f = y and f = 0.8 "
                 "sin y (beta != 0,"
                 " N = (1 + f^2)^(-1/2)), the robot with l = 0 and the rolling disk");
  c.power("N = 1 (the volume itself, beta ignored) is rejected", miss_flat, kPowerMargin * t.value,
          "max |div_sigma X| at the structured points: non-zero on the non-holonomic particles "
          "(beta != 0)");
  c.info("margins of the no-measure verdicts",
         "robot l != 0: smallest max period " + num(min_period) +
             "; random Chaplygin systems: smallest max |d beta| " + num(min_dbeta) +
             ". Without exactness no N exists: <d log N, X> + div X = (d log N - beta)(u) cannot "
             "vanish when beta"
             " has a non-zero period or d beta != 0");
  c.printed_as("div(N X) = 0 with N = e^F, beta exact");
  return c.result(ctx.seed_line());
}

Result check_lm_nh_vf(const Context& ctx) {
  // Tτ X = Tτ X0 = u and K(X − X0) = −Σ_i Ξ(u)(X, u_i^h) u_i, i.e.
  // P_ver(X − X0) = −Σ Ξ(u)(X, u_i^h) u_i^v.
  auto rng = ctx.rng();
  Population pop = population(ctx, rng, ctx.quick ? 8 : 25, ctx.quick ? 6 : 20);
  const int per = ctx.quick ? 8 : 20;
  auto res_t = Extremum::max("|T tau X - u|");
  auto res_v = Extremum::max("vertical-part residual");
  auto miss = Extremum::max("vertical part with +sum Xi");
  auto kappa = Extremum::max("cond(Omega_M - Xi), cond(Omega_M), metric solves", 1.0);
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
      miss.add(max_abs(K + rhs) / (1 + max_abs(K)));
      const MatX Wnh = m->omega_nh(z);
      kappa.add(max_of({cond(Wnh), cond(Wnh + Xi), chap_kappa(*m, x)}));
      ++n;
    }
  // X, X0 by 4×4 solves (measured condition) of AD right-hand sides
  // (~10^3 flops on O(1) data).
  const tol::Tol t = ad_tol(1e3, 5, kappa);
  Checks c;
  c.evidence("T tau X = T tau X0 = u", Method::closed_form, res_t, t,
             "X from i_X(Omega_M - Xi) = dH, X0 from i_X0 Omega_M = dH (Omega_M = geometry's "
             "riemannian_omega): "
             "both second-order fields");
  c.evidence(
      "K(X - X0) = -sum_i Xi(u)(X, u_i^h) u_i", Method::other_formula, res_v, t,
      "difference of the two solves against the correction form on horizontal lifts; relative");
  c.power("the vertical part with the opposite sign is rejected", miss, kPowerMargin * t.value,
          "K(X - X0) = +sum_i Xi(u)(X, u_i^h) u_i");
  std::ostringstream os;
  os << n << " points over " << pop.models.size() << " systems, " << ctx.seed_line();
  c.printed_as("T tau X = T tau X0 = u");
  c.printed_as("K(X - X0) = -sum_i Xi(u)(X, u_i^h) u_i");
  return c.result(os.str());
}

}  // namespace

void register_mechanics_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check("e:xi_i", Kind::identity, check_xi_i, F);
  r.add_check(
      "sec5:robot-JK", Kind::identity, check_robot_JK, F,
      Erratum{
          "<J(q, v^1 xi_1 + v^2 xi_2), Curv^A(d_psi1, d_psi2)> = m0 l R^3/(4c^2) (v^2 - v^1)",
          "<J(q, v^1 xi_1 + v^2 xi_2), Curv^A(d_psi1, d_psi2)> = m0 l R^3/(4c^2) (v^1 - v^2) "
          "with Curv^A(X,Y) = -A([hor X, hor Y]) (docs/conventions.md); the printed sign would "
          "need the "
          "opposite curvature convention, but then lem:b (b = mu0^{-1} beta) fails by a sign, and "
          "the convention-free drift b of e:AM has the sign opposite to e:b-rob as printed",
          "AD of the bracket of horizontal lifts built from A alone, at random parameter sets and "
          "points (residual in the claim detail); the convention-free b agrees with mu0^{-1}beta "
          "under this convention (lem:b) and with the SymPy derivation "
          "verify/symbolic/robot_chaplygin.py "
          "(out/robot_chaplygin.json: pairing = m0 l R^3 (v1 - v2)/(4c^2), ratio to the print "
          "-1)"});
  r.add_check("e:u_i", Kind::identity, check_u_i, F);
  r.add_check("lem:b", Kind::identity, check_lem_b, F);
  r.mark_general("lem:b");
  r.add_check(
      "e:b-rob", Kind::identity, check_b_rob, F,
      Erratum{
          "b = l m0 R^3 (Jw(4c^2 Jw + 2c^2 m R^2 + 2 J0 R^2) + m J0 R^4)^{-1} (d_psi1 + d_psi2)",
          "b = - l m0 R^3 (Jw(4c^2 Jw + 2c^2 m R^2 + 2 J0 R^2) + m J0 R^4)^{-1} (d_psi1 + d_psi2): "
          "the magnitude is right, the sign is wrong. With the paper's orientation (the robot "
          "moves "
          "along +(cos theta, sin theta) when the wheels turn backwards) and the centre of mass at "
          "(x, y) + l (cos theta, sin theta), the noisy cart drifts towards the side of its centre "
          "of mass. No preserved measure for l != 0 holds as stated",
          "b computed by the convention-free expression of e:AM (Levi-Civita of mu0 minus the "
          "non-holonomic connection Pi nabla^mu on horizontal lifts) at random parameter sets; "
          "equals mu0^{-1}beta (lem:b); the SymPy derivation from the same metric, A and SE(2) "
          "action "
          "(verify/symbolic/robot_chaplygin.py, out/robot_chaplygin.json, ratio to the print -1) "
          "gives the same b, and mechanics/tests/test_chaplygin.cpp checks the machinery against "
          "it"});
  r.add_check("e:beta2", Kind::identity, check_beta2, F);
  r.mark_general("e:beta2");
  r.add_check("lem:div", Kind::identity, check_lem_div, F);
  r.add_check("e:JK", Kind::identity, check_JK, F);
  r.add_check("sec2:mu0-isometry", Kind::identity, check_mu0_isometry, F);
  r.add_check("e:N1", Kind::identity, check_N1, F);
  r.add_check("prop:pm", Kind::identity, check_prop_pm, F);
  // Statements about every Chaplygin system whose checks run on their own
  // populations only so far (verify --system lists them as such).
  r.mark_general("e:JK");
  for (const char* id : {"sec2:mu0-isometry", "lem:div", "e:N1"}) r.mark_general(id);
  r.mark_general("prop:pm");
  r.add_check("lm:nh-vf", Kind::identity, check_lm_nh_vf, F);
  register_mechanics_section2_claims(r);
  register_mechanics_examples_claims(r);
}

}  // namespace nhdiff::verify
