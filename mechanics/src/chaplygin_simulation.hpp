#pragma once
// Private: the one template behind robot_simulation & co. (simulation.hpp);
// included by one .cpp per system so that the AD instantiations of erase()
// and of the batch engine compile in parallel and once.  The type-erased
// part is public (system_info.hpp: constrained_brownian_simulation); a
// system whose metric and connection take SIMD batches (it declares
// `static constexpr bool simd_lanes = true;`) also gets its batch kernels:
// the lane-safe model of constrained_brownian_model.hpp, which simulate
// prefers for the schemes listed.
#include <stdexcept>
#include <string>
#include <type_traits>

#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_brownian_model.hpp"
#include "nhdiff/stochastic/batch_coupled.hpp"

namespace nhdiff::mechanics::detail {

template <class Sys>
concept LaneSafeSystem = requires {
  Sys::simd_lanes;
}
&&Sys::simd_lanes;

/// N, Mb: the dimensions of Q and of the base, when the caller knows them
/// (the model's intermediates are then fixed-size: half the cost per
/// path-step of runtime dimensions on the robot).
template <int N = Eigen::Dynamic, int Mb = Eigen::Dynamic, class Sys>
SimulationSpec chaplygin_simulation(const Sys& sys, const std::string& name,
                                    const std::vector<std::string>& coords, const ParamMap& start) {
  if ((N != Eigen::Dynamic && sys.dim_q() != N) || (Mb != Eigen::Dynamic && sys.dim_base() != Mb))
    throw std::logic_error(
        "chaplygin_simulation: the declared dimensions differ from the system's");
  SimulationSpec s = constrained_brownian_simulation(sys, name, coords, start);
  if constexpr (LaneSafeSystem<Sys>) {
    // A type that decides at run time (ErasedChaplygin: whether the held
    // system declared lanes) says so through lanes().
    if constexpr (requires { sys.lanes(); })
      if (!sys.lanes()) return s;
    // General noise (the X_a do not commute where the curvature is non-zero):
    // the Euler schemes and Platen's derivative-free weak2.
    s.batch_schemes = {"euler-heun", "euler-maruyama", "weak2"};
    s.batch = [sys, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme) {
      const ConstrainedBrownianModel<Sys, N, Mb> m{sys};
      const stochastic::StateOf<ConstrainedBrownianModel<Sys, N, Mb>, double> q0 = x0;
      return stochastic::run_batch_ensemble(m, q0, o, stochastic::parse_batch_scheme(scheme));
    };
    s.batch_pair = [sys, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme,
                                    int coarsen, const stochastic::CoupledObserve& observe,
                                    int observe_dim) {
      const ConstrainedBrownianModel<Sys, N, Mb> m{sys};
      const stochastic::StateOf<ConstrainedBrownianModel<Sys, N, Mb>, double> q0 = x0;
      return stochastic::run_batch_step_pair(m, q0, o, stochastic::parse_batch_scheme(scheme),
                                             coarsen, observe, observe_dim);
    };
  }
  return s;
}

}  // namespace nhdiff::mechanics::detail
