# nhdiff::testing — GoogleTest/GoogleMock matchers over the verification
# toolkit (tolerance policy, sub-checks, order estimation) for users' own
# tests.  Header-only; a separate target and export set, so that consumers
# of the other targets never need GoogleTest.
add_library(nhdiff_testing INTERFACE)
add_library(nhdiff::testing ALIAS nhdiff_testing)
set_target_properties(nhdiff_testing PROPERTIES EXPORT_NAME testing)
target_include_directories(nhdiff_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nhdiff_testing INTERFACE nhdiff::verify nhdiff::stochastic nhdiff::geometry GTest::gmock)
install(TARGETS nhdiff_testing EXPORT nhdiffTestingTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT nhdiffTestingTargets NAMESPACE nhdiff:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff)
if(NHDIFF_BUILD_TESTS)
  nhdiff_add_test(testing_tests SOURCES tests/test_matchers.cpp LIBS nhdiff::testing)
endif()
