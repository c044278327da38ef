cmake_minimum_required(VERSION 3.20)
project(nhdiff VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Geometry of non-holonomic diffusion, computable")

option(NHDIFF_BUILD_TESTS "Build the unit tests and register the claims with ctest" ${PROJECT_IS_TOP_LEVEL})
option(NHDIFF_BUILD_BENCH "Build the Google Benchmark suites" ${PROJECT_IS_TOP_LEVEL})
option(NHDIFF_WERROR "Treat warnings as errors" OFF)
# The Python module (python/): on by default where pybind11, the Python
# headers and NumPy are found for the interpreter Python3_EXECUTABLE.  That
# defaults to Debian's /usr/bin/python3, because a `python3` first on PATH
# may be another interpreter without NumPy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the nhdiff module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
# The interpreter of the SymPy anchors (verify/symbolic) and of the example
# checks (examples/): Python3_EXECUTABLE if given, else /usr/bin/python3.
# Resolved here, in the top-level scope, so that every directory sees it.
if(Python3_EXECUTABLE)
  set(NHDIFF_SYMPY_PYTHON ${Python3_EXECUTABLE})
else()
  find_program(NHDIFF_SYMPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
endif()
if(Python3_FOUND AND Python3_NumPy_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(_nhdiff_python_default ON)
else()
  set(_nhdiff_python_default OFF)
endif()
option(NHDIFF_PYTHON "Build the Python module nhdiff (needs pybind11, Python headers, NumPy)"
       ${_nhdiff_python_default})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
include(cmake/nhdiffDependencies.cmake)

# Warnings live on an INTERFACE target linked privately by our own targets,
# never in global flags.
add_library(nhdiff_dev INTERFACE)
target_compile_options(nhdiff_dev INTERFACE -Wall -Wextra $<$<BOOL:${NHDIFF_WERROR}>:-Werror>)

if(NHDIFF_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

include(cmake/nhdiffHelpers.cmake)
add_subdirectory(geometry)
add_subdirectory(stochastic)
add_subdirectory(mechanics)
add_subdirectory(verify)
add_subdirectory(cli)
# nhdiff::testing (GoogleMock matchers) wherever GoogleTest is available.
if(NOT TARGET GTest::gmock)
  find_package(GTest QUIET)
endif()
if(TARGET GTest::gmock)
  add_subdirectory(testing)
endif()
if(NHDIFF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NHDIFF_PYTHON)
  add_subdirectory(python)
endif()
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(examples)
endif()

# ---- install and export the CMake package --------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT nhdiffTargets NAMESPACE nhdiff:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff)
configure_package_config_file(cmake/nhdiffConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nhdiffConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nhdiffConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nhdiffConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/nhdiffConfigVersion.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindnhdiffCeresJet.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindnhdiffXsimd.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff)
