// Check of `sec5:robot-backward-drift`: for the two-wheeled robot started at
// rest, the paper's reading of its constrained Brownian motion is
// δq = ½ b^h dt + Σ_a u_a^h δW^a (u_a the Gram–Schmidt frame of μ0, ^h the
// horizontal lift of the constraint connection, b the drift of e:AM).
//  (1) Σ_a u_a^h u_a^h q^i = 0 for all five coordinate functions: an
//      identity, checked by AD at random points and parameter sets.
//  (2) The paper concludes d/dt E[q_t] = ½ b^h(E[q_t]).  Because of (1) the
//      Itô drift of q is ½ b^h(q), but b^h depends on θ through cos θ,
//      sin θ, and θ diffuses (additive noise of rate σ_θ² = Σ_a (u_a^h θ)²),
//      so E[x_t] involves E[cos θ_s] = cos θ̄_s e^{−σ_θ² s/2}: the mean is
//      NOT the lifted integral curve in x and y.  Monte Carlo decides, and
//      it does not use b: it runs constrained Brownian motion on Q from its
//      definition (the System `nhdiff simulate robot` runs), so the
//      prediction with +½b (and the sign of b: the −b alternative must be
//      rejected) is tested by an experiment that does not contain b.
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "eigen_reduce.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian_model.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/batch_coupled.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"
#include "symbolic_anchors.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;

/// u_a^h(q) = hl^A_q(u_a(π q)) as the columns of a 5×2 matrix.
template <class S>
Mat<S> lifted_frame(const RobotSystem& sys, const VecX& f0, const Vec<S>& q) {
  ReducedMetric<RobotSystem> g0{sys, f0};
  Mat<S> U = gram_schmidt_frame(g0, Vec<S>(q.head(2)));
  return Mat<S>(horizontal_lift_matrix(sys, q) * U);
}

/// The control variate's step on lanes (derivation at its use in
/// check_backward_drift): acc += v + ½ (DB[v]) ΔW − h · noise_drift, v = B ΔW.
struct Control {
  static constexpr int dim = 5;
  template <class S, class M>
  void operator()(const M& m, const stochastic::StepTimes& st, const stochastic::StateOf<M, S>& q,
                  const S* dW, const stochastic::StateOf<M, S>&,
                  Eigen::Matrix<S, 5, 1>& acc) const {
    using D = ad::Dual<S>;
    const stochastic::NoiseOf<M, S> B = m.noise(st.t, q);
    stochastic::StateOf<M, D> qd;
    Eigen::Matrix<S, 5, 1> v;
    for (int i = 0; i < 5; ++i) {
      v(i) = B(i, 0) * dW[0] + B(i, 1) * dW[1];
      qd(i) = D(q(i), v(i));
    }
    const stochastic::NoiseOf<M, D> Bd = m.noise(st.t, qd);
    const stochastic::StateOf<M, S> c = stochastic::noise_drift<S>(m, st.t, q, B);
    for (int i = 0; i < 5; ++i)
      acc(i) += v(i) + 0.5 * (Bd(i, 0).d * dW[0] + Bd(i, 1).d * dW[1]) - st.h * c(i);
  }
};

RobotParams random_params(std::mt19937_64& rng, int t) {
  std::uniform_real_distribution<double> u(0.5, 1.5);
  RobotParams p;
  p.m0 *= u(rng);
  p.mw *= u(rng);
  p.Jw *= u(rng);
  p.J0 *= u(rng);
  p.R *= u(rng);
  p.c *= u(rng);
  p.l = t % 3 == 0 ? 0.0 : 0.2 * (u(rng) - 1.0);
  return p;
}

