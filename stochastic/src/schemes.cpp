// The schemes of schemes.hpp.
#include "nhdiff/stochastic/schemes.hpp"

#include <cmath>
#include <stdexcept>

#include "nhdiff/mutation.hpp"

namespace nhdiff::stochastic {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Orders ord(double s, double w) { return Orders{true, s, w}; }
Orders refused() { return Orders{}; }

bool is_commutative(NoiseClass c) { return c != NoiseClass::general; }

// Stages at the end of a step see the coefficients' left limit there (the
// largest double below t + h): a control that jumps at a grid point then
// acts with its left value on the step before and its right value after.
double end_time(double t, double h) { return std::nextafter(t + h, t); }

// ---- Euler–Maruyama (Itô) ------------------------------------------------
class EulerMaruyama final : public Scheme {
 public:
  std::string name() const override { return "euler-maruyama"; }
  Calculus calculus() const override { return Calculus::ito; }
  Orders orders(NoiseClass c) const override {
    return c == NoiseClass::additive ? ord(1.0, 1.0) : ord(0.5, 1.0);
  }
  void step(const System& sys, const SchemeOptions& opt, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    if (opt.raw_drift)
      sys.drift(t, x, ws.a);
    else
      sys.drift_for(Calculus::ito, t, x, ws.a);
    sys.noise(t, x, ws.B);
    x += h * ws.a + ws.B * inc.dW;
  }
};

// ---- Euler–Heun (Stratonovich) ---------------------------------------------
class EulerHeun final : public Scheme {
 public:
  std::string name() const override { return "euler-heun"; }
  Calculus calculus() const override { return Calculus::stratonovich; }
  Orders orders(NoiseClass c) const override {
    return is_commutative(c) ? ord(1.0, 1.0) : ord(0.5, 1.0);
  }
  void step(const System& sys, const SchemeOptions& opt, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    auto drift = [&](double tt, const VecX& xx, VecX& out) {
      if (opt.raw_drift)
        sys.drift(tt, xx, out);
      else
        sys.drift_for(Calculus::stratonovich, tt, xx, out);
    };
    const double te = end_time(t, h);
    drift(t, x, ws.a);
    sys.noise(t, x, ws.B);
    ws.y = x + h * ws.a + ws.B * inc.dW;
    drift(te, ws.y, ws.a2);
    sys.noise(te, ws.y, ws.B2);
    if (NHDIFF_MUTANT("heun_ito_reading"))
      ws.B2 = ws.B;  // no corrector for the noise: the Itô reading
    x += 0.5 * h * (ws.a + ws.a2) + 0.5 * (ws.B + ws.B2) * inc.dW;
  }
};

// ---- Milstein (Stratonovich form, commutative noise) ------------------------
//   x ← x + a h + Σ X_j ΔW_j + ½ Σ_{i,j} (DX_j X_i) ΔW_i ΔW_j
class Milstein final : public Scheme {
 public:
  std::string name() const override { return "milstein"; }
  Calculus calculus() const override { return Calculus::stratonovich; }
  Orders orders(NoiseClass c) const override {
    return is_commutative(c) ? ord(1.0, 1.0) : refused();
  }
  void step(const System& sys, const SchemeOptions& opt, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    if (opt.raw_drift)
      sys.drift(t, x, ws.a);
    else
      sys.drift_for(Calculus::stratonovich, t, x, ws.a);
    sys.noise(t, x, ws.B);
    sys.noise_jacobians(t, x, ws.dB);
    ws.z = ws.B * inc.dW;  // Σ_i X_i ΔW_i
    ws.y = h * ws.a + ws.z;
    for (int j = 0; j < sys.noise_dim; ++j) ws.y += (0.5 * inc.dW(j)) * (ws.dB[j] * ws.z);
    x += ws.y;
  }
};

// ---- strong order 1.5 SRK (Itô; additive, scalar or diagonal noise) ----------
// Derivative-free form of the order 1.5 Itô–Taylor scheme (Platen's scheme
// for scalar noise, extended to additive and diagonal noise; see
// docs in schemes.hpp).  Supporting values Ῡ = x + a h, Υ±_j = Ῡ ± X_j √h,
// Φ±_j = Υ+_j ± X_j(Υ+_j) √h, all at time t + h.
class Srk15 final : public Scheme {
 public:
  std::string name() const override { return "srk15"; }
  Calculus calculus() const override { return Calculus::ito; }
  RandomKind random_kind() const override { return RandomKind::gaussian_area; }
  Orders orders(NoiseClass c) const override {
    if (c == NoiseClass::additive || c == NoiseClass::scalar || c == NoiseClass::diagonal)
      return ord(1.5, 2.0);
    return refused();
  }
  void step(const System& sys, const SchemeOptions& opt, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    auto drift = [&](double tt, const VecX& xx, VecX& out) {
      if (opt.raw_drift)
        sys.drift(tt, xx, out);
      else
        sys.drift_for(Calculus::ito, tt, xx, out);
    };
    const double sh = std::sqrt(h), t1 = end_time(t, h);
    drift(t, x, ws.a);
    sys.noise(t, x, ws.B);
    VecX ybar = x + h * ws.a;
    VecX abar;
    drift(t1, ybar, abar);
    VecX out = x + 0.5 * h * (ws.a + abar);
    VecX Yp, Ym, ap, am, Pp, Pm;
    for (int j = 0; j < sys.noise_dim; ++j) {
      const double dW = inc.dW(j), dZ = inc.dZ(j);
      VecX bj = ws.B.col(j);
      Yp = ybar + sh * bj;
      Ym = ybar - sh * bj;
      drift(t1, Yp, ap);
      drift(t1, Ym, am);
      sys.noise(t1, Yp, ws.B2);
      sys.noise(t1, Ym, ws.B3);
      VecX bp = ws.B2.col(j), bm = ws.B3.col(j);
      Pp = Yp + sh * bp;
      Pm = Yp - sh * bp;
      sys.noise(t1, Pp, ws.B2);
      sys.noise(t1, Pm, ws.B4);
      VecX bPp = ws.B2.col(j), bPm = ws.B4.col(j);
      out += 0.25 * h * (ap + am - 2.0 * abar) + bj * dW + (ap - am) * (dZ / (2.0 * sh)) +
             (bp - bm) * ((dW * dW - h) / (4.0 * sh)) +
             (bp - 2.0 * bj + bm) * ((dW * h - dZ) / (2.0 * h)) +
             (bPp - bPm - bp + bm) * ((dW * dW / 3.0 - h) * dW / (4.0 * h));
    }
    x = out;
  }
};

// ---- simplified weak order 2 Itô–Taylor scheme (all noise classes) -----------
//   x ← x + a h + ½ L⁰a h² + Σ_j (b_j + ½ h (L⁰b_j + L^j a)) ΔŴ_j
//         + ½ Σ_{j1,j2} L^{j1} b_{j2} (ΔŴ_{j1} ΔŴ_{j2} + V_{j1 j2}),
// ΔŴ three-point, V_{j1 j2} = ±h two-point (j1 > j2), V_jj = −h,
// V_{j1 j2} = −V_{j2 j1}; coefficients by AD (System::weak2_terms).
class Weak2 final : public Scheme {
 public:
  std::string name() const override { return "weak2"; }
  Calculus calculus() const override { return Calculus::ito; }
  RandomKind random_kind() const override { return RandomKind::three_point; }
  Orders orders(NoiseClass) const override { return Orders{true, kNaN, 2.0}; }
  void step(const System& sys, const SchemeOptions&, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    Weak2Terms& w = ws.w2;
    sys.weak2_terms(t, x, w);
    const int k = sys.noise_dim;
    VecX out = x + h * w.a + (0.5 * h * h) * w.L0a;
    for (int j = 0; j < k; ++j)
      out += (w.b.col(j) + (0.5 * h) * (w.L0b.col(j) + w.Lja.col(j))) * inc.dW(j);
    for (int j1 = 0; j1 < k; ++j1) {
      for (int j2 = 0; j2 < k; ++j2) {
        double V;
        if (j1 == j2)
          V = -h;
        else if (j2 < j1)
          V = inc.V(j1 * (j1 - 1) / 2 + j2);
        else
          V = -inc.V(j2 * (j2 - 1) / 2 + j1);
        out += (0.5 * (inc.dW(j1) * inc.dW(j2) + V)) * w.Lb[j1].col(j2);
      }
    }
    x = out;
  }
};

// ---- Lie-group schemes -------------------------------------------------------
void algebra_increment(const LieStructure& L, double t, const MatX& g, double h,
                       const Increment& inc, MatX& xi0, std::vector<MatX>& xi, MatX& om) {
  L.drift(t, g, xi0);
  L.noise(t, g, xi);
  om = h * xi0;
  for (std::size_t i = 0; i < xi.size(); ++i) om += inc.dW(static_cast<int>(i)) * xi[i];
}

class LieEuler final : public Scheme {
 public:
  std::string name() const override { return "lie-euler"; }
  Calculus calculus() const override { return Calculus::stratonovich; }
  bool lie_group() const override { return true; }
  Orders orders(NoiseClass c) const override {
    return is_commutative(c) ? ord(1.0, 1.0) : ord(0.5, 1.0);
  }
  void step(const System& sys, const SchemeOptions&, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    const LieStructure& L = *sys.lie;
    ws.g = Eigen::Map<const MatX>(x.data(), L.N, L.N);
    MatX xi0;
    algebra_increment(L, t, ws.g, h, inc, xi0, ws.xi, ws.om);
    ws.g2 = ws.g * L.exp(ws.om);
    if (NHDIFF_MUTANT("lie_euler_left")) ws.g2 = L.exp(ws.om) * ws.g;  // left instead of right
    x = Eigen::Map<const VecX>(ws.g2.data(), L.N * L.N);
  }
};

class Rkmk final : public Scheme {
 public:
  std::string name() const override { return "rkmk"; }
  Calculus calculus() const override { return Calculus::stratonovich; }
  bool lie_group() const override { return true; }
  Orders orders(NoiseClass c) const override {
    return is_commutative(c) ? ord(1.0, 1.0) : ord(0.5, 1.0);
  }
  void step(const System& sys, const SchemeOptions&, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    const LieStructure& L = *sys.lie;
    ws.g = Eigen::Map<const MatX>(x.data(), L.N, L.N);
    MatX xi0;
    algebra_increment(L, t, ws.g, h, inc, xi0, ws.xi, ws.om);
    ws.g2 = ws.g * L.exp(ws.om);
    algebra_increment(L, end_time(t, h), ws.g2, h, inc, xi0, ws.xi2, ws.om2);
    ws.g2 = ws.g * L.exp(0.5 * (ws.om + ws.om2));
    x = Eigen::Map<const VecX>(ws.g2.data(), L.N * L.N);
  }
};

std::string needs_of(const Scheme& s) {
  if (s.name() == "milstein") return "commutative";
  if (s.name() == "srk15") return "additive, scalar or diagonal";
  return "a supported";
}

}  // namespace

