nhdiff_add_test(geometry_tests
  SOURCES test_autodiff.cpp test_metric.cpp
  LIBS nhdiff::geometry)
