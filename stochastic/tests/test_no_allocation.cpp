// No heap allocation on the per-path-step path of the batch engine: this
// test program counts every call of the C allocator (operator new goes
// through it, and so does Eigen), and advancing a
// block of paths of a model with static dimensions over 50 steps must make
// none, for every scheme that applies (the block, its normals and the
// kernels' fixed-size states are set up before).  A model with runtime
// dimensions allocates (its states are heap-sized): the counter sees it,
// which shows the count is live.  Its own executable, so that interposing
// the allocator touches no other test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/group_model.hpp"
#include "workloads.hpp"

// Eigen allocates with malloc, not operator new, so the count is taken at
// malloc itself: the C library's allocator functions are interposed
// (glibc's __libc_* entry points do the work) and every entry counts.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
}

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

// dX = 0.1 X dt + 0.4 X dW (Itô, scalar): euler-implicit applies.
struct GbmIto {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(0.1 * x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(0.4 * x(0));
  }
};

struct So3 : LeftInvariantModel<So3, 3, 3, GroupKind::so3> {
  template <class S, class T>
  GroupMatrix<S, 3> drift_algebra(const T&, const GroupMatrix<S, 3>&) const {
    return GroupMatrix<S, 3>::Constant(S(0.0));
  }
  template <class S, class T>
  GroupMatrix<S, 3> noise_algebra(const T&, const GroupMatrix<S, 3>&, int j) const {
    GroupMatrix<S, 3> E = GroupMatrix<S, 3>::Constant(S(0.0));
    const int a = (j + 1) % 3, b = (j + 2) % 3;
    E(b, a) = S(0.5);
    E(a, b) = S(-0.5);
    return E;
  }
};

/// Allocations made while one block of 64 paths advances 50 steps.
template <class M>
long allocations_of(const M& m, const StateOf<M, double>& x0, BatchScheme s) {
  const std::vector<double> grid = make_grid(0.0, 1.0, 50, {});
  const BatchNormals rng(3);
  PathBlock<M> blk(m, 64);
  blk.fill(x0);
  const BatchScheme r = resolve_scheme<M>(s);
  const long before = g_allocations.load();
  advance_block<lane_scalar_t<M>>(m, r, grid, 0, 50, rng, 0, blk);
  return g_allocations.load() - before;
}

}  // namespace

TEST(NoAllocation, StaticModelsStepWithoutTheHeapUnderEveryScheme) {
  for (BatchScheme s : {BatchScheme::euler_maruyama, BatchScheme::euler_heun, BatchScheme::weak2})
    EXPECT_EQ(allocations_of(workloads::NoisyWheels{}, workloads::NoisyWheels::start(), s), 0)
        << to_string(s);
  for (BatchScheme s : {BatchScheme::euler_maruyama, BatchScheme::euler_heun, BatchScheme::milstein,
                        BatchScheme::srk15, BatchScheme::weak2})
    EXPECT_EQ(allocations_of(workloads::Trig5{}, workloads::Trig5::start(), s), 0) << to_string(s);
  for (BatchScheme s : {BatchScheme::euler_implicit, BatchScheme::milstein, BatchScheme::srk15})
    EXPECT_EQ(allocations_of(GbmIto{}, Eigen::Matrix<double, 1, 1>(1.0), s), 0) << to_string(s);
  Eigen::Matrix<double, 9, 1> g0 = Eigen::Matrix<double, 9, 1>::Zero();
  g0(0) = g0(4) = g0(8) = 1.0;
  for (BatchScheme s : {BatchScheme::lie_euler, BatchScheme::rkmk, BatchScheme::euler_heun})
    EXPECT_EQ(allocations_of(So3{}, g0, s), 0) << to_string(s);
}

TEST(NoAllocation, RuntimeDimensionsAllocateAndTheCounterSeesIt) {
  using Runtime = workloads::Trig5Of<Eigen::Dynamic, true>;
  EXPECT_GT(allocations_of(Runtime{}, Runtime::start(), BatchScheme::euler_heun), 0);
}
