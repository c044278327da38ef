// Claim e:mot-PG (Section 1): the naive constrained equation
//     δΓ = Σ_i P X_{h^i}(Γ) δW^i,      h^i = ⟨p, u_i(q)⟩,
// built from an orthonormal frame (u_i) of μ, has a generator that depends
// on the frame.  Checked on G-Chaplygin systems with non-integrable D (the
// non-holonomic particle, the two-wheeled robot, a seeded random abelian
// Chaplygin system) seen as non-holonomic systems (Q, μ, D = ker A).
//
// Where the equation lives.  The paper writes it on T*Q.  We work on TQ
// through the Legendre transform v = μ^{-1}p: then h^i(q, v) = μ_q(v, u_i(q)),
// the canonical symplectic form pulled back is Ω (mechanics::omega_TQ), and
// X_h is defined by i_{X_h} Ω = dh, the convention of
// mechanics::hamiltonian_field_TQ (it makes X_H the geodesic spray for
// H = ½|v|²).  P is the library's projection T(TQ)|D → C along C^Ω
// (mechanics::nonholonomic_projection), so Y_i = P X_{h^i} is tangent to D.
//
// Derivation.  Tτ X_{h^i} = u_i (the Hamiltonian field of a momentum
// function is the cotangent lift of u_i), hence by e:Pi Tτ Y_i = Π u_i: the
// q-component of the naive equation is a closed Stratonovich SDE on Q,
//     δq = Σ_i Π u_i(q) δW^i,
// and on functions f∘τ the generator is L_F f = ½ Σ (Πu_i)(Πu_i) f =
// ½ a_F : ∇²f + b_F · ∇f (coordinate derivatives) with
//     a_F = Σ_i Πu_i (Πu_i)ᵀ = Π μ^{-1} Πᵀ     (F Fᵀ = μ^{-1}: frame-free),
//     b_F = ½ Σ_i D(Πu_i)[Πu_i]                (the Itô correction).
// Change the frame by a point-dependent rotation, u'_i = Σ_j u_j O_ji(q),
// O(q) ∈ SO(n).  Then Πu'_i = Σ_j O_ji Πu_j, and in Σ_i D(Πu'_i)[Πu'_i] the
// terms with D(Πu_j) recombine through O Oᵀ = I, leaving
//     b_{F'} − b_F = ½ Σ_{i,j} dO_ji[Πu'_i] Π u_j,                     (1)
// which vanishes for a constant O but not in general: the first-order part
// of the generator is frame dependent, the second-order part is not.  On
// the whole state space D the fields change by
//     Y'_i = Σ_j O_ji Y_j + Σ_j h^j P X_{O_ji},                         (2)
// (h'^i = Σ_j O_ji h^j), and X_φ for a function φ(q) is vertical: the
// velocity rows of the diffusion matrix Σ Y_i Y_iᵀ change too.
// Constrained Brownian motion (prop:Gamma-nh), in the frame F the
// Stratonovich SDE δq = X_0^F dt + Σ Πu_i δW^i with X_0^F = −½ Σ Π∇_{Πu_i}u_i,
// is frame independent: Π∇_{Πu'_i}u'_i summed over i equals
// Σ_j Π∇_{Πu_j}u_j + Σ_{ij} dO_ji[Πu'_i] Πu_j, so X_0^{F'} − X_0^F =
// −(b_{F'} − b_F) and the Itô drift b_F + X_0^F does not depend on F.
//
// The check.  (i) At random points (q, v ∈ D_q), random frames and random
// non-constant rotation fields O(q), on three systems: Tτ X_{h^i} = u_i and
// Tτ P X_{h^i} = Πu_i; identity (2) with P and Ω from the library; a_F =
// a_{F'}; b_F ≠ b_{F'} well above rounding, with (1) reproducing the AD
// difference; the constrained-BM Itô drift agrees in both frames; and the
// control: freezing O at its value at the point (a constant rotation) makes
// the drift difference vanish to rounding, so the difference found is due
// to dO ≠ 0 (a mutant with a constant frame change is caught).  (ii) Monte
// Carlo: both naive equations (their closed q-part, by the e:Pi step above,
// checked in (i)) driven by the same Brownian path, as one SDE on Q × Q,
// so E[f(q_T) − f(q'_T)] has a paired standard error; likewise constrained
// BM in the two frames.  The naive pair must differ by more than k standard
// errors plus the bias budget; the constrained pair must agree within it.
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "condition_number.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/mechanics/chaplygin.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_brownian_model.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/nonholonomic.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/batch_coupled.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
using stochastic::EnsembleOptions;
using stochastic::EnsembleResult;

