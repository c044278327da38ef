#pragma once
// The preserved-measure verdict of prop:pm for a Chaplygin system whose base
// chart is a product of circles and lines, T^k × R^j: dβ = 0 by AD at
// sampled points, periods over the generating cycles of H₁ (one per periodic
// coordinate; the lines contribute none), the potential F by line
// integration from the base point x0 = 0, N = e^F and div_σ(N X) = 0 at
// sampled points of TM.  A coordinate declared periodic is checked: β must
// take the same value at x and x + period·e_i, otherwise the declaration is
// wrong and the verdict would rest on a cycle that does not exist.
#include <cmath>
#include <cstdint>
#include <vector>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

struct MeasureOptions {
  int closed_samples = 24;  // points of M where dβ is evaluated
  int div_samples = 8;      // points of TM where div(N X) is evaluated
  std::uint64_t seed = 12345;
};

/// Tolerances (relative to the scale of β and its derivatives): β and dβ
/// come from AD, exact up to rounding in O(10^2) flops, so 1e-9 relative
/// separates "zero" from a genuine value with a wide margin; the periods use
/// a 64-point trapezoidal rule, spectrally accurate for the analytic
/// periodic integrand.
MeasureResult measure_on_torus(const ChaplyginModel& model, const std::vector<VecX>& at,
                               const MeasureOptions& opt = {});

/// The verdict on a base T^k × R^j.  `periods` of the result lists ∮β over
/// the cycles of the periodic coordinates, in coordinate order.  Throws
/// InputError when a declared period is not one of β (naming the
/// coordinate), and DomainError when β, dβ or div(N X) is not finite at a
/// sampled point (naming it): no verdict is ever drawn from NaN.  Sampling:
/// periodic coordinates uniform over one period, the others uniform in
/// [−2, 2] (closedness and div(N X) = 0 are pointwise identities, so any
/// points serve; AD makes them exact up to rounding).
MeasureResult measure_verdict(const ChaplyginModel& model, const BaseTopology& base,
                              const std::vector<VecX>& at, const MeasureOptions& opt = {});

}  // namespace nhdiff::mechanics
