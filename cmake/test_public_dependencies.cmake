# ctest: every third-party header that a public header includes belongs to a
# package that the installed nhdiffConfig.cmake finds with find_dependency,
# so a consumer of the package never depends on a header it was not told
# about.  SOURCE_DIR = project root.
#
# Include roots → the package that provides them.  A root missing from this
# table fails the test: add the package to nhdiffConfig.cmake.in (and here).
set(pkg_Eigen Eigen3)
set(pkg_unsupported Eigen3)
set(pkg_boost Boost)
set(pkg_ceres nhdiffCeresJet)
set(pkg_fmt fmt)
set(pkg_nlohmann nlohmann_json)
set(pkg_xsimd nhdiffXsimd)
set(std_headers algorithm any array atomic barrier bit bitset cassert cctype cerrno cfloat
    charconv chrono cinttypes climits cmath compare complex concepts condition_variable
    csignal cstddef cstdint cstdio cstdlib cstring deque exception execution filesystem
    fstream functional future initializer_list iomanip ios iosfwd iostream istream iterator
    latch limits list map memory mutex new numbers numeric optional ostream queue random
    ranges ratio semaphore set shared_mutex source_location span sstream stack stdexcept
    stop_token string string_view thread tuple type_traits typeinfo unordered_map
    unordered_set utility valarray variant vector
    # intrinsics headers of the compiler itself
    immintrin.h emmintrin.h pmmintrin.h smmintrin.h tmmintrin.h xmmintrin.h x86intrin.h arm_neon.h)

file(READ ${SOURCE_DIR}/cmake/nhdiffConfig.cmake.in cfg)
string(REGEX MATCHALL "find_dependency\\([A-Za-z0-9_]+" calls "${cfg}")
set(declared "")
foreach(c ${calls})
  string(REPLACE "find_dependency(" "" name "${c}")
  list(APPEND declared ${name})
endforeach()
message(STATUS "declared dependencies: ${declared}")

set(errors "")
set(nheaders 0)
foreach(layer geometry stochastic mechanics verify cli)
  file(GLOB_RECURSE headers ${SOURCE_DIR}/${layer}/include/*.hpp ${SOURCE_DIR}/${layer}/include/*.h)
  foreach(h ${headers})
    math(EXPR nheaders "${nheaders} + 1")
    file(STRINGS ${h} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" inc "${line}")
      if(inc MATCHES "^nhdiff/")
        continue()
      endif()
      if(NOT inc MATCHES "/")
        list(FIND std_headers "${inc}" i)
        if(i LESS 0)
          list(APPEND errors "${h}: <${inc}> is neither a standard header nor in a known package")
        endif()
        continue()
      endif()
      string(REGEX REPLACE "/.*" "" root "${inc}")
      if(NOT DEFINED pkg_${root})
        list(APPEND errors "${h}: <${inc}> comes from no package in the table of ${CMAKE_CURRENT_LIST_FILE}")
        continue()
      endif()
      list(FIND declared "${pkg_${root}}" i)
      if(i LESS 0)
        list(APPEND errors "${h}: <${inc}> needs find_dependency(${pkg_${root}}) in nhdiffConfig.cmake.in")
      endif()
    endforeach()
  endforeach()
endforeach()
if(nheaders LESS 20)
  message(FATAL_ERROR "only ${nheaders} public headers found under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(errors)
  list(JOIN errors "\n  " text)
  message(FATAL_ERROR "public headers include undeclared dependencies:\n  ${text}")
endif()
message(STATUS "${nheaders} public headers: every third-party include is declared")
