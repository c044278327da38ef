#pragma once
// Compile-time ABI check (issue #12 item 7).  Eigen's alignment of
// fixed-size types and xsimd's batch type are decided by the instruction-set
// macros below; a translation unit compiled with other ones than the nhdiff
// libraries would exchange objects of different layout with them (the
// symptom was "double free or corruption" inside run_ensemble).  Every
// public header includes this one (through nhdiff/geometry/types.hpp), so
// the mismatch stops the compilation here, with the fix in the message.
// The libraries' values: nhdiff/abi_config.hpp (generated at configure
// time).  Link an nhdiff target in CMake and its exported flags
// (-march=native for a NHDIFF_NATIVE build) make them agree.
#include "nhdiff/abi_config.hpp"

#if (defined(__AVX512F__) ? 1 : 0) != NHDIFF_ABI_AVX512F
#error \
    "nhdiff ABI mismatch: AVX-512 (__AVX512F__) differs from the nhdiff build (see nhdiff/abi_config.hpp). Compile with the instruction-set flags nhdiff was built with (NHDIFF_ABI_ARCH_FLAGS; linking an nhdiff CMake target adds them)."
#endif
#if (defined(__AVX2__) ? 1 : 0) != NHDIFF_ABI_AVX2
#error \
    "nhdiff ABI mismatch: AVX2 (__AVX2__) differs from the nhdiff build (see nhdiff/abi_config.hpp). Compile with the instruction-set flags nhdiff was built with (NHDIFF_ABI_ARCH_FLAGS; linking an nhdiff CMake target adds them)."
#endif
#if (defined(__AVX__) ? 1 : 0) != NHDIFF_ABI_AVX
#error \
    "nhdiff ABI mismatch: AVX (__AVX__) differs from the nhdiff build (see nhdiff/abi_config.hpp). Compile with the instruction-set flags nhdiff was built with (NHDIFF_ABI_ARCH_FLAGS; linking an nhdiff CMake target adds them)."
#endif
#if (defined(__FMA__) ? 1 : 0) != NHDIFF_ABI_FMA
#error \
    "nhdiff ABI mismatch: FMA (__FMA__) differs from the nhdiff build (xsimd's batch type differs; see nhdiff/abi_config.hpp). Compile with the instruction-set flags nhdiff was built with (NHDIFF_ABI_ARCH_FLAGS; linking an nhdiff CMake target adds them)."
#endif
#if (defined(__SSE4_2__) ? 1 : 0) != NHDIFF_ABI_SSE4_2
#error \
    "nhdiff ABI mismatch: SSE4.2 (__SSE4_2__) differs from the nhdiff build (xsimd's batch type differs; see nhdiff/abi_config.hpp). Compile with the instruction-set flags nhdiff was built with (NHDIFF_ABI_ARCH_FLAGS; linking an nhdiff CMake target adds them)."
#endif
#if defined(EIGEN_MAX_STATIC_ALIGN_BYTES) && \
    EIGEN_MAX_STATIC_ALIGN_BYTES != NHDIFF_ABI_EIGEN_MAX_STATIC_ALIGN_BYTES
#error \
    "nhdiff ABI mismatch: Eigen's EIGEN_MAX_STATIC_ALIGN_BYTES differs from the nhdiff build (see nhdiff/abi_config.hpp): fixed-size Eigen objects would have another layout. Use the instruction-set flags nhdiff was built with and no EIGEN_MAX_*ALIGN*/EIGEN_DONT_VECTORIZE override."
#endif
