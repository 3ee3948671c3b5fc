// The catalogue of bad inputs: each case asserts the exact error (code and a message naming
// the element), or, for input that is valid but odd, what was dropped or repaired and counted.

#include <memory>
#include <stdexcept>
#include <string>

#include "mesh_io.hpp"
#include "helpers.hpp"

namespace {

struct FileCase {
  const char* what;
  const char* name;
  std::string text;
  const char* error;  // exact message
};

mesh_io::ReadResult read_any(const std::string& name, const std::string& text) {
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".off") == 0)
    return mesh_io::read_off(text, name);
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".obj") == 0)
    return mesh_io::read_obj(text, name);
  return mesh_io::read_ply(text, name);
}

const std::string ply_header =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string binary_triangle_ply(const std::string& extra) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  s.push_back(3);
  const std::int32_t idx[3] = {0, 1, 2};
  s.append(reinterpret_cast<const char*>(idx), sizeof idx);
  return s + extra;
}

mesh_io::MeshData mesh_of(std::vector<double> xyz, std::vector<std::uint32_t> tris) {
  mesh_io::MeshData m;
  m.positions = std::move(xyz);
  m.triangles = std::move(tris);
  return m;
}

}  // namespace

TEST_CASE("file catalogue: every broken file gets its own one-line error") {
  const std::string garbage("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe", 18);
  const FileCase cases[] = {
      {"empty OFF", "e.off", "", "e.off: empty file (expected 'OFF')"},
      {"empty OBJ", "e.obj", "", "e.obj: no vertices or faces (empty or not an OBJ file)"},
      {"empty PLY", "e.ply", "", "e.ply: not a PLY file (expected 'ply' on the first line)"},
      {"wrong magic OFF", "m.off", "COFF\n3 1 0\n", "m.off:1: expected 'OFF' on the first line"},
      {"wrong magic PLY", "m.ply", "plx\nformat ascii 1.0\nend_header\n",
       "m.ply: not a PLY file (expected 'ply' on the first line)"},
      {"binary garbage as OFF", "g.off", garbage, "g.off:1: expected 'OFF' on the first line"},
      {"binary garbage as OBJ", "g.obj", garbage, "g.obj:1: unknown OBJ statement '\x89PNG'"},
      {"missing counts", "c.off", "OFF\n", "c.off:1: file ends before the vertex and face counts"},
      {"negative count", "n.off", "OFF\n-3 1 0\n", "n.off:2: negative vertex or face count"},
      {"count too large to allocate", "h.off", "OFF\n3000000000 1 0\n0 0 0\n",
       "h.off:2: declares 3000000000 vertices and 1 faces, but only 6 bytes follow"},
      {"count beyond 2^32", "h2.off", "OFF\n99999999999 1 0\n",
       "h2.off:2: vertex count 99999999999 exceeds 2^32-2"},
      {"truncated vertices", "t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n# padding comment\n",
       "t.off:5: file ends after 2 of 3 vertices"},
      {"truncated faces", "t2.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n   \n",
       "t2.off:7: file ends after 1 of 2 faces"},
      {"more data than declared", "x.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n",
       "x.off:7: unexpected data after the 1 declared faces"},
      {"negative index OFF", "i.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       "i.off:6: face 0 refers to vertex -1, but there are 3 vertices"},
      {"face with 2 corners OFF", "f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "f.off:6: face 0 has 2 corners (at least 3 needed)"},
      {"corner count disagrees", "k.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
       "k.off:6: face 0 declares 4 corners but lists 3"},
      {"hexadecimal number", "x2.off", "OFF\n3 1 0\n0 0 0\n0x10 0 0\n0 1 0\n3 0 1 2\n",
       "x2.off:4: vertex 1: '0x10' is not a decimal number"},
      {"NaN", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
       "nan.obj:2: 'nan' is not finite"},
      {"infinity", "inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n",
       "inf.obj:2: 'inf' is not finite"},
      {"overflowing number", "o.obj", "v 0 0 1e999\n", "o.obj:1: number '1e999' is out of range"},
      {"overlong number", "l.obj", "v 0 0 " + std::string(80, '1') + "\n",
       "l.obj:1: number is too long (80 characters)"},
      {"OBJ index 0", "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
       "z.obj:4: face refers to vertex 0, but 3 vertices are defined so far"},
      {"OBJ relative index too far back", "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
       "r.obj:4: face refers to vertex -4, but 3 vertices are defined so far"},
      {"OBJ face with 2 corners", "f.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n",
       "f.obj:3: a face has 2 corners (at least 3 needed)"},
      {"OBJ vertex with 2 coordinates", "v.obj", "v 0 0\n",
       "v.obj:1: a vertex needs 3 coordinates"},
      {"PLY without end_header", "n.ply", "ply\nformat ascii 1.0\nelement vertex 1\n",
       "n.ply: PLY header has no 'end_header'"},
      {"PLY big endian", "b.ply", "ply\nformat binary_big_endian 1.0\nend_header\n",
       "b.ply:2: binary_big_endian PLY is not supported (convert to little endian or ASCII)"},
      {"PLY without x", "x.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n0 "
       "0\n",
       "x.ply: PLY vertex element lacks x, y or z"},
      {"PLY face index out of range", "i.ply", ply_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "i.ply:4: face refers to vertex 3, but there are 3 vertices"},
      {"PLY face with 2 corners", "c.ply", ply_header + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "c.ply:4: face has 2 corners (at least 3 needed)"},
      {"PLY hexadecimal", "h.ply", ply_header + "0 0 0\n0x1 0 0\n0 1 0\n3 0 1 2\n",
       "h.ply:2: '0x1' is not a decimal number"},
      {"PLY huge count", "huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float "
       "x\nend_header\n",
       "huge.ply: the header declares at least 399999999996 bytes of data, but the file has 0"},
      {"PLY element with a count but no properties", "z.ply",
       "ply\nformat binary_little_endian 1.0\nelement junk 99999999999\nend_header\n",
       "z.ply: element 'junk' has 99999999999 items but no properties"},
      {"binary PLY too short", "s.ply",
       binary_triangle_ply("").substr(0, binary_triangle_ply("").size() - 2),
       "s.ply: element 'face' 0 (byte 205): data ends inside the list"},
      {"binary PLY too long", "l.ply", binary_triangle_ply("xyz"),
       "l.ply: 3 bytes follow the last element (the counts disagree with the data)"},
  };
  for (const auto& c : cases) {
    const auto r = read_any(c.name, c.text);
    INFO(c.what);
    CHECK_FALSE(r.ok);
    CHECK(r.error == c.error);
    CHECK(r.error.find('\n') == std::string::npos);
  }
}

TEST_CASE("polygons are triangulated as fans, in every format, and counted") {
  const auto off =
      mesh_io::read_off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "q.off");
  const auto obj = mesh_io::read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "q.obj");
  const auto ply = mesh_io::read_ply(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 "
      "1 0\n4 0 1 2 3\n",
      "q.ply");
  for (const auto* r : {&off, &obj, &ply}) {
    REQUIRE_MESSAGE(r->ok, r->error);
    CHECK(r->mesh.triangles == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    CHECK(r->mesh.polygons_triangulated == 1);
  }
}

TEST_CASE("mesh catalogue: odd but valid input is kept, dropped or repaired, and counted") {
  SUBCASE("a single triangle") {
    const MeshD m = build_ok(mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}));
    CHECK(m.face_count() == 1);
    CHECK(m.report().boundary_edges == 3);
    // The face's corner mean distance to the path (edge 0-1) is 1/3 of delta: outside the
    // default region (theta 0.3), inside a wider one.
    CHECK(bm::pair_map(m, 0u, 1u)->state == bm::MapState::empty_region);
    bm::MapOptions wide;
    wide.theta = 0.5;
    auto map = bm::pair_map(m, 0u, 1u, wide);
    REQUIRE(map.ok());
    CHECK(map->state == bm::MapState::defined);
    CHECK(map->values[10] + map->values[11] + map->values[12] + map->values[13] > 0);
  }
  SUBCASE("zero-area faces are kept and weigh nothing") {
    const MeshD m =
        build_ok(mesh_of({0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0}, {0, 1, 3, 1, 2, 3, 0, 2, 1}));
    CHECK(m.face_count() == 3);
    CHECK(m.face_area(2) == 0);
  }
  SUBCASE("isolated vertices are counted and unreachable") {
    const MeshD m = build_ok(mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5}, {0, 1, 2}));
    CHECK(m.report().isolated_vertices == 1);
    auto d = bm::geodesic_distances(m, std::vector<std::uint32_t>{0});
    CHECK(std::isinf((*d)[3]));
    CHECK(bm::pair_map(m, 0u, 3u)->state == bm::MapState::unreachable);
    bm::SamplingOptions seed;
    seed.seed = 3;
    CHECK(bm::farthest_point_fields(m, 2, seed).status().message() ==
          "seed vertex 3 is in no face");
    for (const double spacing : {-1.0, std::nan(""), HUGE_VAL}) {
      bm::SamplingOptions by_spacing;
      by_spacing.spacing = spacing;
      const bm::Status status = bm::farthest_point_fields(m, 2, by_spacing).status();
      CHECK(status.code() == bm::Error::invalid_argument);
      CHECK(status.message().rfind("spacing must be a finite distance >= 0, got ", 0) == 0);
    }
  }
  SUBCASE("duplicate faces, also reversed") {
    const MeshD m = build_ok(mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 2, 1, 0, 1, 2, 0}));
    CHECK(m.face_count() == 1);
    CHECK(m.report().duplicate_faces_dropped == 2);
  }
  SUBCASE("several components") {
    const MeshD m = build_ok(
        mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0}, {0, 1, 2, 3, 4, 5}));
    CHECK(m.component_count() == 2);
    CHECK(m.component_of(4u) == 1);
  }
  SUBCASE("an index beyond what the index type can number") {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::uint16_t idx[] = {0, 1, 65535};
    auto m = bm::Mesh<double, std::uint16_t>::build_strided(xyz, 3, 24, idx, 3);
    CHECK(m.status().code() == bm::Error::index_out_of_range);
    CHECK(m.status().message() ==
          "face 0 corner 2 refers to vertex 65535, but the mesh has 3 vertices");
    const std::vector<double> many(3 * 70000, 0.0);
    auto big = bm::Mesh<double, std::uint16_t>::build_strided(many.data(), 70000, 24, idx, 3);
    CHECK(big.status().code() == bm::Error::too_large);
    CHECK(big.status().message() ==
          "the mesh has 70000 vertices, more than its index type can number (largest vertex 65534; "
          "65535 means no vertex)");
    // 65,536 vertices: one too many, since 65535 is the index type's "no vertex".
    auto one_more = bm::Mesh<double, std::uint16_t>::build_strided(many.data(), 65536, 24, idx, 3);
    CHECK(one_more.status().code() == bm::Error::too_large);
    auto just = bm::Mesh<double, std::uint16_t>::build_strided(many.data(), 65535, 24, idx, 3);
    CHECK(just.status().code() != bm::Error::too_large);
  }
  SUBCASE("a coordinate that overflows float") {
    auto m = build<float>(mesh_of({0, 0, 0, 1e300, 0, 0, 0, 1, 0}, {0, 1, 2}));
    CHECK(m.status().code() == bm::Error::non_finite_coordinate);
    CHECK(m.status().message() == "vertex 1 coordinate x = 1e+300 overflows the scalar type");
  }
  SUBCASE("null pointers") {
    const std::uint32_t idx[] = {0, 1, 2};
    CHECK(MeshD::build_strided(static_cast<const double*>(nullptr), 3, 24, idx, 3)
              .status()
              .message() == "the coordinate pointer is null");
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    CHECK(MeshD::build_strided(xyz, 3, 24, static_cast<const std::uint32_t*>(nullptr), 3)
              .status()
              .message() == "the triangle index pointer is null");
  }
  SUBCASE("a bad weld distance") {
    bm::BuildOptions o;
    o.weld = true;
    o.weld_distance = -1;
    CHECK(build(mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}), o).status().message() ==
          "weld_distance must be finite and >= 0, got -1");
  }
  SUBCASE("a bad share for bridging holes") {
    bm::BuildOptions o;
    for (double share : {-0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
      o.bridge_holes = share;
      const std::string message =
          build(mesh_of({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}), o).status().message();
      CHECK(message.rfind("bridge_holes must be finite and >= 0, got ", 0) == 0);
    }
  }
}

