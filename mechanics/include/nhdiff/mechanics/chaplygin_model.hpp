#pragma once
// A type-erased, double-precision view of a G-Chaplygin system.  The
// templates of chaplygin.hpp are instantiated once per system (in that
// system's .cpp), and tests, claims and the command line use this interface,
// which keeps compile times down.
//
// Points: q ∈ R^n (coordinates of Q, q = (x, f)), x ∈ R^m (base M),
// z = (x, u) ∈ R^{2m} (TM).  Base-level quantities are evaluated on the
// section x ↦ (x, f0) with the fibre point f0 = fibre_point().
#include <memory>
#include <vector>

#include "nhdiff/mechanics/chaplygin.hpp"
#include "nhdiff/mechanics/concepts.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"

namespace nhdiff::mechanics {

class ChaplyginModel {
 public:
  virtual ~ChaplyginModel() = default;
  virtual int dim_q() const = 0;
  virtual int dim_base() const = 0;
  virtual int dim_group() const = 0;

  const VecX& fibre_point() const { return f0_; }
  void set_fibre_point(const VecX& f) { f0_ = f; }
  VecX lift(const VecX& x) const { return lift_point<double>(x, f0_); }

  // --- data and Q-level objects -------------------------------------------
  virtual MatX metric(const VecX& q) const = 0;
  virtual MatX connection(const VecX& q) const = 0;
  virtual MatX generators(const VecX& q) const = 0;
  virtual MatX horizontal_lift(const VecX& q) const = 0;  // n×m
  virtual MatX projection(const VecX& q) const = 0;       // Π, n×n
  virtual MatX reduced_metric(const VecX& q) const = 0;   // μ0 at π(q), from q
  virtual std::vector<MatX> curvature(const VecX& q) const = 0;
  virtual VecX momentum(const VecX& q, const VecX& v) const = 0;
  virtual MatX correction(const VecX& q, const VecX& u) const = 0;  // Ξ, 2m×2m
  /// Christoffel symbols of μ on Q.
  virtual Tensor3<double> christoffel_q(const VecX& q) const = 0;
  /// ∂_l A(q) for l = 0..n−1 (k×n each), by AD.
  virtual std::vector<MatX> connection_derivative(const VecX& q) const = 0;
  /// The generator of constrained Brownian motion on Q at q, as coefficients
  /// (constrained_generator_coefficients in the Gram–Schmidt frame of the
  /// coordinate fields; the operator does not depend on the frame).
  virtual GeneratorCoefficients constrained_generator(const VecX& q) const = 0;

  // --- base-level objects (section f0) --------------------------------------
  virtual MatX reduced_metric_base(const VecX& x) const = 0;
  virtual Tensor3<double> christoffel_base(const VecX& x) const = 0;
  virtual MatX frame(const VecX& x) const = 0;                // Gram–Schmidt u_a (columns)
  virtual VecX nonholonomic_field(const VecX& z) const = 0;   // X on TM
  virtual VecX hamiltonian_field(const VecX& z) const = 0;    // X0 on TM
  virtual MatX omega_nh(const VecX& z) const = 0;             // Ω_M − Ξ, 2m×2m
  virtual double sasaki_divergence(const VecX& z) const = 0;  // div_σ X
  virtual MatX sasaki_metric_base(const VecX& z) const = 0;
  /// Coefficient of the Liouville volume Ω_M^m/m! of μ0 on
  /// dx¹∧du¹∧…∧dx^m∧du^m at z (geometry's liouville_volume_density).
  virtual double liouville_density(const VecX& z) const = 0;
  virtual VecX beta(const VecX& x) const = 0;                // e:beta2
  virtual VecX beta_by_divergence(const VecX& x) const = 0;  // e:beta1
  virtual MatX dbeta(const VecX& x) const = 0;
  virtual VecX drift(const VecX& x) const = 0;  // e:AM, convention free
  VecX drift_from_beta(const VecX& x) const {   // lem:b
    return reduced_metric_base(x).ldlt().solve(beta(x));
  }
  /// F(x) by line integration of β from x0 (straight coordinate segment).
  virtual double potential(const VecX& x, const VecX& x0) const = 0;
  /// div_σ(N X)(z) for N = exp(F(·; x0)) with F as in potential().
  virtual double density_divergence(const VecX& z, const VecX& x0) const = 0;
  /// A trigonometric test density N(x) = exp(Σ_r a_r sin(k_r·x + φ_r)); row r
  /// of `modes` is (a_r, φ_r, k_r).  Returns div_σ(N X)(z) by AD of N X.
  virtual double trig_density_divergence(const VecX& z, const MatX& modes) const = 0;

