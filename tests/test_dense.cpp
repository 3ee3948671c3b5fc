// Dense correspondence: re-posed, partial, mirrored and scaled copies with exact ground truth.

#include "figure.hpp"
#include "partial.hpp"
#include "proxy.hpp"
#include "helpers.hpp"

namespace {

using Dense = bm::DenseCorrespondence<double, std::uint32_t>;

struct Described {
  MeshD mesh;
  bm::GeodesicFields<double, std::uint32_t> fields;
  bm::MapSet<double, std::uint32_t> maps;
};

Described describe(const mesh_io::MeshData& data,
                   const bm::MapOptions& layout = bm::MapOptions::oriented()) {
  Described d{build_ok(data), {}, {}};
  auto fields = bm::farthest_point_fields(d.mesh, 30);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(d.mesh, *fields, layout);
  REQUIRE(maps.ok());
  d.fields = std::move(*fields);
  d.maps = std::move(*maps);
  return d;
}

// Consistent matches of oriented maps (voting of the paper's maps, mirror-blind, when the
// layout says so), then the dense map.
Dense dense(const Described& a, const Described& b, const bm::DenseOptions& options = {}) {
  auto matches = a.maps.recipe.layout.sides == 2
                     ? bm::consistent_correspondence(a.maps, a.fields, b.maps, b.fields)
                     : bm::vote_correspondence(a.maps, b.maps);
  REQUIRE(matches.ok());
  auto map = bm::dense_correspondence(a.mesh, b.mesh, *matches, options);
  REQUIRE_MESSAGE(map.ok(), map.status().message());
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
    sum += solver.distance_id(map.image[v]) / std::sqrt(b.total_area());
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
  const Described posed =
      describe(transformed(figure::pose(rest, {-0.9, 0.6, 0.45, -0.35}), 3.0, false));
  const Dense map = dense(a, posed);
  CHECK(map.scale ==
        doctest::Approx(3.0).epsilon(0.05));  // the shapes' scale, found from the landmarks
  CHECK(map.landmarks.size() >= 3);
  const double error =
      mean_error(map, posed.mesh, [](std::size_t v) { return static_cast<std::uint32_t>(v); });
  CHECK(error < 0.03);
  for (double c : map.confidence) CHECK((c >= 0 && c <= 1));
  CHECK_FALSE(map.low_confidence);
  CHECK(map.agreed >= 3);
  CHECK(map.agreed <= map.offered);
}

TEST_CASE("a left-right symmetric figure re-posed maps with no mirrored region") {
  // The figure is symmetric about x = 0: a mirrored half would turn its faces over on B (a
  // share near 0.5; the whole mirror reads above 0.9, as the mirror test below checks). What
  // is left, about 0.1, is limbs twisted about their axes, where the landmarks along a limb
  // cannot tell a point from its mirror across the limb (0 with true landmarks every few
  // edges: the measure itself is not noise).
  const mesh_io::MeshData rest = figure::make(0.09);
  const Described a = describe(rest), b = describe(figure::pose(rest, {0.7, -0.5, 0.3, 0.4}));
  const Dense map = dense(a, b);
  CHECK(map.turned_over < 0.15);
  CHECK_FALSE(map.low_confidence);
  CHECK(mean_error(map, b.mesh, [](std::size_t v) { return static_cast<std::uint32_t>(v); }) <
        0.03);
}

TEST_CASE("the local search agrees with the exact search where both run") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const Described a = describe(rest), b = describe(figure::pose(rest, {-0.6, 0.4, 0.3, -0.2}));
  auto matches = bm::consistent_correspondence(a.maps, a.fields, b.maps, b.fields);
  REQUIRE(matches.ok());
  bm::DenseOptions local, exact;
  local.rounds = exact.rounds = 0;  // the same landmarks for both
  exact.search = bm::Search::exact;
  auto walk = bm::dense_correspondence(a.mesh, b.mesh, *matches, local);
  auto scan = bm::dense_correspondence(a.mesh, b.mesh, *matches, exact);
  REQUIRE((walk.ok() && scan.ok()));
  REQUIRE(walk->landmarks == scan->landmarks);
  std::size_t same = 0;
  for (std::size_t v = 0; v < walk->image.size(); ++v) same += walk->image[v] == scan->image[v];
  INFO(same << " of " << walk->image.size() << " vertices on the same image");
  CHECK(static_cast<double>(same) >= 0.97 * static_cast<double>(walk->image.size()));
  // Where the two differ, the walk's image is no worse than a neighbour of the exact one.
  auto truth = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
  CHECK(mean_error(*walk, b.mesh, truth) <= mean_error(*scan, b.mesh, truth) + 0.005);
}

