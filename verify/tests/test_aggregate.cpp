// The NaN-safe sample streams (aggregate.hpp) and Eigen reductions
// (eigen_reduce.hpp), the registry's finiteness rules, and the fault
// injection: armed, one claim of every claims_*.cpp
// file must be failed with a detail naming the non-finite sample; unarmed,
// the same claim is not failed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <string>

#include <Eigen/Dense>

#include "../src/eigen_reduce.hpp"  // private to verify/, tested here
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"

using namespace nhdiff::verify;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Disarms the injection (and NHDIFF_INJECT_NAN) whatever a test does.
struct NoInjection : ::testing::Test {
  void SetUp() override {
    unsetenv("NHDIFF_INJECT_NAN");
    unsetenv("NHDIFF_INJECT_NAN_AT");
    nhdiff::verify::testing::clear_injection();
  }
  void TearDown() override { SetUp(); }
};
}  // namespace

// ------------------------------------------------------------ the streams

TEST(Extremum, FiniteSamplesGiveTheHandKeptExtremum) {
  auto mx = Extremum::max("r");
  auto mn = Extremum::min("g", 1e300);
  const double xs[] = {0.5, 3.0, -1.0, 3.0, 2.0};
  double hmax = 0, hmin = 1e300;
  for (double x : xs) {
    mx.add(x);
    mn.add(x);
    hmax = std::max(hmax, x);
    hmin = std::min(hmin, x);
  }
  EXPECT_EQ(mx.value(), hmax);
  EXPECT_EQ(mn.value(), hmin);
  EXPECT_EQ(mx.where(), 1);  // the first of the equal maxima
  EXPECT_EQ(mn.where(), 2);
  EXPECT_EQ(mx.count(), 5);
  EXPECT_TRUE(mx.all_finite());
  EXPECT_EQ(mx.note(), "");
  // No samples: the initial value.
  EXPECT_EQ(Extremum::max("e").value(), 0.0);
  EXPECT_EQ(Extremum::min("e", 1e300).value(), 1e300);
  EXPECT_EQ(Extremum::max("e").where(), -1);
}

TEST(Extremum, NanAfterFiniteValuesSticks) {
  auto e = Extremum::max("Christoffel residual");
  e.add(1.0);
  e.add(2.0);
  e.add(kNaN);
  e.add(3.0);  // a later finite sample must not hide the NaN
  EXPECT_TRUE(std::isnan(e.value()));
  EXPECT_TRUE(std::isnan(static_cast<double>(e)));
  EXPECT_EQ(e.finite_value(), 3.0);
  EXPECT_EQ(e.nonfinite(), 1);
  EXPECT_EQ(e.first_nonfinite(), 2);
  EXPECT_EQ(e.where(), 2);
  EXPECT_EQ(e.note(), "1 of 4 samples of 'Christoffel residual' non-finite (first at sample 2)");
  // What a check does with it fails.
  EXPECT_EQ(identity_result(e, 1e-12, "").verdict, Verdict::failed);
}

TEST(Extremum, NanFirst) {
  auto e = Extremum::max("r");
  e.add(kNaN);
  e.add(0.0);
  e.add(kNaN);
  EXPECT_TRUE(std::isnan(e.value()));
  EXPECT_EQ(e.first_nonfinite(), 0);
  EXPECT_EQ(e.note(), "2 of 3 samples of 'r' non-finite (first at sample 0)");
}

TEST(Extremum, InfinityIsNonFinite) {
  auto e = Extremum::max("r");
  e.add(1.0);
  e.add(kInf);
  EXPECT_TRUE(std::isnan(e.value()));
  EXPECT_EQ(e.nonfinite(), 1);
  auto m = Extremum::min("g");
  m.add(-kInf);
  EXPECT_TRUE(std::isnan(m.value()));
}

