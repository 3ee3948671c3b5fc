// The same mesh through every supported vertex, index and scalar type gives the same maps.

#include <array>
#include <memory>

#include "helpers.hpp"

namespace {

struct GlmLike {
  float x, y, z;
};
struct Subscripted {  // Eigen-style: operator[] with a signed index
  double v[3];
  double operator[](long i) const { return v[i]; }
};
struct Interleaved {
  float position[3];
  float normal[3];
  float uv[2];
};

const mesh_io::MeshData& types_shape() {
  static const mesh_io::MeshData data = shapes::jittered(shapes::blob(3), 0.004, 5);
  return data;
}

const std::vector<std::uint32_t> type_points = {0, 40, 200, 321};

// The paper's maps followed by the oriented ones.
template <class Scalar, class Index>
std::vector<Scalar> maps_of_type(const bm::Result<bm::Mesh<Scalar, Index>>& mesh) {
  REQUIRE_MESSAGE(mesh.ok(), mesh.status().message());
  std::vector<Index> p(type_points.begin(), type_points.end());
  auto fields = bm::geodesic_fields(*mesh, p);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(*mesh, *fields);
  auto oriented = bm::bilateral_maps(*mesh, *fields, bm::MapOptions::oriented());
  REQUIRE(maps.ok());
  REQUIRE(oriented.ok());
  std::vector<Scalar> out = maps->values;
  out.insert(out.end(), oriented->values.begin(), oriented->values.end());
  return out;
}

// The shape's coordinates rounded to float, so every vertex type carries the same numbers.
std::vector<float> float_positions() {
  return std::vector<float>(types_shape().positions.begin(), types_shape().positions.end());
}

}  // namespace

TEST_CASE("every vertex type gives identical maps") {
  const auto xyz = float_positions();
  const std::size_t n = xyz.size() / 3;
  const auto& tris = types_shape().triangles;
  const auto expected = maps_of_type(
      MeshD::build_strided(xyz.data(), n, 3 * sizeof(float), tris.data(), tris.size()));

  std::vector<GlmLike> glm(n);
  std::vector<std::array<float, 3>> arrays(n);
  std::vector<Subscripted> eigen(n);
  std::vector<Interleaved> interleaved(n);
  auto raw = std::make_unique<float[][3]>(n);
  for (std::size_t v = 0; v < n; ++v) {
    glm[v] = {xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
    arrays[v] = {xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
    eigen[v] = {{xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]}};
    interleaved[v] = {{xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]}, {0, 0, 1}, {0.5f, 0.5f}};
    for (int k = 0; k < 3; ++k) raw[v][k] = xyz[3 * v + static_cast<std::size_t>(k)];
  }
  CHECK(maps_of_type(MeshD::build(glm.data(), n, tris.data(), tris.size())) == expected);
  CHECK(maps_of_type(MeshD::build(arrays.data(), n, tris.data(), tris.size())) == expected);
  CHECK(maps_of_type(MeshD::build(eigen.data(), n, tris.data(), tris.size())) == expected);
  CHECK(maps_of_type(MeshD::build(raw.get(), n, tris.data(), tris.size())) == expected);
  CHECK(maps_of_type(MeshD::build_strided(interleaved[0].position, n, sizeof(Interleaved),
                                          tris.data(), tris.size())) == expected);
  auto accessor = [&](std::size_t v) {
    return std::array<double, 3>{xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
  };
  CHECK(maps_of_type(MeshD::build_from_accessor(n, accessor, tris.data(), tris.size())) ==
        expected);
}

TEST_CASE_TEMPLATE("every index type gives identical maps", Index, std::uint16_t, std::uint32_t,
                   std::int32_t, std::int64_t, std::size_t) {
  const auto& data = types_shape();
  const auto expected = maps_of_type(build<double, std::uint32_t>(data));
  CHECK(maps_of_type(build<double, Index>(data)) == expected);
}

TEST_CASE("float and double agree to single precision") {
  const auto& data = types_shape();
  const auto in_double = maps_of_type(build<double, std::uint32_t>(data));
  const auto in_float = maps_of_type(build<float, std::uint32_t>(data));
  REQUIRE(in_float.size() == in_double.size());
  double worst = 0;
  const std::size_t paper_values =
      12 * 20;  // 12 paper maps of 20 bins, then 12 oriented ones of 80
  for (std::size_t k = 0; k < in_float.size();) {
    const std::size_t size = k < paper_values ? 20 : 80;
    double d = 0;
    for (std::size_t b = 0; b < size; ++b)
      d += std::abs(static_cast<double>(in_float[k + b]) - in_double[k + b]);
    worst = std::max(worst, d);
    k += size;
  }
  CHECK(worst <
        1e-3);  // a face on a region, bin or side boundary may move; most maps agree to 1e-6
}
