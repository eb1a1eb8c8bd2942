# One test executable for unit and integration tests keeps link time down on 2 cores;
# CTest labels (below) tell them apart.
file(GLOB_RECURSE RAGMOP_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
add_executable(ragmop_tests ${RAGMOP_TEST_SOURCES})
target_link_libraries(ragmop_tests PRIVATE ragmop_core GTest::gtest GTest::gtest_main GTest::gmock)
target_compile_definitions(ragmop_tests PRIVATE
  RAGMOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RAGMOP_BINARY_DIR="${PROJECT_BINARY_DIR}")
include(GoogleTest)
# CTest labels (ctest -L unit / -L integration): the suites defined in integration/*.cpp
# are integration tests, every other suite of the binary a unit test. Read from the
# sources, so a new integration suite is labelled without editing this file.
set(RAGMOP_INTEGRATION_SUITES "")
file(GLOB RAGMOP_INTEGRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
foreach(source ${RAGMOP_INTEGRATION_TEST_SOURCES})
  file(STRINGS ${source} lines REGEX "^TEST(_F|_P)?\\([A-Za-z0-9_]+,")
  foreach(line ${lines})
    string(REGEX REPLACE "^TEST(_F|_P)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
    list(APPEND RAGMOP_INTEGRATION_SUITES "${suite}.*")
  endforeach()
endforeach()
list(REMOVE_DUPLICATES RAGMOP_INTEGRATION_SUITES)
list(JOIN RAGMOP_INTEGRATION_SUITES ":" RAGMOP_INTEGRATION_FILTER)
gtest_discover_tests(ragmop_tests TEST_FILTER "-${RAGMOP_INTEGRATION_FILTER}" DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS unit)
gtest_discover_tests(ragmop_tests TEST_FILTER "${RAGMOP_INTEGRATION_FILTER}" DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS integration)

# The include rule of common/'s layers (docs/architecture.md), also checked on every build.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/common
  -P ${PROJECT_SOURCE_DIR}/common/check_layers.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)

# CLI behaviour (exit codes, messages) through the real binary.
file(GLOB RAGMOP_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${RAGMOP_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:ragmop> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 300 LABELS cli)
endforeach()

# Browser tests: the HTML report rendered by headless Chromium; exit 77 = skipped
# (no /usr/bin/chromium).
file(GLOB RAGMOP_BROWSER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*.sh)
foreach(script ${RAGMOP_BROWSER_TESTS})
  get_filename_component(name ${script} NAME_WE)
  if(name STREQUAL "lib")  # sourced by the tests
    continue()
  endif()
  add_test(NAME browser.${name} COMMAND bash ${script} $<TARGET_FILE:ragmop> ${PROJECT_SOURCE_DIR})
  set_tests_properties(browser.${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS browser)
endforeach()

# Service tests (coordinator and worker processes over loopback DDS).
add_subdirectory(service)

# Container test (label container): the image and compose file run with podman.
add_subdirectory(container)

# The Python module and the example notebooks (label python).
if(RAGMOP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
