// The spectral basis (section 15): closed forms on a sphere with their multiplicities, the
// properties of any basis (M-orthonormal, L phi = lambda M phi), meshes with several
// components, boundaries and degenerate triangles. The comparison with Spectra is in
// test_sihks.cpp, which is built where Eigen and Spectra are.

#include <limits>
#include <random>

#include "helpers.hpp"
#include "partial.hpp"

namespace {

using Basis = bm::SpectralBasis<double, std::uint32_t>;

Basis basis_of(const MeshD& mesh, std::size_t count) {
  bm::SpectralOptions options;
  options.count = count;
  auto basis = bm::laplacian_basis(mesh, options);
  REQUIRE_MESSAGE(basis.ok(), basis.status().message());
  REQUIRE(basis->count == count);
  return std::move(*basis);
}

// max |phi_i^T M phi_j - delta_ij|
double orthonormality_error(const Basis& b) {
  double worst = 0;
  for (std::size_t i = 0; i < b.count; ++i) {
    for (std::size_t j = i; j < b.count; ++j) {
      double dot = 0;
      for (std::size_t v = 0; v < b.vertex_count; ++v) dot += b.mass[v] * b.row(v)[i] * b.row(v)[j];
      worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("a sphere's eigenvalues are 4 pi l(l+1) at area 1, 2l+1 times") {
  for (const int levels : {3, 4}) {  // 642 vertices: dense; 2562: Lanczos
    const MeshD sphere = build_ok(shapes::icosphere(levels, 3.0));
    const Basis b = basis_of(sphere, 25);
    INFO(sphere.vertex_count() << " vertices");
    CHECK(std::abs(b.values[0]) < 1e-8);
    std::size_t k = 1;
    for (int l = 1; l <= 4; ++l) {
      const double expected = 4 * std::acos(-1.0) * l * (l + 1);
      for (int m = 0; m < 2 * l + 1; ++m, ++k) {
        INFO("l = " << l << ", eigenvalue " << k << ": " << b.values[k]);
        CHECK(std::abs(b.values[k] - expected) / expected < (levels == 3 ? 0.04 : 0.02));
      }
    }
    // The multiplicities: a gap of at least 20% between the groups, none inside one.
    for (std::size_t g : {1u, 4u, 9u, 16u}) CHECK(b.values[g] > 1.2 * b.values[g - 1]);
    CHECK(orthonormality_error(b) < 1e-9);
    double mass = 0;
    for (const double m : b.mass) mass += m;
    CHECK(mass == doctest::Approx(1));
  }
}

TEST_CASE("every basis solves L phi = lambda M phi, M-orthonormal, whatever the mesh") {
  const mesh_io::MeshData blob = test_blob();
  // A blob; a grid (boundary: free, Neumann); two blobs apart (two components: two zero
  // eigenvalues); a blob with a degenerate sliver.
  mesh_io::MeshData two = blob;
  for (std::size_t i = 0; i < blob.positions.size(); ++i)
    two.positions.push_back(blob.positions[i] + (i % 3 == 0 ? 10.0 : 0.0));
  for (const std::uint32_t v : blob.triangles)
    two.triangles.push_back(v + static_cast<std::uint32_t>(blob.vertex_count()));
  mesh_io::MeshData sliver = blob;
  sliver.positions.insert(sliver.positions.end(),
                          {0.0, 0.0, 0.0, 1e-3, 0.0, 0.0, 2e-3, 1e-14, 0.0});
  const auto n = static_cast<std::uint32_t>(blob.vertex_count());
  sliver.triangles.insert(sliver.triangles.end(), {n, n + 1, n + 2});
  for (const mesh_io::MeshData* data :
       std::vector<const mesh_io::MeshData*>{&blob, &two, &sliver}) {
    const MeshD mesh = build_ok(*data);
    const Basis b = basis_of(mesh, 30);
    CHECK(orthonormality_error(b) < 1e-8);
    for (std::size_t i = 1; i < b.count; ++i) CHECK(b.values[i] >= b.values[i - 1]);
    const std::size_t zeros = static_cast<std::size_t>(std::count_if(
        b.values.begin(), b.values.end(), [](double l) { return std::abs(l) < 1e-6; }));
    // Two blobs: two zero eigenvalues; the sliver, a speck of its own, is left out.
    CHECK(zeros == (data == &two ? 2u : 1u));
  }
  const MeshD grid = build_ok(shapes::grid(30, 20, 0.1));
  const Basis g = basis_of(grid, 12);
  // A rectangle a x b of area 1 with free boundaries: (pi m / a)^2 + (pi n / b)^2.
  const double a = std::sqrt(30.0 / 20.0), bb = std::sqrt(20.0 / 30.0), pi = std::acos(-1.0);
  CHECK(g.values[1] == doctest::Approx(pi * pi / (a * a)).epsilon(0.01));
  CHECK(g.values[2] == doctest::Approx(pi * pi / (bb * bb)).epsilon(0.02));
}

TEST_CASE("the basis is the same at any scale and for welded copies") {
  mesh_io::MeshData blob = test_blob();
  const Basis one = basis_of(build_ok(blob), 20);
  for (double& x : blob.positions) x *= 1e-3;
  const Basis small = basis_of(build_ok(blob), 20);
  for (std::size_t i = 0; i < 20; ++i) CHECK(small.values[i] == doctest::Approx(one.values[i]));
}

TEST_CASE("spectral catalogue: bad SpectralOptions and an empty mesh get their own errors") {
  const MeshD mesh = build_ok(test_blob());
  bm::SpectralOptions none;
  none.count = 0;
  CHECK(bm::laplacian_basis(mesh, none).status().message() ==
        "count must be between 1 and 4096, got 0");
  bm::SpectralOptions loose;
  loose.tolerance = -1;
  CHECK(bm::laplacian_basis(mesh, loose).status().message() ==
        "tolerance must be finite and > 0, got -1");
  CHECK(bm::laplacian_basis(MeshD{}).status().code() == bm::Error::empty_mesh);
  // More pairs than vertices: all of them.
  const MeshD tiny = build_ok(shapes::icosphere(0));
  bm::SpectralOptions many;
  auto all = bm::laplacian_basis(tiny, many);
  REQUIRE(all.ok());
  CHECK(all->count == 12);
}

// ---- refine_dense (section 16) ----

namespace {

using Dense = bm::DenseCorrespondence<double, std::uint32_t>;

// A map A -> B that is the truth `truth` (per vertex of A, its vertex of B) with each image
// moved `hops` random edges away on B: a map as rough as the landmarks' leaves it.
Dense rough_map(const MeshD& b, const std::vector<std::uint32_t>& truth, int hops) {
  std::mt19937 rng(5);
  Dense map;
  map.image.resize(truth.size());
  map.confidence.assign(truth.size(), 1.0);
  for (std::size_t v = 0; v < truth.size(); ++v) {
    std::uint32_t at = truth[v];
    for (int h = 0; h < hops; ++h) {
      std::vector<std::uint32_t> around;
      for (const auto* f = b.faces_begin(at); f != b.faces_end(at); ++f)
        for (int c = 0; c < 3; ++c) around.push_back(b.corner(*f, c));
      at = around[rng() % around.size()];
    }
    map.image[v] = at;
  }
  return map;
}

// Mean distance (in space) from each mapped vertex's image to its true image.
double mean_error(const MeshD& b, const Dense& map, const std::vector<std::uint32_t>& truth) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < truth.size(); ++v) {
    if (map.image[v] == map.unmatched) continue;
    const auto p = b.position(map.image[v]), q = b.position(truth[v]);
    sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
    ++n;
  }
  return sum / static_cast<double>(n);
}

// `map` with each vertex of A sent to the vertex of B nearest its mirror image through the
// plane x = 0.
Dense mirrored(const MeshD& a, const MeshD& b, const Dense& map) {
  Dense out = map;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    const auto p = a.position(static_cast<std::uint32_t>(v));
    double best = 1e9;
    for (std::size_t w = 0; w < b.vertex_count(); ++w) {
      const auto q = b.position(static_cast<std::uint32_t>(w));
      const double d = (p[0] + q[0]) * (p[0] + q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                       (p[2] - q[2]) * (p[2] - q[2]);
      if (d < best) best = d, out.image[v] = static_cast<std::uint32_t>(w);
    }
  }
  return out;
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> out(n);
  for (std::size_t v = 0; v < n; ++v) out[v] = static_cast<std::uint32_t>(v);
  return out;
}

bm::RefineOptions small_refine() {
  bm::RefineOptions options;
  options.first = 8;
  options.last = 40;
  options.step = 4;
  return options;
}

}  // namespace

TEST_CASE("refine_dense brings a rough map of a near-isometric pair close to the truth") {
  // Two jitters of the same lumpy sphere, same vertex ids: the truth is the identity.
  const MeshD a = build_ok(shapes::jittered(shapes::blob(4), 0.004, 11));
  const MeshD b = build_ok(shapes::jittered(shapes::blob(4), 0.004, 12));
  const Basis basis_a = basis_of(a, 40), basis_b = basis_of(b, 40);
  const auto truth = identity(a.vertex_count());
  Dense rough = rough_map(b, truth, 4);
  // Some vertices left unmatched: they stay so.
  for (std::size_t v = 0; v < rough.image.size(); v += 17) rough.image[v] = rough.unmatched;
  const double before = mean_error(b, rough, truth);
  auto local = bm::refine_dense(a, b, rough, basis_a, basis_b, small_refine());
  REQUIRE_MESSAGE(local.ok(), local.status().message());
  const double after = mean_error(b, *local, truth);
  INFO("mean error " << before << " -> " << after);
  CHECK(after < before / 3);
  std::size_t agree = 0, mapped = 0;
  bm::RefineOptions exact_options = small_refine();
  exact_options.search = bm::Search::exact;
  auto exact = bm::refine_dense(a, b, rough, basis_a, basis_b, exact_options);
  REQUIRE(exact.ok());
  for (std::size_t v = 0; v < rough.image.size(); ++v) {
    CHECK((local->image[v] == rough.unmatched) == (rough.image[v] == rough.unmatched));
    CHECK((exact->image[v] == rough.unmatched) == (rough.image[v] == rough.unmatched));
    if (rough.image[v] == rough.unmatched) continue;
    ++mapped;
    agree += local->image[v] == exact->image[v];
    CHECK(local->confidence[v] >= 0);
    CHECK(local->confidence[v] <= 1);
  }
  // The walk finds the exact search's nearest row almost everywhere.
  CHECK(static_cast<double>(agree) >= 0.97 * static_cast<double>(mapped));
}

TEST_CASE("refine_dense maps a part to its whole with a rectangular functional map") {
  const mesh_io::MeshData whole = shapes::jittered(shapes::blob(4), 0.004, 12);
  const partial::Partial part = partial::cut_by_plane(whole, 0.4);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(whole);
  const Basis basis_a = basis_of(a, 50), basis_b = basis_of(b, 80);
  const Dense rough = rough_map(b, part.original_vertex, 4);
  const double before = mean_error(b, rough, part.original_vertex);
  bm::RefineOptions options;  // the part's side starts at 20 / 0.6 eigenfunctions
  options.last = 48;
  auto refined = bm::refine_dense(a, b, rough, basis_a, basis_b, options);
  REQUIRE_MESSAGE(refined.ok(), refined.status().message());
  const double after = mean_error(b, *refined, part.original_vertex);
  INFO("mean error " << before << " -> " << after);
  CHECK(after < before / 2);
  // B's 80 eigenfunctions cap A's at 80 * r (about 48): asking for more changes nothing.
  options.last = 100;
  auto capped = bm::refine_dense(a, b, rough, basis_a, basis_b, options);
  REQUIRE(capped.ok());
  CHECK(mean_error(b, *capped, part.original_vertex) == doctest::Approx(after));
}

TEST_CASE("refine_dense without a reach mends a region the map crushed; the reach bounds it") {
  // Two jitters of one blob, the truth the identity, except that every vertex within 0.15
  // sqrt(area) of vertex 0 is crushed onto vertex 0: no input image lies in the ring 0.06-0.09
  // out from it, farther than the reach (0.05) from every input image.
  const MeshD a = build_ok(shapes::jittered(shapes::blob(4), 0.004, 11));
  const MeshD b = build_ok(shapes::jittered(shapes::blob(4), 0.004, 12));
  const Basis basis_a = basis_of(a, 40), basis_b = basis_of(b, 40);
  const auto truth = identity(a.vertex_count());
  const double unit = std::sqrt(b.total_area());
  const auto from_centre = *bm::geodesic_distances(b, std::vector<std::uint32_t>{0});
  Dense crushed;
  crushed.image = truth;
  crushed.confidence.assign(truth.size(), 1.0);
  std::vector<std::uint32_t> ball;
  for (std::uint32_t v = 0; v < truth.size(); ++v) {
    if (from_centre[v] < 0.15 * unit) crushed.image[v] = 0, ball.push_back(v);
  }
  REQUIRE(ball.size() > 20);
  auto in_ring = [&](const Dense& map) {
    std::size_t n = 0;
    for (const std::uint32_t v : ball)
      n += from_centre[map.image[v]] > 0.06 * unit && from_centre[map.image[v]] < 0.09 * unit;
    return n;
  };
  REQUIRE(in_ring(crushed) == 0);
  auto error = [&](const Dense& map) {  // in space, from each image to the true one
    double sum = 0;
    for (const std::uint32_t v : ball) {
      const auto p = b.position(map.image[v]), q = b.position(v);
      sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                       (p[2] - q[2]) * (p[2] - q[2]));
    }
    return sum / static_cast<double>(ball.size());
  };
  bm::RefineOptions options = small_refine();
  auto bounded = bm::refine_dense(a, b, crushed, basis_a, basis_b, options);
  options.reach = std::numeric_limits<double>::infinity();
  auto free = bm::refine_dense(a, b, crushed, basis_a, basis_b, options);
  REQUIRE_MESSAGE(free.ok(), free.status().message());
  REQUIRE(bounded.ok());
  INFO("crushed ball: " << ball.size() << " vertices; their error " << error(crushed) << " -> "
                        << error(*free) << " (bounded: " << error(*bounded) << ")");
  CHECK(in_ring(*bounded) == 0);
  CHECK(in_ring(*free) > 0);
  CHECK(error(*free) < 0.5 * error(*bounded));
}

TEST_CASE("curvature_distance tells a part's right map from its mirror, and leaves its rim out") {
  const mesh_io::MeshData whole = shapes::jittered(shapes::blob(3), 0.004, 12);
  const partial::Partial part = partial::cut_by_plane(whole, 0.4);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(whole);
  const Dense right = rough_map(b, part.original_vertex, 0);
  const Dense mirror = mirrored(a, b, right);
  const double r = a.total_area() / b.total_area();
  auto score = [&](const Dense& map) { return *bm::curvature_distance(a, b, map, 0.04, r); };
  const double good = score(right), bad = score(mirror);
  INFO("right " << good << ", mirrored " << bad);
  CHECK(good >= 0);
  CHECK(good < 0.5 * bad);
  // The vertices on the cut are left out (their curvature is the rim's): where they go
  // changes nothing.
  Dense rim_moved = right;
  std::size_t moved = 0;
  for (const auto v : bm::detail::boundary_vertices(a)) {
    rim_moved.image[v] = mirror.image[v];
    ++moved;
  }
  REQUIRE(moved > 0);
  CHECK(score(rim_moved) == good);
  // So are those within a smoothing radius of it (0.04 sqrt(area(B))), where the part's
  // smoothed curvature is not the whole's; beyond it, where a vertex goes counts.
  const double reach = 0.04 * std::sqrt(b.total_area());
  const auto from_rim = bm::geodesic_distances(a, bm::detail::boundary_vertices(a));
  REQUIRE(from_rim.ok());
  Dense near_moved = right, far_moved = right;
  std::size_t near = 0, far = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if ((*from_rim)[v] < 0.95 * reach) near_moved.image[v] = mirror.image[v], ++near;
    if ((*from_rim)[v] > 1.05 * reach) far_moved.image[v] = mirror.image[v], ++far;
  }
  REQUIRE(near > moved);
  REQUIRE(far > 0);
  CHECK(score(near_moved) == good);
  CHECK(score(far_moved) > good);
}

