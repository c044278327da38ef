#include "nhdiff/verify/registry.hpp"

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include <utility>
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"

#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"

namespace nhdiff::verify {

void register_catalogue(Registry& r);
void register_geometry_claims(Registry& r);
void register_mechanics_claims(Registry& r);
void register_stochastic_claims(Registry& r);
void register_stochastic_geometry_claims(Registry& r);
void register_kolmogorov_claims(Registry& r);
void register_constrained_claims(Registry& r);
void register_chaplygin_diffusion_claims(Registry& r);
void register_robot_drift_claims(Registry& r);
void register_wheels_mean_claims(Registry& r);
void register_snakeboard_claims(Registry& r);
void register_mot_pg_claims(Registry& r);

const char* to_string(Kind k) { return k == Kind::identity ? "identity" : "statistical"; }

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::confirmed:
      return "confirmed";
    case Verdict::corrected:
      return "corrected";
    case Verdict::failed:
      return "failed";
    case Verdict::pending:
      return "pending";
  }
  return "?";
}

Registry& Registry::instance() {
  static Registry* r = [] {
    auto* reg = new Registry;
    register_catalogue(*reg);
    register_geometry_claims(*reg);
    register_mechanics_claims(*reg);
    register_stochastic_claims(*reg);
    register_stochastic_geometry_claims(*reg);
    register_kolmogorov_claims(*reg);
    register_constrained_claims(*reg);
    register_chaplygin_diffusion_claims(*reg);
    register_robot_drift_claims(*reg);
    register_wheels_mean_claims(*reg);
    register_snakeboard_claims(*reg);
    register_mot_pg_claims(*reg);
    return reg;
  }();
  return *r;
}

void Registry::add_catalogue_entry(const std::string& id, const std::string& ref,
                                   const std::string& statement) {
  if (find(id)) throw std::logic_error("claim catalogue: duplicate id " + id);
  Claim c;
  c.id = id;
  c.ref = ref;
  c.statement = statement;
  claims_.push_back(std::move(c));
}

void Registry::add_check(const std::string& id, Kind kind, CheckFn fn, const std::string& where,
                         std::optional<Erratum> erratum) {
  for (auto& c : claims_) {
    if (c.id != id) continue;
    if (c.check) throw std::logic_error("claim " + id + " already has a check");
    c.kind = kind;
    c.check = std::move(fn);
    // Keep the path relative to the project (__FILE__ is absolute).
    const auto pos = where.rfind("/verify/src/");
    c.where = pos == std::string::npos ? where : where.substr(pos + 1);
    c.erratum = std::move(erratum);
    return;
  }
  throw std::logic_error("add_check: id '" + id + "' is not in the catalogue (CLAIMS.md)");
}

const Claim* Registry::find(const std::string& id) const {
  for (const auto& c : claims_)
    if (c.id == id) return &c;
  return nullptr;
}

