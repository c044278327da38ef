// Ensemble runner (ensemble.hpp).
#include "nhdiff/stochastic/ensemble.hpp"

#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/mutation.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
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

RunningStats RunningStats::from_state(std::int64_t n, VecX mean, MatX m2) {
  if (n < 0 || m2.rows() != mean.size() || m2.cols() != mean.size())
    throw InputError(
        "RunningStats::from_state: count must be >= 0 and the co-moment matrix dim x dim");
  RunningStats r;
  r.n_ = n;
  r.mean_ = std::move(mean);
  r.m2_ = std::move(m2);
  return r;
}

MatX RunningStats::covariance() const {
  if (n_ < 2) return MatX::Zero(dim(), dim());
  return m2_ / static_cast<double>(n_ - 1);
}

VecX RunningStats::stderr_of_mean() const {
  if (n_ < 2) return VecX::Zero(dim());
  // mutant: the standard error off by a factor √2 (variance of a difference read for one)
  const double f = NHDIFF_MUTANT("stderr_off_by_sqrt2") ? std::sqrt(2.0) : 1.0;
  return f * (m2_.diagonal() / (static_cast<double>(n_ - 1) * static_cast<double>(n_))).cwiseSqrt();
}

std::vector<double> make_grid(double t0, double t_end, int steps,
                              const std::vector<double>& must_contain) {
  if (!(t_end > t0)) throw InputError("--t-end must be greater than the start time");
  check_integer("--steps", steps, 1, kMaxSteps);
  if (!std::isfinite(t0) || !std::isfinite(t_end))
    throw InputError("--t-end: the time interval [" + std::to_string(t0) + ", " +
                     std::to_string(t_end) + "] is not finite");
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
using detail::BlockStats;

/// left ← left ∘ right (the merge of a node's two children, left first).
void merge_into(BlockStats& L, const BlockStats& R) {
  if (NHDIFF_MUTANT("merge_drops_block")) return;  // mutant: the right child's block is lost
  for (std::size_t i = 0; i < L.at.size(); ++i) {
    L.at[i].merge(R.at[i]);
    L.stopped[i] += R.stopped[i];
    L.nonfinite[i] += R.nonfinite[i];
  }
  L.max_defect = std::max(L.max_defect, R.max_defect);
}

/// The fixed merge tree over blocks [0, n): node [lo, hi) has children
/// [lo, mid) and [mid, hi), mid = lo + (hi − lo)/2, and is the left child
/// merged with the right one.  Finished blocks are inserted as leaves; a
/// node whose sibling is pending is merged with it at once and moves up.
/// So the result is the same for any finishing order (thread count,
/// resumed runs), and only nodes still waiting for a sibling are held:
/// O(threads · log n) of them while blocks are handed out in order.
class MergeTree {
 public:
  explicit MergeTree(std::int64_t n) : n_(n) {}
  using Range = std::pair<std::int64_t, std::int64_t>;

  void insert(Range node, BlockStats st) {
    for (;;) {
      if (node.first == 0 && node.second == n_) {
        root_ = std::move(st);
        have_root_ = true;
        return;
      }
      bool left = false;
      const Range parent = parent_of(node, left);
      const std::int64_t mid = parent.first + (parent.second - parent.first) / 2;
      const Range sib = left ? Range{mid, parent.second} : Range{parent.first, mid};
      auto it = pending_.find(sib);
      if (it == pending_.end()) {
        pending_.emplace(node, std::move(st));
        return;
      }
      if (left) {
        merge_into(st, it->second);
      } else {
        BlockStats L = std::move(it->second);
        merge_into(L, st);
        st = std::move(L);
      }
      pending_.erase(it);
      node = parent;
    }
  }
  bool complete() const { return have_root_; }
  BlockStats& root() { return root_; }
  /// Nodes held (for checkpoints): all finished blocks, each in one node.
  std::vector<std::pair<Range, BlockStats>> snapshot() const {
    std::vector<std::pair<Range, BlockStats>> out(pending_.begin(), pending_.end());
    if (have_root_) out.push_back({Range{0, n_}, root_});
    return out;
  }
  std::size_t held() const { return pending_.size(); }

 private:
  Range parent_of(Range node, bool& left) const {
    std::int64_t a = 0, b = n_;
    for (;;) {
      const std::int64_t mid = a + (b - a) / 2;
      if (node.first == a && node.second == mid) {
        left = true;
        return {a, b};
      }
      if (node.first == mid && node.second == b) {
        left = false;
        return {a, b};
      }
      if (node.second <= mid)
        b = mid;
      else if (node.first >= mid)
        a = mid;
      else
        throw std::logic_error("merge tree: range is not a node");
      if (b - a < 1) throw std::logic_error("merge tree: range is not a node");
    }
  }
  std::int64_t n_;
  std::map<Range, BlockStats> pending_;
  BlockStats root_;
  bool have_root_ = false;
};

// ---- checkpoint files -------------------------------------------------------
// Text, exact: every double as a C99 hex float.  Layout:
//   nhdiff-ensemble-checkpoint 2
//   key <bytes>            (then the key, then a newline)
//   blocks <n> times <T> dim <d>
//   nodes <K>
//   node <lo> <hi> <max_defect>      (K times, each followed by, per time:)
//     <stopped> <non-finite> <count> <mean: d numbers> <co-moment: d*d numbers, column-major>
//   crc32 <8 hex digits>             (zlib's CRC-32 of every byte before this line)
// (Format 1 had no non-finite count and no checksum; its files are refused
// by name.)  A run with a checkpoint holds an flock on FILE.lock for its
// lifetime, so a second run on the same file is refused at start; the
// kernel drops the lock of a killed run, so --resume after a kill proceeds.
constexpr const char* kCheckpointMagic = "nhdiff-ensemble-checkpoint";

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

double read_double(std::istream& in, const std::string& file) {
  std::string tok;
  if (!(in >> tok)) throw InputError("--resume: checkpoint " + file + " is truncated");
  char* end = nullptr;
  const double x = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0')
    throw InputError("--resume: checkpoint " + file + " has a malformed number '" + tok + "'");
  return x;
}

/// The CRC-32 (zlib's) of a byte string, as 8 hex digits.
std::string crc32_hex(const std::string& bytes) {
  uLong c = crc32(0L, Z_NULL, 0);
  std::size_t off = 0;
  while (off < bytes.size()) {  // zlib takes at most UINT_MAX bytes a call
    const std::size_t n = std::min<std::size_t>(bytes.size() - off, 1u << 30);
    c = crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + off), static_cast<uInt>(n));
    off += n;
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08lx", static_cast<unsigned long>(c));
  return buf;
}

