nhdiff_add_layer(stochastic
  SOURCES src/stochastic.cpp src/frame_bm.cpp src/lie_group_bm.cpp src/reduction.cpp src/reconstruction.cpp
          src/kolmogorov.cpp src/noise_class.cpp src/brownian.cpp src/schemes.cpp src/ensemble.cpp src/batch_engine.cpp src/convergence.cpp src/work_precision.cpp
  DEPENDS nhdiff::geometry Threads::Threads nhdiff::xsimd)
# Checkpoint checksums (zlib's crc32), privately.
find_package(ZLIB REQUIRED)
target_link_libraries(nhdiff_stochastic PRIVATE ZLIB::ZLIB)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
