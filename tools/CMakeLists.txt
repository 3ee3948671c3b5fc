# The command-line tools (README, Tools) and the evaluations (docs/evaluation.md). What they
# share with the tests and benchmarks (mesh readers, shapes, pictures, proxies, ...) is in
# support/, through the target bilateral_map_support.
function(bilateral_map_tool name)
  add_executable(${name} ${ARGN})
  # The tools run their own worker threads (cli.hpp), also when the library has none.
  target_link_libraries(${name} PRIVATE bilateral_map_support bilateral_map_warnings Threads::Threads)
endfunction()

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
  target_link_libraries(bilateral_eval PRIVATE bilateral_map_sihks bilateral_map_proxy)
  bilateral_map_tool(bilateral_retrieval_eval bilateral_retrieval_eval.cpp)
  bilateral_map_tool(bilateral_dense_eval bilateral_dense_eval.cpp)
  target_link_libraries(bilateral_dense_eval PRIVATE bilateral_map_proxy)
endif()
