#pragma once
// The preserved-measure verdict of prop:pm for a Chaplygin system whose base
// is a torus T^m with 2π-periodic coordinates: dβ = 0 by AD at sampled
// points, periods over the generating cycles, the potential F by line
// integration from the base point x0 = 0, N = e^F and div_σ(N X) = 0 at
// sampled points of TM.
#include <cstdint>
#include <vector>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

struct MeasureOptions {
  int closed_samples = 24;   // points of M where dβ is evaluated
  int div_samples = 8;       // points of TM where div(N X) is evaluated
  std::uint64_t seed = 12345;
};

/// Tolerances (relative to the scale of β and its derivatives): β and dβ
/// come from AD, exact up to rounding in O(10^2) flops, so 1e-9 relative
/// separates "zero" from a genuine value with a wide margin; the periods use
/// a 64-point trapezoidal rule, spectrally accurate for the analytic
/// periodic integrand.
MeasureResult measure_on_torus(const ChaplyginModel& model, const std::vector<VecX>& at,
                               const MeasureOptions& opt = {});

}  // namespace nhdiff::mechanics