/// A point-dependent rotation O(q) ∈ SO(n): the product of Givens rotations
/// in the planes (a, a+1), a = 0..n−2, by the angles
/// θ_a(q) = s_a sin(w_a·q + φ_a).  With |s_a| ≈ 1 and w_a ~ N(0, 1) the
/// derivative dO is O(1) everywhere except on a null set.
struct RotationField {
  int n = 0;
  VecX s, phi;
  std::vector<VecX> w;
  static RotationField sample(int n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> amp(0.7, 1.3), ph(0.0, 6.283185307179586);
    RotationField r;
    r.n = n;
    r.s.resize(n - 1);
    r.phi.resize(n - 1);
    for (int a = 0; a < n - 1; ++a) {
      r.s(a) = (sampling::normal(rng) < 0 ? -1.0 : 1.0) * amp(rng);
      r.phi(a) = ph(rng);
      r.w.push_back(sampling::normal_vector(rng, n));
    }
    return r;
  }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    Mat<S> O = Mat<S>::Identity(n, n);
    for (int a = 0; a < n - 1; ++a) {
      S arg = S(phi(a));
      for (int l = 0; l < n; ++l) arg += w[a](l) * q(l);
      const S th = s(a) * sin(arg);
      const S c = cos(th), sn = sin(th);
      // O ← O · G_a(θ_a), G_a the rotation in the plane (a, a+1).
      for (int i = 0; i < n; ++i) {
        const S x = O(i, a), y = O(i, a + 1);
        O(i, a) = c * x + sn * y;
        O(i, a + 1) = -sn * x + c * y;
      }
    }
    return O;
  }
};

/// An orthonormal frame field of μ: Gram–Schmidt of the constant columns R
/// (constrained_diffusion's orthonormal_frame_field), optionally rotated on
/// the right by O(q) (mode rotated) or by the constant O(q_frozen) (mode
/// frozen, the control).
enum class FrameMode { plain, rotated, frozen };

template <class Sys>
struct FrameField {
  const Sys* sys = nullptr;
  MatX R;
  const RotationField* rot = nullptr;
  FrameMode mode = FrameMode::plain;
  VecX q_frozen;
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> u = orthonormal_frame_field(SystemMetric<Sys>{*sys}, q, R);
    if (mode == FrameMode::rotated) return Mat<S>(u * (*rot)(q));
    if (mode == FrameMode::frozen) return Mat<S>(u * (*rot)(q_frozen).template cast<S>());
    return u;
  }
};

/// Π(q), the μ-orthogonal projection onto D = ker A, through the
/// horizontal lift (chaplygin.hpp; no rank test per call, which keeps the
/// Monte Carlo cheap).  Part (i) compares it with the general form
/// orthogonal_projection of constrained_diffusion.hpp.
template <class S, class Sys>
Mat<S> proj(const Sys& sys, const Vec<S>& q) {
  return orthogonal_projection_D(sys, q);
}

/// Noise of the closed q-part of the naive equation in frame F: Π F (n×n).
template <class S, class Sys>
Mat<S> naive_noise(const Sys& sys, const FrameField<Sys>& F, const Vec<S>& q) {
  return Mat<S>(proj(sys, q) * F(q));
}

/// Stratonovich drift of constrained BM in frame F: X_0^F = −½ Σ Π∇_{Πu_i}u_i,
/// with ∇_X u_i = (Du_i) X + Γ(X, u_i); the n partial derivatives of the
/// frame are taken once.
template <class S, class Sys>
Vec<S> cbm_drift(const Sys& sys, const FrameField<Sys>& F, const Vec<S>& q) {
  const int n = sys.dim_q();
  const Mat<S> u = F(q);
  const Mat<S> Pi = proj(sys, q);
  const Mat<S> Pu = Pi * u;
  const Tensor3<S> G = geometry::christoffel(SystemMetric<Sys>{sys}, q);
  Vec<S> nab = Vec<S>::Zero(n);
  for (int l = 0; l < n; ++l) {
    const Mat<S> du = ad::partial_matrix([&](const auto& p) { return F(p); }, q, l);
    for (int i = 0; i < n; ++i) nab += Vec<S>(du.col(i)) * Pu(l, i);
  }
  for (int i = 0; i < n; ++i) nab += geometry::contract(G, Vec<S>(Pu.col(i)), Vec<S>(u.col(i)));
  return Vec<S>(S(-0.5) * (Pi * nab));
}

/// Itô correction ½ Σ_i D(Πu_i)[Πu_i] of the naive q-equation in frame F,
/// through the stochastic layer's stratonovich_correction (AD).
template <class Sys>
VecX naive_ito_drift(const Sys& sys, const FrameField<Sys>& F, const VecX& q) {
  const int n = sys.dim_q();
  auto sde = stochastic::make_sde(
      n, n, stochastic::NoiseClass::general, stochastic::Calculus::stratonovich,
      [n](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        return Vec<S>(Vec<S>::Zero(n));
      },
      [&sys, &F](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        return naive_noise<S>(sys, F, Vec<S>(x));
      });
  return stochastic::stratonovich_correction(sde, 0.0, q);
}

/// The Hamiltonian field of a function φ on TQ (i_X Ω = dφ), φ given by its
/// gradient at z = (q, v).
template <class Sys>
VecX hamiltonian_field(const Sys& sys, const VecX& q, const VecX& v, const VecX& dphi) {
  return linalg::solve(omega_TQ(ChaplyginAsNH<Sys>{sys}, q, v).transpose(), dphi);
}

