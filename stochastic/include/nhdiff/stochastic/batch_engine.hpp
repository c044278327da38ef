#pragma once
// The batch engine: a model (model.hpp, SdeModel) compiled into kernels that
// advance blocks of paths, one path per SIMD lane, with no type erasure,
// virtual call or heap allocation per path-step when the model's
// dimensions are static.  A model whose functors do not take the SIMD batch
// runs on the same kernels one path at a time (lane_scalar_t<M> = double);
// a model with runtime dimensions (Eigen::Dynamic) runs with heap-sized
// intermediates.
//
//   #include "nhdiff/stochastic/batch_engine.hpp"
//   using namespace nhdiff::stochastic;
//   MySde sde;                                     // models SdeModel
//   BatchOptions o;
//   o.paths = 1'000'000; o.steps = 1000; o.t_end = 2.0;
//   o.times = {1.0, 2.0}; o.seed = 7; o.threads = 2;
//   EnsembleResult r = run_batch_ensemble(sde, x0, o);          // identity observable
//   EnsembleResult q = run_batch_ensemble(sde, x0, o, my_obs);  // y = my_obs(t, x)
//
// Schemes (batch_schemes.hpp): euler-maruyama, euler-heun, milstein, srk15,
// weak2, euler-implicit, and lie-euler and rkmk for group models
// (group_model.hpp);
// BatchScheme::automatic is Euler–Maruyama for an Itô system and Euler–Heun
// for a Stratonovich one.  A scheme of the other calculus runs on the
// converted drift (one forward-dual pass of the noise per direction).  Stages
// at the end of a step are evaluated at nextafter(t + h, t), as in
// schemes.cpp, so a control jumping at a grid point acts with its left value.
//
// Layout and memory: a block of `block` consecutive paths is held
// structure-of-arrays (coordinate-major, path-minor) in per-thread scratch;
// each step draws the block's normals (batch_random.hpp) and advances the
// block chunk by chunk (one chunk = one batch of lanes).  Memory is
// O(block × threads × (dim + noise_dim + outputs × observables)), independent
// of the number of paths.
//
// Determinism: path p's increments depend on (seed, p, step) only; a block's
// statistics are accumulated in path order; blocks are merged in the fixed
// midpoint tree over block index of the type-erased engine (the two share
// one driver, detail::drive_blocks in ensemble.hpp, hence also checkpoints,
// resume and the split over MPI ranks).  Results are bitwise identical for
// any thread count and rank count, and only O(threads · log blocks) partial
// nodes are held.
//
// Stopping: a path whose state turns non-finite (tested on the sum of its
// coordinates, so also one whose coordinates sum past ~1e308), leaves the declared domain
// (M::in_domain) or whose observable is non-finite is frozen and counted in
// p_stopped, the non-finite ones also in p_nonfinite; the other lanes of its
// chunk go on; means are conditional on survival (as in run_ensemble).
//
// Cancellation: BatchOptions::cancel (or EnsembleOptions::cancel) is polled
// while blocks run; when it reads true no further block starts and the run
// throws Cancelled once the blocks in flight have finished.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "nhdiff/stochastic/batch_random.hpp"
#include "nhdiff/stochastic/batch_schemes.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/model.hpp"

