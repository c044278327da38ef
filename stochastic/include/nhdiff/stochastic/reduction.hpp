#pragma once
// Equivariant reduction (paper, Section 3, Theorem `prop:S-equiv`): a
// Stratonovich operator S(x, y, y') = X_0(x) y'_0 + Σ_i X_i(x) y'_i that is
// equivariant, S(g x, ρ(g) y, ρ(g) y') = g_* S(x, y, y') (`e:S-equiv`), for
// a left action of G on Q and a representation ρ: G → O(k) acting trivially
// on the time slot, induces a diffusion on Q/G whose generator A_0 obeys
// π*(A_0 f) = A(π* f) (`e:A_0`).
//
// This header gives the numerical checks:
//   * equivariance_residual: ‖X(g x) ρ(g) − D_x(g·)(x) X(x)‖ and the drift part
//     ‖X_0(g x) − D_x(g·) X_0(x)‖ (tangent lift by AD of the action);
//   * generator_apply: A f(x) = X_0 f + ½ Σ X_i X_i f by nested AD;
// and the two worked cases: the radial part of Brownian motion in R^n
// (Bessel process, A_0 = ½ d²/dr² + (n−1)/(2r) d/dr) and the stochastic
// Calogero–Moser system (Brownian motion on Herm(n) ≅ u(n) with the trace
// form, reduced by conjugation; eigenvalues dλ_i = dB_i + Σ_{j≠i} dt/(λ_i−λ_j)).
#include <cmath>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/model.hpp"
#include "nhdiff/stochastic/schemes.hpp"

