// The batch engine's higher-order kernels and its calculus conversion
// (batch_schemes.hpp), measured through kernel_scheme (the very kernels at
// S = double behind the Scheme interface):
//   - the noise-induced drift ½ Σ (DX_j) X_j against the AD tool of sde.hpp,
//     for the one-pass (diagonal, scalar) and k-pass (general) rules;
//   - strong orders with exact solutions: srk15 1.5 and Milstein 1 on
//     diagonal and scalar noise, read in either calculus; Euler–Heun 1 and
//     Euler–Maruyama 0.5;
//   - weak orders by exact moment propagation on linear systems (no Monte
//     Carlo): weak2 2 on general, diagonal and additive noise in either
//     calculus, the Euler schemes 1 across the calculus conversion;
//   - batches against the scalar reference, and the ensemble runner.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <unsupported/Eigen/KroneckerProduct>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/batch_work_precision.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "workloads.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;
using nhdiff::simd::Batch;

namespace {

// dx_i = cos x_i (c_i dt + σ_i ∘ dW_i): gd⁻¹(x_i) = atanh(sin x_i) moves by
// c_i t + σ_i W_i, so x_i(T) = asin(tanh(atanh(sin x0_i) + c_i T + σ_i W_i(T))).
// Ito = true declares the same process with its Itô drift
// cos x (c − ½σ² sin x).
// The test models opt out of the flattened block loop (batch_engine.hpp):
// the kernels' source is the same, only GCC's inlining differs, and the
// flattened loops of ten models would cost minutes of compile time here.
template <bool Ito>
struct GdDiag {
  static constexpr bool batch_flatten = false;
  static constexpr int dim = 2;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::diagonal;
  static constexpr Calculus calculus = Ito ? Calculus::ito : Calculus::stratonovich;
  double c[2] = {0.4, -0.3}, s[2] = {0.8, 0.6};
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T&, const Eigen::Matrix<S, 2, 1>& x) const {
    using std::cos;
    using std::sin;
    Eigen::Matrix<S, 2, 1> v;
    for (int i = 0; i < 2; ++i) {
      v(i) = c[i] * cos(x(i));
      if constexpr (Ito) v(i) = v(i) - (0.5 * s[i] * s[i]) * cos(x(i)) * sin(x(i));
    }
    return v;
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 2> noise(const T&, const Eigen::Matrix<S, 2, 1>& x) const {
    using std::cos;
    Eigen::Matrix<S, 2, 2> B;
    B(0, 1) = S(0.0);
    B(1, 0) = S(0.0);
    B(0, 0) = s[0] * cos(x(0));
    B(1, 1) = s[1] * cos(x(1));
    return B;
  }
  static VecX start() { return (VecX(2) << 0.2, -0.5).finished(); }
  VecX exact(double T, const VecX& W) const {
    VecX x = start();
    for (int i = 0; i < 2; ++i)
      x(i) = std::asin(std::tanh(std::atanh(std::sin(x(i))) + c[i] * T + s[i] * W(i)));
    return x;
  }
};

// Scalar noise on R²: dx = a x dt + σ J x ∘ dW (J the rotation generator),
// x(T) = e^{aT} R(σ W_T) x0.
struct RotationScalar {
  static constexpr bool batch_flatten = false;
  static constexpr int dim = 2;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::stratonovich;
  double a = 0.3, sigma = 0.9;
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T&, const Eigen::Matrix<S, 2, 1>& x) const {
    return Eigen::Matrix<S, 2, 1>(a * x(0), a * x(1));
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> noise(const T&, const Eigen::Matrix<S, 2, 1>& x) const {
    return Eigen::Matrix<S, 2, 1>(-sigma * x(1), sigma * x(0));
  }
  static VecX start() { return (VecX(2) << 1.0, 0.5).finished(); }
  VecX exact(double T, double W) const {
    const double th = sigma * W;
    VecX x0 = start(), x(2);
    x << std::cos(th) * x0(0) - std::sin(th) * x0(1), std::sin(th) * x0(0) + std::cos(th) * x0(1);
    return std::exp(a * T) * x;
  }
};

// Linear dx = A x dt + Σ_j B_j x dW_j in calculus Cal, declared class NC.
template <int D, int K, NoiseClass NC, Calculus Cal>
struct Linear {
  static constexpr bool batch_flatten = false;
  static constexpr int dim = D;
  static constexpr int noise_dim = K;
  static constexpr NoiseClass noise_class = NC;
  static constexpr Calculus calculus = Cal;
  Eigen::Matrix<double, D, D> A;
  std::array<Eigen::Matrix<double, D, D>, K> B;
  template <class S, class T>
  Eigen::Matrix<S, D, 1> drift(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    Eigen::Matrix<S, D, 1> v;
    for (int i = 0; i < D; ++i) {
      S s = S(0.0);
      for (int c = 0; c < D; ++c) s += A(i, c) * x(c);
      v(i) = s;
    }
    return v;
  }
  template <class S, class T>
  Eigen::Matrix<S, D, K> noise(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    Eigen::Matrix<S, D, K> v;
    for (int j = 0; j < K; ++j)
      for (int i = 0; i < D; ++i) {
        S s = S(0.0);
        for (int c = 0; c < D; ++c) s += B[j](i, c) * x(c);
        v(i, j) = s;
      }
    return v;
  }
  /// The Itô drift matrix.
  MatX ito_A() const {
    MatX a = A;
    if (Cal == Calculus::stratonovich)
      for (const auto& b : B) a += 0.5 * b * b;
    return a;
  }
};

using LinGeneralIto = Linear<2, 2, NoiseClass::general, Calculus::ito>;
using LinGeneralStrat = Linear<2, 2, NoiseClass::general, Calculus::stratonovich>;
using LinDiagStrat = Linear<2, 2, NoiseClass::diagonal, Calculus::stratonovich>;
// Additive noise b_j dW_j as a linear system on (x, 1): the last coordinate
// is constant and B_j has b_j in its last column.
using LinAdditiveStrat = Linear<3, 2, NoiseClass::additive, Calculus::stratonovich>;

template <class L>
L general_linear() {
  L m;
  m.A << -0.6, 0.9, -0.4, -0.3;
  m.B[0] << 0.5, 0.2, -0.1, 0.3;
  m.B[1] << -0.2, 0.4, 0.35, 0.1;
  return m;
}
LinDiagStrat diagonal_linear() {
  LinDiagStrat m;
  m.A << -0.6, 0.9, -0.4, -0.3;
  m.B[0] << 0.7, 0, 0, 0;
  m.B[1] << 0, 0, 0, -0.5;
  return m;
}
LinAdditiveStrat additive_linear() {
  LinAdditiveStrat m;
  m.A << -0.6, 0.9, 0.2, -0.4, -0.3, 0.1, 0, 0, 0;
  m.B[0] << 0, 0, 0.5, 0, 0, -0.2, 0, 0, 0;
  m.B[1] << 0, 0, 0.1, 0, 0, 0.4, 0, 0, 0;
  return m;
}

/// Weak order of `scheme` on a linear system from T/8 to T/64: the errors
/// of E x_T and E x_T ⊗ x_T against the exact moments (max norm).
template <class L>
double weak_order(const L& m, BatchScheme scheme, const VecX& x0, double T,
                  std::vector<double>* errs = nullptr, int n_lo = 8, int n_hi = 64) {
  const System sys = kernel_system(m, "linear");
  const auto sch = kernel_scheme(m, scheme);
  const int d = L::dim;
  const MatX At = m.ito_A();
  MatX G = Eigen::kroneckerProduct(At, MatX::Identity(d, d)).eval() +
           Eigen::kroneckerProduct(MatX::Identity(d, d), At).eval();
  for (const auto& b : m.B) G += Eigen::kroneckerProduct(MatX(b), MatX(b)).eval();
  const VecX xx = Eigen::kroneckerProduct(x0, x0).eval();
  const VecX m1 = (At * T).exp() * x0, m2 = (G * T).exp() * xx;
  std::vector<double> lg;
  for (int n = n_lo; n <= n_hi; n *= 2) {
    MatX EM, EMM;
    // 7 Gauss–Hermite nodes: on a linear system the kernels' map is a
    // polynomial of degree ≤ 3 in the Gaussian variables, so M ⊗ M has
    // degree ≤ 6 and 7 nodes (exact to degree 13) integrate it exactly.
    linear_step_moments(sys, *sch, SchemeOptions{}, T / n, 7, EM, EMM);
    const VecX e1 = EM.pow(static_cast<double>(n)) * x0 - m1;
    const VecX e2 = EMM.pow(static_cast<double>(n)) * xx - m2;
    const double e = std::max(e1.cwiseAbs().maxCoeff(), e2.cwiseAbs().maxCoeff());
    EXPECT_TRUE(std::isfinite(e));
    if (errs) errs->push_back(e);
    lg.push_back(std::log2(e));
  }
  const double p = order_from_log2_errors(lg);
  std::printf("weak order of %s on %s noise (%s): %.3f\n", to_string(scheme).c_str(),
              to_string(L::noise_class), to_string(L::calculus), p);
  return p;
}

StrongOrderOptions strong_options(std::uint64_t seed) {
  StrongOrderOptions o;
  o.paths = 1000;
  o.base_steps = 8;
  o.levels = 5;
  o.t_end = 1.0;
  o.seed = seed;
  o.bootstrap = 1000;
  return o;
}

}  // namespace

