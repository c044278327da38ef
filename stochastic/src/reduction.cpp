// Equivariant reduction: Bessel and Calogero–Moser helpers (prop:S-equiv,
// sec3:calogero-moser).
#include "nhdiff/stochastic/reduction.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace nhdiff::stochastic {

double bessel_em_step(int n, double R, double dB, double h, double sign) {
  const double next = R + dB + sign * (n - 1) / (2.0 * R) * h;
  return std::abs(next);
}

double bessel_implicit_step(int n, double R, double dB, double h) {
  const double y = R + dB;
  return 0.5 * (y + std::sqrt(y * y + 2.0 * (n - 1) * h));
}

namespace {
double cm_objective(const VecX& l, const VecX& y, double c) {
  double f = 0.5 * (l - y).squaredNorm();
  for (int i = 0; i < l.size(); ++i)
    for (int j = i + 1; j < l.size(); ++j) {
      const double d = l(j) - l(i);
      if (!(d > 0)) return INFINITY;
      f -= c * std::log(d);
    }
  return f;
}
}  // namespace

void calogero_implicit_step(VecX& lam, const VecX& dB, double h, double coef) {
  if (!(coef > 0)) throw InputError("calogero_implicit_step: coef must be > 0");
  const int n = static_cast<int>(lam.size());
  const VecX y = lam + dB;
  const double c = coef * h;
  // Start: y sorted, spread to gaps ≥ √c so the start is inside the cone.
  VecX l = y;
  std::sort(l.data(), l.data() + n);
  const double minsep = std::sqrt(c);
  for (int i = 1; i < n; ++i) l(i) = std::max(l(i), l(i - 1) + minsep);
  auto gradient = [&](const VecX& v) {
    VecX g = v - y;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (j != i) g(i) -= c / (v(i) - v(j));
    return g;
  };
  double f = cm_objective(l, y, c);
  for (int it = 0; it < 100; ++it) {
    const VecX g = gradient(l);
    const double gn = g.cwiseAbs().maxCoeff();
    if (gn < 1e-14 * (1.0 + l.cwiseAbs().maxCoeff())) break;  // implicit equation solved to rounding
    MatX H = MatX::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double d = l(i) - l(j);
        H(i, i) += c / (d * d);
        H(i, j) -= c / (d * d);
      }
    const VecX step = H.llt().solve(g);
    // Damped Newton: halve until the objective does not increase, or (near
    // the solution, where f is flat to rounding) the gradient decreases.
    double a = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 60; ++ls, a *= 0.5) {
      const VecX cand = l - a * step;
      const double fc = cm_objective(cand, y, c);
      if (!std::isfinite(fc)) continue;
      if (fc <= f || gradient(cand).cwiseAbs().maxCoeff() < gn) {
        l = cand;
        f = fc;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
  }
  lam = l;
}

HermitianBasis::HermitianBasis(int n_) : n(n_) {
  if (n < 1) throw InputError("HermitianBasis: n must be >= 1");
  const double s = 1.0 / std::sqrt(2.0);
  for (int j = 0; j < n; ++j) {
    MatX E = MatX::Zero(n, n);
    E(j, j) = 1.0;
    re.push_back(E);
    im.push_back(MatX::Zero(n, n));
  }
  for (int j = 0; j < n; ++j)
    for (int k = j + 1; k < n; ++k) {
      MatX R = MatX::Zero(n, n), I = MatX::Zero(n, n);
      R(j, k) = R(k, j) = s;
      re.push_back(R);
      im.push_back(MatX::Zero(n, n));
      I(j, k) = s;  // i(E_jk − E_kj)/√2: imaginary part (E_jk − E_kj)/√2
      I(k, j) = -s;
      re.push_back(MatX::Zero(n, n));
      im.push_back(I);
    }
}

VecX HermitianBasis::eigenvalues(const VecX& x) const {
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(n, n);
  for (int a = 0; a < size(); ++a) {
    H.real() += x(a) * re[a];
    H.imag() += x(a) * im[a];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(H, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

void calogero_em_step(VecX& lam, const VecX& dB, double h, double coef) {
  const int n = static_cast<int>(lam.size());
  VecX drift = VecX::Zero(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) drift(i) += 1.0 / (lam(i) - lam(j));
  lam += dB + coef * h * drift;
}

}  // namespace nhdiff::stochastic