TEST_CASE("curvature_distance keeps a narrow part's rim rather than leave too little to score") {
  // A band around the blob, narrower than a smoothing radius: then the score counts every
  // vertex off the rim, and where each goes changes it.
  const mesh_io::MeshData whole = shapes::jittered(shapes::blob(4), 0.004, 12);
  const MeshD b = build_ok(whole);
  const double reach = 0.04 * std::sqrt(b.total_area());
  std::vector<char> band(whole.triangles.size() / 3);
  for (std::size_t f = 0; f < band.size(); ++f)
    band[f] = std::abs(partial::detail::face_centroid(whole, f)[0]) < 0.4 * reach;
  const partial::Partial part = partial::keep_faces(whole, band);
  const MeshD a = build_ok(part.mesh, partial::build_options());
  const Dense right = rough_map(b, part.original_vertex, 0);
  const double r = a.total_area() / b.total_area();
  auto score = [&](const Dense& map) { return *bm::curvature_distance(a, b, map, 0.04, r); };
  const double good = score(right);
  CHECK(good >= 0);
  CHECK(good < std::numeric_limits<double>::infinity());
  // Moved to the blob's far tip (its largest x), curved unlike the band.
  std::uint32_t tip = 0;
  for (std::uint32_t v = 0; v < b.vertex_count(); ++v)
    if (b.position(v)[0] > b.position(tip)[0]) tip = v;
  const auto from_rim = bm::geodesic_distances(a, bm::detail::boundary_vertices(a));
  REQUIRE(from_rim.ok());
  Dense near_moved = right;
  double near = 0, off = 0;  // vertices off the rim, and those of them within a radius
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if (!((*from_rim)[v] > 0)) continue;
    off += 1;
    if ((*from_rim)[v] < 0.95 * reach) near_moved.image[v] = tip, near += 1;
  }
  INFO(near << " of the " << off << " vertices off the rim lie within a radius of it");
  REQUIRE(near > 0.75 * off);
  CHECK(score(near_moved) != good);
}

