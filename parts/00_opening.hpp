// bilateral_map.hpp - bilateral maps for partial shape matching, in one header.
//
// Implements the descriptor of O. van Kaick, H. Zhang, G. Hamarneh, "Bilateral Maps for
// Partial Matching", Computer Graphics Forum 2013: a histogram of face areas over the region
// of interest (ROI) that lies between two surface points p and q, binned by geodesic
// distance from p. Also the paper's applications: correspondence by voting (Section 4.1)
// and shape retrieval (Section 4.2), and its single-point baseline (the geodesic map).
//
// MIT License. Copyright (c) 2026 the bilateral_map developers. See LICENSE.
//
// Usage: #include "bilateral_map.hpp" (C++17, standard library only, no exceptions needed).
//
//   using Mesh = bilateral_map::Mesh<double, std::uint32_t>;
//   auto a = Mesh::build(vertices_a, na, indices_a, ma), b = Mesh::build(...);
//   if (!a || !b) { std::puts((a ? b : a).status().message().c_str()); return 1; }
//   auto c = bilateral_map::match(*a, *b);  // sparse matches and every vertex of A on B
//   if (!c) { std::puts(c.status().message().c_str()); return 1; }
//   // c->matches, c->dense.image[v], c->coverage, c->low_confidence
//
// Or step by step:
//
//   auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build(vertices, nv, indices, ni);
//   if (!mesh) { std::puts(mesh.status().message().c_str()); return 1; }
//   auto fields = bilateral_map::farthest_point_fields(*mesh, 50);
//   if (!fields) { std::puts(fields.status().message().c_str()); return 1; }
//   auto maps = bilateral_map::bilateral_maps(*mesh, *fields);  // check it before use, too
//
// Macros the user may define before including:
//   BILATERAL_MAP_ASSERT(condition)  checks programmer errors in the unchecked accessors (a
//                                    vertex out of range, ...). Default: assert(condition). A
//                                    Result read while it holds an error stops in every build.
//   BILATERAL_MAP_EXTERN_TEMPLATES   the instances for float and double with uint32_t and
//                                    int32_t indices are extern, compiled once in the unit
//                                    that also defines BILATERAL_MAP_INSTANTIATE (section 18)
//   BILATERAL_MAP_NO_THREADS         for platforms without std::thread: <thread> is not
//                                    included and every batch runs on the caller's thread,
//                                    whatever Execution::threads says (the results are
//                                    the same for every thread count anyway).
//
// Contents, in the order data flows. Each section's declarations come first, in this order,
// then its definitions in the same order; the source is parts/NN_name.hpp (declarations) and
// parts/NN_name_impl.hpp (definitions), assembled by scripts/assemble.py; the map of how the
// types fit together is docs/architecture.md.
//   1. configuration and version         8. descriptor (bilateral map, geodesic map)
//   2. errors as values                  9. map sets (all pairs from shared fields)
//   3. execution (threads, progress)    10. matching (voting, nearest descriptor)
//   4. vertex and index adaptation      11. consistent correspondence (eq. 2-3)
//   5. mesh (validation, half-edges)    12. retrieval (set distance, rankings, collections)
//   6. geodesics (binary heap, Dijkstra) 13. signature files
//   7. sampling (farthest points)       14. dense correspondence, proxies
//                                       15. spectral basis (Laplace-Beltrami eigenpairs)
//                                       16. spectral refinement of the dense map (ZoomOut)
//                                       17. one call: match()
//                                       18. compiled once: explicit instances

#ifndef BILATERAL_MAP_HPP_INCLUDED
#define BILATERAL_MAP_HPP_INCLUDED