void serialize_body(std::ostream& out, const std::string& key, std::int64_t nblocks,
                    std::size_t ntimes, int dim,
                    const std::vector<std::pair<MergeTree::Range, BlockStats>>& nodes);

/// The nodes as a checkpoint text: the body, then "crc32 <8 hex digits>"
/// over every byte before that line.
void serialize_nodes(std::ostream& out, const std::string& key, std::int64_t nblocks,
                     std::size_t ntimes, int dim,
                     const std::vector<std::pair<MergeTree::Range, BlockStats>>& nodes) {
  std::ostringstream body;
  serialize_body(body, key, nblocks, ntimes, dim, nodes);
  const std::string b = body.str();
  out << b << "crc32 " << crc32_hex(b) << "\n";
}

void serialize_body(std::ostream& out, const std::string& key, std::int64_t nblocks,
                    std::size_t ntimes, int dim,
                    const std::vector<std::pair<MergeTree::Range, BlockStats>>& nodes) {
  out << kCheckpointMagic << " 2\nkey " << key.size() << "\n"
      << key << "\n"
      << "blocks " << nblocks << " times " << ntimes << " dim " << dim << "\n"
      << "nodes " << nodes.size() << "\n";
  for (const auto& [r, st] : nodes) {
    out << "node " << r.first << " " << r.second << " " << hex(st.max_defect) << "\n";
    for (std::size_t i = 0; i < ntimes; ++i) {
      const RunningStats& rs = st.at[i];
      out << st.stopped[i] << " " << st.nonfinite[i] << " " << rs.count();
      for (int j = 0; j < dim; ++j) out << " " << hex(rs.count() > 0 ? rs.mean()(j) : 0.0);
      for (int j = 0; j < dim * dim; ++j)
        out << " " << hex(rs.count() > 0 && rs.comoment().size() ? rs.comoment().data()[j] : 0.0);
      out << "\n";
    }
  }
}

