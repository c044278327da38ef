#pragma once
// The claim registry.  Every claim of ../shared/CLAIMS.md has an entry in the
// catalogue (id, paper reference, statement); a layer attaches a check to an
// id with add_check().  A check returns its measured residual or estimate
// with the tolerance and how the tolerance was justified; the verdict is one
// of confirmed / corrected / failed (pending while no check exists).
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {
class ChaplyginModel;
class NonholonomicModel;
}  // namespace nhdiff::mechanics

namespace nhdiff::verify {

enum class Kind { identity, statistical };
enum class Verdict { confirmed, corrected, failed, pending };

/// What a sub-check of a claim is worth as evidence (issue #8 item 3).
///   evidence     independent evidence: the two sides are computed by
///                different routes (another formula, an ODE solve, finite
///                differences, Monte Carlo, a closed form, a committed
///                symbolic derivation, quadrature), so a mistake on one side
///                shows as a residual;
///   consistency  holds by construction of the code (a projector built as
///                P and I − P sums to I; a null space computed from the
///                matrix it is tested against): it catches broken code, not
///                a wrong formula, and can never carry a verdict alone;
///   power        a plausible wrong alternative that must be REJECTED
///                (ok when it misses): it shows the check can fail;
///   guard        a precondition of the comparison (ranks, conditioning,
///                enough surviving paths);
///   info         reported, no influence on the verdict;
///   printed      the paper's statement as printed, evaluated: ACCEPTED when
///                its residual is within the acceptance band (`tolerance`),
///                REJECTED when it exceeds the rejection threshold
///                (`reject`), inconclusive in between or when non-finite.
///                The verdict rule (checks.hpp, decide_verdict) reads only
///                these outcomes: confirmed = every printed sub-check
///                accepted, corrected = one rejected (and the evidence for
///                the derived form passes), failed otherwise.
/// A claim is confirmed (or corrected) only if every sub-check other than
/// info passes and at least one `evidence` sub-check exists.
enum class Basis { evidence, consistency, power, guard, info, printed };

/// The independent route of an `evidence` sub-check.
enum class Method {
  none,                ///< (not evidence)
  closed_form,         ///< an exact value derived by hand (documented next to the check)
  other_formula,       ///< the same quantity by a second, independent formula or code path
  finite_differences,  ///< derivatives by differences of the code's functions
  ode,                 ///< an ODE integration (Odeint) against a formula
  monte_carlo,         ///< simulated paths against an expectation
  quadrature,          ///< numerical integration against a formula
  symbolic,            ///< a committed SymPy derivation (verify/symbolic)
  spectral,            ///< a discretised PDE / generator (Kolmogorov tools)
};

const char* to_string(Kind k);
const char* to_string(Verdict v);
const char* to_string(Basis b);
const char* to_string(Method m);

/// One sub-check of a claim: a comparison residual ≤ tolerance (for a
/// power test: residual > tolerance), with its basis and route.
struct SubCheck {
  std::string name;
  Basis basis = Basis::evidence;
  Method method = Method::none;
  double residual = std::numeric_limits<double>::quiet_NaN();
  double tolerance = std::numeric_limits<double>::quiet_NaN();
  double stderr_ = std::numeric_limits<double>::quiet_NaN();
  bool ok = false;
  std::string text;  ///< how it was computed, how the tolerance is justified
  /// printed only: the rejection threshold (residual > reject: rejected;
  /// ok means accepted) and whether the printed form was rejected.
  double reject = std::numeric_limits<double>::quiet_NaN();
  bool rejected = false;
};

/// What a check is given: its own seed (derived from the global --seed and
/// the claim id, so that one claim rerun alone gives the same numbers) and
/// the mode (quick = sized for ctest/CI, full = `make verify`).
/// A user's (or a built-in) system that `verify --system NAME` runs the
/// general claims on: its Chaplygin model at the given parameters.  A
/// general claim's population is then this model alone, at random points of
/// its base (and fibre), instead of the claim's own population.
struct SystemUnderTest {
  std::string name;
  std::shared_ptr<const mechanics::ChaplyginModel> model;
  /// The same system on TQ (D = ker A), for the claims about C and Ω on C;
  /// empty where the entry has none (those claims then do not apply).
  std::shared_ptr<const mechanics::NonholonomicModel> nh_model;
  /// The declared topology of the base chart: periods[i] > 0 for a periodic
  /// coordinate (drawn from [0, period)), 0 for a line (drawn from
  /// [−box, box]); empty: every coordinate a line.  The claims' own
  /// populations use their own boxes.
  std::vector<double> periods;
  double box = 1.0;
  /// A random point of the base by the declared topology.
  VecX random_base_point(std::mt19937_64& rng) const;
  /// A random fibre point (group coordinates) in [−box, box]^k.
  VecX random_fibre_point(std::mt19937_64& rng) const;
  /// The base is the torus (R/2πZ)^m.
  bool base_is_standard_torus() const;
};

struct Context {
  std::uint64_t seed = 0;
  bool quick = false;
  /// Set by `verify --system`: the population of a general claim.
  const SystemUnderTest* system = nullptr;
  /// A generator seeded with this claim's seed.
  std::mt19937_64 rng() const { return std::mt19937_64(seed); }
  /// "seed N, quick mode" / "seed N, full mode" for claim details.
  std::string seed_line() const {
    return "seed " + std::to_string(seed) + (quick ? ", quick mode" : ", full mode");
  }
};

/// Result of one check.  residual: max |printed − computed| (identity) or
/// |estimate − expected| (statistical); tolerance: the bound it is compared
/// with; stderr_: standard error of a Monte Carlo estimate (NaN for
/// identities → JSON null); detail: sample counts, seeds, how the tolerance
/// was derived, which mode's counts were used.
struct Result {
  Verdict verdict = Verdict::failed;
  double residual = std::numeric_limits<double>::quiet_NaN();
  double tolerance = std::numeric_limits<double>::quiet_NaN();
  double stderr_ = std::numeric_limits<double>::quiet_NaN();
  std::string detail;
  /// The sub-checks the verdict rests on (checks.hpp builds them); the
  /// headline residual/tolerance are those of `carried_by`, the evidence
  /// sub-check with the largest residual/tolerance ratio.
  std::vector<SubCheck> subchecks;
  std::string carried_by;
  /// verify --system: non-empty when the claim does not apply to the system
  /// under test (the reason: group not abelian, ...); the verdict is then
  /// not a finding.
  std::string not_applicable;
};

/// Thrown by a general claim's check when the system under test is outside
/// the claim's hypotheses (Registry::run turns it into Result::not_applicable).
class NotApplicable : public std::runtime_error {
 public:
  explicit NotApplicable(const std::string& why) : std::runtime_error(why) {}
};

/// An erratum: what the paper prints, what is right, and the evidence.
struct Erratum {
  std::string printed;
  std::string correct;
  std::string evidence;
};

using CheckFn = std::function<Result(const Context&)>;

struct Claim {
  std::string id;
  std::string ref;        // section / equation of the paper
  std::string statement;  // one line, our words
  Kind kind = Kind::identity;
  CheckFn check;  // empty → pending
  std::optional<Erratum> erratum;
  std::string where;  // source file of the check
  /// The statement holds for every Chaplygin system (issue 23 item 4) ...
  bool general = false;
  /// ... and the check takes its population from Context::system when set
  /// (verify --system); a general claim without it is listed as such.
  bool takes_system = false;
  /// A general claim that does not take a system: why not (what its check
  /// needs that a system under test does not give); shown by verify --system.
  std::string not_on_system = {};
};

class Registry {
 public:
  /// The registry with the whole catalogue and every layer's checks.
  static Registry& instance();

