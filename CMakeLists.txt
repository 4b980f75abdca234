cmake_minimum_required(VERSION 3.22)
project(conetrace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONETRACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CONETRACE_TESTS "Build the test suite (GoogleTest, CLI tests, fuzz targets)" ON)
option(CONETRACE_BENCHMARKS "Build the Google Benchmark programs" ON)
# The libFuzzer targets need clang: tools/test builds them in build-fuzz/ beside the g++ build.
option(CONETRACE_FUZZ "Build the libFuzzer targets and their short runs (clang only: tests/fuzz)" OFF)
# The Python package's extension (tools/python): pyproject.toml turns it on, with position-
# independent code for every library, in its own build directory (build/python).
option(CONETRACE_PYTHON "Build the Python extension conetrace._conetrace (nanobind)" OFF)

# Kernels rely on IEEE semantics (no -ffast-math): the extremes tests would catch it.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# GCC 12 reports a false -Wrestrict inside std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(CONETRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CONETRACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CONETRACE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Every library gets libFuzzer's coverage instrumentation; only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(embree 3 REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config imports the command-line tools of
# openimageio-tools (iconvert, iv, ...) and refuses to load where that package, which pulls
# in Qt, is absent. We link only the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
find_package(OpenEXR REQUIRED)
# Debian installs its config at /usr/share/cmake directly, outside the default search.
find_package(OpenColorIO REQUIRED HINTS /usr/share/cmake)
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
if(CONETRACE_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CONETRACE_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

include(cmake/debian_target_fixes.cmake)


add_subdirectory(core)
add_subdirectory(accel)
add_subdirectory(shading)
add_subdirectory(tools)
if(CONETRACE_PYTHON)
  add_subdirectory(tools/python)
endif()
if(CONETRACE_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
elseif(CONETRACE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
