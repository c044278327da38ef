#include "nhdiff/verify/registry.hpp"

#include <stdexcept>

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

const char* to_string(Kind k) { return k == Kind::identity ? "identity" : "statistical"; }

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::confirmed: return "confirmed";
    case Verdict::corrected: return "corrected";
    case Verdict::failed: return "failed";
    case Verdict::pending: return "pending";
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

Result Registry::run(const Claim& c, std::uint64_t global_seed, bool quick) const {
  Result r;
  if (!c.check) {
    r.verdict = Verdict::pending;
    r.detail = "no check yet";
    return r;
  }
  Context ctx;
  ctx.seed = claim_seed(global_seed, c.id);
  ctx.quick = quick;
  try {
    r = c.check(ctx);
  } catch (const std::exception& e) {
    r = Result{};
    r.verdict = Verdict::failed;
    r.detail = std::string("check threw: ") + e.what();
  }
  if (r.verdict == Verdict::corrected && !c.erratum) {
    r.verdict = Verdict::failed;
    r.detail += " [corrected without an erratum entry]";
  }
  return r;
}

Result identity_result(double residual, double tolerance, std::string detail, bool corrected) {
  Result r;
  r.residual = residual;
  r.tolerance = tolerance;
  r.detail = std::move(detail);
  const bool ok = std::isfinite(residual) && residual <= tolerance;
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
  const bool ok = std::isfinite(r.residual) && std::isfinite(stderr_) && r.residual <= r.tolerance;
  r.verdict = ok ? (corrected ? Verdict::corrected : Verdict::confirmed) : Verdict::failed;
  return r;
}

}  // namespace nhdiff::verify
