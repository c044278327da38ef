# Find module for the one part of Ceres that nhdiff's public headers use:
# the header-only forward-mode type ceres::Jet (<ceres/jet.h>).  It defines
# the INTERFACE IMPORTED target nhdiff::ceres_jet.  Ceres' own CMake package
# is deliberately not required: it would also demand glog and gflags, which
# jet.h does not need.  This file is installed next to nhdiffConfig.cmake and
# found there by find_dependency(nhdiffCeresJet), so a consumer of the
# package gets the same target (a missing call fails its configure step).
include(FindPackageHandleStandardArgs)
find_path(nhdiffCeresJet_INCLUDE_DIR ceres/jet.h)
find_package_handle_standard_args(nhdiffCeresJet REQUIRED_VARS nhdiffCeresJet_INCLUDE_DIR)
if(nhdiffCeresJet_FOUND AND NOT TARGET nhdiff::ceres_jet)
  add_library(nhdiff::ceres_jet INTERFACE IMPORTED)
  set_target_properties(nhdiff::ceres_jet PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${nhdiffCeresJet_INCLUDE_DIR}")
  if(TARGET Eigen3::Eigen)  # jet.h includes Eigen/Core
    set_property(TARGET nhdiff::ceres_jet APPEND PROPERTY INTERFACE_LINK_LIBRARIES Eigen3::Eigen)
  endif()
endif()