TEST(Extremum, MinGuardWithNanFailsTheGuard) {
  // The pattern of e:xi_i: a rank guard `min_sv > 1e-3` on the smallest
  // singular value.  std::min(1e300, NaN) is 1e300 and passed the guard.
  auto min_sv = Extremum::min("smallest singular value", 1e300);
  min_sv.add(kNaN);
  EXPECT_FALSE(min_sv > 1e-3);
  min_sv.add(0.5);
  EXPECT_FALSE(min_sv > 1e-3);
  EXPECT_EQ(min_sv.finite_value(), 0.5);
}

TEST(Extremum, CallerIndexIsReported) {
  auto e = Extremum::max("r");
  e.add(1.0, 10);
  e.add(kNaN, 17);
  EXPECT_EQ(e.first_nonfinite(), 17);
  EXPECT_TRUE(contains(e.note(), "first at sample 17"));
}

TEST(Welford, MatchesTheUpdateAndPropagatesNan) {
  Welford w("m");
  const double xs[] = {1.0, 2.0, 4.0, 8.0};
  long n = 0;
  double mean = 0, m2 = 0;
  for (double x : xs) {
    w.add(x);
    ++n;
    const double d = x - mean;
    mean += d / double(n);
    m2 += d * (x - mean);
  }
  EXPECT_EQ(w.mean, mean);
  EXPECT_EQ(w.var(), m2 / 3.0);
  EXPECT_EQ(w.se(), std::sqrt(m2 / 3.0 / 4.0));
  w.add(kNaN);
  w.add(1.0);
  EXPECT_TRUE(std::isnan(w.mean));
  EXPECT_TRUE(std::isnan(w.se()));
  EXPECT_EQ(w.note(), "1 of 6 samples of 'm' non-finite (first at sample 4)");
}

TEST(Moments, MeanAndStderrAsTheClaimsFormThem) {
  Moments a("s");
  const double xs[] = {1.0, 2.0, 4.0};
  for (double x : xs) a.add(x);
  double m, se;
  a.mean_se(3, m, se);
  const double s1 = 7.0, s2 = 21.0;
  EXPECT_EQ(m, s1 / 3);
  EXPECT_EQ(se, std::sqrt(std::max(0.0, (s2 - 3 * m * m) / 2) / 3));
  a.add(kNaN);
  a.mean_se(4, m, se);
  EXPECT_TRUE(std::isnan(m));
  EXPECT_TRUE(std::isnan(se));  // std::max(0.0, NaN) would have made it 0
  EXPECT_EQ(a.nonfinite(), 1);
}

TEST(Aggregate, CombinatorsKeepNan) {
  EXPECT_EQ(max_of({1.0, 3.0, 2.0}), 3.0);
  EXPECT_EQ(min_of({1.0, 3.0, -2.0}), -2.0);
  EXPECT_TRUE(std::isnan(max_of({1.0, kNaN})));
  EXPECT_TRUE(std::isnan(max_of({kNaN, 1.0})));
  EXPECT_TRUE(std::isnan(min_of({0.0, kNaN})));
  EXPECT_EQ(clamp_nonneg(-1.0), 0.0);
  EXPECT_EQ(clamp_nonneg(2.0), 2.0);
  EXPECT_TRUE(std::isnan(clamp_nonneg(kNaN)));
  FiniteCheck c("y");
  EXPECT_EQ(c.pass(1.5), 1.5);
  c.pass(kInf);
  EXPECT_EQ(c.nonfinite(), 1);
}

// ------------------------------------------------------ registry helpers

TEST(RegistryFiniteness, IdentityResultNamesTheNonFiniteArgument) {
  Result r = identity_result(kNaN, 1.0, "d");
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "non-finite residual")) << r.detail;
  r = identity_result(0.0, kNaN, "d");
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "tolerance")) << r.detail;
  r = identity_result(0.0, kInf, "d");  // an infinite tolerance confirms nothing
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_EQ(identity_result(kNaN, 1.0, "", /*corrected=*/true).verdict, Verdict::failed);
  EXPECT_EQ(identity_result(0.5, 1.0, "d").verdict, Verdict::confirmed);
  EXPECT_EQ(identity_result(0.5, 1.0, "d").detail, "d");
}

