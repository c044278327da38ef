# The README example, compiled and run as the ctest test `readme_example`.
add_executable(readme_example README_example.cpp)
target_link_libraries(readme_example PRIVATE nhdiff::geometry nhdiff_dev)
add_test(NAME readme_example COMMAND readme_example)

# The README's "Your own system": a user-defined Chaplygin system through
# nhdiff::cli::run, compared by `user_system` with the SymPy derivation
# verify/symbolic/out/user_system.json (check_user_system.py).
# One compilation (the file is one heavy translation unit) for two
# products: the program and the module that Python loads
# (nhdiff.load_systems("<build>/examples/sinh_particle.so"); python/tests).
add_library(user_system_objects OBJECT user_system.cpp)
target_link_libraries(user_system_objects PRIVATE nhdiff::cli nhdiff::mechanics nhdiff_dev)
set_target_properties(user_system_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_executable(user_system $<TARGET_OBJECTS:user_system_objects>)
target_link_libraries(user_system PRIVATE nhdiff::cli nhdiff::mechanics nhdiff_dev)
nhdiff_add_system_module(sinh_particle $<TARGET_OBJECTS:user_system_objects>)
if(NHDIFF_SYMPY_PYTHON)
  add_test(NAME user_system
           COMMAND ${NHDIFF_SYMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_user_system.py
                   $<TARGET_FILE:user_system> ${PROJECT_SOURCE_DIR}/verify/symbolic/out/user_system.json
                   ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/user_system.cpp)
  set_tests_properties(user_system PROPERTIES TIMEOUT 120)
endif()

# The README's "Check your own code with nhdiff's tools" (nhdiff::testing).
if(TARGET nhdiff::testing)
  add_executable(check_my_system check_my_system.cpp)
  target_link_libraries(check_my_system PRIVATE nhdiff::testing GTest::gmock_main nhdiff_dev)
  add_test(NAME check_my_system COMMAND check_my_system)
endif()
