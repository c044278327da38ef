# The command line as a library (nhdiff::cli, installed with the package):
# nhdiff::cli::run(argc, argv, extra_systems) runs every subcommand, so a
# program with its own systems gets the whole command line (cli/run.hpp).
# CLI11 is header-only and used by the sources only: build interface.
nhdiff_add_layer(cli
  SOURCES run.cpp mpi.cpp cmd_verify.cpp cmd_report.cpp cmd_systems.cpp cmd_simulate.cpp cmd_plan.cpp
  DEPENDS nhdiff::verify nhdiff::mechanics nhdiff::stochastic nhdiff::geometry
          nlohmann_json::nlohmann_json fmt::fmt)
target_link_libraries(nhdiff_cli PRIVATE $<BUILD_INTERFACE:CLI11::CLI11>)
# The hash of the sources this program is built from (cmake/source_hash.cmake),
# for `report`'s "mutation table stale" line; rewritten only when it changes.
set(_source_hash ${CMAKE_BINARY_DIR}/generated/nhdiff/source_hash.hpp)
add_custom_target(nhdiff_source_hash
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${_source_hash}
          -P ${PROJECT_SOURCE_DIR}/cmake/source_hash.cmake
  BYPRODUCTS ${_source_hash}
  COMMENT "nhdiff source hash" VERBATIM)
add_dependencies(nhdiff_cli nhdiff_source_hash)
if(NHDIFF_HAVE_MPI)
  target_link_libraries(nhdiff_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(nhdiff_cli PRIVATE NHDIFF_HAVE_MPI)
endif()
add_executable(nhdiff main.cpp)
target_link_libraries(nhdiff PRIVATE nhdiff::cli nhdiff_dev)
# The program lands at build/nhdiff (README contract).
set_target_properties(nhdiff PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS nhdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(NHDIFF_BUILD_TESTS)
  # Every claim with a check becomes a ctest test `claim:<id>` (quick mode).
  # The list is read from the built program at ctest time, like
  # gtest_discover_tests, so a newly registered claim needs no CMake edit.
  set(_claims_file ${CMAKE_BINARY_DIR}/nhdiff_claims_tests.cmake)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/discover_claims.cmake.in
                 ${CMAKE_BINARY_DIR}/discover_claims.cmake @ONLY)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_BINARY_DIR}/discover_claims.cmake)
  add_subdirectory(tests)
endif()
