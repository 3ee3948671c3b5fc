// libFuzzer target for the contracts between arguments: the public API called with fields,
// map sets, matches and options that may not belong together (fuzz_api.hpp says how).

#include <cstddef>
#include <cstdint>

#include "fuzz_api.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz_api::run(data, size);
  return 0;
}
