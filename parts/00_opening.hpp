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
//   auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build(vertices, nv, indices, ni);
//   if (!mesh) { std::puts(mesh.status().message().c_str()); return 1; }
//   auto fields = bilateral_map::farthest_point_fields(*mesh, 50);
//   if (!fields) { std::puts(fields.status().message().c_str()); return 1; }
//   auto maps = bilateral_map::bilateral_maps(*mesh, *fields);  // check it before use, too
//
// Macros the user may define before including:
//   BILATERAL_MAP_ASSERT(condition)  checks programmer errors (a Result read while it holds
//                                    an error, ...). Default: assert(condition).
//   BILATERAL_MAP_NO_THREADS         for platforms without std::thread: <thread> is not
//                                    included and every batch runs on the caller's thread,
//                                    whatever BatchOptions::threads says (the results are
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
//   7. sampling (farthest points)       14. dense correspondence

#ifndef BILATERAL_MAP_HPP_INCLUDED
#define BILATERAL_MAP_HPP_INCLUDED
