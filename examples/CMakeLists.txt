# One executable per example: bilateral_map_example(name source).
function(bilateral_map_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bilateral_map::bilateral_map bilateral_map_warnings)
endfunction()

# The SI-HKS baseline (sihks.hpp) needs Eigen and Spectra; without them the tools build and
# say what they skip. Spectra throws, so a -fno-exceptions build goes without it.
option(BILATERAL_MAP_WITH_SPECTRA "Build the SI-HKS baseline when Eigen and Spectra are found" ON)
add_library(bilateral_map_sihks INTERFACE)
if(BILATERAL_MAP_WITH_SPECTRA AND NOT BILATERAL_MAP_NO_EXCEPTIONS)
  find_package(Eigen3 3.3 CONFIG QUIET)
  find_package(spectra CONFIG QUIET)
endif()
if(TARGET Eigen3::Eigen AND TARGET Spectra::Spectra)
  target_link_libraries(bilateral_map_sihks INTERFACE Eigen3::Eigen Spectra::Spectra)
  target_compile_definitions(bilateral_map_sihks INTERFACE BILATERAL_MAP_HAVE_SPECTRA)
  set(BILATERAL_MAP_HAVE_SPECTRA ON PARENT_SCOPE)
  set(BILATERAL_MAP_HAVE_SPECTRA ON)
else()
  message(STATUS "Eigen3 or Spectra not found (Debian: libeigen3-dev libspectra-dev): no SI-HKS baseline")
endif()

bilateral_map_example(bilateral_descriptors bilateral_descriptors.cpp)
bilateral_map_example(bilateral_distances bilateral_distances.cpp)
bilateral_map_example(bilateral_match bilateral_match.cpp)
target_link_libraries(bilateral_match PRIVATE bilateral_map_sihks)
bilateral_map_example(bilateral_retrieve bilateral_retrieve.cpp)
bilateral_map_example(bilateral_demo bilateral_demo.cpp)
bilateral_map_example(bilateral_plot bilateral_plot.cpp)

# The evaluations on the shared datasets (README, Evaluation); the test script builds them
# in one suite only, to keep its time down.
if(BILATERAL_MAP_BUILD_EVALUATION)
  bilateral_map_example(bilateral_eval bilateral_eval.cpp)
  target_link_libraries(bilateral_eval PRIVATE bilateral_map_sihks)
  bilateral_map_example(bilateral_retrieval_eval bilateral_retrieval_eval.cpp)
  bilateral_map_example(bilateral_dense_eval bilateral_dense_eval.cpp)
endif()

# Drop-in examples for the vertex types people have.
bilateral_map_example(dropin_glm dropin_glm.cpp)
bilateral_map_example(dropin_array dropin_array.cpp)
bilateral_map_example(dropin_interleaved dropin_interleaved.cpp)
find_package(tinyobjloader CONFIG QUIET)
if(tinyobjloader_FOUND)
  bilateral_map_example(dropin_tinyobj dropin_tinyobj.cpp)
  target_link_libraries(dropin_tinyobj PRIVATE tinyobjloader::tinyobjloader)
else()
  message(STATUS "tinyobjloader not found (Debian: libtinyobjloader-dev): dropin_tinyobj is not built")
endif()
