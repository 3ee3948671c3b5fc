// libFuzzer target for mesh construction and descriptors: the bytes are a small mesh
// (vertex count, raw float coordinates - NaN and infinities included - and indices that may
// be out of range), built with options chosen by the first byte.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_pipeline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t flags = data[0];
  const std::size_t vertex_count = data[1] % 48;
  std::size_t at = 2;
  std::vector<double> positions;
  for (std::size_t v = 0; v < vertex_count && at + 12 <= size; ++v) {
    for (int k = 0; k < 3; ++k) {
      float c;
      std::memcpy(&c, data + at, 4);
      at += 4;
      positions.push_back(static_cast<double>(c));
    }
  }
  std::vector<std::uint32_t> triangles;
  // Indices a little past the vertex count, so out-of-range ones occur.
  const std::size_t modulus = positions.size() / 3 + 2;
  for (; at < size && triangles.size() < 300; ++at)
    triangles.push_back(static_cast<std::uint32_t>(data[at] % modulus));
  fuzz::run_pipeline(positions, triangles, flags);
  return 0;
}
