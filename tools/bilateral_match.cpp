// bilateral_match: point correspondences between two shapes (paper Section 4.1).
//
//   bilateral_match A B [--features 50] [--top 0.5] [--region path|fuzzy] [--sides 2 --across 2]
//                   [--method consistent|bilateral|geodesic|sihks --scale S] [--threads N]
//                   [--graph edges|unfolded|strips] [--repair] [--dense] [--refine spectral|none]
//                   [--proxy-faces N] [--same-count] [--bridge-holes S]
//
// Prints one line "va vb score" per match, best first: 0-based vertices of A and B, and the
// match's confidence (consistent correspondence, the default), votes (voting) or the
// descriptor distance (geodesic maps, SI-HKS). With --dense, one line
// "va vb" per vertex of A instead, in A's order ("va -" where A has no counterpart on B); with
// --surface, "va vb c0 c1 c2 w0 w1 w2": also the point of B's face (c0, c1, c2) with those
// barycentric weights. Bilateral maps default
// to the oriented layout (MapOptions::oriented()), which won the evaluation; --sides 1
// --across 1 gives the paper's. A mesh of more than --proxy-faces faces (default 20,000) is
// matched on a coarse proxy (proxy.hpp: meshoptimizer's simplifier, when the build has it) and
// the matches lifted back to its vertices; the dense map is always made on the full meshes,
// its landmark rounds tried on the proxies first. The default method is the library's one
// call, bilateral_map::match (with the proxies when there are any), whose dense map is
// refined as a whole (refine_dense, ZoomOut; on the proxies when there are any): --refine
// none gives the map of dense_correspondence alone. It samples the larger shape at the
// smaller one's spacing (MatchOptions::alike); --same-count gives both --features samples.

#include <cstdio>
#include <string>

#include "cli.hpp"
#include "proxy.hpp"
#include "svg.hpp"
#ifdef BILATERAL_MAP_HAVE_SPECTRA
#include "sihks.hpp"
#endif

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_match A B [--features N] [--top F] [--region path|fuzzy] [--sides S]\n"
    "                       [--across A] [--method consistent|bilateral|geodesic|sihks]\n"
    "                       [--scale S] [--threads N] [--graph edges|unfolded|strips] [--repair]\n"
    "                       [--dense] [--refine spectral|none] [--surface] [--svg F] [--ply P]\n"
    "                       [--proxy-faces N] [--same-count] [--bridge-holes S] [-o F]\n"
    "\n"
    "Matches the feature points of mesh A to those of mesh B and prints one line per match,\n"
    "best first: 'va vb score' (0-based vertices; score = the match's confidence in [0, 1] for\n"
    "consistent correspondence, votes for voting, the L1 descriptor distance for geodesic maps\n"
    "and SI-HKS).\n"
    "\n"
    "  --features N   farthest-point samples on the smaller shape (default 50); with\n"
    "                 --method consistent the larger is sampled alike, at the same spacing\n"
    "                 (at most 160: a part's samples then have counterparts on the whole)\n"
    "  --same-count   N samples on each shape (the paper's setting; other methods always)\n"
    "  --top F        print the best fraction F of the matches (default 0.5)\n"
    "  --region R     bilateral map region: path (default) or fuzzy (needs --sides 1)\n"
    "  --sides S --across A   map layout: 2 and 2 by default (oriented: tells left from right;\n"
    "                 see docs/evaluation.md); 1 and 1 is the paper's layout\n"
    "  --method M     consistent (default: bilateral maps, the matches that fit together best by\n"
    "                 the paper's eq. 2-3; on TOSCA's 284 pairs it beats voting, complete and\n"
    "                 partial: docs/evaluation.md), bilateral (the paper's voting over pairs of\n"
    "                 maps), or a single-point baseline: geodesic (nearest geodesic map) or sihks\n"
    "                 (nearest scale-invariant heat kernel signature; needs Eigen and Spectra)\n"
    "  --scale S      geodesic map radius as a fraction of the largest distance (default 0.6)\n"
    "  --bins B --theta T --tau T   descriptor parameters (defaults 20, 0.3, 0.3)\n"
    "  --threads N    worker threads (default 1; 0: all)\n"
    "  --graph G      distances on the mesh edges (default), or with unfolded arcs: unfolded\n"
    "                 (one ring) or strips (up to 3 edges crossed); docs/conventions.md\n"
    "  --repair       drop faces on non-manifold edges and weld coincident vertices\n"
    "  --bridge-holes S  distances cross holes whose rim is shorter than S sqrt(area) and lies\n"
    "                 across the surface (BuildOptions::bridge_holes; default 0: none; 2 was\n"
    "                 studied on holed parts: docs/evaluation.md)\n"
    "  --dense        map every vertex of A: one line 'va vb' per vertex in A's order, 'va -'\n"
    "                 where A has no counterpart (docs/matching.md)\n"
    "  --refine R     with --dense and --method consistent: spectral (default: the map\n"
    "                 refined as a whole in both shapes' Laplace-Beltrami bases, ZoomOut;\n"
    "                 about 1 s per 5K-vertex shape) or none (dense_correspondence's map)\n"
    "  --surface      with --dense: 'va vb c0 c1 c2 w0 w1 w2', adding the point of the face\n"
    "                 (c0, c1, c2) of B with weights w (DenseOptions::surface_points)\n"
    "  --svg F        with --dense: A and B side by side, B coloured by position and A by the\n"
    "                 colours of its images (grey: unmatched)\n"
    "  --ply P        with --dense: the same colours as P_a.ply and P_b.ply (MeshLab)\n"
    "  --proxy-faces N  match a mesh of more than N faces (default 20000) on a copy simplified\n"
    "                 to about N faces (meshoptimizer; the matches are lifted back to the full\n"
    "                 mesh, and the dense map is made on it); 0: always the full mesh\n"
    "  -o, --output F write the matches to F instead of standard output\n";

