// Instantiations of the non-holonomic machinery for the built-in systems.
#include <random>

#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/mechanics/erased_chaplygin.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/nonholonomic.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"

namespace nhdiff::mechanics {

namespace {

template <class Sys>
class NHImpl : public NonholonomicModel {
 public:
  explicit NHImpl(Sys s) : sys_(std::move(s)) {}
  int dim_q() const override { return sys_.dim_q(); }
  int rank() const override { return sys_.rank(); }
  MatX metric(const VecX& q) const override {
    return geometry::metric_matrix(SystemMetric<Sys>{sys_}, q);
  }
  Tensor3<double> christoffel(const VecX& q) const override {
    return geometry::christoffel(SystemMetric<Sys>{sys_}, q);
  }
  MatX constraint_forms(const VecX& q) const override {
    return sys_.template constraint_forms<double>(q);
  }
  MatX projection(const VecX& q) const override { return nh_projection(sys_, q); }
  std::vector<MatX> projection_derivative(const VecX& q) const override {
    return nh_projection_derivative(sys_, q);
  }
  void check_rank(const VecX& q) const override { check_constraint_rank(sys_, q); }
  MatX distribution_basis(const VecX& q) const override {
    return mechanics::distribution_basis(sys_, q);
  }
  MatX c_basis(const VecX& q, const VecX& v) const override {
    return mechanics::c_basis(sys_, q, v);
  }
  MatX c_omega_basis(const VecX& q, const VecX& v) const override {
    return mechanics::c_omega_basis(sys_, q, v);
  }
  MatX tangent_D_basis(const VecX& q, const VecX& v) const override {
    return mechanics::tangent_D_basis(sys_, q, v);
  }
  MatX omega(const VecX& q, const VecX& v) const override { return omega_TQ(sys_, q, v); }
  MatX projection_P(const VecX& q, const VecX& v) const override {
    return nonholonomic_projection(sys_, q, v);
  }
  VecX hamiltonian_field(const VecX& q, const VecX& v) const override {
    return hamiltonian_field_TQ(sys_, q, v);
  }
  VecX constrained_field(const VecX& q, const VecX& v) const override {
    return mechanics::constrained_field(sys_, q, v);
  }
  VecX multiplier_acceleration(const VecX& q, const VecX& v) const override {
    return lagrange_multiplier_acceleration(sys_, q, v);
  }
  double frobenius_defect(const VecX& q) const override {
    return mechanics::frobenius_defect(sys_, q);
  }
  std::vector<VecX> integrate(const VecX& q0, const VecX& v0, const std::vector<double>& times,
                              double tol, bool use_P) const override {
    return integrate_lagrange_dalembert(sys_, q0, v0, times, tol, use_P);
  }

 private:
  Sys sys_;
};

struct RandomNHSystem {
  geometry::RandomMetric g;
  VecX a, ph;  // Φ_j = δ_j0 + 0.5 a_j sin(q_{(j+1)%4} + ph_j): one form, rank D = 3
  int dim_q() const { return 4; }
  int rank() const { return 3; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return g(q);
  }
  template <class S>
  Mat<S> constraint_forms(const Vec<S>& q) const {
    using std::sin;
    Mat<S> Phi(1, 4);
    for (int j = 0; j < 4; ++j)
      Phi(0, j) = S(j == 0 ? 1.0 : 0.0) + 0.5 * a(j) * sin(q((j + 1) % 4) + ph(j));
    return Phi;
  }
};

struct HolonomicSystem {
  geometry::RandomMetric g;
  int dim_q() const { return 4; }
  int rank() const { return 3; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return g(q);
  }
  template <class S>
  Mat<S> constraint_forms(const Vec<S>& q) const {
    // dF for F = q0 + 0.3 sin q1 + 0.2 q2 q3, by AD (no hand-coded derivative).
    auto F = [](const auto& y) {
      using std::sin;
      return y(0) + 0.3 * sin(y(1)) + 0.2 * y(2) * y(3);
    };
    Vec<S> dF = ad::gradient(F, q);
    return Mat<S>(dF.transpose());
  }
};

}  // namespace

std::unique_ptr<NonholonomicModel> make_chaplygin_nh_model(const ErasedChaplygin& sys) {
  return std::make_unique<NHImpl<ChaplyginAsNH<ErasedChaplygin>>>(
      ChaplyginAsNH<ErasedChaplygin>{sys});
}
std::unique_ptr<NonholonomicModel> make_robot_nh_model(const RobotParams& p) {
  validate(p);
  return std::make_unique<NHImpl<ChaplyginAsNH<RobotSystem>>>(
      ChaplyginAsNH<RobotSystem>{RobotSystem{p}});
}
std::unique_ptr<NonholonomicModel> make_rolling_disk_nh_model(const RollingDiskParams& p) {
  validate(p);
  return std::make_unique<NHImpl<ChaplyginAsNH<RollingDiskSystem>>>(
      ChaplyginAsNH<RollingDiskSystem>{RollingDiskSystem{p}});
}
std::unique_ptr<NonholonomicModel> make_random_chaplygin_nh_model(std::uint64_t seed, double eps) {
  using RC = ChaplyginAsNH<RandomChaplyginSystem>;
  return std::make_unique<NHImpl<RC>>(RC{RandomChaplyginSystem::sample(seed, eps)});
}
std::unique_ptr<NonholonomicModel> make_snakeboard_nh_model(const SnakeboardParams& p,
                                                            bool printed_sign) {
  validate(p);
  return std::make_unique<NHImpl<SnakeboardSystem>>(SnakeboardSystem{p, printed_sign});
}
std::unique_ptr<NonholonomicModel> make_random_nh_model(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  RandomNHSystem s{geometry::RandomMetric::sample(4, rng), VecX(4), VecX(4)};
  std::uniform_real_distribution<double> U(-1, 1), P(0, 6.283185307179586);
  for (int j = 0; j < 4; ++j) {
    s.a(j) = U(rng);
    s.ph(j) = P(rng);
  }
  return std::make_unique<NHImpl<RandomNHSystem>>(s);
}
std::unique_ptr<NonholonomicModel> make_holonomic_nh_model(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return std::make_unique<NHImpl<HolonomicSystem>>(
      HolonomicSystem{geometry::RandomMetric::sample(4, rng)});
}

MatX snakeboard_frame_covariant(const SnakeboardParams& p, const VecX& q) {
  SnakeboardMetric g{p};
  MatX out(5, 3);
  for (int a = 0; a < 3; ++a) {
    auto ua = [&](const auto& y) {
      using T = typename std::decay_t<decltype(y)>::Scalar;
      return Vec<T>(snakeboard_frame_printed(p, Vec<T>(y)).col(a));
    };
    out.col(a) = geometry::covariant_derivative(g, ua, ua, q);
  }
  return out;
}

}  // namespace nhdiff::mechanics
