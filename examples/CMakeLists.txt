# The README's first example, and short drop-in examples, one per kind of vertex buffer people
# have. They take their meshes from the procedural shapes of support/ (shapes.hpp, figure.hpp).
# In this repository's own build the library's templates come compiled from
# bilateral_map_support (support/instances.hpp, force-included), as for the tests and tools;
# the sources stay exactly what a user copies.
function(bilateral_map_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bilateral_map_support bilateral_map_warnings)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -include "${PROJECT_SOURCE_DIR}/support/instances.hpp")
  endif()
endfunction()

bilateral_map_example(match_two_shapes match_two_shapes.cpp)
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
