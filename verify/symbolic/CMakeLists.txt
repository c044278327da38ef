# Symbolic anchors: SymPy scripts that derive closed forms from first
# principles and commit their results to out/*.json (which the C++ tests read
# through NHDIFF_SYMBOLIC_DIR).  Each script is a ctest `symbolic:<name>` that
# recomputes its results and compares them with the committed JSON; without
# SymPy the script exits 77 and ctest reports the test as skipped (failed
# with -DNHDIFF_REQUIRE_SYMPY=ON, which CI sets).
#
# Interpreter: Python3_EXECUTABLE if given, else the system python in /usr/bin
# (Debian's python3-sympy installs there; another python3 first on PATH need
# not have SymPy).
# NHDIFF_SYMPY_PYTHON is resolved in the top-level CMakeLists.txt (so that
# examples/ sees the same interpreter).
set(_anchors robot_chaplygin snakeboard_constraints wheels_mean user_system nh_particle_torus)
foreach(_a IN LISTS _anchors)
  if(NHDIFF_SYMPY_PYTHON)
    add_test(NAME symbolic:${_a}
             COMMAND ${NHDIFF_SYMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${_a}.py --check)
  else()
    add_test(NAME symbolic:${_a}
             COMMAND sh -c "echo 'SKIP: no python3 in /usr/bin (set Python3_EXECUTABLE)'; exit 77")
  endif()
  set_tests_properties(symbolic:${_a} PROPERTIES LABELS symbolic TIMEOUT 120)
  # Outside CI a missing SymPy skips the anchor; in CI (NHDIFF_REQUIRE_SYMPY,
  # set by `make` when CI=true) it fails it: the install script installs
  # python3-sympy, so a skip there would hide a broken set-up.
  if(NOT NHDIFF_REQUIRE_SYMPY)
    set_tests_properties(symbolic:${_a} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()
