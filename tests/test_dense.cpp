// Dense correspondence: re-posed, partial, mirrored and scaled copies with exact ground truth.

#include "../examples/figure.hpp"
#include "../examples/partial.hpp"
#include "helpers.hpp"

namespace {

using Dense = bm::DenseCorrespondence<double, std::uint32_t>;

struct Described {
  MeshD mesh;
  bm::GeodesicFields<double, std::uint32_t> fields;
  bm::MapSet<double, std::uint32_t> maps;
};

Described describe(const mesh_io::MeshData& data, const bm::DescriptorOptions& layout = bm::DescriptorOptions::oriented()) {
  Described d{build_ok(data), {}, {}};
  auto fields = bm::farthest_point_fields(d.mesh, 30);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(d.mesh, *fields, layout);
  REQUIRE(maps.ok());
  d.fields = std::move(*fields);
  d.maps = std::move(*maps);
  return d;
}

Dense dense(const Described& a, const Described& b) {
  auto matches = bm::vote_correspondence(a.maps, b.maps);
  REQUIRE(matches.ok());
  auto map = bm::dense_correspondence(a.mesh, a.fields, b.mesh, b.fields, *matches);
  REQUIRE(map.ok());
  REQUIRE(map->image.size() == a.mesh.vertex_count());
  return std::move(*map);
}

// The mean geodesic error on B over every 7th vertex of A, / sqrt(area of B), against the
// true image truth(v); unmatched vertices count as errors of 1.
template <class Truth>
double mean_error(const Dense& map, const MeshD& b, Truth truth) {
  double sum = 0;
  std::size_t count = 0;
  bm::GeodesicSolver<double, std::uint32_t> solver(b);
  for (std::size_t v = 0; v < map.image.size(); v += 7, ++count) {
    if (map.image[v] == Dense::unmatched) {
      sum += 1;
      continue;
    }
    REQUIRE(solver.run(truth(v)).ok());
    sum += solver.distance(map.image[v]) / std::sqrt(b.total_area());
  }
  return sum / static_cast<double>(count);
}

mesh_io::MeshData transformed(mesh_io::MeshData m, double scale, bool mirror) {
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const double x = m.positions[3 * v], y = m.positions[3 * v + 1], z = m.positions[3 * v + 2];
    // A rotation about z by 0.6 rad, then the scale, then (optionally) x -> -x.
    m.positions[3 * v] = scale * (std::cos(0.6) * x - std::sin(0.6) * y) * (mirror ? -1 : 1);
    m.positions[3 * v + 1] = scale * (std::sin(0.6) * x + std::cos(0.6) * y) + 5;
    m.positions[3 * v + 2] = scale * z;
  }
  return m;
}

}  // namespace

TEST_CASE("dense correspondence maps a re-posed copy almost exactly, at any scale") {
  const mesh_io::MeshData rest = figure::make(0.09);
  const Described a = describe(rest);
  const Described posed = describe(transformed(figure::pose(rest, {-0.9, 0.6, 0.45, -0.35}), 3.0, false));
  const Dense map = dense(a, posed);
  CHECK(map.scale == doctest::Approx(3.0).epsilon(0.05));  // the shapes' scale, found from the landmarks
  CHECK(map.landmarks.size() >= 3);
  const double error = mean_error(map, posed.mesh, [](std::size_t v) { return static_cast<std::uint32_t>(v); });
  CHECK(error < 0.03);
  for (double c : map.confidence) CHECK((c >= 0 && c <= 1));
}

TEST_CASE("dense correspondence maps a partial copy onto the whole") {
  const mesh_io::MeshData rest = figure::make(0.09);
  const partial::Partial cut = partial::cut_by_plane(rest, 0.3);
  const Described a = describe(cut.mesh), b = describe(rest);
  const Dense map = dense(a, b);
  const double error = mean_error(map, b.mesh, [&](std::size_t v) { return cut.original_vertex[v]; });
  CHECK(error < 0.05);
}

TEST_CASE("a mirrored copy is mapped through the mirror, not onto the same place") {
  // An asymmetric shape, so that the mirror is the only map that keeps distances; the paper's
  // maps, which cannot tell a shape from its mirror image (oriented maps of a mirror image
  // have their sides swapped, and would look for an orientation-keeping map).
  const mesh_io::MeshData lumpy = shapes::jittered(shapes::blob(3), 0.01, 3);
  const Described a = describe(lumpy, bm::DescriptorOptions::paper());
  const Described mirrored = describe(transformed(lumpy, 1.0, true), bm::DescriptorOptions::paper());
  const Dense map = dense(a, mirrored);
  // Vertex v of the mirror image is the mirror of v: that is the true image.
  auto truth = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
  CHECK(mean_error(map, mirrored.mesh, truth) < 0.05);
  // The landmarks turn the other way on the mirror image: all of them, none mixed in.
  for (const auto& mark : map.landmarks) CHECK(mark.first == mark.second);
}

TEST_CASE("dense correspondence refuses what it cannot map") {
  const Described a = describe(shapes::jittered(shapes::blob(3), 0.004, 1));
  const std::vector<bm::Match<double, std::uint32_t>> none;
  auto empty = bm::dense_correspondence(a.mesh, a.fields, a.mesh, a.fields, none);
  CHECK(empty.status().code() == bm::Error::invalid_argument);
  CHECK(empty.status().message() == "dense correspondence needs matches: the match list is empty");
  auto matches = bm::vote_correspondence(a.maps, a.maps);
  REQUIRE(matches.ok());
  bm::DenseOptions options;
  options.top = 0;
  CHECK(bm::dense_correspondence(a.mesh, a.fields, a.mesh, a.fields, *matches, options).status().message() ==
        "top must be in (0, 1], got 0");
  // Landmarks on B that no other landmark reaches: isolated vertices, one per feature.
  mesh_io::MeshData lonely = shapes::jittered(shapes::blob(3), 0.004, 1);
  std::vector<std::uint32_t> sources;
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    sources.push_back(static_cast<std::uint32_t>(lonely.vertex_count()));
    lonely.positions.insert(lonely.positions.end(), {5.0 + static_cast<double>(i), 0.0, 0.0});
  }
  const MeshD b = build_ok(lonely);
  auto far = bm::geodesic_fields(b, sources);
  REQUIRE(far.ok());
  auto split = bm::dense_correspondence(a.mesh, a.fields, b, *far, *matches);
  CHECK(split.status().code() == bm::Error::invalid_argument);
  CHECK(split.status().message().find("landmarks agree on distances and orientation (3 are needed)") != std::string::npos);
  auto other = bm::dense_correspondence(b, a.fields, a.mesh, a.fields, *matches);
  CHECK(other.status().message() == "the fields of A were computed on another mesh");
}
