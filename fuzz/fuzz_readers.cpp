// The libFuzzer targets of the file readers (fuzz_off, fuzz_obj, fuzz_ply: fuzz_reader.cpp with
// BILATERAL_MAP_FUZZ_FORMAT = off, obj or ply): any bytes must give a mesh or an error line,
// never a crash, a hang or a huge allocation. A mesh the reader accepts goes on through the
// library (build, sampling, maps). Compiled once for the three targets.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_pipeline.hpp"
#include "mesh_io.hpp"

namespace fuzz {

int read_input(std::string_view format, const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mesh_io::ReadResult r = format == "off"   ? mesh_io::read_off(text, "fuzz.off")
                          : format == "obj" ? mesh_io::read_obj(text, "fuzz.obj")
                                            : mesh_io::read_ply(text, "fuzz.ply");
  if (!r.ok) {
    if (r.error.empty() || r.error.find('\n') != std::string::npos)
      __builtin_trap();  // one line, always
    return 0;
  }
  if (r.mesh.vertex_count() > 2000 || r.mesh.triangles.size() > 12000) return 0;  // keep runs fast
  run_pipeline(r.mesh.positions, r.mesh.triangles, size > 0 ? data[0] : 0);
  return 0;
}

}  // namespace fuzz
