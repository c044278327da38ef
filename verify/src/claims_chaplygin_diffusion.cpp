// Checks of the G-Chaplygin diffusion claims of Section 4 (`e:AM`,
// `thm:chap-diff`, `thm:main`).  They connect three independent pieces:
//  * the generator of constrained Brownian motion on Q (constrained_diffusion.hpp,
//    itself confirmed against a frame-bundle simulation in prop:Gamma-nh),
//  * the mechanics layer's reduction (μ0, the convention-free drift b, β, the
//    preserved-measure verdict and the density N),
//  * the Kolmogorov tools on T² (stationary density, current, entropy production).
// Systems: the robot with l = 0 and l ≠ 0, the vertical rolling disk, a
// random Chaplygin system on T², and the non-holonomic particle ż = ε sin(y) ẋ
// on T² × R (nh_particle.hpp with a = 0), which carries the measure-exists
// branch where it is not trivial: β ≠ 0, b ≠ 0, N non-constant.  Its density
// N, the normalisation Z = ∫N vol and the equilibrium of the sign-flipped
// generator (−b) are derived in verify/symbolic/nh_particle_torus.py; the
// claims read the committed JSON (embedded at configure time), not a formula.
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "condition_number.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/stochastic/kolmogorov.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"
#include "symbolic_anchors.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
constexpr double kTwoPi = 2 * std::numbers::pi;

/// f(x) = Σ a_r sin(k_r·x + φ_r) on an m-dimensional base with integer
/// k_r ∈ [−2, 2]^m (periodic on T^m; any smooth test function on R^m); the
/// last entry of k_0 is 1, so that f is never constant.
struct TorusTest {
  double a[3], ph[3];
  std::vector<int> k[3];
  static TorusTest sample(std::mt19937_64& rng, int m = 2) {
    std::uniform_int_distribution<int> K(-2, 2);
    TorusTest t{};
    for (int r = 0; r < 3; ++r) {
      const VecX ap = geometry::random_vector(2, rng);  // standard normal amplitude and phase
      t.a[r] = ap(0);
      t.ph[r] = ap(1);
      t.k[r].resize(static_cast<std::size_t>(m));
      for (int i = 0; i < m; ++i)
        t.k[r][static_cast<std::size_t>(i)] = r == 0 && i == m - 1 ? 1 : K(rng);
    }
    return t;
  }
  template <class S>
  S operator()(const Vec<S>& x) const {
    using std::sin;
    S s(0.0);
    for (int r = 0; r < 3; ++r) {
      S arg(ph[r]);
      for (int i = 0; i < x.size(); ++i) arg += double(k[r][static_cast<std::size_t>(i)]) * x(i);
      s += a[r] * sin(arg);
    }
    return s;
  }
};

/// A^M f = ½Δ^{μ0} f + ½ b·df at x from the model's μ0, Γ(μ0) and drift b
/// (drift_sign = −1: the sign-flipped alternative ½Δ^{μ0} − ½b).
template <class F>
double base_generator(const ChaplyginModel& m, const F& f, const VecX& x, double drift_sign = 1.0) {
  auto grad = [&](const auto& p) { return ad::gradient([&](const auto& r) { return f(r); }, p); };
  MatX H = ad::jacobian(grad, x);
  VecX df = grad(x);
  MatX mi = m.reduced_metric_base(x).inverse();
  Tensor3<double> G = m.christoffel_base(x);
  const int mb = m.dim_base();
  double lap = 0;
  for (int i = 0; i < mb; ++i)
    for (int j = 0; j < mb; ++j) {
      double h = H(i, j);
      for (int k = 0; k < mb; ++k) h -= G(k, i, j) * df(k);
      lap += mi(i, j) * h;
    }
  return 0.5 * lap + 0.5 * drift_sign * m.drift(x).dot(df);
}

/// The base diffusion of a model as a torus diffusion for the Kolmogorov tools;
/// drift_sign = −1 gives the generator ½Δ^{μ0} − ½b (the sign-flipped
/// alternative).
stochastic::TorusDiffusion torus_diffusion(const ChaplyginModel& m, double drift_sign = 1.0) {
  stochastic::TorusDiffusion d;
  d.metric = [&m](const VecX& x) { return m.reduced_metric_base(x); };
  d.drift = [&m, drift_sign](const VecX& x) { return VecX(drift_sign * m.drift(x)); };
  d.ito_drift = [&m, drift_sign](const VecX& x) {
    MatX mi = m.reduced_metric_base(x).inverse();
    Tensor3<double> G = m.christoffel_base(x);
    VecX c = 0.5 * drift_sign * m.drift(x);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) c(i) -= 0.5 * mi(j, k) * G(i, j, k);
    return c;
  };
  d.dlog_volume = [&m](const VecX& x) {  // ∂_i log sqrt det μ0 = Γ^j_ji
    Tensor3<double> G = m.christoffel_base(x);
    VecX out = VecX::Zero(2);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) out(i) += G(j, j, i);
    return out;
  };
  return d;
}

