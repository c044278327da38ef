nhdiff_add_layer(mechanics
  SOURCES src/mechanics.cpp src/system_registry.cpp src/builtin_systems.cpp src/measure.cpp
          src/robot.cpp src/rolling_disk.cpp src/random_chaplygin.cpp src/nh_models.cpp src/chaplygin_ball.cpp src/wheels.cpp
          src/nh_particle.cpp src/sim_robot.cpp src/robot_mean.cpp src/sim_rolling_disk.cpp src/sim_random_chaplygin.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
