# The README example, compiled and run as the ctest test `readme_example`.
add_executable(readme_example README_example.cpp)
target_link_libraries(readme_example PRIVATE nhdiff::geometry nhdiff_dev)
add_test(NAME readme_example COMMAND readme_example)