namespace nhdiff::stochastic {

/// (X F)(x) = d/dε F(x + ε X(x)) for a vector field X and a function F,
/// both generic over the scalar.
template <class S, class FX, class FF>
S apply_vector_field(const FX& X, const FF& F, const Vec<S>& x) {
  using D = ad::Dual<S>;
  Vec<S> v = X(x);
  Vec<D> xd(x.size());
  for (int i = 0; i < x.size(); ++i) xd(i) = D(x(i), v(i));
  return F(xd).d;
}

/// A f(x) = X_0 f(x) + ½ Σ_i X_i X_i f(x) (`e:A-thm`) for fields given as a
/// generic callable fields(x) → n×(k+1) matrix, column 0 the drift X_0,
/// columns 1..k the noise fields.  Nested AD (two levels of Dual).
template <class S, class Fields, class FF>
S generator_apply(const Fields& fields, int k, const FF& f, const Vec<S>& x) {
  S out = apply_vector_field(
      [&](const auto& y) {
        return Vec<typename std::decay_t<decltype(y)>::Scalar>(fields(y).col(0));
      },
      f, x);
  for (int i = 1; i <= k; ++i) {
    auto Xi = [&](const auto& y) {
      return Vec<typename std::decay_t<decltype(y)>::Scalar>(fields(y).col(i));
    };
    auto Xif = [&](const auto& y) { return apply_vector_field(Xi, f, y); };
    out += 0.5 * apply_vector_field(Xi, Xif, x);
  }
  return out;
}

/// Residual of `e:S-equiv` at (g, x): max-abs entry of
/// [X_0(gx) − D(gx) X_0(x),  X(gx) ρ(g) − D(gx) X(x)]  where X = noise columns,
/// D(gx) = ∂(act(g, x))/∂x by AD.  act(g, x) generic in the scalar of x;
/// fields(x) as for generator_apply (double only here).
template <class Fields, class Act, class G>
double equivariance_residual(const Fields& fields, const Act& act, const G& g, const MatX& rho,
                             const VecX& x) {
  MatX D = ad::jacobian([&](const auto& y) { return act(g, y); }, x);
  VecX gx = act(g, x);
  MatX Fx = fields(x), Fgx = fields(gx);
  const int k = static_cast<int>(Fx.cols()) - 1;
  double r = (Fgx.col(0) - D * Fx.col(0)).cwiseAbs().maxCoeff();
  MatX noise = Fgx.rightCols(k) * rho - D * Fx.rightCols(k);
  if (k > 0) r = std::max(r, noise.cwiseAbs().maxCoeff());
  return r;
}

// ------------------------------------------------------------- Bessel

/// Generator of the Bessel process of dimension n applied to f at r > 0:
/// ½ f''(r) + (n − 1)/(2r) f'(r), derivatives of f by AD.
template <class FF>
double bessel_generator(int n, const FF& f, double r) {
  using D = ad::Dual<double>;
  using DD = ad::Dual<D>;
  DD rr(D(r, 1.0), D(1.0, 0.0));
  DD y = f(rr);
  const double f1 = y.a.d, f2 = y.d.d;
  return 0.5 * f2 + (n - 1) / (2.0 * r) * f1;
}

/// One Euler–Maruyama step of dR = dB + s (n−1)/(2R) dt (s = +1 the Bessel
/// process; s = −1 the sign-flipped negative control), reflected at 0
/// (R and −R have the same modulus).
double bessel_em_step(int n, double R, double dB, double h, double sign = 1.0);

/// One drift-implicit Euler step of the Bessel SDE (n ≥ 2):
/// R' = R + dB + (n−1)h/(2R'), the positive root
/// R' = ½[(R + dB) + √((R + dB)² + 2(n−1)h)].  Stays positive, no blow-up at
/// small R (explicit Euler–Maruyama has heavy-tailed kicks there); weak
/// order 1.
double bessel_implicit_step(int n, double R, double dB, double h);

// ---------------------------------------------------- Calogero–Moser

/// Orthonormal basis of Herm(n) for ⟨X, Y⟩ = tr(XY) (equivalently of u(n)
/// = i·Herm(n) for ⟨A, B⟩ = −tr(AB)): n diagonal E_jj, then for j < k the
/// real (E_jk + E_kj)/√2 and imaginary i(E_jk − E_kj)/√2 (stored as
/// (real part, imaginary part) pairs of n×n real matrices).
struct HermitianBasis {
  int n = 0;
  std::vector<MatX> re, im;  // basis element a = re[a] + i im[a]
  explicit HermitianBasis(int n_);
  int size() const { return n * n; }
  /// H = Σ x_a T_a as the real 2n×2n matrix [[Re, −Im], [Im, Re]].
  template <class S>
  Mat<S> real_form(const Vec<S>& x) const {
    Mat<S> M = Mat<S>::Zero(2 * n, 2 * n);
    for (int a = 0; a < size(); ++a) {
      M.topLeftCorner(n, n) += x(a) * re[a].cast<S>();
      M.bottomRightCorner(n, n) += x(a) * re[a].cast<S>();
      M.topRightCorner(n, n) -= x(a) * im[a].cast<S>();
      M.bottomLeftCorner(n, n) += x(a) * im[a].cast<S>();
    }
    return M;
  }
  /// Eigenvalues (ascending) of H(x).
  VecX eigenvalues(const VecX& x) const;
  /// Coordinates of U H U* for a unitary U = Ur + i Ui, i.e. the adjoint
  /// action in the basis (generic scalar in x).
  template <class S>
  Vec<S> conjugate(const MatX& Ur, const MatX& Ui, const Vec<S>& x) const {
    // H = A + iB;  U H U* = (Ur + iUi)(A + iB)(Urᵀ − iUiᵀ)
    Mat<S> A = Mat<S>::Zero(n, n), B = Mat<S>::Zero(n, n);
    for (int a = 0; a < size(); ++a) {
      A += x(a) * re[a].cast<S>();
      B += x(a) * im[a].cast<S>();
    }
    Mat<S> Rr = Ur.cast<S>(), Ri = Ui.cast<S>();
    Mat<S> Pr = Rr * A - Ri * B, Pi = Rr * B + Ri * A;      // U H
    Mat<S> Qr = Pr * Rr.transpose() + Pi * Ri.transpose();  // (U H) U*
    Mat<S> Qi = Pi * Rr.transpose() - Pr * Ri.transpose();
    Vec<S> y(size());
    for (int a = 0; a < size(); ++a) {
      S s(0.0);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) s += re[a](i, j) * Qr(i, j) + im[a](i, j) * Qi(i, j);
      y(a) = s;  // ⟨T_a, Q⟩ = tr(T_a Q) for Hermitian T_a, Q
    }
    return y;
  }
};

/// The Calogero–Moser (Dyson, β = 2) generator on a symmetric function F
/// of the eigenvalues: ½ Σ ∂_i²F + Σ_i Σ_{j≠i} ∂_iF/(λ_i − λ_j)
/// (`coef` multiplies the interaction: 1 is the reduced generator; other
/// values are negative controls).  Derivatives of F by AD.
template <class FF>
double calogero_generator(const FF& F, const VecX& lam, double coef = 1.0) {
  const int n = static_cast<int>(lam.size());
  auto grad = [&](const auto& l) { return ad::gradient(F, l); };
  VecX g = ad::gradient(F, lam);
  MatX H = ad::jacobian(grad, lam);
  double out = 0.5 * H.trace();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) out += coef * g(i) / (lam(i) - lam(j));
  return out;
}

/// One Euler–Maruyama step of dλ_i = dB_i + c Σ_{j≠i} dt/(λ_i − λ_j).
void calogero_em_step(VecX& lam, const VecX& dB, double h, double coef = 1.0);

