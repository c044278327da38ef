# stochastic layer unit tests are added here
nhdiff_add_test(stochastic_geometry_tests
  SOURCES test_frame_bm.cpp test_reduction.cpp test_reconstruction.cpp
  LIBS nhdiff::stochastic)
nhdiff_add_test(stochastic_core_tests
  SOURCES test_sde_core.cpp test_ensemble.cpp test_coupled.cpp test_checkpoint.cpp test_work_precision.cpp
  LIBS nhdiff::stochastic)
nhdiff_add_test(stochastic_engine_tests
  SOURCES test_batch_engine.cpp test_batch_coupled.cpp test_batch_schemes.cpp test_model.cpp test_group_model.cpp test_implicit.cpp
  LIBS nhdiff::stochastic)
target_include_directories(stochastic_engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
# Its own program: it interposes the C allocator (malloc and friends) to
# count allocations.  Not in a sanitizer build: AddressSanitizer owns the
# allocator there, and the interposed malloc crashes the program before its
# first test (the count is a property of the Release build anyway).
if(NOT NHDIFF_SANITIZE)
  nhdiff_add_test(stochastic_alloc_tests
    SOURCES test_no_allocation.cpp
    LIBS nhdiff::stochastic)
  target_include_directories(stochastic_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
endif()
