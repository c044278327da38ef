# Geometry unit tests, split by concept so that each translation unit stays
# moderate and the two-core CI builds them in parallel.
nhdiff_add_test(geometry_tests
  SOURCES test_autodiff.cpp test_metric.cpp test_tangent_bundle.cpp test_frame_bundle.cpp
          test_lie_group.cpp test_lie_elements.cpp test_chart.cpp test_jet_instantiation.cpp test_linalg.cpp test_numbers.cpp
  LIBS nhdiff::geometry)
# mutation.hpp in the normal build: the hook is the constant false and
# nhdiff::mutation is not even declared (compile-time checks, no GoogleTest,
# runs in no time; the environment names a mutant on purpose).
if(NOT NHDIFF_MUTANTS)
  add_executable(mutation_off_test test_mutation_off.cpp)
  target_link_libraries(mutation_off_test PRIVATE nhdiff::geometry nhdiff_dev)
  add_test(NAME mutation_off COMMAND mutation_off_test)
  set_tests_properties(mutation_off PROPERTIES ENVIRONMENT NHDIFF_MUTANT=pi_identity)
endif()
