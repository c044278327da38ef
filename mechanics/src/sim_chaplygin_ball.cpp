// Constrained Brownian motion of Chaplygin's ball on the group
// Q = SO(3) × R², run by the Lie-group schemes (no chart switching).
//
// The process is the one constrained_brownian_sde defines for a Chaplygin
// system (noise X_a = hl(u_a), (u_a) a μ0-orthonormal frame of the base,
// drift X_0 = −½ Σ Π∇_{X_a}X_a, Stratonovich).  Q is embedded as the block
// matrix group g = diag(R, [[1, 0, a], [0, 1, b], [0, 0, 1]]) ⊂ GL(6), and
// every field is written left-trivialised, X(g) = g ξ(g) with
// ξ = diag(Ω̂, [[0, 0, v1], [0, 0, v2], [0, 0, 0]]) — Ṙ = R Ω̂ (body angular
// velocity Ω) and (ȧ, ḃ) = v.  ξ(g) comes from the library's general
// machinery at the point: in the Gibbs chart centred at the current rotation
// (systems/chaplygin_ball.hpp), φ = 0 is the point itself and ∂φ_i = R ê_i
// there, so the chart components (φ̇, ȧ, ḃ) at φ = 0 of X_0 and X_a ARE
// (Ω, v).  The frame is μ0-Gram–Schmidt of the left-invariant basis at every
// point, and the drift is computed for that frame field (lie_frame below).  The ball's data do not
// depend on (a, b) (G = R² symmetry), so only R enters.
#include <array>
#include <cmath>
#include <string>

#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"

