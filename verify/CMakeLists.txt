nhdiff_add_layer(verify
  SOURCES src/registry.cpp src/aggregate.cpp src/checks.cpp src/catalogue.cpp src/report.cpp src/figures.cpp src/figures_wheels_robot.cpp
          src/claims_geometry.cpp src/claims_geometry_sasaki.cpp src/claims_geometry_frame.cpp
          src/claims_mechanics.cpp src/claims_mechanics_nh.cpp src/claims_mechanics_examples.cpp
          src/claims_stochastic.cpp
          src/claims_stochastic_geometry.cpp src/claims_sg_frame.cpp src/claims_sg_group.cpp src/claims_sg_reduction.cpp src/claims_sg_reconstruction.cpp src/claims_kolmogorov.cpp src/claims_constrained.cpp src/claims_chaplygin_diffusion.cpp src/claims_robot_drift.cpp src/claims_wheels_mean.cpp src/claims_snakeboard.cpp src/report_snakeboard.cpp src/figures_snakeboard.cpp src/claims_mot_pg.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic nhdiff::mechanics nlohmann_json::nlohmann_json fmt::fmt)
# Committed SymPy results that claims read (verify/src/symbolic_anchors.hpp):
# embedded as string literals, the configure step re-runs when one changes.
set(NHDIFF_EMBEDDED_ANCHORS nh_particle_torus robot_chaplygin snakeboard_constraints wheels_mean)
set(NHDIFF_ANCHOR_ENTRIES "")
foreach(_a IN LISTS NHDIFF_EMBEDDED_ANCHORS)
  set(_f ${CMAKE_CURRENT_SOURCE_DIR}/symbolic/out/${_a}.json)
  file(READ ${_f} _json)
  string(APPEND NHDIFF_ANCHOR_ENTRIES "      {\"${_a}\", R\"nhdiffjson(${_json})nhdiffjson\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
endforeach()
configure_file(src/symbolic_anchors.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/symbolic_anchors.cpp @ONLY)
target_sources(nhdiff_verify PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/symbolic_anchors.cpp)
target_include_directories(nhdiff_verify PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# gnuplot renders the report's figures (figures.hpp); found here, or on PATH
# at run time, or named by $NHDIFF_GNUPLOT.  Without it the report still
# writes the figures' data and scripts and says that it could not render them.
find_program(NHDIFF_GNUPLOT_EXECUTABLE gnuplot)
if(NHDIFF_GNUPLOT_EXECUTABLE)
  set_property(SOURCE src/figures.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    NHDIFF_GNUPLOT_EXECUTABLE="${NHDIFF_GNUPLOT_EXECUTABLE}")
else()
  message(STATUS "gnuplot not found: `nhdiff report` will write figure data and scripts only")
endif()
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(symbolic)
endif()