TEST_CASE(
    "layout catalogue: bad sides and across, and maps of different layouts, are refused by name") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::blob(2), 0.004, 3));
  struct OptionCase {
    std::size_t sides, across, bins;
    bm::Region region;
    const char* error;
  };
  const OptionCase cases[] = {
      {0, 1, 20, bm::Region::path, "sides must be 1 or 2, got 0"},
      {3, 1, 20, bm::Region::path, "sides must be 1 or 2, got 3"},
      {1, 0, 20, bm::Region::path, "across must be between 1 and 1024, got 0"},
      {2, 1025, 20, bm::Region::path, "across must be between 1 and 1024, got 1025"},
      {2, 1024, 1024, bm::Region::path,
       "bins x sides x across must be at most 1048576, got 2097152"},
      {2, 2, 20, bm::Region::fuzzy,
       "sides = 2 needs the path region: the fuzzy region has no path to tell left from right"},
  };
  auto fields = bm::farthest_point_fields(mesh, 4);
  REQUIRE(fields.ok());
  for (const auto& c : cases) {
    bm::MapOptions options;
    options.sides = c.sides;
    options.across = c.across;
    options.bins = c.bins;
    options.region = c.region;
    for (const bm::Status& status : {bm::pair_map(mesh, 0u, 5u, options).status(),
                                     bm::pair_region(mesh, 0u, 5u, options).status(),
                                     bm::bilateral_maps(mesh, *fields, options).status(),
                                     bm::retrieval_signature(mesh, 4, options).status()}) {
      CHECK(status.code() == bm::Error::invalid_argument);
      CHECK(status.message() == c.error);
    }
  }
  // 20 x 2 x 2 and 40 x 1 x 2 both have 80 values, but they are different maps.
  bm::MapOptions long_thin;
  long_thin.bins = 40;
  long_thin.across = 2;
  auto oriented = bm::bilateral_maps(mesh, *fields, bm::MapOptions::oriented());
  auto other = bm::bilateral_maps(mesh, *fields, long_thin);
  REQUIRE((oriented.ok() && other.ok()));
  REQUIRE(oriented->values_per_map() == other->values_per_map());
  const char* layouts =
      " were made differently: layouts 20 x 2 x 2 and 40 x 1 x 2 (bins along x sides x across)";
  CHECK(bm::vote_correspondence(*oriented, *other).status().message() ==
        std::string("the map sets") + layouts);
  CHECK(bm::set_distance(*oriented, *other).status().message() ==
        std::string("the signatures") + layouts);
  CHECK(bm::partial_distance(*oriented, *other).status().message() ==
        std::string("the query and the shape") + layouts);
  const std::vector<bm::MapSet<double, std::uint32_t>> collection = {*oriented, *other};
  CHECK(bm::rank_collection(*oriented, collection).status().message() ==
        "signature '1' and the collection were made differently: layouts 40 x 1 x 2 and 20 x 2 x 2 "
        "(bins along x sides x across)");
}

