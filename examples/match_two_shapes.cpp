// The README's first example: match two shapes in one call, sparse then dense. The meshes are the
// demo's figure and a re-posed copy (support/figure.hpp); in your code they are your own buffers.
#include <bilateral_map/bilateral_map.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "figure.hpp"

namespace bm = bilateral_map;
using Vec3 = std::array<float, 3>;

int match_shapes(const std::vector<Vec3>& verts_a, const std::vector<std::uint32_t>& idx_a,
                 const std::vector<Vec3>& verts_b, const std::vector<std::uint32_t>& idx_b) {
  // README, "A first example", from here:
  using Mesh = bm::Mesh<float, std::uint32_t>;
  auto a = Mesh::build(verts_a.data(), verts_a.size(), idx_a.data(), idx_a.size());
  auto b = Mesh::build(verts_b.data(), verts_b.size(), idx_b.data(), idx_b.size());
  if (!a || !b) return std::fprintf(stderr, "%s\n", (a ? b : a).status().message().c_str()), 1;
  bm::MatchOptions options;             // every stage's options, the recommended ones by default
  options.execution.threads = 2;        // 0: every core
  auto c = bm::match(*a, *b, options);  // samples, maps, matches (eq. 2-3), every vertex
  if (!c) return std::fprintf(stderr, "%s\n", c.status().message().c_str()), 1;
  for (const auto& m : c->matches)
    std::printf("%u -> %u (score %.2f)\n", m.a, m.b, double(m.score));
  const std::vector<std::uint32_t>& image = c->dense.image;  // per vertex of A: B's, or unmatched
  // README example ends.
  std::size_t mapped = 0;
  for (const std::uint32_t w : image) mapped += w != c->dense.unmatched;
  std::printf("%zu matches; %zu of %zu vertices of A mapped onto B; coverage %.2f%s\n",
              c->matches.size(), mapped, image.size(), double(c->coverage),
              c->low_confidence ? " (low confidence)" : "");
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
  return match_shapes(vertices(rest), indices, vertices(posed), indices);
}