namespace {

// The dense map's pictures (svg::dense_colors): the SVG and/or the two PLY files.
bool draw_dense(const mesh_io::MeshData& a, const mesh_io::MeshData& b,
                const bm::DenseCorrespondence<double, std::uint32_t>& map,
                const std::string& picture, const std::string& ply) {
  const svg::DenseColors colors = svg::dense_colors(a, b, map.image, map.unmatched);
  bool ok = true;
  if (!picture.empty()) {
    ok = svg::draw_dense(picture, a, b, colors,
                         "Dense correspondence: B coloured by position (right), A by the colours "
                         "of its images (left)");
    if (!ok)
      std::fprintf(stderr, "bilateral_match: %s: cannot write the picture\n", picture.c_str());
  }
  if (ok && !ply.empty()) {
    ok = svg::write_colored_ply(ply + "_a.ply", a, colors.a) &&
         svg::write_colored_ply(ply + "_b.ply", b, colors.b);
    if (!ok)
      std::fprintf(stderr, "bilateral_match: %s_a.ply, %s_b.ply: cannot write\n", ply.c_str(),
                   ply.c_str());
  }
  return ok;
}

// The feature points' maps (cli::describe), or their SI-HKS (sihks.hpp).
bm::Result<cli::Maps> describe(const mesh_io::MeshData& data, const cli::MeshD& mesh,
                               const cli::Fields& fields, const cli::Method& method,
                               const bm::Execution& batch) {
#ifdef BILATERAL_MAP_HAVE_SPECTRA
  if (method.family == cli::Family::sihks) return sihks::describe(data, fields.sources);
#else
  (void)data;
#endif
  return cli::describe(mesh, fields, method, batch);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  std::size_t features = 50;
  double top = 0.5;
  cli::Method method;
  method.options = bm::MapOptions::oriented();
  method.consistent = true;
  bm::Execution batch;
  cli::Loading loading;
  std::string output;
  bool dense = false, surface = false, refine = true, same_count = false;
  std::size_t proxy_faces = 20000;
  std::string picture, ply;
  cli::Arguments args(argc, argv, "bilateral_match");
  while (args.next()) {
    cli::Flag flag = args.map_layout(method.options);
    if (flag == cli::Flag::other) flag = args.threads(batch);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::other) flag = args.loading(loading);
    if (flag == cli::Flag::other) flag = args.features(features);
    if (flag == cli::Flag::other) flag = args.top(top);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    std::string v;
    if (args.help(usage)) return 0;
    if (args.is("--method")) {
      if (!args.value(v) ||
          (v != "consistent" && v != "bilateral" && v != "geodesic" && v != "sihks")) {
        return args.usage_error("--method is consistent, bilateral, geodesic or sihks");
      }
      method.family = v == "geodesic" ? cli::Family::geodesic
                      : v == "sihks"  ? cli::Family::sihks
                                      : cli::Family::bilateral;
      method.consistent = v == "consistent";
    } else if (args.is("--dense")) {
      dense = true;
    } else if (args.is("--refine")) {
      if (!args.value(v) || (v != "spectral" && v != "none"))
        return args.usage_error("--refine is spectral or none");
      refine = v == "spectral";
    } else if (args.is("--surface")) {
      surface = true;
    } else if (args.is("--same-count")) {
      same_count = true;
    } else if (args.is("--svg")) {
      if (!args.value(picture)) return args.usage_error("--svg needs a file name");
    } else if (args.is("--ply")) {
      if (!args.value(ply)) return args.usage_error("--ply needs a file name prefix");
    } else if (args.is("--proxy-faces")) {
      if (!args.size_value(proxy_faces))
        return args.usage_error("--proxy-faces needs an integer (0: no proxy)");
    } else if (args.is("--scale")) {
      if (!args.number_value(method.scale) || !(method.scale > 0))
        return args.usage_error("--scale needs a number > 0");
    } else if (args.is_option()) {
      return args.usage_error("unknown option " + args.current());
    } else {
      meshes.push_back(args.current());
    }
  }
  if (meshes.size() != 2) return args.usage_error("give exactly two meshes, A and B");
  if (dense && method.family != cli::Family::bilateral)
    return args.usage_error("--dense needs --method bilateral");
#ifndef BILATERAL_MAP_HAVE_SPECTRA
  if (method.family == cli::Family::sihks) {
    std::fprintf(stderr,
                 "bilateral_match: --method sihks: this build has no eigen-solver (it needs Eigen "
                 "and Spectra; Debian: "
                 "libeigen3-dev libspectra-dev)\n");
    return 1;
  }
#endif
  if (!dense && (!picture.empty() || !ply.empty() || surface))
    return args.usage_error("--svg, --ply and --surface go with --dense");
  cli::MeshD mesh[2];
  mesh_io::MeshData data[2];
  proxy::Library proxies[2];
  proxy::Proxy coarse[2];  // the simplified meshes' data (SI-HKS reads it)
  bool simplified[2] = {false, false};
  for (int s = 0; s < 2; ++s) {
    const std::string& name = meshes[static_cast<std::size_t>(s)];
    if (!cli::load_mesh(name, loading, "bilateral_match", mesh[s], &data[s])) return 1;
    const std::size_t faces = mesh[s].face_count();
    const bool wanted = proxy_faces > 0 && faces > proxy_faces;
    if (wanted && !proxy::available()) {
      std::fprintf(stderr,
                   "bilateral_match: %s: %zu faces matched on the full mesh (this build has no "
                   "meshoptimizer for a proxy; Debian: libmeshoptimizer-dev)\n",
                   name.c_str(), faces);
    }
    simplified[s] = wanted && proxy::simplify(data[s], proxy_faces, coarse[s]);
    if (simplified[s]) {
      auto built = proxy::library_proxy(mesh[s], &coarse[s], loading);
      if (!built) {
        std::fprintf(stderr, "bilateral_match: %s: its proxy: %s (--proxy-faces 0: no proxy)\n",
                     name.c_str(), built.status().message().c_str());
        return 1;
      }
      proxies[s] = std::move(*built);
      std::fprintf(stderr,
                   "bilateral_match: %s: matched on a proxy of %zu faces (of %zu; --proxy-faces 0 "
                   "for the full mesh)\n",
                   name.c_str(), proxies[s].mesh.face_count(), faces);
    }
  }
  // With a proxy for either mesh, both are matched through proxies (a mesh without one is its
  // own).
  const bool through_proxies = simplified[0] || simplified[1];
  for (int s = 0; s < 2 && through_proxies; ++s) {
    if (!simplified[s]) proxies[s] = *proxy::library_proxy(mesh[s], nullptr, loading);
  }
  // A surface with orientation seams (--repair on one that is not orientable) has no left and
  // right: both shapes get one-sided maps, as bm::match does, rather than a refusal.
  bool seams = false;
  for (int s = 0; s < 2; ++s) {
    seams = seams || mesh[s].report().orientation_seams > 0 ||
            (through_proxies && proxies[s].mesh.report().orientation_seams > 0);
  }
  if (seams && method.options.sides == 2) {
    method.options.sides = 1;
    std::fprintf(stderr,
                 "bilateral_match: a shape has orientation seams: both got one-sided "
                 "maps (--sides 1)\n");
  }
  bm::Result<proxy::Matches> matches = bm::Status(bm::Error::invalid_argument, "not made");
  bm::Result<proxy::Dense> map = bm::Status(bm::Error::invalid_argument, "not asked");
  if (method.consistent) {
    // The library's one call does what this tool does by default.
    bm::MatchOptions options;
    options.samples = features;
    options.alike = !same_count;
    options.maps = method.options;
    options.consistent = method.consistency;
    options.dense = dense;
    options.refine = refine;
    options.dense_options.surface_points = surface;  // every match a landmark (top 1)
    options.execution = batch;
    options.execution.progress = cli::progress_line("bilateral_match");
    auto found = through_proxies ? bm::match(mesh[0], mesh[1], proxies[0], proxies[1], options)
                                 : bm::match(mesh[0], mesh[1], options);
    if (!found) {
      std::fprintf(stderr, "bilateral_match: %s\n", found.status().message().c_str());
      return 1;
    }
    if (found->low_confidence) {
      std::fprintf(stderr,
                   "bilateral_match: low confidence: the correspondence found is likely wrong or "
                   "covers little of A (%.2f of its area)\n",
                   static_cast<double>(found->coverage));
    }
    matches = std::move(found->matches);
    map = std::move(found->dense);
  } else {
    cli::Maps maps[2];
    cli::Fields kept[2];
    for (int s = 0; s < 2; ++s) {
      const std::string& name = meshes[static_cast<std::size_t>(s)];
      const cli::MeshD& sparse = through_proxies ? proxies[s].mesh : mesh[s];
      bm::SamplingOptions at_most;  // a shape with fewer vertices gets them all, as in match()
      at_most.spacing = bm::every_vertex_spacing;
      auto fields = bm::farthest_point_fields(sparse, features, at_most, batch);
      if (!fields) {
        std::fprintf(stderr, "bilateral_match: %s: %s\n", name.c_str(),
                     fields.status().message().c_str());
        return 1;
      }
      bm::Execution with_progress = batch;
      with_progress.progress = cli::progress_line("bilateral_match: maps of " + name);
      const mesh_io::MeshData& sparse_data = simplified[s] ? coarse[s].mesh : data[s];
      auto described = describe(sparse_data, sparse, *fields, method, with_progress);
      if (!described) {
        std::fprintf(stderr, "bilateral_match: %s\n", described.status().message().c_str());
        return 1;
      }
      maps[s] = std::move(*described);
      kept[s] = std::move(*fields);
    }
    auto found = cli::correspond(maps[0], kept[0], maps[1], kept[1], method, batch);
    matches = found && through_proxies
                  ? bm::lift_matches(*found, proxies[0], mesh[0], proxies[1], mesh[1])
                  : found;
    if (matches && dense) {
      bm::DenseOptions options;  // every match a landmark (top 1: docs/evaluation.md)
      options.surface_points = surface;
      map =
          through_proxies
              ? proxy::dense_map(mesh[0], mesh[1], &proxies[0], &proxies[1], *found, options, batch)
              : proxy::dense_map(mesh[0], mesh[1], nullptr, nullptr, *found, options, batch);
    }
  }
  if (!matches) {
    std::fprintf(stderr, "bilateral_match: %s\n", matches.status().message().c_str());
    return 1;
  }
  if (dense && !map) {
    std::fprintf(stderr, "bilateral_match: %s\n", map.status().message().c_str());
    return 1;
  }
  if (dense && !method.consistent && map->low_confidence) {
    std::fprintf(
        stderr,
        "bilateral_match: low confidence: fewer than 3 of the dense map's landmarks agree, or "
        "most of its image turns over\n");
  }
  if (dense && (!picture.empty() || !ply.empty()) &&
      !draw_dense(data[0], data[1], *map, picture, ply))
    return 1;
  std::FILE* out = cli::open_output(output, "bilateral_match");
  if (!out) return 1;
  for (std::size_t v = 0; dense && v < map->image.size(); ++v) {
    if (map->image[v] == map->unmatched) {
      std::fprintf(out, "%zu -\n", v);
    } else if (surface && map->face[v] != map->no_face) {
      // The caller's triangle (B's file), its corners in the file's order.
      const std::uint32_t* c = data[1].triangles.data() + 3 * map->face[v];
      const auto& w = map->barycentric[v];
      std::fprintf(out, "%zu %u %u %u %u %.9g %.9g %.9g\n", v, map->image[v], c[0], c[1], c[2],
                   w[0], w[1], w[2]);
    } else {
      std::fprintf(out, "%zu %u\n", v, map->image[v]);
    }
  }
  const std::size_t count = dense ? 0 : cli::top_count(matches->size(), top);
  for (std::size_t k = 0; k < count; ++k) {
    const auto& m = (*matches)[k];
    if (method.family != cli::Family::bilateral) {
      std::fprintf(out, "%u %u %.9g\n", m.a, m.b, m.distance);
    } else if (method.consistent) {
      std::fprintf(out, "%u %u %.9g\n", m.a, m.b, m.score);
    } else {
      std::fprintf(out, "%u %u %zu\n", m.a, m.b, m.votes);
    }
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "bilateral_match: writing the matches failed\n");
  return written ? 0 : 1;
}
