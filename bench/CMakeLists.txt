# The benchmark harness (not part of the test run). Needs Boost Graph (Debian:
# libboost-graph-dev) as the comparison peer; see docs/performance.md.
find_package(Boost 1.74 REQUIRED)
add_executable(bench bench.cpp)
target_link_libraries(bench PRIVATE bilateral_map_support_headers Boost::boost)

# Retrieval query time against collection size, up to 10^4 signatures.
add_executable(retrieval_scale retrieval_scale.cpp)
target_link_libraries(retrieval_scale PRIVATE bilateral_map_support_headers)

# Distances on each graph against exact polyhedral geodesics (Debian: libcgal-dev).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(geodesic_accuracy geodesic_accuracy.cpp)
  target_link_libraries(geodesic_accuracy PRIVATE bilateral_map_support_headers CGAL::CGAL)
else()
  message(STATUS "CGAL not found (Debian: libcgal-dev): geodesic_accuracy is not built")
endif()

# The dense step and the whole pipeline against the vertex count, on subdivided poses.
# With --proxy-faces, the proxies of support/proxy.hpp (meshoptimizer, when found).
add_executable(dense_scale dense_scale.cpp)
target_link_libraries(dense_scale PRIVATE bilateral_map_support_headers bilateral_map_proxy)
# The dense map of dataset pairs against the resolution (subdivided), with the ground truth.
add_executable(dense_resolution dense_resolution.cpp)
target_link_libraries(dense_resolution PRIVATE bilateral_map_support_headers bilateral_map_proxy)
