#pragma once
// Stochastic differential equations on a chart of R^n (and, through
// LieSde, on matrix Lie groups).
//
// A system is written once, generically in the scalar type, and used in two
// ways:
//
//  (1) templated, for exact analysis by automatic differentiation:
//        stratonovich_correction, ito_drift, stratonovich_drift,
//        to_ito / to_stratonovich, generator (A f = X_0 f + ½ Σ X_i X_i f,
//        e:A-thm), generator_ito_form (a·∇f + ½ Σ X_iᵀ ∇²f X_i),
//        lie_derivative, lie_bracket, measured_noise_class;
//  (2) type-erased, double only (struct System), for the schemes and the
//        ensemble runner: erase(sde) precomputes by AD everything a scheme
//        may need (the Itô/Stratonovich correction ½ Σ (DX_i) X_i, the noise
//        Jacobians DX_j, the weak-order-2 Taylor coefficients).
//
// Functor signatures (generic lambdas are fine; use `using std::sin;` etc.
// before unqualified calls, build constants as S(1.0) or 1.0 * x):
//
//   drift:  template <class S> Vec<S> operator()(const S& t, const Vec<S>& x) const
//           → X_0(t, x), length dim
//   noise:  template <class S> Mat<S> operator()(const S& t, const Vec<S>& x) const
//           → dim × k matrix whose column i is X_i(t, x)
//
// t has the same scalar type as x (AD differentiates in t for the weak order
// 2 terms); a control with a jump in t is fine (comparisons act on values),
// list the jump times in Sde::breakpoints so that step grids contain them.
//
// Example (geometric Brownian motion dX = μX dt + σX ∘ dW, Stratonovich):
//   auto sde = make_sde(1, 1, NoiseClass::scalar, Calculus::stratonovich,
//       [](const auto& t, const auto& x) { (void)t; return decltype(x.eval())(0.1 * x); },
//       [](const auto& t, const auto& x) { (void)t; using S = typename
//       std::decay_t<decltype(x)>::Scalar;
//                                          Mat<S> B(1, 1); B(0, 0) = 0.4 * x(0); return B; });
//   System sys = erase(sde, "gbm");
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/noise_class.hpp"

namespace nhdiff::stochastic {

// ---------------------------------------------------------------------------
// Templated system
// ---------------------------------------------------------------------------

/// δx = X_0(t, x) δt + Σ_i X_i(t, x) δW^i (Stratonovich) or the Itô equation
/// with the same symbols, as `calculus` says.
template <class Drift, class Noise>
struct Sde {
  int dim = 0;
  int noise_dim = 0;
  NoiseClass noise_class = NoiseClass::general;  ///< declared (most specific) class
  Calculus calculus = Calculus::stratonovich;
  Drift drift;
  Noise noise;
  /// Declared domain (open set of the chart, away from singular sets);
  /// empty = all of R^dim.  A path leaving it is stopped (explosion time).
  std::function<bool(double t, const VecX& x)> in_domain;
  /// Times at which drift or noise jump (controls); grids contain them.
  std::vector<double> breakpoints;
};

template <class Drift, class Noise>
Sde<std::decay_t<Drift>, std::decay_t<Noise>> make_sde(int dim, int noise_dim, NoiseClass nc,
                                                       Calculus calc, Drift&& drift,
                                                       Noise&& noise) {
  Sde<std::decay_t<Drift>, std::decay_t<Noise>> s{
      dim, noise_dim, nc, calc, std::forward<Drift>(drift), std::forward<Noise>(noise), {}, {}};
  return s;
}

namespace detail {
/// x + ε v as a vector of Dual<S> (value x, derivative v).
template <class S>
Vec<ad::Dual<S>> dual_along(const Vec<S>& x, const Vec<S>& v) {
  Vec<ad::Dual<S>> y(x.size());
  for (int i = 0; i < x.size(); ++i) y(i) = ad::Dual<S>(x(i), v(i));
  return y;
}
template <class S>
Vec<ad::Dual<S>> dual_const(const Vec<S>& x) {
  Vec<ad::Dual<S>> y(x.size());
  for (int i = 0; i < x.size(); ++i) y(i) = ad::Dual<S>(x(i), S(0.0));
  return y;
}
template <class S>
Vec<S> dual_part(const Vec<ad::Dual<S>>& y) {
  Vec<S> d(y.size());
  for (int i = 0; i < y.size(); ++i) d(i) = y(i).d;
  return d;
}
}  // namespace detail

/// Directional derivative (Dv)(x)·u of a vector-valued v(t, x) at x along u.
template <class S, class V>
Vec<S> directional_derivative(const V& v, const S& t, const Vec<S>& x, const Vec<S>& u) {
  return detail::dual_part<S>(v(ad::Dual<S>(t, S(0.0)), detail::dual_along(x, u)));
}

/// Lie derivative X f of a scalar test function f(x) along the field
/// X(t, x) (a callable returning Vec<S>), by AD.
template <class S, class F, class X>
S lie_derivative(const X& field, const F& f, const S& t, const Vec<S>& x) {
  Vec<S> v = field(t, x);
  return f(detail::dual_along(x, v)).d;
}

/// Lie bracket [X, Y](x) = (DY) X − (DX) Y of two fields by AD.
template <class S, class X, class Y>
Vec<S> lie_bracket(const X& fx, const Y& fy, const S& t, const Vec<S>& x) {
  return directional_derivative(fy, t, x, Vec<S>(fx(t, x))) -
         directional_derivative(fx, t, x, Vec<S>(fy(t, x)));
}

/// Column i of the noise as a field (t, x) ↦ X_i(t, x).
template <class Noise>
struct NoiseColumn {
  const Noise* noise;
  int i;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    return (*noise)(t, x).col(i);
  }
};