/// X_{h^i} for h^i(q, v) = μ_q(v, u_i(q)), all i: columns of a 2n×n matrix.
template <class Sys>
MatX momentum_fields(const Sys& sys, const FrameField<Sys>& F, const VecX& q, const VecX& v) {
  const int n = sys.dim_q();
  VecX z(2 * n);
  z << q, v;
  MatX X(2 * n, n);
  for (int i = 0; i < n; ++i) {
    VecX dh = ad::gradient(
        [&](const auto& y) {
          using T = typename std::decay_t<decltype(y)>::Scalar;
          Vec<T> qq = y.head(n), vv = y.tail(n);
          return vv.dot(sys.template metric<T>(qq) * Vec<T>(F(qq).col(i)));
        },
        z);
    X.col(i) = hamiltonian_field(sys, q, v, dh);
  }
  return X;
}

struct IdentityStats {
  Extremum pi = Extremum::max("|Pi (horizontal lift) - Pi (general form)|");
  Extremum lift = Extremum::max("|T tau X_{h^i} - u_i| / |u|");
  Extremum epi = Extremum::max("|T tau P X_{h^i} - Pi u_i| / |u|");
  Extremum mech = Extremum::max("|Y'_i - sum O_ji Y_j - sum h^j P X_{O_ji}| / |Y|");
  Extremum diff_a = Extremum::max("|a_F - a_F'| / |a_F|");
  Extremum diff_qq = Extremum::max("|q-block of sum Y Y^T - a_F| / |a_F|");
  Extremum rel_b_min = Extremum::min("|b_F - b_F'| / (|b_F| + |b_F'|), smallest");
  Extremum rel_b_max = Extremum::max("|b_F - b_F'| / (|b_F| + |b_F'|), largest");
  Extremum formula1 = Extremum::max("|(b_F' - b_F) - formula (1)| / scale");
  Extremum cbm = Extremum::max("|Ito drift of CBM in F - in F'| / scale");
  Extremum frozen = Extremum::max("|b_F - b_{F O(q0)}| / scale (constant rotation)");
  Extremum vv_min = Extremum::min("|v-rows of sum Y Y^T - sum Y' Y'^T| / |sum Y Y^T|, smallest");
  Extremum kappa_q = Extremum::max("cond(mu) cond(A mu^-1 A^T)");
  Extremum kappa_tq = Extremum::max("cond(Omega) + cond(mu) cond(A mu^-1 A^T)");
  int dim_max = 0;
  int points = 0;
};

/// One random point (q, v ∈ D_q), frame, and rotation field of `sys`.
template <class Sys>
void identities_at(const Sys& sys, std::mt19937_64& rng, IdentityStats& st) {
  const int n = sys.dim_q();
  VecX q(n), w(n);
  for (int l = 0; l < n; ++l) q(l) = sampling::normal(rng), w(l) = sampling::normal(rng);
  const MatX Pi = proj(sys, q);
  st.pi.add(
      max_abs(Pi - orthogonal_projection(SystemMetric<Sys>{sys}, ConnectionForms<Sys>{sys}, q)));
  const VecX v = Pi * w;  // a point of D
  const RotationField rot = RotationField::sample(n, rng);
  FrameField<Sys> F{&sys, geometry::random_orthogonal(n, rng), nullptr, FrameMode::plain, q};
  FrameField<Sys> Fr = F, Ff = F;
  Fr.rot = Ff.rot = &rot;
  Fr.mode = FrameMode::rotated;
  Ff.mode = FrameMode::frozen;

  const MatX P = nonholonomic_projection(ChaplyginAsNH<Sys>{sys}, q, v);
  {
    const MatX mu = sys.template metric<double>(q), a = ConnectionForms<Sys>{sys}(q);
    const double kq =
        condition_number(mu) * condition_number(MatX(a * mu.inverse() * a.transpose()));
    st.kappa_q.add(kq);
    st.kappa_tq.add(condition_number(omega_TQ(ChaplyginAsNH<Sys>{sys}, q, v)) + kq);
    if (n > st.dim_max) st.dim_max = n;
  }
  const MatX u = F(q), ur = Fr(q), O = rot(q);
  const MatX X = momentum_fields(sys, F, q, v), Xr = momentum_fields(sys, Fr, q, v);
  const MatX Y = P * X, Yr = P * Xr;
  const double su = u.norm();
  st.lift.add(max_of({max_abs(X.topRows(n) - u), max_abs(Xr.topRows(n) - ur)}) / su);
  st.epi.add(max_of({max_abs(Y.topRows(n) - Pi * u), max_abs(Yr.topRows(n) - Pi * ur)}) / su);
  // (2): Y'_i = Σ_j O_ji Y_j + Σ_j h^j P X_{O_ji}, h^j = μ(v, u_j), X_φ with
  // dφ = (∂_q O_ji, 0).
  {
    std::vector<MatX> dO;
    for (int l = 0; l < n; ++l)
      dO.push_back(ad::partial_matrix([&](const auto& p) { return rot(p); }, q, l));
    const VecX h = u.transpose() * (sys.template metric<double>(q) * v);
    MatX rhs = Y * O;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        VecX dphi = VecX::Zero(2 * n);
        for (int l = 0; l < n; ++l) dphi(l) = dO[l](j, i);
        rhs.col(i) += h(j) * (P * hamiltonian_field(sys, q, v, dphi));
      }
    st.mech.add(max_abs(Yr - rhs) / (1.0 + Y.norm()));
  }
  // Diffusion matrices on TQ (restricted to D) and on Q.
  const MatX A = Y * Y.transpose(), Ar = Yr * Yr.transpose();
  const MatX aF = naive_noise<double>(sys, F, q) * naive_noise<double>(sys, F, q).transpose();
  const MatX aFr = naive_noise<double>(sys, Fr, q) * naive_noise<double>(sys, Fr, q).transpose();
  st.diff_a.add(max_abs(aF - aFr) / aF.norm());
  st.diff_qq.add(
      max_of({max_abs(A.topLeftCorner(n, n) - aF), max_abs(Ar.topLeftCorner(n, n) - aFr)}) /
      aF.norm());
  st.vv_min.add(max_abs(A.bottomRows(n) - Ar.bottomRows(n)) / A.norm());
  // First-order parts.
  const VecX b = naive_ito_drift(sys, F, q), br = naive_ito_drift(sys, Fr, q);
  const VecX bf = naive_ito_drift(sys, Ff, q);
  const double scale = 1.0 + b.norm() + br.norm();
  const double rel = (b - br).norm() / (b.norm() + br.norm());
  st.rel_b_min.add(rel);
  st.rel_b_max.add(rel);
  VecX f1 = VecX::Zero(n);  // formula (1)
  {
    const MatX Pu = Pi * u, Pur = Pi * ur;
    for (int i = 0; i < n; ++i) {
      MatX dOi = MatX::Zero(n, n);  // dO[Πu'_i]
      for (int l = 0; l < n; ++l)
        dOi += Pur(l, i) * ad::partial_matrix([&](const auto& p) { return rot(p); }, q, l);
      for (int j = 0; j < n; ++j) f1 += 0.5 * dOi(j, i) * Pu.col(j);
    }
  }
  st.formula1.add(max_abs((br - b) - f1) / scale);
  const VecX c = b + cbm_drift<double>(sys, F, q), cr = br + cbm_drift<double>(sys, Fr, q);
  st.cbm.add(max_abs(c - cr) / scale);
  st.frozen.add(max_abs(b - bf) / scale);
  ++st.points;
}