// ---- the conversion --------------------------------------------------------

TEST(BatchSchemes, NoiseDriftEqualsTheAdCorrectionForEveryPassRule) {
  // One pass along Σ_j X_j (diagonal, scalar) and k passes (general) against
  // stratonovich_correction (sde.hpp, Jacobians by Jets) at random points;
  // batches lane by lane against the scalar pass.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  auto check = [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    const auto sde = to_sde(m);
    for (int trial = 0; trial < 20; ++trial) {
      StateOf<M, double> x;
      for (int i = 0; i < M::dim; ++i) x(i) = U(gen);
      const VecX ref = stratonovich_correction(sde, 0.3, VecX(x));
      const StateOf<M, double> got = noise_drift<double>(m, 0.3, x, m.noise(0.3, x));
      EXPECT_LT((VecX(got) - ref).cwiseAbs().maxCoeff(), 1e-14 * (1 + ref.cwiseAbs().maxCoeff()))
          << "trial " << trial;
      StateOf<M, Batch> xb;
      for (int i = 0; i < M::dim; ++i) xb(i) = Batch(x(i));
      const StateOf<M, Batch> gb = noise_drift<Batch>(m, 0.3, xb, m.noise(0.3, xb));
      for (int i = 0; i < M::dim; ++i)
        EXPECT_NEAR(gb(i).get(0), got(i), 1e-14 * (1 + std::abs(got(i))));
    }
  };
  check(GdDiag<false>{});
  check(RotationScalar{});
  check(workloads::Trig5{});
  check(workloads::NoisyWheels{});
  check(general_linear<LinGeneralStrat>());
}