/// The committed SymPy results for the particle ż = ε sin(y) ẋ on T²
/// (verify/symbolic/out/nh_particle_torus.json, first parameter set).
struct ParticleAnchor {
  double eps = 0, Z = 0, Z_flip = 0;
  std::vector<VecX> points;
  std::vector<VecX> b;
  std::vector<double> log_density, phi, phi_flip, current_minus_b;
  double flip_ratio_lo = 0, flip_ratio_hi = 0;
};

const ParticleAnchor& particle_anchor() {
  static const ParticleAnchor a = [] {
    const auto j = nlohmann::json::parse(symbolic_anchor_json("nh_particle_torus"));
    const auto& ps = j.at("numbers").at("param_sets").at(0);
    ParticleAnchor r;
    r.eps = ps.at("params").at("eps").get<double>();
    r.Z = ps.at("Z").get<double>();
    r.Z_flip = ps.at("Z_flip").get<double>();
    for (const auto& pt : ps.at("points")) {
      VecX x(2);
      x << pt.at(0).get<double>(), pt.at(1).get<double>();
      r.points.push_back(x);
    }
    for (const auto& v : ps.at("b")) {
      VecX x(2);
      x << v.at(0).get<double>(), v.at(1).get<double>();
      r.b.push_back(x);
    }
    r.log_density = ps.at("log_density").get<std::vector<double>>();
    r.phi = ps.at("phi").get<std::vector<double>>();
    r.phi_flip = ps.at("phi_flip").get<std::vector<double>>();
    r.current_minus_b = ps.at("current_of_phi_under_minus_b").get<std::vector<double>>();
    r.flip_ratio_lo = ps.at("flip_ratio_minus_one_range").at(0).get<double>();
    r.flip_ratio_hi = ps.at("flip_ratio_minus_one_range").at(1).get<double>();
    const std::size_t n = r.points.size();
    if (n == 0 || r.b.size() != n || r.log_density.size() != n || r.phi.size() != n ||
        r.phi_flip.size() != n || r.current_minus_b.size() != n)
      throw std::runtime_error("nh_particle_torus anchor: point lists of different lengths");
    return r;
  }();
  return a;
}

struct Named {
  std::string name;
  std::unique_ptr<ChaplyginModel> model;
};

std::vector<Named> models(std::uint64_t seed) {
  std::vector<Named> out;
  RobotParams r0;
  r0.l = 0.0;
  out.push_back({"robot l=0", make_robot_model(r0)});
  RobotParams r1;
  out.push_back({"robot l=" + std::to_string(r1.l), make_robot_model(r1)});
  out.push_back({"rolling_disk", make_rolling_disk_model(RollingDiskParams{})});
  out.push_back({"random_chaplygin", make_random_chaplygin_model(seed)});
  return out;
}

// ---- e:AM --------------------------------------------------------------
/// The Q-side generator of constrained Brownian motion (the model's
/// coefficients, constrained_diffusion.hpp) on f∘π at two random points of
/// the fibre over each random base point, against the base generator
/// ½Δ^{μ0} + ½b from the mechanics layer's μ0, Γ(μ0) and drift.  `point`
/// draws a base point; the fibre coordinates are standard normal, or drawn
/// by `fibre` when it is given (verify --system).
template <class BasePoint, class FibrePoint>
void am_residual(const ChaplyginModel& model, std::mt19937_64& rng, int npts,
                 const BasePoint& point, const FibrePoint& fibre, Extremum& res,
                 Extremum& fibre_spread, Extremum& flipped, Extremum& sep, Extremum& kappa) {
  const int n = model.dim_q(), mb = model.dim_base();
  for (int t = 0; t < npts; ++t) {
    TorusTest f = TorusTest::sample(rng, mb);
    const VecX x = point();
    const double AM = base_generator(model, f, x);
    const double AM_flip = base_generator(model, f, x, -1.0);
    // f∘π has ∂²(f∘π) = [∂²f 0; 0 0] and d(f∘π) = (df, 0).
    auto grad = [&](const auto& p) { return ad::gradient([&](const auto& r) { return f(r); }, p); };
    const MatX H = ad::jacobian(grad, x);
    const VecX df = grad(x);
    double first = 0;
    for (int fib = 0; fib < 2; ++fib) {  // two points of the fibre over x
      VecX q(n);
      q.head(mb) = x;
      q.tail(n - mb) = fibre(n);
      const GeneratorCoefficients gc = model.constrained_generator(q);
      const double AQ =
          0.5 * gc.a.topLeftCorner(mb, mb).cwiseProduct(H).sum() + gc.c.head(mb).dot(df);
      res.add(std::abs(AQ - AM) / (1 + std::abs(AM)));
      flipped.add(std::abs(AQ - AM_flip) / (1 + std::abs(AM)));
      sep.add(std::abs(AM - AM_flip) / (1 + std::abs(AM)));
      const MatX mu = model.metric(q), a = model.connection(q);
      // Q side: the Gram matrix αμ^{-1}αᵀ is formed with μ^{-1}, so their
      // conditions multiply; the base side's μ0 solve adds its own.
      kappa.add(condition_number(mu) * condition_number(MatX(a * mu.inverse() * a.transpose())) +
                condition_number(model.reduced_metric_base(x)));
      if (fib == 0)
        first = AQ;
      else
        fibre_spread.add(std::abs(AQ - first) / (1 + std::abs(AM)));
    }
  }
}

