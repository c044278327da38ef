// Checks of the G-Chaplygin diffusion claims of Section 4 (`e:AM`,
// `thm:chap-diff`, `thm:main`).  They connect three independent pieces:
//  * the generator of constrained Brownian motion on Q (constrained_diffusion.hpp,
//    itself confirmed against a frame-bundle simulation in prop:Gamma-nh),
//  * the mechanics layer's reduction (μ0, the convention-free drift b, β, the
//    preserved-measure verdict and the density N),
//  * the Kolmogorov tools on T² (stationary density, current, entropy production).
// Systems: the robot with l = 0 and l ≠ 0, the vertical rolling disk, and a
// random Chaplygin system on T².
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/stochastic/kolmogorov.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
constexpr double kTwoPi = 2 * std::numbers::pi;

/// f(x) = Σ a_r sin(k_r·x + φ_r) on T² with integer k_r.
struct TorusTest {
  double a[3], ph[3];
  int k[3][2];
  static TorusTest sample(std::mt19937_64& rng) {
    std::normal_distribution<double> N01;
    std::uniform_int_distribution<int> K(-2, 2);
    TorusTest t{};
    for (int r = 0; r < 3; ++r) {
      t.a[r] = N01(rng);
      t.ph[r] = N01(rng);
      t.k[r][0] = K(rng);
      t.k[r][1] = r == 0 ? 1 : K(rng);
    }
    return t;
  }
  template <class S>
  S operator()(const Vec<S>& x) const {
    using std::sin;
    S s(0.0);
    for (int r = 0; r < 3; ++r) s += a[r] * sin(double(k[r][0]) * x(0) + double(k[r][1]) * x(1) + ph[r]);
    return s;
  }
};

/// A^M f = ½Δ^{μ0} f + ½ b·df at x from the model's μ0, Γ(μ0) and drift b.
template <class F>
double base_generator(const ChaplyginModel& m, const F& f, const VecX& x) {
  auto grad = [&](const auto& p) { return ad::gradient([&](const auto& r) { return f(r); }, p); };
  MatX H = ad::jacobian(grad, x);
  VecX df = grad(x);
  MatX mi = m.reduced_metric_base(x).inverse();
  Tensor3<double> G = m.christoffel_base(x);
  double lap = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      double h = H(i, j);
      for (int k = 0; k < 2; ++k) h -= G(k, i, j) * df(k);
      lap += mi(i, j) * h;
    }
  return 0.5 * lap + 0.5 * m.drift(x).dot(df);
}

