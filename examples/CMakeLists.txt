# One executable per example: bilateral_map_example(name source).
function(bilateral_map_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bilateral_map::bilateral_map bilateral_map_warnings)
endfunction()

bilateral_map_example(bilateral_descriptors bilateral_descriptors.cpp)
bilateral_map_example(bilateral_match bilateral_match.cpp)
bilateral_map_example(bilateral_retrieve bilateral_retrieve.cpp)
bilateral_map_example(bilateral_eval bilateral_eval.cpp)