Result check_am(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int npts = ctx.quick ? 25 : 100;
  auto res = Extremum::max("Q-side vs base generator residual");
  auto spread = Extremum::max("fibre dependence of the Q-side generator");
  auto flipped = Extremum::max("Q-side vs base generator with -b");
  auto sep = Extremum::max("|b . df| (what the flip changes)");
  auto kappa = Extremum::max("cond(mu) cond(alpha mu^-1 alpha^T) + cond(mu0)");
  std::ostringstream os;
  if (ctx.system) {
    const SystemUnderTest& st = *ctx.system;
    am_residual(
        *st.model, rng, npts, [&] { return st.random_base_point(rng); },
        [&](int) { return st.random_fibre_point(rng); }, res, spread, flipped, sep, kappa);
    os << npts << " random (x, two fibre points, f) on 1 system (" << st.name << "), ";
  } else {
    std::uniform_real_distribution<double> ang(0, kTwoPi);
    auto torus_point = [&] {
      VecX x(2);
      x << ang(rng), ang(rng);
      return x;
    };
    auto normal_fibre = [&](int n) {  // fibre coordinates: standard normal
      const VecX w = geometry::random_vector(n, rng);
      return VecX(w.tail(n - 2));
    };
    RobotParams r0;
    r0.l = 0.0;
    RobotParams r1;
    const std::uint64_t rs = ctx.seed % 1000003;
    for (const auto& m :
         {make_robot_model(r0), make_robot_model(r1), make_rolling_disk_model(RollingDiskParams{}),
          make_random_chaplygin_model(rs)})
      am_residual(*m, rng, npts, torus_point, normal_fibre, res, spread, flipped, sep, kappa);
    os << npts << " random (x, two fibre points, f) per system (robot l=0, robot l=" << r1.l
       << ", rolling disk, random Chaplygin seed " << rs << "), ";
  }
  // Both sides are AD (exact up to rounding) of O(1) data through solves:
  // Π's (μ and the k×k Gram, nested: conditions multiply) on Q, μ0's
  // inverse on the base (adds); n ≤ 5, κ measured, worst over the points.
  const tol::Tol tol_id = tol::algebraic(5, kappa);
  Checks c;
  c.evidence("A^Q(f∘π) = ½Δ^{μ0}f + ½b·df", Method::other_formula, res, tol_id,
             "left: the generator of constrained BM on Q (ChaplyginModel::constrained_generator, "
             "the frame-free form); right: the "
             "mechanics layer's μ0, Γ(μ0) and convention-free drift b; relative to 1+|A^M f|");
  c.evidence("A^Q(f∘π) is basic: two points of the fibre", Method::other_formula, spread, tol_id,
             "the Q-side at a second, random point over x; relative to 1+|A^M f|");
  c.power_unless_degenerate("sign-flipped drift ½Δ^{μ0} − ½b rejected", flipped, tol_id.value, sep,
                            ctx.system != nullptr,
                            "b ≠ 0 on the robot with l ≠ 0 and the random Chaplygin system");
  os << ctx.seed_line();
  c.printed_as("A^Q(f∘π) = ½Δ^{μ0}f + ½b·df");
  return c.result(os.str());
}

// Zero level of the Kolmogorov tools' outputs (densities, currents, entropy
// production, symmetry defects): 10 × the change of the Galerkin solution
// from K = 16 to K = 20 (the method converges exponentially, so the change
// estimates the error of the coarser one: tol::quadrature of that
// estimate), plus the rounding of evaluating a (2K+1)² = 1089-mode series
// whose derivatives carry factors up to K (≈ 1.7e4 operations on O(1)
// numbers).  "Non-zero" means above kNonzeroMargin times that level.
constexpr int kGalerkinK = 16;
constexpr double kNonzeroMargin = 100;  // two decades above the zero level
tol::Tol zero_level(double galerkin_change) {
  const tol::Tol q = tol::quadrature(galerkin_change);
  const tol::Tol r =
      tol::rounding(double((2 * kGalerkinK + 1) * (2 * kGalerkinK + 1)) * kGalerkinK, 1.0);
  return tol::fixed(q.value + r.value, q.why + " + " + r.why);
}

// ---- thm:chap-diff and thm:main -----------------------------------------
struct BaseFacts {
  std::string name;
  bool preserved = false;
  double sym_defect = 0;   // φ-symmetry defect of A^M on test functions
  double density_err = 0;  // max |φ/(N/∫N vol) − 1| (preserved-measure systems)
  double ep = 0;           // entropy production rate
  double current = 0;      // max |J|/max φ
  double trunc = 0;        // Galerkin change K → K+4
};

