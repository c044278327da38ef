nhdiff_add_layer(verify
  SOURCES src/registry.cpp src/aggregate.cpp src/catalogue.cpp src/report.cpp src/figures.cpp src/figures_wheels_robot.cpp
          src/claims_geometry.cpp src/claims_geometry_sasaki.cpp src/claims_geometry_frame.cpp
          src/claims_mechanics.cpp src/claims_mechanics_nh.cpp src/claims_mechanics_examples.cpp
          src/claims_stochastic.cpp
          src/claims_stochastic_geometry.cpp src/claims_sg_frame.cpp src/claims_sg_group.cpp src/claims_sg_reduction.cpp src/claims_sg_reconstruction.cpp src/claims_kolmogorov.cpp src/claims_constrained.cpp src/claims_chaplygin_diffusion.cpp src/claims_robot_drift.cpp src/claims_wheels_mean.cpp src/claims_snakeboard.cpp src/report_snakeboard.cpp src/figures_snakeboard.cpp src/claims_mot_pg.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic nhdiff::mechanics nlohmann_json::nlohmann_json fmt::fmt)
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
