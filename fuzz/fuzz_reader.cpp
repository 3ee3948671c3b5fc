// The entry of one reader's libFuzzer target: BILATERAL_MAP_FUZZ_FORMAT (off, obj or ply) read
// by fuzz_readers.cpp.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fuzz {
int read_input(std::string_view format, const std::uint8_t* data, std::size_t size);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::read_input(BILATERAL_MAP_FUZZ_FORMAT, data, size);
}
