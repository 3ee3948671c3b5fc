// The README's first example: match two shapes, sparse then dense. The meshes are the demo's
// figure and a re-posed copy (support/figure.hpp); in your code they are your own buffers.
#include <bilateral_map/bilateral_map.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "figure.hpp"

namespace bm = bilateral_map;
using Vec3 = std::array<float, 3>;

int match(const std::vector<Vec3>& verts_a, const std::vector<std::uint32_t>& idx_a,
          const std::vector<Vec3>& verts_b, const std::vector<std::uint32_t>& idx_b) {
  // README, "A first example", from here:
  using Mesh = bm::Mesh<float, std::uint32_t>;
  auto a = Mesh::build(verts_a.data(), verts_a.size(), idx_a.data(), idx_a.size());
  auto b = Mesh::build(verts_b.data(), verts_b.size(), idx_b.data(), idx_b.size());
  if (!a || !b) return std::fprintf(stderr, "%s\n", (a ? b : a).status().message().c_str()), 1;
  auto fields_a = bm::farthest_point_fields(*a, 50);  // 50 samples and their distance fields
  auto fields_b = bm::farthest_point_fields(*b, 50);
  if (!fields_a || !fields_b) return 1;
  const auto layout = bm::MapOptions::oriented();  // tells left from right; {} for the paper's
  auto maps_a = bm::bilateral_maps(*a, *fields_a, layout);  // all 2,450 ordered pairs
  auto maps_b = bm::bilateral_maps(*b, *fields_b, layout);
  if (!maps_a || !maps_b) return 1;
  // The matches that fit together best (the paper's eq. 2-3); vote_correspondence is 4.1's.
  auto matches = bm::consistent_correspondence(*maps_a, *fields_a, *maps_b, *fields_b);
  if (!matches) return 1;
  for (const auto& m : *matches) std::printf("%u -> %u (score %.2f)\n", m.a, m.b, double(m.score));
  auto dense = bm::dense_correspondence(*a, *b, *matches);  // every vertex
  // README example ends.
  if (!dense) return std::fprintf(stderr, "%s\n", dense.status().message().c_str()), 1;
  std::size_t mapped = 0;
  for (const std::uint32_t w : dense->image) mapped += w != dense->unmatched;
  std::printf("%zu matches; %zu of %zu vertices of A mapped onto B\n", matches->size(), mapped,
              dense->image.size());
  return 0;
}

int main() {
  const mesh_io::MeshData rest = figure::make();
  const mesh_io::MeshData posed = figure::pose(rest, {-0.9, 0.6, 0.45, -0.35});
  auto vertices = [](const mesh_io::MeshData& data) {
    std::vector<Vec3> out(data.vertex_count());
    for (std::size_t v = 0; v < out.size(); ++v) {
      for (std::size_t k = 0; k < 3; ++k) out[v][k] = static_cast<float>(data.positions[3 * v + k]);
    }
    return out;
  };
  const std::vector<std::uint32_t> indices(rest.triangles.begin(), rest.triangles.end());
  return match(vertices(rest), indices, vertices(posed), indices);
}
