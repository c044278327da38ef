// Philox increments and the Brownian bridge of (ΔW, ΔZ).
#include "nhdiff/stochastic/brownian.hpp"

#include <Random123/philox.h>
#include <Random123/boxmuller.hpp>
#include <Random123/uniform.hpp>
#include <cmath>

#include "nhdiff/mutation.hpp"

namespace nhdiff::stochastic {

void Philox::raw(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                 std::uint64_t out[4]) const {
  r123::Philox4x64 gen;
  r123::Philox4x64::ctr_type c = {{c0, c1, c2, c3}};
  r123::Philox4x64::key_type k = {{seed_, 0x6e68646966660001ULL}};
  auto r = gen(c, k);
  for (int i = 0; i < 4; ++i) out[i] = r[i];
}

void Philox::normals(std::uint64_t path, std::uint64_t step, std::uint64_t stream, double* out,
                     int n) const {
  std::uint64_t u[4];
  if (NHDIFF_MUTANT("philox_counter_reuse")) step = 0;  // the step counter not advanced
  for (int b = 0; 4 * b < n; ++b) {
    raw(path, step, static_cast<std::uint64_t>(b), stream, u);
    r123::double2 z0 = r123::boxmuller(u[0], u[1]);
    r123::double2 z1 = r123::boxmuller(u[2], u[3]);
    const double z[4] = {z0.x, z0.y, z1.x, z1.y};
    for (int i = 0; i < 4 && 4 * b + i < n; ++i) out[4 * b + i] = z[i];
  }
}

void Philox::uniforms(std::uint64_t path, std::uint64_t step, std::uint64_t stream, double* out,
                      int n) const {
  std::uint64_t u[4];
  for (int b = 0; 4 * b < n; ++b) {
    raw(path, step, static_cast<std::uint64_t>(b), stream, u);
    for (int i = 0; i < 4 && 4 * b + i < n; ++i)
      out[4 * b + i] = r123::u01<double>(u[i]);  // in (0, 1]
  }
}

void Increment::resize(int k, bool area, bool pairs) {
  if (dW.size() != k) dW.resize(k);
  if (area && dZ.size() != k) dZ.resize(k);
  const int np = pairs ? k * (k - 1) / 2 : 0;
  if (V.size() != np) V.resize(np);
}

void brownian_increment(const Philox& rng, std::uint64_t path, std::uint64_t step, double h, int k,
                        bool area, Increment& inc) {
  inc.resize(k, area, false);
  double z[64];
  double* buf = z;
  std::vector<double> big;
  if (2 * k > 64) {
    big.resize(2 * k);
    buf = big.data();
  }
  rng.normals(path, step, static_cast<std::uint64_t>(Stream::increment), buf, area ? 2 * k : k);
  const double sh = std::sqrt(h);
  for (int j = 0; j < k; ++j) inc.dW(j) = sh * buf[j];
  if (area) {
    const double c = 0.5 * h * sh, r3 = 1.0 / std::sqrt(3.0);
    for (int j = 0; j < k; ++j) inc.dZ(j) = c * (buf[j] + r3 * buf[k + j]);
  }
}

BridgeLaw bridge_law(double h) {
  // Unit half-step τ = 1: (Wa, Za) given (W, Z) on [0, 2], then scale by
  // S = diag(√τ, τ^{3/2}) (both pairs scale alike).
  static const BridgeLaw unit = [] {
    Eigen::Matrix2d Saa, Say, Syy;
    Saa << 1.0, 0.5, 0.5, 1.0 / 3.0;
    Say << 1.0, 1.5, 0.5, 5.0 / 6.0;
    Syy << 2.0, 2.0, 2.0, 8.0 / 3.0;
    BridgeLaw u;
    u.M = Say * Syy.inverse();
    Eigen::Matrix2d P = Saa - u.M * Say.transpose();
    P = 0.5 * (P + P.transpose());
    u.L = P.llt().matrixL();
    return u;
  }();
  const double tau = 0.5 * h;
  Eigen::Matrix2d S = Eigen::Vector2d(std::sqrt(tau), tau * std::sqrt(tau)).asDiagonal();
  BridgeLaw out;
  out.M = S * unit.M * S.inverse();
  out.L = S * unit.L;
  return out;
}

BrownianPath::BrownianPath(const Philox& rng, std::uint64_t path, int k, double t0, double T,
                           int base_steps)
    : rng_(&rng), path_(path), k_(k), t0_(t0), T_(T) {
  if (base_steps < 1) throw InputError("BrownianPath: base_steps must be ≥ 1");
  MatX W(k, base_steps), Z(k, base_steps);
  Increment inc;
  const double h = T / base_steps;
  for (int s = 0; s < base_steps; ++s) {
    brownian_increment(rng, path, static_cast<std::uint64_t>(s), h, k, true, inc);
    W.col(s) = inc.dW;
    Z.col(s) = inc.dZ;
  }
  dW_.push_back(std::move(W));
  dZ_.push_back(std::move(Z));
}

void BrownianPath::refine() {
  const int L = levels() - 1;
  const int n = steps(L);
  const double h = T_ / n, tau = 0.5 * h;
  const BridgeLaw law = bridge_law(h);
  MatX W(k_, 2 * n), Z(k_, 2 * n);
  const std::uint64_t stream =
      static_cast<std::uint64_t>(Stream::bridge) + (static_cast<std::uint64_t>(L + 1) << 32);
  std::vector<double> xi(2 * k_);
  for (int s = 0; s < n; ++s) {
    rng_->normals(path_, static_cast<std::uint64_t>(s), stream, xi.data(), 2 * k_);
    for (int j = 0; j < k_; ++j) {
      Eigen::Vector2d y(dW_[L](j, s), dZ_[L](j, s));
      Eigen::Vector2d a = law.M * y + law.L * Eigen::Vector2d(xi[j], xi[k_ + j]);
      W(j, 2 * s) = a(0);
      Z(j, 2 * s) = a(1);
      W(j, 2 * s + 1) = y(0) - a(0);
      Z(j, 2 * s + 1) = y(1) - a(1) - a(0) * tau;
    }
  }
  dW_.push_back(std::move(W));
  dZ_.push_back(std::move(Z));
}

void BrownianPath::increment(int level, int s, Increment& inc) const {
  inc.resize(k_, true, false);
  inc.dW = dW_[level].col(s);
  inc.dZ = dZ_[level].col(s);
}

VecX BrownianPath::total(int level) const { return dW_[level].rowwise().sum(); }

}  // namespace nhdiff::stochastic
