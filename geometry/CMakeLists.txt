nhdiff_add_layer(geometry
  SOURCES src/format.cpp src/random_metric_instances.cpp
  DEPENDS Eigen3::Eigen Boost::boost)
foreach(dir ${NHDIFF_CERES_INCLUDE_DIR} ${NHDIFF_RANDOM123_INCLUDE_DIR})
  if(NOT dir STREQUAL "/usr/include")
    target_include_directories(nhdiff_geometry SYSTEM PUBLIC $<BUILD_INTERFACE:${dir}>)
  endif()
endforeach()
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
