// Reconstruction of an equivariant diffusion on R² × SO(3) (e:re, prop:mean-re).
#include "nhdiff/stochastic/reconstruction.hpp"

#include <cmath>

#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/geometry/lie_group.hpp"

namespace nhdiff::stochastic {

Vec2 ReconstructionModel::Y(int a, const Vec2& x) const {
  switch (a) {
    case 0: return Vec2(-0.3 * x(0) + 0.1, 0.2 * std::sin(x(0)));
    case 1: return Vec2(1.0, 0.3 * std::sin(x(1)));
    default: return Vec2(0.2 * std::cos(x(0)), 0.9);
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
    case 0: return Vec3(0.1, -0.2 * std::cos(x(1)), 0.15);
    case 1: return Vec3(0.9 + 0.2 * std::sin(x(1)), 0.1, 0.0);
    default: return Vec3(0.0, 0.6, 0.4 * std::cos(x(0)));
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
  R = R * so3_exp(0.5 * (w0 + w1));
  x = xn;
}

void recon_horizontal_step(const ReconstructionModel& mod, Vec2& x, Mat3& K, const ReconIncrements& d) {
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
  for (int al = 0; al <= ReconstructionModel::k; ++al) c[al] = K * so3_hat(mod.xi(al, x)) * K.transpose();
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
                         const std::array<Mat3, ReconstructionModel::k + 1>& c1, double h, double s) {
  Mat3 X = 0.5 * (c0[0] + c1[0]);
  for (int al = 0; al < ReconstructionModel::k; ++al) {
    const Mat3 a = 0.5 * (c0[al + 1] + c1[al + 1]);
    X += s * 0.5 * a * a;
  }
  MatX Xh = X * h;
  MatX E = geometry::lie::matrix_exp<double>(Xh);
  c = c * Mat3(E);
}

}  // namespace nhdiff::stochastic