namespace {

// A file with its payload changed and its hash made to match again, so that the loader's
// checks of the values themselves are what is tested.
std::vector<unsigned char> resealed(std::vector<unsigned char> file, std::size_t offset,
                                    std::vector<unsigned char> bytes) {
  std::copy(bytes.begin(), bytes.end(), file.begin() + static_cast<std::ptrdiff_t>(offset));
  const std::uint64_t hash = bm::detail::fnv1a(file.data() + 40, file.size() - 40);
  for (unsigned i = 0; i < 8; ++i) file[32 + i] = static_cast<unsigned char>(hash >> (8 * i));
  return file;
}

std::vector<unsigned char> le64(std::uint64_t v) {
  std::vector<unsigned char> out;
  for (unsigned i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  return out;
}

}  // namespace

TEST_CASE(
    "corrupt, truncated and mismatched signature and collection files: each error says what") {
  auto sig = bm::retrieval_signature(build_ok(shapes::blob(2)), 3);
  REQUIRE(sig.ok());
  const std::vector<unsigned char> good = *bm::save_signature(*sig);
  // Payload: mesh id (8), then the recipe: kind (1), bins (8), sides (8), across (8), region
  // (1), theta (8), tau (8), scale (8), radius reference (8), graph (1), strip depth (8),
  // property flag (1); then the point count (8), 3 points (24), 6 states, the values.
  const std::size_t kind_at = 48, bins_at = 49, sides_at = 57, region_at = 73, theta_at = 74,
                    depth_at = 107, points_at = 116, states_at = points_at + 8 + 24,
                    values_at = states_at + 6;
  auto flip = [](std::vector<unsigned char> f, std::size_t at) {
    f[at] ^= 0x40;
    return f;
  };
  auto cut = [](std::vector<unsigned char> f, std::size_t size) {
    f.resize(size);
    return f;
  };
  std::vector<unsigned char> longer = good;
  longer.push_back(0);
  double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<unsigned char> nan_bits(8);
  std::memcpy(nan_bits.data(), &nan, 8);
  struct Case {
    const char* what;
    std::vector<unsigned char> bytes;
    const char* error;
  };
  const std::vector<Case> cases = {
      {"empty", {}, "the file is truncated: 0 bytes, the header alone has 40"},
      {"header cut", cut(good, 30), "the file is truncated: 30 bytes, the header alone has 40"},
      {"payload cut", cut(good, good.size() - 5),
       "the file is truncated: the header announces 1082 payload bytes, 1077 follow"},
      {"a byte more", longer,
       "the file is too long: the header announces 1082 payload bytes, 1083 follow"},
      {"not ours", flip(good, 0), "not a bilateral_map signature file: its first 8 bytes differ"},
      {"a collection", *bm::save_collection(bm::Collection<double, std::uint32_t>()),
       "this is not a signature file: it holds the other kind (signature or collection)"},
      {"version", flip(good, 8),
       "file format version 67 (library version 300) is not a version this library reads (2 to 3)"},
      {"version 1", resealed(good, 8, {1}),
       "file format version 1 (library version 300) does not record how its maps were made "
       "(region, theta, graph); this library reads version 3: make the signature again"},
      {"byte order", flip(good, 12),
       "the byte-order mark is 16909124, not 16909060: the file is corrupted or was not written by "
       "bilateral_map"},
      {"index size", flip(good, 21), "the header is corrupted: index size 68, reserved bytes 0"},
      {"payload byte", flip(good, values_at + 3),
       "the file is corrupted: its payload does not match the hash in its header"},
      {"point count", resealed(good, points_at, le64(1ull << 40)),
       "the file is truncated or corrupted: the point count is 1099511627776, but only 998 bytes "
       "follow"},
      {"layout", resealed(good, sides_at, le64(3)),
       "the maps' recipe is invalid: sides must be 1 or 2, got 3"},
      {"bins", resealed(good, bins_at, le64(0)),
       "the maps' recipe is invalid: bins must be between 1 and 1048576, got 0"},
      {"kind", resealed(good, kind_at, {2}),
       "the maps' recipe is invalid: kind 2, region 0, graph 0, strip depth 0, property flag 0"},
      {"region", resealed(good, region_at, {9}),
       "the maps' recipe is invalid: kind 0, region 9, graph 0, strip depth 0, property flag 0"},
      {"strip depth without strips", resealed(good, depth_at, le64(3)),
       "the maps' recipe is invalid: kind 0, region 0, graph 0, strip depth 3, property flag 0"},
      {"theta", resealed(good, theta_at, nan_bits),
       "the maps' recipe is invalid: theta must be finite and > 0, got nan"},
      {"state", resealed(good, states_at + 2, {7}), "map 2 has state 7, which is none of the four"},
      {"value", resealed(good, values_at + 8 * 5, nan_bits),
       "value 5 of map 0 is nan: values are finite and >= 0"},
      {"name length", resealed(good, good.size() - 8, le64(5)),
       "the file is truncated or corrupted: the shape's name is 5, but only 0 bytes follow"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    auto loaded = bm::load_signature<double, std::uint32_t>(c.bytes.data(), c.bytes.size());
    CHECK(loaded.status().code() == bm::Error::invalid_argument);
    CHECK(loaded.status().message() == c.error);
  }
  auto as_float = bm::load_signature<float, std::uint32_t>(good.data(), good.size());
  CHECK(
      as_float.status().message() ==
      "the file holds 8-byte scalars; this signature type has 4-byte ones (float is 4, double 8)");
  auto narrow = bm::load_signature<double, std::uint8_t>(
      resealed(good, points_at + 8, le64(300)).data(), good.size());
  CHECK(narrow.status().code() == bm::Error::too_large);
  CHECK(narrow.status().message() == "point 0 is vertex 300, which the index type cannot hold");
  // Every prefix of a valid file is refused, none read out of bounds (ASan runs this).
  for (std::size_t size = 0; size < good.size(); ++size)
    CHECK(!bm::load_signature<double, std::uint32_t>(good.data(), size).ok());

  bm::Collection<double, std::uint32_t> held(bm::SignatureRecipe{3, {}, bm::Graph::edges, 3},
                                             bm::RankingOptions::hub_aware());
  REQUIRE(held.add(*sig, "blob").ok());
  const std::vector<unsigned char> file = *bm::save_collection(held);
  // Collection payload: recipe points (8), bins (8), sides (8), across (8), region (1), theta (8),
  // tau (8), graph (1), strip depth (8), query points (8), ranking (1), neighbours (8), shortlist
  // (8), count (8), then the shapes: name, map set (as in a signature file), neighbour distances.
  const std::vector<Case> collection_cases = {
      {"a signature", good,
       "this is not a collection file: it holds the other kind (signature or collection)"},
      {"region", resealed(file, 40 + 32, {5}),
       "the collection's recipe or ranking is invalid: region 5, graph 0, strip depth 3, ranking "
       "1"},
      {"query points", resealed(file, 40 + 58, le64(1)),
       "the collection's recipe has 1 query points; signatures need at least 2"},
      {"neighbours", resealed(file, 40 + 67, le64(0)),
       "neighbours must be between 1 and 1024, got 0"},
      {"shape count", resealed(file, 40 + 83, le64(1ull << 50)),
       "the file is truncated or corrupted: the shape count is 1125899906842624, but only 1094 "
       "bytes follow"},
      {"a member of another recipe", resealed(file, 40 + 91 + 12 + 34, le64(0x3fd0000000000000)),
       "shape 0 ('blob') and the collection were made differently: theta 0.25 and 0.3"},
      {"theta", resealed(file, 40 + 33, le64(0)), "theta must be finite and > 0, got 0"},
  };
  for (const Case& c : collection_cases) {
    INFO(c.what);
    auto loaded = bm::load_collection<double, std::uint32_t>(c.bytes.data(), c.bytes.size());
    CHECK(loaded.status().code() == bm::Error::invalid_argument);
    CHECK(loaded.status().message() == c.error);
  }
  for (std::size_t size = 0; size < file.size(); ++size)
    CHECK(!bm::load_collection<double, std::uint32_t>(file.data(), size).ok());
}

TEST_CASE("dense catalogue: every input dense_correspondence cannot map gets its own error") {
  const MeshD a = build_ok(shapes::jittered(shapes::blob(3), 0.004, 1));
  const MeshD small = build_ok(shapes::icosphere(1));
  auto fields = bm::farthest_point_fields(a, 30);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(a, *fields, bm::MapOptions::oriented());
  REQUIRE(maps.ok());
  auto matches = bm::vote_correspondence(*maps, *maps);
  REQUIRE(matches.ok());
  auto with = [](auto change) {
    bm::DenseOptions options;
    change(options);
    return options;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    bm::Result<bm::DenseCorrespondence<double, std::uint32_t>> result;
    std::string error;
  };
  using Matches = bm::Matches<double, std::uint32_t>;
  const std::vector<Case> cases = {
      {"no matches", bm::dense_correspondence(a, a, Matches({}, a.id(), a.id())),
       "dense correspondence needs matches: the match list is empty"},
      {"top 0", bm::dense_correspondence(a, a, *matches, with([](auto& o) { o.top = 0; })),
       "top must be in (0, 1], got 0"},
      {"tolerance nan",
       bm::dense_correspondence(a, a, *matches, with([&](auto& o) { o.tolerance = nan; })),
       "tolerance must be finite and > 0, got nan"},
      {"agreement 1.5",
       bm::dense_correspondence(a, a, *matches, with([](auto& o) { o.agreement = 1.5; })),
       "agreement must be in (0, 1], got 1.5"},
      {"unmatched nan",
       bm::dense_correspondence(a, a, *matches, with([&](auto& o) { o.unmatched = nan; })),
       "unmatched must be > 0, got nan"},
      {"nearest 2000",
       bm::dense_correspondence(a, a, *matches, with([](auto& o) { o.nearest = 2000; })),
       "nearest must be at most 1024, got 2000"},
      {"rounds 101",
       bm::dense_correspondence(a, a, *matches, with([](auto& o) { o.rounds = 101; })),
       "rounds must be at most 100, got 101"},
      {"search 7", bm::dense_correspondence(a, a, *matches, with([](auto& o) {
                                              o.search = static_cast<bm::Search>(7);
                                            })),
       "search is 7, which is neither local nor exact"},
      // Matches made by hand that name a vertex beyond the mesh.
      {"a vertex beyond A",
       bm::dense_correspondence(small, a, Matches({{3, 3}, {600, 3}}, small.id(), a.id())),
       "match 1: A vertex 600 is out of range: the mesh has 42 vertices"},
      {"a vertex beyond B",
       bm::dense_correspondence(a, small, Matches({{3, 600}}, a.id(), small.id())),
       "match 0: B vertex 600 is out of range: the mesh has 42 vertices"},
      // Matches of other meshes, or of the other direction.
      {"matches of B -> A",
       bm::dense_correspondence(a, small, Matches({{3, 3}}, small.id(), a.id())),
       "the matches are of B -> A (mesh " + bm::detail::hex(small.id()) + " -> mesh " +
           bm::detail::hex(a.id()) + "): pass the meshes the other way, or match A -> B"},
      {"matches of other meshes", bm::dense_correspondence(small, small, *matches),
       "the matches are of other meshes (mesh " + bm::detail::hex(a.id()) + " -> mesh " +
           bm::detail::hex(a.id()) + ") than the ones given (" + bm::detail::mesh_name(small) +
           " -> " + bm::detail::mesh_name(small) +
           "); matches made on proxies go through lift_matches first"},
      {"matches without their meshes", bm::dense_correspondence(a, a, Matches({{3, 3}}, 0, 0)),
       "the matches are of other meshes (mesh 0000000000000000 -> mesh 0000000000000000) than "
       "the ones given (" +
           bm::detail::mesh_name(a) + " -> " + bm::detail::mesh_name(a) +
           "); matches made on proxies go through lift_matches first"},
  };
  for (const Case& c : cases) {
    INFO(std::string(c.what));
    CHECK(c.result.status().code() == (c.error.find("out of range") != std::string::npos
                                           ? bm::Error::index_out_of_range
                                           : bm::Error::invalid_argument));
    CHECK(c.result.status().message() == c.error);
  }
  // Valid but hopeless: B made of lone vertices, one per landmark, which reach nothing. A map
  // comes back all the same, flagged, with every vertex unmatched.
  mesh_io::MeshData lonely = shapes::jittered(shapes::blob(3), 0.004, 1);
  std::vector<bm::Match<double, std::uint32_t>> far;
  for (std::size_t i = 0; i < 10; ++i) {
    far.push_back({(*matches)[i].a, static_cast<std::uint32_t>(lonely.vertex_count())});
    lonely.positions.insert(lonely.positions.end(), {5.0 + static_cast<double>(i), 0.0, 0.0});
  }
  const MeshD apart_b = build_ok(lonely);
  auto apart = bm::dense_correspondence(a, apart_b, Matches(far, a.id(), apart_b.id()));
  REQUIRE(apart.ok());
  CHECK(apart->low_confidence);
  CHECK(std::all_of(apart->image.begin(), apart->image.end(),
                    [](std::uint32_t v) { return v == bm::no_vertex<std::uint32_t>; }));
}

TEST_CASE("proxy catalogue: matches that cannot be lifted to the full meshes are errors") {
  using Matches = bm::Matches<double, std::uint32_t>;
  using Proxy = bm::Proxy<double, std::uint32_t>;
  const MeshD full = build_ok(shapes::icosphere(2));  // 162 vertices
  // A proxy of 12 vertices standing for full vertices 0, 10, ..., 110.
  const MeshD coarse = build_ok(shapes::icosphere(0));
  std::vector<std::uint32_t> every_tenth(12);
  for (std::uint32_t v = 0; v < 12; ++v) every_tenth[v] = 10 * v;
  const Proxy proxy{coarse, every_tenth}, short_list{coarse, {0, 10, 20}},
      beyond{coarse, {0, 1, 500, 3, 4, 5, 6, 7, 8, 9, 10, 11}};
  const Matches inside({{1, 2, 3, 0, 1, 4, 0.5}}, coarse.id(), coarse.id()),
      past({{1, 2}, {17, 0}}, coarse.id(), coarse.id()),
      past_b({{0, 15}}, coarse.id(), coarse.id()), stand({{2, 0}}, coarse.id(), coarse.id()),
      of_full({{1, 2}}, full.id(), full.id());
  struct Case {
    const char* what;
    bm::Result<Matches> result;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"a vertex of A beyond its proxy", bm::lift_matches(past, proxy, full, proxy, full),
       "match 1: vertex 17 of A is not a vertex of its proxy (12 vertices)"},
      {"a vertex of B beyond its proxy", bm::lift_matches(past_b, proxy, full, proxy, full),
       "match 0: vertex 15 of B is not a vertex of its proxy (12 vertices)"},
      {"a full vertex out of range", bm::lift_matches(stand, beyond, full, proxy, full),
       "match 0: proxy vertex 2 of A stands for vertex 500, which is out of range: the full mesh "
       "has 162 vertices"},
      {"a list shorter than the proxy", bm::lift_matches(inside, short_list, full, proxy, full),
       "the proxy of A has 12 vertices and 3 entries of full_vertex; one each"},
      {"matches of other meshes than the proxies",
       bm::lift_matches(of_full, proxy, full, proxy, full),
       "the matches are of other meshes (mesh " + bm::detail::hex(full.id()) + " -> mesh " +
           bm::detail::hex(full.id()) + ") than the ones given (" + bm::detail::mesh_name(coarse) +
           " -> " + bm::detail::mesh_name(coarse) +
           "); matches made on proxies go through lift_matches first"},
  };
  for (const Case& c : cases) {
    INFO(std::string(c.what));
    CHECK(c.result.status().message() == c.error);
  }
  // In range, the vertices are lifted and the rest of each match kept.
  auto lifted = bm::lift_matches(inside, proxy, full, proxy, full);
  REQUIRE(lifted.ok());
  REQUIRE(lifted->size() == 1);
  CHECK(lifted->at(0).a == 10);
  CHECK(lifted->at(0).b == 20);
  CHECK(lifted->mesh_a == full.id());
  CHECK(lifted->mesh_b == full.id());
  CHECK(lifted->at(0).votes == 3);
  CHECK(lifted->at(0).feature_b == 4);
  CHECK(lifted->at(0).score == doctest::Approx(0.5));
}

TEST_CASE("geodesic-map catalogue: every bad GeodesicMapOptions gets its own error") {
  const MeshD mesh = build_ok(shapes::icosphere(2));
  auto fields = bm::farthest_point_fields(mesh, 4);
  REQUIRE(fields.ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    bm::GeodesicMapOptions options;
    const char* error;
  };
  const std::vector<Case> cases = {
      {{0.0, 20, 0.0}, "scale must be finite and > 0, got 0"},
      {{nan, 20, 0.0}, "scale must be finite and > 0, got nan"},
      {{inf, 20, 0.0}, "scale must be finite and > 0, got inf"},
      {{0.6, 0, 0.0}, "bins must be between 1 and 1048576, got 0"},
      {{0.6, 20, -1.0}, "radius_reference must be finite and >= 0, got -1"},
      {{0.6, 20, inf}, "radius_reference must be finite and >= 0, got inf"},
  };
  for (const Case& c : cases) {
    INFO(std::string(c.error));
    auto maps = bm::geodesic_maps(mesh, *fields, c.options);
    CHECK(maps.status().code() == bm::Error::invalid_argument);
    CHECK(maps.status().message() == c.error);
  }
  // The defaults are valid: 0.6 of the largest distance, 20 bins.
  auto maps = bm::geodesic_maps(mesh, *fields);
  REQUIRE(maps.ok());
  CHECK(maps->values_per_map() == 20);
}

TEST_CASE("contract catalogue: arguments that do not belong together are refused by name") {
  const mesh_io::MeshData blob = shapes::jittered(shapes::blob(2), 0.004, 5);
  const MeshD mesh = build_ok(blob);
  const MeshD small = build_ok(shapes::icosphere(1));
  // The same connectivity, re-posed: the normal case for poses, and another mesh all the same.
  mesh_io::MeshData moved = blob;
  for (std::size_t i = 0; i < moved.positions.size(); i += 3) moved.positions[i] *= 1.5;
  const MeshD reposed = build_ok(moved);
  REQUIRE(reposed.vertex_count() == mesh.vertex_count());
  auto fields = bm::farthest_point_fields(mesh, 6);
  auto small_fields = bm::farthest_point_fields(small, 4);
  REQUIRE((fields.ok() && small_fields.ok()));
  auto other_mesh = [](const MeshD& made_on, const MeshD& given) {
    return " were computed on another mesh (mesh " + bm::detail::hex(made_on.id()) + ", " +
           std::to_string(made_on.vertex_count()) + " vertices) than the one given (mesh " +
           bm::detail::hex(given.id()) + ", " + std::to_string(given.vertex_count()) + " vertices)";
  };
  SUBCASE("fields of another mesh") {
    CHECK(bm::geodesic_maps(small, *fields).status().message() ==
          "the fields" + other_mesh(mesh, small));
    CHECK(bm::bilateral_maps(reposed, *fields).status().message() ==
          "the fields" + other_mesh(mesh, reposed));
    CHECK(mesh.id() != reposed.id());
    CHECK(build_ok(blob).id() == mesh.id());  // the id is the content's, not the build's
  }
  SUBCASE("fields a caller filled wrongly") {
    auto cut = *fields;
    cut.vertex_distance.pop_back();
    CHECK(bm::bilateral_maps(mesh, cut).status().message() ==
          "the fields are not whole: 6 sources need 6 x 162 vertex distances and predecessors and "
          "6 x 320 face distances; they have 971, 972 and 1920");
    auto negative = *fields;
    negative.vertex_distance[170] = -1;
    CHECK(bm::bilateral_maps(mesh, negative).status().message() ==
          "the fields: field 1 at vertex 8 has distance -1 and predecessor " +
              std::to_string(negative.predecessor[170]) +
              " (distances are >= 0 or +inf, predecessors vertices)");
    auto beyond = *fields;
    beyond.sources[2] = 9999;
    CHECK(bm::bilateral_maps(mesh, beyond).status().message() ==
          "the fields: source 2 is vertex 9999, but the mesh has 162 vertices");
    // A predecessor cycle: the path walk stops and says so, instead of looping forever.
    auto cycle = *fields;
    const std::uint32_t q = cycle.sources[1];
    const bm::Id parent = cycle.predecessor[q];
    cycle.predecessor[parent] = q;
    CHECK(cycle.path(0, q).status().message() ==
          "the predecessors of field 0 are not a tree: the walk back from vertex " +
              std::to_string(q) + " does not reach the source");
    CHECK(bm::bilateral_maps(mesh, cycle).status().message() ==
          "the fields: the predecessors of field 0 are not a tree (a walk back does not reach "
          "source 0)");
    CHECK(fields->path(9, 0u).status().message() == "field 9 is out of range: there are 6 fields");
    CHECK(fields->path(0, 500u).status().message() ==
          "target vertex 500 is out of range: the fields have 162 vertices");
  }
  auto maps_on = [](const MeshD& on, auto change) {
    bm::MapOptions options;
    change(options);
    auto f = bm::farthest_point_fields(on, 6);
    auto made = bm::bilateral_maps(on, *f, options);
    REQUIRE(made.ok());
    return std::move(*made);
  };
  auto maps_with = [&](auto change) { return maps_on(mesh, change); };
  const auto path = maps_with([](bm::MapOptions&) {});
  SUBCASE("map sets made differently") {
    const auto fuzzy = maps_with([](bm::MapOptions& o) { o.region = bm::Region::fuzzy; });
    const auto wide = maps_with([](bm::MapOptions& o) { o.theta = 0.5; });
    bm::BuildOptions strips;
    strips.graph = bm::Graph::strips;
    const auto on_strips = maps_on(build_ok(blob, strips), [](bm::MapOptions&) {});
    CHECK(bm::vote_correspondence(path, fuzzy).status().message() ==
          "the map sets were made differently: regions path and fuzzy");
    CHECK(bm::vote_correspondence(path, wide).status().message() ==
          "the map sets were made differently: theta 0.3 and 0.5");
    CHECK(bm::vote_correspondence(path, on_strips).status().message() ==
          "the map sets were made differently: graphs edges and strips");
    CHECK(bm::set_distance(path, wide).status().message() ==
          "the signatures were made differently: theta 0.3 and 0.5");
    CHECK(bm::partial_distance(path, wide).status().message() ==
          "the query and the shape were made differently: theta 0.3 and 0.5");
    auto geodesic = bm::geodesic_maps(mesh, *fields);
    REQUIRE(geodesic.ok());
    CHECK(bm::vote_correspondence(*geodesic, *geodesic).status().message() ==
          "voting needs bilateral (pairwise) map sets");
    auto other_scale = bm::geodesic_maps(mesh, *fields, bm::GeodesicMapOptions{0.4});
    CHECK(bm::nearest_correspondence(*geodesic, *other_scale).status().message() ==
          "the map sets were made differently: scales 0.6 and 0.4");
    bm::Collection<double, std::uint32_t> held(bm::SignatureRecipe{6, {}, bm::Graph::edges, 3},
                                               bm::RankingOptions::hub_aware());
    CHECK(held.add(wide, "wide").message() ==
          "signature 'wide' and the collection were made differently: theta 0.5 and 0.3");
    CHECK(held.add(on_strips, "strips").message() ==
          "signature 'strips' and the collection were made differently: graphs strips and edges");
    auto fewer = bm::retrieval_signature(mesh, 4);
    CHECK(held.add(*fewer, "fewer").message() ==
          "signature 'fewer' has 4 points; the collection's recipe has 6");
    REQUIRE(held.add(path, "path").ok());
    CHECK(
        held.rank(fuzzy).status().message() ==
        "the query and the collection's signatures were made differently: regions fuzzy and path");
    // Building in blocks: the same checks on insert, blocks of members it has, distances between
    // two of its members.
    CHECK(held.insert(*fewer, "fewer").message() ==
          "signature 'fewer' has 4 points; the collection's recipe has 6");
    CHECK(held.distances(1, 3).status().message() ==
          "members 1 to 3 are not a block of a collection of 1");
    CHECK(held.distances(1, 0).status().message() ==
          "members 1 to 0 are not a block of a collection of 1");
    CHECK(held.offer({{0, 1, 0.5}}).message() ==
          "distance 0 (members 0 and 1, 0.5) is not one of a collection of 1: two members, a "
          "distance >= 0; nothing was offered");
    REQUIRE(held.insert(path, "again").ok());
    CHECK(held.offer({{1, 0, 0.5}, {1, 0, std::nan("")}}).message() ==
          "distance 1 (members 1 and 0, nan) is not one of a collection of 2: two members, a "
          "distance >= 0; nothing was offered");
    CHECK(held.offer({{1, 0, -1.0}}).message() ==
          "distance 0 (members 1 and 0, -1) is not one of a collection of 2: two members, a "
          "distance >= 0; nothing was offered");
  }
  SUBCASE("map sets a caller filled wrongly") {
    auto short_values = path;
    short_values.values.pop_back();
    CHECK(bm::vote_correspondence(short_values, path).status().message() ==
          "the maps of A are not whole: 6 points need 30 maps of 20 values; they have 30 states "
          "and 599 values");
    auto nan_value = path;
    nan_value.values[45] = std::numeric_limits<double>::quiet_NaN();
    CHECK(bm::vote_correspondence(path, nan_value).status().message() ==
          "the maps of B: value 5 of map 2 is nan (values are finite and >= 0)");
    CHECK(bm::save_signature(nan_value).status().message() ==
          "the signature: value 5 of map 2 is nan (values are finite and >= 0)");
    auto short_bordered = path;
    short_bordered.bordered.resize(3);
    CHECK(bm::vote_correspondence(short_bordered, path).status().message() ==
          "the maps of A have 3 entries of bordered for 30 maps; none or one each");
    auto long_open = path;
    long_open.open_bins.push_back(1);
    CHECK(bm::partial_distance(path, long_open).status().message() ==
          "the shape have " + std::to_string(long_open.open_bins.size()) +
              " entries of open_bins for 30 maps of " + std::to_string(path.recipe.layout.bins) +
              " bins; none or one per bin");
  }
  SUBCASE("checked accessors: paths, face values") {
    bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
    REQUIRE(solver.run(0u).ok());
    CHECK(solver.path_to(1000u).status().message() ==
          "target vertex 1000 is out of range: the mesh has 162 vertices");
    CHECK(solver.distance(1000u).status().message() ==
          "the vertex 1000 is out of range: the mesh has 162 vertices");
    REQUIRE(solver.path_to(5u).ok());
    CHECK(solver.path_to(5u)->front() == 0u);
    CHECK(bm::face_values(mesh, std::vector<double>(3, 0.0)).status().message() ==
          "the vertex field has 3 values, but the mesh has 162 vertices");
  }
  SUBCASE("face properties are weights, >= 0, and survive the signature files") {
    std::vector<double> signed_values(mesh.report().input_faces, 1.0);
    signed_values[7] = -0.5;
    CHECK(bm::face_property_from_faces(mesh, signed_values.data(), signed_values.size())
              .status()
              .message() ==
          "the face property of face 7 is -0.5: a property is a weight, finite "
          "and >= 0");
    std::vector<double> raw(mesh.face_count(), 1.0);
    raw[3] = -2;
    CHECK(bm::bilateral_maps(mesh, *fields, {}, &raw).status().message() ==
          "the face property of face 3 is -2: a property is a weight, finite and >= 0");
    raw[3] = 4;  // a valid weight: the maps it makes round-trip through a signature file
    auto weighted = bm::bilateral_maps(mesh, *fields, {}, &raw);
    REQUIRE(weighted.ok());
    CHECK(weighted->recipe.face_property);
    auto bytes = bm::save_signature(*weighted);
    REQUIRE(bytes.ok());
    auto back = bm::load_signature<double, std::uint32_t>(bytes->data(), bytes->size());
    REQUIRE(back.ok());
    CHECK(back->values == weighted->values);
    CHECK(back->recipe.face_property);
    CHECK(bm::vote_correspondence(*back, path).status().message() ==
          "the map sets were made differently: properties a face property and area");
  }
  SUBCASE("sizes the scalar type cannot hold") {
    auto huge = build<float>(mesh_of({0, 0, 0, 1e20, 0, 0, 0, 1e20, 0}, {0, 1, 2}));
    CHECK(huge.status().code() == bm::Error::too_large);
    CHECK(huge.status().message() ==
          "the mesh's total area 5e+39 overflows the scalar type (largest 3.40282347e+38): scale "
          "the coordinates down, or build with double");
    CHECK(build<double>(mesh_of({0, 0, 0, 1e20, 0, 0, 0, 1e20, 0}, {0, 1, 2})).ok());
  }
  SUBCASE("a Result read as a temporary gives its value, moved") {
    const std::vector<std::uint32_t> idx(blob.triangles.begin(), blob.triangles.end());
    const MeshD& bound = *MeshD::build_strided(blob.positions.data(), blob.vertex_count(), 24,
                                               idx.data(), idx.size());  // lives as long as bound
    CHECK(bound.vertex_count() == mesh.vertex_count());
    MeshD moved_out = *MeshD::build_strided(blob.positions.data(), blob.vertex_count(), 24,
                                            idx.data(), idx.size());
    CHECK(moved_out.id() == mesh.id());
    bm::Result<std::unique_ptr<int>> boxed(std::make_unique<int>(7));
    std::unique_ptr<int> taken = *std::move(boxed);  // move-only values move out
    CHECK(*taken == 7);
    bm::Result<int> failed(bm::Status(bm::Error::invalid_argument, "no"));
    CHECK(failed.value_or(3) == 3);
    CHECK(bm::Result<int>(5).value_or(3) == 5);
  }
}

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
TEST_CASE("what a progress callback throws reaches the caller, whatever the thread count") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::blob(2), 0.004, 5));
  auto fields = bm::farthest_point_fields(mesh, 8);
  REQUIRE(fields.ok());
  for (unsigned threads : {1u, 2u, 4u}) {
    bm::Execution batch;
    batch.threads = threads;
    // The first report throws, while the other workers are still busy.
    batch.progress = [](std::size_t, std::size_t) -> bool {
      throw std::runtime_error("stop here");
    };
    CHECK_THROWS_WITH_AS((void)bm::bilateral_maps(mesh, *fields, {}, nullptr, batch), "stop here",
                         std::runtime_error);
    CHECK_THROWS_WITH_AS((void)bm::geodesic_fields(mesh, fields->sources, batch), "stop here",
                         std::runtime_error);
    CHECK_THROWS_WITH_AS((void)bm::farthest_point_fields(mesh, 8, {}, batch), "stop here",
                         std::runtime_error);
    // A worker's own failure (here: more threads than features, which once overran the
    // per-worker scratch) is an answer, not a crash.
    bm::Execution many;
    many.threads = 16;
    auto few = bm::farthest_point_fields(mesh, 4);
    CHECK(bm::bilateral_maps(mesh, *few, {}, nullptr, many).ok());
  }
}
#endif