TEST(RegistryFiniteness, StatisticalResultNamesTheNonFiniteArgument) {
  struct Case {
    double est, expected, se, k, bias;
    const char* name;
  } cases[] = {{kNaN, 1.0, 0.1, 3, 0, "estimate"},     {1.0, kNaN, 0.1, 3, 0, "expected value"},
               {1.0, 1.0, kNaN, 3, 0, "stderr"},       {1.0, 1.0, kInf, 3, 0, "stderr"},
               {1.0, 1.0, 0.1, kNaN, 0, "k"},          {1.0, 1.0, 0.1, 3, kNaN, "bias budget"},
               {1.0, 1.0, 0.1, 3, kInf, "bias budget"}};
  for (const auto& c : cases) {
    Result r = statistical_result(c.est, c.expected, c.se, c.k, c.bias, "d");
    EXPECT_EQ(r.verdict, Verdict::failed) << c.name;
    EXPECT_TRUE(contains(r.detail, c.name)) << c.name << ": " << r.detail;
  }
  EXPECT_EQ(statistical_result(1.0, 1.02, 0.01, 3, 0.0, "").verdict, Verdict::confirmed);
}

TEST_F(NoInjection, RunFailsNonFiniteHeadlineNumbers) {
  Registry reg;
  for (const char* id : {"res", "tol", "se_stat", "se_id", "se_id_inf"})
    reg.add_catalogue_entry(id, "ref", "statement");
  auto confirmed = [](double res, double tol, double se) {
    return [=](const Context&) {
      Result r;
      r.verdict = Verdict::confirmed;
      r.residual = res;
      r.tolerance = tol;
      r.stderr_ = se;
      SubCheck ev;  // the verdict needs a declared evidence sub-check
      ev.name = "e";
      ev.basis = Basis::evidence;
      ev.method = Method::closed_form;
      ev.ok = true;
      r.subchecks.push_back(ev);
      SubCheck pr;  // and a printed form the run accepted
      pr.name = "printed";
      pr.basis = Basis::printed;
      pr.residual = 0;
      pr.tolerance = 1;
      pr.reject = 3;
      pr.ok = true;
      r.subchecks.push_back(pr);
      return r;
    };
  };
  reg.add_check("res", Kind::identity, confirmed(kNaN, 1, kNaN), __FILE__);
  reg.add_check("tol", Kind::identity, confirmed(0, kNaN, kNaN), __FILE__);
  reg.add_check("se_stat", Kind::statistical, confirmed(0, 1, kNaN), __FILE__);
  reg.add_check("se_id", Kind::identity, confirmed(0, 1, kNaN), __FILE__);
  reg.add_check("se_id_inf", Kind::identity, confirmed(0, 1, kInf), __FILE__);
  Result r = reg.run(*reg.find("res"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "non-finite residual")) << r.detail;
  r = reg.run(*reg.find("tol"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "tolerance")) << r.detail;
  r = reg.run(*reg.find("se_stat"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "stderr")) << r.detail;
  // An identity has no standard error: NaN is its "none".
  EXPECT_EQ(reg.run(*reg.find("se_id"), 0, true).verdict, Verdict::confirmed);
  EXPECT_EQ(reg.run(*reg.find("se_id_inf"), 0, true).verdict, Verdict::failed);
}