std::uint64_t Registry::claim_seed(std::uint64_t global, const std::string& id) {
  // FNV-1a of the id, mixed with the global seed by splitmix64.
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : id) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  std::uint64_t z = global + 0x9E3779B97F4A7C15ULL * (h | 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void Registry::mark_general(const std::string& id, bool takes_system, std::string why_not) {
  for (auto& c : claims_)
    if (c.id == id) {
      if (!c.check) throw std::logic_error("mark_general: claim " + id + " has no check");
      c.general = true;
      c.takes_system = takes_system;
      c.not_on_system = std::move(why_not);
      return;
    }
  throw std::logic_error("mark_general: unknown claim id " + id);
}

std::string not_run_on_system_reason(const Claim& c) {
  if (c.takes_system) return "";
  if (c.general)
    return "holds for every Chaplygin system, but its check runs on its own population only "
           "(not yet on a given system" +
           (c.not_on_system.empty() ? std::string() : ": " + c.not_on_system) + ")";
  return "not a statement about every Chaplygin system (" + c.ref + ")";
}

SystemUnderTest system_under_test(const SystemModelSource& s) {
  if (!s.model)
    throw nhdiff::InputError("verify --system " + s.name +
                             ": the system has no Chaplygin model (the general claims are about "
                             "G-Chaplygin systems; give a system with drift and measure from one)");
  if (!s.periods.empty() && static_cast<int>(s.periods.size()) != s.model->dim_base())
    throw nhdiff::InputError("verify --system " + s.name + ": " + std::to_string(s.periods.size()) +
                             " base periods for a base of dimension " +
                             std::to_string(s.model->dim_base()));
  for (double p : s.periods)
    if (!(std::isfinite(p) && p >= 0))
      throw nhdiff::InputError("verify --system " + s.name +
                               ": a base period must be finite and >= 0 (0: a line)");
  if (!(std::isfinite(s.box) && s.box > 0))
    throw nhdiff::InputError("verify --system " + s.name +
                             ": the sampling box must be a positive finite half-width");
  SystemUnderTest t;
  t.name = s.name;
  t.model = s.model;
  t.periods = s.periods;
  t.box = s.box;
  t.nh_model = s.nh_model;
  return t;
}

VecX SystemUnderTest::random_base_point(std::mt19937_64& rng) const {
  const int m = model->dim_base();
  VecX x(m);
  for (int i = 0; i < m; ++i) {
    const double p = periods.empty() ? 0.0 : periods[static_cast<std::size_t>(i)];
    x(i) = p > 0 ? std::uniform_real_distribution<double>(0.0, p)(rng)
                 : std::uniform_real_distribution<double>(-box, box)(rng);
  }
  return x;
}

VecX SystemUnderTest::random_fibre_point(std::mt19937_64& rng) const {
  const int k = model->dim_group();
  VecX f(k);
  std::uniform_real_distribution<double> U(-box, box);
  for (int i = 0; i < k; ++i) f(i) = U(rng);
  return f;
}

bool SystemUnderTest::base_is_standard_torus() const {
  if (periods.empty()) return false;
  for (double p : periods)
    if (std::abs(p - 2 * M_PI) > 1e-12) return false;
  return true;
}

Result Registry::run(const Claim& c, std::uint64_t global_seed, bool quick,
                     const SystemUnderTest* system) const {
  if (system && !c.takes_system)
    throw std::logic_error("Registry::run: claim " + c.id + " does not take a system");
  Result r;
  if (!c.check) {
    r.verdict = Verdict::pending;
    r.detail = "no check yet";
    return r;
  }
  Context ctx;
  ctx.seed = claim_seed(global_seed, c.id);
  ctx.quick = quick;
  ctx.system = system;
  // The scope lets every sample stream of the check report non-finite
  // samples to this run (and arms the NaN injection when asked for).
  detail::ClaimScope scope(c.id);
  try {
    r = c.check(ctx);
  } catch (const NotApplicable& e) {
    r = Result{};
    r.verdict = Verdict::pending;
    r.not_applicable = e.what();
    r.detail = std::string("does not apply: ") + e.what();
    return r;
  } catch (const std::exception& e) {
    r = Result{};
    r.verdict = Verdict::failed;
    r.detail = std::string("check threw: ") + e.what();
  }
  // The verdict is the rule's over the sub-checks the run produced (issue 22
  // item 1), whatever verdict the check's Result carries.
  if (r.verdict != Verdict::failed) {
    std::string why;
    r.verdict = decide_verdict(r.subchecks, &why);
    if (!why.empty()) r.detail += " [" + why + "]";
  }
  if (const std::string nf = scope.nonfinite_note(); !nf.empty()) {
    r.verdict = Verdict::failed;
    r.detail += " [non-finite samples: " + nf + "]";
  }
  // Whatever the check computed, a verdict other than `failed` needs finite
  // headline numbers.  stderr is NaN by convention for an identity (no
  // standard error); a statistical claim must have a finite one.
  if (r.verdict == Verdict::confirmed || r.verdict == Verdict::corrected) {
    std::string bad;
    if (!std::isfinite(r.residual)) bad += " residual";
    if (!std::isfinite(r.tolerance)) bad += " tolerance";
    if (c.kind == Kind::statistical ? !std::isfinite(r.stderr_) : std::isinf(r.stderr_))
      bad += " stderr";
    if (!bad.empty()) {
      r.verdict = Verdict::failed;
      r.detail += " [non-finite" + bad + "]";
    }
  }
  if (r.verdict == Verdict::corrected && !c.erratum) {
    r.verdict = Verdict::failed;
    r.detail += " [corrected without an erratum entry]";
  }
  // A verdict rests on at least one independent (evidence) sub-check
  // (issue #8 item 3): a check that declares none, or only consistency
  // checks, fails however small its residuals are.
  require_evidence(r);
  return r;
}

namespace {
// " [non-finite residual (nan), tolerance (inf)]" for the arguments that are
// not finite, "" when all are.
std::string nonfinite_args(std::initializer_list<std::pair<const char*, double>> args) {
  std::ostringstream os;
  bool any = false;
  for (const auto& [name, x] : args) {
    if (std::isfinite(x)) continue;
    os << (any ? ", " : " [non-finite ") << name << " (" << x << ")";
    any = true;
  }
  if (any) os << "]";
  return os.str();
}
}  // namespace

Result identity_result(double residual, double tolerance, std::string detail, bool corrected) {
  Result r;
  r.residual = residual;
  r.tolerance = tolerance;
  r.detail = std::move(detail);
  const std::string nf = nonfinite_args({{"residual", residual}, {"tolerance", tolerance}});
  const bool ok = nf.empty() && residual <= tolerance;
  r.detail += nf;
  r.verdict = ok ? (corrected ? Verdict::corrected : Verdict::confirmed) : Verdict::failed;
  return r;
}

Result statistical_result(double estimate, double expected, double stderr_, double k,
                          double bias_budget, std::string detail, bool corrected) {
  Result r;
  r.residual = std::abs(estimate - expected);
  r.stderr_ = stderr_;
  r.tolerance = k * stderr_ + bias_budget;
  r.detail = std::move(detail);
  const std::string nf = nonfinite_args({{"estimate", estimate},
                                         {"expected value", expected},
                                         {"stderr", stderr_},
                                         {"k", k},
                                         {"bias budget", bias_budget},
                                         {"tolerance", r.tolerance}});
  const bool ok = nf.empty() && r.residual <= r.tolerance;
  r.detail += nf;
  r.verdict = ok ? (corrected ? Verdict::corrected : Verdict::confirmed) : Verdict::failed;
  return r;
}

}  // namespace nhdiff::verify
