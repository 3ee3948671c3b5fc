cmake_minimum_required(VERSION 3.14)

# The version lives in one place: the header.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/bilateral_map.hpp" _bm_version_lines
     REGEX "^#define BILATERAL_MAP_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _bm_version_lines)
  string(REGEX MATCH "(MAJOR|MINOR|PATCH) ([0-9]+)" _ "${_line}")
  set(_bm_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()

project(bilateral_map VERSION ${_bm_MAJOR}.${_bm_MINOR}.${_bm_PATCH} LANGUAGES CXX)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(_bm_top_level ON)
else()
  set(_bm_top_level OFF)
endif()

option(BILATERAL_MAP_BUILD_TESTS "Build the doctest suite" ${_bm_top_level})
option(BILATERAL_MAP_BUILD_TOOLS "Build the command-line tools (tools/)" ${_bm_top_level})
option(BILATERAL_MAP_BUILD_EVALUATION "Build the evaluation tools (with the tools)" ON)
option(BILATERAL_MAP_BUILD_EXAMPLES "Build the drop-in examples (examples/)" ${_bm_top_level})
option(BILATERAL_MAP_BUILD_BENCHMARKS "Build the benchmark suite (needs libbenchmark-dev)" OFF)
option(BILATERAL_MAP_INSTALL "Generate the install target" ${_bm_top_level})
option(BILATERAL_MAP_NO_EXCEPTIONS "Build tests, tools and examples with -fno-exceptions -fno-rtti" OFF)
option(BILATERAL_MAP_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(BILATERAL_MAP_NO_THREADS "Use no std::thread: the library target defines BILATERAL_MAP_NO_THREADS" OFF)
option(BILATERAL_MAP_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev)" OFF)

include(GNUInstallDirs)
find_package(Threads REQUIRED)

# The library: one header, included as <bilateral_map/bilateral_map.hpp>.
add_library(bilateral_map INTERFACE)
add_library(bilateral_map::bilateral_map ALIAS bilateral_map)
target_compile_features(bilateral_map INTERFACE cxx_std_17)
if(BILATERAL_MAP_NO_THREADS)
  target_compile_definitions(bilateral_map INTERFACE BILATERAL_MAP_NO_THREADS)
else()
  target_link_libraries(bilateral_map INTERFACE Threads::Threads)
endif()
target_include_directories(bilateral_map INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/single_include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")

# Strict warnings for the project's own tests, tools and examples only, never for consumers.
if(BILATERAL_MAP_BUILD_TESTS OR BILATERAL_MAP_BUILD_TOOLS OR BILATERAL_MAP_BUILD_EXAMPLES OR BILATERAL_MAP_BUILD_BENCHMARKS)
  add_library(bilateral_map_warnings INTERFACE)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bilateral_map_warnings INTERFACE
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
    if(BILATERAL_MAP_NO_EXCEPTIONS)
      target_compile_options(bilateral_map_warnings INTERFACE -fno-exceptions -fno-rtti)
      target_compile_definitions(bilateral_map_warnings INTERFACE DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
    endif()
  endif()
endif()

# Code shared by the tools, tests, benchmarks, fuzzers and examples (support/CMakeLists.txt).
if(BILATERAL_MAP_BUILD_TESTS OR BILATERAL_MAP_BUILD_TOOLS OR BILATERAL_MAP_BUILD_EXAMPLES OR
   BILATERAL_MAP_BUILD_BENCHMARKS OR BILATERAL_MAP_BUILD_FUZZERS)
  add_subdirectory(support)
endif()

if(BILATERAL_MAP_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(BILATERAL_MAP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(BILATERAL_MAP_BUILD_TESTS)
  find_package(doctest 2.4 CONFIG QUIET)
  if(doctest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(WARNING "doctest not found (Debian: doctest-dev): tests are not built")
  endif()
endif()

if(BILATERAL_MAP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(BILATERAL_MAP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(BILATERAL_MAP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BILATERAL_MAP_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS bilateral_map EXPORT bilateral_map_targets)
  install(FILES single_include/bilateral_map/bilateral_map.hpp
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/bilateral_map")
  set(_bm_cmake_dir "${CMAKE_INSTALL_DATADIR}/cmake/bilateral_map")
  install(EXPORT bilateral_map_targets NAMESPACE bilateral_map::
          FILE bilateral_mapTargets.cmake DESTINATION "${_bm_cmake_dir}")
  configure_package_config_file(cmake/bilateral_mapConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/bilateral_mapConfig.cmake" INSTALL_DESTINATION "${_bm_cmake_dir}")
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/bilateral_mapConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/bilateral_mapConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/bilateral_mapConfigVersion.cmake"
          DESTINATION "${_bm_cmake_dir}")
endif()
