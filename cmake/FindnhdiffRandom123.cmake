# Find module for the header-only Random123 library (<Random123/philox.h>).
# Defines the INTERFACE IMPORTED target nhdiff::random123.  Only the layers'
# sources include it (never a public header; test_public_dependencies
# enforces that), so it is linked as a build-interface dependency and not
# part of the installed package's requirements.
include(FindPackageHandleStandardArgs)
find_path(nhdiffRandom123_INCLUDE_DIR Random123/philox.h)
find_package_handle_standard_args(nhdiffRandom123 REQUIRED_VARS nhdiffRandom123_INCLUDE_DIR)
if(nhdiffRandom123_FOUND AND NOT TARGET nhdiff::random123)
  add_library(nhdiff::random123 INTERFACE IMPORTED)
  set_target_properties(nhdiff::random123 PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${nhdiffRandom123_INCLUDE_DIR}")
endif()
