// Built without exceptions: reading a Result that holds an error prints the error and aborts
// (tests/expect_abort.cmake checks both); with exceptions it throws (test_match.cpp).
#include <bilateral_map/bilateral_map.hpp>

#include <cstdio>

int main() {
  auto fields = bilateral_map::farthest_point_fields(bilateral_map::Mesh<double>{}, 4);
  std::printf("%zu fields\n", fields->size());  // never printed: the read aborts
  return 0;
}
