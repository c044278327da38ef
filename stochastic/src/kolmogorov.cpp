#include "nhdiff/stochastic/kolmogorov.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "nhdiff/mutation.hpp"

namespace nhdiff::stochastic {
namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
using cd = std::complex<double>;

/// Fourier coefficients f̂_k = G^{-2} Σ f(q) e^{-i k·q}, k ∈ [-L, L]², of
/// grid samples f(2π i/G, 2π j/G), by two separable 1-D transforms.
Eigen::MatrixXcd dft2(const Eigen::MatrixXd& f, int L) {
  const int G = static_cast<int>(f.rows());
  const int n = 2 * L + 1;
  Eigen::MatrixXcd E(n, G);  // E(k, i) = e^{-i k q_i}
  for (int k = -L; k <= L; ++k)
    for (int i = 0; i < G; ++i) E(k + L, i) = std::polar(1.0, -kTwoPi * k * i / G);
  Eigen::MatrixXcd out = E * f.cast<cd>() * E.transpose();
  return out / static_cast<double>(G * G);
}
}  // namespace

double torus_integral(const std::function<double(const VecX&)>& f, int n) {
  double s = 0;
  VecX q(2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      q << kTwoPi * i / n, kTwoPi * j / n;
      s += f(q);
    }
  return s * (kTwoPi / n) * (kTwoPi / n);
}

TorusStationary::TorusStationary(const TorusDiffusion& d, int K, int grid)
    : d_(d), K_(K), n_(2 * K + 1) {
  if (K < 1) throw InputError("TorusStationary: modes K must be >= 1");
  const int G = std::max(grid, 4 * K + 4);
  // Samples of a = μ^{-1} (three entries) and of the Itô drift c.
  Eigen::MatrixXd a00(G, G), a01(G, G), a11(G, G), c0(G, G), c1(G, G);
  VecX q(2);
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j) {
      q << kTwoPi * i / G, kTwoPi * j / G;
      MatX mu = d.metric(q);
      if (mu.rows() != 2) throw InputError("TorusStationary: the metric must be 2x2 (T²)");
      MatX a = mu.inverse();
      VecX c = d.ito_drift(q);
      if (!a.allFinite() || !c.allFinite())
        throw DomainError("TorusStationary: non-finite coefficient at q = " + format_point(q));
      a00(i, j) = a(0, 0);
      a01(i, j) = a(0, 1);
      a11(i, j) = a(1, 1);
      c0(i, j) = c(0);
      c1(i, j) = c(1);
    }
  const int L = 2 * K;
  Eigen::MatrixXcd A00 = dft2(a00, L), A01 = dft2(a01, L), A11 = dft2(a11, L);
  Eigen::MatrixXcd C0 = dft2(c0, L), C1 = dft2(c1, L);
  const int N = n_ * n_;
  // ½ of the second-order part of L* (the generator's ½ Δ).
  const double half = NHDIFF_MUTANT("kolmogorov_half") ? 1.0 : 0.5;
  Eigen::MatrixXcd Mt = Eigen::MatrixXcd::Zero(N, N);
  const cd I(0, 1);
  for (int k0 = -K; k0 <= K; ++k0)
    for (int k1 = -K; k1 <= K; ++k1) {
      const int row = (k0 + K) * n_ + (k1 + K);
      for (int l0 = -K; l0 <= K; ++l0)
        for (int l1 = -K; l1 <= K; ++l1) {
          const int col = (l0 + K) * n_ + (l1 + K);
          const int m0 = k0 - l0 + L, m1 = k1 - l1 + L;
          // (L*p)^_k = Σ_l [−½ k_i k_j â^ij_{k−l} − i k_i ĉ^i_{k−l}] p̂_l
          cd e = -half * (double(k0 * k0) * A00(m0, m1) + 2.0 * double(k0 * k1) * A01(m0, m1) +
                          double(k1 * k1) * A11(m0, m1)) -
                 I * (double(k0) * C0(m0, m1) + double(k1) * C1(m0, m1));
          Mt(row, col) = e;
        }
    }
  // The k = 0 row of L* vanishes identically (total mass is conserved);
  // replace it by the normalisation ∫ p dq = 4π² p̂_0 = 1.
  const int zero = K * n_ + K;
  Eigen::MatrixXcd S = Mt;
  S.row(zero).setZero();
  S(zero, zero) = 1.0;
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(N);
  rhs(zero) = 1.0 / (kTwoPi * kTwoPi);
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(S);
  phat_ = lu.solve(rhs);
  residual_ = (Mt * phat_).cwiseAbs().maxCoeff();
  if (!phat_.allFinite())
    throw DomainError("TorusStationary: the Fokker–Planck system is singular");
}

