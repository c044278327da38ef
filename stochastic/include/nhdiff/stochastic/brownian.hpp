#pragma once
// Counter-based Brownian increments (Random123 Philox4x64-10) and Brownian
// bridge refinement.
//
// Purity: the random numbers of path p at step s are a pure function of
// (seed, p, s, stream): the Philox counter is (p, s, block, stream) and the
// key is the seed.  Nothing depends on thread count, batch size, or the
// order in which paths are run.
//
// Increments on a step of length h:  ΔW^j = √h ξ_j, and where a scheme needs
// it ΔZ^j = ∫_{t}^{t+h} (W^j_s − W^j_t) ds = ½ h^{3/2} (ξ_j + η_j/√3), ξ, η
// independent standard normals (Var ΔZ = h³/3, Cov(ΔW, ΔZ) = h²/2).
//
// BrownianPath: one path's increments on a uniform grid, refined level by
// level by the Brownian bridge of the pair (ΔW, ΔZ): a step [0, h] is split
// into halves (a, b) drawing (ΔW_a, ΔZ_a) from its Gaussian law given
// (ΔW, ΔZ), then ΔW_b = ΔW − ΔW_a, ΔZ_b = ΔZ − ΔZ_a − ΔW_a h/2.  All levels
// are kept, so a strong-error study compares schemes on the same path.
#include <cstdint>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::stochastic {

/// Streams (the last counter word) used by the library.
enum class Stream : std::uint64_t {
  increment = 0,  ///< ΔW, ΔZ of the ensemble grid
  bridge = 1,     ///< Brownian bridge refinements
  discrete = 2,   ///< uniforms for discrete (weak) increments
  user = 1000,    ///< first value free for users
};

class Philox {
 public:
  explicit Philox(std::uint64_t seed) : seed_(seed) {}
  std::uint64_t seed() const { return seed_; }
  /// n standard normals for (path, step, stream); pure function.
  void normals(std::uint64_t path, std::uint64_t step, std::uint64_t stream, double* out,
               int n) const;
  /// n uniforms in (0, 1) for (path, step, stream); pure function.
  void uniforms(std::uint64_t path, std::uint64_t step, std::uint64_t stream, double* out,
                int n) const;
  /// Raw 4×64 bits for counter (c0, c1, c2, c3).
  void raw(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
           std::uint64_t out[4]) const;

 private:
  std::uint64_t seed_;
};

/// Brownian increments of one step (k noise components).
struct Increment {
  VecX dW;  ///< ΔW (or, for discrete weak schemes, the three-point ΔŴ)
  VecX dZ;  ///< ∫(W − W_t) ds, filled when a scheme needs it
  VecX V;   ///< weak2: the two-point V_{j1 j2}, j1 > j2, packed; else empty
  void resize(int k, bool area, bool pairs);
};

/// ΔW (and ΔZ when area) of step `step` of path `path` with length h.
void brownian_increment(const Philox& rng, std::uint64_t path, std::uint64_t step, double h, int k,
                        bool area, Increment& inc);

/// One path on a dyadic family of grids of [t0, t0 + T].
class BrownianPath {
 public:
  /// Coarsest level: base_steps uniform steps, increments from
  /// rng.normals(path, s, Stream::increment).
  BrownianPath(const Philox& rng, std::uint64_t path, int k, double t0, double T, int base_steps);
  /// Add one finer level (every step halved by the bridge).
  void refine();
  int levels() const { return static_cast<int>(dW_.size()); }
  int steps(int level) const { return static_cast<int>(dW_[level].cols()); }
  double h(int level) const { return T_ / steps(level); }
  int noise_dim() const { return k_; }
  /// k × steps(level) matrices.
  const MatX& dW(int level) const { return dW_[level]; }
  const MatX& dZ(int level) const { return dZ_[level]; }
  /// Increment of step s at a level (dW, dZ filled).
  void increment(int level, int s, Increment& inc) const;
  /// W(t0 + T) − W(t0) summed at a level (consistency checks).
  VecX total(int level) const;

 private:
  const Philox* rng_;
  std::uint64_t path_;
  int k_;
  double t0_, T_;
  std::vector<MatX> dW_, dZ_;
};

/// Conditional law used by the bridge: given (ΔW, ΔZ) on a step of length
/// h, (ΔW_a, ΔZ_a) on its first half is mean M·(ΔW, ΔZ) + L·(ξ, η), L lower
/// triangular.  Exposed for tests.
struct BridgeLaw {
  Eigen::Matrix2d M, L;
};
BridgeLaw bridge_law(double h);

}  // namespace nhdiff::stochastic