BaseFacts base_facts(const std::string& name, const ChaplyginModel& m, std::mt19937_64& rng) {
  BaseFacts bf;
  bf.name = name;
  bf.preserved = measure_on_torus(m, {}).preserved_measure;
  auto d = torus_diffusion(m);
  stochastic::TorusStationary st(d, kGalerkinK), stf(d, kGalerkinK + 4);
  std::uniform_real_distribution<double> ang(0, kTwoPi);
  const int quad = 40;
  // Symmetry defect with respect to the stationary density φ.
  // h shares f's modes (new amplitudes and phases), so that ⟨Af, h⟩ is not
  // zero merely by orthogonality of Fourier modes.
  TorusTest f = TorusTest::sample(rng), h = TorusTest::sample(rng);
  for (int r = 0; r < 3; ++r) {
    h.k[r][0] = f.k[r][0];
    h.k[r][1] = f.k[r][1];
  }
  bf.sym_defect = st.symmetry_defect([&](const VecX& y) { return f(y); },
                                     [&](const VecX& y) { return base_generator(m, f, y); },
                                     [&](const VecX& y) { return h(y); },
                                     [&](const VecX& y) { return base_generator(m, h, y); }, quad);
  VecX x(2);
  bf.ep = st.entropy_production(quad);
  bf.current = st.max_current(20);
  auto trunc = Extremum::max("Galerkin change of the density (" + bf.name + ")");
  for (int k = 0; k < 20; ++k) {
    x << ang(rng), ang(rng);
    trunc.add(std::abs(st.density(x) - stf.density(x)) / stf.density(x));
  }
  bf.trunc = trunc;
  if (bf.preserved) {
    VecX x0 = VecX::Zero(2);
    auto N = [&](const VecX& y) { return std::exp(m.potential(y, x0)); };
    const double Z = stochastic::torus_integral(
        [&](const VecX& y) { return N(y) * std::sqrt(m.reduced_metric_base(y).determinant()); },
        quad);
    auto density_err = Extremum::max("|phi/(N/Z) - 1| (" + bf.name + ")");
    for (int k = 0; k < 20; ++k) {
      x << ang(rng), ang(rng);
      density_err.add(std::abs(st.density(x) * Z / N(x) - 1));
    }
    bf.density_err = density_err;
  }
  return bf;
}

// ---- the particle on T²: the measure-exists branch with b ≠ 0 ------------
// Against the SymPy anchor (the derivation does not use the library): the
// library's drift and log N at the anchor's points, the Kolmogorov solver's
// equilibrium φ (Fourier–Galerkin, K = 16 and K = 20) against φ = N/Z, and
// the sign-flipped generator ½Δ^{μ0} − ½b, whose equilibrium the anchor gives
// as N^{-1}/Z_flip (−b = grad log N^{-1} is again a gradient).
struct ParticleFacts {
  double eps = 0;
  bool preserved = false;
  double b_max = 0;      // max |b| at the points (b ≠ 0)
  double drift_err = 0;  // max |b_lib − b_anchor|
  double logN_err = 0;   // max |log N_lib − log N_anchor|
  double Z_err = 0;      // |Z_lib/Z_anchor − 1|, Z_lib by the 40² trapezoid rule
  double phi_err = 0;    // max |φ_K=20/φ_anchor − 1|
  double conv = 0;       // max |φ_16 − φ_20|/φ_20 at the points (grid convergence)
  double flip_err = 0;   // max |φ^−_20/φ^−_anchor − 1|
  double flip_conv = 0;  // max |φ^−_16 − φ^−_20|/φ^−_20
  double flip_gap = 0;  // max |φ^−_20/φ_anchor − 1| (power: the flipped equilibrium is not N/Z)
  double flip_gap_anchor = 0;  // the same gap from the anchor's numbers
  double flip_ep = 0,
         flip_current = 0;         // of the flipped solver's equilibrium (zero: gradient drift)
  double claimed_current = 0;      // max |J|_μ0/max φ of φ = N/Z under −b (anchor)
  double claimed_ep = 0;           // ½∫|−b − grad log φ|² φ vol with φ = N/Z under −b
  double zero = 0, flip_zero = 0;  // zero levels (zero_level of the grid convergence)
  double sym_defect = 0, ep = 0, current = 0;  // of the +b generator w.r.t. the solver's φ (K = 20)
};

