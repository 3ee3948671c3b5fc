// Reproducible results: bit-identical across runs and thread counts; the same normalised
// descriptors whatever the scale or position of the shape.

#include "helpers.hpp"

namespace {

mesh_io::MeshData shape() { return shapes::jittered(shapes::blob(3), 0.004, 21); }

bm::MapSet<double, std::uint32_t> maps_of(const MeshD& mesh, unsigned threads,
                                          bm::Region region = bm::Region::path) {
  bm::Execution batch;
  batch.threads = threads;
  auto fields = bm::farthest_point_fields(mesh, 10, bm::SamplingOptions{}, batch);
  bm::MapOptions options;
  options.region = region;
  auto maps = bm::bilateral_maps(mesh, *fields, options, nullptr, batch);
  REQUIRE(maps.ok());
  return std::move(*maps);
}

}  // namespace

TEST_CASE("descriptors, matches and rankings are bit-identical across runs and thread counts") {
  const MeshD a = build_ok(shape());
  const MeshD b = build_ok(shapes::jittered(shapes::blob(3), 0.01, 22));
  const auto first = maps_of(a, 1), other = maps_of(b, 1);
  const auto matches = bm::vote_correspondence(first, other);
  std::vector<bm::MapSet<double, std::uint32_t>> collection = {
      first, other, maps_of(build_ok(shapes::icosphere(3)), 1)};
  for (unsigned threads : {1u, 2u, 4u}) {
    const MeshD again = build_ok(shape());  // a fresh build, too
    const auto maps = maps_of(again, threads);
    CHECK(maps.values == first.values);
    CHECK(maps.states == first.states);
    CHECK(maps.points == first.points);
    bm::Execution batch;
    batch.threads = threads;
    const auto m = bm::vote_correspondence(maps, other, batch);
    REQUIRE(m->size() == matches->size());
    for (std::size_t k = 0; k < m->size(); ++k) {
      CHECK((*m)[k].a == (*matches)[k].a);
      CHECK((*m)[k].b == (*matches)[k].b);
      CHECK((*m)[k].votes == (*matches)[k].votes);
    }
    for (const bm::RankingOptions& options :
         {bm::RankingOptions::paper(), bm::RankingOptions::hub_aware()}) {
      const auto r = bm::rank_collection(maps, collection, options, batch);
      const auto once = bm::rank_collection(first, collection, options);
      REQUIRE(r->size() == once->size());
      for (std::size_t k = 0; k < r->size(); ++k) {
        CHECK((*r)[k].shape == (*once)[k].shape);
        CHECK((*r)[k].score == (*once)[k].score);
        CHECK((*r)[k].distance == (*once)[k].distance);
      }
    }
  }
}

TEST_CASE("the same normalised descriptors at 1e-4 and 1e4 scale and far from the origin") {
  const mesh_io::MeshData data = shape();
  const std::vector<std::uint32_t> points = {5, 60, 300, 401, 555};
  auto reference_maps = [&](const mesh_io::MeshData& d, bm::Region region) {
    const MeshD mesh = build_ok(d);
    bm::MapOptions options;
    options.region = region;
    return *bm::bilateral_maps(mesh, *bm::geodesic_fields(mesh, points), options);
  };
  for (bm::Region region : {bm::Region::path, bm::Region::fuzzy}) {
    const auto expected = reference_maps(data, region);
    // The shape is about 3 units across: "far" is a thousand shape sizes away.
    for (const auto& placement :
         {std::pair<double, double>{1e-4, 0}, {1e4, 0}, {1.0, 3000}, {1e-4, 0.3}, {1e4, 3e7}}) {
      const double scale = placement.first,
                   offset = placement.second;  // not bindings: the checks capture them
      mesh_io::MeshData moved = data;
      for (std::size_t i = 0; i < moved.positions.size(); ++i)
        moved.positions[i] = moved.positions[i] * scale + offset;
      const auto maps = reference_maps(moved, region);
      double worst = 0;
      for (std::size_t k = 0; k < maps.values.size(); ++k)
        worst = std::max(worst, std::abs(maps.values[k] - expected.values[k]));
      CHECK(maps.states == expected.states);
      CHECK_MESSAGE(worst < 1e-9, "scale " << scale << " offset " << offset << " worst " << worst);
    }
  }
}
