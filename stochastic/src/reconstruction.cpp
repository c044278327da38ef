// Reconstruction of an equivariant diffusion on R² × SO(3) (e:re, prop:mean-re).
#include "nhdiff/stochastic/reconstruction.hpp"

#include <algorithm>
#include <cmath>

#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::stochastic {

Vec2 ReconstructionModel::Y(int a, const Vec2& x) const {
  switch (a) {
    case 0:
      return Vec2(-0.3 * x(0) + 0.1, 0.2 * std::sin(x(0)));
    case 1:
      return Vec2(1.0, 0.3 * std::sin(x(1)));
    default:
      return Vec2(0.2 * std::cos(x(0)), 0.9);
  }
}

Vec3 ReconstructionModel::alpha(const Vec2& x, const Vec2& v) const {
  // α(x) = α₀ + α₁ sin(x₁) + α₂ cos(x₂): a non-flat connection (curvature ≠ 0).
  Eigen::Matrix<double, 3, 2> A;
  A << 0.8, -0.2, 0.1 + 0.4 * std::sin(x(0)), 0.7, -0.3, 0.5 * std::cos(x(1));
  return A * v;
}

Vec3 ReconstructionModel::xi(int al, const Vec2& x) const {
  switch (al) {
    case 0:
      return Vec3(0.1, -0.2 * std::cos(x(1)), 0.15);
    case 1:
      return Vec3(0.9 + 0.2 * std::sin(x(1)), 0.1, 0.0);
    default:
      return Vec3(0.0, 0.6, 0.4 * std::cos(x(0)));
  }
}

// Thin wrappers of the one SO(3) implementation (geometry/lie/so3.hpp).
Mat3 so3_hat(const Vec3& w) { return geometry::lie::SO3d::hat(w); }

Mat3 so3_exp(const Vec3& w) { return geometry::lie::SO3d::exp(w).matrix(); }

namespace {
/// Heun predictor for x and the so(3) increments at a base point.
Vec2 x_increment(const ReconstructionModel& mod, const Vec2& x, const ReconIncrements& d) {
  Vec2 dx = mod.Y(0, x) * d.h;
  for (int a = 0; a < ReconstructionModel::m; ++a) dx += mod.Y(a + 1, x) * d.dW[a];
  return dx;
}
Vec3 horizontal_omega(const ReconstructionModel& mod, const Vec2& x, const ReconIncrements& d) {
  return -mod.alpha(x, x_increment(mod, x, d));
}
Vec3 vertical_omega(const ReconstructionModel& mod, const Vec2& x, const ReconIncrements& d) {
  Vec3 w = mod.xi(0, x) * d.h;
  for (int al = 0; al < ReconstructionModel::k; ++al) w += mod.xi(al + 1, x) * d.dB[al];
  return w;
}
}  // namespace

void recon_full_step(const ReconstructionModel& mod, Vec2& x, Mat3& R, const ReconIncrements& d) {
  const Vec2 xp = x + x_increment(mod, x, d);
  const Vec3 w0 = horizontal_omega(mod, x, d) + vertical_omega(mod, x, d);
  const Vec3 w1 = horizontal_omega(mod, xp, d) + vertical_omega(mod, xp, d);
  const Vec2 xn = x + 0.5 * (x_increment(mod, x, d) + x_increment(mod, xp, d));
  if (NHDIFF_MUTANT("reconstruction_side"))
    R = so3_exp(0.5 * (w0 + w1)) * R;  // the body increment applied on the left
  else
    R = R * so3_exp(0.5 * (w0 + w1));
  x = xn;
}

void recon_horizontal_step(const ReconstructionModel& mod, Vec2& x, Mat3& K,
                           const ReconIncrements& d) {
  const Vec2 xp = x + x_increment(mod, x, d);
  const Vec3 w0 = horizontal_omega(mod, x, d);
  const Vec3 w1 = horizontal_omega(mod, xp, d);
  const Vec2 xn = x + 0.5 * (x_increment(mod, x, d) + x_increment(mod, xp, d));
  K = K * so3_exp(0.5 * (w0 + w1));
  x = xn;
}

std::array<Mat3, ReconstructionModel::k + 1> recon_coefficients(const ReconstructionModel& mod,
                                                                const Vec2& x, const Mat3& K) {
  std::array<Mat3, ReconstructionModel::k + 1> c;
  for (int al = 0; al <= ReconstructionModel::k; ++al)
    c[al] = K * so3_hat(mod.xi(al, x)) * K.transpose();
  return c;
}

void recon_vertical_step(Mat3& g, const std::array<Mat3, ReconstructionModel::k + 1>& c0,
                         const std::array<Mat3, ReconstructionModel::k + 1>& c1, double h,
                         const std::array<double, ReconstructionModel::k>& dB) {
  Mat3 X = 0.5 * (c0[0] + c1[0]) * h;
  for (int al = 0; al < ReconstructionModel::k; ++al) X += 0.5 * (c0[al + 1] + c1[al + 1]) * dB[al];
  g = g * so3_exp(geometry::lie::SO3d::vee(X));
}

void recon_mean_ode_step(Eigen::Matrix3d& c, const std::array<Mat3, ReconstructionModel::k + 1>& c0,
                         const std::array<Mat3, ReconstructionModel::k + 1>& c1, double h,
                         double s) {
  Mat3 X = 0.5 * (c0[0] + c1[0]);
  for (int al = 0; al < ReconstructionModel::k; ++al) {
    const Mat3 a = 0.5 * (c0[al + 1] + c1[al + 1]);
    X += s * 0.5 * a * a;
  }
  MatX Xh = X * h;
  MatX E = geometry::lie::matrix_exp<double>(Xh);
  c = c * Mat3(E);
}

