cmake_minimum_required(VERSION 3.20)
project(nhdiff_consumer LANGUAGES CXX)
find_package(nhdiff REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE nhdiff::geometry nhdiff::stochastic nhdiff::mechanics)
# The README's "Your own system" (examples/user_system.cpp) against the
# installed package: a user-defined Chaplygin system inside the whole
# command line, through nhdiff::cli::run (test_consumer.cmake runs it).
add_executable(consumer_cli ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/user_system.cpp)
target_link_libraries(consumer_cli PRIVATE nhdiff::cli nhdiff::mechanics)
# The README's "Check your own code with nhdiff's tools": the GoogleMock
# matchers of nhdiff::testing, present where GoogleTest is found.
if(TARGET nhdiff::testing)
  add_executable(consumer_testing ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/check_my_system.cpp)
  target_link_libraries(consumer_testing PRIVATE nhdiff::testing GTest::gmock_main)
endif()