// ---- strong orders -----------------------------------------------------------

/// Strong order of the kernel of scheme s on the gd process declared in
/// each calculus (diagonal noise, seeds seed and seed + 1) and on the scalar
/// rotation (seed + 2), against the exact solutions, by the pass rule of
/// bench/orders (order_consistent: the 99.9% bootstrap interval widened by
/// 0.15 holds the declared order, width ≤ 0.3).
void expect_strong_order_on_gd_and_rotation(BatchScheme s, double declared, std::uint64_t seed) {
  const GdDiag<false> strat;
  const GdDiag<true> ito;
  auto exact = [&](const BrownianPath& p) { return strat.exact(1.0, p.total(0)); };
  std::string why;
  for (int calc = 0; calc < 2; ++calc) {
    const System sys = calc ? kernel_system(ito, "gd-ito") : kernel_system(strat, "gd");
    const auto sch = calc ? kernel_scheme(ito, s) : kernel_scheme(strat, s);
    const OrderEstimate e =
        strong_order(sys, *sch, GdDiag<false>::start(), exact, strong_options(seed + calc));
    EXPECT_TRUE(order_consistent(e, declared, {}, &why))
        << to_string(s) << " on " << sys.name << ": " << why << " " << e.note;
    std::printf("%s kernel on %s: strong order %.3f [%.3f, %.3f]\n", to_string(s).c_str(),
                sys.name.c_str(), e.order, e.lo, e.hi);
  }
  const RotationScalar rot;
  const OrderEstimate e = strong_order(
      kernel_system(rot, "rotation"), *kernel_scheme(rot, s), RotationScalar::start(),
      [&](const BrownianPath& p) { return rot.exact(1.0, p.total(0)(0)); },
      strong_options(seed + 2));
  EXPECT_TRUE(order_consistent(e, declared, {}, &why))
      << to_string(s) << " on rotation: " << why << " " << e.note;
  std::printf("%s kernel on rotation: strong order %.3f [%.3f, %.3f]\n", to_string(s).c_str(),
              e.order, e.lo, e.hi);
}

