// Coupled runs on the batch engine (batch_coupled.hpp): one member is
// run_batch_ensemble bitwise; a coarsened member steps with the summed
// increments (ΔW, and ΔZ for srk15) of the fine path; the fine − coarse
// difference has its exact expectation and a standard error far below the
// marginal one; path integrals see the step's increments; joint stopping,
// per-path starts, thread invariance and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "nhdiff/stochastic/batch_coupled.hpp"
#include "workloads.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

/// dX = μX dt + σX dW (Itô): Euler–Maruyama has E X_n = x0 (1 + μh)^n exactly.
struct ItoGbm {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::ito;
  double mu = 0.8, sigma = 0.3;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(mu * x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(sigma * x(0));
  }
};

/// (W, ∫W dt) with a non-linear drift in a third coordinate, so that srk15's
/// area term matters: dx1 = dW, dx2 = x1 dt, dx3 = sin(x1) dt (Itô, additive).
struct AreaModel {
  static constexpr int dim = 3;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 3, 1> drift(const T&, const Eigen::Matrix<S, 3, 1>& x) const {
    using std::sin;
    return Eigen::Matrix<S, 3, 1>(S(0.0), x(0), sin(x(0)));
  }
  template <class S, class T>
  Eigen::Matrix<S, 3, 1> noise(const T&, const Eigen::Matrix<S, 3, 1>&) const {
    return Eigen::Matrix<S, 3, 1>(S(1.0), S(0.0), S(0.0));
  }
};

/// A two-dimensional noise, for the dimension refusal.
struct TwoNoise {
  static constexpr int dim = 2;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T&, const Eigen::Matrix<S, 2, 1>&) const {
    return Eigen::Matrix<S, 2, 1>(S(0.0), S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 2> noise(const T&, const Eigen::Matrix<S, 2, 1>&) const {
    return Eigen::Matrix<S, 2, 2>::Identity();
  }
};

template <class S>
using V1 = Eigen::Matrix<S, 1, 1>;

/// The state of member 0 as the observable.
struct First {
  template <class T, class X, class A>
  auto operator()(const T&, const X& x, const A&) const {
    return std::get<0>(x);
  }
};

EnsembleOptions options(std::int64_t paths, int steps, double T, std::uint64_t seed) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = steps;
  o.t_end = T;
  o.times = {0.5 * T, T};
  o.seed = seed;
  o.batch = 64;
  return o;
}

}  // namespace

TEST(BatchCoupled, OneMemberIsRunBatchEnsembleBitwise) {
  const workloads::Gbm gbm;  // Stratonovich, scalar noise, a domain
  const V1<double> x0(1.0);
  for (BatchScheme s :
       {BatchScheme::automatic, BatchScheme::euler_heun, BatchScheme::euler_maruyama,
        BatchScheme::srk15, BatchScheme::weak2, BatchScheme::milstein}) {
    SCOPED_TRACE(to_string(s));
    const EnsembleOptions o = options(1000, 40, 1.0, 5);
    const EnsembleResult a = run_batch_ensemble(gbm, x0, o, s);
    const EnsembleResult b = run_batch_coupled(o, First{}, batch_member(gbm, s, x0));
    ASSERT_EQ(a.mean.rows(), b.mean.rows());
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a.mean(i, 0), b.mean(i, 0));
      EXPECT_EQ(a.stderr_(i, 0), b.stderr_(i, 0));
      EXPECT_EQ(a.survivors[i], b.survivors[i]);
    }
  }
}