ParticleFacts compute_particle_facts() {
  const ParticleAnchor& an = particle_anchor();
  ParticleFacts pf;
  pf.eps = an.eps;
  auto m = make_nh_particle_model(0.0, an.eps);
  pf.preserved = measure_verdict(*m, BaseTopology::torus(2), {}).preserved_measure;
  const VecX x0 = VecX::Zero(2);
  auto bmax = Extremum::max("|b| (particle)"), derr = Extremum::max("|b - b_anchor|"),
       lerr = Extremum::max("|log N - log N_anchor|");
  for (std::size_t i = 0; i < an.points.size(); ++i) {
    const VecX b = m->drift(an.points[i]);
    bmax.add(b.norm());
    derr.add((b - an.b[i]).norm());
    lerr.add(std::abs(m->potential(an.points[i], x0) - an.log_density[i]));
  }
  pf.b_max = bmax;
  pf.drift_err = derr;
  pf.logN_err = lerr;
  const int quad = 40;
  const double Zlib = stochastic::torus_integral(
      [&](const VecX& y) {
        return std::exp(m->potential(y, x0)) * std::sqrt(m->reduced_metric_base(y).determinant());
      },
      quad);
  pf.Z_err = std::abs(Zlib / an.Z - 1);
  auto dp = torus_diffusion(*m), dm = torus_diffusion(*m, -1.0);
  stochastic::TorusStationary p16(dp, kGalerkinK), p20(dp, kGalerkinK + 4), m16(dm, kGalerkinK),
      m20(dm, kGalerkinK + 4);
  auto perr = Extremum::max("|phi/phi_anchor - 1|"),
       conv = Extremum::max("|phi_16 - phi_20|/phi_20"),
       ferr = Extremum::max("|phi-/phi-_anchor - 1|"),
       fconv = Extremum::max("|phi-_16 - phi-_20|/phi-_20"),
       gap = Extremum::max("|phi-/phi_anchor - 1|"),
       gapa = Extremum::max("|phi-_anchor/phi_anchor - 1|"),
       ccur = Extremum::max("|J| of N/Z under -b");
  auto phimax = Extremum::max("phi_anchor");
  for (std::size_t i = 0; i < an.points.size(); ++i) {
    const VecX& x = an.points[i];
    const double a20 = p20.density(x), a16 = p16.density(x), f20 = m20.density(x),
                 f16 = m16.density(x);
    perr.add(std::abs(a20 / an.phi[i] - 1));
    conv.add(std::abs(a16 - a20) / a20);
    ferr.add(std::abs(f20 / an.phi_flip[i] - 1));
    fconv.add(std::abs(f16 - f20) / f20);
    gap.add(std::abs(f20 / an.phi[i] - 1));
    gapa.add(std::abs(an.phi_flip[i] / an.phi[i] - 1));
    ccur.add(an.current_minus_b[i]);
    phimax.add(an.phi[i]);
  }
  pf.phi_err = perr;
  pf.conv = conv;
  pf.flip_err = ferr;
  pf.flip_conv = fconv;
  pf.flip_gap = gap;
  pf.flip_gap_anchor = gapa;
  pf.flip_ep = m20.entropy_production(quad);
  pf.flip_current = m20.max_current(20);
  pf.claimed_current = double(ccur) / double(phimax);
  // With φ = N/Z, grad log φ = μ0^{-1} d log N = μ0^{-1}β = b (F = ∫β, lem:b), so
  // under −b the integrand is |−2b|²_μ0 φ: e_p = 2 ∫ |b|²_μ0 N/Z vol.
  pf.claimed_ep = 0.5 * stochastic::torus_integral(
                            [&](const VecX& y) {
                              const MatX mu0 = m->reduced_metric_base(y);
                              const VecX v = -m->drift(y) - mu0.ldlt().solve(m->beta(y));
                              return v.dot(mu0 * v) * std::exp(m->potential(y, x0)) / an.Z *
                                     std::sqrt(mu0.determinant());
                            },
                            quad);
  pf.zero = zero_level(pf.conv).value;
  pf.flip_zero = zero_level(pf.flip_conv).value;
  // Reversibility of the +b generator w.r.t. the solver's equilibrium (the
  // same quantities as BaseFacts, with test functions from a fixed seed: the
  // facts are computed once for both claims).
  std::mt19937_64 rng(8);
  TorusTest f = TorusTest::sample(rng), h = TorusTest::sample(rng);
  for (int r = 0; r < 3; ++r) {
    h.k[r][0] = f.k[r][0];
    h.k[r][1] = f.k[r][1];
  }
  pf.sym_defect = p20.symmetry_defect(
      [&](const VecX& y) { return f(y); }, [&](const VecX& y) { return base_generator(*m, f, y); },
      [&](const VecX& y) { return h(y); }, [&](const VecX& y) { return base_generator(*m, h, y); },
      quad);
  pf.ep = p20.entropy_production(quad);
  pf.current = p20.max_current(20);
  return pf;
}

/// Deterministic (no seed enters): computed once, shared by thm:chap-diff and
/// thm:main (thread-safe static initialisation).
const ParticleFacts& particle_facts() {
  static const ParticleFacts pf = compute_particle_facts();
  return pf;
}