TEST(BatchSchemes, Srk15HasStrongOrderOneAndAHalfInEitherCalculus) {
  // Mutants killed: a wrong tableau entry or a dropped area term (order 1
  // or less), a wrong conversion (converges to another process: order ≈ 0).
  expect_strong_order_on_gd_and_rotation(BatchScheme::srk15, 1.5, 3);
}

TEST(BatchSchemes, EulerKernelsKeepTheirStrongOrdersAcrossTheConversion) {
  // Euler–Heun on the Itô-declared process (converted to Stratonovich) has
  // order 1 on diagonal noise; Euler–Maruyama on the Stratonovich one
  // (converted to Itô) order 1/2.
  const GdDiag<false> strat;
  const GdDiag<true> ito;
  auto exact = [&](const BrownianPath& p) { return strat.exact(1.0, p.total(0)); };
  std::string why;
  const OrderEstimate eh =
      strong_order(kernel_system(ito, "gd-ito"), *kernel_scheme(ito, BatchScheme::euler_heun),
                   GdDiag<false>::start(), exact, strong_options(7));
  EXPECT_TRUE(order_consistent(eh, 1.0, {}, &why)) << why << " " << eh.note;
  const OrderEstimate em =
      strong_order(kernel_system(strat, "gd"), *kernel_scheme(strat, BatchScheme::euler_maruyama),
                   GdDiag<false>::start(), exact, strong_options(8));
  EXPECT_TRUE(order_consistent(em, 0.5, {}, &why)) << why << " " << em.note;
  std::printf("euler-heun kernel %.3f [%.3f, %.3f], euler-maruyama kernel %.3f [%.3f, %.3f]\n",
              eh.order, eh.lo, eh.hi, em.order, em.lo, em.hi);
}

TEST(BatchSchemes, MilsteinHasStrongOrderOneOnCommutativeNoiseInEitherCalculus) {
  // Milstein's double sum from one dual pass along B ΔW (batch_schemes.hpp).
  // Mutants killed: the ½ dropped or doubled, the pass along the wrong
  // vector, the derivative term left out (each gives order ½ on
  // multiplicative noise), a missing conversion of the Itô-declared drift
  // (another limit: order ≈ 0).  Diagonal noise (two Brownian motions) and
  // scalar rotation noise.
  expect_strong_order_on_gd_and_rotation(BatchScheme::milstein, 1.0, 13);
  // General noise is refused by name, by the engine and by kernel_scheme.
  BatchOptions o;
  o.paths = 16;
  o.block = 16;
  o.scheme = BatchScheme::milstein;
  try {
    (void)run_batch_ensemble(general_linear<LinGeneralStrat>(), Eigen::Vector2d(1.0, -0.5), o);
    ADD_FAILURE() << "milstein ran general noise";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("milstein needs commutative noise"), std::string::npos)
        << err.what();
  }
  EXPECT_THROW((void)kernel_scheme(general_linear<LinGeneralStrat>(), BatchScheme::milstein),
               InputError);
}

// ---- weak orders -------------------------------------------------------------

