// The one model concept (model.hpp): static and runtime dimensions, models
// that run on SIMD lanes and models that run one path at a time, all on the
// batch engine's kernels and through the same adapters (to_system,
// kernel_scheme).
//
// The twins below are one equation written once, instantiated with static
// dimensions and with Eigen::Dynamic; the engine must give them bitwise the
// same numbers (same increments, same arithmetic in the same order), so a
// runtime-dimension path that read a wrong size, skipped a Brownian motion
// or mis-sized the normals of a scheme would show as a difference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/schemes.hpp"
#include "nhdiff/stochastic/static_sde.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

// δx = a(x) δt + Σ_j X_j(x) δW^j on R², general noise (the fields do not
// commute), Stratonovich:
//   a  = (−0.5 x0 + 0.3 x1, −0.2 x0 − 0.4 x1 + 0.1 sin x0),
//   X_1 = (0.3 + 0.2 x1, 0.1 x0),  X_2 = (0.05 x0, 0.25 + 0.1 cos x1).
template <int D, int K>
struct Planar {
  static constexpr int dim = D;
  static constexpr int noise_dim = K;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;
  int runtime_dim() const { return 2; }
  int runtime_noise_dim() const { return 2; }
  template <class S, class T>
  Eigen::Matrix<S, D, 1> drift(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    using std::sin;
    Eigen::Matrix<S, D, 1> a = new_state<S>(*this);
    a(0) = -0.5 * x(0) + 0.3 * x(1);
    a(1) = -0.2 * x(0) - 0.4 * x(1) + 0.1 * sin(x(0));
    return a;
  }
  template <class S, class T>
  Eigen::Matrix<S, D, K> noise(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    using std::cos;
    Eigen::Matrix<S, D, K> B = new_noise<S>(*this);
    B(0, 0) = 0.3 + 0.2 * x(1);
    B(1, 0) = 0.1 * x(0);
    B(0, 1) = 0.05 * x(0);
    B(1, 1) = 0.25 + 0.1 * cos(x(1));
    return B;
  }
};
using PlanarStatic = Planar<2, 2>;
using PlanarDynamic = Planar<Eigen::Dynamic, Eigen::Dynamic>;

// Diagonal noise X_j = β_j(x_j) e_j, Itô, for srk15 (which refuses general
// noise) and the one-pass calculus conversion.
template <int D>
struct Diagonal {
  static constexpr int dim = D;
  static constexpr int noise_dim = D;
  static constexpr NoiseClass noise_class = NoiseClass::diagonal;
  static constexpr Calculus calculus = Calculus::ito;
  int n = 3;
  int runtime_dim() const { return n; }
  int runtime_noise_dim() const { return n; }
  template <class S, class T>
  Eigen::Matrix<S, D, 1> drift(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    Eigen::Matrix<S, D, 1> a = new_state<S>(*this);
    for (int i = 0; i < n; ++i) a(i) = -(0.3 + 0.1 * i) * x(i);
    return a;
  }
  template <class S, class T>
  Eigen::Matrix<S, D, D> noise(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    using std::sin;
    Eigen::Matrix<S, D, D> B = new_noise<S>(*this);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) B(i, j) = S(0.0);
    for (int i = 0; i < n; ++i) B(i, i) = 0.4 + 0.1 * sin(x(i));
    return B;
  }
};

// The planar equation with functors that compile for scalars only (as a
// model whose construction needs a pivoting decomposition would: duals are
// fine, comparisons give bool, but a SIMD batch is not): it declares so and
// runs on the engine one path at a time.  The static_assert proves the
// engine never instantiates it on lanes.
struct PlanarScalarOnly {
  static constexpr bool simd_lanes = false;
  static constexpr int dim = 2;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;
  PlanarStatic p;
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T& t, const Eigen::Matrix<S, 2, 1>& x) const {
    static_assert(!std::is_same_v<S, simd::Batch>);
    return p.drift(t, x);
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 2> noise(const T& t, const Eigen::Matrix<S, 2, 1>& x) const {
    static_assert(!std::is_same_v<S, simd::Batch>);
    return p.noise(t, x);
  }
};

