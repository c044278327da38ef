// Check of `sec5:robot-backward-drift`: for the two-wheeled robot started at
// rest, the configuration follows δq = ½ b^h dt + Σ_a u_a^h δW^a (u_a the
// Gram–Schmidt frame of μ0, ^h the horizontal lift of the constraint
// connection, b the drift of e:AM).
//  (1) Σ_a u_a^h u_a^h q^i = 0 for all five coordinate functions: an
//      identity, checked by AD at random points and parameter sets.
//  (2) The paper concludes d/dt E[q_t] = ½ b^h(E[q_t]).  Because of (1) the
//      Itô drift of q is ½ b^h(q), but b^h depends on θ through cos θ,
//      sin θ, and θ diffuses (additive noise of rate σ_θ² = Σ_a (u_a^h θ)²),
//      so E[x_t] involves E[cos θ_s] = cos θ̄_s e^{−σ_θ² s/2}: the mean is
//      NOT the lifted integral curve in x and y.  Monte Carlo decides.
#include <cmath>
#include <random>
#include <sstream>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"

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
  const double tol1 = 1e-12;  // O(10²) flops on O(1..10) entries: rounding

  // (2) Monte Carlo of the mean motion at the default parameters.
  RobotParams p;
  RobotSystem sys{p};
  auto model = make_robot_model(p);
  VecX f0 = VecX::Zero(3);
  VecX q0(5);
  q0 << 0.3, -0.2, 0.0, 0.0, 0.4;
  const VecX b = model->drift(q0.head(2));
  auto drift = [&](const VecX& q) {
    return VecX(0.5 * horizontal_lift_matrix(sys, q) * b);
  };
  // The printed and the derived (damped) mean laws, and σ_θ² = Σ_a (u_a^h θ)²,
  // come from the library (mechanics::robot_mean_law, derivation in robot.hpp).
  const RobotMeanLaw law = robot_mean_law(p, q0);
  const double sig2 = law.sigma_theta2;
  const double T = ctx.quick ? 0.8 : 1.2;
  const int steps = ctx.quick ? 160 : 240;
  const int paths = ctx.quick ? 4000 : 20000;
  const double h = T / steps;
  std::mt19937_64 prng(ctx.seed ^ 0x77);
  std::normal_distribution<double> N01;
  // Estimator of E[x_T], E[y_T]: x_T − (Itô sum Σ (u_a^h x)(q_n) ΔW^a_n), whose
  // subtracted part has mean zero exactly; this removes the martingale noise.
  Moments sx("estimator of E[x_T]"), sy("estimator of E[y_T]"), sxc("coarse - fine estimator of E[x_T]");
  for (int m = 0; m < paths; ++m) {
    VecX q = q0, qc = q0;  // fine (h) and coarse (2h) on the same path
    double mx = 0, my = 0, mxc = 0;
    VecX pend = VecX::Zero(2);
    for (int s = 0; s < steps; ++s) {
      VecX dW(2);
      dW << N01(prng) * std::sqrt(h), N01(prng) * std::sqrt(h);
      auto heun = [&](VecX& x, const VecX& w, double dt, double& mxx, double* myy) {
        MatX Ha = lifted_frame(sys, f0, x);
        VecX da = drift(x);
        mxx += Ha.row(2).dot(w);
        if (myy) *myy += Ha.row(3).dot(w);
        VecX xp = x + da * dt + Ha * w;
        MatX Hb = lifted_frame(sys, f0, xp);
        x += 0.5 * (da + drift(xp)) * dt + 0.5 * (Ha + Hb) * w;
      };
      heun(q, dW, h, mx, &my);
      pend += dW;
      if (s % 2 == 1) {
        heun(qc, pend, 2 * h, mxc, nullptr);
        pend.setZero();
      }
    }
    const double ex = q(2) - mx, ey = q(3) - my, exc = qc(2) - mxc;
    sx.add(ex);
    sy.add(ey);
    sxc.add(exc - ex);
  }
  auto ms = [&](const Moments& a, double& m, double& se) { a.mean_se(paths, m, se); };
  double Ex, sex, Ey, sey, dx, sedx;
  ms(sx, Ex, sex);
  ms(sy, Ey, sey);
  ms(sxc, dx, sedx);
  // Printed statement: E[q_t] follows ½ b^h along its own integral curve
  // (here ½ b^h θ = 0, so it is x0 + T·½ dx(hl b)(q0)); corrected: x, y
  // damped by E e^{iθ_s} = e^{iθ0 − σ_θ² s/2}.
  const VecX q_paper = law.printed(T), q_corr = law.derived(T);
  const double x_paper = q_paper(2), y_paper = q_paper(3);
  const double x_corr = q_corr(2), y_corr = q_corr(3);
  const double bias = std::abs(dx) + 2 * sedx;  // Heun weak bias at h ≈ coarse − fine
  const double k = 4.0;
  const double se = max_of({sex, sey});
  const double resid = max_of({std::abs(Ex - x_corr), std::abs(Ey - y_corr)});
  const double band = k * se + bias;
  const double gap_paper = max_of({std::abs(Ex - x_paper), std::abs(Ey - y_paper)});
  const bool paper_rejected = gap_paper > 3 * band;
  std::ostringstream os;
  os << "(1) Σ_a u_a^h u_a^h q^i at " << N << " random points/parameter sets (l = 0 included): max "
     << res1 << " (tol " << tol1 << "). (2) robot defaults, q0 = (0.3, −0.2, 0, 0, 0.4), b = ("
     << b(0) << ", " << b(1) << "), σ_θ² = " << sig2 << "; Stratonovich Heun, " << steps
     << " steps to T = " << T << ", " << paths << " paths, seed " << ctx.seed
     << ", martingale part subtracted: E[x_T] = " << Ex << " ± " << sex << ", E[y_T] = " << Ey
     << " ± " << sey << "; corrected (damped by E cos θ) " << x_corr << ", " << y_corr
     << "; printed (lifted integral curve of ½b) " << x_paper << ", " << y_paper
     << "; Heun bias budget (coarse − fine) " << bias << "; rule " << k
     << "σ + bias; printed statement " << (paper_rejected ? "rejected" : "NOT rejected")
     << " (gap " << gap_paper << " vs band " << band << "). The ψ and θ components are "
        "linear and follow the printed law; the mean displacement of the cart keeps the "
        "printed direction (towards its centre of mass) with the damped size";
  Result r = statistical_result(resid, 0.0, se, k, bias, os.str(), /*corrected=*/true);
  r.residual = resid;
  if (res1 > tol1 || !paper_rejected) r.verdict = Verdict::failed;
  return r;
}

}  // namespace

