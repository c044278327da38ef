nhdiff_add_layer(mechanics
  SOURCES src/mechanics.cpp src/wheels.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