namespace nhdiff::stochastic {

/// simd::kWidth as compiled into the library.  A program whose own
/// simd::kWidth differs was compiled for another instruction set than the
/// library (see NHDIFF_NATIVE in the top-level CMakeLists.txt).
int library_simd_width();

// Cancelled (thrown when BatchOptions::cancel was set) is in ensemble.hpp.

struct BatchOptions {
  std::int64_t paths = 1000;
  int steps = 100;  ///< uniform steps of [t0, t_end] before times/breakpoints are inserted
  double t0 = 0.0;
  double t_end = 1.0;
  std::vector<double> times;  ///< output times in (t0, t_end]; empty = {t_end}
  std::uint64_t seed = 0;
  int threads = 1;  ///< ≤ 0: hardware concurrency
  int block = 256;  ///< paths per block; a multiple of BatchNormals::kChunk
  BatchScheme scheme = BatchScheme::automatic;
  /// Polled between blocks; true → stop and throw Cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

/// Observable y = x (all state coordinates).
struct StateObservable {
  template <class S, class T, int N>
  Eigen::Matrix<S, N, 1> operator()(const T&, const Eigen::Matrix<S, N, 1>& x) const {
    return x;
  }
};

/// The scheme a run uses: automatic → Euler–Maruyama for an Itô system,
/// Euler–Heun for a Stratonovich one.  A scheme of the other calculus runs
/// on the converted drift (batch_schemes.hpp).  InputError for srk15 on
/// noise that is not additive, scalar or diagonal.
template <SdeModel M>
BatchScheme resolve_scheme(BatchScheme s) {
  if (s == BatchScheme::automatic)
    return M::calculus == Calculus::ito ? BatchScheme::euler_maruyama : BatchScheme::euler_heun;
  if (s == BatchScheme::srk15 && M::noise_class != NoiseClass::additive &&
      M::noise_class != NoiseClass::scalar && M::noise_class != NoiseClass::diagonal)
    throw InputError(
        std::string("batch engine: scheme srk15 needs additive, scalar or diagonal noise; "
                    "this system declares ") +
        to_string(M::noise_class) + " noise (use euler-heun, euler-maruyama or weak2)");
  if (s == BatchScheme::milstein && M::noise_class == NoiseClass::general)
    throw InputError(
        "batch engine: scheme milstein needs commutative noise (additive, scalar, diagonal or "
        "commutative); "
        "this system declares general noise (use euler-heun, euler-maruyama or weak2)");
  if (s == BatchScheme::euler_implicit && !implicit_euler_applies_v<M>)
    throw InputError(
        std::string(
            "batch engine: scheme euler-implicit needs a model declared Itô or with additive "
            "noise (its Newton Jacobian differentiates the Itô drift once); this system is "
            "Stratonovich with ") +
        to_string(M::noise_class) + " noise");
  if (batch_scheme_on_group(s) && !GroupSdeModel<M>)
    throw InputError("batch engine: scheme " + to_string(s) +
                     " needs a group model (group_model.hpp: the state is a group element); "
                     "this system is not one (use euler-heun, euler-maruyama, srk15 or weak2)");
  return s;
}

// ---------------------------------------------------------------------------
// A block of paths, structure of arrays
// ---------------------------------------------------------------------------

/// States of `size` consecutive paths: coordinate i of lane l at
/// x[i * size + l]; alive[l] is 1.0 while the path runs, and once stopped
/// its reason: 0.0 it left the domain, −1.0 its state or observable turned
/// non-finite.
/// Also holds the step's normals.  Allocated once per block.
template <SdeModel M>
class PathBlock {
 public:
  /// A block for a model of static dimensions.
  explicit PathBlock(int size) requires StaticDimsModel<M> : PathBlock(size, M::dim, M::noise_dim) {
  }
  /// A block for model m (its runtime dimensions).
  PathBlock(const M& m, int size) : PathBlock(size, dim_of(m), noise_dim_of(m)) {}
  int size() const { return size_; }
  int dim() const { return dim_; }
  /// Every lane at x0, alive.
  void fill(const StateOf<M, double>& x0) {
    for (int i = 0; i < dim_; ++i) std::fill_n(coord(i), size_, x0(i));
    std::fill(alive_.begin(), alive_.end(), 1.0);
  }
  double* coord(int i) { return x_.data() + static_cast<std::ptrdiff_t>(i) * size_; }
  const double* coord(int i) const { return x_.data() + static_cast<std::ptrdiff_t>(i) * size_; }
  double* alive() { return alive_.data(); }
  const double* alive() const { return alive_.data(); }
  double* normals() { return z_.data(); }
  /// State of lane l (for tests and inspection).
  StateOf<M, double> state(int l) const {
    StateOf<M, double> s(dim_);
    for (int i = 0; i < dim_; ++i) s(i) = coord(i)[l];
    return s;
  }

