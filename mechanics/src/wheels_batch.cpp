// The noisy wheels on the batch engine (systems/wheels_sde.hpp).
#include "nhdiff/mechanics/systems/wheels_sde.hpp"

#include "nhdiff/stochastic/batch_coupled.hpp"

namespace nhdiff::mechanics {

stochastic::EnsembleResult wheels_batch_run(const WheelsParams& p, const VecX& x0,
                                            const stochastic::EnsembleOptions& o,
                                            const std::string& scheme) {
  if (x0.size() != WheelsSde::dim) throw InputError("wheels: the start must have 5 coordinates");
  const stochastic::StateOf<WheelsSde, double> x = x0;
  return stochastic::run_batch_ensemble(WheelsSde{p}, x, o, stochastic::parse_batch_scheme(scheme));
}

stochastic::EnsembleResult wheels_batch_pair(const WheelsParams& p, const VecX& x0,
                                             const stochastic::EnsembleOptions& o,
                                             const std::string& scheme, int coarsen,
                                             const stochastic::CoupledObserve& observe,
                                             int observe_dim) {
  if (x0.size() != WheelsSde::dim) throw InputError("wheels: the start must have 5 coordinates");
  const stochastic::StateOf<WheelsSde, double> x = x0;
  return stochastic::run_batch_step_pair(WheelsSde{p}, x, o, stochastic::parse_batch_scheme(scheme),
                                         coarsen, observe, observe_dim);
}

}  // namespace nhdiff::mechanics