struct NoDims {
  static constexpr int dim = Eigen::Dynamic;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, Eigen::Dynamic, 1> drift(const T&,
                                            const Eigen::Matrix<S, Eigen::Dynamic, 1>& x) const {
    return x;
  }
  template <class S, class T>
  Eigen::Matrix<S, Eigen::Dynamic, 1> noise(const T&,
                                            const Eigen::Matrix<S, Eigen::Dynamic, 1>& x) const {
    return x;
  }
};

// Runtime-sized noise wider than the engine's stack arrays.
struct WideNoise {
  static constexpr int dim = 1;
  static constexpr int noise_dim = Eigen::Dynamic;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  int k = kMaxDynamicNoiseDim + 1;
  int runtime_noise_dim() const { return k; }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, Eigen::Dynamic> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    Eigen::Matrix<S, 1, Eigen::Dynamic> B(1, k);
    for (int j = 0; j < k; ++j) B(0, j) = S(1.0);
    return B;
  }
};

// dX = X³ dt + dW (Itô) on the domain X > −1: paths that wander up explode
// under Euler–Maruyama (x + h x³ overflows to inf within a few steps once
// x ≳ 1/√h), paths that wander down leave the domain: both stop reasons.
struct CubicBlowUp {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(x(0) * x(0) * x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& x) const {
    return x(0) > S(-1.0);
  }
};

bool bitwise_equal(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

EnsembleOptions small_run(int steps = 40) {
  EnsembleOptions o;
  o.paths = 96;
  o.steps = steps;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.seed = 11;
  o.threads = 2;
  o.batch = 32;
  return o;
}

}  // namespace

static_assert(SdeModel<PlanarStatic> && BatchSdeModel<PlanarStatic> &&
              StaticDimsModel<PlanarStatic>);
static_assert(SdeModel<PlanarDynamic> && BatchSdeModel<PlanarDynamic> &&
              !StaticDimsModel<PlanarDynamic>);
static_assert(StaticSde<PlanarStatic> && !StaticSde<PlanarDynamic>);
static_assert(SdeModel<PlanarScalarOnly> && !BatchSdeModel<PlanarScalarOnly>);
static_assert(std::is_same_v<lane_scalar_t<PlanarStatic>, simd::Batch>);
static_assert(std::is_same_v<lane_scalar_t<PlanarScalarOnly>, double>);
static_assert(!SdeModel<NoDims>, "a Dynamic dimension needs runtime_dim()");
static_assert(dim_of(PlanarStatic{}) == 2 && noise_dim_of(PlanarStatic{}) == 2);

// Every batch scheme on the runtime-dimension twin equals the static one
// bitwise, on SIMD lanes and on the scalar reference.
TEST(Model, RuntimeDimensionsGiveBitwiseTheStaticNumbers) {
  const Eigen::Vector2d x0(0.4, -0.3);
  const VecX x0d = x0;
  for (BatchScheme s : {BatchScheme::euler_heun, BatchScheme::euler_maruyama, BatchScheme::weak2}) {
    const EnsembleResult a = run_batch_ensemble(PlanarStatic{}, x0, small_run(), s);
    const EnsembleResult b = run_batch_ensemble(PlanarDynamic{}, x0d, small_run(), s);
    EXPECT_TRUE(bitwise_equal(a.mean, b.mean)) << to_string(s);
    EXPECT_TRUE(bitwise_equal(a.stderr_, b.stderr_)) << to_string(s);
    const EnsembleResult c = run_batch_ensemble<double>(PlanarDynamic{}, x0d, small_run(), s);
    const EnsembleResult e = run_batch_ensemble<double>(PlanarStatic{}, x0, small_run(), s);
    EXPECT_TRUE(bitwise_equal(c.mean, e.mean)) << to_string(s);
    EXPECT_EQ(a.survivors, b.survivors);
  }
  const Eigen::Vector3d y0(0.2, -0.1, 0.5);
  const VecX y0d = y0;
  for (BatchScheme s : {BatchScheme::srk15, BatchScheme::euler_heun, BatchScheme::weak2}) {
    const EnsembleResult a = run_batch_ensemble(Diagonal<3>{}, y0, small_run(), s);
    const EnsembleResult b = run_batch_ensemble(Diagonal<Eigen::Dynamic>{}, y0d, small_run(), s);
    EXPECT_TRUE(bitwise_equal(a.mean, b.mean)) << "diagonal " << to_string(s);
    EXPECT_TRUE(bitwise_equal(a.stderr_, b.stderr_)) << "diagonal " << to_string(s);
  }
}

