#pragma once
// GoogleTest/GoogleMock matchers for checking a user's own geometry and
// integrators with the tools nhdiff's claims use (target nhdiff::testing;
// the other targets never need GoogleTest).
//
//   #include "nhdiff/testing/matchers.hpp"
//   using namespace nhdiff::testing;
//   auto pts = random_points(3, 20, /*seed*/ 7);           // 20 points in [-1, 1]^3
//   auto levi_civita = [&](const nhdiff::VecX& q) { return nhdiff::geometry::christoffel(g, q); };
//   EXPECT_THAT(levi_civita, IsTorsionFree(pts));
//   EXPECT_THAT(levi_civita, IsMetricCompatibleWith(g, pts));
//   EXPECT_THAT(nhdiff::stochastic::strong_order(sys, *scheme, x0, exact, o), HasStrongOrder(1.0));
//   EXPECT_THAT(Estimate{mean, se}, IsWithinKSigmaOf(0.25, 4.0, bias));
//
// Each matcher compares through an independent route and a tolerance of
// the policy in nhdiff/verify/tolerance.hpp, and explains a failure with the
// worst point and the numbers:
//   IsMetricCompatibleWith(g, points)  ∂_k g_ij = Γ^l_ki g_lj + Γ^l_kj g_il, with
//       ∂g by central differences of the user's metric (step h and 2h; the
//       measured Richardson difference is the truncation estimate, plus
//       rounding |g| ε / h; tolerance kSafety × that), so it is independent
//       of the automatic differentiation the library's Γ uses;
//   IsTorsionFree(points)              Γ^i_jk = Γ^i_kj to rounding of |Γ|;
//   HasStrongOrder(p [, rule])         stochastic::order_consistent on an OrderEstimate;
//   IsWithinKSigmaOf(x, k, bias)       |mean − x| ≤ k·se + bias, se finite and > 0.
// A connection is any callable q ↦ Tensor3<double> with C(q)(i, j, k) = Γ^i_jk
// (∇_{∂_j} ∂_k = Γ^i_jk ∂_i, docs/conventions.md).  NaN anywhere fails.
#include <gmock/gmock.h>

#include <cmath>
#include <cstdint>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/geometry/tensor.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/verify/finite_difference.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::stochastic {
/// Readable failure messages (GoogleTest's PrintTo, found by ADL).
inline void PrintTo(const OrderEstimate& e, std::ostream* os) {
  *os << "order " << e.order << " in [" << e.lo << ", " << e.hi << "]";
}
}  // namespace nhdiff::stochastic

namespace nhdiff::testing {

/// `count` points uniform in center + [−radius, radius]^n from seed.
inline std::vector<VecX> random_points(int n, int count, std::uint64_t seed, double radius = 1.0,
                                       const VecX& center = VecX()) {
  std::mt19937_64 rng(seed);
  std::vector<VecX> pts;
  pts.reserve(count);
  for (int i = 0; i < count; ++i) pts.push_back(geometry::random_point(n, rng, radius, center));
  return pts;
}

/// A Monte Carlo estimate with its standard error.
struct Estimate {
  double mean = 0, se = 0;
};

inline void PrintTo(const Estimate& e, std::ostream* os) { *os << e.mean << " +- " << e.se; }

namespace detail {
inline bool finite(const Tensor3<double>& T) {
  const int n = T.dim();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        if (!std::isfinite(T(i, j, k))) return false;
  return true;
}
inline double max_abs(const Tensor3<double>& T) {
  double m = 0;
  const int n = T.dim();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) m = std::fabs(T(i, j, k)) > m ? std::fabs(T(i, j, k)) : m;
  return m;
}
inline std::string point(const VecX& q) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q(i);
  os << ")";
  return os.str();
}
}  // namespace detail

class TorsionFreeMatcher {
 public:
  using is_gtest_matcher = void;
  explicit TorsionFreeMatcher(std::vector<VecX> pts) : pts_(std::move(pts)) {}
  template <class Connection>
  bool MatchAndExplain(const Connection& conn, ::testing::MatchResultListener* os) const {
    for (const VecX& q : pts_) {
      const Tensor3<double> G = conn(q);
      if (!detail::finite(G)) {
        *os << "non-finite Christoffel symbol at q = " << detail::point(q);
        return false;
      }
      const int n = G.dim();
      // Γ^i_jk − Γ^i_kj is a difference of two stored numbers: exact for a
      // symmetric formula, so the bound is rounding of |Γ| (n ops of size |Γ|).
      const auto t = verify::tol::rounding(n, 1.0 + detail::max_abs(G));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = j + 1; k < n; ++k)
            if (!(std::fabs(G(i, j, k) - G(i, k, j)) <= t.value)) {
              *os << "torsion T^" << i << "_" << j << k << " = " << G(i, j, k) - G(i, k, j)
                  << " at q = " << detail::point(q) << " (tolerance " << t.text() << ")";
              return false;
            }
    }
    return !pts_.empty();
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is torsion-free at " << pts_.size() << " points";
  }
  void DescribeNegationTo(std::ostream* os) const { *os << "has torsion at some point"; }

 private:
  std::vector<VecX> pts_;
};

