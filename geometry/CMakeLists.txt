nhdiff_add_layer(geometry
  SOURCES src/files.cpp src/format.cpp src/numbers.cpp src/random_metric_instances.cpp
  DEPENDS Eigen3::Eigen Boost::boost nhdiff::ceres_jet $<BUILD_INTERFACE:nhdiff::random123>)
# nhdiff/mutation_config.hpp (top-level CMakeLists.txt): the same include
# directory in both builds; the installed copy is the normal build's.
target_include_directories(nhdiff_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
install(FILES ${CMAKE_BINARY_DIR}/generated/nhdiff/mutation_config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nhdiff)
if(NHDIFF_MUTANTS)
  target_sources(nhdiff_geometry PRIVATE src/mutation.cpp)
endif()
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The instruction-set flags (NHDIFF_NATIVE) travel with every nhdiff target,
# and the generated nhdiff/abi_config.hpp is found by the build tree.
target_compile_options(nhdiff_geometry PUBLIC ${NHDIFF_ARCH_FLAGS})
target_include_directories(nhdiff_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
