// Claims prop:S-equiv (equivariant reduction; Bessel process as the radial
// part of Brownian motion in R^n, plus the frame-bundle operator of e:SL)
// and sec3:calogero-moser (Brownian motion on u(n) ≅ i·Herm(n) reduced by
// the adjoint action: Dyson-type eigenvalue diffusion).
#include <cmath>
#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"
#include "nhdiff/stochastic/reduction.hpp"
#include "nhdiff/verify/budget.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "sg_common.hpp"

namespace nhdiff::verify::sg {

namespace {

/// Fields of Brownian motion in flat coordinates: drift 0, noise e_i.
struct FlatBM {
  int n;
  template <class S>
  Mat<S> operator()(const Vec<S>& x) const {
    Mat<S> F = Mat<S>::Zero(x.size(), n + 1);
    for (int i = 0; i < n; ++i) F(i, i + 1) = S(1.0);
    return F;
  }
};

// ------------------------------------------------------------ prop:S-equiv
Result check_S_equiv(const Context& ctx) {
  Checks c;
  std::mt19937_64 rng(ctx.seed);
  // (1) e:S-equiv for Brownian motion in R^n with O(n) and ρ = id, and for
  // the frame-bundle operator of e:SL with the right O(d)-action (turned
  // left by inversion: G·(q, e) = (q, e G⁻¹), ρ(G) = G).
  auto eq_flat = Extremum::max("e:S-equiv residual, flat BM");
  auto eq_frame = Extremum::max("e:S-equiv residual, frame bundle");
  auto eq_frame_wrong = Extremum::min("e:S-equiv residual with trivial rho", 1e300);
  auto kappa = Extremum::max("cond(mu)");
  for (int r = 0; r < 100; ++r) {
    const int n = 2 + r % 3;
    MatX g = geometry::random_orthogonal(n, rng);
    VecX x = geometry::random_vector(n, rng);
    auto act = [](const MatX& G, const auto& y) {
      using Sc = typename std::decay_t<decltype(y)>::Scalar;
      return Vec<Sc>(G.cast<Sc>() * y);
    };
    eq_flat.add(stochastic::equivariance_residual(FlatBM{n}, act, g, g, x));
    // frame bundle of a random metric
    const int d = 2 + r % 2;
    auto met = geometry::RandomMetric::sample(d, rng);
    VecX q = geometry::random_point(d, rng);
    kappa.add(spd_cond(met(q)));
    VecX fx = geometry::frame_join<double>(q, geometry::random_frame(met, q, rng));
    MatX G = geometry::random_orthogonal(d, rng);
    auto fields = [&](const VecX& y) {
      MatX L = geometry::canonical_horizontal_fields(met, y);
      MatX F(y.size(), d + 1);
      F.col(0).setZero();
      F.rightCols(d) = L;
      return F;
    };
    auto fact = [](const MatX& H, const auto& y) {
      return geometry::frame_right_action(y, MatX(H.transpose()));  // e ↦ e H⁻¹
    };
    eq_frame.add(stochastic::equivariance_residual(fields, fact, G, G, fx));
    // the same with the trivial representation (an invariant, projectable
    // operator in the sense of LO08a) must fail: S is equivariant, not invariant
    eq_frame_wrong.add(
        stochastic::equivariance_residual(fields, fact, G, MatX::Identity(d, d), fx));
  }
  // Matrix products of O(1) numbers, n ≤ 4: rounding(n² = 16); the frame
  // fields go through Christoffel symbols (a solve with the measured κ(μ),
  // d ≤ 3): algebraic(3, κ_max).
  const tol::Tol t_flat = tol::rounding(16.0);
  const tol::Tol t_frame = tol::algebraic(3, kappa);
  c.consistency(
      "e:S-equiv flat BM, O(n)", eq_flat, t_flat,
      "100 random (g, x), n = 2..4: constant fields e_i and a linear action, so T g X = ρ(g) X "
      "holds by construction");
  c.consistency(
      "e:S-equiv frame bundle, O(d)", eq_frame, t_frame,
      "100 random metrics/frames/G, d = 2, 3: the canonical fields are linear in e, so right "
      "translation commutes with them by construction (as in e:L)");
  c.power("frame bundle with trivial ρ rejected", eq_frame_wrong, 1e6 * t_frame.value,
          "min over samples of the e:S-equiv residual with ρ = id (the operator is equivariant, "
          "not invariant); "
          "threshold six decades above the rounding tolerance");

  // (2) e:A_0 for the radial projection π(x) = |x|: A(π*f)(x) = (A_0 f)(|x|)
  // with A_0 = ½ f'' + (n−1)/(2r) f', and A(π*f) is G-invariant.
  auto gen = Extremum::max("Bessel generator residual");
  auto inv = Extremum::max("invariance residual");
  auto wrong = Extremum::min("miss of the wrong A_0", 1e300);
  int count = 0;
  for (int r = 0; r < 120; ++r) {
    const int n = 2 + r % 4;
    VecX x = geometry::random_vector(n, rng);
    const double a = sampling::normal(rng), b = sampling::normal(rng),
                 c = 0.5 + std::abs(sampling::normal(rng));
    auto f = [=](const auto& s) {
      using std::cos;
      return a * s * s + b * cos(c * s) + 0.3 * s * s * s * s;
    };
    auto pif = [&](const auto& y) {
      using std::sqrt;
      return f(sqrt(y.dot(y)));
    };
    const double lhs = stochastic::generator_apply(FlatBM{n}, n, pif, x);
    const double rad = x.norm();
    const double rhs = stochastic::bessel_generator(n, f, rad);
    MatX g = geometry::random_orthogonal(n, rng);
    const double lhs_g = stochastic::generator_apply(FlatBM{n}, n, pif, VecX(g * x));
    auto fw = [&](const auto& s) { return f(s); };
    // wrong A_0: drift (n−1)/r (twice the right one)
    using D = ad::Dual<double>;
    D s1(rad, 1.0);
    const double f1 = fw(s1).d;
    const double wrong_rhs = rhs + (n - 1) / (2.0 * rad) * f1;
    const double scale = 1.0 + std::abs(rhs);
    gen.add(std::abs(lhs - rhs) / scale);
    inv.add(std::abs(lhs_g - lhs) / scale);
    wrong.add(std::abs(lhs - wrong_rhs) / scale + (std::abs(f1) < 1e-3 ? 1e300 : 0.0));
    ++count;
  }
  // Both sides exact (AD) in double: A(π*f) sums n ≤ 5 second derivatives
  // of f(√(x·x)), each a chain of ~20 operations; the closed form A_0 f a
  // few more: rounding(256) relative to 1 + |A_0 f|.
  const tol::Tol t_gen = tol::rounding(256.0);
  c.evidence(
      "e:A_0 Bessel generator", Method::other_formula, gen, t_gen,
      std::to_string(count) +
          " random x ∈ R^n (n = 2..5) and radial test functions: A(π*f) by AD of the "
          "flat generator (generator_apply) against the closed form A_0 f = ½f'' + (n−1)/(2r)f' "
          "(bessel_generator), relative");
  c.evidence("A preserves invariant functions", Method::other_formula, inv, t_gen,
             "max |A(π*f)(gx) − A(π*f)(x)| relative, g random orthogonal");
  c.power("wrong A_0 drift (n−1)/r rejected", wrong, 1e6 * t_gen.value,
          "min relative residual with the doubled drift; threshold six decades above the rounding "
          "tolerance");

  // (3) projected process |x₀ + W_t| (exact sampling) vs the A_0-diffusion
  // (drift-implicit Euler of dR = dB + (n−1)/(2R)dt).
  // Moments from A_0 by AD: A_0 r² = n, A_0 r⁴ = (2n+4) r², so
  // E R² = r₀² + n t, E R⁴ = r₀⁴ + (2n+4)(r₀² t + n t²/2).
  {
    const int n = 3;
    const double r0 = 1.0, t = 0.5;
    auto r2 = [](const auto& s) { return s * s; };
    auto r4 = [](const auto& s) { return s * s * s * s; };
    double rec = std::abs(stochastic::bessel_generator(n, r2, 0.7) - n) +
                 std::abs(stochastic::bessel_generator(n, r4, 0.7) - (2 * n + 4) * 0.49);
    // Sum of two AD evaluations of size ≤ 10, each a few operations.
    c.evidence("A_0 moment recursion", Method::closed_form, rec, tol::rounding(16.0, 10.0),
               "A_0 r² = n, A_0 r⁴ = (2n+4)r² at r = 0.7 by AD against the closed forms");
    const double m2 = r0 * r0 + n * t;
    const double m4 = std::pow(r0, 4) + (2 * n + 4) * (r0 * r0 * t + n * t * t / 2);
    const long paths = ctx.quick ? 40000 : 400000;
    const int n_fine = 200;
    const double h = t / n_fine;
    // Exact sampling of |x0 + W_t|: Brownian motion in R³, one exact
    // Euler–Maruyama step of length t (additive noise), its own stream.
    stochastic::EnsembleOptions oe;
    oe.paths = paths;
    oe.steps = 1;
    oe.t_end = t;
    oe.seed = ctx.seed ^ 0xBE56;
    oe.threads = 0;
    oe.observe_dim = 2;
    oe.observe = [](double, const VecX& x, VecX& y) {
      const double R2 = x.squaredNorm();
      y.resize(2);
      y << R2, R2 * R2;
    };
    VecX X0 = VecX::Zero(3);
    X0(0) = r0;
    const auto em = stochastic::make_scheme("euler-maruyama");
    const auto ex = stochastic::run_ensemble(stochastic::flat_brownian_system(3), *em, X0, oe);
    // The A_0-diffusion: drift-implicit Euler at h and 2h on one Brownian
    // path (run_coupled_ensemble), with the sign-flipped alternative
    // (explicit Euler–Maruyama, reflected at 0) as a third member.
    const stochastic::System bes = stochastic::bessel_system(n);
    const auto imp = stochastic::drift_implicit_euler(stochastic::bessel_implicit_solve(n));
    const VecX R0 = VecX::Constant(1, r0);
    stochastic::EnsembleOptions o;
    o.paths = paths;
    o.steps = n_fine;
    o.t_end = t;
    o.seed = ctx.seed ^ 0xBE55;
    o.threads = 0;
    const auto bobs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      const double f2 = x[0](0) * x[0](0), c2 = x[1](0) * x[1](0);
      y.resize(7);
      y << f2, f2 * f2, c2, c2 * c2, c2 - f2, c2 * c2 - f2 * f2, x[2](0) * x[2](0);
    };
    // The alternative is a third member (it can stop only at R = 0 exactly,
    // where its drift is infinite; any lost path fails the check below).
    const stochastic::System flip = stochastic::bessel_system(n, -1.0, true);
    const auto rb = stochastic::run_coupled_ensemble(
        {{bes, *imp, R0}, {bes, *imp, R0, 2}, {flip, *em, R0}}, bobs, 7, o);
    const long lost = paths - static_cast<long>(rb.survivors[0]);
    const double k = kK;
    std::string common = std::to_string(paths) + " paths, n = 3, r0 = 1, t = 0.5, seed " +
                         std::to_string(ctx.seed ^ 0xBE55);
    c.evidence_stat("projected |x0+W_t|: E R^2", Method::monte_carlo, ex.mean(0, 0), m2,
                    ex.stderr_(0, 0), k, 0.0,
                    common + " (exact sampling: flat_brownian_system, one exact step, seed " +
                        std::to_string(ctx.seed ^ 0xBE56) + "; no bias)");
    c.evidence_stat("projected |x0+W_t|: E R^4", Method::monte_carlo, ex.mean(0, 1), m4,
                    ex.stderr_(0, 1), k, 0.0, "same samples");
    const double bb2 = coupled_bias(rb.mean(0, 4), rb.stderr_(0, 4)),
                 bb4 = coupled_bias(rb.mean(0, 5), rb.stderr_(0, 5));
    const double b2 = lost == 0 ? rb.mean(0, 0) : std::nan("");
    c.guard("A_0-diffusion: no path lost", lost == 0, std::to_string(lost) + " paths lost");
    c.evidence_stat(
        "A_0-diffusion E R^2", Method::monte_carlo, b2, m2, rb.stderr_(0, 0), k, bb2,
        std::to_string(n_fine) + " drift-implicit Euler steps (h = " + fmt_num(h) +
            ") of stochastic::bessel_system on run_coupled_ensemble, bias budget from the "
            "coupled coarsen-2 member (" +
            fmt_num(rb.mean(0, 2), 6) + "); " + std::to_string(lost) +
            " paths lost (the implicit step stays > 0, the reflected alternative finite; any loss "
            "fails)");
    c.evidence_stat("A_0-diffusion E R^4", Method::monte_carlo, rb.mean(0, 1), m4, rb.stderr_(0, 1),
                    k, bb4, "at 2h " + fmt_num(rb.mean(0, 3), 6));
    power_alt(c, "sign-flipped Bessel drift E R^2", rb.mean(0, 6), m2, k * rb.stderr_(0, 0) + bb2,
              kPowerFactor,
              "dR = dB − (n−1)/(2R)dt (explicit Euler–Maruyama, reflected at 0), same noise");
  }
  // (4) A curved G-manifold (issue 22 item 6): the round S² with SO(2), the
  // rotations about the axis, in the stereographic chart u from the south
  // pole (z = (|u|² − 1)/(|u|² + 1); a rotation about the axis rotates u).
  // The invariant z reduces Brownian motion to the latitude process, whose
  // generator is ½Δ on functions of z: A_0 f = ½(1 − z²) f'' − z f' (the
  // orbit circles have length 2π√(1 − z²)).  Evidence: A(π*f) on the frame
  // bundle, by nested AD of the canonical horizontal fields of the chart's
  // metric (generator_apply: the frame-bundle construction, nothing of the
  // sphere written by hand), against A_0 f at random frames over random
  // points, and its invariance under the rotations; power: A_0 without the
  // orbit term, ½(1 − z²) f''.  Then the projected frame-bundle Brownian
  // motion (stochastic::sphere_frame_system) against the moment E z³ that
  // A_0 gives: A_0 z = −z, A_0 z³ = 3z − 6z³, so
  //   E z_t³ = z0³ e^{−6t} + (3/5) z0 (e^{−t} − e^{−6t}).
  {
    const geometry::SphereStereographic sph;
    auto gen_s = Extremum::max("latitude generator residual, S^2");
    auto inv_s = Extremum::max("latitude invariance residual, S^2");
    auto wrong_s = Extremum::min("miss of A_0 without the orbit term", 1e300);
    auto esz = Extremum::max("frame entry size, S^2 chart", 1.0);
    int ns = 0;
    for (int r = 0; r < 60; ++r) {
      const VecX u = 0.8 * geometry::random_vector(2, rng);
      const MatX e = geometry::random_frame(sph, u, rng);
      const double a = sampling::normal(rng), b = sampling::normal(rng);
      auto f = [=](const auto& z) { return a * z + b * z * z + 0.3 * z * z * z; };
      auto pif = [&](const auto& y) {
        const auto r2 = y(0) * y(0) + y(1) * y(1);
        return f((r2 - 1.0) / (r2 + 1.0));
      };
      auto fields = [&](const auto& y) {
        using T = typename std::decay_t<decltype(y)>::Scalar;
        const Mat<T> L = geometry::canonical_horizontal_fields(sph, Vec<T>(y));
        Mat<T> F = Mat<T>::Zero(y.size(), L.cols() + 1);
        F.rightCols(L.cols()) = L;
        return F;
      };
      const VecX fx = geometry::frame_join<double>(u, e);
      const double lhs = stochastic::generator_apply(fields, 2, pif, fx);
      const double r2 = u.squaredNorm(), z = (r2 - 1.0) / (r2 + 1.0);
      using D = ad::Dual<double>;
      using DD = ad::Dual<D>;
      const DD fz = f(DD(D(z, 1.0), D(1.0, 0.0)));
      const double f1 = fz.a.d, f2 = fz.d.d;
      const double rhs = 0.5 * (1.0 - z * z) * f2 - z * f1;
      const double phi = 6.283185307179586 * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      Eigen::Matrix2d R;
      R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
      const double lhs_g = stochastic::generator_apply(
          fields, 2, pif, VecX(geometry::frame_join<double>(VecX(R * u), MatX(R * e))));
      const double scale = 1.0 + std::abs(rhs);
      esz.add(max_abs(e));
      gen_s.add(std::abs(lhs - rhs) / scale);
      inv_s.add(std::abs(lhs_g - lhs) / scale);
      const double wrong_rhs = 0.5 * (1.0 - z * z) * f2;
      wrong_s.add(std::abs(lhs - wrong_rhs) / scale + (std::abs(z * f1) < 1e-3 ? 1e300 : 0.0));
      ++ns;
    }
    // Nested AD (second derivatives) through the Christoffel symbols of the
    // conformal 2×2 metric (its inverse in closed form, κ = 1), about 10³
    // operations on the frame entries, of the measured size E: rounding of
    // 10³ operations on E² (the operator is quadratic in the frame),
    // relative to 1 + |A_0 f|.
    const tol::Tol t_s = tol::rounding(1e3, esz.value() * esz.value());
    c.evidence("latitude generator on S^2 (frame bundle)", Method::closed_form, gen_s, t_s,
               std::to_string(ns) +
                   " random (u, frame, f) in the stereographic chart of S^2: A(pi*f) by nested "
                   "AD of the canonical horizontal fields (generator_apply) against A_0 f = "
                   "1/2(1 - z^2) f'' - z f', relative");
    c.evidence("latitude generator invariant under the rotations about the axis",
               Method::other_formula, inv_s, t_s,
               "A(pi*f) at (R u, R e) against (u, e), R a random rotation");
    c.power("latitude A_0 without the orbit term rejected", wrong_s, 1e6 * t_s.value,
            "min relative residual with 1/2(1 - z^2) f'' (the drift -z f' of the orbit length "
            "dropped); threshold six decades above the rounding tolerance");
    // The moment of z³ from A_0 by AD: A_0 z = −z and A_0 z³ = 3z − 6z³ at z = 0.7.
    {
      using D = ad::Dual<double>;
      using DD = ad::Dual<D>;
      auto a0 = [](auto fn, double z) {
        const auto y = fn(DD(D(z, 1.0), D(1.0, 0.0)));
        return 0.5 * (1.0 - z * z) * y.d.d - z * y.a.d;
      };
      const double rec_s =
          std::abs(a0([](const auto& s) { return s; }, 0.7) + 0.7) +
          std::abs(a0([](const auto& s) { return s * s * s; }, 0.7) - (3 * 0.7 - 6 * 0.343));
      c.evidence("latitude moment recursion", Method::closed_form, rec_s, tol::rounding(16.0, 10.0),
                 "A_0 z = -z and A_0 z^3 = 3z - 6z^3 at z = 0.7 by AD against the closed forms");
    }
    const long paths_s = ctx.quick ? 20000 : 200000;
    const int n_fine = 40;
    const double ts = 0.5, z0 = 0.5;
    const stochastic::System sys = stochastic::sphere_frame_system();
    const VecX x0 =
        stochastic::sphere_frame_state(Eigen::Vector3d(std::sqrt(1 - z0 * z0), 0.0, z0), 0.91);
    stochastic::EnsembleOptions os;
    os.paths = paths_s;
    os.steps = n_fine;
    os.t_end = ts;
    os.seed = ctx.seed ^ 0x52EC;
    os.threads = 0;
    const auto heun = stochastic::make_scheme("euler-heun");
    const auto sobs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      const double zf = stochastic::sphere_frame_embed(x[0])(2),
                   zc = stochastic::sphere_frame_embed(x[1])(2);
      y.resize(2);
      y << zf * zf * zf, zc * zc * zc - zf * zf * zf;
    };
    const auto rs =
        stochastic::run_coupled_ensemble({{sys, *heun, x0}, {sys, *heun, x0, 2}}, sobs, 2, os);
    const long lost_s = paths_s - static_cast<long>(rs.survivors[0]);
    const double m3 =
        std::pow(z0, 3) * std::exp(-6 * ts) + 0.6 * z0 * (std::exp(-ts) - std::exp(-6 * ts));
    const double k = kK;
    const double bs = coupled_bias(rs.mean(0, 1), rs.stderr_(0, 1));
    c.guard("S^2 projected process: no path lost", lost_s == 0,
            std::to_string(lost_s) + " paths lost (the sphere System never stops one)");
    c.evidence_stat(
        "projected frame-bundle BM on S^2: E z_t^3 = A_0 moment", Method::monte_carlo,
        lost_s == 0 ? rs.mean(0, 0) : std::nan(""), m3, rs.stderr_(0, 0), k, bs,
        std::to_string(paths_s) + " paths, " + std::to_string(n_fine) +
            " Euler-Heun steps to t = 0.5 from z0 = 0.5 (sphere_frame_system on "
            "run_coupled_ensemble, coarsen-2 member for the bias |D| + 3 se(D)), seed " +
            std::to_string(ctx.seed ^ 0x52EC));
    c.printed_as("latitude generator on S^2 (frame bundle)");
  }
  c.printed_as("e:A_0 Bessel generator");
  c.printed_as("A_0-diffusion E R^2");
  return c.result(std::string(ctx.quick ? "quick" : "full") + " mode, seed " +
                  std::to_string(ctx.seed) +
                  "; k = 4 standard errors plus the measured bias budget");
}

