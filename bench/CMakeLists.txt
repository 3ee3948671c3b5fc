# The benchmark harness (not part of the test run). Needs Boost Graph (Debian:
# libboost-graph-dev) as the comparison peer; see README "Performance".
find_package(Boost 1.74 REQUIRED)
add_executable(bench bench.cpp)
target_link_libraries(bench PRIVATE bilateral_map::bilateral_map Boost::boost)
