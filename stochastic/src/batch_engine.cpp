// Compiled part of the batch engine (the rest is templates in the headers).
#include "nhdiff/stochastic/batch_engine.hpp"

namespace nhdiff::stochastic {

int library_simd_width() { return simd::kWidth; }

}  // namespace nhdiff::stochastic
