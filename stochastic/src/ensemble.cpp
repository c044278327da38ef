// Ensemble runner (ensemble.hpp).
#include "nhdiff/stochastic/ensemble.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

namespace nhdiff::stochastic {

RunningStats::RunningStats(int dim) : mean_(VecX::Zero(dim)), m2_(MatX::Zero(dim, dim)) {}

void RunningStats::add(const VecX& y) {
  if (scratch_.size() != mean_.size()) scratch_.resize(mean_.size());
  welford::add(n_, mean_.data(), m2_.data(), y.data(), dim(), scratch_.data());
}

void RunningStats::merge(const RunningStats& o) {
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  if (scratch_.size() != mean_.size()) scratch_.resize(mean_.size());
  welford::merge(n_, mean_.data(), m2_.data(), o.n_, o.mean_.data(), o.m2_.data(), dim(),
                 scratch_.data());
}

MatX RunningStats::covariance() const {
  if (n_ < 2) return MatX::Zero(dim(), dim());
  return m2_ / static_cast<double>(n_ - 1);
}

VecX RunningStats::stderr_of_mean() const {
  if (n_ < 2) return VecX::Zero(dim());
  return (m2_.diagonal() / (static_cast<double>(n_ - 1) * static_cast<double>(n_))).cwiseSqrt();
}

std::vector<double> make_grid(double t0, double t_end, int steps,
                              const std::vector<double>& must_contain) {
  if (!(t_end > t0)) throw InputError("--t-end must be greater than the start time");
  if (steps < 1) throw InputError("--steps must be ≥ 1");
  const double span = t_end - t0, eps = 1e-12 * span;
  std::vector<double> g(steps + 1);
  for (int i = 0; i <= steps; ++i) g[i] = t0 + span * (static_cast<double>(i) / steps);
  g.back() = t_end;
  for (double p : must_contain) {
    if (!(p > t0 + eps) || p > t_end + eps) continue;
    auto it = std::lower_bound(g.begin(), g.end(), p);
    bool near = (it != g.end() && std::abs(*it - p) <= eps) ||
                (it != g.begin() && std::abs(*(it - 1) - p) <= eps);
    if (!near) g.insert(it, p);
  }
  return g;
}

namespace {
struct BlockStats {
  std::vector<RunningStats> at;       // per output time
  std::vector<std::int64_t> stopped;  // per output time
  double max_defect = 0.0;
};

BlockStats merge_tree(std::vector<BlockStats>& b, std::size_t lo, std::size_t hi) {
  if (hi - lo == 1) return b[lo];
  const std::size_t mid = lo + (hi - lo) / 2;
  BlockStats L = merge_tree(b, lo, mid);
  BlockStats R = merge_tree(b, mid, hi);
  for (std::size_t i = 0; i < L.at.size(); ++i) {
    L.at[i].merge(R.at[i]);
    L.stopped[i] += R.stopped[i];
  }
  L.max_defect = std::max(L.max_defect, R.max_defect);
  return L;
}
}  // namespace

EnsembleResult run_ensemble(const System& sys, const Scheme& scheme, const VecX& x0,
                            const EnsembleOptions& opt) {
  if (opt.observe && opt.observe_dim < 0)
    throw InputError("EnsembleOptions: observe_dim must be set with observe");
  CoupledMember m;
  m.system = &sys;
  m.scheme = &scheme;
  m.x0 = x0;
  m.scheme_options = opt.scheme_options;
  CoupledObserve obs;
  if (opt.observe)
    obs = [&opt](double t, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      opt.observe(t, x[0], y);
    };
  EnsembleOptions o = opt;
  o.observe = nullptr;
  return run_coupled_ensemble({m}, obs, opt.observe ? opt.observe_dim : -1, o);
}

namespace {
/// inc ← inc followed by next (a step of length h_next): ΔW adds; ΔZ of the
/// union is ΔZ₁ + ΔZ₂ + ΔW₁ h₂ (∫(W − W_t) ds over the second part carries
/// the first part's displacement).
void append_increment(Increment& inc, double& h, const Increment& next, double h_next,
                      bool area) {
  if (area) inc.dZ += next.dZ + inc.dW * h_next;
  inc.dW += next.dW;
  h += h_next;
}
}  // namespace

EnsembleResult run_coupled_ensemble(const std::vector<CoupledMember>& members,
                                    const CoupledObserve& observe, int observe_dim,
                                    const EnsembleOptions& opt) {
  if (members.empty()) throw InputError("run_coupled_ensemble: no members");
  const std::size_t K = members.size();
  const int k = members[0].system ? members[0].system->noise_dim : 0;
  bool area = false, discrete = false, gaussian = false;
  for (std::size_t m = 0; m < K; ++m) {
    const CoupledMember& mb = members[m];
    const std::string who = "coupled member " + std::to_string(m);
    if (!mb.system || !mb.scheme) throw InputError(who + ": system and scheme must be set");
    mb.scheme->check(*mb.system, mb.scheme_options);
    if (mb.x0.size() != mb.system->dim)
      throw InputError(K == 1 ? std::string("initial state has the wrong dimension")
                              : who + ": initial state has the wrong dimension");
    if (mb.system->noise_dim != k)
      throw InputError(who + ": noise dimension " + std::to_string(mb.system->noise_dim) +
                       " differs from member 0's " + std::to_string(k) +
                       " (members share one Brownian path)");
    if (mb.coarsen < 1) throw InputError(who + ": coarsen must be ≥ 1");
    if (mb.integral_dim < 0 || (mb.integral_dim > 0 && !mb.integral))
      throw InputError(who + ": integral_dim > 0 needs an integral function");
    const RandomKind rk = mb.scheme->random_kind();
    if (rk == RandomKind::three_point) {
      discrete = true;
      if (mb.coarsen != 1)
        throw InputError(who + ": scheme " + mb.scheme->name() +
                         " uses discrete increments, which cannot be summed: coarsen must be 1");
    } else {
      gaussian = true;
      if (rk == RandomKind::gaussian_area) area = true;
    }
  }
  if (discrete && gaussian)
    throw InputError("run_coupled_ensemble: members with discrete (three-point) and Gaussian "
                     "increments cannot share a path");
  const RandomKind kind =
      discrete ? RandomKind::three_point : (area ? RandomKind::gaussian_area : RandomKind::gaussian);
  if (opt.paths < 1) throw InputError("--paths must be ≥ 1");
  if (observe && observe_dim < 0)
    throw InputError("run_coupled_ensemble: observe_dim must be set with observe");
  std::vector<double> times = opt.times;
  if (times.empty()) times.push_back(opt.t_end);
  for (double t : times)
    if (!(t > opt.t0) || t > opt.t_end * (1 + 1e-15) + 1e-300)
      throw InputError("--times: every time must lie in (t0, t-end]");
  std::sort(times.begin(), times.end());
  std::vector<double> must = times;
  for (const CoupledMember& mb : members)
    for (double b : mb.system->breakpoints) must.push_back(b);
  std::vector<double> grid = make_grid(opt.t0, opt.t_end, opt.steps, must);
  // grid index of each output time
  const double eps = 1e-12 * (opt.t_end - opt.t0);
  auto grid_index = [&](double t) {
    auto it = std::min_element(grid.begin(), grid.end(), [&](double a, double b) {
      return std::abs(a - t) < std::abs(b - t);
    });
    return std::make_pair(static_cast<int>(it - grid.begin()), std::abs(*it - t) <= eps);
  };
  std::vector<int> out_index(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto [gi, on] = grid_index(times[i]);
    if (!on) throw std::logic_error("output time not on grid");
    out_index[i] = gi;
  }
  // A coarsened member's grid: every c-th point; outputs and breakpoints on it.
  for (std::size_t m = 0; m < K; ++m) {
    const int c = members[m].coarsen;
    if (c == 1) continue;
    for (std::size_t i = 0; i < times.size(); ++i)
      if (out_index[i] % c != 0)
        throw InputError("coupled member " + std::to_string(m) + " (coarsen " + std::to_string(c) +
                         "): output time " + std::to_string(times[i]) +
                         " is not a point of its grid (fine index " + std::to_string(out_index[i]) +
                         "); choose steps so that it is");
    for (const CoupledMember& mb : members)
      for (double b : mb.system->breakpoints) {
        const auto [gi, on] = grid_index(b);
        if (on && gi % c != 0)
          throw InputError("coupled member " + std::to_string(m) + " (coarsen " +
                           std::to_string(c) + "): breakpoint " + std::to_string(b) +
                           " is not a point of its grid");
      }
  }
  const int nsteps = static_cast<int>(grid.size()) - 1;
  int stacked = 0;
  for (const CoupledMember& mb : members) stacked += mb.system->dim;
  const int odim = observe ? observe_dim : stacked;
  const int batch = std::max(1, opt.batch);
  const std::int64_t nblocks = (opt.paths + batch - 1) / batch;
  std::vector<BlockStats> blocks(static_cast<std::size_t>(nblocks));
  const Philox rng(opt.seed);
  if (opt.record_paths < 0) throw InputError("record_paths must be ≥ 0");
  // Kept paths: each is written by the one block that runs it.
  std::vector<MatX> kept(static_cast<std::size_t>(std::min(opt.record_paths, opt.paths)),
                         MatX::Constant(static_cast<int>(times.size()), odim,
                                        std::numeric_limits<double>::quiet_NaN()));
  const std::int64_t nkept = static_cast<std::int64_t>(kept.size());

  auto run_block = [&](std::int64_t b) {
    const std::int64_t p0 = b * batch;
    const int nb = static_cast<int>(std::min<std::int64_t>(batch, opt.paths - p0));
    BlockStats bs;
    bs.at.assign(times.size(), RunningStats(odim));
    bs.stopped.assign(times.size(), 0);
    // Per member: states and integrals as structure of arrays over the
    // block's paths; for coarsened members the pending summed increment.
    std::vector<MatX> X(K), A(K);
    VecX x, before, acc, y;
    std::vector<std::vector<Increment>> pend(K);
    std::vector<std::vector<double>> pend_h(K);
    for (std::size_t m = 0; m < K; ++m) {
      X[m].resize(members[m].system->dim, nb);
      for (int j = 0; j < nb; ++j) {
        if (!members[m].start) {
          X[m].col(j) = members[m].x0;
          continue;
        }
        x = members[m].x0;
        members[m].start(p0 + j, x);
        if (x.size() != members[m].system->dim)
          throw InputError("coupled member " + std::to_string(m) +
                           ": start(path, x) changed the state's dimension");
        X[m].col(j) = x;
      }
      A[m] = MatX::Zero(members[m].integral_dim, nb);
      if (members[m].coarsen > 1) {
        pend[m].resize(static_cast<std::size_t>(nb));
        pend_h[m].assign(static_cast<std::size_t>(nb), 0.0);
      }
    }
    std::vector<char> alive(nb, 1);
    std::vector<Workspace> ws(K);
    Increment inc;
    std::vector<VecX> xs(K), accs(K);
    auto advance = [&](std::size_t m, int j, double t, double h, const Increment& in) {
      const CoupledMember& mb = members[m];
      x = X[m].col(j);
      if (mb.integral) before = x;
      mb.scheme->step(*mb.system, mb.scheme_options, t, h, in, x, ws[m]);
      if (mb.system->post_step) mb.system->post_step(t + h, x);
      if (!x.allFinite() || (mb.system->in_domain && !mb.system->in_domain(t + h, x)))
        return false;
      X[m].col(j) = x;
      if (mb.integral) {
        acc = A[m].col(j);
        mb.integral(t, h, before, in, x, acc);
        A[m].col(j) = acc;
      }
      return true;
    };
    std::size_t next_out = 0;
    for (int s = 0; s < nsteps && next_out < times.size(); ++s) {
      const double t = grid[s], h = grid[s + 1] - grid[s];
      for (int j = 0; j < nb; ++j) {
        if (!alive[j]) continue;
        draw_increment(rng, kind, static_cast<std::uint64_t>(p0 + j), static_cast<std::uint64_t>(s),
                       h, k, inc);
        for (std::size_t m = 0; m < K && alive[j]; ++m) {
          const int c = members[m].coarsen;
          if (c == 1) {
            if (!advance(m, j, t, h, inc)) alive[j] = 0;
            continue;
          }
          Increment& pi = pend[m][static_cast<std::size_t>(j)];
          double& ph = pend_h[m][static_cast<std::size_t>(j)];
          if (s % c == 0) {
            pi = inc;
            ph = h;
          } else {
            append_increment(pi, ph, inc, h, area);
          }
          if ((s + 1) % c == 0 && !advance(m, j, grid[s + 1 - c], ph, pi)) alive[j] = 0;
        }
      }
      while (next_out < times.size() && out_index[next_out] == s + 1) {
        for (int j = 0; j < nb; ++j) {
          if (!alive[j]) {
            ++bs.stopped[next_out];
            continue;
          }
          if (observe) {
            for (std::size_t m = 0; m < K; ++m) {
              xs[m] = X[m].col(j);
              accs[m] = A[m].col(j);
            }
            observe(grid[s + 1], xs, accs, y);
            if (!y.allFinite()) {
              alive[j] = 0;
              ++bs.stopped[next_out];
              continue;
            }
          } else if (K == 1) {
            y = X[0].col(j);
          } else {
            y.resize(stacked);
            int off = 0;
            for (std::size_t m = 0; m < K; ++m) {
              y.segment(off, X[m].rows()) = X[m].col(j);
              off += static_cast<int>(X[m].rows());
            }
          }
          bs.at[next_out].add(y);
          if (p0 + j < nkept)
            kept[static_cast<std::size_t>(p0 + j)].row(static_cast<int>(next_out)) = y.transpose();
        }
        ++next_out;
      }
    }
    if (opt.track_defect) {
      for (std::size_t m = 0; m < K; ++m) {
        const System& sys = *members[m].system;
        if (!(sys.lie && sys.lie->defect)) continue;
        const int N = sys.lie->N;
        for (int j = 0; j < nb; ++j)
          if (alive[j]) {
            MatX g = Eigen::Map<const MatX>(X[m].col(j).data(), N, N);
            bs.max_defect = std::max(bs.max_defect, sys.lie->defect(g));
          }
      }
    }
    blocks[static_cast<std::size_t>(b)] = std::move(bs);
  };

  int nthreads = opt.threads > 0
                     ? opt.threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  nthreads = static_cast<int>(std::min<std::int64_t>(nthreads, nblocks));
  std::atomic<std::int64_t> next{0}, done{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false}, stop{false};
  std::mutex mu;
  std::condition_variable cv;
  int running = 0;  // workers not yet returned (guarded by mu)
  auto worker = [&] {
    for (;;) {
      const std::int64_t b = next.fetch_add(1);
      if (b >= nblocks || failed.load() || stop.load()) break;
      try {
        run_block(b);
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
        break;
      }
      done.fetch_add(1);
    }
    std::lock_guard<std::mutex> lk(mu);
    --running;
    cv.notify_all();
  };
  // With a progress line or a cancel hook the calling thread only watches;
  // otherwise it is worker 0.
  const bool watch = opt.progress || static_cast<bool>(opt.cancel);
  std::vector<std::thread> pool;
  {
    std::lock_guard<std::mutex> lk(mu);
    running = nthreads;
  }
  for (int i = watch ? 0 : 1; i < nthreads; ++i) pool.emplace_back(worker);
  if (watch) {
    const auto start = std::chrono::steady_clock::now();
    auto last_print = start;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(mu);
        if (cv.wait_for(lk, std::chrono::milliseconds(50), [&] { return running == 0; })) break;
      }
      if (opt.cancel && !stop.load() && opt.cancel()) stop.store(true);
      const auto now = std::chrono::steady_clock::now();
      if (opt.progress && now - last_print >= std::chrono::milliseconds(200)) {
        last_print = now;
        std::fprintf(stderr, "\rsimulate: %lld/%lld blocks, %.1f s",
                     static_cast<long long>(done.load()), static_cast<long long>(nblocks),
                     std::chrono::duration<double>(now - start).count());
      }
    }
    if (opt.progress) std::fprintf(stderr, "\n");
  } else {
    worker();
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  if (stop.load() && done.load() < nblocks) throw Cancelled();

  BlockStats all = merge_tree(blocks, 0, blocks.size());
  EnsembleResult r;
  r.times = times;
  r.grid = grid;
  r.paths = opt.paths;
  const int nt = static_cast<int>(times.size());
  r.mean = MatX::Zero(nt, odim);
  r.stderr_ = MatX::Zero(nt, odim);
  r.p_stopped = VecX::Zero(nt);
  r.p_stopped_stderr = VecX::Zero(nt);
  for (int i = 0; i < nt; ++i) {
    const RunningStats& st = all.at[i];
    r.survivors.push_back(st.count());
    if (st.count() > 0) {
      r.mean.row(i) = st.mean().transpose();
      r.stderr_.row(i) = st.stderr_of_mean().transpose();
    }
    r.cov.push_back(st.covariance());
    const double p = static_cast<double>(all.stopped[i]) / static_cast<double>(opt.paths);
    r.p_stopped(i) = p;
    r.p_stopped_stderr(i) = std::sqrt(p * (1 - p) / static_cast<double>(opt.paths));
  }
  r.max_defect = all.max_defect;
  r.sample_paths = std::move(kept);
  return r;
}

}  // namespace nhdiff::stochastic