TEST(BatchSchemes, Weak2HasWeakOrderTwoOnEveryNoiseClassInEitherCalculus) {
  // Exact moments, no sampling: the measured slope is the scheme's.  The
  // band ±0.2 is the pre-asymptotic spread of a deterministic error
  // sequence e(h) = C h² (1 + O(h)) over h = T/8 … T/64 (the printed errors
  // show the successive ratios); a dropped V or U term, or a wrong weight,
  // leaves an O(h) error: slope ≈ 1.
  const VecX x2 = (VecX(2) << 1.0, -0.5).finished();
  const VecX x3 = (VecX(3) << 1.0, -0.5, 1.0).finished();
  std::vector<double> errs;
  auto report = [&] {
    std::string s;
    for (double e : errs) s += std::to_string(e) + " ";
    errs.clear();
    return s;
  };
  double p = weak_order(general_linear<LinGeneralIto>(), BatchScheme::weak2, x2, 1.0, &errs);
  EXPECT_NEAR(p, 2.0, 0.2) << "general, Itô: " << report();
  p = weak_order(general_linear<LinGeneralStrat>(), BatchScheme::weak2, x2, 1.0, &errs);
  EXPECT_NEAR(p, 2.0, 0.2) << "general, Stratonovich: " << report();
  p = weak_order(diagonal_linear(), BatchScheme::weak2, x2, 1.0, &errs);
  EXPECT_NEAR(p, 2.0, 0.2) << "diagonal, Stratonovich: " << report();
  p = weak_order(additive_linear(), BatchScheme::weak2, x3, 1.0, &errs);
  EXPECT_NEAR(p, 2.0, 0.2) << "additive: " << report();
}

TEST(BatchSchemes, EulerKernelsHaveWeakOrderOneAcrossTheConversion) {
  const VecX x2 = (VecX(2) << 1.0, -0.5).finished();
  EXPECT_NEAR(weak_order(general_linear<LinGeneralStrat>(), BatchScheme::euler_maruyama, x2, 1.0),
              1.0, 0.2);
  EXPECT_NEAR(weak_order(general_linear<LinGeneralIto>(), BatchScheme::euler_heun, x2, 1.0), 1.0,
              0.2);
  EXPECT_NEAR(weak_order(diagonal_linear(), BatchScheme::milstein, x2, 1.0), 1.0, 0.2);
  // srk15's weak order is that of its strong order, 1.5: the error ratios
  // per halving at h = 1/64 … 1/512 are 3.05, 2.99, 2.95 (2^1.5 = 2.83;
  // weak order 2 would give 4).  The kernel scheme declares weak 1.5.
  const double p15 = weak_order(diagonal_linear(), BatchScheme::srk15, x2, 1.0, nullptr, 64, 512);
  EXPECT_NEAR(p15, 1.5, 0.2);
  EXPECT_EQ(kernel_scheme(diagonal_linear(), BatchScheme::srk15)->orders(NoiseClass::diagonal).weak,
            1.5);
}

// ---- batches against the scalar reference, and the runner ---------------------

