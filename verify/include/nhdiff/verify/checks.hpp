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
// The verdict: failed if any sub-check other than `info` fails, and failed
// ("no independent evidence") if no `evidence` sub-check exists, however
// small the consistency residuals are.  The headline residual, tolerance and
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
  /// A precondition of the comparison.
  SubCheck& guard(std::string name, bool ok, std::string text = "");
  /// Reported only.
  SubCheck& info(std::string name, std::string text);
  /// Add a prepared sub-check.
  SubCheck& add(SubCheck s);

  const std::vector<SubCheck>& subchecks() const { return subs_; }
  /// True while every sub-check that counts passes.
  bool all_ok() const;

  /// Fold into a Result: `head` first, then one line per sub-check.
  /// `corrected` = the paper's printed form is wrong and an erratum exists.
  Result result(const std::string& head, bool corrected = false) const;

 private:
  std::vector<SubCheck> subs_;
};

/// Verdict rule applied to a finished Result (Registry::run calls it on
/// every check's Result): a confirmed/corrected verdict without an
/// evidence sub-check becomes failed, with a note naming what is missing.
void require_evidence(Result& r);

}  // namespace nhdiff::verify
