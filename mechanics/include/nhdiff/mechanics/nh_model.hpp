#pragma once
// Type-erased, double-precision view of a non-holonomic system (the
// templates of nonholonomic.hpp instantiated once per system in
// src/nh_models.cpp).  z = (q, v) ∈ TQ with v ∈ D_q.
#include <cstdint>
#include <memory>
#include <vector>

#include "nhdiff/geometry/tensor.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

struct RobotParams;
struct RollingDiskParams;
struct SnakeboardParams;

class NonholonomicModel {
 public:
  virtual ~NonholonomicModel() = default;
  virtual int dim_q() const = 0;
  virtual int rank() const = 0;
  virtual MatX metric(const VecX& q) const = 0;
  virtual Tensor3<double> christoffel(const VecX& q) const = 0;
  virtual MatX constraint_forms(const VecX& q) const = 0;
  virtual MatX projection(const VecX& q) const = 0;                          // Π
  virtual std::vector<MatX> projection_derivative(const VecX& q) const = 0;  // ∂_l Π, AD
  virtual void check_rank(const VecX& q) const = 0;                        // DomainError on a drop
  virtual MatX distribution_basis(const VecX& q) const = 0;                // n×r
  virtual MatX c_basis(const VecX& q, const VecX& v) const = 0;            // 2n×2r
  virtual MatX c_omega_basis(const VecX& q, const VecX& v) const = 0;      // 2n×(2n−2r)
  virtual MatX tangent_D_basis(const VecX& q, const VecX& v) const = 0;    // 2n×(n+r)
  virtual MatX omega(const VecX& q, const VecX& v) const = 0;              // Ω matrix
  virtual MatX projection_P(const VecX& q, const VecX& v) const = 0;       // P
  virtual VecX hamiltonian_field(const VecX& q, const VecX& v) const = 0;  // X_H
  virtual VecX constrained_field(const VecX& q, const VecX& v) const = 0;  // P X_H
  virtual VecX multiplier_acceleration(const VecX& q, const VecX& v) const = 0;
  virtual double frobenius_defect(const VecX& q) const = 0;
  /// (q, v) at `times` by Dormand–Prince with abs/rel tolerance tol, using
  /// the multiplier equations (or P X_H if use_P).
  virtual std::vector<VecX> integrate(const VecX& q0, const VecX& v0,
                                      const std::vector<double>& times, double tol,
                                      bool use_P) const = 0;
};

class ErasedChaplygin;  // erased_chaplygin.hpp
/// Any Chaplygin system (a user's, through erase_chaplygin) as a
/// non-holonomic system on Q with D = ker A (ChaplyginAsNH), compiled once in
/// the library.
std::unique_ptr<NonholonomicModel> make_chaplygin_nh_model(const ErasedChaplygin& sys);
std::unique_ptr<NonholonomicModel> make_robot_nh_model(const RobotParams& p);
std::unique_ptr<NonholonomicModel> make_rolling_disk_nh_model(const RollingDiskParams& p);
/// printed_sign: use the paper's printed ω2 (see systems/snakeboard.hpp).
std::unique_ptr<NonholonomicModel> make_snakeboard_nh_model(const SnakeboardParams& p,
                                                            bool printed_sign = false);
/// The random abelian Chaplygin system of random_chaplygin.hpp (same seed).
std::unique_ptr<NonholonomicModel> make_random_chaplygin_nh_model(std::uint64_t seed,
                                                                  double eps = 0.4);
/// A random non-Chaplygin system on R^4: geometry's RandomMetric and one
/// random trigonometric constraint form (rank D = 3, non-integrable).
std::unique_ptr<NonholonomicModel> make_random_nh_model(std::uint64_t seed);
/// A holonomic example: D = ker dF, F(q) = q0 + 0.3 sin(q1) + 0.2 q2 q3 on R^4
/// with a random metric (integrable: Frobenius defect 0).
std::unique_ptr<NonholonomicModel> make_holonomic_nh_model(std::uint64_t seed);

/// Snakeboard frame checks, all by the general machinery (e:sb_cbm):
/// ∇^μ_{u_a} u_a for the printed frame (columns), computed by AD.
MatX snakeboard_frame_covariant(const SnakeboardParams& p, const VecX& q);

}  // namespace nhdiff::mechanics