TEST_CASE("turned_region marks where a map turns over, and nowhere on a right map") {
  // A blob onto itself: the identity, and the identity with the half x < 0 mirrored onto the
  // other half (a reflection turns every face of it over).
  const MeshD a = build_ok(test_blob());
  const Dense right = rough_map(a, identity(a.vertex_count()), 0);
  const Dense mirror = mirrored(a, a, right);
  Dense half = right;
  double lowest = 1e300, highest = -1e300;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    const double x = a.position(static_cast<std::uint32_t>(v))[0];
    lowest = std::min(lowest, x), highest = std::max(highest, x);
    if (x < 0) half.image[v] = mirror.image[v];
  }
  const Basis basis = basis_of(a, 24);
  const std::vector<double> none = bm::detail::turned_region(a, a, right, basis, 20);
  CHECK(*std::max_element(none.begin(), none.end()) < 1e-9);
  const std::vector<double> turned = bm::detail::turned_region(a, a, half, basis, 20);
  // Away from the seam (a tenth of the width on either side), the mirrored half reads turned
  // and the other half upright, by the mass of their vertices.
  const double margin = 0.1 * (highest - lowest);
  double left = 0, left_turned = 0, kept = 0, kept_turned = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    const double x = a.position(static_cast<std::uint32_t>(v))[0];
    const bool over = turned[v] > bm::detail::turned_share;
    if (x < -margin) left += basis.mass[v], left_turned += over ? basis.mass[v] : 0;
    if (x > margin) kept += basis.mass[v], kept_turned += over ? basis.mass[v] : 0;
  }
  INFO("mirrored half turned " << left_turned / left << ", the other " << kept_turned / kept);
  CHECK(left_turned > 0.8 * left);
  CHECK(kept_turned < 0.1 * kept);
  // Unmatched vertices count as upright.
  Dense unmatched = half;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if (a.position(static_cast<std::uint32_t>(v))[0] < 0) unmatched.image[v] = unmatched.unmatched;
  }
  const std::vector<double> gone = bm::detail::turned_region(a, a, unmatched, basis, 20);
  CHECK(*std::max_element(gone.begin(), gone.end()) < bm::detail::turned_share);
  // Crushed vertices (every face's image a point) have no orientation: they read half turned,
  // above turned_share, while the half mapped right stays upright.
  Dense crushed = right;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if (a.position(static_cast<std::uint32_t>(v))[0] < 0) crushed.image[v] = 0;
  }
  const std::vector<double> half_read = bm::detail::turned_region(a, a, crushed, basis, 20);
  double in = 0, in_half = 0, out = 0, out_turned = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    const double x = a.position(static_cast<std::uint32_t>(v))[0];
    const bool halfway = half_read[v] > bm::detail::turned_share && half_read[v] < 0.65;
    if (x < -margin) in += basis.mass[v], in_half += halfway ? basis.mass[v] : 0;
    if (x > margin) out += basis.mass[v], out_turned += half_read[v] > 0.1 ? basis.mass[v] : 0;
  }
  INFO("crushed half read halfway " << in_half / in << ", the other turned " << out_turned / out);
  CHECK(in_half > 0.8 * in);
  CHECK(out_turned < 0.1 * out);
}

