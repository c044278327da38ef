# ctest: install the built project into a scratch prefix, then configure,
# build and run a tiny consumer with find_package(nhdiff).
set(prefix ${BUILD_DIR}/_pkg_test/prefix)
set(cbuild ${BUILD_DIR}/_pkg_test/consumer)
file(REMOVE_RECURSE ${BUILD_DIR}/_pkg_test)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${cbuild} -DCMAKE_PREFIX_PATH=${prefix}
                -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer configure failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${cbuild} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer build failed: ${rc}")
endif()
execute_process(COMMAND ${cbuild}/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer run failed: ${rc}")
endif()

# Power of the test above: the same consumer against a copy of the package
# whose config no longer calls find_dependency(PKG) must fail to configure,
# naming the missing target: nhdiffCeresJet (the public headers include
# <ceres/jet.h> through nhdiff::geometry's interface) and Ceres (the
# mechanics layer's planner links the Ceres solver; the consumer links it).
foreach(pair "nhdiffCeresJet;nhdiff::ceres_jet" "Ceres;Ceres::ceres")
  list(GET pair 0 pkg)
  list(GET pair 1 target)
  set(broken ${BUILD_DIR}/_pkg_test/broken_${pkg})
  file(COPY ${prefix}/ DESTINATION ${broken})
  file(GLOB_RECURSE cfgs ${broken}/*/nhdiffConfig.cmake)
  list(LENGTH cfgs ncfg)
  if(NOT ncfg EQUAL 1)
    message(FATAL_ERROR "expected one installed nhdiffConfig.cmake, found: ${cfgs}")
  endif()
  file(READ ${cfgs} cfg)
  string(REPLACE "find_dependency(${pkg})" "" cut "${cfg}")
  if(cut STREQUAL cfg)
    message(FATAL_ERROR "the installed config does not call find_dependency(${pkg})")
  endif()
  file(WRITE ${cfgs} "${cut}")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BUILD_DIR}/_pkg_test/consumer_broken_${pkg}
                  -DCMAKE_PREFIX_PATH=${broken} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "a consumer of a config without find_dependency(${pkg}) configured; "
                        "the package test cannot detect a missing dependency")
  endif()
  if(NOT "${out}${err}" MATCHES "${target}")
    message(FATAL_ERROR "the broken consumer failed, but not on the missing target ${target}:\n${err}")
  endif()
  message(STATUS "a config missing find_dependency(${pkg}) is rejected as expected")
endforeach()
