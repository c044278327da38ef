# mechanics layer unit tests
# The symbolic anchors' committed results (verify/symbolic/out/*.json) are the
# expected values of the sign-sensitive tests.
set(NHDIFF_SYMBOLIC_OUT "${PROJECT_SOURCE_DIR}/verify/symbolic/out")
nhdiff_add_test(mechanics_tests
  SOURCES test_chaplygin.cpp test_nonholonomic.cpp test_ball.cpp test_structured_points.cpp test_measure.cpp test_concepts.cpp
  LIBS nhdiff::mechanics nlohmann_json::nlohmann_json)
target_compile_definitions(mechanics_tests PRIVATE NHDIFF_SYMBOLIC_DIR="${NHDIFF_SYMBOLIC_OUT}")
target_sources(mechanics_tests PRIVATE test_potential_quadrature.cpp)
nhdiff_add_test(wheels_tests
  SOURCES test_wheels.cpp test_wheels_plan.cpp test_wheels_batch.cpp
  LIBS nhdiff::mechanics nlohmann_json::nlohmann_json)
target_compile_definitions(wheels_tests PRIVATE NHDIFF_SYMBOLIC_DIR="${NHDIFF_SYMBOLIC_OUT}")
nhdiff_add_test(constrained_brownian_tests
  SOURCES test_constrained_brownian.cpp test_robot_simulation.cpp test_snakeboard.cpp test_ball_lie.cpp test_chaplygin_sde.cpp
          test_cbm_model.cpp test_erased_chaplygin.cpp
  LIBS nhdiff::mechanics)
target_include_directories(constrained_brownian_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