  static double trig_log_density(const VecX& x, const MatX& modes) {
    return trig_log_density_t<double>(x, modes);
  }
  /// d log N by AD.
  static VecX trig_log_density_gradient(const VecX& x, const MatX& modes) {
    return ad::gradient([&](const auto& y) { return trig_log_density_t(y, modes); }, x);
  }
  template <class S>
  static S trig_log_density_t(const Vec<S>& x, const MatX& modes) {
    using std::sin;
    S out(0.0);
    for (int r = 0; r < modes.rows(); ++r) {
      S arg(modes(r, 1));
      for (int i = 0; i < x.size(); ++i) arg += modes(r, 2 + i) * x(i);
      out += modes(r, 0) * sin(arg);
    }
    return out;
  }

 protected:
  VecX f0_;
};

template <class Sys>
class ChaplyginModelImpl : public ChaplyginModel {
 public:
  explicit ChaplyginModelImpl(Sys s) : sys_(std::move(s)) { f0_ = VecX::Zero(sys_.dim_group()); }
  const Sys& system() const { return sys_; }

  int dim_q() const override { return sys_.dim_q(); }
  int dim_base() const override { return sys_.dim_base(); }
  int dim_group() const override { return sys_.dim_group(); }

  MatX metric(const VecX& q) const override {
    return geometry::metric_matrix(SystemMetric<Sys>{sys_}, q);
  }
  MatX connection(const VecX& q) const override { return sys_.template connection<double>(q); }
  MatX generators(const VecX& q) const override { return sys_.template generators<double>(q); }
  MatX horizontal_lift(const VecX& q) const override { return horizontal_lift_matrix(sys_, q); }
  MatX projection(const VecX& q) const override { return orthogonal_projection_D(sys_, q); }
  MatX reduced_metric(const VecX& q) const override { return reduced_metric_at(sys_, q); }
  std::vector<MatX> curvature(const VecX& q) const override {
    return curvature_coordinate(sys_, q);
  }
  VecX momentum(const VecX& q, const VecX& v) const override { return momentum_map(sys_, q, v); }
  MatX correction(const VecX& q, const VecX& u) const override {
    return chaplygin_correction(sys_, q, u);
  }
  Tensor3<double> christoffel_q(const VecX& q) const override {
    return geometry::christoffel(SystemMetric<Sys>{sys_}, q);
  }
  std::vector<MatX> connection_derivative(const VecX& q) const override {
    std::vector<MatX> out;
    for (int l = 0; l < q.size(); ++l)
      out.push_back(ad::partial_matrix([&](const auto& p) { return sys_.connection(p); }, q, l));
    return out;
  }
  GeneratorCoefficients constrained_generator(const VecX& q) const override {
    const int n = sys_.dim_q();
    return constrained_generator_coefficients(
        SystemMetric<Sys>{sys_}, ConnectionForms<Sys>{sys_}, q,
        orthonormal_frame_field(SystemMetric<Sys>{sys_}, q, MatX::Identity(n, n)));
  }