// A model whose functors take double only runs on the engine one path at a
// time: its numbers are the scalar reference's of its batch twin bitwise,
// and those of the SIMD run to rounding (the normals' transcendental
// functions differ by an ulp or so between libm and xsimd; 40 steps of an
// O(1) contraction keep that near 1e-14, and 1e-12 leaves a factor 100).
TEST(Model, ScalarOnlyModelRunsOnTheEngineOnePathAtATime) {
  const Eigen::Vector2d x0(0.4, -0.3);
  const EnsembleResult a =
      run_batch_ensemble(PlanarScalarOnly{}, x0, small_run(), BatchScheme::euler_heun);
  const EnsembleResult ref =
      run_batch_ensemble<double>(PlanarStatic{}, x0, small_run(), BatchScheme::euler_heun);
  EXPECT_TRUE(bitwise_equal(a.mean, ref.mean));
  const EnsembleResult simd =
      run_batch_ensemble(PlanarStatic{}, x0, small_run(), BatchScheme::euler_heun);
  const double diff = (a.mean - simd.mean).cwiseAbs().maxCoeff();
  ASSERT_TRUE(std::isfinite(diff));
  EXPECT_LT(diff, 1e-12);
  EXPECT_GT(a.stderr_(1, 0), 0.0);
}

// The adapters take either twin: to_system (AD members) and kernel_scheme
// agree between the two, so the Scheme-based tools see one equation.
TEST(Model, AdaptersTakeRuntimeDimensions) {
  const System s = to_system<false>(PlanarStatic{}, "planar");
  const System d = to_system<false>(PlanarDynamic{}, "planar");
  EXPECT_EQ(d.dim, 2);
  EXPECT_EQ(d.noise_dim, 2);
  VecX x(2), a1, a2, c1, c2;
  x << 0.7, -1.1;
  MatX B1, B2;
  s.drift(0.3, x, a1);
  d.drift(0.3, x, a2);
  s.noise(0.3, x, B1);
  d.noise(0.3, x, B2);
  s.correction(0.3, x, c1);
  d.correction(0.3, x, c2);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(B1, B2);
  EXPECT_EQ(c1, c2);
  // ½ Σ (DX_j) X_j by hand: DX_1 = [[0, 0.2], [0.1, 0]], DX_2 = [[0.05, 0], [0, −0.1 sin x1]].
  const double X10 = 0.3 + 0.2 * x(1), X11 = 0.1 * x(0), X20 = 0.05 * x(0),
               X21 = 0.25 + 0.1 * std::cos(x(1));
  EXPECT_NEAR(c1(0), 0.5 * (0.2 * X11 + 0.05 * X20), 1e-15);
  EXPECT_NEAR(c1(1), 0.5 * (0.1 * X10 - 0.1 * std::sin(x(1)) * X21), 1e-15);
  const System kd = kernel_system(PlanarDynamic{});
  VecX k1;
  kd.correction(0.3, x, k1);
  EXPECT_NEAR((k1 - c1).cwiseAbs().maxCoeff(), 0.0, 1e-16);
}