namespace nhdiff::mechanics {

using geometry::lie::SO3d;

namespace {

/// The noise frame of the Lie SDE in the chart of `sys` at q: X_a = hl(u_a)
/// with (u_a) the Gram–Schmidt μ0-orthonormalisation of the LEFT-INVARIANT
/// basis ê_1, ê_2, ê_3 of T SO(3) (chart components E(φ)⁻¹, Ω = E φ̇) — the
/// frame the group SDE actually uses at every point.  At φ = 0 it equals
/// constrained_brownian_noise (E(0) = I), but its derivative differs from
/// that of the chart's coordinate-basis Gram–Schmidt frame, and the drift
/// −½ Σ Π∇_{X_a}X_a depends on the frame field's derivative (only the Itô
/// drift is frame-free), so the drift must be taken with this frame.
template <class S>
Mat<S> lie_frame(const ChaplyginBallSystem& sys, const Vec<S>& q) {
  using std::sqrt;
  const Mat<S> H = horizontal_lift_matrix(sys, q);
  const Mat<S> mu0 = H.transpose() * sys.template metric<S>(q) * H;
  const Mat<S> Ei = linalg::inverse(ball_body_jacobian(sys.centre, Vec<S>(q.head(3))));
  const Mat<S> M = Ei.transpose() * mu0 * Ei;  // μ0 in the left-invariant basis
  Mat<S> U = Mat<S>::Identity(3, 3);
  for (int a = 0; a < 3; ++a) {
    Vec<S> v = U.col(a);
    for (int b = 0; b < a; ++b) {
      const Vec<S> ub = U.col(b);
      v -= (v.dot(M * ub)) * ub;
    }
    U.col(a) = v / sqrt(v.dot(M * v));
  }
  return Mat<S>(H * Ei * U);
}

/// X_0 = −½ Σ Π∇_{X_a}X_a for the frame lie_frame (as constrained_brownian_drift).
VecX lie_drift(const ChaplyginBallSystem& sys, const VecX& q) {
  const MatX X = lie_frame<double>(sys, q);
  const Tensor3<double> G = geometry::christoffel(SystemMetric<ChaplyginBallSystem>{sys}, q);
  VecX nab = VecX::Zero(5);
  for (int l = 0; l < 5; ++l) {
    const MatX dX = ad::partial_matrix([&](const auto& p) { return lie_frame(sys, p); }, q, l);
    for (int a = 0; a < 3; ++a) nab += dX.col(a) * X(l, a);
  }
  for (int a = 0; a < 3; ++a) {
    const VecX xa = X.col(a);
    nab += geometry::contract(G, xa, xa);
  }
  return VecX(-0.5 * (orthogonal_projection_D(sys, q) * nab));
}

}  // namespace

void ball_left_trivialised_fields(const ChaplyginBallParams& p, const Eigen::Matrix3d& R, VecX& x0,
                                  MatX& X) {
  const auto q = SO3d::from_matrix_unchecked(R).quaternion();
  const ChaplyginBallSystem sys{p, Eigen::Quaterniond(q[0], q[1], q[2], q[3])};
  const VecX z = VecX::Zero(5);
  X = lie_frame<double>(sys, z);
  x0 = lie_drift(sys, z);
}

namespace {

constexpr int kN = 6;  // matrix size of the embedding

MatX algebra_element(const VecX& c) {
  MatX xi = MatX::Zero(kN, kN);
  xi.topLeftCorner(3, 3) = SO3d::hat(Eigen::Vector3d(c(0), c(1), c(2)));
  xi(3, 5) = c(3);
  xi(4, 5) = c(4);
  return xi;
}

/// The fields at g, cached per thread for the last rotation (a scheme asks
/// for drift and noise at the same g one after the other).
struct FieldCache {
  Eigen::Matrix3d R = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  VecX x0;
  MatX X;
};

const FieldCache& fields_at(const ChaplyginBallParams& p, const MatX& g) {
  thread_local FieldCache c;
  thread_local ChaplyginBallParams cp;
  const Eigen::Matrix3d R = g.topLeftCorner(3, 3);
  if (!(R == c.R) || cp.m != p.m || cp.r != p.r || cp.I1 != p.I1 || cp.I2 != p.I2 ||
      cp.I3 != p.I3) {
    ball_left_trivialised_fields(p, R, c.x0, c.X);
    c.R = R;
    cp = p;
  }
  return c;
}

/// exp on the block algebra: diag(exp_SO(3)(Ω̂), [[I, v], [0, 1]]) (R² is
/// abelian, so its exponential is the translation itself).
MatX block_exp(const MatX& xi) {
  MatX g = MatX::Identity(kN, kN);
  g.topLeftCorner(3, 3) = SO3d::exp(SO3d::vee(Eigen::Matrix3d(xi.topLeftCorner(3, 3)))).matrix();
  g(3, 5) = xi(3, 5);
  g(4, 5) = xi(4, 5);
  return g;
}

}  // namespace

VecX ball_start_point(const ParamMap& start) {
  VecX s(6);
  s << 1, 0, 0, 0, 0, 0;
  s = apply_start("chaplygin_ball", {"w", "x", "y", "z", "a", "b"}, s, start);
  const double n = s.head(4).norm();
  if (!(n > 0) || std::abs(n - 1.0) > 1e-6)
    throw InputError("--start w x y z: the quaternion must be a unit quaternion (|q| = " +
                     std::to_string(n) + "; tolerance 1e-6, then normalised)");
  s.head(4) /= n;
  return s;
}

SimulationSpec chaplygin_ball_simulation(const ChaplyginBallParams& p, const ParamMap& start) {
  validate(p);
  SimulationSpec spec;
  const VecX s = ball_start_point(start);
  MatX g0 = MatX::Identity(kN, kN);
  g0.topLeftCorner(3, 3) = SO3d::from_quaternion(s(0), s(1), s(2), s(3)).matrix();
  g0(3, 5) = s(4);
  g0(4, 5) = s(5);

  stochastic::LieStructure L;
  L.N = kN;
  L.drift = [p](double, const MatX& g, MatX& xi0) { xi0 = algebra_element(fields_at(p, g).x0); };
  L.noise = [p](double, const MatX& g, std::vector<MatX>& xi) {
    const FieldCache& c = fields_at(p, g);
    xi.resize(3);
    for (int a = 0; a < 3; ++a) xi[a] = algebra_element(VecX(c.X.col(a)));
  };
  L.exp = block_exp;
  L.defect = [](const MatX& g) {
    return SO3d::from_matrix_unchecked(Eigen::Matrix3d(g.topLeftCorner(3, 3))).defect();
  };

  stochastic::System& sys = spec.system;
  sys.name = "chaplygin_ball";
  sys.dim = kN * kN;
  sys.noise_dim = 3;
  sys.noise_class = stochastic::NoiseClass::general;  // the X_a do not commute (curvature)
  sys.calculus = stochastic::Calculus::stratonovich;
  // The flattened fields vec(g ξ) (what an embedding scheme would need;
  // simulate refuses those schemes through lie_group_only).
  sys.drift = [p](double, const VecX& x, VecX& out) {
    const MatX g = Eigen::Map<const MatX>(x.data(), kN, kN);
    const MatX v = g * algebra_element(fields_at(p, g).x0);
    out = Eigen::Map<const VecX>(v.data(), kN * kN);
  };
  sys.noise = [p](double, const VecX& x, MatX& out) {
    const MatX g = Eigen::Map<const MatX>(x.data(), kN, kN);
    const FieldCache& c = fields_at(p, g);
    out.resize(kN * kN, 3);
    for (int a = 0; a < 3; ++a) {
      const MatX v = g * algebra_element(VecX(c.X.col(a)));
      out.col(a) = Eigen::Map<const VecX>(v.data(), kN * kN);
    }
  };
  sys.lie = std::move(L);

  spec.x0 = Eigen::Map<const VecX>(g0.data(), kN * kN);
  spec.t_end = 1.0;
  spec.coords = {"gamma1", "gamma2", "gamma3", "a", "b"};
  // γ = Rᵀ e3, the vertical seen from the body (as in ex:chaplygin-ball):
  // the third row of R.
  spec.observe = [](double, const VecX& x, VecX& y) {
    y.resize(5);
    y(0) = x(2 + 0 * kN);
    y(1) = x(2 + 1 * kN);
    y(2) = x(2 + 2 * kN);
    y(3) = x(3 + 5 * kN);
    y(4) = x(4 + 5 * kN);
  };
  spec.observe_dim = 5;
  spec.default_scheme = "rkmk";
  spec.lie_group_only = true;
  spec.start_coords = {"w", "x", "y", "z", "a", "b"};
  spec.start = s;
  return spec;
}

}  // namespace nhdiff::mechanics