void Scheme::check(const System& sys, const SchemeOptions& opt) const {
  if (!sys.drift || !sys.noise)
    throw InputError("system " + sys.name + " has no drift or noise function");
  if (lie_group() && !sys.lie)
    throw InputError("scheme " + name() + " needs a matrix Lie group system; system " + sys.name +
                     " is not one");
  if (!orders(sys.noise_class).supported && !opt.override_noise_class)
    throw InputError("scheme " + name() + " needs " + needs_of(*this) + " noise; system " +
                     sys.name + " has " + to_string(sys.noise_class) + " noise");
  if (!lie_group() && !opt.raw_drift && calculus() != sys.calculus && !sys.correction)
    throw InputError("scheme " + name() + " needs the " + to_string(calculus()) +
                     " drift of system " + sys.name + " (no correction available)");
  if (name() == "milstein" && !sys.noise_jacobians)
    throw InputError("scheme milstein needs noise Jacobians of system " + sys.name);
  if (name() == "weak2" && !sys.weak2_terms)
    throw InputError("scheme weak2 needs the weak order 2 coefficients of system " + sys.name);
}

std::unique_ptr<Scheme> make_scheme(const std::string& n) {
  if (n == "euler-maruyama" || n == "em") return std::make_unique<EulerMaruyama>();
  if (n == "euler-heun" || n == "heun") return std::make_unique<EulerHeun>();
  if (n == "milstein") return std::make_unique<Milstein>();
  if (n == "srk15") return std::make_unique<Srk15>();
  if (n == "weak2") return std::make_unique<Weak2>();
  if (n == "lie-euler") return std::make_unique<LieEuler>();
  if (n == "rkmk" || n == "lie-heun") return std::make_unique<Rkmk>();
  throw InputError("--scheme: unknown scheme '" + n +
                   "' (euler-maruyama, euler-heun, milstein, srk15, weak2, lie-euler, rkmk)");
}

