# Find module for the header-only xsimd library (<xsimd/xsimd.hpp>), the SIMD
# batches of the batch engine (stochastic/include/nhdiff/stochastic/simd.hpp).
# Defines the INTERFACE IMPORTED target nhdiff::xsimd.  Debian's own
# xsimdConfig.cmake is not used: its target asks to link a library named
# `xtl` whenever the optional xtl package is absent, which does not exist.
# Installed next to nhdiffConfig.cmake and found there by
# find_dependency(nhdiffXsimd).
include(FindPackageHandleStandardArgs)
find_path(nhdiffXsimd_INCLUDE_DIR xsimd/xsimd.hpp)
find_package_handle_standard_args(nhdiffXsimd REQUIRED_VARS nhdiffXsimd_INCLUDE_DIR)
if(nhdiffXsimd_FOUND AND NOT TARGET nhdiff::xsimd)
  add_library(nhdiff::xsimd INTERFACE IMPORTED)
  set_target_properties(nhdiff::xsimd PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${nhdiffXsimd_INCLUDE_DIR}")
endif()
