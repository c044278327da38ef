nhdiff_add_layer(stochastic
  SOURCES src/stochastic.cpp src/frame_bm.cpp src/lie_group_bm.cpp src/reduction.cpp src/reconstruction.cpp
          src/kolmogorov.cpp src/noise_class.cpp src/brownian.cpp src/schemes.cpp src/ensemble.cpp src/batch_engine.cpp src/convergence.cpp
  DEPENDS nhdiff::geometry Threads::Threads nhdiff::xsimd)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
