// The example readers: each format round-trips, and broken files give one precise line.

#include <cstdio>
#include <fstream>

#include "mesh_io.hpp"
#include "helpers.hpp"

namespace {

mesh_io::ReadResult read(const std::string& name, const std::string& text) {
  const std::string ext = name.substr(name.find_last_of('.'));
  if (ext == ".off") return mesh_io::read_off(text, name);
  if (ext == ".obj") return mesh_io::read_obj(text, name);
  return mesh_io::read_ply(text, name);
}

std::string binary_ply(std::uint32_t face_count, std::size_t trailing = 0) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\n"
      "element face " +
      std::to_string(face_count) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  for (std::uint32_t f = 0; f < 1; ++f) {
    s.push_back(3);
    const std::int32_t idx[3] = {0, 1, 2};
    s.append(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  s.append(trailing, '\0');
  return s;
}

}  // namespace

TEST_CASE("OFF, OBJ and PLY read the same triangle") {
  const auto off = read("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto obj =
      read("a.obj", "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  const auto ply = read("a.ply",
                        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                        "y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 "
                        "0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto bin = read("a.ply", binary_ply(1));
  for (const auto* r : {&off, &obj, &ply, &bin}) {
    REQUIRE_MESSAGE(r->ok, r->error);
    CHECK(r->mesh.positions == std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    CHECK(r->mesh.triangles == std::vector<std::uint32_t>{0, 1, 2});
  }
}

TEST_CASE("polygons are split into fans and counted") {
  const auto r = read("q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n");
  REQUIRE(r.ok);
  CHECK(r.mesh.triangles == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
  CHECK(r.mesh.polygons_triangulated == 1);
}

TEST_CASE("broken files get one line naming the place") {
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {"a.off", "", "a.off: empty file (expected 'OFF')"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
       "a.off:2: declares 3 vertices and 1 faces, but only 12 bytes follow"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n# a long comment\n",
       "a.off:5: file ends after 2 of 3 vertices"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
       "a.off:6: face 0 refers to vertex 7, but there are 3 vertices"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 0x1 0\n0 1 0\n3 0 1 2\n",
       "a.off:4: vertex 1: '0x1' is not a decimal number"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
       "a.off:4: vertex 1: 'nan' is not finite"},
      {"a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "a.off:6: face 0 has 2 corners (at least 3 needed)"},
      {"a.off", "OFF\n999999999 1 0\n0 0 0\n",
       "a.off:2: declares 999999999 vertices and 1 faces, but only 6 bytes follow"},
      {"a.off", "PLY\n", "a.off:1: expected 'OFF' on the first line"},
      {"a.obj", "v 0 0 0\nf 1 2 3\n",
       "a.obj:2: face refers to vertex 2, but 1 vertices are defined so far"},
      {"a.obj", "\x7f\x45LF\x01\x02", "a.obj:1: unknown OBJ statement '\x7f\x45LF\x01\x02'"},
      {"a.ply", binary_ply(2), "a.ply: element 'face' 1 (byte 218): data ends inside the element"},
      {"a.ply", binary_ply(1000),
       "a.ply: the header declares at least 1036 bytes of data, but the file has 49"},
      {"a.ply", binary_ply(1, 5),
       "a.ply: 5 bytes follow the last element (the counts disagree with the data)"},
      {"a.ply", "ply\nformat binary_big_endian 1.0\nend_header\n",
       "a.ply:2: binary_big_endian PLY is not supported (convert to little endian or ASCII)"},
  };
  for (const auto& c : cases) {
    const auto r = read(c.name, c.text);
    CHECK_MESSAGE(!r.ok, c.expected);
    CHECK(r.error == c.expected);
  }
}