TEST_CASE("landmarks that disagree give a map flagged low confidence, not an error") {
  // Two matches only, one of them wrong: nothing can agree, and the map is still returned.
  const mesh_io::MeshData rest = figure::make(0.12);
  const Described a = describe(rest), b = describe(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  const bm::Matches<double, std::uint32_t> two({{0, 0}, {5, 400}}, a.mesh.id(), b.mesh.id());
  auto map = bm::dense_correspondence(a.mesh, b.mesh, two);
  REQUIRE(map.ok());
  CHECK(map->low_confidence);
  CHECK(map->agreed == 0);
  CHECK(map->offered == 2);
  CHECK(map->image.size() == a.mesh.vertex_count());
}

TEST_CASE("dense correspondence maps a partial copy onto the whole") {
  const mesh_io::MeshData rest = figure::make(0.09);
  const partial::Partial cut = partial::cut_by_plane(rest, 0.3);
  const Described a = describe(cut.mesh), b = describe(rest);
  const Dense map = dense(a, b);
  const double error =
      mean_error(map, b.mesh, [&](std::size_t v) { return cut.original_vertex[v]; });
  CHECK(error < 0.05);
}

// DenseOptions::fill_part: a part of B has a counterpart everywhere, so a vertex the landmarks
// place badly keeps its image (confidence 0); the whole mapped onto a part leaves the surface
// the part lacks unmatched.
TEST_CASE(
    "on a part of B every vertex is mapped; the whole onto a part leaves the rest unmatched") {
  const mesh_io::MeshData rest = figure::make(0.09);
  const partial::Partial cut = partial::cut_by_plane(rest, 0.3);
  const Described part = describe(cut.mesh), whole = describe(rest);
  bm::DenseOptions strict;
  strict.unmatched = 0.02;  // most vertices above it
  const Dense filled = dense(part, whole, strict);
  strict.fill_part = false;
  const Dense left = dense(part, whole, strict);
  std::size_t zero = 0;
  for (std::size_t v = 0; v < filled.image.size(); ++v) {
    REQUIRE(filled.image[v] != Dense::unmatched);
    if (left.image[v] != Dense::unmatched) {
      CHECK(filled.image[v] == left.image[v]);
      CHECK(filled.confidence[v] == left.confidence[v]);
    } else {
      CHECK(filled.confidence[v] == 0);
      ++zero;
    }
  }
  INFO(zero << " of " << filled.image.size() << " vertices above `unmatched`");
  CHECK(zero > filled.image.size() / 10);
  const double error =
      mean_error(filled, whole.mesh, [&](std::size_t v) { return cut.original_vertex[v]; });
  CHECK(error < 0.08);
  // The whole onto the part: A is the larger, so a vertex above `unmatched` may be one the part
  // lacks, and is left unmatched as without the option (52 of the 473 vertices the cut removed,
  // none of the rest, when this was written).
  const Dense onto_part = dense(whole, part);
  bm::DenseOptions unfilled;
  unfilled.fill_part = false;
  const Dense onto_part_unfilled = dense(whole, part, unfilled);
  CHECK(onto_part.image == onto_part_unfilled.image);
  std::vector<char> kept(rest.vertex_count(), 0);
  for (const auto v : cut.original_vertex) kept[v] = 1;
  std::size_t removed_unmatched = 0;
  for (std::size_t v = 0; v < onto_part.image.size(); ++v)
    removed_unmatched += !kept[v] && onto_part.image[v] == Dense::unmatched;
  CHECK(removed_unmatched > 0);
}

TEST_CASE("matches of coarse proxies, lifted, give the dense map of the full meshes") {
  // The full meshes are the figure and a re-posed copy, each subdivided once (every triangle
  // into four; the original vertices first, so proxy vertex v stands for full vertex v, and
  // the two subdivisions make the same midpoints: vertex v of one is vertex v of the other).
  const mesh_io::MeshData rest = figure::make(0.09);
  const mesh_io::MeshData posed = figure::pose(rest, {-0.9, 0.6, 0.45, -0.35});
  const Described coarse_a = describe(rest), coarse_b = describe(posed);
  const MeshD full_a = build_ok(shapes::subdivide(rest)),
              full_b = build_ok(shapes::subdivide(posed));
  REQUIRE(full_a.vertex_count() > 3 * rest.vertex_count());
  const std::vector<std::uint32_t> full_vertex = proxy::identity(rest.vertex_count());
  const bm::Proxy<double, std::uint32_t> proxy_a{coarse_a.mesh, full_vertex},
      proxy_b{coarse_b.mesh, full_vertex};
  auto matches =
      bm::consistent_correspondence(coarse_a.maps, coarse_a.fields, coarse_b.maps, coarse_b.fields);
  REQUIRE(matches.ok());
  auto lifted = bm::lift_matches(*matches, proxy_a, full_a, proxy_b, full_b);
  REQUIRE(lifted.ok());
  REQUIRE(lifted->size() == matches->size());
  auto map = bm::dense_correspondence(full_a, full_b, *lifted);
  REQUIRE(map.ok());
  REQUIRE(map->image.size() == full_a.vertex_count());
  CHECK_FALSE(map->low_confidence);
  CHECK(mean_error(*map, full_b, [](std::size_t v) { return static_cast<std::uint32_t>(v); }) <
        0.03);
  // With the proxies: the refinement rounds tried on the proxies, the full meshes running only
  // as many; as good a map.
  auto through = bm::dense_correspondence(full_a, full_b, proxy_a, proxy_b, *matches);
  REQUIRE(through.ok());
  REQUIRE(through->image.size() == full_a.vertex_count());
  CHECK_FALSE(through->low_confidence);
  CHECK(mean_error(*through, full_b, [](std::size_t v) { return static_cast<std::uint32_t>(v); }) <
        0.03);
  // Without proxies, the tools' dense map is dense_correspondence itself.
  auto direct = proxy::dense_map(full_a, full_b, nullptr, nullptr, *lifted, bm::DenseOptions{});
  REQUIRE(direct.ok());
  CHECK(direct->image == map->image);
}

TEST_CASE("a mirrored copy maps vertex i to i when the mirror is allowed") {
  // An asymmetric shape, so that the mirror is the only map that keeps distances; the paper's
  // maps, which cannot tell a shape from its mirror image (oriented maps of a mirror image
  // have their sides swapped, and would look for an orientation-keeping map).
  const mesh_io::MeshData lumpy = shapes::jittered(shapes::blob(3), 0.01, 3);
  const Described a = describe(lumpy, bm::MapOptions::paper());
  const Described mirrored = describe(transformed(lumpy, 1.0, true), bm::MapOptions::paper());
  bm::DenseOptions allowed;
  allowed.mirror = true;
  const Dense map = dense(a, mirrored, allowed);
  // Vertex v of the mirror image is the mirror of v: that is the true image.
  auto truth = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
  CHECK(mean_error(map, mirrored.mesh, truth) < 0.05);
  CHECK(map.turned_over > 0.9);  // the whole map turns over, as a mirror does
  CHECK_FALSE(map.low_confidence);
  // The landmarks turn the other way on the mirror image: all of them, none mixed in.
  for (const auto& mark : map.landmarks) CHECK(mark.first == mark.second);
  // Without the mirror allowed, the same matches give a map flagged as not to be trusted.
  auto matches = bm::vote_correspondence(a.maps, mirrored.maps);
  REQUIRE(matches.ok());
  auto refused = bm::dense_correspondence(a.mesh, mirrored.mesh, *matches);
  REQUIRE(refused.ok());
  CHECK(refused->low_confidence);
}

TEST_CASE("surface points: vertices of A inside faces of B land inside those faces") {
  // A is B with every face split at its centroid: a centroid's true place on B is its face,
  // at weights (1/3, 1/3, 1/3), one edge's length or so from any vertex of B.
  const mesh_io::MeshData coarse = figure::make(0.12);
  mesh_io::MeshData fine = coarse;
  fine.triangles.clear();
  for (std::size_t f = 0; f + 2 < coarse.triangles.size(); f += 3) {
    const std::uint32_t c = static_cast<std::uint32_t>(fine.vertex_count());
    for (std::size_t k = 0; k < 3; ++k) {
      double sum = 0;
      for (std::size_t corner = 0; corner < 3; ++corner)
        sum += coarse.positions[3 * coarse.triangles[f + corner] + k];
      fine.positions.push_back(sum / 3);
    }
    const std::uint32_t a = coarse.triangles[f], b = coarse.triangles[f + 1],
                        d = coarse.triangles[f + 2];
    fine.triangles.insert(fine.triangles.end(), {a, b, c, b, d, c, d, a, c});
  }
  const Described a = describe(fine), b = describe(coarse);
  auto matches = bm::consistent_correspondence(a.maps, a.fields, b.maps, b.fields);
  REQUIRE(matches.ok());
  bm::DenseOptions options;
  options.surface_points = true;
  auto map = bm::dense_correspondence(a.mesh, b.mesh, *matches, options);
  REQUIRE(map.ok());
  REQUIRE(map->face.size() == a.mesh.vertex_count());
  REQUIRE(map->barycentric.size() == a.mesh.vertex_count());
  double vertex_error = 0, surface_error = 0;
  std::size_t count = 0;
  for (std::size_t v = coarse.vertex_count(); v < fine.vertex_count(); ++v) {
    if (map->image[v] == Dense::unmatched) {
      CHECK(map->face[v] == Dense::no_face);
      continue;
    }
    REQUIRE(map->face[v] < b.mesh.face_count());
    const auto corners = b.mesh.face_vertices(map->face[v]);
    const auto& w = map->barycentric[v];
    CHECK(w[0] + w[1] + w[2] == doctest::Approx(1));
    CHECK((w[0] >= 0 && w[1] >= 0 && w[2] >= 0));
    CHECK((corners[0] == map->image[v] || corners[1] == map->image[v] ||
           corners[2] == map->image[v]));
    const auto truth = a.mesh.position(static_cast<std::uint32_t>(v));
    const auto at_vertex = b.mesh.position(map->image[v]);
    double point[3] = {0, 0, 0}, dv = 0, ds = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      for (std::size_t c = 0; c < 3; ++c) point[k] += w[c] * b.mesh.position(corners[c])[k];
      dv += (at_vertex[k] - truth[k]) * (at_vertex[k] - truth[k]);
      ds += (point[k] - truth[k]) * (point[k] - truth[k]);
    }
    vertex_error += std::sqrt(dv);
    surface_error += std::sqrt(ds);
    ++count;
  }
  REQUIRE(count > (fine.vertex_count() - coarse.vertex_count()) / 2);
  INFO("mean distance to the true point: vertex " << vertex_error / static_cast<double>(count)
                                                  << ", surface point "
                                                  << surface_error / static_cast<double>(count));
  CHECK(surface_error < 0.85 * vertex_error);  // measured: 0.023 against 0.037
  // Without the option, no surface points.
  auto plain = bm::dense_correspondence(a.mesh, b.mesh, *matches);
  REQUIRE(plain.ok());
  CHECK(plain->face.empty());
  CHECK(plain->image == map->image);
}

// Bad input: the dense catalogue in test_bad_inputs.cpp.