// ---- Monte Carlo ------------------------------------------------------------

/// Both frames' equations as one Stratonovich SDE on Q × Q, x = (q, q'),
/// driven by the same W: noise [ΠF(q); ΠF'(q')], drift 0 (naive) or
/// [X_0^F(q); X_0^{F'}(q')] (constrained BM).
template <class Sys>
stochastic::System pair_system(const Sys& sys, const FrameField<Sys>& F, const FrameField<Sys>& Fr,
                               bool constrained, const std::string& name) {
  const int n = sys.dim_q();
  auto drift = [&sys, F, Fr, constrained, n](const auto& t, const auto& x) {
    (void)t;
    using S = typename std::decay_t<decltype(x)>::Scalar;
    Vec<S> out = Vec<S>::Zero(2 * n);
    if (constrained) {
      out.head(n) = cbm_drift<S>(sys, F, Vec<S>(x.head(n)));
      out.tail(n) = cbm_drift<S>(sys, Fr, Vec<S>(x.tail(n)));
    }
    return out;
  };
  auto noise = [&sys, F, Fr, n](const auto& t, const auto& x) {
    (void)t;
    using S = typename std::decay_t<decltype(x)>::Scalar;
    Mat<S> B(2 * n, n);
    B.topRows(n) = naive_noise<S>(sys, F, Vec<S>(x.head(n)));
    B.bottomRows(n) = naive_noise<S>(sys, Fr, Vec<S>(x.tail(n)));
    return B;
  };
  auto sde = stochastic::make_sde(2 * n, n, stochastic::NoiseClass::general,
                                  stochastic::Calculus::stratonovich, drift, noise);
  return stochastic::erase<false>(sde, name);
}

/// The same pair equation on SIMD lanes (the batch engine), written with the
/// lane-safe pieces of the library: the horizontal lift and Cholesky of
/// ConstrainedBrownianModel / stochastic/lane_linalg.hpp, Gram–Schmidt in μ,
/// and the Koszul form of the connection, so that no Christoffel symbol and
/// no μ⁻¹ is needed:
///   F = R · GS(Rᵀ μ R) (· O(q) for the rotated frame), Π = H μ0⁻¹ Hᵀ μ,
///   X_0^F = −½ H μ0⁻¹ Hᵀ Σ_i [μ (Du_i)[X_i] + μΓ(X_i, u_i)],  X_i = Π u_i,
///   μΓ(X, u)_l = ½ [(Dμ[X] u)_l + (Dμ[u] X)_l − Xᵀ (∂_l μ) u].
/// check_mot_pg checks it against pair_system (the scalar route of part (i))
/// at random points before it runs.
template <class Sys, int N, int Mb>
struct PairLaneModel {
  static constexpr bool batch_flatten = false;  // the system's dynamic-size functors
  static constexpr int dim = 2 * N;
  static constexpr int noise_dim = N;
  static constexpr stochastic::NoiseClass noise_class = stochastic::NoiseClass::general;
  static constexpr stochastic::Calculus calculus = stochastic::Calculus::stratonovich;
  template <class S>
  using MatN = Eigen::Matrix<S, N, N>;
  template <class S>
  using VecN = Eigen::Matrix<S, N, 1>;

