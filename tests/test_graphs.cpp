// The graphs distances are measured on (BuildOptions::graph): the one-ring unfolded arcs
// against an independent implementation of their definition, and every graph against
// analytic geodesics on a flat jittered grid, a sphere and a cylinder. Each bound asserted
// here is one the edge graph fails.

#include <random>

#include "helpers.hpp"

namespace {

bm::BuildOptions graph_options(bm::Graph graph, std::size_t depth = 3) {
  bm::BuildOptions options;
  options.graph = graph;
  options.strip_depth = depth;
  return options;
}

// A flat grid, vertices jittered in the plane, each square split by a random diagonal.
mesh_io::MeshData flat_jittered_grid(int n, unsigned seed) {
  mesh_io::MeshData m = shapes::grid(n, n, 1.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  std::bernoulli_distribution flip(0.5);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    m.positions[3 * v] += jitter(rng);
    m.positions[3 * v + 1] += jitter(rng);
  }
  for (std::size_t f = 0; f < m.triangles.size(); f += 6) {
    if (!flip(rng)) continue;
    std::uint32_t* t = &m.triangles[f];  // (a, b, c), (a, c, d) -> (a, b, d), (b, c, d)
    const std::uint32_t a = t[0], b = t[1], c = t[2], d = t[5];
    const std::uint32_t split[6] = {a, b, d, b, c, d};
    std::copy(split, split + 6, t);
  }
  return m;
}

struct Errors {
  double mean = 0, max = 0, lowest = 0;  // relative errors (d - exact) / exact
};

template <class Exact>
Errors errors_of(const MeshD& mesh, std::uint32_t source, Exact&& exact) {
  auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{source});
  REQUIRE(d.ok());
  Errors e;
  std::size_t n = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const double x = exact(v);
    if (!(x > 1e-9)) continue;
    const double r = ((*d)[v] - x) / x;
    e.mean += r;
    e.max = std::max(e.max, r);
    e.lowest = std::min(e.lowest, r);
    ++n;
  }
  e.mean /= static_cast<double>(n);
  return e;
}