std::string describe(const ParticleFacts& p) {
  std::ostringstream os;
  os << "; particle ż = ε sin(y) ẋ on T² × R (ε = " << p.eps
     << ", SymPy anchor verify/symbolic/nh_particle_torus.py, out/nh_particle_torus.json): measure "
        "verdict on the "
        "torus topology "
     << (p.preserved ? "preserved" : "NONE") << ", max|b| " << p.b_max
     << " (b ≠ 0); library vs anchor: |Δb| " << p.drift_err << ", |Δlog N| " << p.logN_err
     << ", |Z/Z_anchor − 1| " << p.Z_err
     << "; Kolmogorov solver (K = 20) vs φ = N/Z of the anchor: max rel " << p.phi_err
     << " (grid convergence K=16→20 " << p.conv << ", zero level " << p.zero
     << "), symmetry defect " << p.sym_defect << ", e_p " << p.ep << ", max|J| " << p.current
     << "; sign-flipped power alternative ½Δ^{μ0} − ½b: the solver's "
        "equilibrium matches the anchor's N^{-1}/Z_flip to "
     << p.flip_err << " (zero level " << p.flip_zero << ") and differs from N/Z by up to "
     << p.flip_gap << " (anchor: " << p.flip_gap_anchor
     << " at these points); N vol under −b has current max|J|/max φ " << p.claimed_current
     << " and e_p " << p.claimed_ep << ", whereas the flipped generator's own equilibrium has "
     << "e_p " << p.flip_ep << ", max|J| " << p.flip_current
     << " (−b = grad log N^{-1} is a gradient too: the flip "
        "is caught by the density, not by J or e_p)";
  return os.str();
}

// The particle's anchor comparisons (the SymPy derivation does not use the
// library): b by AD of O(1) trigonometric data against exact values —
// rounding of ~10² operations; log N by the library's Gauss–Legendre line
// integral of the analytic β from 0 (geometric convergence: what remains is
// the rounding of ~10³ operations); Z by the 40² periodic trapezoid rule of
// an analytic integrand (spectrally accurate: rounding of 1600 terms).
void particle_anchor_checks(Checks& c, const ParticleFacts& p) {
  c.guard("particle: measure verdict on T² is 'preserved'", p.preserved,
          "measure_verdict, torus topology");
  c.guard("particle: b ≠ 0 (the non-trivial branch)", p.b_max > 0.1,
          "max|b| at the anchor's points must exceed 0.1");
  c.evidence("particle: drift b = SymPy anchor", Method::symbolic, p.drift_err,
             tol::rounding(100, 1.0), "max over the anchor's points of |b_lib − b_anchor|");
  c.evidence("particle: log N = SymPy anchor", Method::symbolic, p.logN_err,
             tol::rounding(1000, 1.0), "max over the anchor's points");
  c.evidence("particle: Z = ∫N vol = SymPy anchor", Method::symbolic, p.Z_err,
             tol::rounding(1600, 1.0), "|Z_lib/Z_anchor − 1|, Z_lib by the 40² trapezoid rule");
  c.evidence("particle: solver's equilibrium = anchor's N/Z", Method::spectral, p.phi_err,
             zero_level(p.conv), "max rel over the anchor's points, Galerkin K = 20");
}

std::string describe(const std::vector<BaseFacts>& v) {
  std::ostringstream os;
  for (const auto& b : v)
    os << "; " << b.name << ": measure " << (b.preserved ? "yes" : "no") << ", symmetry defect "
       << b.sym_defect << ", e_p " << b.ep << ", max|J| " << b.current << ", |φ − N/Z| "
       << b.density_err << " (Galerkin change " << b.trunc << ")";
  return os.str();
}

/// Issue 22 item 6: how much of a theorem's evidence comes from systems with
/// b ≠ 0 (the particle, whose drift is not zero) and how much from b = 0
/// (robot at l = 0, rolling disk), where the generator is a Laplacian and
/// symmetry is the easy case.  Reported as an info sub-check.
void report_evidence_by_drift(Checks& c) {
  int nonzero = 0, zero = 0;
  for (const auto& sc : c.subchecks())
    if (sc.basis == Basis::evidence) (sc.name.rfind("particle:", 0) == 0 ? nonzero : zero) += 1;
  c.info("evidence by drift", std::to_string(nonzero) +
                                  " evidence sub-checks on a system with b != 0 "
                                  "(particle), " +
                                  std::to_string(zero) +
                                  " on systems with b = 0 (robot l = 0, rolling disk); "
                                  "the printed sub-checks read the b != 0 ones");
}

/// verify --system for thm:chap-diff and thm:main: the system's base must be
/// the torus the Kolmogorov tools solve on.
const SystemUnderTest& torus_system(const Context& ctx) {
  const SystemUnderTest& st = *ctx.system;
  if (st.model->dim_base() != 2 || !st.base_is_standard_torus())
    throw NotApplicable(
        "the check solves for the stationary density on the compact base T^2 = (R/2piZ)^2 "
        "(Galerkin in Fourier modes); the base of " +
        st.name + " is not declared as that torus");
  return st;
}

