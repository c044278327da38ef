# The Python extension module `nhdiff` (nhdiff_module.cpp): bindings over
# the static layers (built position-independent by nhdiff_add_layer), no
# second implementation.  From the build tree:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import nhdiff"
# `cmake --install` puts it in NHDIFF_PYTHON_INSTALL_DIR under the prefix.
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "NHDIFF_PYTHON=ON needs the Python 3 headers, NumPy and pybind11 "
                      "(Debian: python3-dev python3-numpy pybind11-dev); interpreter "
                      "Python3_EXECUTABLE=${Python3_EXECUTABLE}")
endif()
# NO_EXTRAS: no link-time optimisation of the whole module (it would
# re-optimise the static layers at every link, minutes on two cores).
pybind11_add_module(nhdiff_python MODULE NO_EXTRAS nhdiff_module.cpp)
target_link_libraries(nhdiff_python PRIVATE nhdiff::verify nhdiff::mechanics nhdiff::stochastic
                                            nhdiff::geometry nhdiff_dev)
target_compile_definitions(nhdiff_python PRIVATE
  NHDIFF_PY_VERSION="${PROJECT_VERSION}"
  NHDIFF_PY_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  NHDIFF_PY_BUILD_DIR="${CMAKE_BINARY_DIR}")
# nhdiff.chaplygin_system's generator (pure Python) sits next to the module,
# in the build tree and in site-packages.
configure_file(nhdiff_sympy.py ${CMAKE_BINARY_DIR}/python/nhdiff_sympy.py COPYONLY)
set_target_properties(nhdiff_python PROPERTIES
  OUTPUT_NAME nhdiff
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

set(NHDIFF_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the Python module (relative: under the prefix)")
install(TARGETS nhdiff_python LIBRARY DESTINATION ${NHDIFF_PYTHON_INSTALL_DIR})
install(FILES nhdiff_sympy.py DESTINATION ${NHDIFF_PYTHON_INSTALL_DIR})

if(NHDIFF_BUILD_TESTS)
  # pytest suite (python/tests) and the worked example, with the built
  # program and module; run_pytest.py exits 77 (skip) without pytest.
  set(_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "NHDIFF_BIN=$<TARGET_FILE:nhdiff>"
           "MPLBACKEND=Agg")
  add_test(NAME python:pytest
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_test(NAME python:walkthrough
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python_walkthrough.py
                   ${CMAKE_BINARY_DIR}/python_walkthrough.png)
  set_tests_properties(python:pytest python:walkthrough PROPERTIES
    ENVIRONMENT "${_env}" SKIP_RETURN_CODE 77 LABELS python TIMEOUT 120)
  # Systems from outside the library (python/tests/test_user_systems.py):
  # the module examples/ builds from user_system.cpp (with the program made
  # of the same object), a module with a wrong ABI tag, and
  # nhdiff.chaplygin_system against the package installed into the build
  # tree (_py_pkg, by the fixture python:package), its compiled systems
  # cached in the build directory (nhdiff-cache).
  if(TARGET sinh_particle)
    add_library(nhdiff_bad_abi_module MODULE tests/bad_abi_module.cpp)
    set_target_properties(nhdiff_bad_abi_module PROPERTIES PREFIX "" SUFFIX ".so")
    add_test(NAME python:package
             COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CMAKE_BINARY_DIR}/_py_pkg)
    set_tests_properties(python:package PROPERTIES FIXTURES_SETUP nhdiff_py_pkg LABELS python)
    add_test(NAME python:user-systems
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_user_systems.py)
    set_tests_properties(python:user-systems PROPERTIES
      ENVIRONMENT "${_env};NHDIFF_SINH_MODULE=$<TARGET_FILE:sinh_particle>;NHDIFF_SINH_PROGRAM=$<TARGET_FILE:user_system>;NHDIFF_BAD_ABI_MODULE=$<TARGET_FILE:nhdiff_bad_abi_module>;NHDIFF_CMAKE_DIR=${CMAKE_BINARY_DIR}/_py_pkg/${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff;NHDIFF_CACHE_DIR=${CMAKE_BINARY_DIR}/nhdiff-cache"
      FIXTURES_REQUIRED nhdiff_py_pkg SKIP_RETURN_CODE 77 LABELS python TIMEOUT 900)
    add_test(NAME python:sympy-walkthrough
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python_sympy_system.py
                     ${CMAKE_BINARY_DIR}/python_sympy_system.png)
    set_tests_properties(python:sympy-walkthrough PROPERTIES
      ENVIRONMENT "${_env};NHDIFF_CMAKE_DIR=${CMAKE_BINARY_DIR}/_py_pkg/${CMAKE_INSTALL_LIBDIR}/cmake/nhdiff;NHDIFF_CACHE_DIR=${CMAKE_BINARY_DIR}/nhdiff-cache"
      FIXTURES_REQUIRED nhdiff_py_pkg LABELS python TIMEOUT 900)
  endif()
endif()
