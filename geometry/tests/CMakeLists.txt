# Geometry unit tests, split by concept so that each translation unit stays
# moderate and the two-core CI builds them in parallel.
nhdiff_add_test(geometry_tests
  SOURCES test_autodiff.cpp test_metric.cpp test_tangent_bundle.cpp test_frame_bundle.cpp
          test_lie_group.cpp test_lie_elements.cpp test_chart.cpp test_jet_instantiation.cpp test_linalg.cpp
  LIBS nhdiff::geometry)
