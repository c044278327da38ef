#pragma once
// Implementation of erase(), erase_lie() and measured_noise_class() (sde.hpp).
#include <cmath>

namespace nhdiff::stochastic {

namespace detail {
/// d²/ds² f(t, x + s u) at s = 0 (vector valued), by nested duals.
template <class F>
VecX second_directional(const F& f, double t, const VecX& x, const VecX& u) {
  using D1 = ad::Dual<double>;
  using D2 = ad::Dual<D1>;
  Vec<D2> y(x.size());
  for (int i = 0; i < x.size(); ++i) y(i) = D2(D1(x(i), u(i)), D1(u(i), 0.0));
  D2 tt(D1(t, 0.0), D1(0.0, 0.0));
  Vec<D2> r = f(tt, y);
  VecX out(r.size());
  for (int i = 0; i < r.size(); ++i) out(i) = r(i).d.d;
  return out;
}
/// (∂_t + u·∇) f(t, x) with time weight `tw` (1 to include ∂_t), by duals.
template <class F>
VecX transport(const F& f, double t, const VecX& x, const VecX& u, double tw) {
  using D1 = ad::Dual<double>;
  Vec<D1> r = f(D1(t, tw), dual_along(x, u));
  return dual_part<double>(r);
}
}  // namespace detail

template <bool Weak2, class D, class N>
System erase(const Sde<D, N>& sde, std::string name) {
  System s;
  s.name = std::move(name);
  s.dim = sde.dim;
  s.noise_dim = sde.noise_dim;
  s.noise_class = sde.noise_class;
  s.calculus = sde.calculus;
  s.in_domain = sde.in_domain;
  s.breakpoints = sde.breakpoints;
  s.drift = [sde](double t, const VecX& x, VecX& out) { out = sde.drift(t, x); };
  s.noise = [sde](double t, const VecX& x, MatX& out) { out = sde.noise(t, x); };
  s.correction = [sde](double t, const VecX& x, VecX& out) {
    out = stratonovich_correction(sde, t, x);
  };
  s.noise_jacobians = [sde](double t, const VecX& x, std::vector<MatX>& out) {
    using D1 = ad::Dual<double>;
    const int d = static_cast<int>(x.size());
    out.assign(sde.noise_dim, MatX::Zero(d, d));
    for (int k = 0; k < d; ++k) {
      Mat<D1> B = sde.noise(D1(t, 0.0), ad::seed(x, k));
      for (int j = 0; j < B.cols(); ++j)
        for (int i = 0; i < d; ++i) out[j](i, k) = B(i, j).d;
    }
  };
  if constexpr (Weak2)
    s.weak2_terms = [sde](double t, const VecX& x, Weak2Terms& w) {
      auto a_fn = [&sde](const auto& tt, const auto& xx) { return ito_drift(sde, tt, xx); };
      const int k = sde.noise_dim;
      w.a = a_fn(t, x);
      w.b = sde.noise(t, x);
      w.L0a = detail::transport(a_fn, t, x, w.a, 1.0);
      w.L0b.resize(x.size(), k);
      w.Lja.resize(x.size(), k);
      w.Lb.assign(k, MatX(x.size(), k));
      for (int j = 0; j < k; ++j) {
        NoiseColumn<N> bj{&sde.noise, j};
        VecX uj = w.b.col(j);
        w.L0a += 0.5 * detail::second_directional(a_fn, t, x, uj);
        w.L0b.col(j) = detail::transport(bj, t, x, w.a, 1.0);
        w.Lja.col(j) = detail::transport(a_fn, t, x, uj, 0.0);
        for (int r = 0; r < k; ++r) {
          VecX ur = w.b.col(r);
          w.L0b.col(j) += 0.5 * detail::second_directional(bj, t, x, ur);
          // L^{r} b_j = (D b_j) b_r stored in Lb[r].col(j).
          w.Lb[r].col(j) = detail::transport(bj, t, x, ur, 0.0);
        }
      }
    };
  return s;
}

template <class D, class N>
NoiseClass measured_noise_class(const Sde<D, N>& sde, const std::vector<VecX>& points, double t,
                                double tol) {
  System s = erase(sde);
  bool additive = true, diagonal = sde.noise_dim == sde.dim, commutative = true;
  std::vector<MatX> J;
  MatX B;
  for (const VecX& x : points) {
    s.noise(t, x, B);
    s.noise_jacobians(t, x, J);
    const double scale = 1.0 + B.cwiseAbs().maxCoeff();
    for (int j = 0; j < sde.noise_dim; ++j) {
      if (J[j].cwiseAbs().maxCoeff() > tol * scale) additive = false;
      if (diagonal) {
        for (int i = 0; i < sde.dim; ++i) {
          if (i != j && std::abs(B(i, j)) > tol * scale) diagonal = false;
          for (int m = 0; m < sde.dim; ++m)
            if ((i != j || m != j) && std::abs(J[j](i, m)) > tol * scale) diagonal = false;
        }
      }
      for (int i = 0; i < j; ++i) {
        VecX br = J[j] * B.col(i) - J[i] * B.col(j);
        if (br.cwiseAbs().maxCoeff() > tol * scale * scale) commutative = false;
      }
    }
  }
  if (additive) return NoiseClass::additive;
  if (sde.noise_dim == 1) return NoiseClass::scalar;
  if (diagonal) return NoiseClass::diagonal;
  if (commutative) return NoiseClass::commutative;
  return NoiseClass::general;
}

template <class D, class N>
System erase_lie(const LieSde<D, N>& l, std::string name) {
  System s = erase(flatten(l), std::move(name));
  LieStructure L;
  L.N = l.N;
  L.drift = [l](double t, const MatX& g, MatX& xi0) { xi0 = l.drift(t, g); };
  L.noise = [l](double t, const MatX& g, std::vector<MatX>& xi) {
    std::vector<MatX> v = l.noise(t, g);
    xi = std::move(v);
  };
  L.exp = l.exp ? l.exp : std::function<MatX(const MatX&)>(lie_exp);
  L.defect = l.defect ? l.defect : std::function<double(const MatX&)>(orthogonality_defect);
  s.lie = std::move(L);
  return s;
}

}  // namespace nhdiff::stochastic