void write_checkpoint(const std::string& file, const std::string& key, std::int64_t nblocks,
                      std::size_t ntimes, int dim,
                      const std::vector<std::pair<MergeTree::Range, BlockStats>>& nodes) {
  // A temp name of this process's own (two processes writing beside the
  // same file never share one; the run lock refuses the second run anyway).
  static std::atomic<unsigned> serial{0};
  const std::string tmp = file + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
                          std::to_string(serial.fetch_add(1));
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw InputError("checkpoint: cannot write " + tmp);
    serialize_nodes(out, key, nblocks, ntimes, dim, nodes);
    out.flush();
    out.close();
    if (!out) {
      std::remove(
          tmp.c_str());  // nothing half-written is left behind; the previous checkpoint stays
      throw InputError("checkpoint: writing " + tmp +
                       " failed (the disk is full or a file-size limit was hit); " + file +
                       " keeps the previous checkpoint");
    }
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("checkpoint: cannot rename " + tmp + " to " + file);
  }
}

std::vector<std::pair<MergeTree::Range, BlockStats>> parse_body(std::istream& in,
                                                                const std::string& file,
                                                                const std::string& key,
                                                                std::int64_t nblocks,
                                                                std::size_t ntimes, int dim);

/// Verify the checksum line of a checkpoint text, then parse its body.
std::vector<std::pair<MergeTree::Range, BlockStats>> parse_nodes(std::istream& in,
                                                                 const std::string& file,
                                                                 const std::string& key,
                                                                 std::int64_t nblocks,
                                                                 std::size_t ntimes, int dim) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind(kCheckpointMagic, 0) != 0)
    throw InputError("--resume: " + file + " is not an nhdiff ensemble checkpoint");
  {
    std::istringstream head(text.substr(0, 64));
    std::string magic;
    int version = 0;
    head >> magic >> version;
    if (version != 2)
      throw InputError("--resume: " + file + " is an nhdiff ensemble checkpoint of format " +
                       std::to_string(version) +
                       "; this nhdiff reads format 2 (rerun without --resume)");
  }
  const std::size_t pos = text.rfind("\ncrc32 ");
  if (pos == std::string::npos || text.size() < pos + 8 + 8 || text.back() != '\n')
    throw InputError("--resume: checkpoint " + file +
                     " is truncated (no checksum line at its end)");
  const std::string body = text.substr(0, pos + 1),
                    want = text.substr(pos + 7, text.size() - pos - 8);
  if (crc32_hex(body) != want)
    throw InputError("--resume: checkpoint " + file + " is corrupt: its checksum " + want +
                     " does not match its " + "contents (" + crc32_hex(body) +
                     "); it was changed or damaged after it was written");
  std::istringstream bin(body);
  return parse_body(bin, file, key, nblocks, ntimes, dim);
}