TEST(BatchCoupled, CoarseMemberStepsWithTheSummedIncrements) {
  // Path by path: the coarse srk15 member's state equals srk15_step applied
  // to (ΔW₁ + ΔW₂, ΔZ₁ + ΔZ₂ + ΔW₁ h₂) built here from the engine's normals;
  // a coarsen-3 member likewise with three parts.  Any other recurrence (the
  // ΔW₁h₂ term dropped, or ΔW₂ used in it) moves x2 and x3 by O(h^{3/2}).
  const AreaModel m;
  const Eigen::Matrix<double, 3, 1> x0(0.2, 0.0, 0.0);
  const double T = 0.6;
  for (int c : {2, 3}) {
    SCOPED_TRACE(c);
    const int steps = 6 * c;
    EnsembleOptions o = options(16, steps, T, 11);
    o.times = {T};
    const BatchNormals rng(o.seed);
    const std::vector<double> grid = make_grid(0.0, T, steps, {T});
    for (std::int64_t p : {0, 5, 15}) {
      // The reference: path p stepped by hand.
      double z[16 * 2];
      Eigen::Matrix<double, 3, 1> x = x0;
      double W = 0.0, Z = 0.0, H = 0.0;
      for (int s = 0; s < steps; ++s) {
        rng.generate<double>(0, 16, static_cast<std::uint64_t>(s), 2, z, 16);
        const double h = grid[s + 1] - grid[s], sh = std::sqrt(h);
        const double dW = sh * z[p], dZ = 0.5 * h * sh * (z[p] + z[16 + p] / std::sqrt(3.0));
        Z += dZ + W * h;  // ∫ over the new part, plus the earlier parts' displacement
        W += dW;
        H += h;
        if ((s + 1) % c == 0) {
          srk15_step<double>(m, grid[s + 1 - c], H, x, &W, &Z);
          W = Z = H = 0.0;
        }
      }
      // The engine: path p's state is (p + 1) × the mean over paths 0..p
      // minus p × the mean over paths 0..p − 1 (to rounding).
      // Both lane scalars: the scalar reference and SIMD lanes (xsimd's sin
      // differs from the C library's in the last bits, hence 1e-12).
      auto run = [&](std::int64_t n, auto lanes) {
        EnsembleOptions on = o;
        on.paths = n;
        auto obs = [](double, const auto& xs, const auto&) { return std::get<1>(xs); };
        const auto fine = batch_member(m, BatchScheme::srk15, x0);
        const auto coarse = batch_member(m, BatchScheme::srk15, x0, c);
        if constexpr (decltype(lanes)::value)
          return run_batch_coupled(on, obs, fine, coarse);
        else
          return run_batch_coupled<double>(on, obs, fine, coarse);
      };
      auto check = [&](auto lanes) {
        Eigen::Matrix<double, 3, 1> got = run(p + 1, lanes).mean.row(0).transpose() * double(p + 1);
        if (p > 0) got -= run(p, lanes).mean.row(0).transpose() * double(p);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(got(i), x(i), 1e-12 * (1 + std::abs(x(i)))) << i;
      };
      check(std::false_type{});
      check(std::true_type{});
    }
  }
}

TEST(BatchCoupled, FineMinusCoarseHasItsExactMeanAndASmallError) {
  // Euler–Maruyama on Itô GBM: E X_n = (1 + μh)^n exactly, so
  // E[X^{(h)} − X^{(2h)}] = (1 + μh)^n − (1 + 2μh)^{n/2}.  On one path the
  // difference's standard error is O(√h) of the marginal one; on
  // independent paths it would be √2 times the marginal one.
  const ItoGbm m;
  const V1<double> x0(1.0);
  const int n = 20;
  const double T = 1.0;
  EnsembleOptions o = options(40000, n, T, 3);
  o.times = {0.37, T};  // off the uniform grid: the coarse grid takes it, the fine one halves it
  o.threads = 2;
  const EnsembleResult r = run_batch_coupled(
      o,
      [](double, const auto& x, const auto&) {
        using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
        return Eigen::Matrix<S, 2, 1>(std::get<0>(x)(0), std::get<0>(x)(0) - std::get<1>(x)(0));
      },
      batch_member(m, BatchScheme::euler_maruyama, x0),
      batch_member(m, BatchScheme::euler_maruyama, x0, 2));
  // The grid: n / 2 coarse steps with 0.37 inserted, each halved.
  const std::vector<double>& g = r.grid;
  ASSERT_EQ(static_cast<int>(g.size()), n + 3);
  double fine = 1.0, coarse = 1.0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) fine *= 1 + m.mu * (g[i + 1] - g[i]);
  for (std::size_t i = 0; i + 2 < g.size(); i += 2) {
    EXPECT_NEAR(g[i + 1] - g[i], g[i + 2] - g[i + 1], 1e-15);
    coarse *= 1 + m.mu * (g[i + 2] - g[i]);
  }
  EXPECT_NE(std::find(g.begin(), g.end(), 0.37), g.end());
  // 4 se: a false failure has probability 6e-5 per comparison.
  EXPECT_NEAR(r.mean(1, 0), fine, 4 * r.stderr_(1, 0));
  EXPECT_NEAR(r.mean(1, 1), fine - coarse, 4 * r.stderr_(1, 1));
  // The bias (≈ 0.014) is resolved: far more than 4 se from zero.
  EXPECT_GT(std::abs(r.mean(1, 1)), 20 * r.stderr_(1, 1));
  // Coupling: se of the difference well below the marginal se (measured
  // ratio ≈ 0.1 here; independent paths would give √2).
  EXPECT_LT(r.stderr_(1, 1), 0.25 * r.stderr_(1, 0));
  // Thread invariance, bitwise.
  o.threads = 1;
  const EnsembleResult r1 = run_batch_coupled(
      o,
      [](double, const auto& x, const auto&) {
        using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
        return Eigen::Matrix<S, 2, 1>(std::get<0>(x)(0), std::get<0>(x)(0) - std::get<1>(x)(0));
      },
      batch_member(m, BatchScheme::euler_maruyama, x0),
      batch_member(m, BatchScheme::euler_maruyama, x0, 2));
  EXPECT_EQ(r.mean(1, 1), r1.mean(1, 1));
  EXPECT_EQ(r.stderr_(1, 0), r1.stderr_(1, 0));
}