  MatX reduced_metric_base(const VecX& x) const override {
    return geometry::metric_matrix(ReducedMetric<Sys>{sys_, f0_}, x);
  }
  Tensor3<double> christoffel_base(const VecX& x) const override {
    return geometry::christoffel(ReducedMetric<Sys>{sys_, f0_}, x);
  }
  MatX frame(const VecX& x) const override {
    return gram_schmidt_frame(ReducedMetric<Sys>{sys_, f0_}, x);
  }
  VecX nonholonomic_field(const VecX& z) const override {
    return mechanics::nonholonomic_field(sys_, f0_, z);
  }
  VecX hamiltonian_field(const VecX& z) const override {
    return reduced_hamiltonian_field(sys_, f0_, z);
  }
  MatX omega_nh(const VecX& z) const override {
    const int m = sys_.dim_base();
    ReducedMetric<Sys> g0{sys_, f0_};
    VecX x = z.head(m), u = z.tail(m);
    return geometry::riemannian_omega(g0, x, u) - chaplygin_correction(sys_, lift(x), u);
  }
  double sasaki_divergence(const VecX& z) const override {
    return sasaki_divergence_nh(sys_, f0_, z);
  }
  MatX sasaki_metric_base(const VecX& z) const override {
    const int m = sys_.dim_base();
    ReducedMetric<Sys> g0{sys_, f0_};
    return geometry::sasaki_metric(g0, VecX(z.head(m)), VecX(z.tail(m)));
  }
  double liouville_density(const VecX& z) const override {
    const int m = sys_.dim_base();
    ReducedMetric<Sys> g0{sys_, f0_};
    return geometry::liouville_volume_density(g0, VecX(z.head(m)), VecX(z.tail(m)));
  }
  VecX beta(const VecX& x) const override { return beta_form(sys_, f0_, x); }
  VecX beta_by_divergence(const VecX& x) const override {
    return beta_form_by_divergence(sys_, f0_, x);
  }
  MatX dbeta(const VecX& x) const override { return beta_exterior_derivative(sys_, f0_, x); }
  VecX drift(const VecX& x) const override { return drift_convention_free(sys_, f0_, x); }
  double potential(const VecX& x, const VecX& x0) const override {
    return line_integral_potential([&](const auto& y) { return beta_form(sys_, f0_, y); }, x0, x);
  }
  double density_divergence(const VecX& z, const VecX& x0) const override {
    const int m = sys_.dim_base();
    ReducedMetric<Sys> g0{sys_, f0_};
    geometry::SasakiMetric<ReducedMetric<Sys>> sig{g0};
    auto NX = [&](const auto& y) {
      using T = detail::scalar_of<decltype(y)>;
      using std::exp;
      Vec<T> xx = y.head(m);
      T F = line_integral_potential([&](const auto& w) { return beta_form(sys_, f0_, w); }, x0, xx);
      return Vec<T>(exp(F) * mechanics::nonholonomic_field(sys_, f0_, Vec<T>(y)));
    };
    return geometry::divergence(sig, NX, z);
  }
  double trig_density_divergence(const VecX& z, const MatX& modes) const override {
    const int m = sys_.dim_base();
    ReducedMetric<Sys> g0{sys_, f0_};
    geometry::SasakiMetric<ReducedMetric<Sys>> sig{g0};
    auto NX = [&](const auto& y) {
      using T = detail::scalar_of<decltype(y)>;
      using std::exp;
      Vec<T> xx = y.head(m);
      T F = trig_log_density_t(xx, modes);
      return Vec<T>(exp(F) * mechanics::nonholonomic_field(sys_, f0_, Vec<T>(y)));
    };
    return geometry::divergence(sig, NX, z);
  }

 private:
  Sys sys_;
};

template <class Sys>
std::unique_ptr<ChaplyginModel> make_chaplygin_model(Sys s) {
  static_assert(ChaplyginSystem<Sys>,
                "make_chaplygin_model: Sys must model mechanics::ChaplyginSystem (concepts.hpp)");
  return std::make_unique<ChaplyginModelImpl<Sys>>(std::move(s));
}

/// The robot (systems/robot.hpp) as a model; instantiated in robot.cpp.
struct RobotParams;
std::unique_ptr<ChaplyginModel> make_robot_model(const RobotParams& p);

}  // namespace nhdiff::mechanics
