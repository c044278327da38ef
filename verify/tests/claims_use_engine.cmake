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
include(${CMAKE_CURRENT_LIST_DIR}/lint_forbidden.cmake)
set(bad "")
lint_forbidden(bad FILES ${files} PATTERNS ${forbidden})
if(bad)
  message(FATAL_ERROR "claim files must run paths on the stochastic engine and draw random "
                      "test data through nhdiff/verify/sampling.hpp:${bad}")
endif()
list(LENGTH files nfiles)
message(STATUS "claims_use_engine: ${nfiles} files under verify/src step no paths themselves")
