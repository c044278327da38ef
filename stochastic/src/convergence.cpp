#include "nhdiff/stochastic/convergence.hpp"

#include <unsupported/Eigen/KroneckerProduct>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

namespace nhdiff::stochastic {
namespace {

void validate(const System& sys, const VecX& x0, const StrongOrderOptions& o) {
  if (o.paths < 2)
    throw InputError("strong_order: paths must be >= 2 (got " + std::to_string(o.paths) + ")");
  if (o.levels < 3) throw InputError("strong_order: levels must be >= 3 for a slope with a spread");
  if (o.base_steps < 1) throw InputError("strong_order: base_steps must be >= 1");
  if (!(o.t_end > o.t0)) throw InputError("strong_order: t_end must exceed t0");
  if (o.bootstrap < 100) throw InputError("strong_order: bootstrap must be >= 100 resamples");
  if (!(o.confidence > 0 && o.confidence < 1))
    throw InputError("strong_order: confidence must lie in (0, 1)");
  if (x0.size() != sys.dim)
    throw InputError("strong_order: x0 has " + std::to_string(x0.size()) +
                     " coordinates, the system " + std::to_string(sys.dim));
}

// e2[p][l]: squared error of path p at level l.  Then slope and bootstrap.
OrderEstimate estimate(const std::vector<std::vector<double>>& e2, int levels, int base_steps,
                       const StrongOrderOptions& o, const std::string& ref) {
  const int M = static_cast<int>(e2.size());
  auto slope_from = [&](const std::vector<int>& idx) {
    std::vector<double> lg(levels);
    for (int l = 0; l < levels; ++l) {
      double s = 0;
      for (int i : idx) s += e2[i][l];
      lg[l] = 0.5 * std::log2(s / idx.size());
    }
    return order_from_log2_errors(lg);
  };
  OrderEstimate r;
  std::vector<int> all(M);
  for (int i = 0; i < M; ++i) all[i] = i;
  r.order = slope_from(all);
  for (int l = 0; l < levels; ++l) {
    double s = 0;
    for (int i = 0; i < M; ++i) s += e2[i][l];
    r.rms_error.push_back(std::sqrt(s / M));
    r.steps.push_back(base_steps << l);
  }
  std::mt19937_64 g(o.seed ^ 0xb007u);
  std::uniform_int_distribution<int> U(0, M - 1);
  const int B = o.bootstrap;
  std::vector<double> bs(B);
  std::vector<int> idx(M);
  for (int b = 0; b < B; ++b) {
    for (int i = 0; i < M; ++i) idx[i] = U(g);
    bs[b] = slope_from(idx);
  }
  std::sort(bs.begin(), bs.end());
  const double tail = 0.5 * (1.0 - o.confidence);
  r.lo = bs[static_cast<std::size_t>(std::floor(tail * (B - 1)))];
  r.hi = bs[static_cast<std::size_t>(std::ceil((1.0 - tail) * (B - 1)))];
  r.paths = M;
  r.confidence = o.confidence;
  std::ostringstream os;
  os << M << " paths, levels " << base_steps << ".." << (base_steps << (levels - 1)) << " steps, "
     << ref << ", bootstrap B=" << B;
  r.note = os.str();
  return r;
}

template <class Reference>
OrderEstimate run(const System& sys, const Scheme& scheme, const VecX& x0,
                  const StrongOrderOptions& o, int extra, Reference&& reference,
                  const std::string& ref_text) {
  validate(sys, x0, o);
  scheme.check(sys, o.scheme_options);
  Philox rng(o.seed);
  const int L = o.levels;
  std::vector<std::vector<double>> e2(o.paths, std::vector<double>(L));
  for (int p = 0; p < o.paths; ++p) {
    BrownianPath path(rng, p, sys.noise_dim, o.t0, o.t_end - o.t0, o.base_steps);
    const int top = L - 1 + extra;
    for (int l = 0; l < top; ++l) path.refine();
    const VecX xr = reference(path, top);
    for (int l = 0; l < L; ++l) {
      const VecX x = solve_on_path(sys, scheme, o.scheme_options, x0, path, l, o.t0);
      e2[p][l] = (x - xr).squaredNorm();
    }
  }
  return estimate(e2, L, o.base_steps, o, ref_text);
}

}  // namespace

double order_from_log2_errors(const std::vector<double>& log2e) {
  const int L = static_cast<int>(log2e.size());
  if (L < 2) throw InputError("order_from_log2_errors: needs at least two levels");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int l = 0; l < L; ++l) {
    sx += l;
    sy += log2e[l];
    sxx += l * l;
    sxy += l * log2e[l];
  }
  return -(L * sxy - sx * sy) / (L * sxx - sx * sx);
}

OrderEstimate strong_order(const System& sys, const Scheme& scheme, const VecX& x0,
                           const ExactOnPath& exact, const StrongOrderOptions& opt) {
  if (!exact) throw InputError("strong_order: the exact solution is empty");
  return run(
      sys, scheme, x0, opt, 0, [&](const BrownianPath& p, int) { return exact(p); },
      "exact solution");
}