namespace {
MatX horizontal_algebra(const ReconstructionModel& mod, const Vec2& x, int a) {
  const Vec2 y = mod.Y(a, x);
  MatX A = MatX::Zero(6, 6);
  A.block(0, 2, 2, 1) = y;
  A.bottomRightCorner(3, 3) = so3_hat(Vec3(-mod.alpha(x, y)));
  return A;
}
}  // namespace

VecX recon_horizontal_state(const Vec2& x, const Mat3& K) {
  MatX G = MatX::Zero(6, 6);
  G.topLeftCorner(3, 3).setIdentity();
  G.block(0, 2, 2, 1) = x;
  G.bottomRightCorner(3, 3) = K;
  return Eigen::Map<const VecX>(G.data(), 36);
}

void recon_horizontal_point(const VecX& state, Vec2& x, Mat3& K) {
  const Eigen::Map<const MatX> G(state.data(), 6, 6);
  x = G.block(0, 2, 2, 1);
  K = G.bottomRightCorner(3, 3);
}

System recon_horizontal_system(const ReconstructionModel& mod) {
  constexpr int m = ReconstructionModel::m;
  auto xof = [](const MatX& G) { return Vec2(G(0, 2), G(1, 2)); };
  System sys;
  sys.name = "recon-horizontal";
  sys.dim = 36;
  sys.noise_dim = m;
  sys.noise_class = NoiseClass::general;
  sys.calculus = Calculus::stratonovich;
  sys.drift = [mod, xof](double, const VecX& s, VecX& out) {
    const Eigen::Map<const MatX> G(s.data(), 6, 6);
    const MatX v = G * horizontal_algebra(mod, xof(G), 0);
    out = Eigen::Map<const VecX>(v.data(), 36);
  };
  sys.noise = [mod, xof](double, const VecX& s, MatX& B) {
    const Eigen::Map<const MatX> G(s.data(), 6, 6);
    B.resize(36, m);
    for (int a = 0; a < m; ++a) {
      const MatX v = G * horizontal_algebra(mod, xof(G), a + 1);
      B.col(a) = Eigen::Map<const VecX>(v.data(), 36);
    }
  };
  LieStructure L;
  L.N = 6;
  L.drift = [mod, xof](double, const MatX& G, MatX& xi0) {
    xi0 = horizontal_algebra(mod, xof(G), 0);
  };
  L.noise = [mod, xof](double, const MatX& G, std::vector<MatX>& xi) {
    xi.resize(m);
    for (int a = 0; a < m; ++a)
      xi[static_cast<std::size_t>(a)] = horizontal_algebra(mod, xof(G), a + 1);
  };
  L.exp = [](const MatX& A) {
    MatX E = MatX::Zero(6, 6);
    E.topLeftCorner(3, 3) = MatX::Identity(3, 3) + A.topLeftCorner(3, 3);  // nilpotent: A² = 0
    E.bottomRightCorner(3, 3) = so3_exp(geometry::lie::SO3d::vee(Mat3(A.bottomRightCorner(3, 3))));
    return E;
  };
  sys.lie = std::move(L);
  return sys;
}

System recon_vertical_system(std::vector<std::array<Mat3, ReconstructionModel::k + 1>> coef,
                             double t0, double h) {
  if (coef.size() < 2 || !(h > 0))
    throw InputError("recon_vertical_system: need ≥ 2 grid points and h > 0");
  using Coef = std::array<Mat3, ReconstructionModel::k + 1>;
  auto at = [c = std::move(coef), t0, h](double t, int index) -> Mat3 {
    const double u = (t - t0) / h;
    const double last = static_cast<double>(c.size() - 1);
    if (!(u > 0)) return c.front()[index];
    if (u >= last) return c.back()[index];
    const auto s = static_cast<std::size_t>(std::floor(u));
    const double th = u - static_cast<double>(s);
    const Coef& a = c[s];
    const Coef& b = c[std::min(s + 1, c.size() - 1)];
    return (1 - th) * a[index] + th * b[index];
  };
  System sys;
  sys.name = "recon-vertical";
  sys.dim = 9;
  sys.noise_dim = ReconstructionModel::k;
  sys.noise_class = NoiseClass::general;
  sys.calculus = Calculus::stratonovich;
  sys.drift = [at](double t, const VecX& x, VecX& out) {
    const Eigen::Map<const Mat3> g(x.data());
    const Mat3 v = g * at(t, 0);
    out = Eigen::Map<const VecX>(v.data(), 9);
  };
  sys.noise = [at](double t, const VecX& x, MatX& B) {
    const Eigen::Map<const Mat3> g(x.data());
    B.resize(9, ReconstructionModel::k);
    for (int al = 0; al < ReconstructionModel::k; ++al) {
      const Mat3 v = g * at(t, al + 1);
      B.col(al) = Eigen::Map<const VecX>(v.data(), 9);
    }
  };
  LieStructure L;
  L.N = 3;
  L.drift = [at](double t, const MatX&, MatX& xi0) { xi0 = at(t, 0); };
  L.noise = [at](double t, const MatX&, std::vector<MatX>& xi) {
    xi.resize(ReconstructionModel::k);
    for (int al = 0; al < ReconstructionModel::k; ++al)
      xi[static_cast<std::size_t>(al)] = at(t, al + 1);
  };
  L.exp = [](const MatX& A) { return MatX(so3_exp(geometry::lie::SO3d::vee(Mat3(A)))); };
  L.defect = [](const MatX& g) { return orthogonality_defect(g); };
  sys.lie = std::move(L);
  return sys;
}

}  // namespace nhdiff::stochastic
