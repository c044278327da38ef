#include "nhdiff/verify/checks.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {

// ---- tolerance policy -----------------------------------------------------

namespace tol {
namespace {
std::string num(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}
Tol make(double v, std::string why) {
  Tol t;
  t.value = v;
  t.why = std::move(why);
  return t;
}
void require_positive(double x, const char* what) {
  if (!(x > 0) || !std::isfinite(x))
    throw std::invalid_argument(std::string("tolerance policy: ") + what +
                                " must be positive and finite (got " + num(x) + ")");
}
}  // namespace

std::string Tol::text() const { return why + " = " + num(value); }

Tol rounding(double ops, double scale, double safety) {
  require_positive(ops, "ops");
  require_positive(scale, "scale");
  return make(safety * ops * scale * kEps, "rounding: " + num(safety) + " x " + num(ops) +
                                               " ops x scale " + num(scale) + " x eps");
}

Tol algebraic(double n, double kappa, double scale, double safety) {
  require_positive(n, "n");
  if (!(kappa >= 1) || !std::isfinite(kappa))
    throw std::invalid_argument(
        "tolerance policy: condition number kappa must be finite and >= 1 (got " + num(kappa) +
        ")");
  require_positive(scale, "scale");
  return make(safety * n * n * n * kappa * scale * kEps,
              "algebraic: " + num(safety) + " x n^3 x kappa x scale x eps, n = " + num(n) +
                  ", measured kappa = " + num(kappa) + ", scale " + num(scale));
}

Tol ode(double step_tol, double steps, double safety) {
  require_positive(step_tol, "step_tol");
  require_positive(steps, "steps");
  return make(safety * steps * step_tol, "ODE: " + num(safety) + " x " + num(steps) +
                                             " steps x per-step tolerance " + num(step_tol));
}

Tol finite_difference(int order, double h, double deriv_bound, double scale, double safety) {
  if (order < 1)
    throw std::invalid_argument("tolerance policy: finite-difference order must be >= 1");
  require_positive(h, "h");
  if (!(deriv_bound >= 0) || !std::isfinite(deriv_bound))
    throw std::invalid_argument("tolerance policy: derivative bound must be finite and >= 0");
  require_positive(scale, "scale");
  const double trunc = deriv_bound * std::pow(h, order), round = scale * kEps / h;
  return make(safety * (trunc + round), "finite differences: " + num(safety) + " x (truncation " +
                                            num(deriv_bound) + " h^" + std::to_string(order) +
                                            " + rounding scale x eps / h), h = " + num(h));
}

Tol discretisation(double constant, double h, double order, double safety) {
  if (!(constant >= 0) || !std::isfinite(constant))
    throw std::invalid_argument(
        "tolerance policy: discretisation constant must be finite and >= 0");
  require_positive(h, "h");
  require_positive(order, "order");
  return make(safety * constant * std::pow(h, order),
              "discretisation bias: " + num(safety) + " x C h^p, C = " + num(constant) +
                  ", h = " + num(h) + ", p = " + num(order));
}

Tol quadrature(double error_estimate, double safety) {
  if (!(error_estimate >= 0) || !std::isfinite(error_estimate))
    throw std::invalid_argument(
        "tolerance policy: quadrature error estimate must be finite and >= 0");
  return make(safety * error_estimate,
              "quadrature: " + num(safety) + " x error estimate " + num(error_estimate));
}

Tol fixed(double value, std::string why) {
  require_positive(value, "tolerance");
  if (why.empty())
    throw std::invalid_argument("tolerance policy: a fixed tolerance needs its reason");
  return make(value, std::move(why));
}

double k_sigma(int comparisons, double alpha) {
  if (comparisons < 1) throw std::invalid_argument("k_sigma: comparisons must be >= 1");
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("k_sigma: alpha must lie in (0, 1)");
  // Solve ½ erfc(k/√2) = α/(2m) for k by bisection (the tail is monotone).
  const double target = alpha / (2.0 * comparisons);
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace tol

// ---- sub-checks -------------------------------------------------------------

const char* to_string(Basis b) {
  switch (b) {
    case Basis::evidence:
      return "evidence";
    case Basis::consistency:
      return "consistency";
    case Basis::power:
      return "power";
    case Basis::guard:
      return "guard";
    case Basis::info:
      return "info";
    case Basis::printed:
      return "printed";
  }
  return "?";
}

const char* to_string(Method m) {
  switch (m) {
    case Method::none:
      return "none";
    case Method::closed_form:
      return "closed form";
    case Method::other_formula:
      return "independent formula";
    case Method::finite_differences:
      return "finite differences";
    case Method::ode:
      return "ODE";
    case Method::monte_carlo:
      return "Monte Carlo";
    case Method::quadrature:
      return "quadrature";
    case Method::symbolic:
      return "symbolic anchor";
    case Method::spectral:
      return "discretised generator";
  }
  return "?";
}

namespace {
bool finite_le(double r, double t) { return std::isfinite(r) && std::isfinite(t) && r <= t; }
}  // namespace

SubCheck& Checks::add(SubCheck s) {
  if (s.basis == Basis::evidence && s.method == Method::none)
    throw std::logic_error("sub-check '" + s.name +
                           "': evidence needs its independent route (Method)");
  subs_.push_back(std::move(s));
  return subs_.back();
}

SubCheck& Checks::evidence(std::string name, Method method, double residual, double tolerance,
                           std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::evidence;
  s.method = method;
  s.residual = residual;
  s.tolerance = tolerance;
  s.ok = finite_le(residual, tolerance);
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::evidence(std::string name, Method method, double residual, const tol::Tol& t,
                           std::string text) {
  return evidence(std::move(name), method, residual, t.value,
                  text.empty() ? "tolerance " + t.text() : text + "; tolerance " + t.text());
}

SubCheck& Checks::evidence_stat(std::string name, Method method, double estimate, double expected,
                                double se, double k, double bias, std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::evidence;
  s.method = method;
  s.residual = std::abs(estimate - expected);
  s.stderr_ = se;
  s.tolerance = k * se + bias;
  s.ok = std::isfinite(se) && std::isfinite(bias) && finite_le(s.residual, s.tolerance);
  std::ostringstream os;
  os.precision(6);
  os << text << (text.empty() ? "" : " ") << "[estimate " << estimate << ", expected " << expected
     << ", se " << se << ", k " << k << ", bias budget " << bias << "]";
  s.text = os.str();
  return add(std::move(s));
}

SubCheck& Checks::consistency(std::string name, double residual, double tolerance,
                              std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::consistency;
  s.residual = residual;
  s.tolerance = tolerance;
  s.ok = finite_le(residual, tolerance);
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::consistency(std::string name, double residual, const tol::Tol& t,
                              std::string text) {
  return consistency(std::move(name), residual, t.value,
                     text.empty() ? "tolerance " + t.text() : text + "; tolerance " + t.text());
}

SubCheck& Checks::power(std::string name, double miss, double threshold, std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::power;
  s.residual = miss;
  s.tolerance = threshold;
  s.ok = std::isfinite(miss) && std::isfinite(threshold) && miss > threshold;
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::power_unless_degenerate(std::string name, double miss, double threshold,
                                          double separation, bool on_system, std::string text) {
  if (on_system && std::isfinite(separation) && std::isfinite(threshold) &&
      separation <= threshold) {
    std::ostringstream os;
    os << "not measurable on this system: the alternative differs from the statement by at most "
       << separation << " (threshold " << threshold
       << "), so no correct library could reject it here";
    if (!text.empty()) os << "; alternative: " << text;
    return info(std::move(name) + " (degenerate)", os.str());
  }
  return power(std::move(name), miss, threshold, std::move(text));
}

SubCheck& Checks::guard(std::string name, bool ok, std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::guard;
  s.ok = ok;
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::info(std::string name, std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::info;
  s.ok = true;
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::printed(std::string name, double residual, double accept, double reject,
                          std::string text) {
  SubCheck s;
  s.name = std::move(name);
  s.basis = Basis::printed;
  s.residual = residual;
  s.tolerance = accept;
  s.reject = reject;
  const bool finite = std::isfinite(residual) && std::isfinite(accept) && std::isfinite(reject);
  if (finite && reject < accept)
    throw std::logic_error("printed sub-check '" + s.name +
                           "': the rejection threshold is below the acceptance band");
  s.ok = finite && residual <= accept;
  s.rejected = finite && residual > reject;
  s.text = std::move(text);
  return add(std::move(s));
}

SubCheck& Checks::printed_stat(std::string name, double estimate, double printed_value, double se,
                               double k, double bias, std::string text, double reject_bands) {
  const double band = k * se + bias;
  std::ostringstream os;
  os.precision(6);
  os << text << (text.empty() ? "" : " ") << "[estimate " << estimate << ", printed "
     << printed_value << ", se " << se << ", band k se + bias = " << k << " x " << se << " + "
     << bias << ", rejected beyond " << reject_bands << " bands]";
  SubCheck& s = printed(std::move(name), std::abs(estimate - printed_value), band,
                        reject_bands * band, os.str());
  s.stderr_ = se;
  return s;
}

SubCheck& Checks::printed_as(const std::string& evidence_name, std::string text,
                             double reject_bands) {
  const SubCheck* ev = nullptr;
  for (const auto& s : subs_)
    if (s.basis == Basis::evidence && s.name == evidence_name) ev = &s;
  if (!ev)
    throw std::logic_error("printed_as: no evidence sub-check named '" + evidence_name + "'");
  const double residual = ev->residual, band = ev->tolerance, se = ev->stderr_;
  std::string t = "the paper's formula is what the evidence '" + evidence_name +
                  "' compares with an independent route; rejected beyond " +
                  std::to_string(static_cast<int>(reject_bands)) + " bands";
  if (!text.empty()) t = text + "; " + t;
  SubCheck& s =
      printed("printed form: " + evidence_name, residual, band, reject_bands * band, std::move(t));
  s.stderr_ = se;
  return s;
}

bool Checks::all_ok() const {
  for (const auto& s : subs_)
    if (s.basis != Basis::info && s.basis != Basis::printed && !s.ok) return false;
  return true;
}

Verdict decide_verdict(const std::vector<SubCheck>& subs, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return Verdict::failed;
  };
  int n_evidence = 0, n_printed = 0, n_rejected = 0;
  std::string failed_names, inconclusive;
  for (const auto& s : subs) {
    if (s.basis == Basis::info) continue;
    if (s.basis == Basis::printed) {
      ++n_printed;
      if (s.rejected)
        ++n_rejected;
      else if (!s.ok)
        inconclusive += (inconclusive.empty() ? "" : ", ") + s.name;
      continue;
    }
    if (s.basis == Basis::evidence) ++n_evidence;
    if (!s.ok) failed_names += (failed_names.empty() ? "" : ", ") + s.name;
  }
  if (!failed_names.empty()) return fail("failed sub-checks: " + failed_names);
  if (n_evidence == 0) return fail("no independent evidence");
  if (n_printed == 0) return fail("no printed sub-check: the paper's statement was not evaluated");
  if (!inconclusive.empty())
    return fail("printed form neither accepted nor rejected: " + inconclusive);
  if (why) why->clear();
  return n_rejected > 0 ? Verdict::corrected : Verdict::confirmed;
}

Result Checks::result(const std::string& head) const {
  Result r;
  std::ostringstream os;
  os.precision(4);
  os << head;
  double worst = -1;
  for (const auto& s : subs_) {
    os << " | [" << to_string(s.basis);
    if (s.basis == Basis::evidence) os << ": " << to_string(s.method);
    os << "] " << s.name;
    if (s.basis == Basis::printed)
      os << (s.ok         ? " accepted"
             : s.rejected ? " REJECTED"
                          : " INCONCLUSIVE")
         << " (residual " << s.residual << "; accepted <= " << s.tolerance << ", rejected > "
         << s.reject << ")";
    else if (s.basis != Basis::info)
      os << (s.ok ? " ok" : " FAILED");
    if (s.basis == Basis::evidence || s.basis == Basis::consistency)
      os << " (residual " << s.residual << " vs " << s.tolerance << ")";
    else if (s.basis == Basis::power)
      os << " (miss " << s.residual << " > " << s.tolerance << (s.ok ? "" : " NOT") << " rejected)";
    if (!s.text.empty()) os << ": " << s.text;
    if (s.basis != Basis::evidence) continue;
    const double ratio =
        s.tolerance > 0 ? s.residual / s.tolerance : (s.residual > 0 ? 1e300 : 0.0);
    // A NaN ratio becomes the headline and stays it; else the largest wins.
    const bool take = std::isnan(ratio) ? !std::isnan(worst) : ratio > worst;
    if (take) {
      worst = ratio;
      r.residual = s.residual;
      r.tolerance = s.tolerance;
      r.stderr_ = s.stderr_;
      r.carried_by = s.name;
    }
  }
  std::string why;
  r.verdict = decide_verdict(subs_, &why);
  if (!why.empty()) os << " | verdict failed: " << why;
  r.detail = os.str();
  r.subchecks = subs_;
  return r;
}

void require_evidence(Result& r) {
  if (r.verdict != Verdict::confirmed && r.verdict != Verdict::corrected) return;
  for (const auto& s : r.subchecks)
    if (s.basis == Basis::evidence) return;
  r.verdict = Verdict::failed;
  r.detail += r.subchecks.empty()
                  ? " [no declared sub-checks: the verdict must rest on independent evidence]"
                  : " [only consistency/guard/power sub-checks: no independent evidence]";
}

}  // namespace nhdiff::verify