// The one-ring unfolded diagonals, straight from the definition (BuildOptions::graph): for
// each edge (a, b) with faces (a, b, c) and (b, a, d), a at the origin, b on +x, c above and d
// below; c-d joins when c'd' crosses the open segment (0, |ab|). Keyed by vertex pair.
std::map<std::pair<std::uint32_t, std::uint32_t>, double> one_ring_diagonals(const MeshD& mesh) {
  auto length = [&](std::uint32_t a, std::uint32_t b) {
    const auto p = mesh.position(a), q = mesh.position(b);
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t>
      opposite;  // directed edge -> third corner
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto t = mesh.face_vertices(f);
    for (std::size_t k = 0; k < 3; ++k) opposite[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> out;
  for (const auto& [edge, c] : opposite) {
    const auto [a, b] = edge;
    const auto other = opposite.find({b, a});
    if (a > b || other == opposite.end()) continue;
    const std::uint32_t d = other->second;
    const double ab = length(a, b);
    const double cx =
        (length(a, c) * length(a, c) - length(b, c) * length(b, c) + ab * ab) / (2 * ab);
    const double cy = std::sqrt(std::max(0.0, length(a, c) * length(a, c) - cx * cx));
    const double dx =
        (length(a, d) * length(a, d) - length(b, d) * length(b, d) + ab * ab) / (2 * ab);
    const double dy = -std::sqrt(std::max(0.0, length(a, d) * length(a, d) - dx * dx));
    const double x = cx + (dx - cx) * cy / (cy - dy);
    if (!(x > 0 && x < ab)) continue;
    const auto key = std::make_pair(std::min(c, d), std::max(c, d));
    const double l = std::hypot(cx - dx, cy - dy);
    if (!out.count(key) || l < out[key]) out[key] = l;
  }
  return out;
}

}  // namespace

TEST_CASE("the unfolded graph adds exactly the one-ring diagonals of its definition") {
  for (const auto& data : {flat_jittered_grid(8, 3), shapes::jittered(shapes::blob(2), 0.01, 5)}) {
    const MeshD edges = build_ok(data),
                unfolded = build_ok(data, graph_options(bm::Graph::unfolded));
    const auto expected = one_ring_diagonals(unfolded);
    CHECK(edges.report().unfolded_arcs == 0);
    CHECK(unfolded.report().unfolded_arcs == expected.size());
    CHECK(expected.size() > unfolded.edge_count() / 4);
    std::size_t seen = 0;
    for (std::uint32_t v = 0; v < unfolded.vertex_count(); ++v) {
      // The edge arcs come first, as in the edge graph; then the diagonals.
      const std::size_t star = static_cast<std::size_t>(edges.arcs_end(v) - edges.arcs_begin(v));
      for (std::size_t k = 0; k < star; ++k) {
        CHECK(unfolded.arcs_begin(v)[k].to == edges.arcs_begin(v)[k].to);
        CHECK(unfolded.arcs_begin(v)[k].length == edges.arcs_begin(v)[k].length);
      }
      for (const auto* arc = unfolded.arcs_begin(v) + star; arc != unfolded.arcs_end(v); ++arc) {
        const auto key = std::make_pair(std::min(v, arc->to), std::max(v, arc->to));
        REQUIRE(expected.count(key) == 1);
        CHECK(arc->length == doctest::Approx(expected.at(key)).epsilon(1e-12));
        ++seen;
      }
    }
    CHECK(seen == 2 * expected.size());
  }
}

TEST_CASE(
    "flat jittered grid with random diagonals: unfolded arcs come close to straight-line "
    "distances") {
  const int n = 24;
  const mesh_io::MeshData data = flat_jittered_grid(n, 11);
  const std::uint32_t source = shapes::grid_vertex(n, n / 2, n / 2);
  auto exact = [&](std::uint32_t v) {
    return std::hypot(data.positions[3 * v] - data.positions[3 * source],
                      data.positions[3 * v + 1] - data.positions[3 * source + 1]);
  };
  const Errors edges = errors_of(build_ok(data), source, exact);
  const Errors unfolded =
      errors_of(build_ok(data, graph_options(bm::Graph::unfolded)), source, exact);
  const Errors strips = errors_of(build_ok(data, graph_options(bm::Graph::strips)), source, exact);
  CHECK(edges.mean > 0.06);
  CHECK(unfolded.mean < 0.035);
  CHECK(strips.mean < 0.01);
  CHECK(edges.max > 0.2);
  CHECK(strips.max < 0.05);
  // Every arc is a path in the plane: no distance falls below the straight line.
  for (const Errors& e : {edges, unfolded, strips}) CHECK(e.lowest > -1e-12);
}

TEST_CASE("sphere: unfolded distances come close to great circles") {
  const mesh_io::MeshData data = shapes::icosphere(4);
  auto exact = [&](std::uint32_t v) {
    double dot = 0;
    for (std::size_t k = 0; k < 3; ++k) dot += data.positions[3 * v + k] * data.positions[k];
    return std::acos(std::clamp(dot, -1.0, 1.0));
  };
  const Errors edges = errors_of(build_ok(data), 0, exact);
  const Errors unfolded = errors_of(build_ok(data, graph_options(bm::Graph::unfolded)), 0, exact);
  const Errors strips = errors_of(build_ok(data, graph_options(bm::Graph::strips)), 0, exact);
  CHECK(edges.mean > 0.06);
  CHECK(std::abs(unfolded.mean) < 0.03);
  CHECK(std::abs(strips.mean) < 0.01);
  CHECK(edges.max > 0.15);
  CHECK(strips.max < 0.03);
  CHECK(strips.lowest > -0.01);  // the inscribed polyhedron is a little shorter than the sphere
}

TEST_CASE("cylinder: unfolded distances come close to the unrolled plane") {
  const int segments = 48;
  const mesh_io::MeshData data = shapes::cylinder(segments, 30, 1.0, 0.12);
  const std::uint32_t source = static_cast<std::uint32_t>(15 * segments);
  const double pi = 3.14159265358979323846;
  auto exact = [&](std::uint32_t v) {
    const double* p = &data.positions[3 * v];
    const double around = std::abs(std::atan2(p[1], p[0]));  // the source is at angle 0
    // Chord length per segment: the polygonal cylinder's circumference is a little short.
    const double unrolled = around * std::sin(pi / segments) / (pi / segments);
    return std::hypot(unrolled, p[2] - data.positions[3 * source + 2]);
  };
  const Errors edges = errors_of(build_ok(data), source, exact);
  const Errors unfolded =
      errors_of(build_ok(data, graph_options(bm::Graph::unfolded)), source, exact);
  const Errors strips = errors_of(build_ok(data, graph_options(bm::Graph::strips)), source, exact);
  CHECK(edges.mean > 0.1);
  CHECK(unfolded.mean < 0.05);
  CHECK(strips.mean < 0.015);
  CHECK(strips.max < 0.05);
  CHECK(strips.lowest > -1e-9);
}

TEST_CASE("deeper strips are at least as close, and every graph serves the whole pipeline") {
  const mesh_io::MeshData data = shapes::jittered(shapes::blob(3), 0.004, 11);
  const MeshD edges = build_ok(data);
  std::vector<double> previous;
  for (std::size_t depth : {std::size_t{2}, std::size_t{3}, std::size_t{5}}) {
    const MeshD mesh = build_ok(data, graph_options(bm::Graph::strips, depth));
    auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0});
    REQUIRE(d.ok());
    if (!previous.empty()) {
      for (std::size_t v = 0; v < d->size(); ++v) CHECK((*d)[v] <= previous[v] * (1 + 1e-12));
    }
    previous = *d;
  }
  for (bm::Graph graph : {bm::Graph::unfolded, bm::Graph::strips}) {
    const MeshD mesh = build_ok(data, graph_options(graph));
    auto fields = bm::farthest_point_fields(mesh, 8);
    REQUIRE(fields.ok());
    for (const auto& options : {bm::MapOptions::paper(), bm::MapOptions::oriented()}) {
      auto maps = bm::bilateral_maps(mesh, *fields, options);
      REQUIRE(maps.ok());
      for (std::size_t k = 0; k < maps->map_count(); ++k) {
        REQUIRE(maps->states[k] == bm::MapState::defined);
        double sum = 0;
        for (std::size_t b = 0; b < maps->values_per_map(); ++b) sum += maps->map(k)[b];
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
      }
      auto matches = bm::vote_correspondence(*maps, *maps);
      REQUIRE(matches.ok());
      for (const auto& m : *matches) CHECK(m.a == m.b);
    }
    // Paths follow arcs: consecutive vertices are joined by an arc of the graph.
    auto path = bm::shortest_path(mesh, fields->sources[0], fields->sources[1]);
    REQUIRE(path.ok());
    for (std::size_t k = 1; k < path->size(); ++k) {
      bool joined = false;
      for (const auto* arc = mesh.arcs_begin((*path)[k - 1]); arc != mesh.arcs_end((*path)[k - 1]);
           ++arc)
        joined |= arc->to == (*path)[k];
      CHECK(joined);
    }
  }
}