void register_robot_drift_claims(Registry& r) {
  r.add_check(
      "sec5:robot-backward-drift", Kind::statistical, check_backward_drift, __FILE__,
      Erratum{"Section 5.1, kinematics of the noisy cart: from Σ_a u_a^h u_a^h q^i = 0 it follows "
              "that d/dt E[q_t] = ½ b^h(E[q_t]), i.e. E[q_t] is the horizontal lift of the integral "
              "curve of ½b",
              "Σ_a u_a^h u_a^h q^i = 0 holds, so the Itô drift of q is ½ b^h(q) and "
              "d/dt E[q_t] = ½ E[b^h(q_t)]. Since b^h x ∝ cos θ, b^h y ∝ sin θ and θ_t is Gaussian "
              "with variance σ_θ² t (σ_θ² = Σ_a (u_a^h θ)²), E[x_t] = x_0 + ½ (b^h x)(q_0) ∫_0^t "
              "e^{−σ_θ² s/2} ds (likewise y): the lifted integral curve is right only for ψ¹, ψ², θ, "
              "and for x, y up to O(σ_θ² t)",
              "Monte Carlo of the robot's Stratonovich equation (claim detail): the mean of (x, y) "
              "matches the damped formula within 4σ + the measured Heun bias, and the printed "
              "lifted curve is rejected by more than three times that band"});
}

}  // namespace nhdiff::verify
