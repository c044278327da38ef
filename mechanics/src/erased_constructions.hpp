#pragma once
// Private: the constructions behind chaplygin_system_info, compiled once for
// ErasedChaplygin (system_info.hpp), one translation unit each so that they
// build in parallel.
#include <memory>
#include <string>
#include <vector>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/erased_chaplygin.hpp"
#include "nhdiff/mechanics/simulation.hpp"

namespace nhdiff::mechanics::detail {

/// make_chaplygin_model for the erased system (system_info_model.cpp).
std::unique_ptr<ChaplyginModel> erased_chaplygin_model(const ErasedChaplygin& sys);

/// Constrained Brownian motion of the erased system: the type-erased SDE and,
/// when the held system takes SIMD lanes, the batch hooks
/// (system_info_simulate.cpp).
SimulationSpec erased_chaplygin_simulation(const ErasedChaplygin& sys, const std::string& name,
                                           const std::vector<std::string>& coords,
                                           const ParamMap& start);

}  // namespace nhdiff::mechanics::detail
