nhdiff_add_test(cli_tests SOURCES test_cli.cpp test_cli_simulate.cpp test_cli_plan.cpp test_cli_run.cpp test_cli_numbers.cpp
                 LIBS nhdiff::cli nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE NHDIFF_BINARY="$<TARGET_FILE:nhdiff>")
add_dependencies(cli_tests nhdiff)

# The installed CMake package works for a downstream project (not in a
# sanitizer build, whose flags the installed package does not carry).
if(NOT NHDIFF_SANITIZE)
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/cmake/consumer
          -DARCH_FLAGS=${NHDIFF_ARCH_FLAGS} -DCXX=${CMAKE_CXX_COMPILER} -DEIGEN_INC=${EIGEN3_INCLUDE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/test_consumer.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600)
endif()
# Every third-party include of a public header is a declared dependency.
add_test(NAME package_public_dependencies
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/test_public_dependencies.cmake)
# Checkpoint and resume: a run killed with SIGKILL and resumed ends with the
# numbers of an uninterrupted run; other arguments are refused.
add_test(NAME simulate_resume_after_kill
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:nhdiff>)
set_tests_properties(simulate_resume_after_kill PROPERTIES TIMEOUT 120)
# SIGINT / SIGTERM during verify keep the finished rows and the summary.
add_test(NAME verify_interrupt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verify_interrupt.sh $<TARGET_FILE:nhdiff>
                 ${NHDIFF_SYMPY_PYTHON})
set_tests_properties(verify_interrupt PROPERTIES TIMEOUT 900)
# Memory is O(batch × threads), independent of --paths.
add_test(NAME simulate_bounded_memory
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bounded_memory.sh $<TARGET_FILE:nhdiff>)
set_tests_properties(simulate_bounded_memory PROPERTIES TIMEOUT 120)
if(NHDIFF_SANITIZE)
  # AddressSanitizer's quarantine (256 MB by default) holds freed blocks
  # back, so the peak RSS would grow with the number of allocations, not
  # with what the program keeps; without it the bound is the program's own.
  set_tests_properties(simulate_bounded_memory PROPERTIES
    ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::quarantine_size_mb=0")
endif()
# MPI: K = 1, 2 ranks give the numbers of one process; without MPI, a run
# started by a launcher is refused.
if(NHDIFF_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME simulate_mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh $<TARGET_FILE:nhdiff> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(simulate_mpi PROPERTIES TIMEOUT 120)
  if(NHDIFF_SANITIZE)
    # Open MPI's components allocate for the process lifetime and are
    # unloaded (dlclose) at MPI_Finalize, so LeakSanitizer can neither
    # symbolise nor suppress their blocks (scripts/lsan.supp names the
    # libraries); leak checking is off for this test alone, memory errors
    # and undefined behaviour are still reported.
    set_tests_properties(simulate_mpi PROPERTIES
      ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
else()
  add_test(NAME simulate_mpi_refused
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_refused.sh $<TARGET_FILE:nhdiff>)
endif()