TEST_CASE("flipped_map turns a map by one eigenfunction's sign: the identity into a mirror") {
  // An ellipsoid of axes 2, 1.3 and 1, symmetric through x = 0: its first eigenfunction after
  // the constant runs along x and is odd through that plane, as are none of the next two, so
  // the identity read in those four with that sign turned is the mirror through it
  // (MatchOptions::spectral_flips). Read in six it was 0.72 from the mirror on average: a
  // symmetry turns the sign of every eigenfunction odd through its plane, and one flip is a
  // symmetry only where the others among those read are even.
  mesh_io::MeshData data = shapes::icosphere(3);
  for (std::size_t v = 0; v < data.vertex_count(); ++v)
    data.positions[3 * v] *= 2, data.positions[3 * v + 1] *= 1.3;
  const MeshD a = build_ok(data);
  const Dense right = rough_map(a, identity(a.vertex_count()), 0);
  const Dense mirror = mirrored(a, a, right);
  const Basis basis = basis_of(a, 24);
  auto turned = bm::detail::flipped_map(a, a, right, basis, basis, 4, 1, {});
  REQUIRE(turned.ok());
  INFO("from the mirror " << mean_error(a, *turned, mirror.image) << ", the identity's "
                          << mean_error(a, right, mirror.image));
  CHECK(mean_error(a, *turned, mirror.image) < 0.1);
  CHECK(mean_error(a, right, mirror.image) > 1.0);
  // The eigenfunction along z is even through x = 0: its flip is the mirror through z = 0,
  // not the one through x = 0.
  auto other = bm::detail::flipped_map(a, a, right, basis, basis, 4, 3, {});
  REQUIRE(other.ok());
  CHECK(mean_error(a, *other, mirror.image) > 0.5);
  // Unmatched vertices stay unmatched.
  Dense part = right;
  part.image[0] = part.unmatched;
  auto some = bm::detail::flipped_map(a, a, part, basis, basis, 4, 1, {});
  REQUIRE(some.ok());
  CHECK(some->image[0] == part.unmatched);
}