/// The base diffusion of a model as a torus diffusion for the Kolmogorov tools.
stochastic::TorusDiffusion torus_diffusion(const ChaplyginModel& m) {
  stochastic::TorusDiffusion d;
  d.metric = [&m](const VecX& x) { return m.reduced_metric_base(x); };
  d.drift = [&m](const VecX& x) { return m.drift(x); };
  d.ito_drift = [&m](const VecX& x) {
    MatX mi = m.reduced_metric_base(x).inverse();
    Tensor3<double> G = m.christoffel_base(x);
    VecX c = 0.5 * m.drift(x);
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
template <class Sys>
void am_residual(const Sys& sys, const ChaplyginModel& model, std::mt19937_64& rng, int npts,
                 Extremum& res, Extremum& fibre_spread) {
  const int n = sys.dim_q();
  SystemMetric<Sys> g{sys};
  ConnectionForms<Sys> alpha{sys};
  std::uniform_real_distribution<double> ang(0, kTwoPi);
  std::normal_distribution<double> N01;
  for (int t = 0; t < npts; ++t) {
    TorusTest f = TorusTest::sample(rng);
    auto fQ = [&](const auto& q) {
      using S = typename std::decay_t<decltype(q)>::Scalar;
      return f(Vec<S>(q.head(2)));
    };
    VecX x(2);
    x << ang(rng), ang(rng);
    const double AM = base_generator(model, f, x);
    double first = 0;
    for (int fib = 0; fib < 2; ++fib) {  // two points of the fibre over x
      VecX q(n);
      q.head(2) = x;
      for (int i = 2; i < n; ++i) q(i) = N01(rng);
      MatX u = orthonormal_frame_field(g, q, MatX::Identity(n, n));
      const double AQ = constrained_generator_hessian(g, alpha, fQ, q, u);
      res.add(std::abs(AQ - AM) / (1 + std::abs(AM)));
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
  RobotParams r0;
  r0.l = 0.0;
  RobotParams r1;
  am_residual(RobotSystem{r0}, *make_robot_model(r0), rng, npts, res, spread);
  am_residual(RobotSystem{r1}, *make_robot_model(r1), rng, npts, res, spread);
  am_residual(RollingDiskSystem{RollingDiskParams{}}, *make_rolling_disk_model(RollingDiskParams{}),
              rng, npts, res, spread);
  const std::uint64_t rs = ctx.seed % 1000003;
  am_residual(RandomChaplyginSystem::sample(rs), *make_random_chaplygin_model(rs), rng, npts, res,
              spread);
  // Both sides come from second/third-order AD of O(1) data (Q-side through
  // Π's inverse Gram matrix); rounding is ~1e-13 relative, 1e-10 leaves the
  // O(100) conditioning of the nested derivatives.
  std::ostringstream os;
  os << npts << " random (x, two fibre points, f) per system (robot l=0, robot l=" << r1.l
     << ", rolling disk, random Chaplygin seed " << rs << "), seed " << ctx.seed
     << ": generator of constrained BM on Q applied to f∘π vs ½Δ^{μ0}f + ½b·df with b the "
        "mechanics layer's convention-free drift; max rel difference "
     << res << ", dependence on the fibre point " << spread << "; tolerance 1e-10 (rounding)";
  return identity_result(max_of({res, spread}), 1e-10, os.str());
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

BaseFacts base_facts(const Named& nm, std::mt19937_64& rng) {
  const ChaplyginModel& m = *nm.model;
  BaseFacts bf;
  bf.name = nm.name;
  bf.preserved = measure_on_torus(m, {}).preserved_measure;
  auto d = torus_diffusion(m);
  stochastic::TorusStationary st(d, 16), stf(d, 20);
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
        [&](const VecX& y) {
          return N(y) * std::sqrt(m.reduced_metric_base(y).determinant());
        },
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

std::string describe(const std::vector<BaseFacts>& v) {
  std::ostringstream os;
  for (const auto& b : v)
    os << "; " << b.name << ": measure " << (b.preserved ? "yes" : "no") << ", symmetry defect "
       << b.sym_defect << ", e_p " << b.ep << ", max|J| " << b.current << ", |φ − N/Z| "
       << b.density_err << " (Galerkin change " << b.trunc << ")";
  return os.str();
}

// Zero means below 10× the Galerkin truncation change (K=16 → 20; the
// method converges exponentially) plus 1e-10 for quadrature rounding;
// "non-zero" means above 100× that level.
double zero_level(const BaseFacts& b) { return 10 * b.trunc + 1e-10; }

Result check_chap_diff(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  std::vector<BaseFacts> facts;
  for (const auto& nm : models(ctx.seed % 1000003)) facts.push_back(base_facts(nm, rng));
  auto residual = Extremum::max("symmetry defect / density error (preserved measure)");
  auto tol = Extremum::max("zero level");
  bool ok = true, seen_yes = false, seen_no = false;
  for (const auto& b : facts) {
    const double z = zero_level(b);
    tol.add(z);
    if (b.preserved) {
      seen_yes = true;
      residual.add(b.sym_defect);
      residual.add(b.density_err);
      ok = ok && b.sym_defect <= z && b.density_err <= z;
    } else {
      seen_no = true;
      ok = ok && b.sym_defect > 100 * z;
    }
  }
  std::ostringstream os;
  os << "Chaplygin diffusions on T², Galerkin K=16 (vs 20), 40² quadrature, seed " << ctx.seed
     << ": preserved measure ⇔ A^M symmetric w.r.t. its equilibrium, and then the equilibrium "
        "is N vol/∫N"
     << describe(facts);
  Result r = identity_result(residual, tol, os.str());
  if (!ok || !seen_yes || !seen_no) r.verdict = Verdict::failed;
  return r;
}

Result check_main(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  std::vector<BaseFacts> facts;
  for (const auto& nm : models(ctx.seed % 1000003)) facts.push_back(base_facts(nm, rng));
  auto residual = Extremum::max("current / entropy production / density error (preserved measure)");
  auto tol = Extremum::max("zero level");
  bool ok = true;
  for (const auto& b : facts) {
    const double z = zero_level(b);
    tol.add(z);
    const bool reversible = b.current <= z && b.sym_defect <= z;
    const bool zero_ep = std::abs(b.ep) <= z;
    if (b.preserved) {
      residual.add(b.current);
      residual.add(std::abs(b.ep));
      residual.add(b.density_err);
    }
    // The three statements must agree, with a wide gap when they are false.
    ok = ok && (b.preserved == reversible) && (b.preserved == zero_ep);
    if (!b.preserved) ok = ok && b.ep > 100 * z && b.current > 100 * z;
  }
  std::ostringstream os;
  os << "compact base T², Galerkin K=16 (vs 20), seed " << ctx.seed
     << ": preserved measure ⇔ reversible (J = 0, symmetric) ⇔ e_p = 0, equilibrium N vol/∫N"
     << describe(facts);
  Result r = identity_result(residual, tol, os.str());
  if (!ok) r.verdict = Verdict::failed;
  return r;
}

}  // namespace

void register_chaplygin_diffusion_claims(Registry& r) {
  r.add_check("e:AM", Kind::identity, check_am, __FILE__);
  r.add_check("thm:chap-diff", Kind::identity, check_chap_diff, __FILE__);
  r.add_check("thm:main", Kind::identity, check_main, __FILE__);
}

}  // namespace nhdiff::verify
