nhdiff_add_layer(geometry
  SOURCES src/format.cpp src/random_metric_instances.cpp
  DEPENDS Eigen3::Eigen Boost::boost nhdiff::ceres_jet $<BUILD_INTERFACE:nhdiff::random123>)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
