nhdiff_add_test(verify_tests
  SOURCES test_registry.cpp test_aggregate.cpp test_figures.cpp test_symbolic_anchors.cpp
  LIBS nhdiff::verify)
target_include_directories(verify_tests PRIVATE ${PROJECT_SOURCE_DIR}/verify/src)
target_compile_definitions(verify_tests PRIVATE
  NHDIFF_SYMBOLIC_DIR="${PROJECT_SOURCE_DIR}/verify/symbolic/out"
  NHDIFF_CLAIMS_MD="${PROJECT_SOURCE_DIR}/../shared/CLAIMS.md")
