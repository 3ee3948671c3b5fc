// proxy.hpp - coarse proxies for the tools: a mesh simplified to about N faces by
// meshoptimizer's meshopt_simplify (Debian: libmeshoptimizer-dev), which keeps a subset of the
// original vertices, so each proxy vertex stands for one full vertex (bilateral_map's Proxy and
// lift_matches take the proxy's matches back through that list). Optional: built without
// meshoptimizer (BILATERAL_MAP_HAVE_MESHOPTIMIZER undefined), available() is false and the
// tools work on the full mesh.

#ifndef BILATERAL_MAP_SUPPORT_PROXY_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_PROXY_HPP_INCLUDED

#include <cstdint>
#include <vector>

#include "cli.hpp"
#include "mesh_io.hpp"

#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace proxy {

struct Proxy {
  mesh_io::MeshData mesh;
  std::vector<std::uint32_t> full_vertex;  // per proxy vertex, the full mesh's vertex
};

inline bool available() {
#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
  return true;
#else
  return false;
#endif
}

// The mesh simplified to about `faces` faces (topology kept: meshopt_simplify, not its sloppy
// variant), its vertices renumbered densely in the full mesh's order. False when
// meshoptimizer is not available.
inline bool simplify(const mesh_io::MeshData& full, std::size_t faces, Proxy& out) {
#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
  std::vector<float> positions(full.positions.begin(), full.positions.end());
  std::vector<unsigned int> kept(full.triangles.size());
  // A target error of 1 (the mesh's whole extent) lets the face count decide where to stop.
  const std::size_t count =
      meshopt_simplify(kept.data(), full.triangles.data(), full.triangles.size(), positions.data(),
                       full.vertex_count(), 3 * sizeof(float), 3 * faces, 1.0f, 0, nullptr);
  kept.resize(count);
  std::vector<std::uint32_t> proxy_of(full.vertex_count(), 0xffffffffu);
  for (const unsigned int v : kept) proxy_of[v] = 0;
  out = Proxy{};
  for (std::size_t v = 0; v < full.vertex_count(); ++v) {
    if (proxy_of[v] != 0) continue;
    proxy_of[v] = static_cast<std::uint32_t>(out.full_vertex.size());
    out.full_vertex.push_back(static_cast<std::uint32_t>(v));
    const double* at = full.positions.data() + 3 * v;
    out.mesh.positions.insert(out.mesh.positions.end(), at, at + 3);
  }
  out.mesh.triangles.reserve(kept.size());
  for (const unsigned int v : kept) out.mesh.triangles.push_back(proxy_of[v]);
  return true;
#else
  (void)full, (void)faces, (void)out;
  return false;
#endif
}

// The proxy as a mesh for the sparse stage, on `loading`'s graph, with the repairs a
// simplifier's output may need (non-manifold edges dropped, coincident vertices welded).
inline bilateral_map::Result<cli::MeshD> build(const Proxy& p, cli::Loading loading) {
  loading.repair = true;
  return cli::MeshD::build_strided(p.mesh.positions.data(), p.mesh.vertex_count(),
                                   3 * sizeof(double), p.mesh.triangles.data(),
                                   p.mesh.triangles.size(), loading.build_options());
}

// The list of a mesh matched as it is: vertex v stands for itself.
inline std::vector<std::uint32_t> identity(std::size_t vertex_count) {
  std::vector<std::uint32_t> out(vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) out[v] = static_cast<std::uint32_t>(v);
  return out;
}

using Matches = bilateral_map::Matches<double, std::uint32_t>;
using Dense = bilateral_map::DenseCorrespondence<double, std::uint32_t>;
using Library = bilateral_map::Proxy<double, std::uint32_t>;

// The library's proxy of a full mesh: `simplified` built (proxy::build), or without one
// (nullptr) a copy of the full mesh itself, vertex v standing for v.
inline bilateral_map::Result<Library> library_proxy(const cli::MeshD& full, const Proxy* simplified,
                                                    const cli::Loading& loading) {
  if (simplified == nullptr) return Library{full, identity(full.vertex_count())};
  auto built = build(*simplified, loading);
  if (!built) return built.status();
  return Library{std::move(*built), simplified->full_vertex};
}

// The dense map of full meshes A and B from the matches of the sparse stage: made on the full
// meshes directly when neither has a proxy (the matches are theirs), else (both proxies given)
// from matches of the proxies (bilateral_map's dense_correspondence with proxies: the
// refinement rounds tried on the proxies first).
inline bilateral_map::Result<Dense> dense_map(const cli::MeshD& full_a, const cli::MeshD& full_b,
                                              const Library* proxy_a, const Library* proxy_b,
                                              const Matches& matches,
                                              const bilateral_map::DenseOptions& options,
                                              const bilateral_map::Execution& execution = {}) {
  if (proxy_a == nullptr && proxy_b == nullptr)
    return bilateral_map::dense_correspondence(full_a, full_b, matches, options, execution);
  return bilateral_map::dense_correspondence(full_a, full_b, *proxy_a, *proxy_b, matches, options,
                                             execution);
}

}  // namespace proxy

#endif  // BILATERAL_MAP_SUPPORT_PROXY_HPP_INCLUDED
