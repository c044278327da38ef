# nhdiff_add_system_module(<target> <source or object>...): a module (a
# shared object opened at run time) from sources that define
# NHDIFF_SYSTEM_MODULE(...) of nhdiff/mechanics/system_module.hpp.  Python
# loads it with nhdiff.load_systems("<dir>/<target>.so").  Defined by the
# installed package (find_package(nhdiff)) and by nhdiff's own build.
#
# The module holds its own copy of what it uses of the static nhdiff
# libraries, compiled with the package's flags (the ABI the loader checks);
# their symbols stay local to it (--exclude-libs), and only libraries it
# really uses are recorded as needed (--as-needed: a module that never
# calls MPI does not load it).
function(nhdiff_add_system_module target)
  if(NOT ARGN)
    message(FATAL_ERROR "nhdiff_add_system_module(${target}): no source given")
  endif()
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE nhdiff::cli nhdiff::mechanics)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    SUFFIX ".so"
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--as-needed")
endfunction()