TEST_CASE("strip depth outside 2..8 is refused by name") {
  const mesh_io::MeshData data = shapes::icosphere(1);
  for (std::size_t depth : {std::size_t{0}, std::size_t{1}, std::size_t{9}}) {
    auto mesh = build(data, graph_options(bm::Graph::strips, depth));
    CHECK(mesh.status().code() == bm::Error::invalid_argument);
    CHECK(mesh.status().message() ==
          "strip_depth must be between 2 and 8, got " + std::to_string(depth));
  }
  CHECK(build(data, graph_options(bm::Graph::unfolded, 0))
            .ok());  // the depth is read for strips only
}

// BuildOptions::bridge_holes: arcs across small holes, for distances only.
namespace {

// The icosphere with the faces whose centroids lie within `angle` of the north pole removed.
mesh_io::MeshData sphere_with_hole(double angle) {
  mesh_io::MeshData m = shapes::icosphere(4);
  std::vector<std::uint32_t> kept;
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    double z = 0, r = 0;
    for (std::size_t k = 0; k < 3; ++k) z += m.positions[3 * m.triangles[f + k] + 2] / 3;
    for (std::size_t a = 0; a < 3; ++a) {
      double c = 0;
      for (std::size_t k = 0; k < 3; ++k) c += m.positions[3 * m.triangles[f + k] + a] / 3;
      r += c * c;
    }
    if (z / std::sqrt(r) < std::cos(angle))
      kept.insert(kept.end(), &m.triangles[f], &m.triangles[f] + 3);
  }
  m.triangles = kept;
  return m;
}

