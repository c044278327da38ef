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

namespace {

/// The worst of two non-negative magnitudes; a NaN sample is not dropped
/// (the caller turns it into a named error).
double worse(double a, double b) { return (std::isnan(b) || b > a) ? b : a; }

void require_finite(double v, const char* what, const VecX& x) {
  if (!std::isfinite(v))
    throw DomainError(std::string("measure: ") + what + " is not finite at x = " + format_point(x));
}

}  // namespace

MeasureResult measure_verdict(const ChaplyginModel& model, const BaseTopology& base,
                              const std::vector<VecX>& at, const MeasureOptions& opt) {
  const int m = model.dim_base();
  if (static_cast<int>(base.periods.size()) != m)
    throw InputError("measure: the base topology lists " + std::to_string(base.periods.size()) +
                     " coordinates, the base has " + std::to_string(m));
  for (int i = 0; i < m; ++i)
    if (!(base.periods[i] >= 0.0) || !std::isfinite(base.periods[i]))
      throw InputError("measure: period of base coordinate " + std::to_string(i) +
                       " must be 0 (a line) or positive and finite");
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U01(0.0, 1.0), V(-1.0, 1.0);
  auto sample_base = [&]() {
    VecX x(m);
    for (int i = 0; i < m; ++i)
      x(i) = base.periods[i] > 0.0 ? base.periods[i] * U01(rng) : 4.0 * U01(rng) - 2.0;
    return x;
  };
  MeasureResult r;
  double scale = 1e-300, dmax = 0.0, pdefect = 0.0;
  for (int s = 0; s < opt.closed_samples; ++s) {
    const VecX x = sample_base();
    const VecX b = model.beta(x);
    for (int i = 0; i < m; ++i) require_finite(b(i), "beta", x);
    scale = worse(scale, b.cwiseAbs().maxCoeff());
    const MatX d = model.dbeta(x);
    for (int i = 0; i < d.size(); ++i) require_finite(d.data()[i], "d beta", x);
    dmax = worse(dmax, d.cwiseAbs().maxCoeff());
    // A declared period must be a period of β.
    for (int i = 0; i < m; ++i)
      if (base.periods[i] > 0.0) {
        VecX y = x;
        y(i) += base.periods[i];
        const double gap = (model.beta(y) - b).cwiseAbs().maxCoeff();
        pdefect = worse(pdefect, gap);
        if (!(gap <= 1e-9 * (1.0 + b.cwiseAbs().maxCoeff())))
          throw InputError("measure: base coordinate " + std::to_string(i) +
                           " is declared periodic with period " + std::to_string(base.periods[i]) +
                           ", but beta is not periodic there (at x = " + format_point(x) + ")");
      }
  }
  const double jscale = worse(scale, 1.0);
  r.closed_residual = dmax;
  r.beta_closed = dmax <= 1e-9 * jscale;
  const VecX x0 = VecX::Zero(m);
  double pmax = 0.0;
  for (int i = 0; i < m; ++i) {
    const double per = base.periods[i];
    if (!(per > 0.0)) continue;
    // Trapezoidal rule over the cycle s ↦ x0 + s e_i: spectrally accurate for
    // the smooth periodic integrand.
    const int npts = 64;
    const double h = per / npts;
    double P = 0.0;
    for (int s = 0; s < npts; ++s) {
      VecX y = x0;
      y(i) += s * h;
      const double bi = model.beta(y)(i);
      require_finite(bi, "beta", y);
      P += h * bi;
    }
    r.periods.push_back(P);
    pmax = worse(pmax, std::abs(P) / per);
  }
  const bool zero_periods = pmax <= 1e-9 * jscale;
  r.beta_exact = r.beta_closed && zero_periods;
  r.preserved_measure = r.beta_exact;
  if (r.beta_exact) {
    std::vector<double> logN;
    for (const auto& x : at) logN.push_back(model.potential(x, x0));
    r.log_density = logN;
    double dres = 0.0;
    for (int s = 0; s < opt.div_samples; ++s) {
      VecX z(2 * m);
      z.head(m) = sample_base();
      for (int i = 0; i < m; ++i) z(m + i) = V(rng);
      const double dv = model.density_divergence(z, x0);
      require_finite(dv, "div(N X)", z);
      dres = worse(dres, std::abs(dv));
    }
    r.div_residual = dres;
    r.density =
        "N = exp(F), F = line integral of beta from x = 0 (density w.r.t. the Liouville volume)";
  } else {
    r.density = r.beta_closed ? "none: beta is closed but has non-zero periods"
                              : "none: beta is not closed";
  }
  return r;
}

MeasureResult measure_on_torus(const ChaplyginModel& model, const std::vector<VecX>& at,
                               const MeasureOptions& opt) {
  return measure_verdict(model, BaseTopology::torus(model.dim_base()), at, opt);
}

}  // namespace nhdiff::mechanics