TEST(Model, BadRuntimeDimensionsAreRefusedByName) {
  BatchOptions o;
  o.paths = 16;
  o.block = 16;
  try {
    (void)run_batch_ensemble(WideNoise{}, Eigen::Matrix<double, 1, 1>(0.0), o);
    ADD_FAILURE() << "17 runtime Brownian motions were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("noise dimension 17 exceeds"), std::string::npos)
        << e.what();
  }
  Diagonal<Eigen::Dynamic> z;
  z.n = 0;
  EXPECT_THROW((void)run_batch_ensemble(z, VecX(0), o), InputError);
  try {
    (void)run_batch_ensemble(PlanarDynamic{}, VecX::Zero(3), o);
    ADD_FAILURE() << "a start of the wrong size was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the start has 3 coordinates; the model has 2"),
              std::string::npos)
        << e.what();
  }
}

// A lane that turns non-finite and a lane that leaves the domain stop with
// their reasons (p_nonfinite, p_stopped − p_nonfinite); the other lanes of
// the chunk go on.  Both reasons occur here (each ≥ 5 %), the batch and the
// type-erased engine give the same split in law (5 combined standard
// errors of each proportion), and a checkpoint carries the split: a run
// resumed from its own final checkpoint is bitwise the run.
TEST(Model, StopReasonsAreCountedApartOnBothEngines) {
  EnsembleOptions o;
  o.paths = 8000;
  o.steps = 40;
  o.t_end = 2.0;
  o.times = {1.0, 2.0};
  o.seed = 5;
  o.threads = 2;
  o.batch = 64;
  const Eigen::Matrix<double, 1, 1> x0(0.3);
  const EnsembleResult b = run_batch_ensemble(CubicBlowUp{}, x0, o, BatchScheme::euler_maruyama);
  ASSERT_EQ(b.p_nonfinite.size(), 2);
  const double nf = b.p_nonfinite(1), dom = b.p_stopped(1) - b.p_nonfinite(1);
  EXPECT_GT(nf, 0.05);
  EXPECT_GT(dom, 0.05);
  EXPECT_GE(b.p_nonfinite(1), b.p_nonfinite(0));
  EXPECT_GT(b.survivors[1], 0);
  ASSERT_TRUE(std::isfinite(b.mean(1, 0)));
  const System sys = to_system<false>(CubicBlowUp{}, "cubic");
  const EnsembleResult e = run_ensemble(sys, *make_scheme("euler-maruyama"), VecX(x0), o);
  auto se = [&](double p) { return std::sqrt(p * (1 - p) / static_cast<double>(o.paths)); };
  const double nfe = e.p_nonfinite(1), dome = e.p_stopped(1) - e.p_nonfinite(1);
  EXPECT_LT(std::abs(nf - nfe), 5 * std::hypot(se(nf), se(nfe))) << nf << " vs " << nfe;
  EXPECT_LT(std::abs(dom - dome), 5 * std::hypot(se(dom), se(dome))) << dom << " vs " << dome;
  // The checkpoint carries the counts.
  const std::string file = ::testing::TempDir() + "stop_reasons.ckpt";
  std::remove(file.c_str());
  EnsembleOptions c = o;
  c.checkpoint = file;
  c.checkpoint_key = "cubic";
  (void)run_batch_ensemble(CubicBlowUp{}, x0, c, BatchScheme::euler_maruyama);
  c.resume = true;
  const EnsembleResult r = run_batch_ensemble(CubicBlowUp{}, x0, c, BatchScheme::euler_maruyama);
  EXPECT_TRUE(bitwise_equal(MatX(r.p_nonfinite), MatX(b.p_nonfinite)));
  EXPECT_TRUE(bitwise_equal(MatX(r.p_stopped), MatX(b.p_stopped)));
  EXPECT_TRUE(bitwise_equal(r.mean, b.mean));
  std::remove(file.c_str());
}