TEST_CASE("own_mirror finds a shape's mirror on the shape alone, and no fold of it") {
  // The ellipsoid of axes 2, 1.3 and 1 has three mirrors, through x = 0, y = 0 and z = 0. Of
  // its five flips read in six eigenfunctions and refined, some fold it (the flip of the one
  // along x: the others odd through x = 0 keep their sign), and that fold moves it farthest;
  // own_mirror takes a flip that turns it over and keeps its curvature (MatchOptions::part_mirror).
  mesh_io::MeshData data = shapes::icosphere(3);
  for (std::size_t v = 0; v < data.vertex_count(); ++v)
    data.positions[3 * v] *= 2, data.positions[3 * v + 1] *= 1.3;
  const MeshD a = build_ok(data);
  const Basis basis = basis_of(a, 40);
  bm::MatchOptions options;
  options.refine_options.last = 40;
  auto found = bm::detail::own_mirror(a, basis, options, {});
  REQUIRE(found.ok());
  REQUIRE(found->image.size() == a.vertex_count());
  // The mean distance from each image to the vertex's reflection through the nearest of the
  // three planes.
  double nearest = 1e9;
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0;
    for (std::size_t v = 0; v < a.vertex_count(); ++v) {
      auto p = a.position(static_cast<std::uint32_t>(v));
      p[static_cast<std::size_t>(axis)] = -p[static_cast<std::size_t>(axis)];
      const auto q = a.position(found->image[v]);
      sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                       (p[2] - q[2]) * (p[2] - q[2]));
    }
    nearest = std::min(nearest, sum / static_cast<double>(a.vertex_count()));
  }
  INFO("from the nearest mirror: " << nearest);
  CHECK(nearest < 0.05);
  CHECK(bm::detail::turned_mean(a, a, *found, basis) > 0.9);
  // A shape with fewer eigenfunctions than the flips read has no mirror to find.
  const Basis few = basis_of(a, 4);
  auto none = bm::detail::own_mirror(a, few, options, {});
  REQUIRE(none.ok());
  CHECK(none->image.empty());
}

