#pragma once
// Kolmogorov tools for diffusions on the torus T² = (R/2πZ)² with a
// Riemannian metric μ and a drift vector field b, generator
//     A = ½ Δ_μ + ½ b      (paper, Section 3.x `thm:Kol`, `epr`; Section 4 `e:AM`).
//
// In coordinates A f = ½ a^ij ∂_ij f + c^i ∂_i f with a = μ^{-1} and
// c^i = ½ b^i − ½ μ^jk Γ^i_jk.  The stationary density p (w.r.t. Lebesgue
// measure dq) solves the Fokker–Planck equation
//     L*p = ½ ∂_i∂_j (a^ij p) − ∂_i (c^i p) = 0,
// and φ = p / sqrt(det μ) is the density w.r.t. the Riemannian volume.  We
// solve L*p = 0 by a Fourier–Galerkin method (modes |k|∞ ≤ K), which
// converges exponentially for smooth coefficients; the error is estimated
// by comparing K with a finer K.
//
// Derived quantities: the probability current J = ½(bφ − grad φ) (detailed
// balance ⇔ J = 0 ⇔ A is φ-symmetric), the entropy production rate
//     e_p = ½ ∫ |b − grad log φ|²_μ φ vol_μ,
// and the symmetry defect of A with respect to φ on test functions.
#include <complex>
#include <functional>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::stochastic {

/// Double-valued description of a torus diffusion (built from templated
/// functors by make_torus_diffusion).
struct TorusDiffusion {
  std::function<MatX(const VecX&)> metric;       ///< μ(q)
  std::function<VecX(const VecX&)> drift;        ///< b(q) (vector field)
  std::function<VecX(const VecX&)> ito_drift;    ///< c(q) = ½b − ½ μ^jk Γ^i_jk
  std::function<VecX(const VecX&)> dlog_volume;  ///< d log sqrt(det μ)
};

/// Build the double description from a metric object (metric.hpp concept)
/// and a generic drift functor b(q).
template <class M, class B>
TorusDiffusion make_torus_diffusion(const M& g, const B& b) {
  TorusDiffusion d;
  d.metric = [g](const VecX& q) { return geometry::metric_matrix(g, q); };
  d.drift = [b](const VecX& q) { return VecX(b(q)); };
  d.ito_drift = [g, b](const VecX& q) {
    MatX mi = geometry::metric_inverse(g, q);
    Tensor3<double> G = geometry::christoffel(g, q);
    VecX c = 0.5 * VecX(b(q));
    // The Itô correction of ½Δ: −½ μ^jk Γ^i_jk.
    double w = 0.5;
    if (NHDIFF_MUTANT("ito_as_stratonovich")) w = 0.0;
    if (NHDIFF_MUTANT("strat_correction_sign")) w = -w;
    if (NHDIFF_MUTANT("strat_correction_half")) w *= 2.0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) c(i) -= w * mi(j, k) * G(i, j, k);
    return c;
  };
  d.dlog_volume = [g](const VecX& q) {
    return ad::gradient(
        [&](const auto& p) {
          using std::log;
          return log(geometry::volume_density(g, p));
        },
        q);
  };
  return d;
}

/// Stationary density of a torus diffusion by Fourier–Galerkin.
class TorusStationary {
 public:
  /// K: modes per direction (|k|∞ ≤ K); grid: samples per direction used to
  /// compute the coefficients' Fourier transforms (≥ 4K + 2).
  TorusStationary(const TorusDiffusion& d, int K, int grid = 0);

  int modes() const { return K_; }
  /// Lebesgue density p(q), ∫ p dq = 1.
  double lebesgue_density(const VecX& q) const;
  /// ∂ p(q).
  VecX lebesgue_density_gradient(const VecX& q) const;
  /// φ(q) = p / sqrt det μ, density w.r.t. the Riemannian volume.
  double density(const VecX& q) const;
  /// d log φ (a one-form).
  VecX dlog_density(const VecX& q) const;
  /// Residual of the Galerkin system, max |(L*p)^_k| over the solved modes.
  double galerkin_residual() const { return residual_; }
  /// Minimum of p over a grid (positivity check).
  double min_density(int grid) const;

  /// Probability current (vector field) J = ½(bφ − grad φ) at q.
  VecX current(const VecX& q) const;
  /// e_p = ½ ∫ |b − grad log φ|²_μ φ vol by the periodic trapezoid rule on
  /// an n×n grid (spectrally accurate for smooth integrands).
  double entropy_production(int n) const;
  /// max over the grid of |J|_μ / max φ: zero iff detailed balance.
  double max_current(int n) const;
  /// φ-symmetry defect of a generator A on test functions f, h:
  /// |⟨Af, h⟩_φ − ⟨f, Ah⟩_φ| / (‖Af‖‖h‖ + ‖f‖‖Ah‖) in L²(φ vol), n×n
  /// trapezoid rule.  The Cauchy–Schwarz scale cannot vanish, whereas
  /// ⟨Af, h⟩ itself may (orthogonal Fourier modes).  Af, Ah: values of A
  /// applied to f, h at a point.
  double symmetry_defect(const std::function<double(const VecX&)>& f,
                         const std::function<double(const VecX&)>& Af,
                         const std::function<double(const VecX&)>& h,
                         const std::function<double(const VecX&)>& Ah, int n) const;

  const TorusDiffusion& diffusion() const { return d_; }

 private:
  void evaluate(const VecX& q, double* p, VecX* grad) const;
  TorusDiffusion d_;
  int K_;
  int n_;  // 2K+1
  Eigen::VectorXcd phat_;
  double residual_ = 0;
};

/// ∫_{T²} f dq by the n×n periodic trapezoid rule.
double torus_integral(const std::function<double(const VecX&)>& f, int n);

}  // namespace nhdiff::stochastic