OrderEstimate strong_order(const System& sys, const Scheme& scheme, const VecX& x0,
                           const Scheme& reference, int extra_levels,
                           const StrongOrderOptions& opt) {
  if (extra_levels < 1)
    throw InputError("strong_order: extra_levels of the reference must be >= 1");
  reference.check(sys, {});
  return run(
      sys, scheme, x0, opt, extra_levels,
      [&](const BrownianPath& p, int top) {
        return solve_on_path(sys, reference, {}, x0, p, top, opt.t0);
      },
      "reference " + reference.name() + " at +" + std::to_string(extra_levels) + " levels");
}

bool order_consistent(const OrderEstimate& e, double declared, const OrderRule& rule,
                      std::string* why) {
  std::ostringstream os;
  bool ok = true;
  if (!(e.hi - e.lo <= rule.max_width)) {
    ok = false;
    os << "interval [" << e.lo << ", " << e.hi << "] wider than " << rule.max_width
       << ": shows nothing";
  } else if (!(e.lo - rule.allowance <= declared && declared <= e.hi + rule.allowance)) {
    ok = false;
    os << "interval [" << e.lo << ", " << e.hi << "] +- " << rule.allowance << " excludes order "
       << declared;
  } else if (!(e.lo > declared - 0.5)) {
    ok = false;
    os << "lower end " << e.lo << " not above " << declared - 0.5;
  }
  if (why) *why = os.str();
  return ok;
}

void gauss_hermite(int n, std::vector<double>& x, std::vector<double>& w) {
  if (n < 1) throw InputError("gauss_hermite: the number of nodes must be ≥ 1");
  // Golub–Welsch on the Jacobi matrix of the probabilists' Hermite polynomials.
  MatX J = MatX::Zero(n, n);
  for (int i = 1; i < n; ++i) J(i, i - 1) = J(i - 1, i) = std::sqrt(static_cast<double>(i));
  Eigen::SelfAdjointEigenSolver<MatX> es(J);
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    x[i] = es.eigenvalues()(i);
    w[i] = es.eigenvectors()(0, i) * es.eigenvectors()(0, i);
  }
}

void linear_step_moments(const System& sys, const Scheme& sch, const SchemeOptions& opt, double h,
                         int nodes, MatX& EM, MatX& EMM) {
  if (!(h > 0)) throw InputError("linear_step_moments: the step h must be positive");
  const int d = sys.dim, k = sys.noise_dim;
  EM = MatX::Zero(d, d);
  EMM = MatX::Zero(d * d, d * d);
  Workspace ws;
  auto accumulate = [&](const Increment& inc, double w) {
    MatX Mx(d, d);
    for (int c = 0; c < d; ++c) {
      VecX x = VecX::Unit(d, c);
      sch.step(sys, opt, 0.0, h, inc, x, ws);
      Mx.col(c) = x;
    }
    EM += w * Mx;
    EMM += w * Eigen::kroneckerProduct(Mx, Mx).eval();
  };
  Increment inc;
  if (sch.random_kind() == RandomKind::three_point) {
    inc.resize(k, false, true);
    const int np = k * (k - 1) / 2;
    const double a = std::sqrt(3.0 * h);
    const double vals[3] = {-a, 0.0, a}, probs[3] = {1.0 / 6, 2.0 / 3, 1.0 / 6};
    int total = 1;
    for (int j = 0; j < k; ++j) total *= 3;
    for (int code = 0; code < total; ++code)
      for (int sgn = 0; sgn < (1 << np); ++sgn) {
        double w = 1.0;
        int cc = code;
        for (int j = 0; j < k; ++j) {
          inc.dW(j) = vals[cc % 3];
          w *= probs[cc % 3];
          cc /= 3;
        }
        for (int p = 0; p < np; ++p) {
          inc.V(p) = (sgn >> p) & 1 ? h : -h;
          w *= 0.5;
        }
        accumulate(inc, w);
      }
    return;
  }
  if (nodes < 1) throw InputError("linear_step_moments: nodes must be ≥ 1");
  const bool area = sch.random_kind() == RandomKind::gaussian_area;
  const int nv = area ? 2 * k : k;
  std::vector<double> gx, gw;
  gauss_hermite(nodes, gx, gw);
  inc.resize(k, area, false);
  int total = 1;
  for (int v = 0; v < nv; ++v) total *= nodes;
  const double sh = std::sqrt(h);
  std::vector<double> z(nv);
  for (int code = 0; code < total; ++code) {
    double w = 1.0;
    int cc = code;
    for (int v = 0; v < nv; ++v) {
      z[v] = gx[cc % nodes];
      w *= gw[cc % nodes];
      cc /= nodes;
    }
    for (int j = 0; j < k; ++j) inc.dW(j) = sh * z[j];
    if (area)
      for (int j = 0; j < k; ++j) inc.dZ(j) = 0.5 * h * sh * (z[j] + z[k + j] / std::sqrt(3.0));
    accumulate(inc, w);
  }
}

}  // namespace nhdiff::stochastic
