# Record the instruction-set macros that decide Eigen's alignment and
# xsimd's batch types, as the library's compiler sees them with
# NHDIFF_ARCH_FLAGS, into ${CMAKE_BINARY_DIR}/generated/nhdiff/abi_config.hpp
# (installed; checked by nhdiff/abi.hpp in every translation unit).
include(CheckCXXSourceCompiles)
set(_nhdiff_abi_saved_flags "${CMAKE_REQUIRED_FLAGS}")
string(REPLACE ";" " " _nhdiff_arch "${NHDIFF_ARCH_FLAGS}")
set(CMAKE_REQUIRED_FLAGS "${CMAKE_CXX_FLAGS} ${_nhdiff_arch}")
set(NHDIFF_ABI_DEFINES "")
# Re-run the probes only when the compiler or its flags change.
set(_nhdiff_abi_key "${CMAKE_CXX_COMPILER}|${CMAKE_REQUIRED_FLAGS}")
set(_nhdiff_abi_fresh FALSE)
if(NOT "${NHDIFF_ABI_PROBED_FOR}" STREQUAL "${_nhdiff_abi_key}")
  set(_nhdiff_abi_fresh TRUE)
endif()
foreach(_m SSE4_2 AVX AVX2 FMA AVX512F)
  if(_nhdiff_abi_fresh)
    unset(NHDIFF_ABI_HAS_${_m} CACHE)
  endif()
  check_cxx_source_compiles("
#ifndef __${_m}__
#error no
#endif
int main() { return 0; }" NHDIFF_ABI_HAS_${_m})
  if(NHDIFF_ABI_HAS_${_m})
    string(APPEND NHDIFF_ABI_DEFINES "#define NHDIFF_ABI_${_m} 1\n")
  else()
    string(APPEND NHDIFF_ABI_DEFINES "#define NHDIFF_ABI_${_m} 0\n")
  endif()
endforeach()
# Eigen's static alignment as it follows from those flags (and from any
# EIGEN_* macro in CMAKE_CXX_FLAGS).
get_target_property(_nhdiff_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_nhdiff_abi_saved_inc "${CMAKE_REQUIRED_INCLUDES}")
set(CMAKE_REQUIRED_INCLUDES ${_nhdiff_eigen_inc})
set(NHDIFF_ABI_EIGEN_ALIGN "")
foreach(_a 0 16 32 64 128)
  if(_nhdiff_abi_fresh)
    unset(NHDIFF_ABI_EIGEN_ALIGN_${_a} CACHE)
  endif()
  check_cxx_source_compiles("
#include <Eigen/Core>
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == ${_a}, \"\");
int main() { return 0; }" NHDIFF_ABI_EIGEN_ALIGN_${_a})
  if(NHDIFF_ABI_EIGEN_ALIGN_${_a})
    set(NHDIFF_ABI_EIGEN_ALIGN ${_a})
  endif()
endforeach()
if(NHDIFF_ABI_EIGEN_ALIGN STREQUAL "")
  message(FATAL_ERROR "nhdiff: could not determine Eigen's EIGEN_MAX_STATIC_ALIGN_BYTES for flags '${CMAKE_REQUIRED_FLAGS}'")
endif()
string(APPEND NHDIFF_ABI_DEFINES "#define NHDIFF_ABI_EIGEN_MAX_STATIC_ALIGN_BYTES ${NHDIFF_ABI_EIGEN_ALIGN}\n")
set(CMAKE_REQUIRED_INCLUDES "${_nhdiff_abi_saved_inc}")
set(NHDIFF_ABI_PROBED_FOR "${_nhdiff_abi_key}" CACHE INTERNAL "compiler and flags the ABI probes ran for")
set(CMAKE_REQUIRED_FLAGS "${_nhdiff_abi_saved_flags}")
message(STATUS "nhdiff ABI: flags '${_nhdiff_arch}', Eigen static alignment ${NHDIFF_ABI_EIGEN_ALIGN} bytes")
string(REPLACE ";" " " NHDIFF_ABI_FLAGS_TEXT "${NHDIFF_ARCH_FLAGS}")
if(NHDIFF_ABI_FLAGS_TEXT STREQUAL "")
  set(NHDIFF_ABI_FLAGS_TEXT "(compiler default)")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/abi_config.hpp.in
               ${CMAKE_BINARY_DIR}/generated/nhdiff/abi_config.hpp @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/generated/nhdiff/abi_config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nhdiff)
