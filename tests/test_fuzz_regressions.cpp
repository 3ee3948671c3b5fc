// Replays every input under fuzz/regressions/ (crashes the fuzzers once found, and the seed
// shapes) through the readers and the library pipeline of the fuzz targets.

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mesh_io.hpp"
#include "fuzz_api.hpp"
#include "fuzz_pipeline.hpp"
#include "helpers.hpp"

TEST_CASE("fuzz regressions replay cleanly") {
  const std::filesystem::path root =
      std::filesystem::path(BILATERAL_MAP_SOURCE_DIR) / "fuzz" / "regressions";
  std::size_t replayed = 0;
  for (const char* format : {"off", "obj", "ply", "mesh", "files", "api"}) {
    const auto dir = root / format;
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      const std::string data = bytes.str();
      INFO(entry.path().string());
      if (std::string(format) == "api") {
        // The API target: mismatched arguments, as in fuzz/fuzz_api.cpp.
        fuzz_api::run(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
      } else if (std::string(format) == "files") {
        // The loaders of fuzz/fuzz_files.cpp: a value or a message.
        const auto* raw = reinterpret_cast<const unsigned char*>(data.data());
        auto signature = bm::load_signature<double, std::uint32_t>(raw, data.size());
        CHECK((signature.ok() || !signature.status().message().empty()));
        auto collection = bm::load_collection<double, std::uint32_t>(raw, data.size());
        CHECK((collection.ok() || !collection.status().message().empty()));
        if (collection.ok() && collection->size() > 0)
          CHECK(collection->rank(collection->signature(0)).ok());
      } else if (std::string(format) == "mesh") {
        // The mesh target's decoding, as in fuzz/fuzz_mesh.cpp.
        if (data.size() < 2) continue;
        std::vector<double> positions;
        std::size_t at = 2;
        const std::size_t n = static_cast<unsigned char>(data[1]) % 48;
        for (std::size_t v = 0; v < n && at + 12 <= data.size(); ++v)
          for (int k = 0; k < 3; ++k, at += 4) {
            float c;
            std::memcpy(&c, data.data() + at, 4);
            positions.push_back(static_cast<double>(c));
          }
        std::vector<std::uint32_t> triangles;
        for (; at < data.size() && triangles.size() < 300; ++at)
          triangles.push_back(static_cast<unsigned char>(data[at]) %
                              static_cast<std::uint32_t>(positions.size() / 3 + 2));
        fuzz::run_pipeline(positions, triangles, static_cast<std::uint8_t>(data[0]));
      } else {
        const auto r = std::string(format) == "off"   ? mesh_io::read_off(data, "f.off")
                       : std::string(format) == "obj" ? mesh_io::read_obj(data, "f.obj")
                                                      : mesh_io::read_ply(data, "f.ply");
        CHECK((r.ok || !r.error.empty()));
        if (r.ok && r.mesh.vertex_count() <= 2000)
          fuzz::run_pipeline(r.mesh.positions, r.mesh.triangles,
                             static_cast<std::uint8_t>(data.empty() ? 0 : data[0]));
      }
      ++replayed;
    }
  }
  CHECK(replayed >= 3);  // the text formats' placeholders at least
}