template <class Metric>
class MetricCompatibleMatcher {
 public:
  using is_gtest_matcher = void;
  MetricCompatibleMatcher(Metric g, std::vector<VecX> pts, double h)
      : g_(std::move(g)), pts_(std::move(pts)), h_(h) {}
  template <class Connection>
  bool MatchAndExplain(const Connection& conn, ::testing::MatchResultListener* os) const {
    if (pts_.empty()) {
      *os << "no points";
      return false;
    }
    for (const VecX& q : pts_) {
      const int n = static_cast<int>(q.size());
      const MatX g = g_(q);
      const Tensor3<double> G = conn(q);
      if (!g.allFinite() || !detail::finite(G)) {
        *os << "non-finite metric or connection at q = " << detail::point(q);
        return false;
      }
      const verify::MetricDerivatives D =
          verify::metric_derivatives_fd([&](const VecX& p) { return MatX(g_(p)); }, q, h_);
      for (int k = 0; k < n; ++k) {
        const MatX& d1 = D.at_h[k];
        const MatX& d2 = D.at_2h[k];
        // (4 d1 − d2)/3 cancels the h² term; |d1 − d2| estimates the
        // truncation of d1 (3/4 of it, taken whole).
        const MatX dg = (4 * d1 - d2) / 3.0;
        const double trunc = (d1 - d2).cwiseAbs().maxCoeff();
        const double scale = 1.0 + g.cwiseAbs().maxCoeff();
        const double conn_round =
            verify::tol::rounding(2 * n, scale * (1.0 + detail::max_abs(G))).value;
        const double tolv =
            verify::tol::kSafety * (trunc + scale * verify::tol::kEps / h_) + conn_round;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            double rhs = 0;
            for (int l = 0; l < n; ++l) rhs += G(l, k, i) * g(l, j) + G(l, k, j) * g(i, l);
            const double r = std::fabs(dg(i, j) - rhs);
            if (!(r <= tolv)) {
              *os << "(nabla_" << k << " g)_" << i << j << " = " << dg(i, j) - rhs
                  << " at q = " << detail::point(q) << " (tolerance " << tolv
                  << ": 10 x (measured finite-difference truncation " << trunc
                  << " + rounding |g| eps / h) + rounding of the contraction)";
              return false;
            }
          }
      }
    }
    return true;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is compatible with the metric at " << pts_.size() << " points (nabla g = 0)";
  }
  void DescribeNegationTo(std::ostream* os) const { *os << "is not compatible with the metric"; }

 private:
  Metric g_;
  std::vector<VecX> pts_;
  double h_;
};

class StrongOrderMatcher {
 public:
  using is_gtest_matcher = void;
  StrongOrderMatcher(double p, stochastic::OrderRule rule) : p_(p), rule_(rule) {}
  bool MatchAndExplain(const stochastic::OrderEstimate& e,
                       ::testing::MatchResultListener* os) const {
    std::string why;
    const bool ok = stochastic::order_consistent(e, p_, rule_, &why);
    *os << "measured order " << e.order << ", " << e.confidence * 100 << "% interval [" << e.lo
        << ", " << e.hi << "] (" << e.note << ")";
    if (!ok) *os << ": " << why;
    return ok;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "has strong order " << p_ << " (interval +- " << rule_.allowance
        << " contains it, width <= " << rule_.max_width << ")";
  }
  void DescribeNegationTo(std::ostream* os) const { *os << "does not have strong order " << p_; }

 private:
  double p_;
  stochastic::OrderRule rule_;
};

class KSigmaMatcher {
 public:
  using is_gtest_matcher = void;
  KSigmaMatcher(double expected, double k, double bias) : x_(expected), k_(k), bias_(bias) {}
  bool MatchAndExplain(const Estimate& e, ::testing::MatchResultListener* os) const {
    const double miss = std::fabs(e.mean - x_), tolv = k_ * e.se + bias_;
    *os << "estimate " << e.mean << " +- " << e.se << ", misses " << x_ << " by " << miss << " vs "
        << k_ << " se + bias " << bias_ << " = " << tolv;
    return std::isfinite(e.se) && e.se > 0 && std::isfinite(miss) && std::isfinite(tolv) &&
           miss <= tolv;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is within " << k_ << " standard errors (+ bias " << bias_ << ") of " << x_;
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "is not within " << k_ << " se of " << x_;
  }

 private:
  double x_, k_, bias_;
};

inline TorsionFreeMatcher IsTorsionFree(std::vector<VecX> points) {
  return TorsionFreeMatcher(std::move(points));
}
/// g: the metric as a callable q ↦ MatX (e.g. a geometry Metric: g(q) with
/// VecX), evaluated at q ± h e_k and q ± 2h e_k.
template <class Metric>
MetricCompatibleMatcher<Metric> IsMetricCompatibleWith(Metric g, std::vector<VecX> points,
                                                       double h = 1e-3) {
  return MetricCompatibleMatcher<Metric>(std::move(g), std::move(points), h);
}
inline StrongOrderMatcher HasStrongOrder(double p, stochastic::OrderRule rule = {}) {
  return StrongOrderMatcher(p, rule);
}
inline KSigmaMatcher IsWithinKSigmaOf(double expected, double k = verify::tol::kSigma,
                                      double bias = 0.0) {
  return KSigmaMatcher(expected, k, bias);
}

}  // namespace nhdiff::testing