  /// Attach a check to a catalogue id; throws if the id is unknown or
  /// already has one.  `where` names the file that implements the check.
  void add_check(const std::string& id, Kind kind, CheckFn fn, const std::string& where,
                 std::optional<Erratum> erratum = std::nullopt);

  const std::vector<Claim>& claims() const { return claims_; }
  const Claim* find(const std::string& id) const;

  /// Seed of claim `id` under global seed `global`.
  static std::uint64_t claim_seed(std::uint64_t global, const std::string& id);

  /// Run one claim; exceptions become a `failed` verdict with the message.
  /// With `system`, the claim's population is that system (general claims
  /// only: std::logic_error otherwise).
  Result run(const Claim& c, std::uint64_t global_seed, bool quick,
             const SystemUnderTest* system = nullptr) const;

  /// Declare that claim `id`'s statement holds for every Chaplygin system
  /// and, with `takes_system`, that its check runs on the system given in
  /// Context::system (throws if the id has no check).
  /// `why_not`: with takes_system = false, what the check needs that a
  /// system under test does not give (verify --system prints it).
  void mark_general(const std::string& id, bool takes_system = true, std::string why_not = "");

  void add_catalogue_entry(const std::string& id, const std::string& ref,
                           const std::string& statement);

 private:
  std::vector<Claim> claims_;
};

/// verify --system: why claim `c` is not run on a system under test, or ""
/// when it is (a general claim whose check takes a system).  The one rule of
/// the command line and of Python's nhdiff.verify(system=...).
std::string not_run_on_system_reason(const Claim& c);

/// The system under test `name` from its model at `params`; InputError
/// naming the system when it has no Chaplygin model.
struct SystemModelSource {
  std::string name;
  std::shared_ptr<const mechanics::ChaplyginModel> model;  ///< empty: no model
  std::vector<double> periods;                             ///< SystemInfo::base_topology.periods
  double box = 1.0;                                        ///< SystemInfo::base_topology.box
  std::shared_ptr<const mechanics::NonholonomicModel> nh_model = {};  ///< SystemInfo::nh_model
};
SystemUnderTest system_under_test(const SystemModelSource& s);

/// Helper for identity checks: confirmed if residual ≤ tolerance.
Result identity_result(double residual, double tolerance, std::string detail,
                       bool corrected = false);

/// Helper for statistical checks: |estimate − expected| ≤ k·stderr + bias.
Result statistical_result(double estimate, double expected, double stderr_, double k,
                          double bias_budget, std::string detail, bool corrected = false);

}  // namespace nhdiff::verify
