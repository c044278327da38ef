# Lint (ctest nan_reductions, issue 22 item 7): no reduction in verify/src
# may drop a NaN on the way to a verdict.  Eigen's lpNorm<Infinity>(),
# maxCoeff() and minCoeff(), and std::max / std::min (std::max(0.0, NaN) is
# 0.0), return a finite value when an argument or coefficient is NaN, so a
# NaN residual could pass as small.  The NaN-safe helpers are max_abs /
# max_coeff / min_coeff (verify/src/eigen_reduce.hpp), max_of and Extremum
# (nhdiff/verify/aggregate.hpp); only their own files may use the raw forms.
#   cmake -DSRC_DIR=<repo>/verify/src -P nan_reductions.cmake
cmake_policy(SET CMP0057 NEW)
set(forbidden
  "lpNorm<[ ]*Eigen::Infinity[ ]*>"
  "lpNorm<[ ]*Infinity[ ]*>"
  "maxCoeff[ ]*\\("
  "minCoeff[ ]*\\("
  "std::max[ ]*[<(]"
  "std::min[ ]*[<(]"
  "std::fmax"
  "std::fmin")
set(allowed eigen_reduce.hpp aggregate.cpp)
file(GLOB files "${SRC_DIR}/*.cpp" "${SRC_DIR}/*.hpp")
set(checked "")
foreach(f IN LISTS files)
  get_filename_component(name "${f}" NAME)
  if(NOT name IN_LIST allowed)
    list(APPEND checked "${f}")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/lint_forbidden.cmake)
set(bad "")
lint_forbidden(bad FILES ${checked} PATTERNS ${forbidden})
if(bad)
  message(FATAL_ERROR "NaN-dropping reductions in verify/src (use max_abs / max_coeff / "
                      "min_coeff of eigen_reduce.hpp, or max_of / Extremum of aggregate.hpp):${bad}")
endif()
list(LENGTH files nfiles)
message(STATUS "nan_reductions: ${nfiles} files under verify/src reduce NaN-safely")
