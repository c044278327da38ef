nhdiff_add_test(cli_tests SOURCES test_cli.cpp test_cli_simulate.cpp test_cli_plan.cpp test_cli_run.cpp
                 LIBS nhdiff::cli nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE NHDIFF_BINARY="$<TARGET_FILE:nhdiff>")
add_dependencies(cli_tests nhdiff)

# The installed CMake package works for a downstream project.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/cmake/consumer -P ${PROJECT_SOURCE_DIR}/cmake/test_consumer.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600)
# Every third-party include of a public header is a declared dependency.
add_test(NAME package_public_dependencies
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/test_public_dependencies.cmake)
