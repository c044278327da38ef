// Check of `e:hor-om-coord`: the horizontal lift on the orthonormal frame
// bundle in coordinates against its definition (a frame parallel along a
// curve, obtained by integrating the transport ODE, and the connection form
// annihilating horizontal vectors), tangency of the L_i to F, and the
// O(d)-equivariance of the canonical horizontal fields L_i (`e:L`).
#include <cmath>

#include "claims_geometry_common.hpp"
#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/parallel_transport.hpp"
#include "nhdiff/verify/aggregate.hpp"

namespace nhdiff::verify {
namespace {
using namespace nhdiff::geometry;

Result check_hor_om(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  OdeOptions opt;
  opt.abs_tol = geo::kOdeStepTol;
  opt.rel_tol = geo::kOdeStepTol;
  auto r_flow = Extremum::max("parallel frame flow residual");
  auto r_defect = Extremum::max("frame defect after the flow");
  auto r_omega_h = Extremum::max("omega on horizontal vectors");
  auto r_omega_v = Extremum::max("omega(0, eA) - A");
  auto r_tangent = Extremum::max("d(e'mu e)(L_i)");
  auto r_eq_L = Extremum::max("equivariance residual of L");
  auto r_eq_hl = Extremum::max("equivariance residual of hl");
  auto power = Extremum::min("defect rate of the flipped-sign lift", 1e300);
  auto kmu = Extremum::max("cond(mu)");
  auto steps = Extremum::max("RKF78 steps (upper bound) of one sample's two solves");
  for (int it = 0; it < N; ++it) {
    const int n = geo::sample_dim(it);
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng);
    kmu.add(geo::cond(g(q)));
    MatX e = random_frame(g, q, rng);
    VecX x = frame_join<double>(q, e);
    const int D = n + n * n;
    VecX w = random_vector(n, rng);
    VecX hw = frame_horizontal_lift(g, q, e, w);
    MatX L = canonical_horizontal_fields(g, x);
    const double sc = 1.0 + max_abs(L);
    // Connection form: kills horizontal vectors, reproduces A on the
    // fundamental field (0, eA) of A ∈ so(d).
    r_omega_h.add(max_abs(frame_connection_form(g, x, hw)) / sc);
    for (int i = 0; i < n; ++i)
      r_omega_h.add(max_abs(frame_connection_form(g, x, VecX(L.col(i)))) / sc);
    MatX Araw = MatX::Random(n, n);
    MatX Askew = Araw - Araw.transpose();
    VecX fund = frame_join<double>(VecX::Zero(n), MatX(e * Askew));
    r_omega_v.add(max_abs(frame_connection_form(g, x, fund) - Askew) / sc);
    // L_i tangent to F: the derivative of eᵀμ(q)e along L_i vanishes (AD).
    auto gram = [&g, n](const auto& y) {
      using T = typename std::decay_t<decltype(y)>::Scalar;
      Frame<T> f = frame_split(y);
      Mat<T> M = f.e.transpose() * g(f.q) * f.e;
      return Vec<T>(Eigen::Map<const Vec<T>>(M.data(), n * n));
    };
    MatX Jg = ad::jacobian(gram, x);
    r_tangent.add(max_abs(Jg * L) / sc);
    {  // power: the lift with the sign of Γ flipped leaves F
      MatX Lf = L;
      for (int c = 0; c < n; ++c) {
        VecX col = L.col(c);
        VecX hlw = col;
        hlw.tail(n * n) = -col.tail(n * n);
        Lf.col(c) = hlw;
      }
      power.add(max_abs(Jg * Lf) / sc);
    }
    // O(d)-equivariance: T R_G · L_i(x) = Σ_j G_ij L_j(x·G), and
    // T R_G · hl_x(w) = hl_{x·G}(w).  T R_G by AD of the action.
    MatX Gm = random_orthogonal(n, rng);
    MatX JR = ad::jacobian([&Gm](const auto& y) { return frame_right_action(y, Gm); }, x);
    VecX xG = frame_right_action(x, Gm);
    MatX LG = canonical_horizontal_fields(g, xG);
    r_eq_L.add(max_abs(JR * L - LG * Gm.transpose()) / sc);
    Frame<double> fG = frame_split(xG);
    r_eq_hl.add(max_abs(JR * hw - frame_horizontal_lift(g, fG.q, fG.e, w)) / sc);
    // Definition: the horizontal space is spanned by velocities of frames
    // parallel along curves.  Transport e along c(t) = q + tA + ½t²Z by the
    // ODE (parallel_transport, column by column) and compare with the flow
    // of the vector field (q, e) ↦ hl_(q,e)(ċ(t)) of e:hor-om-coord.
    VecX A = 0.5 * random_vector(n, rng), Z = 0.5 * random_vector(n, rng);
    long curve_calls = 0, flow_calls = 0;
    long* cc = &curve_calls;
    auto curve = [q, A, Z, cc](const auto& t) {
      using S = std::decay_t<decltype(t)>;
      ++*cc;
      Vec<S> c(q.size());
      for (int k = 0; k < q.size(); ++k) c(k) = q(k) + t * A(k) + 0.5 * t * t * Z(k);
      return c;
    };
    MatX E1 = parallel_transport(g, curve, 0.0, 1.0, e, opt);
    const long pt_calls = curve_calls;
    auto flow = [&](double t, const VecX& y) {
      ++flow_calls;
      Frame<double> f = frame_split(y);
      return frame_horizontal_lift(g, f.q, f.e, curve_velocity(curve, t));
    };
    VecX y1 = integrate_ode(flow, x, 0.0, 1.0, opt);
    // Each right-hand side of the transport ODE evaluates the curve twice
    // (c(t) and its velocity by AD), RKF78 13 stages per attempted step:
    // (calls/2)/13 attempted steps bound the accepted ones; the flow's
    // evaluations are counted directly.
    steps.add((0.5 * static_cast<double>(pt_calls) + static_cast<double>(flow_calls)) /
              geo::kRkf78Stages);
    VecX ref = frame_join<double>(curve(1.0), E1);
    const double s1 = 1.0 + max_abs(ref);
    r_flow.add(max_abs(y1 - ref) / s1);
    r_defect.add(frame_defect(g, y1));
    (void)D;
  }
  // Tolerances.  The lift, L, and ω go through the Christoffel symbols
  // (a solve with μ of measured condition κ, n ≤ 6): algebraic(6, κ_max),
  // relative to 1 + max|L|.  ODE: two controlled RKF78 solves (per-step
  // tolerance 1e-12 relative to 1 + |x|), errors adding at most linearly
  // over the counted steps (upper bound, largest over the samples).
  const tol::Tol t_alg = tol::algebraic(geo::kMaxDim, kmu);
  const tol::Tol t_ode = tol::ode(opt.abs_tol, steps);
  Checks c;
  c.evidence("flow of e:hor-om-coord lift vs ODE parallel frame", Method::ode, r_flow, t_ode,
             "frames transported column by column by the library's parallel_transport ODE against "
             "integrate_ode of (q, e) -> hl_(q,e)(c'(t)); relative to 1 + max|reference|");
  c.evidence("frame defect |e'mu e - I| after the flow", Method::ode, r_defect, t_ode,
             "the flow of the lift keeps frames mu-orthonormal (metric compatibility)");
  c.evidence("L_i tangent to F: d(e'mu e)(L_i) = 0", Method::other_formula, r_tangent, t_alg,
             "Jacobian of the Gram map (q, e) -> e'mu(q)e by AD of the metric, applied to the L_i "
             "built from the Christoffel symbols");
  c.consistency("omega(hl(w)) = 0 and omega(L_i) = 0", r_omega_h, t_alg,
                "connection form and lift are built from the same Gamma: holds by construction");
  c.consistency("omega(0, eA) = A for A in so(d)", r_omega_v, t_alg,
                "omega of a vertical vector is e^-1 times its e-part: by construction");
  c.consistency("T R_G L(x) = L(xG) G^T", r_eq_L, t_alg,
                "the lift is linear in e, so right translation commutes with it by construction "
                "(T R_G by AD of the action)");
  c.consistency("T R_G hl_x(w) = hl_xG(w)", r_eq_hl, t_alg, "as above");
  c.power("lift with flipped Gamma sign leaves F", power, t_alg,
          "smallest defect rate |d(e'mu e)(L_flipped)| over the points must exceed the tangency "
          "tolerance");
  c.info("conditioning", fmt::format("max cond(mu) {:.3g}; at most {:.3g} RKF78 steps per sample "
                                     "(counted)",
                                     kmu.value(), steps.value()));
  c.printed_as("flow of e:hor-om-coord lift vs ODE parallel frame");
  return c.result(fmt::format(
      "{} seeded points (seed {}), RandomMetric in dims 2..6, random mu-orthonormal "
      "frames (both orientations), Haar-random G in O(d), T R_G by AD; parallel "
      "frames along quadratic curves over [0,1] by RKF78 (abs=rel=1e-12). Power: the lift "
      "with the sign of Gamma flipped has d(e'mu e)(L) >= {:.3g} at every point.",
      N, ctx.seed, power.value()));
}

}  // namespace

void register_geometry_frame_claim(Registry& r) {
  r.add_check("e:hor-om-coord", Kind::identity, check_hor_om, __FILE__);
}

}  // namespace nhdiff::verify
