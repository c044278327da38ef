nhdiff_add_layer(stochastic
  SOURCES src/stochastic.cpp src/frame_bm.cpp
  DEPENDS nhdiff::geometry Threads::Threads)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