void TorusStationary::evaluate(const VecX& q, double* p, VecX* grad) const {
  // e^{i k·q} = e^{i k0 q0} e^{i k1 q1}: powers by recurrence, then one
  // pass over the (2K+1)² coefficients.
  Eigen::VectorXcd e0(n_), e1(n_);
  const cd w0 = std::polar(1.0, q(0)), w1 = std::polar(1.0, q(1));
  e0(K_) = e1(K_) = 1.0;
  for (int k = 1; k <= K_; ++k) {
    e0(K_ + k) = e0(K_ + k - 1) * w0;
    e1(K_ + k) = e1(K_ + k - 1) * w1;
    e0(K_ - k) = std::conj(e0(K_ + k));
    e1(K_ - k) = std::conj(e1(K_ + k));
  }
  cd s = 0, s0 = 0, s1 = 0;
  for (int a = 0; a < n_; ++a) {
    cd row = 0, row1 = 0;
    for (int b = 0; b < n_; ++b) {
      cd t = phat_(a * n_ + b) * e1(b);
      row += t;
      row1 += double(b - K_) * t;
    }
    row *= e0(a);
    row1 *= e0(a);
    s += row;
    s0 += double(a - K_) * row;
    s1 += row1;
  }
  if (p) *p = s.real();
  if (grad) {
    grad->resize(2);
    (*grad) << -s0.imag(), -s1.imag();  // Re(i z) = −Im z
  }
}

double TorusStationary::lebesgue_density(const VecX& q) const {
  double p;
  evaluate(q, &p, nullptr);
  return p;
}

VecX TorusStationary::lebesgue_density_gradient(const VecX& q) const {
  VecX g;
  evaluate(q, nullptr, &g);
  return g;
}

double TorusStationary::density(const VecX& q) const {
  return lebesgue_density(q) / std::sqrt(d_.metric(q).determinant());
}

VecX TorusStationary::dlog_density(const VecX& q) const {
  double p;
  VecX g;
  evaluate(q, &p, &g);
  if (NHDIFF_MUTANT("kolmogorov_volume_dropped"))
    return g / p;  // Lebesgue, not Riemannian, density
  return g / p - d_.dlog_volume(q);
}

double TorusStationary::min_density(int grid) const {
  double m = std::numeric_limits<double>::infinity();
  VecX q(2);
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      q << kTwoPi * i / grid, kTwoPi * j / grid;
      m = std::min(m, lebesgue_density(q));
    }
  return m;
}

VecX TorusStationary::current(const VecX& q) const {
  MatX mu = d_.metric(q);
  const double phi = density(q);
  return 0.5 * phi * (d_.drift(q) - mu.inverse() * dlog_density(q));
}

double TorusStationary::entropy_production(int n) const {
  return torus_integral(
      [&](const VecX& q) {
        MatX mu = d_.metric(q);
        VecX w = mu * d_.drift(q) - dlog_density(q);  // one-form β − d log φ
        return 0.5 * w.dot(mu.inverse() * w) * lebesgue_density(q);
      },
      n);
}

double TorusStationary::max_current(int n) const {
  double m = 0, pmax = 0;
  VecX q(2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      q << kTwoPi * i / n, kTwoPi * j / n;
      VecX J = current(q);
      m = std::max(m, std::sqrt(J.dot(d_.metric(q) * J)));
      pmax = std::max(pmax, density(q));
    }
  return m / pmax;
}

double TorusStationary::symmetry_defect(const std::function<double(const VecX&)>& f,
                                        const std::function<double(const VecX&)>& Af,
                                        const std::function<double(const VecX&)>& h,
                                        const std::function<double(const VecX&)>& Ah, int n) const {
  double lhs = 0, rhs = 0, nAf = 0, nh = 0, nf = 0, nAh = 0;
  VecX q(2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      q << kTwoPi * i / n, kTwoPi * j / n;
      const double p = lebesgue_density(q);  // φ vol = p dq
      const double fv = f(q), hv = h(q), afv = Af(q), ahv = Ah(q);
      lhs += afv * hv * p;
      rhs += fv * ahv * p;
      nAf += afv * afv * p, nh += hv * hv * p, nf += fv * fv * p, nAh += ahv * ahv * p;
    }
  return std::abs(lhs - rhs) / (std::sqrt(nAf * nh) + std::sqrt(nf * nAh));
}

}  // namespace nhdiff::stochastic
