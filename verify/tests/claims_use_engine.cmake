# Lint (ctest claims_use_engine): the claims verify the shipped code.  No
# claim, figure or report file under verify/src draws random variates for
# paths or steps a scheme itself; paths run on the stochastic engine
# (run_ensemble / run_coupled_ensemble, or solve_on_path on the engine's
# BrownianPath for pathwise studies) and random test
# points come from nhdiff/verify/sampling.hpp or geometry's samplers.
#   cmake -DSRC_DIR=<repo>/verify/src -P claims_use_engine.cmake
# Forbidden spellings (a mutant that reintroduces a private stepping loop or
# generator makes this test fail, naming file and line).
set(forbidden
  "normal_distribution"       # draw variates: sampling.hpp
  "r123::"                    # a private Random123 generator: use the engine's
  "Random123"                 #   streams (stochastic::Philox, BrownianPath)
  "PathNormals"
  "draw_increment"
  "brownian_increment"
  "\\.step\\("                # Scheme::step: the engine steps
  "->step\\("
  "frame_step"                # frame-bundle stepping: a System on the engine
  "group_bm_step")
file(GLOB files "${SRC_DIR}/*.cpp" "${SRC_DIR}/*.hpp")
set(bad "")
foreach(f IN LISTS files)
  # One list element per line, blank lines kept (file(STRINGS) would drop
  # them and shift the line numbers); ; [ ] are escaped for CMake's lists.
  file(READ "${f}" content)
  string(REPLACE ";" "<sc>" content "${content}")
  string(REPLACE "[" "<lb>" content "${content}")
  string(REPLACE "]" "<rb>" content "${content}")
  string(REPLACE "\n" ";" lines "${content}")
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    # comments do not count
    string(REGEX REPLACE "//.*$" "" code "${line}")
    foreach(pat IN LISTS forbidden)
      if(code MATCHES "${pat}")
        get_filename_component(name "${f}" NAME)
        string(APPEND bad "\n  ${name}:${n}: '${pat}' in: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "claim files must run paths on the stochastic engine and draw random "
                      "test data through nhdiff/verify/sampling.hpp:${bad}")
endif()
list(LENGTH files nfiles)
message(STATUS "claims_use_engine: ${nfiles} files under verify/src step no paths themselves")
