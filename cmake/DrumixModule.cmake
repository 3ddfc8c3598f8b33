# drumix_module(NAME SOURCES ... DEPENDS ... [PRIVATE_DEPENDS ...])
#
# Declares the static library drumix_<NAME> for the folder src/<NAME>. Its headers are reachable as
# "<NAME>/header.h" only by targets that link it: each module gets a private include root holding a
# single link to its own folder, so an #include of a module that docs/architecture.md does not
# allow fails to build instead of silently crossing a boundary. PRIVATE_DEPENDS are libraries the
# module's sources use and its headers do not show: they are linked, but their include folders and
# compile settings do not pass on to the module's users.
function(drumix_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/module-includes/${name})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${name})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  endif()
  add_library(drumix_${name} STATIC ${ARG_SOURCES})
  target_include_directories(drumix_${name} PUBLIC ${root})
  target_link_libraries(drumix_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS}
                                                                drumix_build_flags)
endfunction()

# The libraries `libraries` link, directly or through INTERFACE_LINK_LIBRARIES (not the
# $<LINK_ONLY:...> ones, which pass on no headers or compile settings), the targets among them.
function(drumix_link_closure out)
  set(seen "")
  set(queue ${ARGN})
  while(queue)
    list(POP_FRONT queue library)
    if(NOT TARGET ${library} OR library IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${library})
    get_target_property(next ${library} INTERFACE_LINK_LIBRARIES)
    if(next)
      list(APPEND queue ${next})
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# The tests' precompiled headers: GoogleTest and the standard and third-party headers that most
# test sources read, parsed once instead of once per source (1 to 3 s of a test source's 3 to 9 s
# in Release). None of drumix's own headers, so a PCH shows a test no module it does not link;
# Eigen and nlohmann/json only to the tests that link them. GCC takes a PCH only where it was
# built with the same macros (it refuses one without _OPENMP in a source built with -fopenmp, and
# -Werror=invalid-pch makes that an error), so each combination of OpenMP, Eigen and
# nlohmann_json among a test's libraries has its own PCH, built once by an object library and
# reused by every test of that combination (REUSE_FROM). GCC only (clang checks a PCH's macros
# more strictly); DRUMIX_PCH=OFF builds without, which shows a test source that uses a header it
# does not include. (The libraries' sources gain nothing from one: their compile is their own
# code's, and json_document.cpp took as long with nlohmann/json precompiled.)
set(DRUMIX_TEST_PCH_HEADERS
    <gmock/gmock.h> <gtest/gtest.h> <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio>
    <cstdlib> <cstring> <filesystem> <fstream> <functional> <limits> <map> <memory> <numbers>
    <optional> <random> <regex> <set> <sstream> <string> <string_view> <thread> <tuple> <utility>
    <variant> <vector>)

# drumix_test_pch(TARGET LIBRARIES...): gives the test TARGET the PCH for the LIBRARIES it links.
function(drumix_test_pch target)
  if(NOT DRUMIX_PCH OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    return()
  endif()
  drumix_link_closure(closure ${ARGN})
  set(key test_pch)
  set(libraries GTest::gtest GTest::gmock drumix_build_flags)
  set(headers ${DRUMIX_TEST_PCH_HEADERS})
  if(OpenMP::OpenMP_CXX IN_LIST closure)
    string(APPEND key _omp)
    list(APPEND libraries OpenMP::OpenMP_CXX)
  endif()
  foreach(option "Eigen3::Eigen;eigen;<Eigen/Core>"
                 "nlohmann_json::nlohmann_json;json;<nlohmann/json.hpp>")
    list(GET option 0 library)
    if(library IN_LIST closure)
      list(GET option 1 name)
      list(GET option 2 header)
      string(APPEND key _${name})
      list(APPEND libraries ${library})
      list(APPEND headers ${header})
    endif()
  endforeach()
  set(donor drumix_${key})
  if(NOT TARGET ${donor})
    set(source ${PROJECT_BINARY_DIR}/${donor}.cpp)
    if(NOT EXISTS ${source})
      file(WRITE ${source} "// The object library that builds a precompiled header of the tests.\n")
    endif()
    add_library(${donor} OBJECT ${source})
    target_link_libraries(${donor} PRIVATE ${libraries})
    target_precompile_headers(${donor} PRIVATE ${headers})
  endif()
  target_precompile_headers(${target} REUSE_FROM ${donor})
  # GCC 12 does not keep a header's #pragma GCC diagnostic in a PCH (GCC bug 64117, fixed in
  # 13): libstdc++'s char_traits.h turns these three off around its own code, and through a PCH
  # they report that code's known false positives (std::string's memcpy) in the tests.
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow
                                             -Wno-stringop-overread)
  endif()
endfunction()

# drumix_test(NAME SOURCES ... DEPENDS ... [LABELS ...])
# One GoogleTest executable, its tests registered with CTest one by one.
function(drumix_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main GTest::gmock drumix_build_flags)
  drumix_test_pch(${name} ${ARG_DEPENDS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE DRUMIX_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                             DRUMIX_BINARY="$<TARGET_FILE:drumix>"
                                             DRUMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # Job files the tests write outside jobs/ find the shipped drums and materials through the
  # library path, as a user's would (docs/formats.md).
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}"
                                          ENVIRONMENT "DRUMIX_LIBRARY_PATH=${PROJECT_SOURCE_DIR}/jobs"
                       DISCOVERY_TIMEOUT 60)
endfunction()