 private:
  PathBlock(int size, int dim, int k)
      : size_(size),
        dim_(dim),
        x_(static_cast<std::size_t>(dim) * std::max(size, 0)),
        alive_(static_cast<std::size_t>(std::max(size, 0))),
        z_(static_cast<std::size_t>(batch_max_normals_per_step(k)) * std::max(size, 0)) {
    if (size <= 0 || size % BatchNormals::kChunk != 0)
      throw InputError("batch engine: block size must be a positive multiple of " +
                       std::to_string(BatchNormals::kChunk));
  }
  int size_;
  int dim_;
  // 64-byte aligned (a cache line; every coordinate array starts on one,
  // since size is a multiple of 16 doubles): with malloc's 16-byte
  // alignment half of the heap states put each SIMD load across a cache
  // line, and W1 ran 20 % slower from one process to the next.
  using Aligned = std::vector<double, xsimd::aligned_allocator<double, 64>>;
  Aligned x_, alive_, z_;
};

namespace detail {
/// The checks of a run's options shared by run_batch_ensemble and
/// run_batch_coupled (paths, steps, block size, record_paths).
inline void check_batch_run_options(const EnsembleOptions& opt) {
  if (opt.paths < 1) throw InputError("--paths must be ≥ 1");
  if (opt.steps < 1) throw InputError("--steps must be ≥ 1");
  if (opt.batch <= 0 || opt.batch % BatchNormals::kChunk != 0)
    throw InputError(
        "batch engine: block size (EnsembleOptions::batch) must be a positive multiple of " +
        std::to_string(BatchNormals::kChunk));
  if (opt.record_paths != 0) throw InputError("batch engine: record_paths is not supported");
}
/// The run's output times: opt.times (or t_end), each in (t0, t_end],
/// sorted, without repeats.
inline std::vector<double> batch_output_times(const EnsembleOptions& opt) {
  std::vector<double> times = opt.times.empty() ? std::vector<double>{opt.t_end} : opt.times;
  for (double t : times)
    if (!(t > opt.t0) || t > opt.t_end * (1 + 1e-15) + 1e-300)
      throw InputError("--times: every time must lie in (t0, t-end]");
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

template <BatchScheme Sch, class S, SdeModel M>
inline void advance_block_body(const M& m, const std::vector<double>& grid, int s_begin, int s_end,
                               const BatchNormals& rng, std::uint64_t first_path,
                               PathBlock<M>& blk) {
  constexpr int W = simd::lanes<S>::value;
  // Normals per path-step; their array is sized at compile time (for
  // runtime-sized noise, by the engine's capacity, check_model_dims).
  constexpr int kNz = M::noise_dim > 0 ? batch_normals_per_step(Sch, M::noise_dim)
                                       : batch_max_normals_per_step(kMaxDynamicNoiseDim);
  const int d = dim_of(m), k = noise_dim_of(m);
  const int nz = batch_normals_per_step(Sch, k);
  const int n = blk.size();
  double* z = blk.normals();
  for (int s = s_begin; s < s_end; ++s) {
    const StepTimes st(grid[s], grid[s + 1] - grid[s]);
    rng.generate<S>(first_path, n, static_cast<std::uint64_t>(s), nz, z, n);
    for (int l = 0; l < n; l += W) {
      StateOf<M, S> x = new_state<S>(m);
      for (int i = 0; i < d; ++i) x(i) = simd::load<S>(blk.coord(i) + l);
      const StateOf<M, S> x_old = x;
      S inc[kNz];
      batch_increments<S>(Sch, k, st, z + l, n, inc);
      batch_step<S>(m, Sch, st, x, inc);
      // All coordinates finite iff their sum is (a NaN or ±inf anywhere
      // makes the sum non-finite; finite coordinates whose sum overflows
      // are ≳ 1e308, an explosion by any measure): one test per lane.
      S sum = x(0);
      for (int i = 1; i < d; ++i) sum += x(i);
      const S code = simd::load<S>(blk.alive() + l);
      const auto was = simd::value_to_mask(code), fin = simd::is_finite(sum);
      auto ok = simd::mask_and(was, fin);
      if constexpr (HasDomain<M>) ok = simd::mask_and(ok, m.in_domain(x));
      for (int i = 0; i < d; ++i)
        simd::store<S>(simd::select(ok, x(i), x_old(i)), blk.coord(i) + l);
      // The stop reason of a lane stopped now (−1 non-finite, 0 domain); a
      // lane stopped before keeps its code.
      simd::store<S>(simd::select(ok, S(1.0),
                                  simd::select(simd::mask_and(was, simd::mask_not(fin)), S(-1.0),
                                               simd::select(was, S(0.0), code))),
                     blk.alive() + l);
    }
  }
}

/// The block loop compiled with every call inlined (GCC's flatten: the
/// transcendental functions and the model's functors become one loop body,
/// nothing spilled around calls), or without when the model opts out
/// (`static constexpr bool batch_flatten = false;`, for functors on
/// dynamic-size Eigen types, whose flattened code takes minutes to compile).
template <BatchScheme Sch, class S, SdeModel M>
#if defined(__GNUC__)
[[gnu::flatten]]
#endif
void advance_block_flat(const M& m, const std::vector<double>& grid, int s_begin, int s_end,
                        const BatchNormals& rng, std::uint64_t first_path, PathBlock<M>& blk) {
  advance_block_body<Sch, S>(m, grid, s_begin, s_end, rng, first_path, blk);
}
template <BatchScheme Sch, class S, SdeModel M>
void advance_block_plain(const M& m, const std::vector<double>& grid, int s_begin, int s_end,
                         const BatchNormals& rng, std::uint64_t first_path, PathBlock<M>& blk) {
  advance_block_body<Sch, S>(m, grid, s_begin, s_end, rng, first_path, blk);
}
template <class M>
concept OptsOutOfFlatten = requires {
  M::batch_flatten;
}
&&!M::batch_flatten;
template <BatchScheme Sch, class S, SdeModel M>
void advance_block_with(const M& m, const std::vector<double>& grid, int s_begin, int s_end,
                        const BatchNormals& rng, std::uint64_t first_path, PathBlock<M>& blk) {
  if constexpr (OptsOutOfFlatten<M>)
    advance_block_plain<Sch, S>(m, grid, s_begin, s_end, rng, first_path, blk);
  else
    advance_block_flat<Sch, S>(m, grid, s_begin, s_end, rng, first_path, blk);
}
}  // namespace detail

/// Advance the block whose lane 0 is path `first_path` over grid steps
/// [s_begin, s_end) (step s goes from grid[s] to grid[s + 1]).  `scheme`
/// must be resolved (resolve_scheme).  Stopped lanes stay frozen.
template <class S = simd::Batch, SdeModel M>
void advance_block(const M& m, BatchScheme scheme, const std::vector<double>& grid, int s_begin,
                   int s_end, const BatchNormals& rng, std::uint64_t first_path,
                   PathBlock<M>& blk) {
  static_assert(
      std::is_same_v<S, double> || BatchSdeModel<M>,
      "advance_block: this model's functors do not take simd::Batch; run it with S = double");
  switch (scheme) {
    case BatchScheme::euler_maruyama:
      return detail::advance_block_with<BatchScheme::euler_maruyama, S>(m, grid, s_begin, s_end,
                                                                        rng, first_path, blk);
    case BatchScheme::euler_heun:
      return detail::advance_block_with<BatchScheme::euler_heun, S>(m, grid, s_begin, s_end, rng,
                                                                    first_path, blk);
    case BatchScheme::milstein:
      if constexpr (M::noise_class != NoiseClass::general)
        return detail::advance_block_with<BatchScheme::milstein, S>(m, grid, s_begin, s_end, rng,
                                                                    first_path, blk);
      break;
    case BatchScheme::srk15:  // compiled only for the classes it runs (resolve_scheme refuses the
                              // others)
      if constexpr (M::noise_class == NoiseClass::additive ||
                    M::noise_class == NoiseClass::scalar || M::noise_class == NoiseClass::diagonal)
        return detail::advance_block_with<BatchScheme::srk15, S>(m, grid, s_begin, s_end, rng,
                                                                 first_path, blk);
      break;
    case BatchScheme::weak2:
      return detail::advance_block_with<BatchScheme::weak2, S>(m, grid, s_begin, s_end, rng,
                                                               first_path, blk);
    case BatchScheme::euler_implicit:
      if constexpr (implicit_euler_applies_v<M>)
        return detail::advance_block_with<BatchScheme::euler_implicit, S>(m, grid, s_begin, s_end,
                                                                          rng, first_path, blk);
      break;
    case BatchScheme::lie_euler:
    case BatchScheme::rkmk:
      if constexpr (GroupSdeModel<M>) {
        if (scheme == BatchScheme::lie_euler)
          return detail::advance_block_with<BatchScheme::lie_euler, S>(m, grid, s_begin, s_end, rng,
                                                                       first_path, blk);
        return detail::advance_block_with<BatchScheme::rkmk, S>(m, grid, s_begin, s_end, rng,
                                                                first_path, blk);
      }
      break;
    case BatchScheme::automatic:
      break;
  }
  throw std::logic_error("advance_block: unresolved scheme");
}

// ---------------------------------------------------------------------------
// Mergeable statistics
// ---------------------------------------------------------------------------

/// Count, mean and co-moment matrix of m-vectors (Welford, welford.hpp),
/// mergeable by Chan's formula.  No allocation after construction.
class Moments {
 public:
  Moments() = default;
  explicit Moments(int m)
      : m_(m),
        mean_(static_cast<std::size_t>(m), 0.0),
        c_(static_cast<std::size_t>(m) * m, 0.0),
        d_(static_cast<std::size_t>(m), 0.0) {}
  void add(const double* y) { welford::add(n_, mean_.data(), c_.data(), y, m_, d_.data()); }
  /// *this ← *this ∪ o (o holds the later paths).  Merging with an empty
  /// side copies the other exactly.
  void merge(const Moments& o) {
    welford::merge(n_, mean_.data(), c_.data(), o.n_, o.mean_.data(), o.c_.data(), m_, d_.data());
  }
  std::int64_t count() const { return n_; }
  double mean(int i) const { return mean_[i]; }
  /// Sample covariance entry (n − 1 denominator); 0 when n < 2.
  double cov(int i, int j) const {
    return n_ < 2 ? 0.0 : c_[i + j * m_] / static_cast<double>(n_ - 1);
  }

