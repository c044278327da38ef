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
    if (gn < 1e-14 * (1.0 + l.cwiseAbs().maxCoeff()))
      break;  // implicit equation solved to rounding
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

namespace {
class DriftImplicitEuler final : public Scheme {
 public:
  explicit DriftImplicitEuler(ImplicitSolve s) : solve_(std::move(s)) {}
  std::string name() const override { return "euler-implicit"; }
  Calculus calculus() const override { return Calculus::ito; }
  Orders orders(NoiseClass c) const override {
    return c == NoiseClass::additive ? Orders{true, 1.0, 1.0} : Orders{true, 0.5, 1.0};
  }
  void step(const System& sys, const SchemeOptions&, double t, double h, const Increment& inc,
            VecX& x, Workspace& ws) const override {
    sys.noise(t, x, ws.B);
    ws.y = x + ws.B * inc.dW;
    solve_(t + h, h, ws.y, x);
  }

 private:
  ImplicitSolve solve_;
};

System additive_system(std::string name, int dim) {
  System sys;
  sys.name = std::move(name);
  sys.dim = dim;
  sys.noise_dim = dim;
  sys.noise_class = NoiseClass::additive;
  sys.calculus = Calculus::ito;
  sys.noise = [dim](double, const VecX&, MatX& B) { B = MatX::Identity(dim, dim); };
  // additive noise: the Itô–Stratonovich correction vanishes
  sys.correction = [dim](double, const VecX&, VecX& out) { out.setZero(dim); };
  return sys;
}
}  // namespace

std::unique_ptr<Scheme> drift_implicit_euler(ImplicitSolve solve) {
  if (!solve) throw InputError("drift_implicit_euler: the implicit solve must be set");
  return std::make_unique<DriftImplicitEuler>(std::move(solve));
}

System bessel_system(int n, double sign, bool reflect) {
  if (n < 2) throw InputError("bessel_system: dimension n must be ≥ 2");
  System sys = additive_system("bessel", 1);
  sys.drift = [n, sign](double, const VecX& x, VecX& out) {
    out.resize(1);
    out(0) = sign * (n - 1) / (2.0 * x(0));
  };
  if (reflect)
    sys.post_step = [](double, VecX& x) { x(0) = std::abs(x(0)); };
  else
    sys.in_domain = [](double, const VecX& x) { return x(0) > 0.0; };
  return sys;
}

ImplicitSolve bessel_implicit_solve(int n) {
  return [n](double, double h, const VecX& y, VecX& x) {
    x.resize(1);
    x(0) = bessel_implicit_step(n, y(0), 0.0, h);
  };
}

System calogero_system(int n, double coef) {
  if (n < 2) throw InputError("calogero_system: n must be ≥ 2");
  System sys = additive_system("calogero-moser", n);
  sys.drift = [n, coef](double, const VecX& l, VecX& out) {
    out.setZero(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (j != i) out(i) += coef / (l(i) - l(j));
  };
  return sys;
}

ImplicitSolve calogero_implicit_solve(double coef) {
  if (!(coef > 0)) throw InputError("calogero_implicit_solve: coef must be > 0");
  return [coef](double, double h, const VecX& y, VecX& x) {
    x = y;
    calogero_implicit_step(x, VecX::Zero(y.size()), h, coef);
  };
}

System flat_brownian_system(int m) {
  if (m < 1) throw InputError("flat_brownian_system: dimension must be ≥ 1");
  System sys = additive_system("flat-bm", m);
  sys.drift = [m](double, const VecX&, VecX& out) { out.setZero(m); };
  return sys;
}

}  // namespace nhdiff::stochastic