  ConstrainedBrownianModel<Sys, N, Mb> cbm;  // its horizontal lift
  Eigen::Matrix<double, N, N> R;
  const RotationField* rot = nullptr;
  bool constrained = false;

  template <class S>
  MatN<S> metric(const VecN<S>& q) const {
    const Mat<S> mu = cbm.sys.template metric<S>(Vec<S>(q));
    MatN<S> out;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) out(i, j) = mu(i, j);
    return out;
  }
  /// The frame field (columns u_i): plain or rotated by O(q).
  template <class S>
  MatN<S> frame(const VecN<S>& q, bool rotated) const {
    const MatN<S> mu = metric<S>(q);
    MatN<S> Rs;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) Rs(i, j) = S(R(i, j));
    const MatN<S> F = stochastic::lane::mul(
        Rs, stochastic::lane::gram_schmidt(
                MatN<S>(stochastic::lane::tmul(Rs, stochastic::lane::mul(mu, Rs)))));
    if (!rotated) return F;
    const Mat<S> O = (*rot)(Vec<S>(q));
    MatN<S> Os;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) Os(i, j) = O(i, j);
    return stochastic::lane::mul(F, Os);
  }
  /// H μ0⁻¹ Hᵀ v (v a column): Π μ⁻¹ applied to v.
  template <class S>
  VecN<S> lift_solve(const Eigen::Matrix<S, N, Mb>& H, const MatN<S>& mu, const VecN<S>& v) const {
    const Eigen::Matrix<S, Mb, Mb> mu0 = stochastic::lane::tmul(H, stochastic::lane::mul(mu, H));
    const Eigen::Matrix<S, Mb, 1> z =
        stochastic::lane::spd_solve(mu0, Eigen::Matrix<S, Mb, 1>(stochastic::lane::tmul(H, v)));
    return stochastic::lane::mul(H, z);
  }
  /// Π(q) F(q).
  template <class S>
  MatN<S> naive_noise(const VecN<S>& q, bool rotated) const {
    const Eigen::Matrix<S, N, Mb> H = cbm.template horizontal_lift<S>(Vec<S>(q));
    const MatN<S> mu = metric<S>(q), F = frame<S>(q, rotated);
    const MatN<S> muF = stochastic::lane::mul(mu, F);
    MatN<S> out;
    for (int c = 0; c < N; ++c) out.col(c) = lift_solve<S>(H, mu, VecN<S>(muF.col(c)));
    return out;
  }
  /// X_0^F(q).
  template <class S>
  VecN<S> cbm_drift(const VecN<S>& q, bool rotated) const {
    using D = ad::Dual<S>;
    const Eigen::Matrix<S, N, Mb> H = cbm.template horizontal_lift<S>(Vec<S>(q));
    const MatN<S> mu = metric<S>(q), F = frame<S>(q, rotated);
    MatN<S> X;  // X_i = Π u_i
    {
      const MatN<S> muF = stochastic::lane::mul(mu, F);
      for (int c = 0; c < N; ++c) X.col(c) = lift_solve<S>(H, mu, VecN<S>(muF.col(c)));
    }
    std::array<MatN<S>, N> dmu;  // ∂_l μ
    VecN<D> qd;
    for (int l = 0; l < N; ++l) {
      for (int i = 0; i < N; ++i) qd(i) = D(q(i), S(i == l ? 1.0 : 0.0));
      const MatN<D> md = metric<D>(qd);
      for (int r = 0; r < N; ++r)
        for (int c = 0; c < N; ++c) dmu[l](r, c) = md(r, c).d;
    }
    VecN<S> w;
    for (int i = 0; i < N; ++i) w(i) = S(0.0);
    for (int a = 0; a < N; ++a) {
      for (int i = 0; i < N; ++i) qd(i) = D(q(i), X(i, a));
      const MatN<D> Fd = frame<D>(qd, rotated);  // column a's dual part: (Du_a)[X_a]
      for (int l = 0; l < N; ++l) {
        S v = S(0.0);
        for (int j = 0; j < N; ++j) {
          S dX = S(0.0), du = S(0.0);  // (Dμ[X_a])_{lj}, (Dμ[u_a])_{lj}
          for (int r = 0; r < N; ++r) {
            dX += dmu[r](l, j) * X(r, a);
            du += dmu[r](l, j) * F(r, a);
          }
          v += mu(l, j) * Fd(j, a).d + 0.5 * (dX * F(j, a) + du * X(j, a));
        }
        S g = S(0.0);  // X_aᵀ (∂_l μ) u_a
        for (int r = 0; r < N; ++r)
          for (int c = 0; c < N; ++c) g += X(r, a) * dmu[l](r, c) * F(c, a);
        w(l) += v - 0.5 * g;
      }
    }
    const VecN<S> z = lift_solve<S>(H, mu, w);
    return VecN<S>(-0.5 * z);
  }
  template <class S, class T>
  Eigen::Matrix<S, 2 * N, 1> drift(const T&, const Eigen::Matrix<S, 2 * N, 1>& x) const {
    Eigen::Matrix<S, 2 * N, 1> out;
    for (int i = 0; i < 2 * N; ++i) out(i) = S(0.0);
    if (constrained) {
      const VecN<S> a = cbm_drift<S>(VecN<S>(x.template head<N>()), false);
      const VecN<S> b = cbm_drift<S>(VecN<S>(x.template tail<N>()), true);
      out.template head<N>() = a;
      out.template tail<N>() = b;
    }
    return out;
  }
  template <class S, class T>
  Eigen::Matrix<S, 2 * N, N> noise(const T&, const Eigen::Matrix<S, 2 * N, 1>& x) const {
    Eigen::Matrix<S, 2 * N, N> B;
    B.template topRows<N>() = naive_noise<S>(VecN<S>(x.template head<N>()), false);
    B.template bottomRows<N>() = naive_noise<S>(VecN<S>(x.template tail<N>()), true);
    return B;
  }
};

