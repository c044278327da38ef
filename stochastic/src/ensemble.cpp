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
  ++n_;
  VecX delta = y - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_.noalias() += delta * (y - mean_).transpose();
}

void RunningStats::merge(const RunningStats& o) {
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  const double na = static_cast<double>(n_), nb = static_cast<double>(o.n_);
  const double n = na + nb;
  VecX delta = o.mean_ - mean_;
  mean_ += delta * (nb / n);
  m2_ += o.m2_ + (delta * delta.transpose()) * (na * nb / n);
  n_ += o.n_;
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
  scheme.check(sys, opt.scheme_options);
  if (opt.paths < 1) throw InputError("--paths must be ≥ 1");
  if (x0.size() != sys.dim) throw InputError("initial state has the wrong dimension");
  if (opt.observe && opt.observe_dim < 0)
    throw InputError("EnsembleOptions: observe_dim must be set with observe");
  std::vector<double> times = opt.times;
  if (times.empty()) times.push_back(opt.t_end);
  for (double t : times)
    if (!(t > opt.t0) || t > opt.t_end * (1 + 1e-15) + 1e-300)
      throw InputError("--times: every time must lie in (t0, t-end]");
  std::sort(times.begin(), times.end());
  std::vector<double> must = times;
  for (double b : sys.breakpoints) must.push_back(b);
  std::vector<double> grid = make_grid(opt.t0, opt.t_end, opt.steps, must);
  // grid index of each output time
  const double eps = 1e-12 * (opt.t_end - opt.t0);
  std::vector<int> out_index(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    auto it = std::min_element(grid.begin(), grid.end(), [&](double a, double b) {
      return std::abs(a - times[i]) < std::abs(b - times[i]);
    });
    if (std::abs(*it - times[i]) > eps) throw std::logic_error("output time not on grid");
    out_index[i] = static_cast<int>(it - grid.begin());
  }
  const int nsteps = static_cast<int>(grid.size()) - 1;
  const int odim = opt.observe ? opt.observe_dim : sys.dim;
  const int batch = std::max(1, opt.batch);
  const std::int64_t nblocks = (opt.paths + batch - 1) / batch;
  std::vector<BlockStats> blocks(static_cast<std::size_t>(nblocks));
  const Philox rng(opt.seed);
  const RandomKind kind = scheme.random_kind();
  const bool lie_defect = opt.track_defect && sys.lie && sys.lie->defect;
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
    MatX X(sys.dim, nb);  // structure of arrays over the block's paths
    for (int j = 0; j < nb; ++j) X.col(j) = x0;
    std::vector<char> alive(nb, 1);
    Workspace ws;
    Increment inc;
    VecX x, y;
    std::size_t next_out = 0;
    for (int s = 0; s < nsteps && next_out < times.size(); ++s) {
      const double t = grid[s], h = grid[s + 1] - grid[s];
      for (int j = 0; j < nb; ++j) {
        if (!alive[j]) continue;
        draw_increment(rng, kind, static_cast<std::uint64_t>(p0 + j), static_cast<std::uint64_t>(s),
                       h, sys.noise_dim, inc);
        x = X.col(j);
        scheme.step(sys, opt.scheme_options, t, h, inc, x, ws);
        if (sys.post_step) sys.post_step(t + h, x);
        if (!x.allFinite() || (sys.in_domain && !sys.in_domain(t + h, x))) {
          alive[j] = 0;
          continue;
        }
        X.col(j) = x;
      }
      while (next_out < times.size() && out_index[next_out] == s + 1) {
        for (int j = 0; j < nb; ++j) {
          if (!alive[j]) {
            ++bs.stopped[next_out];
            continue;
          }
          x = X.col(j);
          if (opt.observe) {
            opt.observe(grid[s + 1], x, y);
            if (!y.allFinite()) {
              alive[j] = 0;
              ++bs.stopped[next_out];
              continue;
            }
            bs.at[next_out].add(y);
          } else {
            bs.at[next_out].add(x);
          }
          if (p0 + j < nkept)
            kept[static_cast<std::size_t>(p0 + j)].row(static_cast<int>(next_out)) =
                (opt.observe ? y : x).transpose();
        }
        ++next_out;
      }
    }
    if (lie_defect) {
      const int N = sys.lie->N;
      for (int j = 0; j < nb; ++j)
        if (alive[j]) {
          MatX g = Eigen::Map<const MatX>(X.col(j).data(), N, N);
          bs.max_defect = std::max(bs.max_defect, sys.lie->defect(g));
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
