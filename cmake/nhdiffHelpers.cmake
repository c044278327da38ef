# nhdiff_add_layer(NAME SOURCES ... DEPENDS ...): a static library
# nhdiff_<NAME> with ALIAS nhdiff::<NAME>, public headers in
# <NAME>/include, linking only downward.
function(nhdiff_add_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(nhdiff_${name} STATIC ${L_SOURCES})
  add_library(nhdiff::${name} ALIAS nhdiff_${name})
  set_target_properties(nhdiff_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(nhdiff_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(nhdiff_${name} PUBLIC cxx_std_20)
  target_link_libraries(nhdiff_${name} PUBLIC ${L_DEPENDS} PRIVATE $<BUILD_INTERFACE:nhdiff_dev>)
  install(TARGETS nhdiff_${name} EXPORT nhdiffTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# nhdiff_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable,
# its tests discovered into ctest.
function(nhdiff_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main nhdiff_dev)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()