struct PairOut {
  double est[2], se[2], bias[2];  // observables: w·(q − q'), |q − q0|² − |q' − q0|²
  bool alive;
};

/// Fine (2·steps) and coarse (steps) members of a pair on the same Brownian
/// paths (run_batch_step_pair: a coarsen-2 member of run_batch_coupled, on
/// SIMD lanes); bias budget of the fine run |coarse − fine| + 2 se(coarse −
/// fine), the difference taken path by path (Euler–Heun is weak order 1, so
/// the fine bias ≈ coarse − fine).
template <class Model>
PairOut run_pair(const Model& model, const VecX& q0, const VecX& w, double T, int steps,
                 std::int64_t paths, std::uint64_t seed, FiniteCheck& fin) {
  // The observables are formed on the ensemble's worker threads; the sample
  // streams are per claim thread, so the resulting means, standard errors
  // and budgets go through `fin` below, on this thread (a path that turns
  // non-finite is stopped by the ensemble and caught by `alive`).
  const int n = static_cast<int>(q0.size());
  stochastic::StateOf<Model, double> x0;
  x0 << q0, q0;
  EnsembleOptions o;
  o.paths = paths;
  o.t_end = T;
  o.threads = 0;
  o.steps = 2 * steps;
  o.seed = seed;
  // y = (w·(q − q'), |q − q0|² − |q' − q0|²) of the fine member, then coarse − fine of both.
  auto obs2 = [&](const VecX& x, double& a, double& b) {
    a = w.dot(x.head(n) - x.tail(n));
    b = (x.head(n) - q0).squaredNorm() - (x.tail(n) - q0).squaredNorm();
  };
  const stochastic::CoupledObserve observe = [&](double, const std::vector<VecX>& x,
                                                 const std::vector<VecX>&, VecX& y) {
    double fa, fb, ca, cb;
    obs2(x[0], fa, fb);
    obs2(x[1], ca, cb);
    y.resize(4);
    y << fa, fb, ca - fa, cb - fb;
  };
  const EnsembleResult r = stochastic::run_batch_step_pair(
      model, x0, o, stochastic::BatchScheme::euler_heun, 2, observe, 4);
  PairOut out{};
  const int last = static_cast<int>(r.times.size()) - 1;
  for (int c = 0; c < 2; ++c) {
    out.est[c] = fin.pass(r.mean(last, c));
    out.se[c] = fin.pass(r.stderr_(last, c));
    out.bias[c] = fin.pass(std::abs(r.mean(last, 2 + c)) + 2.0 * r.stderr_(last, 2 + c));
  }
  out.alive = r.survivors[last] == paths;
  return out;
}

