cmake_minimum_required(VERSION 3.25)
project(ragmop VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# Results must be bit-identical however they are computed: no fast-math, no FMA contraction
# differences between translation units.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(RAGMOP_BUILD_TESTS "Build the test suite" ON)
option(RAGMOP_BUILD_BENCH "Build the benchmarks" ON)
# -DRAGMOP_SANITIZE=address,undefined builds everything with those sanitizers (use a
# separate build folder); any report aborts the program, so a test cannot pass over one.
set(RAGMOP_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list, e.g. address,undefined")
if(RAGMOP_SANITIZE)
  add_compile_options(-fsanitize=${RAGMOP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${RAGMOP_SANITIZE})
endif()

# -DRAGMOP_FUZZ=ON (clang, a build folder of its own, with -DRAGMOP_BUILD_TESTS=OFF
# -DRAGMOP_BUILD_BENCH=OFF): the libFuzzer targets of tests/fuzz, with every library
# instrumented for coverage and built with ASan and UBSan (.ci/run, tests/fuzz/run.sh).
option(RAGMOP_FUZZ "libFuzzer targets in tests/fuzz (clang only)" OFF)
if(RAGMOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAGMOP_FUZZ needs clang (CC=clang CXX=clang++ in a separate build folder)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(valijson REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# Random123 (counter-based random numbers of the dispersion analysis) is header-only and
# ships no CMake package in Debian (librandom123-dev): find its headers.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
# cpp-httplib (the coordinator's live view, its service test) is a compiled library in
# Debian: pkg-config gives the CPPHTTPLIB_* defines it was built with, so the header and
# the library agree. GLOBAL: tests/service links it too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# The Python module `ragmop` (python/, pybind11): built into build/python when pybind11
# and the Python headers are installed (docker/install-deps.sh). A shared module can only
# link position-independent code, so with it every library is built with -fPIC (which
# changes no result: the same instructions, addressed through the GOT).
option(RAGMOP_BUILD_PYTHON "Build the Python module ragmop into build/python" ON)
if(RAGMOP_BUILD_PYTHON)
  # Debian's interpreter, the one install-deps.sh installs numpy, pandas, pytest and
  # nbclient for: an interpreter earlier on PATH (pyenv, a virtualenv) has none of them.
  # -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(pybind11_FOUND AND Python3_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(WARNING "pybind11 or the Python headers not found: the Python module is not built "
                    "(docker/install-deps.sh installs pybind11-dev and python3-dev)")
    set(RAGMOP_BUILD_PYTHON OFF)
  endif()
endif()

add_subdirectory(common)
add_subdirectory(services)
if(RAGMOP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RAGMOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RAGMOP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RAGMOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
