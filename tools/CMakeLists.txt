# The command-line tools (README, Tools) and the evaluations (docs/evaluation.md), with their
# support headers: cli.hpp (arguments), mesh_io.hpp (OFF/OBJ/PLY readers), shapes.hpp and
# figure.hpp (procedural meshes), partial.hpp (cut shapes), svg.hpp (pictures),
# collection.hpp and dataset.hpp (the shared datasets), sihks.hpp (the SI-HKS baseline).
function(bilateral_map_tool name)
  add_executable(${name} ${ARGN})
  # The tools run their own worker threads (cli.hpp), also when the library has none.
  target_link_libraries(${name} PRIVATE bilateral_map::bilateral_map bilateral_map_warnings bilateral_map_instances
                        Threads::Threads)
endfunction()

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
  target_link_libraries(bilateral_map_sihks PUBLIC Eigen3::Eigen Spectra::Spectra bilateral_map::bilateral_map
                        bilateral_map_warnings bilateral_map_instances)
  target_compile_definitions(bilateral_map_sihks PUBLIC BILATERAL_MAP_HAVE_SPECTRA)
  set(BILATERAL_MAP_HAVE_SPECTRA ON PARENT_SCOPE)
  set(BILATERAL_MAP_HAVE_SPECTRA ON)
else()
  add_library(bilateral_map_sihks INTERFACE)
  message(STATUS "Eigen3 or Spectra not found (Debian: libeigen3-dev libspectra-dev): no SI-HKS baseline")
endif()

# Coarse proxies for large meshes (proxy.hpp) need meshoptimizer; without it bilateral_match
# works on the full mesh and says so.
find_package(meshoptimizer CONFIG QUIET)
if(TARGET meshoptimizer::meshoptimizer)
  add_library(bilateral_map_proxy INTERFACE)
  target_link_libraries(bilateral_map_proxy INTERFACE meshoptimizer::meshoptimizer)
  target_compile_definitions(bilateral_map_proxy INTERFACE BILATERAL_MAP_HAVE_MESHOPTIMIZER)
else()
  add_library(bilateral_map_proxy INTERFACE)
  message(STATUS "meshoptimizer not found (Debian: libmeshoptimizer-dev): no coarse proxies")
endif()

bilateral_map_tool(bilateral_descriptors bilateral_descriptors.cpp)
bilateral_map_tool(bilateral_distances bilateral_distances.cpp)
bilateral_map_tool(bilateral_match bilateral_match.cpp)
target_link_libraries(bilateral_match PRIVATE bilateral_map_sihks bilateral_map_proxy)
bilateral_map_tool(bilateral_retrieve bilateral_retrieve.cpp)
bilateral_map_tool(bilateral_demo bilateral_demo.cpp)
bilateral_map_tool(bilateral_plot bilateral_plot.cpp)

# The evaluations on the shared datasets (docs/evaluation.md); the test script builds them in
# one suite only, to keep its time down.
if(BILATERAL_MAP_BUILD_EVALUATION)
  bilateral_map_tool(bilateral_eval bilateral_eval.cpp)
  target_link_libraries(bilateral_eval PRIVATE bilateral_map_sihks)
  bilateral_map_tool(bilateral_retrieval_eval bilateral_retrieval_eval.cpp)
  bilateral_map_tool(bilateral_dense_eval bilateral_dense_eval.cpp)
endif()
