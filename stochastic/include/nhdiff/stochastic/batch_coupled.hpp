#pragma once
// Coupled runs on the batch engine: several members — models of
// model.hpp, each with its scheme, start, step-size factor and running path
// integral — driven by the SAME Brownian path, one path per SIMD lane.  What
// the type-erased run_coupled_ensemble (ensemble.hpp) does, on the engine's
// kernels (batch_schemes.hpp) and its driver (threads, fixed merge tree,
// checkpoints, MPI parts, cancel, progress: detail::drive_blocks):
//
//   * common random numbers: member i's increments at fine step s are built
//     from the normals of (seed, path, s) of batch_random.hpp, the same for
//     every member (ΔW from normals 0 .. k−1, an srk15 member's area from
//     k .. 2k−1), so a one-member run is bitwise run_batch_ensemble;
//   * coarsened members: `coarsen = c` steps once per c fine steps with the
//     summed increments ΔW = Σ ΔW_i and, for srk15, ΔZ accumulated as
//     ΔZ ← ΔZ + ΔZ_i + ΔW_acc h_i (ΔZ = ∫(W_s − W_t) ds over the step), so
//     fine − coarse on one path estimates the weak bias at h with a small
//     standard error.  The grid is then the coarsest member's (steps / L
//     uniform steps, L the lcm of the factors, with the output times and
//     breakpoints inserted), each step cut into L equal fine steps;
//   * path integrals: a member's `integral(model, st, before, inc, after,
//     acc)` updates a fixed-size vector after each of its steps (∫f dt, Itô
//     sums as control variates, Lévy areas), on lanes;
//   * per-path start laws: `start(path, x)` (a pure function of the path
//     index, called once per path in double);
//   * joint stopping: a joint path stops when any member's state turns
//     non-finite or leaves its domain, or the observable is non-finite (the
//     reason is kept: p_nonfinite).
//
//   auto fine = batch_member(model, BatchScheme::euler_heun, x0);
//   auto coarse = batch_member(model, BatchScheme::euler_heun, x0, 2);
//   auto obs = [](double, const auto& x, const auto&) {   // tuples of lanes
//     using S = typename std::decay_t<decltype(std::get<0>(x))>::Scalar;
//     return Eigen::Matrix<S, 2, 1>(std::get<0>(x)(0),
//                                   std::get<1>(x)(0) - std::get<0>(x)(0));
//   };
//   EnsembleResult r = run_batch_coupled(opt, obs, fine, coarse);
//
// The observable gets (t, xs, accs): std::tuples of the members' states and
// integrals on the lanes, and returns a fixed-size column vector of the lane
// scalar.  Refusals (InputError, one line): members with different noise
// dimensions; steps that are not a multiple of the lcm of the coarsening
// factors; weak2 (three-point increments cannot be summed) with
// coarsen > 1, or mixed with Gaussian members; the schemes resolve_scheme
// refuses.  Lanes: all members run on simd::Batch when every model takes it,
// else one path at a time (lane_scalar_t); SL = double forces the scalar
// reference.  The step loop is not flattened (each member's scheme is chosen
// at run time; inlining every kernel of every member costs minutes of
// compile time for a few per cent).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "nhdiff/stochastic/batch_engine.hpp"

namespace nhdiff::stochastic {

/// No running integral (dimension 0).
struct NoIntegral {
  static constexpr int dim = 0;
};
/// Every path starts at the member's x0.
struct NoStart {};

/// One member of a coupled run.  `integral`, when not NoIntegral, is a
/// functor with `static constexpr int dim` and
///   template <class S> void operator()(const M& m, const StepTimes& st,
///       const StateOf<M, S>& before, const S* inc, const StateOf<M, S>& after,
///       Eigen::Matrix<S, dim, 1>& acc) const;
/// called after each of the member's steps (st its step: the coarse one for
/// a coarsened member; inc its increments: ΔW^0 .. ΔW^{k−1}, then ΔZ for
/// srk15 or V for weak2).  `start`, when not NoStart, is
///   void operator()(std::int64_t path, StateOf<M, double>& x) const;
/// called with x = x0 once per path (a pure function of the path index).
template <SdeModel M, class I = NoIntegral, class St = NoStart>
struct BatchMember {
  using Model = M;
  using Integral = I;
  using Start = St;
  const M* model = nullptr;
  BatchScheme scheme = BatchScheme::automatic;
  StateOf<M, double> x0;
  int coarsen = 1;
  I integral{};
  St start{};