namespace {
/// acc = (Σ x_n ΔW_n, Σ ΔW_n², Σ h): for dX = dW under Euler–Maruyama
/// x_T² = 2 Σ x_n ΔW_n + Σ ΔW_n² pathwise, and Σ h = T.
struct ItoSum {
  static constexpr int dim = 3;
  template <class S, class M>
  void operator()(const M&, const StepTimes& st, const StateOf<M, S>& before, const S* inc,
                  const StateOf<M, S>&, Eigen::Matrix<S, 3, 1>& acc) const {
    acc(0) += before(0) * inc[0];
    acc(1) += inc[0] * inc[0];
    acc(2) += S(st.h);
  }
};
/// dX = −X dt + 1.5 dW from 0.3 (x > 0): many paths leave the domain.
struct Tiny {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(-x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.5));
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& x) const {
    return x(0) > S(0.0);
  }
};
/// dX = dW.
struct Flat1 {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
};
}  // namespace

TEST(BatchCoupled, PathIntegralsSeeEachStepsIncrement) {
  const Flat1 m;
  const V1<double> x0(0.0);
  EnsembleOptions o = options(2000, 30, 1.5, 9);
  o.times = {1.5};
  for (int c : {1, 3}) {
    SCOPED_TRACE(c);
    const auto mb = batch_member(m, BatchScheme::euler_maruyama, x0, c).with_integral(ItoSum{});
    const EnsembleResult r = run_batch_coupled(
        o,
        [](double, const auto& x, const auto& a) {
          using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
          const auto& acc = std::get<0>(a);
          const S xt = std::get<0>(x)(0);
          return Eigen::Matrix<S, 3, 1>(xt * xt - 2.0 * acc(0) - acc(1), acc(2), acc(1));
        },
        mb);
    // Pathwise identities: every path's value is 0 (resp. T) to rounding, so
    // the mean and the standard error are at rounding level.
    EXPECT_LT(std::abs(r.mean(0, 0)), 1e-13);
    EXPECT_LT(r.stderr_(0, 0), 1e-14);
    EXPECT_NEAR(r.mean(0, 1), 1.5, 1e-13);
    // E Σ ΔW² = T: the increments are those of a Brownian path at the
    // member's step (4 se: se ≈ T √(2c/n) / √paths).
    EXPECT_NEAR(r.mean(0, 2), 1.5, 4 * r.stderr_(0, 2));
  }
}

TEST(BatchCoupled, JointStoppingAndStartLaws) {
  // Member 0 has a domain (x > 0), member 1 none: the joint path stops
  // with member 0, so p_stopped is member 0's alone, bitwise.
  const workloads::Gbm gbm;
  const Flat1 flat;
  const V1<double> x0(1.0);
  EnsembleOptions o = options(3000, 50, 2.0, 21);
  const Tiny tiny;
  const V1<double> y0(0.3);
  const EnsembleResult alone = run_batch_ensemble(tiny, y0, o, BatchScheme::euler_maruyama);
  const EnsembleResult joint =
      run_batch_coupled(o, First{}, batch_member(tiny, BatchScheme::euler_maruyama, y0),
                        batch_member(flat, BatchScheme::euler_maruyama, x0));
  ASSERT_GT(alone.p_stopped(1), 0.2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(alone.p_stopped(i), joint.p_stopped(i));
    EXPECT_EQ(alone.mean(i, 0), joint.mean(i, 0));
  }
  EXPECT_EQ(joint.p_nonfinite(1), 0.0);
  // Start law: path p starts at 1 + (p mod 2); gbm's mean is then 1.5 E[X_T
  // from 1] — compared with the run from 1 on the same paths, pathwise.
  struct Alternate {
    void operator()(std::int64_t p, V1<double>& x) const {
      x(0) = 1.0 + static_cast<double>(p % 2);
    }
  };
  const EnsembleResult r = run_batch_coupled(
      o,
      [](double, const auto& x, const auto&) {
        using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
        return Eigen::Matrix<S, 1, 1>(std::get<0>(x)(0) / std::get<1>(x)(0));
      },
      batch_member(gbm, BatchScheme::euler_heun, x0).with_start(Alternate{}),
      batch_member(gbm, BatchScheme::euler_heun, x0));
  // Linear SDE on one path: the ratio of the two paths is the start ratio,
  // exactly 1 or 2 (to rounding of 50 Heun steps, 1e-12), on alternate
  // paths: its mean over 3000 paths is 1.5 and its sample standard deviation
  // 0.5·√(n/(n−1)), so the standard error is 0.5/√(n − 1).
  EXPECT_NEAR(r.mean(1, 0), 1.5, 1e-12);
  EXPECT_NEAR(r.stderr_(1, 0), 0.5 / std::sqrt(2999.0), 1e-12);
}