Result check_backward_drift(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  std::uniform_real_distribution<double> ang(-3.0, 3.0);
  // (1) the identity.
  auto res1 = Extremum::max("|Σ_a u_a^h u_a^h q|");
  const int N = 100;
  for (int t = 0; t < N; ++t) {
    RobotSystem sys{random_params(rng, t)};
    VecX f0 = VecX::Zero(3);
    VecX q(5);
    for (int i = 0; i < 5; ++i) q(i) = ang(rng);
    MatX H = lifted_frame(sys, f0, q);
    VecX acc = VecX::Zero(5);
    for (int a = 0; a < 2; ++a) {
      MatX D = ad::jacobian(
          [&](const auto& p) {
            using S = typename std::decay_t<decltype(p)>::Scalar;
            return Vec<S>(lifted_frame(sys, f0, p).col(a));
          },
          q);
      acc += D * H.col(a);  // u_a^h(u_a^h q^i) = (D u_a^h · u_a^h)^i
    }
    res1.add(acc.norm() / (1 + H.squaredNorm()));
  }
  // AD of the lifted frame (Gram–Schmidt of μ0, the 5×2 lift): O(10²)
  // operations; the sum is normalised by 1 + |H|², the size of its terms.
  const tol::Tol tol1 = tol::rounding(100, 1.0);

  // (2) Monte Carlo of constrained Brownian motion on Q, from its definition:
  // the model `nhdiff simulate robot` runs on the batch engine (registry
  // hook → mechanics::ConstrainedBrownianModel<RobotSystem, 5, 2>: δq = X_0 δt
  // + Σ_a X_a ∘ δW^a, X_a the horizontal lifts of a μ0-orthonormal frame,
  // X_0 = −½ Σ_a Π ∇_{X_a} X_a).  Nothing in it contains b: b enters only the
  // predictions compared with.  A guard below checks that the model run here
  // gives bitwise the numbers of the registry's batch hook.
  const SystemInfo& info = system_registry().at("robot");
  const ParamMap start{{"psi1", 0.3}, {"psi2", -0.2}, {"x", 0.0}, {"y", 0.0}, {"theta", 0.4}};
  const SimulationSpec spec = simulation_for(info, resolve_params(info, {}), start);
  RobotParams p;  // the registry's defaults (its parameter table is RobotParams{})
  using Cbm = ConstrainedBrownianModel<RobotSystem, 5, 2>;
  const Cbm cbm{RobotSystem{p}};
  const stochastic::StateOf<Cbm, double> q0 = spec.x0;
  auto model = make_robot_model(p);
  const VecX b = model->drift(q0.head(2));
  // Predictions from b by the library (mechanics::robot_mean_law, derivation
  // in robot.hpp): the Chaplygin diffusion ½Δ^{μ0} + ½b lifted (Itô drift
  // ½ b^h of q), with x, y damped by E e^{iθ}; the printed law (lifted
  // integral curve of ½b); and the −b alternative: the same derived law
  // with the drift reversed (½ b^h → −½ b^h).
  const RobotMeanLaw law = robot_mean_law(p, q0);
  RobotMeanLaw flipped = law;
  flipped.half_bh = -law.half_bh;
  const double sig2 = law.sigma_theta2;
  const double T = ctx.quick ? 0.8 : 1.2;
  // h = T/steps = 0.0125 in both modes: on the batch engine the model costs
  // about 0.4 µs per Heun step and the control variate below about 1.5 µs,
  // so the grid is four times finer than on the former type-erased route
  // (24 steps of ~30 µs): the Heun bias, which the coarse − fine budget
  // measures, is four times smaller.
  const int steps = ctx.quick ? 64 : 96;
  const std::int64_t paths = ctx.quick ? 8000 : 40000;
  // Estimator of E[q_T] per coordinate: q_T − Z_T with the control variate
  //   Z_T = Σ_n [ X(q_n) ΔW_n + ½ Σ_ab (DX_b X_a)(q_n) (ΔW^a_n ΔW^b_n − δ_ab h) ],
  // a path integral of the engine whose every term has conditional mean
  // zero given q_n (left point, adapted), so E Z_T = 0 exactly on the
  // discrete chain.  The first sum removes the martingale part of q; the
  // second the second-order Stratonovich–Taylor fluctuation of each step,
  // whose variance is O(h) per unit time.  On lanes: with v = B ΔW,
  //   ½ Σ_ab (DX_b X_a) ΔW^a ΔW^b = ½ (DB[v]) ΔW   (one dual pass of the noise),
  //   ½ Σ_a DX_a X_a = noise_drift (the engine's Itô–Stratonovich term),
  // so each step adds v + ½ (DB[v]) ΔW − h · noise_drift.  Fine (h) and
  // coarse (2h, the summed increments of the same path) members, each with
  // its own sum.
  using stochastic::BatchScheme;
  const auto fine =
      stochastic::batch_member(cbm, BatchScheme::euler_heun, q0).with_integral(Control{});
  const auto coarse =
      stochastic::batch_member(cbm, BatchScheme::euler_heun, q0, 2).with_integral(Control{});
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = steps;
  o.t_end = T;
  o.seed = ctx.seed ^ 0x77;
  o.threads = 1;
  // y = (fine estimator of E q_T (5), coarse − fine (5)).
  const auto observe = [](double, const auto& x, const auto& a) {
    using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
    Eigen::Matrix<S, 10, 1> y;
    for (int i = 0; i < 5; ++i) {
      const S f = std::get<0>(x)(i) - std::get<0>(a)(i);
      y(i) = f;
      y(5 + i) = (std::get<1>(x)(i) - std::get<1>(a)(i)) - f;
    }
    return y;
  };
  const stochastic::EnsembleResult mc = stochastic::run_batch_coupled(o, observe, fine, coarse);
  // The model above is the one `nhdiff simulate robot` runs: the registry's
  // batch hook and this model, alone on the coupled runner, give bitwise the
  // same numbers (256 paths of the same grid).
  bool same_model = false;
  {
    stochastic::EnsembleOptions g = o;
    g.paths = 256;
    const auto id = [](double, const auto& x, const auto&) { return std::get<0>(x); };
    const stochastic::EnsembleResult mine = stochastic::run_batch_coupled(
        g, id, stochastic::batch_member(cbm, BatchScheme::euler_heun, q0));
    const stochastic::EnsembleResult hook = spec.batch(g, "euler-heun");
    same_model = mine.mean.rows() == hook.mean.rows() && mine.mean.cols() == hook.mean.cols() &&
                 (mine.mean.array() == hook.mean.array()).all() &&
                 (mine.stderr_.array() == hook.stderr_.array()).all();
  }
  FiniteCheck fin("Monte Carlo means and standard errors of E[q_T]");
  const VecX q_corr = law.derived(T), q_paper = law.printed(T), q_flip = flipped.derived(T);
  const double k = tol::kSigma;  // two-sided 4σ per coordinate: false failure ≤ 5 × 6e-5
  // Per coordinate c: band_c = k se_c + bias_c + rounding_c, with bias_c =
  // |coarse − fine|_c + 2 se_c(coarse − fine) (Heun is weak order 1, so the
  // fine bias is about coarse − fine on the same path) and rounding_c: for ψ
  // and θ the noise rows and the drift of the SDE turn out constant, so the
  // estimator has no variance left (se ~1e-17 measured) and the comparison
  // there is one of rounding: ≈ 20 roundings per step on each coordinate
  // (the Heun predictor and corrector, the control variate's terms) over
  // `steps` steps, on numbers of size 1 + |E q_c|.
  const char* names[5] = {"psi1", "psi2", "x", "y", "theta"};
  double est[5], se[5], bias[5], band[5];
  double paper_ratio = 0.0, flip_ratio = 0.0, flip_se_x = 0.0;
  const bool finite_ok = mc.survivors.back() == paths;
  Checks c;
  std::ostringstream id1;
  id1 << "max over " << N
      << " random points/parameter sets (l = 0 included) of |Σ_a u_a^h u_a^h q| / (1 + |H|²), "
         "AD of the lifted frame; the paper's value 0";
  c.evidence("Σ_a u_a^h u_a^h q^i = 0", Method::closed_form, res1, tol1, id1.str());
  // The drift b that the predictions use, at the defaults, against the
  // committed SymPy derivation (robot_chaplygin.json, case 0 = RobotParams{}).
  {
    const auto j = nlohmann::json::parse(symbolic_anchor_json("robot_chaplygin"));
    const auto& c0 = j.at("numbers").at("cases").at(0);
    const auto& pp = c0.at("params");
    const bool defaults = pp.at("m0").get<double>() == p.m0 && pp.at("mw").get<double>() == p.mw &&
                          pp.at("Jw").get<double>() == p.Jw && pp.at("J0").get<double>() == p.J0 &&
                          pp.at("l").get<double>() == p.l && pp.at("R").get<double>() == p.R &&
                          pp.at("c").get<double>() == p.c;
    c.guard("anchor case 0 has the robot's default parameters", defaults, "robot_chaplygin.json");
    VecX ba(2);
    ba << c0.at("b").at(0).get<double>(), c0.at("b").at(1).get<double>();
    c.evidence("b at the defaults = SymPy anchor", Method::symbolic, max_abs(b - ba),
               tol::rounding(100, max_abs(ba)),
               "verify/symbolic/robot_chaplygin.py (out/robot_chaplygin.json), AD of O(1) data in "
               "the library");
  }
  for (int cc = 0; cc < 5; ++cc) {
    est[cc] = fin.pass(mc.mean(0, cc));
    se[cc] = fin.pass(mc.stderr_(0, cc));
    bias[cc] = fin.pass(std::abs(mc.mean(0, 5 + cc)) + 2 * mc.stderr_(0, 5 + cc));
    const tol::Tol rnd = tol::rounding(20.0 * steps, 1 + std::abs(est[cc]));
    band[cc] = k * se[cc] + bias[cc] + rnd.value;
    std::ostringstream t;
    t << "E[" << names[cc] << "_T] vs the derived law; bias budget " << bias[cc]
      << " (|coarse − fine| + 2 se) + " << rnd.text();
    c.evidence_stat(std::string("Monte Carlo E[") + names[cc] + "_T] = derived law",
                    Method::monte_carlo, est[cc], q_corr(cc), se[cc], k, bias[cc] + rnd.value,
                    t.str());
    paper_ratio = max_of({paper_ratio, std::abs(est[cc] - q_paper(cc)) / band[cc]});
    flip_ratio = max_of({flip_ratio, std::abs(est[cc] - q_flip(cc)) / band[cc]});
  }
  flip_se_x = std::abs(est[2] - q_flip(2)) / se[2];
  c.guard("every path reached T", finite_ok, std::to_string(paths) + " paths started");
  c.guard(
      "the model run is the one `nhdiff simulate robot` runs", same_model,
      "ConstrainedBrownianModel<RobotSystem, 5, 2> alone on run_batch_coupled vs the registry's "
      "batch hook (euler-heun, 256 paths): bitwise equal means and standard errors");
  std::ostringstream pp, pf;
  pp << "lifted integral curve of ½b: x " << q_paper(2) << ", y " << q_paper(3)
     << "; max over coordinates of |MC − printed| / band, required > 3";
  c.printed("printed law (E[q_t] the lifted integral curve of ½b)", paper_ratio, 1.0, 3.0,
            pp.str() + "; accepted within 1 band");
  pf << "the derived law with −b: x " << q_flip(2) << ", y " << q_flip(3) << ", psi1 " << q_flip(0)
     << "; required > 3 bands, set by the ψ rows, which have no noise left; in x alone "
     << flip_se_x << " se, " << std::abs(est[2] - q_flip(2)) / band[2] << " bands";
  c.power("sign of b: the law with −b rejected", flip_ratio, 3.0, pf.str());
  std::ostringstream os;
  os << "constrained Brownian motion on Q from its definition (the batch model of `nhdiff "
        "simulate robot`, X_0 = "
        "−½ΣΠ∇_{X_a}X_a; b not used), robot defaults, q0 = (0.3, −0.2, 0, 0, 0.4); "
        "run_batch_coupled on SIMD lanes (moved from the type-erased run_coupled_ensemble at "
        "24 steps), "
        "Stratonovich Heun, "
     << steps << " steps to T = " << T << " and a coarsen-2 member on the same paths, " << paths
     << " paths, seed " << o.seed
     << ", mean-zero control variate Σ X ΔW + ½Σ DX_b X_a (ΔW^aΔW^b − δ_ab h) subtracted; "
        "predictions from the "
        "Chaplygin diffusion with drift +½b, b = ("
     << b(0) << ", " << b(1) << "), σ_θ² = " << sig2 << ";";
  for (int cc = 0; cc < 5; ++cc)
    os << " " << names[cc] << " " << est[cc] << " ± " << se[cc] << " vs " << q_corr(cc)
       << (cc < 4 ? ";" : ".");
  os << " The ψ and θ components are linear and follow the printed law; the mean displacement of "
        "the cart keeps "
        "the printed direction (towards its centre of mass) with the damped size; "
     << ctx.seed_line();
  c.printed_as("Σ_a u_a^h u_a^h q^i = 0");
  return c.result(os.str());
}

}  // namespace