TEST(BatchSchemes, BatchKernelsEqualTheScalarReferenceToRounding) {
  const std::vector<double> grid = make_grid(0.0, 1.0, 100, {});
  const BatchNormals rng(9);
  auto check = [&](const auto& m, const auto& x0, BatchScheme sch) {
    using M = std::decay_t<decltype(m)>;
    PathBlock<M> a(32), b(32);
    a.fill(x0);
    b.fill(x0);
    advance_block<Batch>(m, sch, grid, 0, 100, rng, 5, a);
    advance_block<double>(m, sch, grid, 0, 100, rng, 5, b);
    double worst = 0;
    for (int l = 0; l < 32; ++l) {
      ASSERT_TRUE(a.state(l).allFinite() && b.state(l).allFinite())
          << to_string(sch) << " lane " << l;
      worst = std::max(worst, (a.state(l) - b.state(l)).cwiseAbs().maxCoeff() /
                                  (1 + b.state(l).cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst, 1e-11) << to_string(sch);
    EXPECT_GT((a.state(0) - x0).norm(), 1e-3) << to_string(sch);
  };
  check(workloads::Trig5{}, workloads::Trig5::start(), BatchScheme::srk15);
  check(workloads::Trig5{}, workloads::Trig5::start(), BatchScheme::weak2);
  check(workloads::Trig5{}, workloads::Trig5::start(), BatchScheme::euler_maruyama);
  check(workloads::Trig5{}, workloads::Trig5::start(), BatchScheme::milstein);
  check(workloads::NoisyWheels{}, workloads::NoisyWheels::start(), BatchScheme::weak2);
  check(workloads::Snakeboard{}, workloads::Snakeboard::start(), BatchScheme::euler_heun);
}

TEST(BatchSchemes, RunnerMeansAgreeWithTheExactExpectation) {
  // E x_i(T) of the gd process by 40-point Gauss–Hermite in W_i(T) (its
  // error is far below 1e-10), against the batch runner's mean over 2^16
  // paths (fixed seed) with srk15 and weak2 at h = 1/16: |mean − exact| ≤
  // 4 SE.  The scheme bias is not budgeted here (it is measured by the
  // order studies above); at this h it is well below the SE (≈ 2e-3): the
  // deviations are 0.1–0.4 SE.  Mutants killed: increments wired to the
  // wrong normals or the wrong three-point law (wrong variance), a missing
  // conversion (another process).
  const GdDiag<false> m;
  std::vector<double> gx, gw;
  gauss_hermite(40, gx, gw);
  VecX ex = VecX::Zero(2);
  for (int q = 0; q < 40; ++q) {
    VecX W = VecX::Constant(2, gx[q]);  // W_i(1) = ξ (T = 1), coordinates separately
    const VecX x = m.exact(1.0, W);
    ex += gw[q] * x;
  }
  for (BatchScheme s : {BatchScheme::srk15, BatchScheme::weak2}) {
    BatchOptions o;
    o.paths = 1 << 16;
    o.steps = 16;
    o.seed = 21;
    o.scheme = s;
    const StateOf<GdDiag<false>, double> x0 = GdDiag<false>::start();
    const EnsembleResult r = run_batch_ensemble(m, x0, o);
    for (int i = 0; i < 2; ++i) {
      const double err = std::abs(r.mean(0, i) - ex(i));
      EXPECT_TRUE(std::isfinite(err));
      EXPECT_LT(err, 4 * r.stderr_(0, i)) << to_string(s) << " coordinate " << i;
    }
  }
}

TEST(BatchSchemes, WorkPrecisionRowsForTheKernels) {
  // batch_work_precision on the gd process (exact mean by Gauss–Hermite,
  // exact path): finite rows for every scheme, the strong column of srk15
  // falling by about 2^1.5 per halving (the order study above, here as the
  // table users read), and one refused row for srk15 on general noise.
  const GdDiag<true> m;
  std::vector<double> gx, gw;
  gauss_hermite(40, gx, gw);
  WorkPrecisionProblem p;
  p.name = "gd";
  p.x0 = GdDiag<true>::start();
  p.t_end = 1.0;
  p.exact_mean = VecX::Zero(2);
  for (int q = 0; q < 40; ++q) p.exact_mean += gw[q] * m.exact(1.0, VecX::Constant(2, gx[q]));
  p.exact_path = [&](const BrownianPath& path) { return m.exact(1.0, path.total(0)); };
  WorkPrecisionOptions o;
  o.steps = {8, 16, 32};
  o.paths = 4096;
  o.strong_paths = 200;
  const auto rows = batch_work_precision(
      m, p, {BatchScheme::euler_maruyama, BatchScheme::srk15, BatchScheme::weak2}, o);
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& r : rows) {
    EXPECT_TRUE(r.refused.empty()) << r.scheme;
    EXPECT_TRUE(std::isfinite(r.weak_error) && std::isfinite(r.weak_se) && r.ns_per_path > 0)
        << r.scheme;
    // The row assembly (the orders are tested above): 4 se plus 0.05, a scale
    // above the schemes' biases here (Euler–Maruyama at h = 1/8: ≈ 0.01)
    // and far below a wrong mean or a wrong component (|E x| ≈ 0.5).
    EXPECT_LT(r.weak_error, 4 * r.weak_se + 0.05) << r.scheme << " " << r.steps;
  }
  EXPECT_TRUE(std::isnan(rows[6].strong_error));                     // weak2: no strong column
  const double ratio = rows[3].strong_error / rows[5].strong_error;  // srk15 at 8 and 32 steps
  EXPECT_GT(ratio, 4.0) << "2^(1.5·2) = 8; 4 allows the pre-asymptotic spread of 200 paths";
  const auto refused = batch_work_precision(
      workloads::NoisyWheels{},
      [] {
        WorkPrecisionProblem q;
        q.x0 = workloads::NoisyWheels::start();
        q.exact_mean = VecX::Zero(5);
        return q;
      }(),
      {BatchScheme::srk15}, o);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused[0].refused.find("srk15 needs additive, scalar or diagonal noise"),
            std::string::npos);
}