TEST(BatchCoupled, RefusalsNameTheRule) {
  const ItoGbm m;
  const TwoNoise two;
  const V1<double> x0(1.0);
  EnsembleOptions o = options(100, 10, 1.0, 1);
  auto msg = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg([&] {
              run_batch_coupled(o, First{}, batch_member(m, BatchScheme::weak2, x0, 2));
            }).find("cannot be summed"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              run_batch_coupled(o, First{}, batch_member(m, BatchScheme::weak2, x0),
                                batch_member(m, BatchScheme::euler_maruyama, x0));
            }).find("cannot share a path"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              run_batch_coupled(o, First{}, batch_member(m, BatchScheme::euler_maruyama, x0),
                                batch_member(two, BatchScheme::euler_maruyama,
                                             Eigen::Matrix<double, 2, 1>::Zero()));
            }).find("noise dimension 2 differs"),
            std::string::npos);
  o.steps = 18;  // coarsening factors 4 and 3: steps must be a multiple of 12
  EXPECT_NE(msg([&] {
              run_batch_coupled(o, First{}, batch_member(m, BatchScheme::euler_maruyama, x0),
                                batch_member(m, BatchScheme::euler_maruyama, x0, 4),
                                batch_member(m, BatchScheme::euler_maruyama, x0, 3));
            }).find("must be a multiple of 12"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              run_batch_coupled(o, First{}, batch_member(m, BatchScheme::srk15, x0, 0));
            }).find("coarsen must be"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              run_batch_coupled(
                  o, First{},
                  batch_member(m, BatchScheme::euler_maruyama, Eigen::Matrix<double, 1, 1>(2.0)),
                  batch_member(m, BatchScheme::lie_euler, x0));
            }).find("needs a group model"),
            std::string::npos);
}

TEST(BatchCoupled, PerPathObservableEqualsTheCompiledOne) {
  // The CoupledObserve overload (per path, on doubles) gives bitwise the
  // numbers of the same observable compiled for lanes.
  const ItoGbm m;
  const V1<double> x0(1.0);
  EnsembleOptions o = options(500, 20, 1.0, 4);
  const auto fine = batch_member(m, BatchScheme::euler_maruyama, x0).with_integral(ItoSum{});
  const auto coarse = batch_member(m, BatchScheme::euler_maruyama, x0, 2);
  const EnsembleResult a = run_batch_coupled(
      o,
      [](double, const auto& x, const auto& acc) {
        using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
        return Eigen::Matrix<S, 2, 1>(std::get<1>(x)(0) - std::get<0>(x)(0), std::get<0>(acc)(0));
      },
      fine, coarse);
  const CoupledObserve dyn = [](double, const std::vector<VecX>& x, const std::vector<VecX>& acc,
                                VecX& y) {
    y.resize(2);
    y << x[1](0) - x[0](0), acc[0](0);
  };
  const EnsembleResult b = run_batch_coupled(o, dyn, 2, fine, coarse);
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(a.mean(i, c), b.mean(i, c));
      EXPECT_EQ(a.stderr_(i, c), b.stderr_(i, c));
    }
  const CoupledObserve wrong = [](double, const std::vector<VecX>&, const std::vector<VecX>&,
                                  VecX& y) { y.resize(3); };
  EXPECT_THROW(run_batch_coupled(o, wrong, 2, fine), InputError);
}