// ----------------------------------------------------- Calogero–Moser
Result check_calogero(const Context& ctx) {
  Checks c;
  std::mt19937_64 rng(ctx.seed);
  // (1) e:S-equiv for Brownian motion on Herm(n) under conjugation, ρ = Ad_U
  // in the orthonormal basis (its matrix by AD of the linear map).
  auto eq = Extremum::max("e:S-equiv residual for Ad(U(n))");
  auto ortho = Extremum::max("|rho^T rho - I|");
  for (int r = 0; r < 30; ++r) {
    const int n = 2 + r % 3;
    stochastic::HermitianBasis B(n);
    // random unitary: exp(i K) with K Hermitian, via the real form
    MatX Ar = sampling::normal_matrix(rng, n, n);
    MatX Ai = sampling::normal_matrix(rng, n, n);
    Eigen::MatrixXcd Z(n, n);
    Z.real() = Ar;
    Z.imag() = Ai;
    Eigen::HouseholderQR<Eigen::MatrixXcd> qr(Z);
    Eigen::MatrixXcd U = qr.householderQ();
    MatX Ur = U.real(), Ui = U.imag();
    VecX x = geometry::random_vector(B.size(), rng);
    auto act = [&](int, const auto& y) { return B.conjugate(Ur, Ui, y); };
    MatX rho = ad::jacobian([&](const auto& y) { return B.conjugate(Ur, Ui, y); }, x);
    ortho.add(max_abs(rho.transpose() * rho - MatX::Identity(B.size(), B.size())));
    eq.add(stochastic::equivariance_residual(FlatBM{B.size()}, act, 0, rho, x));
  }
  // ρ by AD of the conjugation (sums of products of O(1) unitary entries,
  // (n²)² ≤ 256 terms per entry of ρᵀρ): rounding(256).
  c.evidence(
      "Ad_U orthogonal for the trace form", Method::other_formula, ortho, tol::rounding(256.0),
      "ρᵀρ = I with ρ the Jacobian (AD) of H ↦ UHU* in the orthonormal basis, U from a QR of a "
      "random complex matrix");
  c.consistency("e:S-equiv for Ad(U(n))", eq, tol::rounding(16.0),
                "30 random U, H, n = 2..4: constant fields and ρ = the action's own Jacobian, so "
                "the identity "
                "holds by construction");

  // (2) e:A_0 on symmetric functions: A tr(H^k) = A_0 p_k(λ(H)), k = 2, 3, 4.
  auto gen = Extremum::max("power-sum generator residual");
  auto wrong_half = Extremum::min("miss of the half-coupling generator", 1e300);
  auto wrong_sign = Extremum::min("miss of the sign-flipped generator", 1e300);
  int count = 0;
  for (int r = 0; r < 60; ++r) {
    const int n = 2 + r % 3;
    const int kp = 2 + (r / 3) % 3;
    stochastic::HermitianBasis B(n);
    VecX x = geometry::random_vector(B.size(), rng);
    VecX lam = B.eigenvalues(x);
    auto gap = Extremum::min("eigenvalue gap", 1e300);
    for (int i = 0; i + 1 < n; ++i) gap.add(lam(i + 1) - lam(i));
    if (gap < 0.05) continue;  // keep 1/(λ_i − λ_j) well conditioned
    auto trHk = [&](const auto& y) {
      using Sc = typename std::decay_t<decltype(y)>::Scalar;
      Mat<Sc> M = B.real_form(y);
      Mat<Sc> P = M;
      for (int j = 1; j < kp; ++j) P = Mat<Sc>(P * M);
      return Sc(0.5 * P.trace());  // the real form doubles every eigenvalue
    };
    auto pk = [&](const auto& l) {
      using Sc = typename std::decay_t<decltype(l)>::Scalar;
      Sc s(0.0);
      for (int i = 0; i < l.size(); ++i) {
        Sc v = l(i);
        for (int j = 1; j < kp; ++j) v = v * l(i);
        s += v;
      }
      return s;
    };
    const double lhs = stochastic::generator_apply(FlatBM{B.size()}, B.size(), trHk, x);
    const double rhs = stochastic::calogero_generator(pk, lam);
    const double scale = (1.0 + std::abs(rhs) + std::pow(max_abs(lam), kp)) / min_of({1.0, gap});
    gen.add(std::abs(lhs - rhs) / scale);
    wrong_half.add(std::abs(lhs - stochastic::calogero_generator(pk, lam, 0.5)) / scale);
    wrong_sign.add(std::abs(lhs - stochastic::calogero_generator(pk, lam, -1.0)) / scale);
    ++count;
  }
  // Eigenvalues from a Hermitian eigensolver carry ~1e-15·|H| error, which
  // 1/(λ_i − λ_j) amplifies by 1/gap (in the scale); AD itself is exact.
  // The eigen-decomposition (size n ≤ 4) has backward error n³ε·|H|; its
  // amplification 1/gap by the interaction is folded into the residual's
  // scale, so the bound is algebraic(4, κ = 1).
  const tol::Tol t_ps = tol::algebraic(4, 1.0);
  c.evidence("e:A_0 on power sums", Method::other_formula, gen, t_ps,
             std::to_string(count) +
                 " random H (n = 2..4, gaps ≥ 0.05), k = 2, 3, 4: A tr(H^k) by AD on Herm(n) "
                 "against A_0 p_k(λ) (calogero_generator on the eigenvalues); residual / "
                 "((1+|A_0p_k|+max|λ|^k)/"
                 "min(1,gap))");
  c.power("interaction ½ (β = 1 form) rejected", wrong_half, 1e3 * t_ps.value,
          "A_0 with Σ_{j≠i} ½/(λ_i − λ_j); threshold three decades above the tolerance");
  c.power("sign-flipped interaction rejected", wrong_sign, 1e3 * t_ps.value,
          "A_0 with −Σ_{j≠i} 1/(λ_i − λ_j)");

  // (3) simulation, n = 3: exact matrix Brownian motion H_t = H_0 + W_t
  // (W_t = Σ √t N_a T_a) vs the eigenvalue SDE by Euler–Maruyama.
  {
    const int n = 3;
    stochastic::HermitianBasis B(n);
    VecX lam0(3);
    lam0 << -1.0, 0.2, 1.3;
    VecX x0 = VecX::Zero(B.size());
    for (int i = 0; i < n; ++i) x0(i) = lam0(i);  // H_0 = diag(λ0)
    const double t = 0.5;
    const long paths = ctx.quick ? 20000 : 100000;
    const int n_fine = ctx.quick ? 100 : 200;
    const double m2 = lam0.squaredNorm() + n * n * t;
    const double k = kK;
    // Exact matrix Brownian motion H_t = H_0 + W_t on Herm(3) ≅ R⁹ (one
    // exact Euler–Maruyama step), its own stream (independent of the
    // eigenvalue paths below).
    stochastic::EnsembleOptions oe;
    oe.paths = paths;
    oe.steps = 1;
    oe.t_end = t;
    oe.seed = ctx.seed ^ 0xCA11;
    oe.threads = 0;
    oe.observe_dim = 2;
    oe.observe = [&B](double, const VecX& x, VecX& y) {
      const VecX lm = B.eigenvalues(x);
      y.resize(2);
      y << lm.squaredNorm(), lm.array().pow(4).sum();
    };
    const auto em = stochastic::make_scheme("euler-maruyama");
    const auto mp =
        stochastic::run_ensemble(stochastic::flat_brownian_system(B.size()), *em, x0, oe);
    // The eigenvalue SDE: drift-implicit Euler at h and 2h on one path, and
    // the sign-flipped alternative (explicit Euler–Maruyama).
    const stochastic::System cm = stochastic::calogero_system(n);
    const auto imp = stochastic::drift_implicit_euler(stochastic::calogero_implicit_solve());
    stochastic::EnsembleOptions o;
    o.paths = paths;
    o.steps = n_fine;
    o.t_end = t;
    o.seed = ctx.seed ^ 0xCA10;
    o.threads = 0;
    const auto cobs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      const double f2 = x[0].squaredNorm(), f4 = x[0].array().pow(4).sum();
      const double c2 = x[1].squaredNorm(), c4 = x[1].array().pow(4).sum();
      y.resize(8);
      y << f2, f4, c2, c2 - f2, c4 - f4, f4 * f4, x[2].squaredNorm(), f2 * f2;
    };
    // The alternative is a third member on the same path.
    const stochastic::System cmw = stochastic::calogero_system(n, -1.0);
    const auto rc = stochastic::run_coupled_ensemble(
        {{cm, *imp, lam0}, {cm, *imp, lam0, 2}, {cmw, *em, lam0}}, cobs, 8, o);
    // Stopped paths (a non-finite state in any member: the bound holds for
    // the conditioning on any event) enter the budget:
    // E f² ≤ survivors' mean of f² + 4 se (f = Σλ² and f = Σλ⁴; the
    // stopped paths' f is not observed, so this is a proxy).
    const long stopped = paths - static_cast<long>(rc.survivors[0]);
    const SurvivalBias drop2 =
        survival_bias(stopped, paths, rc.mean(0, 7) + k * rc.stderr_(0, 7), k);
    const SurvivalBias drop4 =
        survival_bias(stopped, paths, rc.mean(0, 5) + k * rc.stderr_(0, 5), k);
    std::string common =
        std::to_string(paths) + " paths, n = 3, λ0 = (−1, 0.2, 1.3), t = 0.5, seed " +
        std::to_string(ctx.seed ^ 0xCA10) +
        "; normalisation: ⟨A, B⟩ = −tr(AB) on u(n) (= tr on Herm(n)), so E Σλ² grows by n²t "
        "(for ⟨A,B⟩ = −c tr(AB): dλ = c^{-1/2}dB + c^{-1}Σdt/(λ_i−λ_j), growth n²t/c; the paper "
        "fixes no normalisation)";
    c.evidence_stat(
        "matrix BM E Σλ²", Method::monte_carlo, mp.mean(0, 0), m2, mp.stderr_(0, 0), k, 0.0,
        common + " (exact sampling of H_t: flat_brownian_system on R⁹, one exact step, seed " +
            std::to_string(ctx.seed ^ 0xCA11) + "; no bias)");
    const double bb2 = coupled_bias(rc.mean(0, 3), rc.stderr_(0, 3)) + drop2.bound;
    const double bb4 = coupled_bias(rc.mean(0, 4), rc.stderr_(0, 4)) + drop4.bound;
    c.evidence_stat(
        "eigenvalue SDE E Σλ²", Method::monte_carlo, rc.mean(0, 0), m2, rc.stderr_(0, 0), k, bb2,
        std::to_string(n_fine) +
            " drift-implicit Euler steps (ordering kept) of "
            "stochastic::calogero_system on run_coupled_ensemble, bias budget from the coarsen-2 "
            "member (" +
            fmt_num(rc.mean(0, 2), 6) + "); " + std::to_string(stopped) + " paths stopped; " +
            drop2.text() + " with E(Σλ²)² ≤ survivors' mean + 4 se");
    const double se4 =
        std::sqrt(rc.stderr_(0, 1) * rc.stderr_(0, 1) + mp.stderr_(0, 1) * mp.stderr_(0, 1));
    c.evidence_stat("eigenvalue SDE E Σλ⁴ vs matrix BM", Method::monte_carlo, rc.mean(0, 1),
                    mp.mean(0, 1), se4, k, bb4,
                    "two-sample comparison (independent noise), se combined; " + drop4.text() +
                        " with E(Σλ⁴)² ≤ survivors' mean + 4 se");
    power_alt(c, "sign-flipped repulsion E Σλ²", rc.mean(0, 6), m2, k * rc.stderr_(0, 0) + bb2,
              kPowerFactor,
              "dλ_i = dB_i − Σ dt/(λ_i − λ_j) (explicit Euler–Maruyama: attraction), same noise");
  }
  c.printed_as("e:A_0 on power sums");
  c.printed_as("eigenvalue SDE E Σλ²");
  return c.result(std::string(ctx.quick ? "quick" : "full") + " mode, seed " +
                  std::to_string(ctx.seed) +
                  "; k = 4 standard errors plus the measured bias budget");
}

}  // namespace

void register_reduction_claims(Registry& r) {
  r.add_check("prop:S-equiv", Kind::statistical, check_S_equiv, __FILE__);
  r.add_check("sec3:calogero-moser", Kind::statistical, check_calogero, __FILE__);
}

}  // namespace nhdiff::verify::sg
