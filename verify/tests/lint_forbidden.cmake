# lint_forbidden(<out-var> FILES <f...> PATTERNS <regex...>): the lines of the
# files (comments after // ignored) that match a pattern, as
# "\n  <file>:<line>: '<pattern>' in: <line>" entries appended to <out-var>.
# Shared by the lints claims_use_engine.cmake and nan_reductions.cmake.
function(lint_forbidden out)
  cmake_parse_arguments(L "" "" "FILES;PATTERNS" ${ARGN})
  set(bad "")
  foreach(f IN LISTS L_FILES)
    # One list element per line, blank lines kept (file(STRINGS) would drop
    # them and shift the line numbers); ; [ ] are escaped for CMake's lists.
    file(READ "${f}" content)
    string(REPLACE ";" "<sc>" content "${content}")
    string(REPLACE "[" "<lb>" content "${content}")
    string(REPLACE "]" "<rb>" content "${content}")
    string(REPLACE "\n" ";" lines "${content}")
    get_filename_component(name "${f}" NAME)
    set(n 0)
    foreach(line IN LISTS lines)
      math(EXPR n "${n} + 1")
      string(REGEX REPLACE "//.*$" "" code "${line}")
      foreach(pat IN LISTS L_PATTERNS)
        if(code MATCHES "${pat}")
          string(APPEND bad "\n  ${name}:${n}: '${pat}' in: ${line}")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(${out} "${${out}}${bad}" PARENT_SCOPE)
endfunction()