/// Where the statement predicts a non-zero value (no preserved measure),
/// the evidence is that value beyond kNonzeroBands zero-level bands: the
/// rule by which a printed form is rejected (checks.hpp, 3 bands).  The
/// claims' own populations keep kNonzeroMargin for their power tests, whose
/// systems are chosen; a user's system is not.
constexpr double kNonzeroBands = 3;
/// kNonzeroBands × zero level / |value|: ≤ 1 iff the value is beyond the
/// bands (a NaN or zero value fails).
double nonzero_ratio(double value, const tol::Tol& z) {
  return kNonzeroBands * z.value / std::abs(value);
}
const char* const kNonzeroRule =
    "3 x zero level / |value|, <= 1 when the value is beyond 3 bands of the solver's zero level";

/// thm:chap-diff (main = false) and thm:main (main = true) on the system
/// under test: its measure verdict (mechanics layer) against what the
/// Kolmogorov tools find for A^M on T^2.  thm:chap-diff: preserved measure
/// <=> A^M symmetric w.r.t. its equilibrium, which is then N vol/int N;
/// thm:main adds <=> J = 0 <=> e_p = 0.
Result torus_theorem_on_system(const Context& ctx, bool main) {
  const SystemUnderTest& st = torus_system(ctx);
  std::mt19937_64 rng = ctx.rng();
  const BaseFacts b = base_facts(st.name, *st.model, rng);
  const tol::Tol z = zero_level(b.trunc);
  Checks c;
  std::string printed;
  if (b.preserved) {
    const std::string sym = b.name + ": A^M symmetric w.r.t. its equilibrium (reversible)";
    printed = main ? b.name + ": entropy production = 0" : sym;
    if (main) {
      c.evidence(b.name + ": current J = 0", Method::spectral, b.current, z,
                 "max|J|/max phi on a 20^2 grid");
      c.evidence(printed, Method::spectral, std::abs(b.ep), z, "40^2 quadrature");
    }
    c.evidence(sym, Method::spectral, b.sym_defect, z,
               "<A f, h>_phi - <f, A h>_phi with phi the Galerkin equilibrium, 40^2 quadrature");
    c.evidence(b.name + ": equilibrium = N vol/int N", Method::spectral, b.density_err, z,
               "max |phi Z/N - 1| at 20 random points, N from the mechanics layer's potential");
  } else if (main) {
    printed = b.name + " (no preserved measure): entropy production > 0";
    c.evidence(printed, Method::spectral, nonzero_ratio(b.ep, z), 1.0, kNonzeroRule);
    c.evidence(b.name + " (no preserved measure): current J != 0", Method::spectral,
               nonzero_ratio(b.current, z), 1.0, kNonzeroRule);
  } else {
    printed = b.name + " (no preserved measure): A^M not symmetric w.r.t. its equilibrium";
    c.evidence(printed, Method::spectral, nonzero_ratio(b.sym_defect, z), 1.0, kNonzeroRule);
  }
  std::ostringstream os;
  os << "1 system (" << st.name << ") on T^2, Galerkin K=" << kGalerkinK << " (vs "
     << kGalerkinK + 4 << "), 40^2 quadrature, " << ctx.seed_line() << ": preserved measure <=> "
     << (main ? "reversible (J = 0, symmetric) <=> e_p = 0"
              : "A^M symmetric w.r.t. its equilibrium")
     << describe({b});
  c.printed_as(printed);
  return c.result(os.str());
}

Result check_chap_diff(const Context& ctx) {
  if (ctx.system) return torus_theorem_on_system(ctx, false);
  std::mt19937_64 rng = ctx.rng();
  std::vector<BaseFacts> facts;
  for (const auto& nm : models(ctx.seed % 1000003))
    facts.push_back(base_facts(nm.name, *nm.model, rng));
  Checks c;
  bool seen_yes = false, seen_no = false;
  for (const auto& b : facts) {
    const tol::Tol z = zero_level(b.trunc);
    if (b.preserved) {
      seen_yes = true;
      c.evidence(b.name + ": A^M symmetric w.r.t. its equilibrium", Method::spectral, b.sym_defect,
                 z, "⟨A f, h⟩_φ − ⟨f, A h⟩_φ with φ the Galerkin equilibrium, 40² quadrature");
      c.evidence(b.name + ": equilibrium = N vol/∫N", Method::spectral, b.density_err, z,
                 "max |φ Z/N − 1| at 20 random points, N from the mechanics layer's potential");
    } else {
      seen_no = true;
      c.power(b.name + " (no preserved measure): symmetry rejected", b.sym_defect,
              kNonzeroMargin * z.value,
              "required > " + std::to_string(int(kNonzeroMargin)) + " × zero level " + z.text());
    }
  }
  c.guard("both branches present (a system with and one without a preserved measure)",
          seen_yes && seen_no);
  // The particle on T² (b ≠ 0) against its SymPy anchor: φ = N/Z within the
  // solver's zero level, and the sign-flipped alternative rejected (its
  // equilibrium, itself matched to the anchor's N^{-1}/Z_flip, differs from
  // N/Z by more than 100× the zero level).
  const ParticleFacts& pf = particle_facts();
  particle_anchor_checks(c, pf);
  c.evidence("particle: A^M symmetric w.r.t. its equilibrium", Method::spectral, pf.sym_defect,
             zero_level(pf.conv), "Galerkin K = 20 equilibrium, 40² quadrature");
  c.evidence("particle: flipped generator's equilibrium = anchor's N^{-1}/Z_flip", Method::spectral,
             pf.flip_err, zero_level(pf.flip_conv),
             "the solver is accurate on the power alternative too");
  c.power("particle: sign-flipped generator ½Δ^{μ0} − ½b rejected (equilibrium ≠ N/Z)", pf.flip_gap,
          kNonzeroMargin * pf.zero, "max |φ^−/φ_anchor − 1| at the anchor's points");
  std::ostringstream os;
  os << "Chaplygin diffusions on T², Galerkin K=" << kGalerkinK << " (vs " << kGalerkinK + 4
     << "), 40² quadrature, " << ctx.seed_line()
     << ": preserved measure ⇔ A^M symmetric w.r.t. its equilibrium, and then the equilibrium is N "
        "vol/∫N"
     << describe(facts) << describe(pf);
  report_evidence_by_drift(c);
  c.printed_as("particle: A^M symmetric w.r.t. its equilibrium");
  return c.result(os.str());
}

