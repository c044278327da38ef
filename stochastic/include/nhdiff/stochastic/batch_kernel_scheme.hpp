#pragma once
// A batch-engine kernel (batch_schemes.hpp) at S = double behind the
// type-erased Scheme interface, so that the tools written for Schemes —
// strong_order (convergence.hpp), the weak-order studies of bench/orders,
// work_precision — measure the very kernels the batch engine runs.
//
//   MySde m;                                   // models SdeModel
//   System sys = kernel_system(m);             // dimensions, breakpoints
//   auto sch = kernel_scheme(m, BatchScheme::srk15);
//   OrderEstimate e = strong_order(sys, *sch, x0, exact, o);
//
// The kernel reads the static model m, not sys: sys only supplies what the
// drivers need (dimensions, noise class, breakpoints).  The Increment's dW
// and dZ (srk15) or dW and V (weak2, three-point/two-point draws) are passed
// to the kernel unchanged; V is packed as in Increment (V_{j1 j2} at
// j1(j1−1)/2 + j2 for j1 > j2).
#include <limits>
#include <memory>
#include <string>

#include "nhdiff/stochastic/batch_schemes.hpp"
#include "nhdiff/stochastic/schemes.hpp"

namespace nhdiff::stochastic {

template <SdeModel M>
class BatchKernelScheme final : public Scheme {
 public:
  BatchKernelScheme(M m, BatchScheme s) : m_(std::move(m)), s_(s) {
    check_model_dims(m_, true);
    if (s == BatchScheme::milstein && M::noise_class == NoiseClass::general)
      throw InputError(
          "kernel_scheme: milstein needs commutative noise; the model declares general noise");
    if (s == BatchScheme::euler_implicit && !implicit_euler_applies_v<M>)
      throw InputError(
          "kernel_scheme: euler-implicit needs a model declared Itô or with additive noise");
    if (batch_scheme_on_group(s) && !GroupSdeModel<M>)
      throw InputError("kernel_scheme: " + to_string(s) + " needs a group model (group_model.hpp)");
    if (s == BatchScheme::automatic)
      s_ = M::calculus == Calculus::ito ? BatchScheme::euler_maruyama : BatchScheme::euler_heun;
  }
  std::string name() const override { return to_string(s_) + " (batch kernel)"; }
  Calculus calculus() const override { return batch_scheme_calculus(s_); }
  RandomKind random_kind() const override {
    return s_ == BatchScheme::srk15   ? RandomKind::gaussian_area
           : s_ == BatchScheme::weak2 ? RandomKind::three_point
                                      : RandomKind::gaussian;
  }
  Orders orders(NoiseClass c) const override {
    const bool commutative = c != NoiseClass::general;
    switch (s_) {
      case BatchScheme::euler_maruyama:
        return {true, c == NoiseClass::additive ? 1.0 : 0.5, 1.0};
      case BatchScheme::euler_heun:
        return {true, commutative ? 1.0 : 0.5, 1.0};
      case BatchScheme::milstein:
        if (commutative) return {true, 1.0, 1.0};
        return {};
      case BatchScheme::srk15:
        if (c == NoiseClass::additive || c == NoiseClass::scalar || c == NoiseClass::diagonal)
          return {true, 1.5, 1.5};  // weak 1.5 measured (test_batch_schemes.cpp)
        return {};
      case BatchScheme::weak2:
        return {true, std::numeric_limits<double>::quiet_NaN(), 2.0};
      case BatchScheme::euler_implicit:
        return {true, c == NoiseClass::additive ? 1.0 : 0.5, 1.0};
      case BatchScheme::lie_euler:
      case BatchScheme::rkmk:
        return {true, commutative ? 1.0 : 0.5, 1.0};
      case BatchScheme::automatic:
        break;
    }
    return {};
  }
  void step(const System&, const SchemeOptions&, double t, double h, const Increment& inc, VecX& x,
            Workspace&) const override {
    StateOf<M, double> xs = x;
    const int k = noise_dim_of(m_);
    double r[batch_max_normals_per_step(noise_capacity_v<M>)];
    for (int j = 0; j < k; ++j) r[j] = inc.dW(j);
    if (s_ == BatchScheme::srk15)
      for (int j = 0; j < k; ++j) r[k + j] = inc.dZ(j);
    if (s_ == BatchScheme::weak2)
      for (int p = 0; p < k * (k - 1) / 2; ++p) r[k + p] = inc.V(p);
    batch_step<double>(m_, s_, StepTimes(t, h), xs, r);
    x = xs;
  }

 private:
  M m_;
  BatchScheme s_;
};

/// The System view of m that the drivers need, without the AD members of
/// to_system: drift and noise at double, the calculus correction from the
/// batch engine's own conversion (noise_drift), breakpoints and domain.
/// Cheap to compile; the Scheme-based tools run kernel_scheme(m, s) on it.
template <SdeModel M>
System kernel_system(const M& m, std::string name = "static-sde") {
  System s;
  s.name = std::move(name);
  check_model_dims(m);
  s.dim = dim_of(m);
  s.noise_dim = noise_dim_of(m);
  s.noise_class = M::noise_class;
  s.calculus = M::calculus;
  s.drift = [m](double t, const VecX& x, VecX& out) {
    const StateOf<M, double> xs = x;
    out = m.drift(t, xs);
  };
  s.noise = [m](double t, const VecX& x, MatX& out) {
    const StateOf<M, double> xs = x;
    out = m.noise(t, xs);
  };
  s.correction = [m](double t, const VecX& x, VecX& out) {
    const StateOf<M, double> xs = x;
    out = noise_drift<double>(m, t, xs, m.noise(t, xs));
  };
  s.breakpoints = breakpoints_of(m);
  if constexpr (HasDomain<M>)
    s.in_domain = [m](double, const VecX& x) {
      const StateOf<M, double> xs = x;
      return static_cast<bool>(m.in_domain(xs));
    };
  return s;
}

/// The kernel of scheme s for model m as a Scheme (see the header comment).
template <SdeModel M>
std::unique_ptr<Scheme> kernel_scheme(const M& m, BatchScheme s) {
  return std::make_unique<BatchKernelScheme<M>>(m, s);
}

}  // namespace nhdiff::stochastic