void register_robot_drift_claims(Registry& r) {
  r.add_check(
      "sec5:robot-backward-drift", Kind::statistical, check_backward_drift, __FILE__,
      Erratum{
          "Section 5.1, kinematics of the noisy cart: from Σ_a u_a^h u_a^h q^i = 0 it follows "
          "that d/dt E[q_t] = ½ b^h(E[q_t]), i.e. E[q_t] is the horizontal lift of the integral "
          "curve of ½b",
          "Σ_a u_a^h u_a^h q^i = 0 holds, so the Itô drift of q is ½ b^h(q) and "
          "d/dt E[q_t] = ½ E[b^h(q_t)]. Since b^h x ∝ cos θ, b^h y ∝ sin θ and θ_t is Gaussian "
          "with variance σ_θ² t (σ_θ² = Σ_a (u_a^h θ)²), E[x_t] = x_0 + ½ (b^h x)(q_0) ∫_0^t "
          "e^{−σ_θ² s/2} ds (likewise y): the lifted integral curve is right only for ψ¹, ψ², θ, "
          "and for x, y up to O(σ_θ² t)",
          "Monte Carlo of the robot's constrained Brownian motion from its definition, without "
          "b (claim detail): the mean of all five coordinates matches the damped formula within "
          "4σ + the measured Heun bias, and both the printed lifted curve and the law with −b "
          "are rejected by more than three times that band"});
}

}  // namespace nhdiff::verify
