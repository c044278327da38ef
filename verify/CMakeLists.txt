nhdiff_add_layer(verify
  SOURCES src/registry.cpp src/aggregate.cpp src/catalogue.cpp src/report.cpp
          src/claims_geometry.cpp src/claims_geometry_sasaki.cpp src/claims_geometry_frame.cpp
          src/claims_mechanics.cpp src/claims_mechanics_nh.cpp src/claims_mechanics_examples.cpp
          src/claims_stochastic.cpp
          src/claims_stochastic_geometry.cpp src/claims_sg_frame.cpp src/claims_sg_group.cpp src/claims_sg_reduction.cpp src/claims_sg_reconstruction.cpp src/claims_kolmogorov.cpp src/claims_constrained.cpp src/claims_chaplygin_diffusion.cpp src/claims_robot_drift.cpp src/claims_wheels_mean.cpp src/claims_snakeboard.cpp src/report_snakeboard.cpp src/claims_mot_pg.cpp
  DEPENDS nhdiff::geometry nhdiff::stochastic nhdiff::mechanics nlohmann_json::nlohmann_json fmt::fmt)
if(NHDIFF_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(symbolic)
endif()
