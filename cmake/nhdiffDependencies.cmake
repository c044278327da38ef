# Third-party dependencies, all from Debian packages (scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # header-only: Odeint
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Public headers use Ceres only header-only, for ceres::Jet (no glog/gflags), and
# Random123 is header-only: the project's own find modules (cmake/) define
# the imported targets nhdiff::ceres_jet and nhdiff::random123.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_LIST_DIR})
find_package(nhdiffCeresJet REQUIRED)
find_package(nhdiffRandom123 REQUIRED)
# xsimd (header-only) gives the batch engine its SIMD batches and vectorised
# sin/cos (stochastic/include/nhdiff/stochastic/simd.hpp): nhdiff::xsimd.
find_package(nhdiffXsimd REQUIRED)
# The Ceres solver library itself (glog, gflags, SuiteSparse come with its
# package config) for `nhdiff plan` (mechanics/src/wheels_plan.cpp).
find_package(Ceres REQUIRED)
if(NHDIFF_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(NHDIFF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
# OpenMPI (Debian libopenmpi-dev) for `mpirun -np K nhdiff simulate`
# (cli/mpi.cpp); optional: without it nhdiff refuses to run under mpirun.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  set(NHDIFF_HAVE_MPI ON)
else()
  set(NHDIFF_HAVE_MPI OFF)
endif()
