# benchmarks (built when NHDIFF_BUILD_BENCH)
# Convergence-order study (no Google Benchmark needed): bench/orders.
add_executable(orders orders.cpp)
target_link_libraries(orders PRIVATE nhdiff::stochastic nhdiff_dev)
set_target_properties(orders PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
if(NHDIFF_BUILD_TESTS)
  add_test(NAME orders_quick COMMAND orders --quick)
  set_tests_properties(orders_quick PROPERTIES TIMEOUT 300)
endif()

# Work–precision table (make bench): every scheme on problems with known answers.
add_executable(work_precision work_precision.cpp)
target_link_libraries(work_precision PRIVATE nhdiff::mechanics nhdiff::stochastic nlohmann_json::nlohmann_json nhdiff_dev)
target_compile_definitions(work_precision PRIVATE
  NHDIFF_WHEELS_JSON="${PROJECT_SOURCE_DIR}/verify/symbolic/out/wheels_mean.json")
set_target_properties(work_precision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(nhdiff_bench bench_schemes.cpp)
  target_link_libraries(nhdiff_bench PRIVATE nhdiff::mechanics nhdiff::stochastic
                                             benchmark::benchmark nhdiff_dev)
  set_target_properties(nhdiff_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # Constrained Brownian motion on the batch engine vs the type-erased engine (issue #21).
  add_executable(bench_cbm bench_cbm.cpp)
  target_link_libraries(bench_cbm PRIVATE nhdiff::mechanics nhdiff::stochastic benchmark::benchmark nhdiff_dev)
  target_include_directories(bench_cbm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(bench_cbm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # Batch engine vs the type-erased engine, an Odeint-style loop and the
  # floor (issue #12); --performance-md=FILE writes papers/performance.md.
  add_executable(bench_engine bench_engine.cpp)
  target_link_libraries(bench_engine PRIVATE nhdiff::stochastic benchmark::benchmark nhdiff_dev)
  target_include_directories(bench_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
  set(_nhdiff_native_flag "")
  if(NHDIFF_NATIVE)
    set(_nhdiff_native_flag " -march=native")
  endif()
  target_compile_definitions(bench_engine PRIVATE
    NHDIFF_BENCH_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}${_nhdiff_native_flag}")
  set_target_properties(bench_engine PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
else()
  message(STATUS "Google Benchmark not found: nhdiff_bench not built")
endif()