// The vertex nearest to the direction (polar angle, azimuth).
std::uint32_t nearest_to(const mesh_io::MeshData& m, double polar, double azimuth) {
  const double d[3] = {std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                       std::cos(polar)};
  std::uint32_t best = 0;
  double most = -2;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    double dot = 0;
    for (std::size_t k = 0; k < 3; ++k) dot += m.positions[3 * v + k] * d[k];
    if (dot > most) most = dot, best = static_cast<std::uint32_t>(v);
  }
  return best;
}

bm::BuildOptions bridged(double share) {
  bm::BuildOptions options;
  options.bridge_holes = share;
  return options;
}

}  // namespace

TEST_CASE("a small hole is bridged: distances across it come back to the whole surface's") {
  const mesh_io::MeshData whole_data = shapes::icosphere(4);
  const mesh_io::MeshData holed = sphere_with_hole(0.35);
  const MeshD whole = build_ok(whole_data), plain = build_ok(holed),
              bridge = build_ok(holed, bridged(2));
  CHECK(plain.report().holes_bridged == 0);
  CHECK(plain.id() == build_ok(holed, bridged(0)).id());  // 0: the paper's graph, the same mesh
  CHECK(bridge.id() != plain.id());
  REQUIRE(bridge.report().holes_bridged == 1);
  CHECK(bridge.report().bridge_arcs > 0);
  CHECK(bridge.report().boundary_edges == plain.report().boundary_edges);  // the surface stays
  CHECK(bridge.face_count() == plain.face_count());
  // From just outside the hole to the far side of it: around the rim without the bridge.
  // Against the great circle (the edge graph's own zig-zag adds about 6%, test above).
  const std::uint32_t from = nearest_to(holed, 0.55, 0);
  auto great_circle = [&](std::uint32_t v) {
    double dot = 0;
    for (std::size_t k = 0; k < 3; ++k)
      dot += holed.positions[3 * v + k] * holed.positions[3 * std::size_t{from} + k];
    return std::acos(std::clamp(dot, -1.0, 1.0));
  };
  for (double azimuth : {2.4, 2.8, 3.14159, 3.5, 3.9}) {
    const std::uint32_t to = nearest_to(holed, 0.55, azimuth);
    const double exact = great_circle(to);
    const double on_whole = (*bm::geodesic_distances(whole, std::vector<std::uint32_t>{from}))[to];
    const double around = (*bm::geodesic_distances(plain, std::vector<std::uint32_t>{from}))[to];
    const double across = (*bm::geodesic_distances(bridge, std::vector<std::uint32_t>{from}))[to];
    INFO("azimuth " << azimuth << ": great circle " << exact << ", whole " << on_whole
                    << ", around " << around << ", across " << across);
    CHECK(across <= on_whole + 1e-9);  // a chord is no longer than the missing surface's path
    CHECK(around / exact - 1 > 0.1);   // around the rim: 10% to 25% too long here
    CHECK(std::abs(across / exact - 1) < 0.05);
    if (std::abs(azimuth - 3.14159) < 0.01) CHECK(around / exact - 1 > 0.2);  // right across
  }
  // Far from the hole nothing changes.
  const auto far_plain =
      *bm::geodesic_distances(plain, std::vector<std::uint32_t>{nearest_to(holed, 2.8, 0)});
  const auto far_bridge =
      *bm::geodesic_distances(bridge, std::vector<std::uint32_t>{nearest_to(holed, 2.8, 0)});
  CHECK(far_bridge[nearest_to(holed, 2.2, 1.0)] == far_plain[nearest_to(holed, 2.2, 1.0)]);
}

TEST_CASE("a tube's rims and a sheet's outer rim are not bridged, whatever the share") {
  // A tube's rims run around it (their normals across its axis): a cut-off limb, not a hole.
  const mesh_io::MeshData tube = shapes::cylinder(48, 10, 1.0, 0.2);
  CHECK(build_ok(tube, bridged(2)).report().holes_bridged == 0);
  CHECK(build_ok(tube, bridged(100)).report().holes_bridged == 0);
  // A flat square's rim faces its normals, but is long for its area (4 sqrt(area)).
  const mesh_io::MeshData sheet = shapes::grid(12, 12, 1.0);
  CHECK(build_ok(sheet, bridged(2)).report().holes_bridged == 0);
  CHECK(build_ok(sheet, bridged(4.5)).report().holes_bridged == 1);
}
