nhdiff_add_layer(mechanics
  SOURCES src/mechanics.cpp src/system_registry.cpp src/builtin_systems.cpp src/measure.cpp
          src/robot.cpp src/rolling_disk.cpp src/random_chaplygin.cpp src/nh_models.cpp src/chaplygin_ball.cpp src/wheels.cpp src/wheels_batch.cpp src/snakeboard_batch.cpp src/wheels_plan.cpp
          src/nh_particle.cpp src/sim_robot.cpp src/robot_mean.cpp src/sim_rolling_disk.cpp src/sim_random_chaplygin.cpp src/sim_particle.cpp src/sim_chaplygin_ball.cpp src/snakeboard_sde.cpp src/snakeboard_study.cpp src/simulate.cpp
          src/system_module.cpp src/system_info.cpp src/system_info_model.cpp src/system_info_simulate.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic)
# The planner (src/wheels_plan.cpp, the only user) links the Ceres solver
# privately; no public header includes <ceres/ceres.h>.  A static layer
# still passes it on to the link line, so nhdiffConfig.cmake finds Ceres.
target_link_libraries(nhdiff_mechanics PRIVATE Ceres::ceres)
# load_system_module (src/system_module.cpp) opens modules with dlopen.
target_link_libraries(nhdiff_mechanics PRIVATE ${CMAKE_DL_LIBS})
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