std::vector<std::pair<MergeTree::Range, BlockStats>> parse_body(std::istream& in,
                                                                const std::string& file,
                                                                const std::string& key,
                                                                std::int64_t nblocks,
                                                                std::size_t ntimes, int dim) {
  std::string magic, word;
  int version = 0;
  in >> magic >> version;
  if (magic != kCheckpointMagic)
    throw InputError("--resume: " + file + " is not an nhdiff ensemble checkpoint");
  if (version != 2)
    throw InputError("--resume: " + file + " is an nhdiff ensemble checkpoint of format " +
                     std::to_string(version) +
                     "; this nhdiff reads format 2 (rerun without --resume)");
  std::size_t klen = 0;
  in >> word >> klen;
  if (word != "key") throw InputError("--resume: checkpoint " + file + " is malformed (key)");
  in.get();
  std::string k(klen, '\0');
  in.read(k.data(), static_cast<std::streamsize>(klen));
  if (k != key) {
    // Name the first differing item of the two descriptions (space-separated).
    std::istringstream a(k), b(key);
    std::string ta, tb;
    for (;;) {
      const bool ga = static_cast<bool>(a >> ta), gb = static_cast<bool>(b >> tb);
      if (!ga || !gb || ta != tb) {
        if (!ga) ta = "(nothing)";
        if (!gb) tb = "(nothing)";
        break;
      }
    }
    throw InputError("--resume: checkpoint " + file + " was made with other arguments (it has " +
                     ta + ", this run " + tb + ")");
  }
  std::int64_t nb = 0;
  std::size_t nt = 0;
  int d = 0;
  std::string w1, w2, w3;
  in >> w1 >> nb >> w2 >> nt >> w3 >> d;
  if (w1 != "blocks" || w2 != "times" || w3 != "dim")
    throw InputError("--resume: checkpoint " + file + " is malformed (shape)");
  if (nb != nblocks || nt != ntimes || d != dim)
    throw InputError("--resume: checkpoint " + file + " holds " + std::to_string(nb) +
                     " blocks x " + std::to_string(nt) + " times x " + std::to_string(d) +
                     " observables; this run has " + std::to_string(nblocks) + " x " +
                     std::to_string(ntimes) + " x " + std::to_string(dim));
  std::size_t K = 0;
  in >> word >> K;
  if (word != "nodes") throw InputError("--resume: checkpoint " + file + " is malformed (nodes)");
  std::vector<std::pair<MergeTree::Range, BlockStats>> nodes;
  for (std::size_t n = 0; n < K; ++n) {
    std::int64_t lo = 0, hi = 0;
    in >> word >> lo >> hi;
    if (word != "node" || !(0 <= lo && lo < hi && hi <= nblocks))
      throw InputError("--resume: checkpoint " + file + " has a bad node");
    BlockStats st;
    st.max_defect = read_double(in, file);
    st.at.resize(ntimes);
    st.stopped.resize(ntimes);
    st.nonfinite.resize(ntimes);
    for (std::size_t i = 0; i < ntimes; ++i) {
      std::int64_t stopped = 0, nonfinite = 0, count = 0;
      if (!(in >> stopped >> nonfinite >> count) || stopped < 0 || count < 0 || nonfinite < 0 ||
          nonfinite > stopped)
        throw InputError("--resume: checkpoint " + file + " has bad counts");
      st.nonfinite[i] = nonfinite;
      VecX mean(dim);
      MatX m2(dim, dim);
      for (int j = 0; j < dim; ++j) mean(j) = read_double(in, file);
      for (int j = 0; j < dim * dim; ++j) m2.data()[j] = read_double(in, file);
      st.stopped[i] = stopped;
      st.at[i] = count > 0 ? RunningStats::from_state(count, mean, m2) : RunningStats(dim);
    }
    nodes.push_back({{lo, hi}, std::move(st)});
  }
  // Nodes must not overlap.
  auto sorted = nodes;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t n = 1; n < sorted.size(); ++n)
    if (sorted[n].first.first < sorted[n - 1].first.second)
      throw InputError("--resume: checkpoint " + file + " has overlapping nodes");
  return nodes;
}

/// The run's exclusive flock on FILE.lock (nothing for an empty name); a
/// lock another process holds is a one-line refusal.
class CheckpointLock {
 public:
  explicit CheckpointLock(const std::string& checkpoint) {
    if (checkpoint.empty()) return;
    const std::string name = checkpoint + ".lock";
    fd_ = ::open(name.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError("checkpoint: cannot open the lock file " + name);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError("checkpoint " + checkpoint + " is in use by another run (it holds " + name +
                       "); wait for it to end, or use another --out");
    }
  }
  ~CheckpointLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (harmless, reused)
  }
  CheckpointLock(const CheckpointLock&) = delete;
  CheckpointLock& operator=(const CheckpointLock&) = delete;

 private:
  int fd_ = -1;
};

