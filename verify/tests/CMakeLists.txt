nhdiff_add_test(verify_tests
  SOURCES test_registry.cpp test_aggregate.cpp test_figures.cpp test_budget.cpp
  LIBS nhdiff::verify)
target_compile_definitions(verify_tests PRIVATE
  NHDIFF_CLAIMS_MD="${PROJECT_SOURCE_DIR}/../shared/CLAIMS.md")