TEST_CASE("consistent catalogue: bad options and maps that do not belong to their fields") {
  const MeshD a = build_ok(shapes::jittered(shapes::blob(2), 0.004, 5));
  const MeshD b = build_ok(shapes::jittered(shapes::blob(2), 0.01, 6));
  auto fa = bm::farthest_point_fields(a, 8), fb = bm::farthest_point_fields(b, 8);
  auto few = bm::farthest_point_fields(a, 6);
  REQUIRE((fa.ok() && fb.ok() && few.ok()));
  auto ma = bm::bilateral_maps(a, *fa, bm::MapOptions::oriented());
  auto mb = bm::bilateral_maps(b, *fb, bm::MapOptions::oriented());
  auto paper = bm::bilateral_maps(b, *fb);
  REQUIRE((ma.ok() && mb.ok() && paper.ok()));
  REQUIRE(bm::consistent_correspondence(*ma, *fa, *mb, *fb).ok());
  auto with = [](auto change) {
    bm::ConsistentOptions options;
    change(options);
    return options;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    bm::ConsistentOptions options;
    const char* error;
  };
  const std::vector<Case> option_cases = {
      {"no candidates", with([](auto& o) { o.candidates = 0; }),
       "candidates must be between 1 and 64, got 0"},
      {"too many candidates", with([](auto& o) { o.candidates = 65; }),
       "candidates must be between 1 and 64, got 65"},
      {"negative alpha", with([](auto& o) { o.alpha = -1; }),
       "alpha must be finite and >= 0, got -1"},
      {"alpha nan", with([&](auto& o) { o.alpha = nan; }),
       "alpha must be finite and >= 0, got nan"},
      {"discretise above 1", with([](auto& o) { o.discretise = 2; }),
       "discretise must be in [0, 1], got 2"},
      {"keep below 0", with([](auto& o) { o.keep = -0.1; }), "keep must be in [0, 1], got -0.1"},
      {"rounds", with([](auto& o) { o.rounds = 1001; }), "rounds must be at most 1000, got 1001"},
      {"neighbours", with([](auto& o) { o.neighbours = 2000; }),
       "neighbours must be at most 1024, got 2000"},
  };
  for (const Case& c : option_cases) {
    INFO(c.what);
    auto r = bm::consistent_correspondence(*ma, *fa, *mb, *fb, c.options);
    CHECK(r.status().code() == bm::Error::invalid_argument);
    CHECK(r.status().message() == c.error);
  }
  struct Mismatch {
    const char* what;
    bm::Status status;
    std::string error;
  };
  auto fields_damaged = *fa;
  fields_damaged.face_distance.pop_back();
  const std::vector<Mismatch> mismatches = {
      {"fields of the other shape", bm::consistent_correspondence(*ma, *fb, *mb, *fb).status(),
       "the maps and the fields of A were made on different meshes (mesh " +
           bm::detail::hex(a.id()) + " and mesh " + bm::detail::hex(b.id()) + ")"},
      {"fields of other points", bm::consistent_correspondence(*ma, *few, *mb, *fb).status(),
       "the maps of A are of other points than its fields (8 and 6 points)"},
      {"maps of another recipe", bm::consistent_correspondence(*ma, *fa, *paper, *fb).status(),
       "the map sets were made differently: layouts 20 x 2 x 2 and 20 x 1 x 1 (bins along x sides "
       "x across)"},
      {"fields not whole", bm::consistent_correspondence(*ma, fields_damaged, *mb, *fb).status(),
       "the fields of A are not whole: 8 sources need 8 x 162 vertex distances and predecessors "
       "and 8 x 320 face distances; they have 1296, 1296 and 2559"},
  };
  for (const Mismatch& m : mismatches) {
    INFO(m.what);
    CHECK(m.status.code() == bm::Error::invalid_argument);
    CHECK(m.status.message() == m.error);
  }
}