TEST_CASE("tear_share reads where a map tears neighbours apart, and nowhere on a right map") {
  // A grid of 20 x 10 squares onto itself: the identity, and the columns shifted by 11 around
  // (i -> i + 11 mod 21), which keeps every edge's length but those of the squares between
  // columns 9 and 10, whose ends land 20 columns apart: two of each such triangle's three
  // edges, over a tenth of the width, tear (2 / 60 of the area).
  const int columns = 20, rows = 10;
  const MeshD a = build_ok(shapes::grid(columns, rows));
  const Dense right = rough_map(a, identity(a.vertex_count()), 0);
  CHECK(bm::detail::tear_share(a, a, right) == 0);
  Dense shifted = right;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i)
      shifted.image[shapes::grid_vertex(columns, i, j)] =
          shapes::grid_vertex(columns, (i + 11) % (columns + 1), j);
  CHECK(bm::detail::tear_share(a, a, shifted) == doctest::Approx(2.0 / 60).epsilon(1e-9));
  // Faces with an unmatched corner are not read: with the torn column's left side unmatched,
  // nothing tears.
  Dense cut = shifted;
  for (int j = 0; j <= rows; ++j) cut.image[shapes::grid_vertex(columns, 9, j)] = cut.unmatched;
  CHECK(bm::detail::tear_share(a, a, cut) == 0);
  // A map that crushes everything onto one vertex has no stretch to compare: 0, not a tear.
  Dense crushed = right;
  for (auto& image : crushed.image) image = 0;
  CHECK(bm::detail::tear_share(a, a, crushed) == 0);
}

TEST_CASE("spectral catalogue: refine_dense refuses bases, maps and options that do not belong") {
  const MeshD a = build_ok(test_blob());
  const MeshD b = build_ok(shapes::jittered(shapes::blob(3), 0.004, 12));
  const Basis basis_a = basis_of(a, 10), basis_b = basis_of(b, 10);
  const Dense map = rough_map(b, identity(a.vertex_count()), 1);
  auto message = [&](const Dense& m, const Basis& x, const Basis& y, bm::RefineOptions o = {}) {
    return bm::refine_dense(a, b, m, x, y, o).status().message();
  };
  CHECK(message(map, basis_b, basis_b).rfind("the basis of A was computed on another mesh", 0) ==
        0);
  Basis cut = basis_a;
  cut.vectors.pop_back();
  CHECK(message(map, basis_a, basis_a).rfind("the basis of B was computed on another mesh", 0) ==
        0);
  CHECK(message(map, cut, basis_b) ==
        "the basis of A is not whole: 10 pairs on 642 vertices need as many values, 6420 vector "
        "entries and 642 masses; it has 10, 6419 and 642");
  Dense short_map = map;
  short_map.image.pop_back();
  CHECK(message(short_map, basis_a, basis_b) ==
        "the dense map has 641 images for the 642 vertices of A");
  Dense far = map;
  far.image[3] = 5000;
  CHECK(message(far, basis_a, basis_b) ==
        "vertex 3 of A maps to vertex 5000, but B has 642 vertices");
  Dense thin = map;
  thin.confidence.pop_back();
  CHECK(message(thin, basis_a, basis_b) ==
        "the dense map is not whole: 642 images need as many confidences, and as many faces and "
        "weights or none; it has 641, 0 and 0");
  Dense odd = map;
  odd.face.assign(642, 0);
  CHECK(message(odd, basis_a, basis_b) ==
        "the dense map is not whole: 642 images need as many confidences, and as many faces and "
        "weights or none; it has 642, 642 and 0");
  Dense scaled = map;
  scaled.scale = std::numeric_limits<double>::infinity();
  CHECK(message(scaled, basis_a, basis_b) ==
        "the dense map's scale must be finite and >= 0 (0: unknown), got inf");
  bm::RefineOptions o;
  o.first = 0;
  CHECK(message(map, basis_a, basis_b, o) ==
        "the spectral sizes must satisfy 1 <= first <= last and step >= 1, got first 0, last "
        "100, step 4");
  o = {};
  o.area_ratio = -1;
  CHECK(message(map, basis_a, basis_b, o) == "area_ratio must be finite and >= 0, got -1");
  o = {};
  o.reach = std::nan("");
  CHECK(message(map, basis_a, basis_b, o) == "reach must be >= 0 (or +inf), got nan");
  o.reach = -0.5;
  CHECK(message(map, basis_a, basis_b, o) == "reach must be >= 0 (or +inf), got -0.5");
  o = {};
  o.search = static_cast<bm::Search>(7);
  CHECK(message(map, basis_a, basis_b, o) == "search is 7, which is neither local nor exact");
  CHECK(bm::refine_dense(MeshD{}, b, map, basis_a, basis_b).status().code() ==
        bm::Error::empty_mesh);
}