std::vector<std::string> scheme_names() {
  return {"euler-maruyama", "euler-heun", "milstein", "srk15", "weak2", "lie-euler", "rkmk"};
}

void draw_increment(const Philox& rng, RandomKind kind, std::uint64_t path, std::uint64_t step,
                    double h, int k, Increment& inc) {
  if (kind != RandomKind::three_point) {
    brownian_increment(rng, path, step, h, k, kind == RandomKind::gaussian_area, inc);
    return;
  }
  inc.resize(k, false, true);
  const int np = k * (k - 1) / 2;
  std::vector<double> u(k + np);
  rng.uniforms(path, step, static_cast<std::uint64_t>(Stream::discrete), u.data(), k + np);
  const double a = std::sqrt(3.0 * h);
  for (int j = 0; j < k; ++j) {
    const double v = u[j];  // (0, 1]
    inc.dW(j) = v <= 1.0 / 6.0 ? -a : (v <= 2.0 / 6.0 ? a : 0.0);
  }
  for (int p = 0; p < np; ++p) inc.V(p) = u[k + p] <= 0.5 ? -h : h;
}

VecX solve_on_path(const System& sys, const Scheme& scheme, const SchemeOptions& opt,
                   const VecX& x0, const BrownianPath& path, int level, double t0) {
  VecX x = x0;
  Workspace ws;
  Increment inc;
  const double h = path.h(level);
  for (int s = 0; s < path.steps(level); ++s) {
    const double t = t0 + s * h;
    path.increment(level, s, inc);
    scheme.step(sys, opt, t, h, inc, x, ws);
    if (sys.post_step) sys.post_step(t + h, x);
    if (!x.allFinite() || (sys.in_domain && !sys.in_domain(t + h, x)))
      throw DomainError("solve_on_path: path left the domain of " + sys.name +
                        " at t = " + std::to_string(t + h));
  }
  return x;
}

}  // namespace nhdiff::stochastic
