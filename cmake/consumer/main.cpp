// A downstream program using the installed nhdiff package.
#include <cmath>
#include <iostream>
#include <nhdiff/geometry/metric.hpp>
#include <nhdiff/mechanics/wheels_plan.hpp>
#include <nhdiff/stochastic/batch_engine.hpp>

struct Flat {
  int dim() const { return 2; }
  template <class S>
  nhdiff::Mat<S> operator()(const nhdiff::Vec<S>& q) const {
    nhdiff::Mat<S> m(2, 2);
    m << S(1.0) + q(1) * q(1), S(0.0), S(0.0), S(1.0);
    return m;
  }
};

// dX = −X dt + 0.5 dW (Itô): E X_1 = x0 e^{−1}.
struct Ou {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr nhdiff::stochastic::NoiseClass noise_class =
      nhdiff::stochastic::NoiseClass::additive;
  static constexpr nhdiff::stochastic::Calculus calculus = nhdiff::stochastic::Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(-x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.5));
  }
};
static_assert(nhdiff::stochastic::StaticSde<Ou>);

int main() {
  // The package exports its instruction-set flags: the consumer's batch
  // width equals the library's.
  if (nhdiff::stochastic::library_simd_width() != nhdiff::simd::kWidth) {
    std::cerr << "consumer compiled for another SIMD width than the library\n";
    return 1;
  }
  nhdiff::stochastic::BatchOptions o;
  o.paths = 4096;
  o.steps = 50;
  const auto r = nhdiff::stochastic::run_batch_ensemble(Ou{}, Eigen::Matrix<double, 1, 1>(1.0), o);
  const double m = std::pow(1 - 1.0 / 50, 50);  // Euler–Maruyama mean, exactly
  if (std::abs(r.mean(0, 0) - m) > 5 * r.stderr_(0, 0)) {
    std::cerr << "batch engine mean " << r.mean(0, 0) << " vs " << m << "\n";
    return 1;
  }

  // The mechanics layer's planner (its object file needs the Ceres solver
  // library on the link line): the controlled mean for the paper's control
  // is wheels_mean (rounding, 4e-13).
  {
    using namespace nhdiff::mechanics;
    const WheelsParams p;
    const double T = wheels_T();
    const auto m = wheels_controlled_mean(p, wheels_paper_control(p), {T});
    const WheelsMean w = wheels_mean(p, T);
    if (!(std::abs(m[0].x - w.x) + std::abs(m[0].y - w.y) < 4e-13)) {
      std::cerr << "controlled mean " << m[0].x << " " << m[0].y << " vs " << w.x << " " << w.y
                << "\n";
      return 1;
    }
  }

  nhdiff::VecX q(2);
  q << 0.1, 0.7;
  auto G = nhdiff::geometry::christoffel(Flat{}, q);
  // Γ^0_01 = ½ μ^00 ∂_1 μ_00 = q1 / (1 + q1²).
  const double expected = 0.7 / (1 + 0.49);
  std::cout << G(0, 0, 1) << "\n";
  return std::abs(G(0, 0, 1) - expected) < 1e-14 ? 0 : 1;
}
