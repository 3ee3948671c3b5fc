# Code shared by the command-line tools, the tests, the benchmarks, the fuzzers and the examples
# (never by the library, whose header stays standard-library only). Every folder reaches it
# through these targets, by file name (#include "mesh_io.hpp"):
#   cli.hpp (arguments, worker threads), mesh_io.hpp (OFF/OBJ/PLY readers), shapes.hpp and
#   figure.hpp (procedural meshes), partial.hpp (cut and holed shapes), svg.hpp (pictures),
#   proxy.hpp (coarse proxies, meshoptimizer), collection.hpp and dataset.hpp (the shared
#   datasets), reference.hpp (an independent implementation of the maps), fuzz_pipeline.hpp and
#   fuzz_api.hpp (the fuzz targets' bodies, which the tests replay), sihks.hpp (the SI-HKS
#   baseline), instances.hpp (the library's templates compiled once).

# The headers alone: for builds that compile the instances themselves (the fuzzers, with
# their instrumentation) or need none (the benchmarks).
add_library(bilateral_map_support_headers INTERFACE)
target_include_directories(bilateral_map_support_headers INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bilateral_map_support_headers INTERFACE bilateral_map::bilateral_map Threads::Threads)

# The headers with the library's templates for double and float meshes with 32-bit indices,
# compiled once and linked by the tests, tools and examples instead of in every one of them
# (instances.hpp): a build-speed device of this repository only.
add_library(bilateral_map_support STATIC instances_double.cpp instances_float.cpp)
target_link_libraries(bilateral_map_support PUBLIC bilateral_map_support_headers)
if(TARGET bilateral_map_warnings)
  target_link_libraries(bilateral_map_support PRIVATE bilateral_map_warnings)
endif()
target_compile_definitions(bilateral_map_support PUBLIC BILATERAL_MAP_USE_INSTANCES)

# The SI-HKS baseline (sihks.hpp, compiled once in sihks.cpp) needs Eigen and Spectra; without
# them the tools build and say what they skip. Spectra throws, so a -fno-exceptions build goes
# without it.
option(BILATERAL_MAP_WITH_SPECTRA "Build the SI-HKS baseline when Eigen and Spectra are found" ON)
if(BILATERAL_MAP_WITH_SPECTRA AND NOT BILATERAL_MAP_NO_EXCEPTIONS)
  find_package(Eigen3 3.3 CONFIG QUIET)
  find_package(spectra CONFIG QUIET)
endif()
if(TARGET Eigen3::Eigen AND TARGET Spectra::Spectra)
  add_library(bilateral_map_sihks STATIC sihks.cpp)
  target_link_libraries(bilateral_map_sihks PUBLIC Eigen3::Eigen Spectra::Spectra bilateral_map_support)
  if(TARGET bilateral_map_warnings)
    target_link_libraries(bilateral_map_sihks PRIVATE bilateral_map_warnings)
  endif()
  target_compile_definitions(bilateral_map_sihks PUBLIC BILATERAL_MAP_HAVE_SPECTRA)
  set(BILATERAL_MAP_HAVE_SPECTRA ON PARENT_SCOPE)
else()
  add_library(bilateral_map_sihks INTERFACE)
  message(STATUS "Eigen3 or Spectra not found (Debian: libeigen3-dev libspectra-dev): no SI-HKS baseline")
endif()

# Coarse proxies for large meshes (proxy.hpp) need meshoptimizer; without it bilateral_match
# works on the full mesh and says so.
find_package(meshoptimizer CONFIG QUIET)
add_library(bilateral_map_proxy INTERFACE)
if(TARGET meshoptimizer::meshoptimizer)
  target_link_libraries(bilateral_map_proxy INTERFACE meshoptimizer::meshoptimizer)
  target_compile_definitions(bilateral_map_proxy INTERFACE BILATERAL_MAP_HAVE_MESHOPTIMIZER)
else()
  message(STATUS "meshoptimizer not found (Debian: libmeshoptimizer-dev): no coarse proxies")
endif()
