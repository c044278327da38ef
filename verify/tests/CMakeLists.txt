nhdiff_add_test(verify_tests
  SOURCES test_registry.cpp test_checks.cpp test_aggregate.cpp test_figures.cpp test_budget.cpp test_symbolic_anchors.cpp test_geometry_helpers.cpp test_verify_system.cpp
  LIBS nhdiff::verify)
target_include_directories(verify_tests PRIVATE ${PROJECT_SOURCE_DIR}/verify/src)
target_compile_definitions(verify_tests PRIVATE
  NHDIFF_SYMBOLIC_DIR="${PROJECT_SOURCE_DIR}/verify/symbolic/out"
  NHDIFF_CLAIMS_MD="${PROJECT_SOURCE_DIR}/../shared/CLAIMS.md")
# The anchors CMake embeds, as a list of string literals for the byte test.
list(TRANSFORM NHDIFF_EMBEDDED_ANCHORS PREPEND "\"" OUTPUT_VARIABLE _anchor_names)
list(TRANSFORM _anchor_names APPEND "\"")
string(REPLACE ";" "," _anchor_names "${_anchor_names}")
target_compile_definitions(verify_tests PRIVATE NHDIFF_EMBEDDED_ANCHOR_NAMES=${_anchor_names})

# The claims verify the shipped code: no claim file draws variates or steps
# a scheme itself (issue #10 §5).
add_test(NAME claims_use_engine
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PROJECT_SOURCE_DIR}/verify/src
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/claims_use_engine.cmake)
# No NaN-dropping reduction decides a verdict (issue 22 item 7).
add_test(NAME nan_reductions
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PROJECT_SOURCE_DIR}/verify/src
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/nan_reductions.cmake)
# mutants.tsv and the NHDIFF_MUTANT hooks agree (issue 22 item 2): every row
# has a hook in the library and every hook a row; `make mutants` stays outside CI.
if(NHDIFF_SYMPY_PYTHON)
  add_test(NAME mutants:list
           COMMAND ${NHDIFF_SYMPY_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/mutants.py --check-list)
endif()
