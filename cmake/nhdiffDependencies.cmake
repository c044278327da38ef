# Third-party dependencies, all from Debian packages (scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # header-only: Odeint
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Ceres is used header-only for ceres::Jet (no glog/gflags needed), and
# Random123 is header-only: locate their headers.
find_path(NHDIFF_CERES_INCLUDE_DIR ceres/jet.h REQUIRED)
find_path(NHDIFF_RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
# xsimd (header-only) gives the batch engine its SIMD batches and vectorised
# sin/cos/log (stochastic/include/nhdiff/stochastic/simd.hpp).
find_path(NHDIFF_XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
if(NHDIFF_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(NHDIFF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