/// One drift-implicit Euler step (coef > 0): λ' = λ + dB + coef·h Σ_{j≠i} 1/(λ'_i − λ'_j),
/// i.e. λ' minimises ½|λ' − (λ + dB)|² − coef·h Σ_{i<j} log(λ'_j − λ'_i) over the
/// ordered cone (strictly convex: a unique solution, found by damped Newton).
/// The ordering is preserved, so the singular drift never produces the
/// heavy-tailed kicks of the explicit scheme.  Input λ sorted ascending.
void calogero_implicit_step(VecX& lam, const VecX& dB, double h, double coef = 1.0);

// ------------------------------------------------ engine Systems and scheme
//
// The reduced diffusions as engine Systems (Itô form, additive noise), run
// by run_ensemble / run_coupled_ensemble:
//   bessel_system(n)            dR = dB + (n−1)/(2R) dt   (stopped at R ≤ 0)
//   bessel_system(n, −1, true)  the sign-flipped drift, reflected (post_step
//                               R ← |R|): bessel_em_step under euler-maruyama
//   calogero_system(n, c)       dλ_i = dB_i + c Σ_{j≠i} dt/(λ_i − λ_j)
//   flat_brownian_system(m)     dX = dW in R^m (one Euler–Maruyama step of
//                               length t samples X_t exactly)
// and the drift-implicit Euler scheme of the first and third (the steps
// bessel_implicit_step / calogero_implicit_step):
//   auto s = drift_implicit_euler(bessel_implicit_solve(n));

/// x ← the solution of x = y + h a(t_next, x) (a the Itô drift).
using ImplicitSolve = std::function<void(double t_next, double h, const VecX& y, VecX& x)>;

/// Drift-implicit Euler x' = x + h a(t + h, x') + B(t, x) ΔW as an engine
/// Scheme (name "euler-implicit", Itô, weak order 1, strong 1 for additive
/// noise); `solve` is the system's implicit equation.
std::unique_ptr<Scheme> drift_implicit_euler(ImplicitSolve solve);

// ------------------------------------------- the reduced diffusions as models
//
// The same equations as models (model.hpp) for the batch engine, where the
// drift-implicit Euler scheme is `euler-implicit` (batch_schemes.hpp):
// BesselModel solves its implicit equation in closed form (implicit_solve,
// the root of bessel_implicit_step), CalogeroModel by the engine's Newton
// iteration.

/// dR = dB + (n − 1)/(2R) dt (Itô), stopped when R leaves (0, ∞).
struct BesselModel {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  int n = 3;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& r) const {
    return Eigen::Matrix<S, 1, 1>(S(0.5 * (n - 1)) / r(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& r) const {
    return r(0) > S(0.0);
  }
  /// The positive root of z = y + (n − 1)h/(2z).
  template <class S>
  Eigen::Matrix<S, 1, 1> implicit_solve(double, double h, const Eigen::Matrix<S, 1, 1>& y) const {
    using std::sqrt;
    return Eigen::Matrix<S, 1, 1>(0.5 * (y(0) + sqrt(y(0) * y(0) + 2.0 * (n - 1) * h)));
  }
};

/// dλ_i = dB_i + coef Σ_{j≠i} dt/(λ_i − λ_j) (Itô), N particles (static, or
/// Eigen::Dynamic with the runtime count n), stopped when the order
/// λ_1 < … < λ_n breaks.
template <int N = Eigen::Dynamic>
struct CalogeroModel {
  static constexpr int dim = N;
  static constexpr int noise_dim = N;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  int n = N > 0 ? N : 3;
  double coef = 1.0;
  int runtime_dim() const { return n; }
  int runtime_noise_dim() const { return n; }
  template <class S, class T>
  Eigen::Matrix<S, N, 1> drift(const T&, const Eigen::Matrix<S, N, 1>& l) const {
    Eigen::Matrix<S, N, 1> a = new_state<S>(*this);
    for (int i = 0; i < n; ++i) {
      S v = S(0.0);
      for (int j = 0; j < n; ++j)
        if (j != i) v += coef / (l(i) - l(j));
      a(i) = v;
    }
    return a;
  }
  template <class S, class T>
  Eigen::Matrix<S, N, N> noise(const T&, const Eigen::Matrix<S, N, 1>&) const {
    Eigen::Matrix<S, N, N> B = new_noise<S>(*this);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) B(i, j) = S(i == j ? 1.0 : 0.0);
    return B;
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, N, 1>& l) const {
    auto ok = l(1) > l(0);
    for (int i = 1; i + 1 < n; ++i) ok = simd::mask_and(ok, l(i + 1) > l(i));
    return ok;
  }
};

System bessel_system(int n, double sign = 1.0, bool reflect = false);
/// The positive root of R' = y + (n−1)h/(2R') (bessel_implicit_step).
ImplicitSolve bessel_implicit_solve(int n);
System calogero_system(int n, double coef = 1.0);
/// calogero_implicit_step from y (coef > 0).
ImplicitSolve calogero_implicit_solve(double coef = 1.0);
System flat_brownian_system(int m);

}  // namespace nhdiff::stochastic
