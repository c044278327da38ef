// The snakeboard's joint state (e:Z) on the batch engine (snakeboard_sde.hpp).
#include "nhdiff/mechanics/snakeboard_sde.hpp"
#include "nhdiff/stochastic/batch_engine.hpp"

namespace nhdiff::mechanics {

stochastic::EnsembleResult snakeboard_joint_batch_run(const SnakeboardParams& p, const VecX& x0,
                                                      const stochastic::EnsembleOptions& o) {
  validate(p);
  if (x0.size() != kSnakeboardJointDim)
    throw InputError("snakeboard joint state: the start must have " + std::to_string(kSnakeboardJointDim) +
                     " coordinates (snakeboard_joint_start)");
  const stochastic::StateOf<SnakeboardJointSde, double> x = x0;
  return stochastic::run_batch_ensemble(SnakeboardJointSde{p}, x, o, stochastic::BatchScheme::euler_heun);
}

}  // namespace nhdiff::mechanics
