# mechanics layer unit tests
nhdiff_add_test(mechanics_tests
  SOURCES test_chaplygin.cpp test_nonholonomic.cpp test_ball.cpp test_structured_points.cpp
  LIBS nhdiff::mechanics)
nhdiff_add_test(wheels_tests
  SOURCES test_wheels.cpp
  LIBS nhdiff::mechanics)
