#pragma once
// Private: the one template behind robot_simulation & co. (simulation.hpp);
// included by one .cpp per system so that the AD instantiations of erase()
// compile in parallel and once.
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/simulation.hpp"

namespace nhdiff::mechanics::detail {

template <class Sys>
SimulationSpec chaplygin_simulation(const Sys& sys, const std::string& name,
                                    const std::vector<std::string>& coords, const ParamMap& start) {
  SimulationSpec s;
  // No weak2 terms (third-order nested duals through the horizontal lift
  // would triple the compile time); the weak2 scheme refuses these systems.
  s.system = stochastic::erase<false>(constrained_brownian_sde(sys), name);
  s.x0 = apply_start(name, coords, VecX::Zero(sys.dim_q()), start);
  s.t_end = 1.0;
  s.coords = coords;
  s.start_coords = coords;
  s.start = s.x0;
  return s;
}

}  // namespace nhdiff::mechanics::detail