Result check_main(const Context& ctx) {
  if (ctx.system) return torus_theorem_on_system(ctx, true);
  std::mt19937_64 rng = ctx.rng();
  std::vector<BaseFacts> facts;
  for (const auto& nm : models(ctx.seed % 1000003))
    facts.push_back(base_facts(nm.name, *nm.model, rng));
  Checks c;
  for (const auto& b : facts) {
    const tol::Tol z = zero_level(b.trunc);
    // The three statements must agree, with a wide gap when they are false.
    if (b.preserved) {
      c.evidence(b.name + ": current J = 0", Method::spectral, b.current, z,
                 "max|J|/max φ on a 20² grid");
      c.evidence(b.name + ": entropy production = 0", Method::spectral, std::abs(b.ep), z,
                 "40² quadrature");
      c.evidence(b.name + ": A^M symmetric (reversible)", Method::spectral, b.sym_defect, z,
                 "⟨A f, h⟩_φ − ⟨f, A h⟩_φ");
      c.evidence(b.name + ": equilibrium = N vol/∫N", Method::spectral, b.density_err, z,
                 "max |φ Z/N − 1| at 20 random points");
    } else {
      const std::string req =
          "required > " + std::to_string(int(kNonzeroMargin)) + " × zero level " + z.text();
      c.power(b.name + " (no preserved measure): e_p = 0 rejected", b.ep, kNonzeroMargin * z.value,
              req);
      c.power(b.name + " (no preserved measure): J = 0 rejected", b.current,
              kNonzeroMargin * z.value, req);
    }
  }
  // The particle on T² (b ≠ 0): J = 0, e_p = 0 and the symmetry of A w.r.t.
  // the solver's equilibrium, which is the anchor's N/Z; power: under −b the
  // claimed N vol carries a current and entropy production far above the
  // zero level (the anchor's closed-form current and 2∫|b|²φ vol).
  const ParticleFacts& pf = particle_facts();
  particle_anchor_checks(c, pf);
  const tol::Tol zp = zero_level(pf.conv);
  c.evidence("particle: current J = 0", Method::spectral, pf.current, zp, "Galerkin K = 20");
  c.evidence("particle: entropy production = 0", Method::spectral, std::abs(pf.ep), zp,
             "40² quadrature");
  c.evidence("particle: A^M symmetric (reversible)", Method::spectral, pf.sym_defect, zp,
             "40² quadrature");
  c.power("particle: N vol under −b has a current (flip rejected)", pf.claimed_current,
          kNonzeroMargin * pf.zero, "the anchor's closed-form current, max|J|/max φ");
  c.power("particle: N vol under −b produces entropy (flip rejected)", pf.claimed_ep,
          kNonzeroMargin * pf.zero, "2∫|b|²_{μ0} N/Z vol by 40² quadrature");
  std::ostringstream os;
  os << "compact base T², Galerkin K=" << kGalerkinK << " (vs " << kGalerkinK + 4 << "), "
     << ctx.seed_line()
     << ": preserved measure ⇔ reversible (J = 0, symmetric) ⇔ e_p = 0, equilibrium N vol/∫N"
     << describe(facts) << describe(pf);
  report_evidence_by_drift(c);
  c.printed_as("particle: A^M symmetric (reversible)");
  c.printed_as("particle: current J = 0");
  return c.result(os.str());
}

}  // namespace

void register_chaplygin_diffusion_claims(Registry& r) {
  r.add_check("e:AM", Kind::identity, check_am, __FILE__);
  r.add_check("thm:chap-diff", Kind::identity, check_chap_diff, __FILE__);
  r.add_check("thm:main", Kind::identity, check_main, __FILE__);
  // Statements about every Chaplygin system; verify --system runs them on
  // the system (thm:chap-diff and thm:main need the base T^2).
  for (const char* id : {"e:AM", "thm:chap-diff", "thm:main"}) r.mark_general(id);
}

}  // namespace nhdiff::verify