namespace {
// x = (W, Y), dW = dW, dY = W dt (Itô, additive): under Euler–Maruyama
// Y_n = h Σ_{k<n} W_{t_k}, Gaussian with mean 0 and the exact variance
// h³ Σ_{j,k<n} min(j, k) of the scheme (1/3 as h → 0).
struct BrownianArea {
  static constexpr int dim = 2;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T&, const Eigen::Matrix<S, 2, 1>& x) const {
    return Eigen::Matrix<S, 2, 1>(S(0.0), x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> noise(const T&, const Eigen::Matrix<S, 2, 1>&) const {
    return Eigen::Matrix<S, 2, 1>(S(1.0), S(0.0));
  }
};
}  // namespace

// The standard error every statistical verdict scales with, calibrated
// against known σ: for W_1 (σ = 1) and for the scheme's Y_n = ∫W (σ² =
// h³ Σ min(j, k)), the reported se·√M must be σ within 4 of its own
// sampling errors (the sample SD of a Gaussian has relative SD 1/√(2M):
// 4/√(2·20000) = 2 %) — a se off by √2, or computed from the wrong count,
// fails.  Then 50 independent seeds: Σ z² of the means (z = mean/se, true
// mean 0) is χ² with 50 degrees of freedom, inside [20, 90] (its 0.0005 and
// 0.9995 quantiles are ≈ 24 and ≈ 86) — paths correlated across blocks or
// a se that ignores them fail.  Both engines.
TEST(Model, StandardErrorIsCalibratedOnBothEngines) {
  EnsembleOptions o;
  o.paths = 20000;
  o.steps = 50;
  o.t_end = 1.0;
  o.seed = 77;
  o.threads = 2;
  o.batch = 64;
  const int n = o.steps;
  const double h = 1.0 / n;
  double s = 0;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) s += std::min(j, k);
  const double sigma_y = std::sqrt(h * h * h * s), tol = 4.0 / std::sqrt(2.0 * o.paths);
  const Eigen::Vector2d x0(0.0, 0.0);
  const System sys = to_system<false>(BrownianArea{}, "area");
  const auto em = make_scheme("euler-maruyama");
  for (int engine = 0; engine < 2; ++engine) {
    const EnsembleResult r =
        engine == 0 ? run_batch_ensemble(BrownianArea{}, x0, o, BatchScheme::euler_maruyama)
                    : run_ensemble(sys, *em, VecX(x0), o);
    const double root_m = std::sqrt(static_cast<double>(o.paths));
    ASSERT_TRUE(std::isfinite(r.stderr_(0, 0)) && std::isfinite(r.stderr_(0, 1)));
    EXPECT_LT(std::abs(r.stderr_(0, 0) * root_m - 1.0), tol) << "engine " << engine;
    EXPECT_LT(std::abs(r.stderr_(0, 1) * root_m / sigma_y - 1.0), tol) << "engine " << engine;
    EXPECT_LT(std::abs(r.mean(0, 1)), 4 * r.stderr_(0, 1)) << "engine " << engine;
    double chi2 = 0;
    EnsembleOptions q = o;
    q.paths = 2000;
    for (int k = 0; k < 50; ++k) {
      q.seed = 1000 + k;
      const EnsembleResult e =
          engine == 0 ? run_batch_ensemble(BrownianArea{}, x0, q, BatchScheme::euler_maruyama)
                      : run_ensemble(sys, *em, VecX(x0), q);
      const double z = e.mean(0, 1) / e.stderr_(0, 1);
      chi2 += z * z;
    }
    ASSERT_TRUE(std::isfinite(chi2));
    EXPECT_GT(chi2, 20.0) << "engine " << engine;
    EXPECT_LT(chi2, 90.0) << "engine " << engine;
  }
}
