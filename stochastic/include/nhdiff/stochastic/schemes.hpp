#pragma once
// Time-stepping schemes sharing one interface.
//
//   name            calculus  strong order by noise class           weak
//   euler-maruyama  Itô       additive 1, otherwise ½               1
//   euler-heun      Strat.    additive/scalar/diagonal/commutative 1, general ½   1
//   milstein        Strat.    additive/scalar/diagonal/commutative 1; general REFUSED  1
//   srk15           Itô       additive/scalar/diagonal 1.5; commutative/general REFUSED 2
//   (additive, scalar, diagonal) weak2           Itô       (not a strong scheme: discrete
//   increments)  2, all classes lie-euler       Strat.    Lie systems only: commutative 1, general
//   ½   1 rkmk            Strat.    Lie systems only (Lie–Heun / RKMK2):
//                             commutative 1, general ½                    1
//
// `calculus` is the solution a scheme converges to; a system declared in
// the other calculus is converted through System::correction (½ Σ (DX_i)
// X_i by AD) unless SchemeOptions::raw_drift is set (negative controls:
// Euler–Heun fed an Itô drift unconverted converges to the wrong limit).
//
// Refusal: check() throws InputError with one line naming the scheme, the
// system and its noise class (e.g. "scheme milstein needs commutative
// noise; system wheels has general noise"), unless
// SchemeOptions::override_noise_class is set — used only by the order
// study's negative controls, never by the command line.
//
// Lie schemes keep vec(g) on the group to rounding: lie-euler
//   g ← g exp(ξ_0 h + Σ ξ_i ΔW^i),
// rkmk (Heun stage in the algebra)
//   Ω₁ = ξ_0(t, g) h + Σ ξ_i(t, g) ΔW^i,  g̃ = g exp(Ω₁),
//   Ω₂ = ξ_0(t + h, g̃) h + Σ ξ_i(t + h, g̃) ΔW^i,  g ← g exp(½(Ω₁ + Ω₂)).
#include <memory>
#include <string>
#include <vector>

#include "nhdiff/stochastic/brownian.hpp"
#include "nhdiff/stochastic/noise_class.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::stochastic {

struct SchemeOptions {
  /// Run a scheme on a noise class it refuses (order-study negative
  /// controls only).
  bool override_noise_class = false;
  /// Use System::drift as written, without calculus conversion.
  bool raw_drift = false;
};

/// What random numbers a step needs.
enum class RandomKind { gaussian, gaussian_area, three_point };

/// Scratch space a scheme may use (avoids allocations per step).
struct Workspace {
  VecX a, a2, y, y2, z;
  MatX B, B2, B3, B4;
  std::vector<MatX> dB, xi, xi2;
  MatX g, g2, om, om2;
  Weak2Terms w2;
};

class Scheme {
 public:
  virtual ~Scheme() = default;
  virtual std::string name() const = 0;
  virtual Calculus calculus() const = 0;
  virtual Orders orders(NoiseClass c) const = 0;
  virtual RandomKind random_kind() const { return RandomKind::gaussian; }
  /// Needs System::lie.
  virtual bool lie_group() const { return false; }
  /// Throws InputError (one line naming the class) when the scheme cannot
  /// run this system; see header comment.
  void check(const System& sys, const SchemeOptions& opt = {}) const;
  /// Advance x from t to t + h with the increment inc.  Assumes check()
  /// passed.
  virtual void step(const System& sys, const SchemeOptions& opt, double t, double h,
                    const Increment& inc, VecX& x, Workspace& ws) const = 0;
};

/// Names: euler-maruyama (em), euler-heun (heun), milstein, srk15, weak2,
/// lie-euler, rkmk (lie-heun).  Throws InputError naming `--scheme` for an
/// unknown name.
std::unique_ptr<Scheme> make_scheme(const std::string& name);
std::vector<std::string> scheme_names();

/// Random numbers of one step for scheme kind `kind` (pure function of
/// (seed, path, step)).  three_point: ΔŴ^j ∈ {±√(3h), 0} w.p. 1/6, 1/6, 2/3
/// and V_{j1 j2} = ±h (j1 > j2) from uniforms.
void draw_increment(const Philox& rng, RandomKind kind, std::uint64_t path, std::uint64_t step,
                    double h, int k, Increment& inc);

/// Integrate one path on a given grid with increments from a BrownianPath
/// level (strong studies) — returns the final state; stops (returns
/// non-finite) never silently: throws DomainError if the state leaves the
/// domain.
VecX solve_on_path(const System& sys, const Scheme& scheme, const SchemeOptions& opt,
                   const VecX& x0, const BrownianPath& path, int level, double t0);

}  // namespace nhdiff::stochastic
