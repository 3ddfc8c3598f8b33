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

# drumix_test(NAME SOURCES ... DEPENDS ... [LABELS ...])
# One GoogleTest executable, its tests registered with CTest one by one.
function(drumix_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main GTest::gmock drumix_build_flags)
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