/// ½ Σ_i (DX_i) X_i at (t, x), by AD (sec3:strat-ito).  Itô drift =
/// Stratonovich drift + this; Stratonovich drift = Itô drift − this.
template <class S, class D, class N>
Vec<S> stratonovich_correction(const Sde<D, N>& sde, const S& t, const Vec<S>& x) {
  Mat<S> B = sde.noise(t, x);
  Vec<S> c = Vec<S>::Zero(x.size());
  for (int i = 0; i < B.cols(); ++i) {
    Vec<S> Xi = B.col(i);
    c += directional_derivative(NoiseColumn<N>{&sde.noise, i}, t, x, Xi);
  }
  return S(0.5) * c;
}

/// Itô drift of the system (converted if it is declared Stratonovich).
template <class S, class D, class N>
Vec<S> ito_drift(const Sde<D, N>& sde, const S& t, const Vec<S>& x) {
  Vec<S> a = sde.drift(t, x);
  if (sde.calculus == Calculus::stratonovich) a += stratonovich_correction(sde, t, x);
  return a;
}
/// Stratonovich drift of the system (converted if it is declared Itô).
template <class S, class D, class N>
Vec<S> stratonovich_drift(const Sde<D, N>& sde, const S& t, const Vec<S>& x) {
  Vec<S> a = sde.drift(t, x);
  if (sde.calculus == Calculus::ito) a -= stratonovich_correction(sde, t, x);
  return a;
}

/// Drift functor of a converted system (holds a copy of the original).
template <class D, class N>
struct ConvertedDrift {
  Sde<D, N> orig;
  Calculus target;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    return target == Calculus::ito ? ito_drift(orig, t, x) : stratonovich_drift(orig, t, x);
  }
};

/// The same diffusion written as an Itô equation (drift + ½Σ(DX_i)X_i).
template <class D, class N>
Sde<ConvertedDrift<D, N>, N> to_ito(const Sde<D, N>& sde) {
  Sde<ConvertedDrift<D, N>, N> out{sde.dim,
                                   sde.noise_dim,
                                   sde.noise_class,
                                   Calculus::ito,
                                   ConvertedDrift<D, N>{sde, Calculus::ito},
                                   sde.noise,
                                   sde.in_domain,
                                   sde.breakpoints};
  return out;
}
/// The same diffusion written as a Stratonovich equation.
template <class D, class N>
Sde<ConvertedDrift<D, N>, N> to_stratonovich(const Sde<D, N>& sde) {
  Sde<ConvertedDrift<D, N>, N> out{sde.dim,
                                   sde.noise_dim,
                                   sde.noise_class,
                                   Calculus::stratonovich,
                                   ConvertedDrift<D, N>{sde, Calculus::stratonovich},
                                   sde.noise,
                                   sde.in_domain,
                                   sde.breakpoints};
  return out;
}