  /// The same member with a running integral.
  template <class I2>
  BatchMember<M, I2, St> with_integral(I2 f) const {
    return {model, scheme, x0, coarsen, std::move(f), start};
  }
  /// The same member with a per-path start.
  template <class St2>
  BatchMember<M, I, St2> with_start(St2 f) const {
    return {model, scheme, x0, coarsen, integral, std::move(f)};
  }
};

/// A member: model m (held by reference: it must outlive the run), scheme,
/// start and step-size factor.
template <SdeModel M>
BatchMember<M> batch_member(const M& m, BatchScheme scheme, const StateOf<M, double>& x0,
                            int coarsen = 1) {
  return {&m, scheme, x0, coarsen, {}, {}};
}

namespace detail {

template <class T>
struct is_batch_member : std::false_type {};
template <class M, class I, class St>
struct is_batch_member<BatchMember<M, I, St>> : std::true_type {};

/// The block of one member: states and integrals structure-of-arrays
/// (coordinate-major, lane-minor) and, for a coarsened member, its pending
/// summed increments.
template <class Mb>
struct CoupledLanes {
  using M = typename Mb::Model;
  using Aligned = std::vector<double, xsimd::aligned_allocator<double, 64>>;
  static constexpr int I = Mb::Integral::dim;
  BatchScheme scheme;  // resolved
  int n = 0, d = 0, k = 0, npend = 0;
  Aligned x, acc, pend;  // pend: ΔW (k), then ΔZ (k) for srk15
  double pend_h = 0.0;
  CoupledLanes(const Mb& mb, int size)
      : scheme(resolve_scheme<M>(mb.scheme)),
        n(size),
        d(dim_of(*mb.model)),
        k(noise_dim_of(*mb.model)),
        npend(mb.coarsen > 1 ? (scheme == BatchScheme::srk15 ? 2 * k : k) : 0),
        x(static_cast<std::size_t>(d) * size),
        acc(static_cast<std::size_t>(I) * size, 0.0),
        pend(static_cast<std::size_t>(npend) * size, 0.0) {}
  double* coord(int i) { return x.data() + static_cast<std::ptrdiff_t>(i) * n; }
  double* integral(int i) { return acc.data() + static_cast<std::ptrdiff_t>(i) * n; }
  double* pending(int i) { return pend.data() + static_cast<std::ptrdiff_t>(i) * n; }
};

template <class S, class Mb>
StateOf<typename Mb::Model, S> load_member_state(const Mb& mb, CoupledLanes<Mb>& L, int l) {
  StateOf<typename Mb::Model, S> x = new_state<S>(*mb.model);
  for (int i = 0; i < L.d; ++i) x(i) = simd::load<S>(L.coord(i) + l);
  return x;
}
template <class S, class Mb>
Eigen::Matrix<S, Mb::Integral::dim, 1> load_member_integral(CoupledLanes<Mb>& L, int l) {
  Eigen::Matrix<S, Mb::Integral::dim, 1> a;
  for (int i = 0; i < Mb::Integral::dim; ++i) a(i) = simd::load<S>(L.integral(i) + l);
  return a;
}

/// One fine step s of member mb on the chunk at lane l.  Returns whether the
/// member stepped (a coarsened member steps at every c-th fine step); `ok` is
/// and-ed with the member's finiteness and domain, `nonfin` or-ed with its
/// non-finiteness.  New values are stored where `keep` (the joint path was
/// alive before the step): a lane stopped now keeps its last values, which
/// nothing reads again.
template <class S, class Mb, class Mask>
void coupled_member_step(const Mb& mb, CoupledLanes<Mb>& L, const std::vector<double>& grid, int s,
                         const StepTimes& fine, const double* z, int l, const Mask& keep, Mask& ok,
                         Mask& nonfin) {
  using M = typename Mb::Model;
  const M& m = *mb.model;
  const int k = L.k, n = L.n;
  constexpr int kInc = M::noise_dim > 0 ? batch_max_normals_per_step(M::noise_dim)
                                        : batch_max_normals_per_step(kMaxDynamicNoiseDim);
  S inc[kInc];
  batch_increments<S>(L.scheme, k, fine, z + l, n, inc);
  const int c = mb.coarsen;
  StepTimes st = fine;
  if (c > 1) {
    // Append this fine step to the pending sum: ΔZ first (it needs the ΔW
    // summed so far), then ΔW.
    const bool area = L.scheme == BatchScheme::srk15;
    for (int j = 0; j < k; ++j) {
      const S w = simd::load<S>(L.pending(j) + l);
      if (area) {
        const S zz = simd::load<S>(L.pending(k + j) + l) + inc[k + j] + fine.h * w;
        simd::store<S>(zz, L.pending(k + j) + l);
      }
      simd::store<S>(w + inc[j], L.pending(j) + l);
    }
    if ((s + 1) % c != 0) return;
    st = StepTimes(grid[s + 1 - c], grid[s + 1] - grid[s + 1 - c]);
    for (int j = 0; j < L.npend; ++j) {
      inc[j] = simd::load<S>(L.pending(j) + l);
      simd::store<S>(S(0.0), L.pending(j) + l);
    }
  }
  StateOf<M, S> x = load_member_state<S>(mb, L, l);
  const StateOf<M, S> before = x;
  batch_step<S>(m, L.scheme, st, x, inc);
  S sum = x(0);
  for (int i = 1; i < L.d; ++i) sum += x(i);
  const auto fin = simd::is_finite(sum);
  auto good = fin;
  if constexpr (HasDomain<M>) good = simd::mask_and(good, m.in_domain(x));
  ok = simd::mask_and(ok, good);
  nonfin = simd::mask_or(nonfin, simd::mask_not(fin));
  const auto store_ok = simd::mask_and(keep, good);
  for (int i = 0; i < L.d; ++i)
    simd::store<S>(simd::select(store_ok, x(i), before(i)), L.coord(i) + l);
  if constexpr (Mb::Integral::dim > 0) {
    Eigen::Matrix<S, Mb::Integral::dim, 1> a = load_member_integral<S>(L, l);
    const Eigen::Matrix<S, Mb::Integral::dim, 1> a_old = a;
    mb.integral(m, st, before, static_cast<const S*>(inc), x, a);
    for (int i = 0; i < Mb::Integral::dim; ++i)
      simd::store<S>(simd::select(store_ok, a(i), a_old(i)), L.integral(i) + l);
  }
}

template <class Mb>
void check_coupled_member(const Mb& mb, int index, int k) {
  using M = typename Mb::Model;
  const std::string who = "coupled member " + std::to_string(index);
  if (!mb.model) throw InputError(who + ": no model");
  check_model_dims(*mb.model, true);
  (void)resolve_scheme<M>(mb.scheme);
  if (mb.x0.size() != dim_of(*mb.model))
    throw InputError(who + ": the start has " + std::to_string(mb.x0.size()) +
                     " coordinates; the model has " + std::to_string(dim_of(*mb.model)));
  if (noise_dim_of(*mb.model) != k)
    throw InputError(who + ": noise dimension " + std::to_string(noise_dim_of(*mb.model)) +
                     " differs from member 0's " + std::to_string(k) +
                     " (members share one Brownian path)");
  if (mb.coarsen < 1) throw InputError(who + ": coarsen must be ≥ 1");
  if (mb.coarsen > 1 && resolve_scheme<M>(mb.scheme) == BatchScheme::weak2)
    throw InputError(who +
                     ": scheme weak2 uses discrete (three-point) increments, which cannot be "
                     "summed: coarsen must be 1");
}

}  // namespace detail

namespace detail {
/// The runner behind both run_batch_coupled overloads.  Dyn: the observable
/// is a CoupledObserve (per path, on doubles) of dimension dyn_odim;
/// otherwise a functor on the lanes' tuples.
template <class SL, bool Dyn, class Obs, class... Mbs>
EnsembleResult run_batch_coupled_impl(const EnsembleOptions& opt, const Obs& observe, int dyn_odim,
                                      const Mbs&... members) {
  static_assert(sizeof...(Mbs) >= 1, "run_batch_coupled: at least one member");
  static_assert((detail::is_batch_member<Mbs>::value && ...),
                "run_batch_coupled: members are BatchMember (batch_member(model, scheme, x0))");
  constexpr bool all_lanes = (BatchSdeModel<typename Mbs::Model> && ...);
  using S = std::conditional_t<std::is_void_v<SL>,
                               std::conditional_t<all_lanes, simd::Batch, double>, SL>;
  static_assert(std::is_same_v<S, double> || all_lanes,
                "run_batch_coupled: a member's functors do not take simd::Batch");
  constexpr int W = simd::lanes<S>::value;
  using XsT = std::tuple<StateOf<typename Mbs::Model, S>...>;
  using AsT = std::tuple<Eigen::Matrix<S, Mbs::Integral::dim, 1>...>;
  constexpr int odim_static = [] {
    if constexpr (Dyn)
      return -1;
    else
      return std::decay_t<decltype(std::declval<const Obs&>()(
          0.0, std::declval<const XsT&>(), std::declval<const AsT&>()))>::RowsAtCompileTime;
  }();
  static_assert(Dyn || odim_static > 0,
                "run_batch_coupled: the observable must return a fixed-size vector");
  if (Dyn && dyn_odim < 1)
    throw InputError("run_batch_coupled: observe_dim must be ≥ 1 with a CoupledObserve");
  const int odim = Dyn ? dyn_odim : odim_static;
  constexpr std::size_t K = sizeof...(Mbs);
  const auto& m0 = std::get<0>(std::forward_as_tuple(members...));
  const int k = noise_dim_of(*m0.model);
  {
    int idx = 0;
    (detail::check_coupled_member(members, idx++, k), ...);
  }
  const BatchScheme schemes[K] = {resolve_scheme<typename Mbs::Model>(members.scheme)...};
  const int coarsen[K] = {members.coarsen...};
  bool discrete = false, gaussian = false;
  int nz = 0;
  for (std::size_t i = 0; i < K; ++i) {
    (schemes[i] == BatchScheme::weak2 ? discrete : gaussian) = true;
    nz = std::max(nz, batch_normals_per_step(schemes[i], k));
  }
  if (discrete && gaussian)
    throw InputError(
        "run_batch_coupled: members with discrete (three-point, weak2) and Gaussian increments "
        "cannot share a path");
  detail::check_batch_run_options(opt);
  if (opt.observe) throw InputError("run_batch_coupled: the observable is an argument, not opt");
  const std::vector<double> times = detail::batch_output_times(opt);
  std::vector<double> bps;
  (
      [&] {
        for (double b : breakpoints_of(*members.model)) bps.push_back(b);
      }(),
      ...);
  std::vector<double> must = times;
  must.insert(must.end(), bps.begin(), bps.end());
  // With coarsened members the grid is the coarsest member's grid — the
  // uniform grid of steps / L steps with the output times and breakpoints
  // inserted, L the lcm of the coarsening factors — with every step cut into
  // L equal parts, so that every member's grid holds every output time and
  // breakpoint.  Without, it is run_batch_ensemble's grid.
  int L = 1;
  for (std::size_t m = 0; m < K; ++m) L = std::lcm(L, coarsen[m]);
  if (opt.steps % L != 0)
    throw InputError("run_batch_coupled: steps (" + std::to_string(opt.steps) +
                     ") must be a multiple of " + std::to_string(L) +
                     ", the least common multiple of the members' coarsening factors");
  const std::vector<double> grid = [&] {
    const std::vector<double> g = make_grid(opt.t0, opt.t_end, opt.steps / L, must);
    if (L == 1) return g;
    std::vector<double> f;
    f.reserve((g.size() - 1) * L + 1);
    for (std::size_t i = 0; i + 1 < g.size(); ++i)
      for (int j = 0; j < L; ++j) f.push_back(g[i] + (g[i + 1] - g[i]) * j / L);
    f.push_back(g.back());
    return f;
  }();
  const double eps = 1e-12 * (opt.t_end - opt.t0);
  auto grid_index = [&](double t) {
    auto it = std::min_element(grid.begin(), grid.end(), [&](double a, double b) {
      return std::abs(a - t) < std::abs(b - t);
    });
    return std::make_pair(static_cast<int>(it - grid.begin()), std::abs(*it - t) <= eps);
  };
  const int nt = static_cast<int>(times.size());
  std::vector<int> out_index(nt);
  for (int i = 0; i < nt; ++i) {
    const auto [gi, on] = grid_index(times[i]);
    if (!on) throw std::logic_error("output time not on grid");
    out_index[i] = gi;
  }
  // Every output time and breakpoint is a point of the coarsest grid, whose
  // points are the fine indices that are multiples of L: each member's grid
  // holds them by construction.
  const int B = opt.batch;
  const BatchNormals rng(opt.seed);
  auto run_block = [&](std::int64_t b, detail::BlockStats& bs) {
    std::tuple<detail::CoupledLanes<Mbs>...> lanes{detail::CoupledLanes<Mbs>(members, B)...};
    std::vector<double, xsimd::aligned_allocator<double, 64>> alive(static_cast<std::size_t>(B),
                                                                    1.0),
        z(static_cast<std::size_t>(nz) * B);
    std::vector<double> y(static_cast<std::size_t>(odim) * B);
    VecX yv(odim);
    std::vector<VecX> dxs(K), das(K);
    const std::int64_t p0 = b * B;
    const int nb = static_cast<int>(std::min<std::int64_t>(B, opt.paths - p0));
    // Starts: x0, then the member's per-path law on the block's real paths.
    auto fill = [&](const auto& mb, auto& L) {
      using Mb = std::decay_t<decltype(mb)>;
      for (int l = 0; l < B; ++l) {
        StateOf<typename Mb::Model, double> x = mb.x0;
        if constexpr (!std::is_same_v<typename Mb::Start, NoStart>) {
          if (l < nb) {
            mb.start(p0 + l, x);
            if (x.size() != L.d)
              throw InputError("coupled member: start(path, x) changed the state's dimension");
          }
        }
        for (int i = 0; i < L.d; ++i) L.coord(i)[l] = x(i);
      }
    };
    std::apply([&](auto&... L) { (fill(members, L), ...); }, lanes);
    int s = 0;
    for (int oi = 0; oi < nt; ++oi) {
      for (; s < out_index[oi]; ++s) {
        const StepTimes fine(grid[s], grid[s + 1] - grid[s]);
        rng.generate<S>(static_cast<std::uint64_t>(p0), B, static_cast<std::uint64_t>(s), nz,
                        z.data(), B);
        for (int l = 0; l < B; l += W) {
          const S code = simd::load<S>(alive.data() + l);
          const auto was = simd::value_to_mask(code);
          auto ok = was;
          auto nonfin = simd::value_to_mask(S(0.0));  // no member non-finite yet
          std::apply(
              [&](auto&... L) {
                (detail::coupled_member_step<S>(members, L, grid, s, fine, z.data(), l, was, ok,
                                                nonfin),
                 ...);
              },
              lanes);
          // The stop reason of a joint path stopped now: −1 when a member
          // turned non-finite, 0 when one left its domain; earlier stops
          // keep their code.
          simd::store<S>(simd::select(ok, S(1.0),
                                      simd::select(simd::mask_and(was, nonfin), S(-1.0),
                                                   simd::select(was, S(0.0), code))),
                         alive.data() + l);
        }
      }
      const double t = grid[s];
      if constexpr (!Dyn) {
        for (int l = 0; l < B; l += W) {
          const XsT xs = std::apply(
              [&](auto&... L) { return XsT{detail::load_member_state<S>(members, L, l)...}; },
              lanes);
          const AsT as = std::apply(
              [&](auto&... L) { return AsT{detail::load_member_integral<S>(L, l)...}; }, lanes);
          const auto v = observe(t, xs, as);
          for (int c = 0; c < odim; ++c) simd::store<S>(v(c), y.data() + c * B + l);
        }
      } else {
        // Per path, on doubles: the states and integrals of the live paths.
        for (int l = 0; l < nb; ++l) {
          if (alive[l] != 1.0) continue;
          std::size_t mi = 0;
          std::apply(
              [&](auto&... L) {
                (
                    [&](auto& Lm) {
                      dxs[mi].resize(Lm.d);
                      for (int i = 0; i < Lm.d; ++i) dxs[mi](i) = Lm.coord(i)[l];
                      das[mi].resize(Lm.I);
                      for (int i = 0; i < Lm.I; ++i) das[mi](i) = Lm.integral(i)[l];
                      ++mi;
                    }(L),
                    ...);
              },
              lanes);
          observe(t, dxs, das, yv);
          if (yv.size() != odim)
            throw InputError("run_batch_coupled: the observable returned " +
                             std::to_string(yv.size()) + " values; observe_dim is " +
                             std::to_string(odim));
          for (int c = 0; c < odim; ++c) y[static_cast<std::size_t>(c) * B + l] = yv(c);
        }
      }
      for (int l = 0; l < nb; ++l) {
        const double code = alive[l];
        bool good = code == 1.0, nonfinite = code == -1.0;
        if (good) {
          for (int c = 0; c < odim; ++c) yv(c) = y[static_cast<std::size_t>(c) * B + l];
          good = observable_ok(yv);
          if (!good) nonfinite = true;
        }
        if (!good) {
          alive[l] = nonfinite ? -1.0 : 0.0;
          ++bs.stopped[oi];
          bs.nonfinite[oi] += nonfinite;
          continue;
        }
        bs.at[oi].add(yv);
      }
    }
  };
  return detail::drive_blocks({opt.paths, B, times, grid, odim}, opt, run_block);
}
}  // namespace detail

/// Run a coupled ensemble of the batch members `members` (BatchMember, at
/// least one) and return the statistics of `observe` at the output times
/// (opt.times, or t_end).  From opt: paths, steps, t0, t_end, times, seed,
/// threads, batch (the block size, a multiple of BatchNormals::kChunk),
/// checkpoint/resume, parts, cancel and progress; observe, record_paths,
/// track_defect and scheme_options are not read (observe and record_paths
/// are refused when set).  `observe(t, xs, accs)` takes std::tuples of the
/// members' states and integrals on the lanes.
template <class SL = void, class Obs, class... Mbs>
requires(!std::is_convertible_v<Obs, CoupledObserve>) EnsembleResult
    run_batch_coupled(const EnsembleOptions& opt, const Obs& observe, const Mbs&... members) {
  return detail::run_batch_coupled_impl<SL, false>(opt, observe, -1, members...);
}

/// The same with the type-erased engine's per-path observable
/// (ensemble.hpp's CoupledObserve: y = φ(t, states, integrals) on doubles,
/// observe_dim values), called once per live path and output time, never per
/// step: for observables that are not worth compiling for lanes.
template <class SL = void, class... Mbs>
EnsembleResult run_batch_coupled(const EnsembleOptions& opt, const CoupledObserve& observe,
                                 int observe_dim, const Mbs&... members) {
  if (!observe) throw InputError("run_batch_coupled: an empty CoupledObserve");
  return detail::run_batch_coupled_impl<SL, true>(opt, observe, observe_dim, members...);
}

/// One model at two step sizes on one Brownian path: a member on o's grid
/// and one coarsened by `coarsen`, both from x0 under `scheme`;
/// `observe(t, {fine, coarse}, {}, y)` per path.  What a bias budget
/// |coarse − fine| + 2 se(coarse − fine) needs (SimulationSpec::batch_pair).
template <class SL = void, SdeModel M>
EnsembleResult run_batch_step_pair(const M& m, const StateOf<M, double>& x0,
                                   const EnsembleOptions& o, BatchScheme scheme, int coarsen,
                                   const CoupledObserve& observe, int observe_dim) {
  return run_batch_coupled<SL>(o, observe, observe_dim, batch_member(m, scheme, x0),
                               batch_member(m, scheme, x0, coarsen));
}

}  // namespace nhdiff::stochastic
