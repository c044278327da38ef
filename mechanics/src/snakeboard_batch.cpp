// The snakeboard on the batch engine (snakeboard_sde.hpp): Γ^u for simulate,
// the joint state for e:Z.
#include "nhdiff/mechanics/snakeboard_sde.hpp"
#include "nhdiff/stochastic/batch_coupled.hpp"

namespace nhdiff::mechanics {

stochastic::EnsembleResult snakeboard_joint_batch_run(const SnakeboardParams& p, const VecX& x0,
                                                      const stochastic::EnsembleOptions& o) {
  validate(p);
  if (x0.size() != kSnakeboardJointDim)
    throw InputError("snakeboard joint state: the start must have " +
                     std::to_string(kSnakeboardJointDim) + " coordinates (snakeboard_joint_start)");
  const stochastic::StateOf<SnakeboardJointSde, double> x = x0;
  return stochastic::run_batch_ensemble(SnakeboardJointSde{p}, x, o,
                                        stochastic::BatchScheme::euler_heun);
}

stochastic::EnsembleResult snakeboard_joint_batch_pair(const SnakeboardParams& p, const VecX& x0,
                                                       const stochastic::EnsembleOptions& o,
                                                       const stochastic::CoupledObserve& observe,
                                                       int observe_dim) {
  validate(p);
  if (x0.size() != kSnakeboardJointDim)
    throw InputError("snakeboard joint state: the start must have " +
                     std::to_string(kSnakeboardJointDim) + " coordinates (snakeboard_joint_start)");
  const SnakeboardJointSde m{p};
  const stochastic::StateOf<SnakeboardJointSde, double> x = x0;
  using stochastic::BatchScheme;
  return stochastic::run_batch_coupled(o, observe, observe_dim,
                                       stochastic::batch_member(m, BatchScheme::euler_heun, x),
                                       stochastic::batch_member(m, BatchScheme::euler_heun, x, 2));
}

stochastic::EnsembleResult snakeboard_gamma_batch_pair(const SnakeboardParams& p, const VecX& q0,
                                                       const stochastic::EnsembleOptions& o,
                                                       const std::string& scheme, int coarsen,
                                                       const stochastic::CoupledObserve& observe,
                                                       int observe_dim) {
  validate(p);
  if (q0.size() != 5)
    throw InputError("snakeboard: the start must have 5 coordinates (phi, psi, x, y, theta)");
  const stochastic::StateOf<SnakeboardGammaSde, double> x = q0;
  return stochastic::run_batch_step_pair(SnakeboardGammaSde{p}, x, o,
                                         stochastic::parse_batch_scheme(scheme), coarsen, observe,
                                         observe_dim);
}

stochastic::EnsembleResult snakeboard_gamma_batch_run(const SnakeboardParams& p, const VecX& q0,
                                                      const stochastic::EnsembleOptions& o,
                                                      const std::string& scheme) {
  validate(p);
  if (q0.size() != 5)
    throw InputError("snakeboard: the start must have 5 coordinates (phi, psi, x, y, theta)");
  const stochastic::StateOf<SnakeboardGammaSde, double> x = q0;
  return stochastic::run_batch_ensemble(SnakeboardGammaSde{p}, x, o,
                                        stochastic::parse_batch_scheme(scheme));
}

}  // namespace nhdiff::mechanics