TEST_CASE("match catalogue: options and proxies the one call refuses, by name") {
  const mesh_io::MeshData blob = test_blob();
  const MeshD a = build_ok(blob), b = build_ok(shapes::jittered(shapes::blob(3), 0.004, 2));
  using Proxy = bm::Proxy<double, std::uint32_t>;
  auto with = [](auto change) {
    bm::MatchOptions options;
    change(options);
    return options;
  };
  std::vector<std::uint32_t> all(a.vertex_count());
  for (std::uint32_t v = 0; v < all.size(); ++v) all[v] = v;
  const Proxy own{a, all}, short_list{a, {0, 1, 2}};
  REQUIRE(b.total_area() < a.total_area());  // B is sampled first (MatchOptions::alike)
  struct Case {
    const char* what;
    bm::Status status;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"one sample", bm::match(a, b, with([](auto& o) { o.samples = 1; })).status(),
       "samples must be at least 2 (a bilateral map has two points), got 1"},
      {"min_component 2",
       bm::match(a, b, with([](auto& o) { o.sampling.min_component = 2; })).status(),
       "min_component must be in [0, 1], got 2"},
      {"a negative spacing",
       bm::match(a, b, with([](auto& o) { o.sampling.spacing = -1; })).status(),
       "spacing must be a finite distance >= 0, got -1"},
      {"a proxy list shorter than its mesh", bm::match(a, b, short_list, own, {}).status(),
       "the proxy of A has " + std::to_string(a.vertex_count()) +
           " vertices and 3 entries of full_vertex; one each"},
      {"an empty proxy", bm::match(a, b, Proxy{}, own, {}).status(),
       "the proxy of A is empty (a Mesh default-constructed or moved from): make it with "
       "Mesh::build"},
      {"a consistent option",
       bm::match(a, b, with([](auto& o) { o.consistent.candidates = 0; })).status(),
       "candidates must be between 1 and 64, got 0"},
      {"a spectral option", bm::match(a, b, with([](auto& o) { o.spectral.count = 0; })).status(),
       "count must be between 1 and 4096, got 0"},
      {"no candidate", bm::match(a, b, with([](auto& o) { o.candidates = 0; })).status(),
       "candidates must be between 1 and 8, got 0"},
      {"a refine option",
       bm::match(a, b, with([](auto& o) { o.refine_options.step = 0; })).status(),
       "the spectral sizes must satisfy 1 <= first <= last and step >= 1, got first 20, last "
       "100, step 0"},
  };
  for (const Case& c : cases) {
    INFO(std::string(c.what));
    CHECK_FALSE(c.status.ok());
    CHECK(c.status.message() == c.error);
  }
}
