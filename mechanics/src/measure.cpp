#include "nhdiff/mechanics/measure.hpp"

#include <cmath>
#include <random>

namespace nhdiff::mechanics {

void gauss_legendre_01(int npts, std::vector<double>& t, std::vector<double>& w) {
  // Nodes by Newton iteration on the Legendre polynomial P_n, mapped to [0, 1].
  t.assign(npts, 0.0);
  w.assign(npts, 0.0);
  for (int i = 0; i < npts; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (npts + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= npts; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = npts * (x * p1 - p0) / (x * x - 1.0);
      double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= npts; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = npts * (x * p1 - p0) / (x * x - 1.0);
    }
    t[i] = 0.5 * (1.0 - x);
    w[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // (2/((1-x²)P'²)) · ½
  }
}

MeasureResult measure_on_torus(const ChaplyginModel& model, const std::vector<VecX>& at,
                               const MeasureOptions& opt) {
  const int m = model.dim_base();
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0.0, 2.0 * M_PI), V(-1.0, 1.0);
  MeasureResult r;
  double scale = 1e-300, dmax = 0.0, jscale = 1e-300;
  for (int s = 0; s < opt.closed_samples; ++s) {
    VecX x(m);
    for (int i = 0; i < m; ++i) x(i) = U(rng);
    VecX b = model.beta(x);
    scale = std::max(scale, b.cwiseAbs().maxCoeff());
    MatX d = model.dbeta(x);
    dmax = std::max(dmax, d.cwiseAbs().maxCoeff());
  }
  jscale = std::max(scale, 1.0);
  r.closed_residual = dmax;
  r.beta_closed = dmax <= 1e-9 * jscale;
  VecX x0 = VecX::Zero(m);
  VecX P = torus_periods([&](const VecX& y) { return model.beta(y); }, x0);
  r.periods.assign(P.data(), P.data() + P.size());
  bool zero_periods = P.cwiseAbs().maxCoeff() <= 1e-9 * 2.0 * M_PI * jscale;
  r.beta_exact = r.beta_closed && zero_periods;
  r.preserved_measure = r.beta_exact;
  if (r.beta_exact) {
    std::vector<double> logN;
    for (const auto& x : at) logN.push_back(model.potential(x, x0));
    r.log_density = logN;
    double dres = 0.0;
    for (int s = 0; s < opt.div_samples; ++s) {
      VecX z(2 * m);
      for (int i = 0; i < m; ++i) {
        z(i) = U(rng);
        z(m + i) = V(rng);
      }
      dres = std::max(dres, std::abs(model.density_divergence(z, x0)));
    }
    r.div_residual = dres;
    r.density = "N = exp(F), F = line integral of beta from x = 0 (density w.r.t. the Liouville volume)";
  } else {
    r.density = r.beta_closed ? "none: beta is closed but has non-zero periods"
                              : "none: beta is not closed";
  }
  return r;
}

}  // namespace nhdiff::mechanics