/// Generator in Stratonovich form, A f = X_0 f + ½ Σ X_i (X_i f) (e:A-thm),
/// each Lie derivative by AD (nested duals; f must accept Dual<Dual<S>>).
/// X_0 is the Stratonovich drift (converted when the system is Itô).
template <class S, class D, class N, class F>
S generator(const Sde<D, N>& sde, const F& f, const S& t, const Vec<S>& x) {
  auto X0 = [&sde](const auto& tt, const auto& xx) { return stratonovich_drift(sde, tt, xx); };
  S out = lie_derivative(X0, f, t, x);
  for (int i = 0; i < sde.noise_dim; ++i) {
    NoiseColumn<N> Xi{&sde.noise, i};
    // g = X_i f as a function of x (generic in the scalar), then X_i g.
    auto g = [&](const auto& y) {
      using T = typename std::decay_t<decltype(y)>::Scalar;
      T tt(t);
      return lie_derivative(Xi, f, tt, Vec<T>(y));
    };
    out += S(0.5) * lie_derivative(Xi, g, t, x);
  }
  return out;
}

/// Generator in Itô form, a·∇f + ½ Σ_i X_iᵀ (∇²f) X_i, with a the Itô drift:
/// the gradient and Hessian of f by AD.  Equal to generator() exactly.
template <class S, class D, class N, class F>
S generator_ito_form(const Sde<D, N>& sde, const F& f, const S& t, const Vec<S>& x) {
  Vec<S> a = ito_drift(sde, t, x);
  Mat<S> B = sde.noise(t, x);
  auto grad = [&f](const auto& y) {
    using T = typename std::decay_t<decltype(y)>::Scalar;
    return ad::gradient(f, Vec<T>(y));
  };
  Vec<S> g = grad(x);
  Mat<S> H = ad::jacobian(grad, x);
  S out = a.dot(g);
  for (int i = 0; i < B.cols(); ++i) {
    Vec<S> Xi = B.col(i);
    out += S(0.5) * Xi.dot(H * Xi);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Type-erased double system (what schemes and ensembles run)
// ---------------------------------------------------------------------------

/// Coefficients of the simplified weak order 2 Itô–Taylor scheme at (t, x):
/// a Itô drift, b noise (dim × k), L0a = ∂_t a + (Da) a + ½ Σ_r D²a[b_r, b_r],
/// L0b column j = L⁰ b_j, Lja column j = (Da) b_j, Lb[j1] column j2 =
/// L^{j1} b_{j2} = (Db_{j2}) b_{j1}.
struct Weak2Terms {
  VecX a, L0a;
  MatX b, L0b, Lja;
  std::vector<MatX> Lb;
};

/// Matrix Lie group structure of a System whose state is vec(g) (column
/// major) for g in a group G ⊂ GL(N): δg = g·(ξ_0(t, g) δt + Σ ξ_i(t, g) δW^i)
/// (left-invariant form, Stratonovich), ξ's in the Lie algebra.
struct LieStructure {
  int N = 0;
  std::function<void(double t, const MatX& g, MatX& xi0)> drift;
  std::function<void(double t, const MatX& g, std::vector<MatX>& xi)> noise;
  /// Group exponential on the algebra (default: lie_exp below — the one
  /// SO(3) Rodrigues, geometry/lie/so3.hpp, for 3×3 skew matrices, Padé
  /// scaling-and-squaring otherwise).
  std::function<MatX(const MatX&)> exp;
  /// Distance of g from the group, reported by ensembles (e.g. ‖gᵀg − I‖_F
  /// for O(N)); empty = not reported.
  std::function<double(const MatX& g)> defect;
};

/// Double-only, type-erased system.  All fields but drift/noise are optional.
struct System {
  std::string name;
  int dim = 0;
  int noise_dim = 0;
  NoiseClass noise_class = NoiseClass::general;
  Calculus calculus = Calculus::stratonovich;                     ///< how `drift` is to be read
  std::function<void(double t, const VecX& x, VecX& out)> drift;  ///< X_0 as declared
  std::function<void(double t, const VecX& x, MatX& out)> noise;  ///< dim × k
  /// ½ Σ (DX_i) X_i (AD); needed to run a scheme of the other calculus.
  std::function<void(double t, const VecX& x, VecX& out)> correction;
  /// out[j] = DX_j (dim × dim Jacobian of noise field j) — Milstein.
  std::function<void(double t, const VecX& x, std::vector<MatX>& out)> noise_jacobians;
  /// Weak order 2 Taylor coefficients (Itô form) — weak2.
  std::function<void(double t, const VecX& x, Weak2Terms& out)> weak2_terms;
  std::function<bool(double t, const VecX& x)> in_domain;  ///< empty = R^dim
  /// Called after every step (chart switch, re-orthonormalisation); may
  /// change x in place.  Empty = nothing.
  std::function<void(double t, VecX& x)> post_step;
  std::vector<double> breakpoints;
  std::optional<LieStructure> lie;

  /// Drift to use for a scheme converging to `target` (converted through
  /// `correction` when the calculus differs).  Throws InputError if a
  /// conversion is needed and `correction` is empty.
  void drift_for(Calculus target, double t, const VecX& x, VecX& out) const;
};

/// Build the type-erased system; the AD-derived members are filled in.
/// Instantiate in a .cpp (nested duals of the user functors compile once).
/// erase<false>(sde, name) leaves weak2_terms empty (saves compiling the
/// third-order nested duals; the weak2 scheme then refuses the system).
template <bool Weak2 = true, class D, class N>
System erase(const Sde<D, N>& sde, std::string name = "sde");

/// Numerically measured noise class at the given points: additive if all
/// DX_i vanish, scalar if k = 1, diagonal if X_i = β_i(x_i)e_i, commutative
/// if all brackets vanish (relative tolerance tol), else general.
template <class D, class N>
NoiseClass measured_noise_class(const Sde<D, N>& sde, const std::vector<VecX>& points,
                                double t = 0.0, double tol = 1e-10);

// ---------------------------------------------------------------------------
// Matrix Lie groups
// ---------------------------------------------------------------------------

/// δg = g (ξ_0(t, g) δt + Σ ξ_i(t, g) δW^i) on G ⊂ GL(N), Stratonovich.
///   drift: template <class S> Mat<S> operator()(const S& t, const Mat<S>& g) const  (N×N)
///   noise: template <class S> std::vector<Mat<S>> operator()(const S& t, const Mat<S>& g) const
template <class Drift, class Noise>
struct LieSde {
  int N = 0;
  int noise_dim = 0;
  NoiseClass noise_class = NoiseClass::general;
  Drift drift;
  Noise noise;
  std::function<MatX(const MatX&)> exp;       ///< empty = lie_exp
  std::function<double(const MatX&)> defect;  ///< empty = orthogonality_defect
};

/// The flattened Stratonovich Sde on R^{N²} of a LieSde (X_i(vec g) = vec(g ξ_i)).
template <class D, class N>
struct LieFlatDrift {
  D drift;
  int n;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    Mat<S> g = Eigen::Map<const Mat<S>>(x.data(), n, n);
    Mat<S> v = g * drift(t, g);
    return Eigen::Map<const Vec<S>>(v.data(), n * n);
  }
};
template <class D, class N>
struct LieFlatNoise {
  N noise;
  int n;
  int k;
  template <class S>
  Mat<S> operator()(const S& t, const Vec<S>& x) const {
    Mat<S> g = Eigen::Map<const Mat<S>>(x.data(), n, n);
    std::vector<Mat<S>> xi = noise(t, g);
    Mat<S> B(n * n, k);
    for (int i = 0; i < k; ++i) {
      Mat<S> v = g * xi[i];
      B.col(i) = Eigen::Map<const Vec<S>>(v.data(), n * n);
    }
    return B;
  }
};

template <class D, class N>
Sde<LieFlatDrift<D, N>, LieFlatNoise<D, N>> flatten(const LieSde<D, N>& l) {
  Sde<LieFlatDrift<D, N>, LieFlatNoise<D, N>> s{l.N * l.N,
                                                l.noise_dim,
                                                l.noise_class,
                                                Calculus::stratonovich,
                                                LieFlatDrift<D, N>{l.drift, l.N},
                                                LieFlatNoise<D, N>{l.noise, l.N, l.noise_dim},
                                                {},
                                                {}};
  return s;
}

/// Type-erased system of a LieSde: the flattened system (so that embedding
/// schemes such as Euler–Maruyama run on it) with `lie` set (so that the
/// Lie-group schemes run on it).
template <class D, class N>
System erase_lie(const LieSde<D, N>& l, std::string name = "lie-sde");

/// Group exponential: for 3×3 skew matrices geometry::lie::SO3Element::exp
/// (the library's one SO(3) implementation), otherwise Eigen's
/// Padé scaling-and-squaring matrix exponential.
MatX lie_exp(const MatX& A);
/// ‖gᵀg − I‖_F.
double orthogonality_defect(const MatX& g);
/// Hat map R³ → so(3) and the basis Ê_1, Ê_2, Ê_3 (orthonormal for
/// ½ tr(AᵀB), Σ Ê_i² = −2 I).
template <class S>
Mat<S> hat(const S& a, const S& b, const S& c) {
  Mat<S> m(3, 3);
  m << S(0.0), -c, b, c, S(0.0), -a, -b, a, S(0.0);
  return m;
}
std::vector<MatX> so3_basis();

}  // namespace nhdiff::stochastic

#include "nhdiff/stochastic/detail/sde_erase.hpp"