Result check_mot_pg(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  std::ostringstream os;
  os.precision(4);

  // (i) identities at random points of three systems.
  const int per_sys = ctx.quick ? 8 : 40;
  IdentityStats st;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int t = 0; t < per_sys; ++t) {
    NonholonomicParticleSystem part;
    part.a = 0.5 + U(rng);
    part.eps = 0.2 + 0.8 * U(rng);
    identities_at(part, rng, st);
    RobotSystem robot;  // default parameters (robot.hpp)
    identities_at(robot, rng, st);
    RandomChaplyginSystem rc = RandomChaplyginSystem::sample(rng());
    identities_at(rc, rng, st);
  }
  // Rounding: on Q every quantity is a handful of products, Gram–Schmidt and
  // the solves of Π (μ, then the Gram matrix of the forms: conditions
  // multiply), n ≤ 5; on TQ add the LU solve with Ω (2n ≤ 10) and P's SVD
  // and LU: n³κε with κ measured, worst over the points.
  Checks c;
  const tol::Tol tol_q = tol::algebraic(st.dim_max, st.kappa_q);
  const tol::Tol tol_tq = tol::algebraic(2 * st.dim_max, st.kappa_tq);
  c.evidence("Π by horizontal lift = general form", Method::other_formula, st.pi, tol_q,
             "orthogonal_projection_D (chaplygin.hpp) vs orthogonal_projection "
             "(constrained_diffusion.hpp)");
  c.evidence("Tτ X_{h^i} = u_i", Method::closed_form, st.lift, tol_tq,
             "X_h from i_X Ω = dh (LU with Ω); / |u|");
  c.evidence("Tτ P X_{h^i} = Π u_i (e:Pi)", Method::other_formula, st.epi, tol_tq,
             "P = nonholonomic_projection along C^Ω vs Π on Q; / |u|");
  // Issue 22 item 5: these two hold by construction — identity (2) for any
  // linear P (P is applied to both sides of a linear combination), and
  // a_F = a_F' for any orthogonal O (O Oᵀ = I) — so they catch broken code,
  // not a wrong formula, and are consistency, never evidence.
  c.consistency("Y'_i = Σ O_ji Y_j + Σ h^j P X_{O_ji} (identity (2))", st.mech, tol_tq,
                "holds for any linear P: both sides with P and Ω from the library, left at the "
                "rotated frame; / (1 + |Y|)");
  c.consistency("a_F = a_F' (diffusion on Q frame free)", st.diff_a, tol_q,
                "holds for any orthogonal O: Π F Fᵀ Πᵀ with F F ᵀ = μ^{-1}; / |a_F|");
  c.evidence("q-block of Σ Y_i Y_iᵀ = a_F", Method::other_formula, st.diff_qq, tol_tq, "/ |a_F|");
  c.evidence("b_F' − b_F = ½Σ dO_ji[Πu'_i] Πu_j (formula (1))", Method::other_formula, st.formula1,
             tol_q, "left: Itô corrections by the stochastic layer's AD; / (1 + |b_F| + |b_F'|)");
  c.evidence("constrained BM: Itô drift in F = in F'", Method::other_formula, st.cbm, tol_q,
             "b_F − ½ΣΠ∇_{Πu_i}u_i in both frames; / (1 + |b_F| + |b_F'|)");
  c.consistency("control: constant rotation leaves b unchanged", st.frozen, tol_q,
                "holds for any constant O (dO = 0 in formula (1)): O frozen at its value at q; / "
                "(1 + |b_F| + |b_F'|)");
  // "Well above rounding": a generic point gives O(0.1–1); the smallest
  // relative drift difference must clear three decades above the identity
  // tolerance of the Q-side quantities.
  c.power("naive generator frame independent: rejected at every point", st.rel_b_min,
          1e3 * tol_q.value,
          "min over points of |b_F − b_F'| / (|b_F| + |b_F'|) (largest " +
              std::to_string(st.rel_b_max.value()) +
              "); the velocity rows of the diffusion on D differ too, relative " +
              std::to_string(st.vv_min.value()) + " at least");
  os << "(i) " << st.points
     << " random (q, v in D_q, orthonormal frame F = GS(R), rotation field O(q)) on "
     << "nh_particle (random a, eps), robot (default parameters), random_chaplygin (random seed), "
     << ctx.seed_line() << "; F' = F O(q). ";

  if (!c.all_ok()) {  // no Monte Carlo on top of a failed (or non-finite) identity part
    c.info("Monte Carlo", "not run: part (i) failed");
    return c.result(os.str());
  }

  // (ii) Monte Carlo on the non-holonomic particle.  Among a few seeded
  // candidates (parameters, point, frame, rotation) take the one with the
  // largest naive drift difference at q0, for a sharp demonstration.
  NonholonomicParticleSystem part;
  VecX q0;
  MatX R;
  RotationField rot;
  double best = -1.0;
  for (int c = 0; c < 6; ++c) {
    NonholonomicParticleSystem p2;
    p2.a = 0.5 + U(rng);
    p2.eps = 0.2 + 0.8 * U(rng);
    VecX qc = sampling::normal_vector(rng, 3);
    MatX Rc = geometry::random_orthogonal(3, rng);
    RotationField rc = RotationField::sample(3, rng);
    FrameField<NonholonomicParticleSystem> Fc{&p2, Rc, nullptr, FrameMode::plain, qc};
    FrameField<NonholonomicParticleSystem> Fcr = Fc;
    Fcr.rot = &rc;
    Fcr.mode = FrameMode::rotated;
    const double d = (naive_ito_drift(p2, Fc, qc) - naive_ito_drift(p2, Fcr, qc)).norm();
    if (d > best) best = d, part = p2, q0 = qc, R = Rc, rot = rc;
  }
  FrameField<NonholonomicParticleSystem> F{&part, R, nullptr, FrameMode::plain, q0};
  FrameField<NonholonomicParticleSystem> Fr = F;
  Fr.rot = &rot;
  Fr.mode = FrameMode::rotated;
  const VecX db = naive_ito_drift(part, Fr, q0) - naive_ito_drift(part, F, q0);
  const VecX w = db / db.norm();  // f1 = w·q: the direction the drifts part in
  // The pair on SIMD lanes (PairLaneModel), checked first against the
  // scalar route pair_system (Christoffel symbols of the library, the
  // frames of part (i)) at random points: drift and noise to rounding.
  using Lanes = PairLaneModel<NonholonomicParticleSystem, 3, 2>;
  const Eigen::Matrix3d R3 = R;
  const Lanes naive{{part}, R3, &rot, false}, cbm{{part}, R3, &rot, true};
  {
    const stochastic::System naive_s = pair_system(part, F, Fr, false, "naive pair");
    const stochastic::System cbm_s = pair_system(part, F, Fr, true, "constrained BM pair");
    auto same = Extremum::max("|pair on lanes - pair_system| / (1 + |pair_system|)");
    for (int t = 0; t < 20; ++t) {
      VecX x(6);
      x << q0 + 0.5 * sampling::normal_vector(rng, 3), q0 + 0.5 * sampling::normal_vector(rng, 3);
      const Eigen::Matrix<double, 6, 1> xs = x;
      for (const auto* pr : {&naive, &cbm}) {
        const stochastic::System& ref = pr == &naive ? naive_s : cbm_s;
        VecX a;
        MatX B;
        ref.drift(0.0, x, a);
        ref.noise(0.0, x, B);
        const VecX al = pr->drift(0.0, xs);
        const MatX Bl = pr->noise(0.0, xs);
        same.add(max_of({max_abs(al - a) / (1 + max_abs(a)), max_abs(Bl - B) / (1 + max_abs(B))}));
      }
    }
    // Two orders of the same O(10³) operations (Christoffel symbols and a
    // pivoted solve vs the Koszul form and Cholesky) on O(1) data.
    const tol::Tol tl = tol::rounding(1000, 1.0);
    std::ostringstream g;
    g << "max over 20 random points of Q x Q near q0, drift and noise of both pairs: "
      << same.value() << " <= " << tl.text();
    // A guard, not evidence: it shows that the Monte Carlo below runs the
    // equation part (i) checked (NaN fails it).
    c.guard("the pair on lanes = pair_system (the scalar route)", same.value() <= tl.value,
            g.str());
  }
  // quick: 4000 paths × (32 + 16) steps × 2 pairs; full: 40000 paths ×
  // (96 + 48) steps (about 0.5 µs per path-step of the 6-dimensional pair on
  // lanes; formerly 20000 paths × (48 + 24) on the type-erased engine).
  const double T = 0.5;
  const int steps = ctx.quick ? 16 : 48;
  const std::int64_t paths = ctx.quick ? 4000 : 40000;
  FiniteCheck fin("Monte Carlo observables");
  const PairOut pn = run_pair(naive, q0, w, T, steps, paths, ctx.seed ^ 0x1111, fin);
  const PairOut pc = run_pair(cbm, q0, w, T, steps, paths, ctx.seed ^ 0x2222, fin);
  const double k = 5.0;  // two-sided 5σ: 5.7e-7 per comparison, 3 comparisons
  // Naive: the frames must differ in E f1 by more than the band.
  const double band_naive = k * pn.se[0] + pn.bias[0];
  std::ostringstream nv;
  nv << "naive pair: E[w.(q_T - q'_T)] = " << pn.est[0] << " +- " << pn.se[0] << " (bias budget "
     << pn.bias[0] << ", " << std::abs(pn.est[0]) / pn.se[0]
     << " se), E[|q_T-q0|^2 - |q'_T-q0|^2] = " << pn.est[1] << " +- " << pn.se[1]
     << "; required |E| > " << k << " se + bias";
  c.power("naive equation frame independent: rejected by the Monte Carlo", std::abs(pn.est[0]),
          band_naive, nv.str());
  // Constrained BM: both observables agree.
  const char* obs[2] = {"E[w.(q_T - q'_T)]", "E[|q_T-q0|^2 - |q'_T-q0|^2]"};
  for (int cc = 0; cc < 2; ++cc)
    c.evidence_stat(
        std::string("constrained BM (prop:Gamma-nh) in two frames: ") + obs[cc] + " = 0",
        Method::monte_carlo, pc.est[cc], 0.0, pc.se[cc], k, pc.bias[cc],
        "paired (same W); bias budget |coarse - fine| + 2 se(diff)");
  // Power: the naive pair's difference lies beyond 3 of the constrained
  // pair's acceptance bands for f1 (the rule by which a printed form is
  // rejected, checks.hpp).
  c.power("naive difference outside the constrained pair's band", std::abs(pn.est[0]),
          3 * (k * pc.se[0] + pc.bias[0]), "required > 3 x (k se + bias) of the constrained pair");
  c.guard("every path reached T", pn.alive && pc.alive, std::to_string(paths) + " paths per run");
  os << "(ii) Monte Carlo, nh_particle a = " << part.a << ", eps = " << part.eps << ", q0 = ("
     << q0.transpose() << "), |b_F - b_F'|(q0) = " << db.norm()
     << ": the two frames' equations as one "
     << "Stratonovich SDE on Q x Q driven by the same W (the closed q-part of e:mot-PG, by the "
        "e:Pi step of "
     << "(i)), on SIMD lanes (PairLaneModel, checked against pair_system), euler-heun, T = " << T
     << ", " << paths << " paths at " << 2 * steps << " steps (fine) and " << steps
     << " steps (a coarsen-2 member on the same Brownian paths, run_batch_coupled); rule " << k
     << " se + bias.";
  c.printed_as("b_F' − b_F = ½Σ dO_ji[Πu'_i] Πu_j (formula (1))");
  c.printed_as("constrained BM: Itô drift in F = in F'");
  return c.result(os.str());
}

}  // namespace

void register_mot_pg_claims(Registry& r) {
  r.add_check("e:mot-PG", Kind::statistical, check_mot_pg, __FILE__);
}

}  // namespace nhdiff::verify
