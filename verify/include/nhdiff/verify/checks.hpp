#pragma once
// Building a claim's verdict from declared sub-checks (issue #8 item 3).
//
//   Checks c;
//   c.evidence("Christoffel by finite differences", Method::finite_differences,
//              res_fd, tol_fd, "central differences, h = 1e-5: truncation + rounding");
//   c.consistency("P_hor + P_ver = I", res_proj, tol::rounding(n * n, 1.0));
//   c.power("transposed index rejected", miss, 100 * tol_fd, "Γ^k_{ji} for Γ^k_{ij}");
//   c.guard("metric well conditioned", kappa_max < 1e8, "cond(g) ≤ " + ...);
//   return c.result("400 random points, " + ctx.seed_line());
//
// The verdict is what the run decided (decide_verdict, issue 22 item 1),
// never a flag of the claim:
//   confirmed  every `printed` sub-check accepted the paper's printed form,
//              and every evidence, consistency, power and guard sub-check
//              passed;
//   corrected  at least one printed sub-check rejected the printed form, none
//              was inconclusive, and every other sub-check passed (the
//              evidence then supports the derived form);
//   failed     otherwise: a failed sub-check, no `evidence` sub-check ("no
//              independent evidence"), no `printed` sub-check (the paper's
//              statement was not evaluated), or a printed form neither
//              accepted nor rejected.  The headline residual, tolerance and
// stderr are those of the evidence sub-check with the largest
// residual/tolerance ratio (a non-finite one wins); its name becomes
// Result::carried_by and the ledger shows it with its route (Method).
// Each sub-check's line is appended to the detail.
//
// A sub-check's comparison is NaN-safe: a non-finite residual, tolerance or
// stderr fails it (for a power test too: a NaN miss rejects nothing).
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {

class Checks {
 public:
  /// Independent evidence: ok iff residual ≤ tolerance.
  SubCheck& evidence(std::string name, Method method, double residual, double tolerance,
                     std::string text = "");
  SubCheck& evidence(std::string name, Method method, double residual, const tol::Tol& tolerance,
                     std::string text = "");
  /// Independent statistical evidence: |estimate − expected| ≤ k·se + bias.
  SubCheck& evidence_stat(std::string name, Method method, double estimate, double expected,
                          double se, double k, double bias, std::string text = "");
  /// Holds by construction of the code: ok iff residual ≤ tolerance; never
  /// carries the verdict.  `text` should say why it holds by construction.
  SubCheck& consistency(std::string name, double residual, double tolerance, std::string text = "");
  SubCheck& consistency(std::string name, double residual, const tol::Tol& tolerance,
                        std::string text = "");
  /// A wrong alternative that must be rejected: ok iff miss > threshold.
  SubCheck& power(std::string name, double miss, double threshold, std::string text = "");
  /// verify --system: a power test whose alternative cannot be told apart
  /// from the statement on the system under test.  `separation` is the
  /// largest difference, over the sampled points and in the normalisation
  /// of `miss`, between what the statement and the alternative predict,
  /// computed from the independent route (e.g. 2|mu0^-1 beta| for a sign
  /// flip of beta).  When `on_system` is set and the separation is finite
  /// and ≤ threshold, no correct library could reject the alternative there
  /// (beta ≡ 0, say): the sub-check is an info that says so, with the
  /// separation.  Otherwise it is power(name, miss, threshold, text); a
  /// non-finite separation never makes a power test degenerate.  Where the
  /// evidence passes, miss ≈ separation (for prop:pm's tests they are the
  /// same number), so under --system such a test tells the user whether the
  /// claim has power on their system; it is not a further check of the
  /// library, and the verdict rests on the evidence.  The claims' own
  /// populations (on_system false) keep plain power tests.
  SubCheck& power_unless_degenerate(std::string name, double miss, double threshold,
                                    double separation, bool on_system, std::string text = "");
  /// A precondition of the comparison.
  SubCheck& guard(std::string name, bool ok, std::string text = "");
  /// Reported only.
  SubCheck& info(std::string name, std::string text);
  /// The paper's printed form, evaluated: accepted iff residual ≤ accept,
  /// rejected iff residual > reject (reject ≥ accept), inconclusive between.
  SubCheck& printed(std::string name, double residual, double accept, double reject,
                    std::string text = "");
  /// A statistical printed form: the estimate against the printed value;
  /// accepted within the band k·se + bias, rejected beyond reject_bands
  /// bands (default 3, the rule of the power tests).
  SubCheck& printed_stat(std::string name, double estimate, double printed_value, double se,
                         double k, double bias, std::string text = "", double reject_bands = 3.0);
  /// The printed form is the quantity of the evidence sub-check named
  /// `evidence_name` (declared before): the check evaluates the paper's
  /// formula against an independent route.  Its residual and band are that
  /// sub-check's; rejected beyond reject_bands bands.  Throws
  /// std::logic_error when no such evidence sub-check exists.
  SubCheck& printed_as(const std::string& evidence_name, std::string text = "",
                       double reject_bands = 3.0);
  /// Add a prepared sub-check.
  SubCheck& add(SubCheck s);

  const std::vector<SubCheck>& subchecks() const { return subs_; }
  /// True while every sub-check that counts passes.
  bool all_ok() const;

  /// Fold into a Result: `head` first, then one line per sub-check; the
  /// verdict is decide_verdict's.
  Result result(const std::string& head) const;

 private:
  std::vector<SubCheck> subs_;
};

/// The verdict rule (see the top of this header) over a claim's sub-checks;
/// `why` (if given) receives the reason of a `failed`.
Verdict decide_verdict(const std::vector<SubCheck>& subs, std::string* why = nullptr);

/// Verdict rule applied to a finished Result (Registry::run calls it on
/// every check's Result): a confirmed/corrected verdict without an
/// evidence sub-check becomes failed, with a note naming what is missing.
void require_evidence(Result& r);

}  // namespace nhdiff::verify