std::vector<std::pair<MergeTree::Range, BlockStats>> read_checkpoint(const std::string& file,
                                                                     const std::string& key,
                                                                     std::int64_t nblocks,
                                                                     std::size_t ntimes, int dim) {
  std::ifstream in(file);
  if (!in) throw InputError("--resume: cannot read checkpoint " + file);
  return parse_nodes(in, file, key, nblocks, ntimes, dim);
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
void append_increment(Increment& inc, double& h, const Increment& next, double h_next, bool area) {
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
    throw InputError(
        "run_coupled_ensemble: members with discrete (three-point) and Gaussian "
        "increments cannot share a path");
  const RandomKind kind = discrete ? RandomKind::three_point
                                   : (area ? RandomKind::gaussian_area : RandomKind::gaussian);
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
  const Philox rng(opt.seed);
  if (opt.record_paths < 0) throw InputError("record_paths must be ≥ 0");
  if (!opt.checkpoint.empty() && opt.record_paths > 0)
    throw InputError(
        "checkpoint: kept sample paths (record_paths > 0) are not checkpointed; "
        "run without one of them");
  if (opt.parts > 1 && opt.record_paths > 0)
    throw InputError("ensemble: a run split over processes takes no record_paths");
  // Kept paths: each is written by the one block that runs it.
  std::vector<MatX> kept(static_cast<std::size_t>(std::min(opt.record_paths, opt.paths)),
                         MatX::Constant(static_cast<int>(times.size()), odim,
                                        std::numeric_limits<double>::quiet_NaN()));
  const std::int64_t nkept = static_cast<std::int64_t>(kept.size());

  auto run_block = [&](std::int64_t b, BlockStats& bs) {
    const std::int64_t p0 = b * batch;
    const int nb = static_cast<int>(std::min<std::int64_t>(batch, opt.paths - p0));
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
    std::vector<char> nonfinite(nb,
                                0);  // stopped because a state or the observable turned non-finite
    bool last_nonfinite = false;     // the reason of advance's last `false`
    std::vector<Workspace> ws(K);
    Increment inc;
    std::vector<VecX> xs(K), accs(K);
    auto advance = [&](std::size_t m, int j, double t, double h, const Increment& in) {
      const CoupledMember& mb = members[m];
      x = X[m].col(j);
      if (mb.integral) before = x;
      mb.scheme->step(*mb.system, mb.scheme_options, t, h, in, x, ws[m]);
      if (mb.system->post_step) mb.system->post_step(t + h, x);
      last_nonfinite = !x.allFinite();
      if (last_nonfinite || (mb.system->in_domain && !mb.system->in_domain(t + h, x))) return false;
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
            if (!advance(m, j, t, h, inc)) alive[j] = 0, nonfinite[j] = last_nonfinite;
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
          if ((s + 1) % c == 0 && !advance(m, j, grid[s + 1 - c], ph, pi))
            alive[j] = 0, nonfinite[j] = last_nonfinite;
        }
      }
      while (next_out < times.size() && out_index[next_out] == s + 1) {
        for (int j = 0; j < nb; ++j) {
          if (!alive[j]) {
            ++bs.stopped[next_out];
            bs.nonfinite[next_out] += nonfinite[j];
            continue;
          }
          if (observe) {
            for (std::size_t m = 0; m < K; ++m) {
              xs[m] = X[m].col(j);
              accs[m] = A[m].col(j);
            }
            observe(grid[s + 1], xs, accs, y);
            if (!observable_ok(y)) {
              alive[j] = 0;
              nonfinite[j] = 1;
              ++bs.stopped[next_out];
              ++bs.nonfinite[next_out];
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
          if (!observable_ok(y)) {  // finite but too large: its statistics would overflow
            alive[j] = 0;
            nonfinite[j] = 1;
            ++bs.stopped[next_out];
            ++bs.nonfinite[next_out];
            continue;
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
  };
  EnsembleResult r = detail::drive_blocks({opt.paths, batch, times, grid, odim}, opt, run_block);
  r.sample_paths = std::move(kept);
  return r;
}

namespace detail {

EnsembleResult drive_blocks(
    const BlockPlan& plan, const EnsembleOptions& opt,
    const std::function<void(std::int64_t block, BlockStats& out)>& run_block) {
  const std::vector<double>& times = plan.times;
  const std::vector<double>& grid = plan.grid;
  const int odim = plan.odim;
  if (plan.block_size < 1 || plan.paths < 1) throw std::logic_error("drive_blocks: empty plan");
  check_integer("--paths", plan.paths, 1, kMaxPaths);
  check_integer("--threads", opt.threads, 0, kMaxThreads);
  const std::int64_t nblocks = (plan.paths + plan.block_size - 1) / plan.block_size;
  if (opt.resume && opt.checkpoint.empty()) throw InputError("--resume needs the checkpoint file");
  if (opt.parts < 1 || opt.part < 0 || opt.part >= opt.parts)
    throw InputError("ensemble: part must lie in [0, parts) and parts be >= 1 (got part " +
                     std::to_string(opt.part) + " of " + std::to_string(opt.parts) + ")");
  if (opt.parts > 1 && (!opt.gather || !opt.checkpoint.empty()))
    throw InputError("ensemble: a run split over processes needs gather, and takes no checkpoint");
  // This part's blocks: [part_lo, part_hi), contiguous equal shares.
  const std::int64_t part_lo = nblocks * opt.part / opt.parts;
  const std::int64_t part_hi = nblocks * (opt.part + 1) / opt.parts;
  // Finished blocks go into the fixed merge tree (bounded memory); with a
  // checkpoint, a resumed run starts from the nodes the file holds.
  MergeTree tree(nblocks);
  std::mutex tree_mu;
  const CheckpointLock lock(opt.checkpoint);
  std::vector<MergeTree::Range> resumed;  // block ranges not to run again (sorted)
  if (opt.resume) {
    std::ifstream probe(opt.checkpoint);
    if (probe) {
      probe.close();
      for (auto& [r, st] :
           read_checkpoint(opt.checkpoint, opt.checkpoint_key, nblocks, times.size(), odim)) {
        resumed.push_back(r);
        tree.insert(r, std::move(st));
      }
      std::sort(resumed.begin(), resumed.end());
    }
  }
  auto already_done = [&](std::int64_t b) {
    auto it = std::upper_bound(resumed.begin(), resumed.end(), MergeTree::Range{b, nblocks + 1});
    if (it == resumed.begin()) return false;
    --it;
    return it->first <= b && b < it->second;
  };
  std::int64_t resumed_blocks = 0;
  for (const auto& r : resumed) resumed_blocks += r.second - r.first;
  auto run_one = [&](std::int64_t b) {
    BlockStats bs;
    bs.at.assign(times.size(), RunningStats(odim));
    bs.stopped.assign(times.size(), 0);
    bs.nonfinite.assign(times.size(), 0);
    run_block(b, bs);
    std::lock_guard<std::mutex> lk(tree_mu);
    tree.insert({b, b + 1}, std::move(bs));
  };
  // Checkpoints: after every `group` finished blocks, the nodes held (all
  // finished blocks) are written by atomic rename; a later snapshot never
  // loses to an earlier one.
  const std::int64_t group = opt.checkpoint_group > 0
                                 ? opt.checkpoint_group
                                 : std::max<std::int64_t>(64, 4 * std::max(1, opt.threads));
  std::mutex ckpt_mu;
  std::int64_t ckpt_written = -1;
  auto checkpoint_now = [&](std::int64_t finished) {
    if (opt.checkpoint.empty()) return;
    std::vector<std::pair<MergeTree::Range, BlockStats>> snap;
    {
      std::lock_guard<std::mutex> lk(tree_mu);
      snap = tree.snapshot();
    }
    std::lock_guard<std::mutex> lk(ckpt_mu);
    if (finished <= ckpt_written) return;
    write_checkpoint(opt.checkpoint, opt.checkpoint_key, nblocks, times.size(), odim, snap);
    ckpt_written = finished;
  };

  int nthreads = opt.threads > 0
                     ? opt.threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  nthreads = static_cast<int>(
      std::min<std::int64_t>(nthreads, std::max<std::int64_t>(1, part_hi - part_lo)));
  std::atomic<std::int64_t> next{part_lo}, done{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false}, stop{false};
  std::mutex mu;
  std::condition_variable cv;
  int running = 0;  // workers not yet returned (guarded by mu)
  auto worker = [&] {
    for (;;) {
      const std::int64_t b = next.fetch_add(1);
      if (b >= part_hi || failed.load() || stop.load()) break;
      if (already_done(b)) continue;
      try {
        run_one(b);
        const std::int64_t d = done.fetch_add(1) + 1;
        if (!opt.checkpoint.empty() && d % group == 0) checkpoint_now(d);
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
        break;
      }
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
                     static_cast<long long>(done.load() + resumed_blocks),
                     static_cast<long long>(nblocks),
                     std::chrono::duration<double>(now - start).count());
      }
    }
    if (opt.progress) std::fprintf(stderr, "\n");
  } else {
    worker();
  }
  for (auto& th : pool) th.join();
  // Whatever finished is kept, also when the run failed or was cancelled.
  if (!opt.checkpoint.empty()) checkpoint_now(std::numeric_limits<std::int64_t>::max());
  if (error) std::rethrow_exception(error);
  if (stop.load() && done.load() + resumed_blocks < part_hi - part_lo) throw Cancelled();
  if (opt.parts > 1) {
    // Send this part's nodes; the reporting process merges every part's.
    std::ostringstream blob;
    blob.precision(17);
    serialize_nodes(blob, "parts", nblocks, times.size(), odim, tree.snapshot());
    const std::vector<std::string> all_parts = opt.gather(blob.str());
    if (all_parts.empty()) {
      EnsembleResult none;
      none.times = times;
      none.grid = grid;
      return none;  // not the reporting process
    }
    MergeTree full(nblocks);
    for (std::size_t i = 0; i < all_parts.size(); ++i) {
      std::istringstream in(all_parts[i]);
      for (auto& [r, st] :
           parse_nodes(in, "part " + std::to_string(i), "parts", nblocks, times.size(), odim))
        full.insert(r, std::move(st));
    }
    tree = std::move(full);
  }
  if (!tree.complete()) throw std::logic_error("ensemble: merge tree incomplete after all blocks");

  BlockStats& all = tree.root();
  EnsembleResult r;
  r.times = times;
  r.grid = grid;
  r.paths = plan.paths;
  const int nt = static_cast<int>(times.size());
  r.mean = MatX::Zero(nt, odim);
  r.stderr_ = MatX::Zero(nt, odim);
  r.p_stopped = VecX::Zero(nt);
  r.p_stopped_stderr = VecX::Zero(nt);
  r.p_nonfinite = VecX::Zero(nt);
  for (int i = 0; i < nt; ++i) {
    const RunningStats& st = all.at[i];
    r.survivors.push_back(st.count());
    if (st.count() > 0) {
      r.mean.row(i) = st.mean().transpose();
      r.stderr_.row(i) = st.stderr_of_mean().transpose();
    }
    r.cov.push_back(st.covariance());
    const double p = static_cast<double>(all.stopped[i]) / static_cast<double>(plan.paths);
    r.p_stopped(i) = p;
    r.p_stopped_stderr(i) = std::sqrt(p * (1 - p) / static_cast<double>(plan.paths));
    r.p_nonfinite(i) = static_cast<double>(all.nonfinite[i]) / static_cast<double>(plan.paths);
  }
  r.max_defect = all.max_defect;
  r.threads = nthreads;
  return r;
}

}  // namespace detail

}  // namespace nhdiff::stochastic