 private:
  std::int64_t n_ = 0;
  int m_ = 0;
  std::vector<double> mean_, c_, d_;
};

// ---------------------------------------------------------------------------
// The runner
// ---------------------------------------------------------------------------

/// Run paths of a model from x0 and return means, standard errors and
/// covariances of the observable at the output times (same result type as
/// run_ensemble).  S = double runs the scalar reference (same increments,
/// C library transcendental functions).
///
/// This overload takes the type-erased engine's options and runs on the same
/// driver (detail::drive_blocks), so it has the same threads, fixed merge
/// tree, checkpoints and resume (opt.checkpoint / checkpoint_key / resume),
/// process split (opt.parts / part / gather), cancel hook and progress line.
/// opt.batch is the block size (a multiple of BatchNormals::kChunk).  With
/// the default observable, opt.observe (a per-path std::function, called once
/// per path and output time, never per step) may set the output map.  Not
/// supported: record_paths and track_defect (InputError); scheme_options is
/// not read (the batch schemes have no options).
template <class SL = void, SdeModel M, class Obs = StateObservable>
EnsembleResult run_batch_ensemble(const M& m, const StateOf<M, double>& x0,
                                  const EnsembleOptions& opt, BatchScheme scheme_choice,
                                  const Obs& observe = {}) {
  // SL = void: the model's lane scalar (SIMD lanes when its functors take
  // them, one path at a time otherwise); double: the scalar reference.
  using S = std::conditional_t<std::is_void_v<SL>, lane_scalar_t<M>, SL>;
  static_assert(std::is_same_v<S, double> || BatchSdeModel<M>,
                "run_batch_ensemble: this model's functors do not take simd::Batch");
  using ObsVec = decltype(observe(0.0, std::declval<const StateOf<M, S>&>()));
  constexpr bool default_obs = std::is_same_v<Obs, StateObservable>;
  constexpr int odim_static = ObsVec::RowsAtCompileTime;
  static_assert(odim_static > 0 || default_obs,
                "the observable must return a fixed-size column vector");
  constexpr int W = simd::lanes<S>::value;
  check_model_dims(m, true);
  const int d = dim_of(m);
  if (x0.size() != d)
    throw InputError("batch engine: the start has " + std::to_string(x0.size()) +
                     " coordinates; the model has " + std::to_string(d));
  const BatchScheme scheme = resolve_scheme<M>(scheme_choice);
  detail::check_batch_run_options(opt);
  if (opt.track_defect) throw InputError("batch engine: track_defect is not supported");
  const bool dyn_obs = static_cast<bool>(opt.observe);
  if (dyn_obs && !default_obs)
    throw InputError(
        "batch engine: give either a compiled observable or EnsembleOptions::observe, not both");
  if (dyn_obs && opt.observe_dim < 1)
    throw InputError("EnsembleOptions: observe_dim must be set with observe");
  const int odim = dyn_obs ? opt.observe_dim : odim_static > 0 ? odim_static : d;

  const std::vector<double> times = detail::batch_output_times(opt);
  std::vector<double> must = times;
  for (double b : breakpoints_of(m)) must.push_back(b);
  const std::vector<double> grid = make_grid(opt.t0, opt.t_end, opt.steps, must);
  const double eps = 1e-12 * (opt.t_end - opt.t0);
  const int nt = static_cast<int>(times.size());
  std::vector<int> out_index(nt);
  for (int i = 0; i < nt; ++i) {
    auto it = std::min_element(grid.begin(), grid.end(), [&](double a, double b) {
      return std::abs(a - times[i]) < std::abs(b - times[i]);
    });
    if (std::abs(*it - times[i]) > eps) throw std::logic_error("output time not on grid");
    out_index[i] = static_cast<int>(it - grid.begin());
  }

  const int B = opt.batch;
  const BatchNormals rng(opt.seed);
  auto run_block = [&](std::int64_t b, detail::BlockStats& bs) {
    // Scratch per block (a few KB, against B × steps path-steps of work).
    PathBlock<M> blk(m, B);
    std::vector<double> y(static_cast<std::size_t>(odim) * B);
    VecX yv(odim), xs(d);
    const std::int64_t p0 = b * B;
    const int nb = static_cast<int>(std::min<std::int64_t>(B, opt.paths - p0));
    blk.fill(x0);
    int s = 0;
    for (int i = 0; i < nt; ++i) {
      advance_block<S>(m, scheme, grid, s, out_index[i], rng, static_cast<std::uint64_t>(p0), blk);
      s = out_index[i];
      const double t = grid[s];
      if (!dyn_obs) {  // compiled observable, lanes → y[c * B + l]
        for (int l = 0; l < B; l += W) {
          StateOf<M, S> x = new_state<S>(m);
          for (int c = 0; c < d; ++c) x(c) = simd::load<S>(blk.coord(c) + l);
          const ObsVec v = observe(t, x);
          for (int c = 0; c < odim; ++c) simd::store<S>(v(c), y.data() + c * B + l);
        }
      }
      for (int l = 0; l < nb; ++l) {
        const double code = blk.alive()[l];
        bool ok = code == 1.0, nonfinite = code == -1.0;
        if (ok) {
          if (dyn_obs) {
            for (int c = 0; c < d; ++c) xs(c) = blk.coord(c)[l];
            opt.observe(t, xs, yv);
            if (yv.size() != odim)
              throw InputError("EnsembleOptions::observe returned " + std::to_string(yv.size()) +
                               " values; observe_dim is " + std::to_string(odim));
            ok = observable_ok(yv);
          } else {
            for (int c = 0; c < odim; ++c) yv(c) = y[c * B + l];
            ok = observable_ok(yv);
          }
        }
        if (!ok) {
          if (code == 1.0) nonfinite = true;  // alive until now: its observable is non-finite
          blk.alive()[l] = nonfinite ? -1.0 : 0.0;
          ++bs.stopped[i];
          bs.nonfinite[i] += nonfinite;
          continue;
        }
        bs.at[i].add(yv);
      }
    }
  };
  return detail::drive_blocks({opt.paths, B, times, grid, odim}, opt, run_block);
}

/// The same with the batch engine's own options (BatchOptions::block is the
/// block size; cancel is polled between blocks).
template <class S = void, SdeModel M, class Obs = StateObservable>
EnsembleResult run_batch_ensemble(const M& m, const StateOf<M, double>& x0,
                                  const BatchOptions& bopt, const Obs& observe = {}) {
  EnsembleOptions o;
  o.paths = bopt.paths;
  o.steps = bopt.steps;
  o.t0 = bopt.t0;
  o.t_end = bopt.t_end;
  o.times = bopt.times;
  o.seed = bopt.seed;
  o.threads = bopt.threads;
  o.batch = bopt.block;
  if (bopt.cancel) o.cancel = [c = bopt.cancel] { return c->load(std::memory_order_relaxed); };
  return run_batch_ensemble<S>(m, x0, o, bopt.scheme, observe);
}

}  // namespace nhdiff::stochastic