TEST_F(NoInjection, RunFailsAClaimWhoseStreamSawNanEvenIfTheCheckIgnoresIt) {
  Registry reg;
  reg.add_catalogue_entry("x", "ref", "statement");
  reg.add_check(
      "x", Kind::identity,
      [](const Context&) {
        auto e = Extremum::max("Christoffel residual");
        for (int i = 0; i < 400; ++i) e.add(i == 17 || i == 30 ? kNaN : 1e-14);
        // A check that reads only the finite part (or loses the
        // NaN later) is still failed by the run.
        Checks c;
        c.evidence("residual", Method::closed_form, e.finite_value(), 1e-12);
        return c.result("detail");
      },
      __FILE__);
  Result r = reg.run(*reg.find("x"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(
      r.detail, "2 of 400 samples of 'Christoffel residual' non-finite (first at sample 17)"))
      << r.detail;
}

// ------------------------------------------------------- fault injection

namespace {
Result one_stream_check(const Context&) {
  auto e = Extremum::max("residual");
  Welford w("mean");
  for (int i = 0; i < 10; ++i) {
    e.add(1e-14);
    w.add(1.0);
  }
  Checks c;
  c.evidence("residual", Method::closed_form, e, 1e-12);
  c.printed_as("residual");
  return c.result("");
}
}  // namespace

TEST_F(NoInjection, InjectionReachesEveryStreamOfTheArmedClaimOnly) {
  Registry reg;
  reg.add_catalogue_entry("a:1", "ref", "statement");
  reg.add_catalogue_entry("b:1", "ref", "statement");
  reg.add_check("a:1", Kind::identity, one_stream_check, __FILE__);
  reg.add_check("b:1", Kind::identity, one_stream_check, __FILE__);
  EXPECT_EQ(reg.run(*reg.find("a:1"), 0, true).verdict, Verdict::confirmed);
  nhdiff::verify::testing::inject_nan("^a:", 3);
  EXPECT_TRUE(nhdiff::verify::testing::injection_armed_for("a:1"));
  EXPECT_FALSE(nhdiff::verify::testing::injection_armed_for("b:1"));
  Result r = reg.run(*reg.find("a:1"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "1 of 10 samples of 'residual' non-finite (first at sample 3)"))
      << r.detail;
  EXPECT_TRUE(contains(r.detail, "1 of 10 samples of 'mean' non-finite (first at sample 3)"))
      << r.detail;
  EXPECT_EQ(reg.run(*reg.find("b:1"), 0, true).verdict, Verdict::confirmed);
  // Outside a claim run the injection does nothing.
  auto e = Extremum::max("outside");
  e.add(1.0);
  EXPECT_TRUE(e.all_finite());
  nhdiff::verify::testing::clear_injection();
  EXPECT_EQ(reg.run(*reg.find("a:1"), 0, true).verdict, Verdict::confirmed);
}

TEST_F(NoInjection, InjectionByEnvironment) {
  Registry reg;
  reg.add_catalogue_entry("a:1", "ref", "statement");
  reg.add_check("a:1", Kind::identity, one_stream_check, __FILE__);
  setenv("NHDIFF_INJECT_NAN", "^a:1$", 1);
  Result r = reg.run(*reg.find("a:1"), 0, true);
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_TRUE(contains(r.detail, "(first at sample 0)")) << r.detail;
  setenv("NHDIFF_INJECT_NAN_AT", "9", 1);
  r = reg.run(*reg.find("a:1"), 0, true);
  EXPECT_TRUE(contains(r.detail, "(first at sample 9)")) << r.detail;
  setenv("NHDIFF_INJECT_NAN", "(", 1);  // not a regex: arms nothing
  EXPECT_EQ(reg.run(*reg.find("a:1"), 0, true).verdict, Verdict::confirmed);
}

// One claim of every claims_*.cpp file, quick mode, with the CLI's default
// seed: the fastest of each file (times of `nhdiff verify --quick`).  The
// unarmed run is repeated here only for claims that take well under a
// second; the slow ones (a single claim in their file, or the cheapest one)
// run unarmed anyway as their own ctest entry (claim:<id>), so repeating
// that would only double the time.
struct Family {
  const char* file;
  const char* id;
  bool unarmed_too;
};
// Shown by gtest (and in the ctest names) instead of the bytes.
void PrintTo(const Family& f, std::ostream* os) { *os << f.id; }

class ClaimFamily : public NoInjection, public ::testing::WithParamInterface<Family> {};

TEST_P(ClaimFamily, InjectedNanFailsTheClaimAndUnarmedItDoesNot) {
  const std::uint64_t seed = 20260101;  // nhdiff verify's default --seed
  const Registry& reg = Registry::instance();
  const Claim* c = reg.find(GetParam().id);
  ASSERT_NE(c, nullptr) << GetParam().id;
  ASSERT_TRUE(c->check) << GetParam().id;
  EXPECT_NE(c->where.find(GetParam().file), std::string::npos) << c->where;
  std::string exact = "^";
  for (char ch : std::string(GetParam().id)) {
    if (std::string("\\^$.|?*+()[]{}").find(ch) != std::string::npos) exact += '\\';
    exact += ch;
  }
  exact += "$";
  nhdiff::verify::testing::inject_nan(exact);
  const Result armed = reg.run(*c, seed, /*quick=*/true);
  nhdiff::verify::testing::clear_injection();
  EXPECT_EQ(armed.verdict, Verdict::failed) << armed.detail;
  EXPECT_TRUE(contains(armed.detail, "non-finite (first at sample 0)")) << armed.detail;
  if (!GetParam().unarmed_too) return;
  const Result plain = reg.run(*c, seed, /*quick=*/true);
  EXPECT_NE(plain.verdict, Verdict::failed) << plain.detail;
  EXPECT_FALSE(contains(plain.detail, "non-finite")) << plain.detail;
}

INSTANTIATE_TEST_SUITE_P(
    OnePerFile, ClaimFamily,
    ::testing::Values(Family{"claims_chaplygin_diffusion.cpp", "e:AM", true},
                      Family{"claims_constrained.cpp", "e:nabla-nh", true},
                      Family{"claims_geometry.cpp", "sigma_volume", true},
                      Family{"claims_geometry_frame.cpp", "e:hor-om-coord", true},
                      Family{"claims_geometry_sasaki.cpp", "sasaki_metric", true},
                      Family{"claims_kolmogorov.cpp", "epr", false},
                      Family{"claims_mechanics.cpp", "e:xi_i", true},
                      Family{"claims_mechanics_examples.cpp", "e:sb_cbm", true},
                      Family{"claims_mechanics_nh.cpp", "e:C", true},
                      Family{"claims_mot_pg.cpp", "e:mot-PG", false},
                      Family{"claims_robot_drift.cpp", "sec5:robot-backward-drift", false},
                      Family{"claims_sg_frame.cpp", "e:SL", false},
                      Family{"claims_snakeboard.cpp", "e:E[g]", true},
                      Family{"claims_sg_group.cpp", "e:mot-G", false},
                      Family{"claims_sg_reconstruction.cpp", "e:re", true},
                      Family{"claims_sg_reduction.cpp", "prop:S-equiv", true},
                      Family{"claims_stochastic.cpp", "e:A-thm", false},
                      Family{"claims_wheels_mean.cpp", "e:A^u", false}),
    [](const ::testing::TestParamInfo<Family>& info) {
      std::string s;
      for (char ch : std::string(info.param.id))
        s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      return s;
    });

// ------------------------------------------- Eigen reductions (private)

TEST(EigenReduce, KeepNanWhereMaxCoeffDropsIt) {
  for (int n : {3, 4, 8, 17})
    for (int pos = 0; pos < n; ++pos) {
      Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, -2.0, 1.0);
      EXPECT_EQ(max_abs(v), v.cwiseAbs().maxCoeff());
      EXPECT_EQ(max_coeff(v), v.maxCoeff());
      EXPECT_EQ(min_coeff(v), v.minCoeff());
      v(pos) = kNaN;
      EXPECT_TRUE(std::isnan(max_abs(v))) << n << " " << pos;
      EXPECT_TRUE(std::isnan(max_coeff(v)));
      EXPECT_TRUE(std::isnan(min_coeff(v)));
      v(pos) = kInf;
      EXPECT_TRUE(std::isnan(max_abs(v)));
    }
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_EQ(max_abs(A * A - 2 * A), 1.0);
}