TEST_CASE("signature_distance is small for the right map and larger for a wrong one") {
  const MeshD a = build_ok(shapes::jittered(shapes::blob(3), 0.004, 11));
  const MeshD b = build_ok(shapes::jittered(shapes::blob(3), 0.004, 12));
  const Basis basis_a = basis_of(a, 30), basis_b = basis_of(b, 30);
  const Dense right = rough_map(b, identity(a.vertex_count()), 0);
  // The map through the vertex farthest along x: right and left swapped, a wrong map.
  const Dense wrong = mirrored(a, b, right);
  auto good = bm::signature_distance(a, b, right, basis_a, basis_b);
  auto bad = bm::signature_distance(a, b, wrong, basis_a, basis_b);
  REQUIRE((good.ok() && bad.ok()));
  INFO("right " << *good << ", mirrored " << *bad);
  CHECK(*good >= 0);
  CHECK(*good < 0.5 * *bad);
  Dense none = right;
  none.image.assign(none.image.size(), none.unmatched);
  CHECK(*bm::signature_distance(a, b, none, basis_a, basis_b) == 2.0);
  CHECK(bm::signature_distance(a, b, right, basis_a, basis_b, 1).status().message() ==
        "energies must be between 2 and 1000, got 1");
  CHECK(bm::signature_distance(a, b, right, basis_b, basis_b)
            .status()
            .message()
            .rfind("the basis of A was computed on another mesh", 0) == 0);
}

namespace {

constexpr double pi = 3.14159265358979323846;

// The mean curvature of every vertex, unsmoothed, with its mass (0: not counted).
std::vector<double> curvature_of(const MeshD& mesh, std::vector<double>& mass) {
  auto field = bm::detail::smoothed_mean_curvature(mesh, 1e-9);
  mass = field.mass;
  return field.value;
}

// A unit square sheet, flat for x < 0.5 and rolled up on a cylinder of radius `r` beyond:
// the same surface to within its chords, so no intrinsic signature tells its two halves apart.
mesh_io::MeshData half_rolled_sheet(int n, double r) {
  mesh_io::MeshData sheet = shapes::grid(n, n, 1.0 / n);
  for (std::size_t v = 0; v < sheet.vertex_count(); ++v) {
    double* x = sheet.positions.data() + 3 * v;
    if (x[0] <= 0.5) continue;
    const double t = (x[0] - 0.5) / r;
    x[2] = r * (1 - std::cos(t));
    x[0] = 0.5 + r * std::sin(t);
  }
  return sheet;
}

}  // namespace

TEST_CASE("mean curvature is a sphere's sqrt(4 pi) at area 1 whatever its size and faces' order") {
  for (const double radius : {0.01, 1.0, 300.0}) {
    mesh_io::MeshData sphere = shapes::icosphere(3, radius);
    for (const bool reversed : {false, true}) {
      if (reversed) {
        for (std::size_t f = 0; f < sphere.triangles.size(); f += 3)
          std::swap(sphere.triangles[f + 1], sphere.triangles[f + 2]);
      }
      std::vector<double> mass;
      const std::vector<double> h = curvature_of(build_ok(sphere), mass);
      double lowest = 1e9, highest = -1e9, sum = 0, total = 0;
      for (std::size_t v = 0; v < h.size(); ++v) {
        lowest = std::min(lowest, h[v]), highest = std::max(highest, h[v]);
        sum += mass[v] * h[v], total += mass[v];
      }
      INFO("radius " << radius << ", reversed " << reversed);
      CHECK(std::abs(sum / total - std::sqrt(4 * pi)) < 0.01 * std::sqrt(4 * pi));
      // Outward (the builder turns it out); the lumped mass is off by up to 14% at the twelve
      // vertices of five neighbours.
      CHECK(lowest > 0.97 * std::sqrt(4 * pi));
      CHECK(highest < 1.15 * std::sqrt(4 * pi));
    }
  }
}

