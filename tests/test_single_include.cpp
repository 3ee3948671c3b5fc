// single_include/ is the include root of the CMake target: it must be the root header.

#include <fstream>
#include <sstream>

#include "helpers.hpp"

namespace {
std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("single_include/ is an identical copy of the root header") {
  const std::string root = contents(BILATERAL_MAP_SOURCE_DIR "/bilateral_map.hpp");
  const std::string copy =
      contents(BILATERAL_MAP_SOURCE_DIR "/single_include/bilateral_map/bilateral_map.hpp");
  REQUIRE(root.size() > 1000);
  CHECK_MESSAGE(root == copy, "run scripts/assemble.py");
}

TEST_CASE("version macros agree") {
  CHECK(BILATERAL_MAP_VERSION == BILATERAL_MAP_VERSION_MAJOR * 10000 +
                                     BILATERAL_MAP_VERSION_MINOR * 100 +
                                     BILATERAL_MAP_VERSION_PATCH);
}
