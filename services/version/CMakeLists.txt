# `--version` of every program: the CMake project version plus `git describe` of the
# source tree when git and a .git are there at configure time (a release tarball has
# neither: the project version alone).
set(RAGMOP_GIT_DESCRIBE "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE RAGMOP_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE git_rc)
  if(NOT git_rc EQUAL 0)
    set(RAGMOP_GIT_DESCRIBE "")
  endif()
endif()
if(RAGMOP_GIT_DESCRIBE)
  set(RAGMOP_VERSION_STRING "${PROJECT_VERSION} (git ${RAGMOP_GIT_DESCRIBE})")
else()
  set(RAGMOP_VERSION_STRING "${PROJECT_VERSION}")
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/ragmop/version.hpp @ONLY)
add_library(ragmop_version INTERFACE)
target_include_directories(ragmop_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