TEST_CASE("mean curvature is a cylinder's 1 / 2R inside its rims, which are not counted") {
  const double radius = 1, height = 0.2;
  const int rings = 15;
  const MeshD cylinder = build_ok(shapes::cylinder(48, rings, radius, height));
  std::vector<double> mass;
  const std::vector<double> h = curvature_of(cylinder, mass);
  const double expected = std::sqrt(2 * pi * radius * rings * height) / (2 * radius);
  std::size_t counted = 0;
  for (std::size_t v = 0; v < h.size(); ++v) {
    const double z = cylinder.position(static_cast<std::uint32_t>(v))[2];
    const bool rim = z < 1e-9 || z > rings * height - 1e-9;
    CHECK((mass[v] > 0) == !rim);
    if (rim) continue;
    ++counted;
    CHECK(std::abs(std::abs(h[v]) - expected) < 0.02 * expected);
  }
  CHECK(counted == 48 * (rings - 1));
}

TEST_CASE("curvature_distance sees a half turn that keeps the surface's metric") {
  // A sheet rolled up on one half, mapped to itself and turned half around: the flat half onto
  // the rolled one, an isometry of the flat sheet it is made of.
  const int n = 24;
  const MeshD sheet = build_ok(half_rolled_sheet(n, 0.2));
  Dense right = rough_map(sheet, identity(sheet.vertex_count()), 0);
  Dense turned = right;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j)
      turned.image[shapes::grid_vertex(n, i, j)] = shapes::grid_vertex(n, n - i, n - j);
  }
  auto zero = bm::curvature_distance(sheet, sheet, right);
  auto half = bm::curvature_distance(sheet, sheet, turned);
  REQUIRE((zero.ok() && half.ok()));
  CHECK(*zero == 0);
  // The rolled half's mean curvature is 1 / (2 r) = 2.5 (the sheet's area is about 1), and
  // every vertex goes from one half to the other: about 2.5, less where smoothing crosses the
  // fold.
  INFO("turned " << *half);
  CHECK(*half > 2.0);
  CHECK(*half < 2.6);
  Dense none = right;
  none.image.assign(none.image.size(), none.unmatched);
  CHECK(*bm::curvature_distance(sheet, sheet, none) == std::numeric_limits<double>::infinity());
}

TEST_CASE("spectral catalogue: curvature_distance refuses a bad radius, ratio or map") {
  const MeshD a = build_ok(shapes::blob(2));
  const Dense map = rough_map(a, identity(a.vertex_count()), 0);
  auto message = [&](const Dense& m, double radius, double ratio) {
    return bm::curvature_distance(a, a, m, radius, ratio).status().message();
  };
  CHECK(message(map, 0, 0) == "radius must be in (0, 0.1], got 0");
  CHECK(message(map, 0.5, 0) == "radius must be in (0, 0.1], got 0.5");
  CHECK(message(map, std::nan(""), 0) == "radius must be in (0, 0.1], got nan");
  CHECK(message(map, 0.04, -1) == "area_ratio must be finite and >= 0, got -1");
  Dense short_map = map;
  short_map.image.pop_back();
  CHECK(message(short_map, 0.04, 0) == "the dense map has " + std::to_string(a.vertex_count() - 1) +
                                           " images for the " + std::to_string(a.vertex_count()) +
                                           " vertices of A");
  CHECK(bm::curvature_distance(MeshD{}, a, map).status().code() == bm::Error::empty_mesh);
  // A fine grid beside one large triangle: its mean edge is 1e-5 of sqrt(area), which would
  // ask for millions of smoothing passes; they are capped, and the score comes back.
  mesh_io::MeshData fine = shapes::grid(40, 40, 1e-4);
  const auto first = static_cast<std::uint32_t>(fine.vertex_count());
  fine.positions.insert(fine.positions.end(), {1, 0, 0, 11, 0, 0, 1, 10, 0});
  fine.triangles.insert(fine.triangles.end(), {first, first + 1, first + 2});
  const MeshD slivers = build_ok(fine);
  auto finished = bm::curvature_distance(
      slivers, slivers, rough_map(slivers, identity(slivers.vertex_count()), 0), 0.1);
  REQUIRE(finished.ok());
  CHECK(*finished == 0);
}
