// libFuzzer target for the signature and collection loaders: any bytes must give a map set
// or collection, or an error with a message, never a crash, a hang or a huge allocation. What
// loads must save back to the same payload (a version 2 file: to one that loads alike), and a
// loaded collection must rank its members.

#include <bilateral_map/bilateral_map.hpp>
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the build
#endif

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

// The same magic, format version and payload (the library version and index size in the
// header are the writer's).
void require_same_file(const std::vector<unsigned char>& saved, const std::uint8_t* data,
                       std::size_t size) {
  require(saved.size() == size);
  require(std::memcmp(saved.data(), data, 16) == 0);
  require(std::memcmp(saved.data() + 24, data + 24, size - 24) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace bm = bilateral_map;
  std::string name;
  auto signature = bm::load_signature<double, std::uint32_t>(data, size, &name);
  if (signature) {
    // A version 2 file is saved as version 3 (with its name, empty): it must read back the same.
    const std::vector<unsigned char> saved = *bm::save_signature(*signature, name);
    if (data[8] == 3) require_same_file(saved, data, size);
    auto again = bm::load_signature<double, std::uint32_t>(saved.data(), saved.size());
    require(again && again->values == signature->values && again->states == signature->states);
    for (double v : signature->values) require(std::isfinite(v) && v >= 0);
    require(signature->values.size() == signature->map_count() * signature->values_per_map());
  } else {
    require(!signature.status().message().empty());
  }
  auto collection = bm::load_collection<double, std::uint32_t>(data, size);
  if (collection) {
    // A version 2 file is saved as version 3 (with the queries' points): it must read back alike.
    const std::vector<unsigned char> saved = *bm::save_collection(*collection);
    if (data[8] == 3) require_same_file(saved, data, size);
    auto again = bm::load_collection<double, std::uint32_t>(saved.data(), saved.size());
    require(again && again->size() == collection->size());
    if (collection->size() > 0) {
      auto ranked = collection->rank(collection->signature(0), 0);
      require(ranked.ok() && ranked->size() <= collection->size() - 1);
    }
  } else {
    require(!collection.status().message().empty());
  }
  return 0;
}
