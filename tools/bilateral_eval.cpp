// bilateral_eval: the paper's Section 4 experiments on the datasets with ground truth.
//
//   bilateral_eval [--data ../shared/data/tosca5k] [--scape ../shared/data/scape]
//                  [--output results] [--features 50] [--top 0.5] [--study-every 8]
//                  [--threads 2] [--every K] [--pairs N] [--sides 2 --across 2] [--remeshed]
//
// 1. Correspondence error (Figure 11): every test pair (A, B). On TOSCA (a), (b): A complete,
//    cut by a plane (20%, 40%, 60% of the area removed) or with holes; on SCAPE (c), (d):
//    complete shapes, each model against its partner in pairs.txt. Bilateral maps (path,
//    fuzzy, and the oriented layout of --sides/--across; path and oriented also on the strips
//    graph) against the paper's single-point baselines: geodesic maps at 20..100% scale and
//    SI-HKS (when built with Eigen and Spectra). Error of a match = geodesic distance on B
//    (edge graph, for every method) from the matched vertex to the ground truth,
//    / sqrt(area B); with and without symmetric flips (dataset.hpp: where they come from).
//    Bilateral rows: the paper's voting (path, fuzzy, oriented) and consistent correspondence
//    (eq. 2-3, oriented maps), whose matches lie on B's mesh and are measured from there.
//    With --remeshed, both datasets also get bilateral_dense_eval's re-tessellated parts
//    (remesh.hpp: a third by a plane cut, a fifth by a geodesic ball, half in 24 holes), whose
//    vertices lie on edges of the shape: a match's error is interpolated between the ground
//    truth of the edge's ends.
// 2. theta x bins study (Figure 13) and sides x across x theta study on the TOSCA 40% cuts,
//    over every k-th test pair; a study of consistent correspondence's alpha, candidates and
//    neighbours on every k-th pair of TOSCA (complete, cut 40%, holes) and SCAPE.
// 3. Retrieval hit rates (Table 1): complete and partial TOSCA queries against the complete
//    shapes, with the paper's and the oriented signatures.
//
// Writes OUTPUT/curves.csv, OUTPUT/scape_curves.csv, OUTPUT/study.csv,
// OUTPUT/layout_study.csv, OUTPUT/retrieval.csv and OUTPUT/summary.md. "--scape none" skips
// SCAPE.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "dataset.hpp"
#include "partial.hpp"
#include "remesh.hpp"
#include "svg.hpp"
#ifdef BILATERAL_MAP_HAVE_SPECTRA
#include "sihks.hpp"
#endif

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_eval [--data DIR] [--scape DIR] [--output DIR] [--features N] [--top F]\n"
    "                      [--study-every K] [--threads N] [--every K] [--pairs N] [--sides S]\n"
    "                      [--across A] [--remeshed]\n"
    "\n"
    "Runs the correspondence, theta x bins and retrieval experiments of the paper on a\n"
    "dataset laid out as ../shared/data/tosca5k (NAME.off, corres/NAME.vts, corres/NAME.sym.vts,\n"
    "test_pairs.txt), and the correspondence experiment on one laid out as ../shared/data/scape\n"
    "(meshNNN.off with one vertex numbering, pairs.txt, landmarks.pid, landmarks_sym_pairs.txt);\n"
    "writes curves.csv, scape_curves.csv, study.csv, layout_study.csv, retrieval.csv and\n"
    "summary.md to the output directory (default: results).\n"
    "\n"
    "  --scape DIR      the SCAPE-layout dataset (default ../shared/data/scape; none: skip it)\n"
    "  --features N     feature points per shape (default 50)\n"
    "  --top F          fraction of the matches evaluated, best first (default 0.5)\n"
    "  --study-every K  theta x bins study on every K-th test pair (default 8; 0: skip)\n"
    "  --every K        only every K-th test pair of each dataset (default 1: all)\n"
    "  --pairs N        only the first N test pairs (of those) of each dataset (default: all)\n"
    "  --sides S --across A   the layout of the oriented rows (default 2 and 2: the preset)\n"
    "  --remeshed       also the re-tessellated parts of bilateral_dense_eval --remeshed (a\n"
    "                   third, a fifth, half in holes) of both datasets (needs meshoptimizer)\n"
    "  --threads N      worker threads (default 2)\n";

using dataset::Shape;

// For every vertex, the ground-truth point nearest to it (geodesically): a multi-source
// search from the listed vertices, labels carried down the shortest-path tree (README of the
// TOSCA data). Where every vertex is a ground-truth point (SCAPE), the vertex itself.
std::vector<std::uint32_t> nearest_samples(const Shape& shape, bool every_vertex) {
  const cli::MeshD& mesh = shape.mesh;
  const std::vector<std::uint32_t>& vts = shape.truth;
  if (every_vertex) return vts;
  std::vector<std::uint32_t> first(mesh.vertex_count(), 0xffffffffu);
  for (std::size_t i = vts.size(); i-- > 0;)
    first[mesh.canonical_vertex(vts[i])] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> sources;
  for (std::size_t v = 0; v < first.size(); ++v)
    if (first[v] != 0xffffffffu) sources.push_back(static_cast<std::uint32_t>(v));
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  std::vector<std::uint32_t> label(mesh.vertex_count(), 0);
  if (!solver.run(sources.data(), sources.size()).ok()) return label;
  for (const auto v : solver.settled()) {
    const auto pred = solver.predecessor_id(v);
    label[v] = pred == bm::no_id ? first[v] : label[pred];
  }
  for (std::size_t v = 0; v < label.size(); ++v)
    label[v] = label[mesh.canonical_vertex(static_cast<std::uint32_t>(v))];
  return label;
}

struct NamedMethod {
  std::string name;
  cli::Method method;
  bm::Graph graph = bm::Graph::edges;  // the graph of the method's distances
};

std::vector<NamedMethod> methods_of_figure_11(const bm::MapOptions& oriented_layout) {
  std::vector<NamedMethod> out;
  cli::Method path, fuzzy, oriented, consistent;
  fuzzy.options.region = bm::Region::fuzzy;
  oriented.options = oriented_layout;
  consistent.options = oriented_layout;
  consistent.consistent = true;
  out.push_back({"bilateral-path", path});
  out.push_back({"bilateral-fuzzy", fuzzy});
  out.push_back({"bilateral-oriented", oriented});
  out.push_back({"bilateral-consistent", consistent});
  out.push_back({"bilateral-path-strips", path, bm::Graph::strips});
  out.push_back({"bilateral-oriented-strips", oriented, bm::Graph::strips});
  for (int s : {20, 40, 60, 80, 100}) {
    cli::Method g;
    g.family = cli::Family::geodesic;
    g.scale = s / 100.0;
    out.push_back({"geodesic-" + std::to_string(s), g});
  }
#ifdef BILATERAL_MAP_HAVE_SPECTRA
  cli::Method heat;
  heat.family = cli::Family::sihks;
  out.push_back({"sihks", heat});
#else
  std::fprintf(stderr, "bilateral_eval: built without Eigen and Spectra: no SI-HKS rows\n");
#endif
  return out;
}

// A shape (or a partial version of it) described for matching: per graph the methods use,
// its mesh and feature fields; errors are measured on the edge graph for every method, from
// the same features.
struct Described {
  struct OnGraph {
    bm::Graph graph;
    cli::MeshD mesh;
    cli::Fields fields;
    cli::Fields error_fields;  // edge-graph fields of the same features
  };
  std::vector<OnGraph> graphs;
  std::vector<remesh::Point> original;  // vertex of the described mesh -> point of the shape
  std::vector<std::size_t> graph_of;    // per method: index into graphs
  std::vector<cli::Maps> maps;          // one per method
};

bool describe(const mesh_io::MeshData& data, std::vector<remesh::Point> original,
              std::size_t features, const std::vector<NamedMethod>& methods,
              const bm::Execution& batch, Described& out, const std::string& name,
              const bm::BuildOptions& build = partial::build_options()) {
  auto fail = [&](const bm::Status& status) {
    std::fprintf(stderr, "bilateral_eval: %s: %s\n", name.c_str(), status.message().c_str());
    return false;
  };
  out.original = std::move(original);
  out.graphs.clear();
  out.graph_of.clear();
  out.maps.clear();
  for (const auto& m : methods) {
    std::size_t g = 0;
    while (g < out.graphs.size() && out.graphs[g].graph != m.graph) ++g;
    if (g == out.graphs.size()) {
      bm::BuildOptions options = build;
      options.graph = m.graph;
      auto mesh = cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24,
                                            data.triangles.data(), data.triangles.size(), options);
      if (!mesh) return fail(mesh.status());
      out.graphs.push_back({m.graph, std::move(*mesh), {}, {}});
      Described::OnGraph& on = out.graphs.back();
      auto fields = bm::farthest_point_fields(on.mesh, features, bm::SamplingOptions{}, batch);
      if (!fields) return fail(fields.status());
      on.fields = std::move(*fields);
      if (m.graph == bm::Graph::edges) {
        on.error_fields = on.fields;
      } else {
        options.graph = bm::Graph::edges;
        auto edges =
            cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24,
                                      data.triangles.data(), data.triangles.size(), options);
        auto error_fields = edges ? bm::geodesic_fields(*edges, on.fields.sources, batch)
                                  : bm::Result<cli::Fields>(edges.status());
        if (!error_fields) return fail(error_fields.status());
        on.error_fields = std::move(*error_fields);
      }
    }
    out.graph_of.push_back(g);
#ifdef BILATERAL_MAP_HAVE_SPECTRA
    if (m.method.family == cli::Family::sihks) {
      auto maps = sihks::describe(data, out.graphs[g].fields.sources);
      if (!maps) return fail(maps.status());
      out.maps.push_back(std::move(*maps));
      continue;
    }
#endif
    auto maps = cli::describe(out.graphs[g].mesh, out.graphs[g].fields, m.method, batch);
    if (!maps) return fail(maps.status());
    out.maps.push_back(std::move(*maps));
  }
  return true;
}

// A match with its errors: distance on B to the ground truth / sqrt(area B), plain and with
// symmetric flips accepted.
struct ScoredMatch {
  bm::Match<double, std::uint32_t> match;
  double plain = 0, flipped = 0;
};

// The top matches of A (described; nearest_a: its vertices' nearest ground-truth points) to B
// (complete, described), scored. A match on a feature of B is measured with that feature's
// edge-graph field; a match that consistent correspondence located off the features, with a
// search from its vertex on B's edge graph. A vertex of a remeshed part lies on an edge of the
// shape: its distance is interpolated between the ground truth of the edge's two ends.
std::vector<ScoredMatch> scored_matches(const std::vector<std::uint32_t>& nearest_a,
                                        const Described& da, const Shape& b, const Described& db,
                                        std::size_t method, const cli::Method& m, double top,
                                        const bm::Execution& batch) {
  std::vector<ScoredMatch> out;
  const Described::OnGraph &on_a = da.graphs[da.graph_of[method]],
                           &on_b = db.graphs[db.graph_of[method]];
  auto matches =
      cli::correspond(da.maps[method], on_a.fields, db.maps[method], on_b.fields, m, batch);
  if (!matches) return out;
  const std::size_t count = cli::top_count(matches->size(), top);
  bm::GeodesicSolver<double, std::uint32_t> solver(b.mesh);  // the edge graph
  for (std::size_t k = 0; k < count; ++k) {
    const auto& match = (*matches)[k];
    const remesh::Point at =
        da.original.empty() ? remesh::Point{match.a, match.a, 0} : da.original[match.a];
    const std::uint32_t ends[2] = {nearest_a[at.from], nearest_a[at.to]};
    const double* from_b = nullptr;
    if (match.b == on_b.fields.sources[match.feature_b]) {
      from_b = on_b.error_fields.distances(match.feature_b);
    } else if (!solver.run(match.b).ok()) {
      return {};
    }
    auto distance = [&](const std::vector<std::uint32_t>& to) {  // to the point's truth on B
      double d[2];
      for (std::size_t e = 0; e < 2; ++e) {
        const std::uint32_t v = to[ends[e]];
        d[e] = from_b ? from_b[v] : solver.distance_id(b.mesh.canonical_vertex(v));
      }
      return (1 - at.t) * d[0] + at.t * d[1];
    };
    const double d = distance(b.truth), ds = distance(b.symmetric);
    out.push_back({match, d / b.sqrt_area, std::min(d, ds) / b.sqrt_area});
  }
  return out;
}

void match_errors(const std::vector<std::uint32_t>& nearest_a, const Described& da, const Shape& b,
                  const Described& db, std::size_t method, const cli::Method& m, double top,
                  const bm::Execution& batch, std::vector<double>& plain,
                  std::vector<double>& flipped) {
  for (const ScoredMatch& s : scored_matches(nearest_a, da, b, db, method, m, top, batch)) {
    plain.push_back(s.plain);
    flipped.push_back(s.flipped);
  }
}

double fraction_below(const std::vector<double>& errors, double threshold) {
  if (errors.empty()) return 0;
  std::size_t n = 0;
  for (double e : errors) n += e <= threshold;
  return static_cast<double>(n) / static_cast<double>(errors.size());
}

std::string percent(double x) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100 * x);
  return buffer;
}

struct Variant {
  std::string name;
  int kind;  // 0 complete, 1 plane cut, 2 five holes (removing `fraction`); 3 remeshed
  double fraction;
  std::size_t set = 0;  // kind 3: remesh::set_part's set
};

// The remeshed sets of bilateral_dense_eval --remeshed: a third, a fifth, half in holes.
std::vector<Variant> remeshed_variants() {
  std::vector<Variant> out;
  for (std::size_t s = 0; s < remesh::set_count; ++s)
    out.push_back({remesh::set_names[s], 3, 0, s});
  return out;
}

// The variant of the shape, and where each of its vertices lies on the shape; false when
// the part could not be re-tessellated.
bool make_variant(const Shape& shape, const Variant& v, remesh::Part& out) {
  if (v.kind == 3) return remesh::retessellate(remesh::set_part(shape.data, v.set), out);
  out = remesh::as_is(v.kind == 1 ? partial::cut_by_plane(shape.data, v.fraction)
                                  : partial::punch_holes(shape.data, 5, v.fraction));
  return true;
}

using Errors = std::pair<std::vector<double>, std::vector<double>>;  // plain, flips accepted

// Figure 11 on one dataset: the errors of every method on every variant of A.
struct Figure11 {
  std::vector<Variant> variants;
  std::vector<std::vector<Errors>> errors;  // [variant][method]
  std::map<std::string, double> removed;    // mean removed area per partial variant
};

bool figure_11(const dataset::Dataset& data, const std::vector<Variant>& variants,
               const std::vector<NamedMethod>& methods, std::size_t features, double top,
               const bm::Execution& batch, std::chrono::steady_clock::time_point start,
               Figure11& out) {
  out.variants = variants;
  out.errors.assign(variants.size(), std::vector<Errors>(methods.size()));
  std::map<std::string, std::vector<std::uint32_t>> nearest;
  std::map<std::string, Described> complete;
  for (const auto& [name, s] : data.shapes) {
    nearest[name] = nearest_samples(s, data.every_vertex);
    if (!describe(s.data, {}, features, methods, batch, complete[name], name)) return false;
  }
  std::fprintf(stderr, "bilateral_eval: %s: described %zu complete shapes (%.0f s)\n",
               data.name.c_str(), complete.size(), cli::seconds_since(start));
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    const Variant& variant = variants[vi];
    std::map<std::string, Described> partials;
    double removed_sum = 0;
    for (const auto& [a, b] : data.pairs) {
      if (variant.kind == 0 || partials.count(a)) continue;
      remesh::Part p;
      if (!make_variant(data.shapes.at(a), variant, p)) {
        std::fprintf(stderr, "bilateral_eval: %s: %s cannot be re-tessellated\n", a.c_str(),
                     variant.name.c_str());
        return false;
      }
      removed_sum += p.removed_area_fraction;
      if (!describe(p.mesh, p.original, features, methods, batch, partials[a],
                    a + "-" + variant.name,
                    variant.kind == 3 ? remesh::build_options() : partial::build_options()))
        return false;
    }
    if (!partials.empty())
      out.removed[variant.name] = removed_sum / static_cast<double>(partials.size());
    for (const auto& [a, b] : data.pairs) {
      const Described& da = variant.kind == 0 ? complete.at(a) : partials.at(a);
      for (std::size_t m = 0; m < methods.size(); ++m) {
        match_errors(nearest.at(a), da, data.shapes.at(b), complete.at(b), m, methods[m].method,
                     top, batch, out.errors[vi][m].first, out.errors[vi][m].second);
      }
    }
    std::fprintf(stderr, "bilateral_eval: %s: correspondence on %s pairs done (%.0f s)\n",
                 data.name.c_str(), variant.name.c_str(), cli::seconds_since(start));
  }
  return true;
}

// Figure 10 as a picture: for the first test pair, A complete and A with 40% cut away (rows),
// the matches of each method in `columns` (method indices) from A (left) to B (right); a
// match is drawn in green when its error is <= 0.10, in red otherwise (flips count as wrong).
bool draw_figure_10(const dataset::Dataset& data, const std::vector<NamedMethod>& methods,
                    const std::vector<std::size_t>& columns, std::size_t features, double top,
                    const bm::Execution& batch, const std::string& path) {
  const auto& [name_a, name_b] = data.pairs.front();
  const Shape& a = data.shapes.at(name_a);
  const Shape& b = data.shapes.at(name_b);
  std::vector<NamedMethod> used;
  for (std::size_t c : columns) used.push_back(methods[c]);
  const partial::Partial cut = partial::cut_by_plane(a.data, 0.4);
  Described da_complete, da_cut, db;
  if (!describe(a.data, {}, features, used, batch, da_complete, name_a) ||
      !describe(cut.mesh, remesh::at_vertices(cut.original_vertex), features, used, batch, da_cut,
                name_a + "-cut40") ||
      !describe(b.data, {}, features, used, batch, db, name_b)) {
    return false;
  }
  const std::vector<std::uint32_t> nearest_a = nearest_samples(a, data.every_vertex);
  // The TOSCA shapes stand on z and are long along y: draw y to the right and z up.
  auto side_view = [](const mesh_io::MeshData& m) {
    mesh_io::MeshData out = m;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      out.positions[3 * v] = m.positions[3 * v + 1];
      out.positions[3 * v + 1] = m.positions[3 * v + 2];
      out.positions[3 * v + 2] = m.positions[3 * v];
    }
    return out;
  };
  const mesh_io::MeshData shown_b = side_view(b.data);
  const double cell_w = 300, cell_h = 250, top_margin = 60, left_margin = 90;
  svg::Canvas canvas(left_margin + cell_w * static_cast<double>(used.size()) + 10,
                     top_margin + 2 * cell_h + 40);
  canvas.text(10, 24,
              "Figure 10: matches " + name_a + " -> " + name_b + ", top " + percent(top) +
                  "; green: error <= 0.10, red: wrong (flips included)",
              15, "start", true);
  for (int row = 0; row < 2; ++row) {
    const Described& da = row == 0 ? da_complete : da_cut;
    const mesh_io::MeshData shown_a = side_view(row == 0 ? a.data : cut.mesh);
    const double y = top_margin + cell_h * row;
    canvas.text(10, y + cell_h / 2, row == 0 ? "complete" : "40% cut", 13, "start", true);
    for (std::size_t c = 0; c < used.size(); ++c) {
      const double x = left_margin + cell_w * static_cast<double>(c);
      if (row == 0) canvas.text(x + cell_w / 2, top_margin - 8, used[c].name, 13, "middle", true);
      const svg::View view_a(shown_a, x, y + 10, cell_w / 2, cell_h - 40, 0.35, 0.15);
      const svg::View view_b(shown_b, x + cell_w / 2, y + 10, cell_w / 2, cell_h - 40, 0.35, 0.15);
      canvas.mesh(svg::simplify(shown_a, 26), {}, view_a);
      canvas.mesh(svg::simplify(shown_b, 26), {}, view_b);
      std::size_t correct = 0;
      const auto matches = scored_matches(nearest_a, da, b, db, c, used[c].method, top, batch);
      for (const ScoredMatch& m : matches) {
        const auto pa = view_a.project(&shown_a.positions[3 * m.match.a]);
        const auto pb = view_b.project(&shown_b.positions[3 * m.match.b]);
        const bool ok = m.plain <= 0.10;
        correct += ok;
        canvas.line(pa[0], pa[1], pb[0], pb[1],
                    ok ? svg::Color{0.1, 0.6, 0.2} : svg::Color{0.85, 0.15, 0.1}, 1.1, 0.75);
      }
      canvas.text(x + cell_w / 2, y + cell_h - 14,
                  std::to_string(correct) + " of " + std::to_string(matches.size()) + " correct",
                  12, "middle");
    }
  }
  return canvas.save(path);
}

// The cumulative curves: the share of matches with error <= e, e = 0, 0.01, ..., 0.25.
void write_curves(const std::string& path, const Figure11& figure,
                  const std::vector<NamedMethod>& methods) {
  std::ofstream curves(path);
  curves << "variant,method,error,fraction,fraction_flips_accepted\n";
  for (std::size_t vi = 0; vi < figure.variants.size(); ++vi)
    for (std::size_t m = 0; m < methods.size(); ++m)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        curves << figure.variants[vi].name << ',' << methods[m].name << ',' << e << ','
               << fraction_below(figure.errors[vi][m].first, e) << ','
               << fraction_below(figure.errors[vi][m].second, e) << '\n';
      }
}

// Per variant, the geodesic-map scale (method index) with the most matches <= 0.10, flips
// accepted.
std::vector<std::size_t> best_geodesic(const Figure11& figure,
                                       const std::vector<NamedMethod>& methods) {
  std::size_t first = 0;
  while (methods[first].method.family != cli::Family::geodesic) ++first;
  std::vector<std::size_t> best(figure.variants.size(), first);
  for (std::size_t vi = 0; vi < figure.variants.size(); ++vi)
    for (std::size_t m = first; m < methods.size(); ++m)
      if (methods[m].method.family == cli::Family::geodesic &&
          fraction_below(figure.errors[vi][m].second, 0.10) >
              fraction_below(figure.errors[vi][best[vi]].second, 0.10)) {
        best[vi] = m;
      }
  return best;
}

// The Figure 11 table: one row per method, the best geodesic scale per column, one column
// per variant; cells: share <= 0.10, plain / flips accepted.
void figure_11_table(std::ostringstream& md, const Figure11& figure,
                     const std::vector<NamedMethod>& methods) {
  const auto& variants = figure.variants;
  const auto& errors = figure.errors;
  md << "| method |";
  for (const auto& v : variants) {
    md << ' ' << v.name
       << (figure.removed.count(v.name) ? " (" + percent(figure.removed.at(v.name)) + " removed)"
                                        : "")
       << " |";
  }
  md << "\n|---|";
  for (std::size_t vi = 0; vi < variants.size(); ++vi) md << "---|";
  md << '\n';
  const std::vector<std::size_t> best = best_geodesic(figure, methods);
  for (std::size_t m = 0; m <= methods.size(); ++m) {
    md << "| " << (m == methods.size() ? std::string("geodesic, best scale") : methods[m].name)
       << " |";
    for (std::size_t vi = 0; vi < variants.size(); ++vi) {
      const std::size_t mm = m == methods.size() ? best[vi] : m;
      md << ' ' << percent(fraction_below(errors[vi][mm].first, 0.10)) << " / "
         << percent(fraction_below(errors[vi][mm].second, 0.10));
      if (m == methods.size()) md << " (" << methods[mm].name.substr(9) << "%)";
      md << " |";
    }
    md << '\n';
  }
  md << "\nMatches evaluated per cell: " << errors[0][0].first.size()
     << " (bilateral, complete) and " << errors[0][best[0]].first.size()
     << " (single-point baselines, complete).\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string data_dir = "../shared/data/tosca5k", scape_dir = "../shared/data/scape",
              output = "results";
  std::size_t features = 50, study_every = 8, max_pairs = 0, every = 1;
  double top = 0.5;
  bool remeshed = false;
  bm::Execution batch;
  batch.threads = 2;
  bm::MapOptions oriented_layout = bm::MapOptions::oriented();
  cli::Arguments args(argc, argv, "bilateral_eval");
  while (args.next()) {
    cli::Flag flag = args.threads(batch);
    if (flag == cli::Flag::other && (args.is("--sides") || args.is("--across")))
      flag = args.map_layout(oriented_layout);
    if (flag == cli::Flag::other) flag = args.features(features);
    if (flag == cli::Flag::other) flag = args.top(top);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    if (args.help(usage)) return 0;
    if (args.is("--data")) {
      if (!args.value(data_dir)) return args.usage_error("--data needs a directory");
    } else if (args.is("--scape")) {
      if (!args.value(scape_dir)) return args.usage_error("--scape needs a directory or none");
    } else if (args.is("--output") || args.is("-o")) {  // a directory here, hence not args.output()
      if (!args.value(output)) return args.usage_error("--output needs a directory");
    } else if (args.is("--study-every")) {
      if (!args.size_value(study_every))
        return args.usage_error("--study-every needs an integer >= 0");
    } else if (args.is("--remeshed")) {
      if (!remesh::available())
        return args.usage_error("--remeshed needs meshoptimizer (Debian: libmeshoptimizer-dev)");
      remeshed = true;
    } else if (args.is("--pairs")) {
      if (!args.size_value(max_pairs)) return args.usage_error("--pairs needs an integer");
    } else if (args.is("--every")) {
      if (!args.size_value(every) || every == 0)
        return args.usage_error("--every needs an integer >= 1");
    } else {
      return args.usage_error("unknown argument " + args.current());
    }
  }
  std::error_code made;
  std::filesystem::create_directories(output, made);
  if (made) {  // before the long run, not after it
    std::fprintf(stderr, "bilateral_eval: cannot create %s: %s\n", output.c_str(),
                 made.message().c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();

  // ---- the datasets
  dataset::Dataset tosca, scape;
  if (!dataset::load(data_dir, 1, batch.threads, "bilateral_eval", tosca)) return 1;
  if (scape_dir != "none" && !dataset::load(scape_dir, 1, batch.threads, "bilateral_eval", scape))
    return 1;
  for (dataset::Dataset* d : {&tosca, &scape}) {
    std::vector<std::pair<std::string, std::string>> kept;
    for (std::size_t k = 0; k < d->pairs.size(); k += every) kept.push_back(d->pairs[k]);
    if (max_pairs > 0 && kept.size() > max_pairs) kept.resize(max_pairs);
    if (kept.size() == d->pairs.size()) continue;
    d->pairs = std::move(kept);
    std::set<std::string> used;
    for (const auto& [a, b] : d->pairs) used.insert({a, b});
    for (auto it = d->shapes.begin(); it != d->shapes.end();)
      it = used.count(it->first) ? std::next(it) : d->shapes.erase(it);
  }
  const auto& pairs = tosca.pairs;
  const auto& shapes = tosca.shapes;
  std::set<std::string> names;
  for (const auto& [name, shape] : shapes) names.insert(name);
  std::fprintf(
      stderr,
      "bilateral_eval: %s: %zu shapes, %zu test pairs; %s: %zu shapes, %zu pairs (%.0f s)\n",
      tosca.name.c_str(), shapes.size(), pairs.size(), scape.name.c_str(), scape.shapes.size(),
      scape.pairs.size(), cli::seconds_since(start));

  // ---- 1. correspondence (Figure 11): (a), (b) on TOSCA, (c), (d) on SCAPE (complete shapes)
  const auto methods = methods_of_figure_11(oriented_layout);
  Figure11 figure_tosca, figure_scape;
  std::vector<Variant> variants = {{"complete", 0, 0},
                                   {"cut20", 1, 0.2},
                                   {"cut40", 1, 0.4},
                                   {"cut60", 1, 0.6},
                                   {"holes", 2, 0.2}};
  std::vector<Variant> scape_variants = {{"complete", 0, 0}};
  if (remeshed) {
    const std::vector<Variant> sets = remeshed_variants();
    for (auto* list : {&variants, &scape_variants})
      list->insert(list->end(), sets.begin(), sets.end());
  }
  if (!figure_11(tosca, variants, methods, features, top, batch, start, figure_tosca)) return 1;
  if (!scape.pairs.empty() &&
      !figure_11(scape, scape_variants, methods, features, top, batch, start, figure_scape))
    return 1;
  // Figure 10: the paper's and the oriented bilateral maps, the geodesic-map scale that did
  // best on TOSCA's 40% cuts (flips accepted) and SI-HKS.
  auto method_index = [&](const std::string& name) {
    return static_cast<std::size_t>(
        std::find_if(methods.begin(), methods.end(),
                     [&](const NamedMethod& m) { return m.name == name; }) -
        methods.begin());
  };
  const std::size_t cut40 =
      static_cast<std::size_t>(std::find_if(variants.begin(), variants.end(),
                                            [](const Variant& v) { return v.name == "cut40"; }) -
                               variants.begin());
  std::vector<std::size_t> figure_10_columns = {
      method_index("bilateral-path"), method_index("bilateral-oriented"),
      method_index("bilateral-consistent"), best_geodesic(figure_tosca, methods)[cut40]};
  if (method_index("sihks") < methods.size()) figure_10_columns.push_back(method_index("sihks"));
  if (!draw_figure_10(tosca, methods, figure_10_columns, features, top, batch,
                      output + "/figure10.svg")) {
    std::fprintf(stderr, "bilateral_eval: cannot draw %s/figure10.svg\n", output.c_str());
    return 1;
  }

  // ---- 2. studies on the 40% cuts of every k-th pair: theta x bins (Figure 13), and
  //         sides x across x theta (beyond the paper)
  std::vector<std::pair<std::string, std::string>> sample;
  std::map<std::string, partial::Partial> cuts;
  std::map<std::string, std::vector<std::uint32_t>> nearest;
  if (study_every > 0) {
    for (std::size_t k = 0; k < pairs.size(); k += study_every) sample.push_back(pairs[k]);
    for (const auto& [a, b] : sample) {
      if (!cuts.count(a)) cuts[a] = partial::cut_by_plane(shapes.at(a).data, 0.4);
      if (!nearest.count(a)) nearest[a] = nearest_samples(shapes.at(a), tosca.every_vertex);
    }
  }
  // Errors (plain, flips accepted) of one descriptor setting over the sample; false on failure.
  auto study_errors = [&](const cli::Method& method, Errors& out) {
    const std::vector<NamedMethod> one = {{"study", method}};
    std::map<std::string, Described> da, db;
    for (const auto& [a, b] : sample) {
      if (!da.count(a) &&
          !describe(cuts.at(a).mesh, remesh::at_vertices(cuts.at(a).original_vertex), features, one,
                    batch, da[a], a))
        return false;
      if (!db.count(b) && !describe(shapes.at(b).data, {}, features, one, batch, db[b], b))
        return false;
      match_errors(nearest.at(a), da.at(a), shapes.at(b), db.at(b), 0, method, top, batch,
                   out.first, out.second);
    }
    return true;
  };
  const std::vector<double> thetas = {0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<std::size_t> bin_counts = {10, 20, 30};
  std::vector<std::vector<Errors>> study(thetas.size(), std::vector<Errors>(bin_counts.size()));
  const std::vector<double> layout_thetas = {0.2, 0.3, 0.4, 0.5};
  const std::vector<std::pair<std::size_t, std::size_t>> layouts = {{1, 1}, {1, 2}, {1, 3},
                                                                    {2, 1}, {2, 2}, {2, 3}};
  std::vector<std::vector<Errors>> layout_study(layouts.size(),
                                                std::vector<Errors>(layout_thetas.size()));
  if (study_every > 0) {
    for (std::size_t t = 0; t < thetas.size(); ++t) {
      for (std::size_t n = 0; n < bin_counts.size(); ++n) {
        cli::Method method;
        method.options.theta = thetas[t];
        method.options.bins = bin_counts[n];
        if (!study_errors(method, study[t][n])) return 1;
      }
      std::fprintf(stderr, "bilateral_eval: study theta %.1f done (%.0f s)\n", thetas[t],
                   cli::seconds_since(start));
    }
    for (std::size_t l = 0; l < layouts.size(); ++l) {
      for (std::size_t t = 0; t < layout_thetas.size(); ++t) {
        cli::Method method;
        method.options.sides = layouts[l].first;
        method.options.across = layouts[l].second;
        method.options.theta = layout_thetas[t];
        if (!study_errors(method, layout_study[l][t])) return 1;
      }
      std::fprintf(stderr, "bilateral_eval: layout study %zu x %zu done (%.0f s)\n",
                   layouts[l].first, layouts[l].second, cli::seconds_since(start));
    }
  }

  // ---- 2b. consistent correspondence (eq. 2-3): alpha x candidates, then the neighbours that
  //          locate each match, on every k-th pair: TOSCA with A complete, cut by 40% and with
  //          holes, and SCAPE
  struct Setting {
    std::string name;
    bm::ConsistentOptions options;
  };
  const std::vector<double> alphas = {0, 0.05, 0.1, 0.25};
  const std::vector<std::size_t> candidate_counts = {1, 2, 3, 4},
                                 neighbour_counts = {0, 10, 20, 40};
  std::vector<Setting> settings;
  for (double alpha : alphas)
    for (std::size_t c : candidate_counts) {
      bm::ConsistentOptions o;
      o.alpha = alpha;
      o.candidates = c;
      char name[64];
      std::snprintf(name, sizeof name, "alpha %g, %zu candidates", alpha, c);
      settings.push_back({name, o});
    }
  for (std::size_t n : neighbour_counts) {
    bm::ConsistentOptions o;
    o.neighbours = n;
    settings.push_back({std::to_string(n) + " neighbours", o});
  }
  const char* study_columns[] = {"TOSCA complete", "TOSCA cut40", "TOSCA holes", "SCAPE"};
  std::vector<std::vector<Errors>> consistent_study(settings.size(), std::vector<Errors>(4));
  if (study_every > 0) {
    cli::Method method;
    method.options = oriented_layout;
    method.consistent = true;
    const std::vector<NamedMethod> one = {{"consistent", method}};
    for (std::size_t column = 0; column < 4; ++column) {
      const dataset::Dataset& data = column < 3 ? tosca : scape;
      if (data.pairs.empty()) continue;
      std::map<std::string, Described> da, db;
      std::map<std::string, std::vector<std::uint32_t>> near;
      std::vector<std::pair<std::string, std::string>> chosen;
      for (std::size_t k = 0; k < data.pairs.size(); k += study_every)
        chosen.push_back(data.pairs[k]);
      for (const auto& [a, b] : chosen) {
        const Shape& sa = data.shapes.at(a);
        if (!da.count(a)) {
          const partial::Partial p = column == 1   ? partial::cut_by_plane(sa.data, 0.4)
                                     : column == 2 ? partial::punch_holes(sa.data, 5, 0.2)
                                                   : partial::Partial{sa.data, {}, 0};
          if (!describe(p.mesh, remesh::at_vertices(p.original_vertex), features, one, batch, da[a],
                        a))
            return 1;
          near[a] = nearest_samples(sa, data.every_vertex);
        }
        if (!db.count(b) && !describe(data.shapes.at(b).data, {}, features, one, batch, db[b], b))
          return 1;
      }
      for (std::size_t s = 0; s < settings.size(); ++s) {
        method.consistency = settings[s].options;
        for (const auto& [a, b] : chosen) {
          match_errors(near.at(a), da.at(a), data.shapes.at(b), db.at(b), 0, method, top, batch,
                       consistent_study[s][column].first, consistent_study[s][column].second);
        }
      }
      std::fprintf(stderr, "bilateral_eval: consistent study, %s done (%.0f s)\n",
                   study_columns[column], cli::seconds_since(start));
    }
  }

  // ---- 3. retrieval (Table 1): 20-point signatures, complete collection, each layout
  std::vector<std::string> collection(names.begin(), names.end());
  struct QuerySet {
    std::string name, layout;
    int hits3 = 0, hits5 = 0, queries = 0;
  };
  std::vector<QuerySet> query_sets;
  const std::vector<std::pair<std::string, bm::MapOptions>> signature_layouts = {
      {"paper", bm::MapOptions::paper()}, {"oriented", oriented_layout}};
  for (const auto& [layout_name, layout] : signature_layouts) {
    std::vector<cli::Maps> signatures;
    for (const auto& name : collection) {
      auto sig = bm::retrieval_signature(shapes.at(name).mesh, 20, layout, batch);
      if (!sig) {
        std::fprintf(stderr, "bilateral_eval: %s: %s\n", name.c_str(),
                     sig.status().message().c_str());
        return 1;
      }
      signatures.push_back(std::move(*sig));
    }
    for (const char* queries : {"complete", "cut40", "holes"}) {
      QuerySet qs{queries, layout_name};
      for (std::size_t q = 0; q < collection.size(); ++q) {
        const Shape& shape = shapes.at(collection[q]);
        cli::Maps query;
        if (qs.name == "complete") {
          query = signatures[q];
        } else {
          partial::Partial p = qs.name == "cut40" ? partial::cut_by_plane(shape.data, 0.4)
                                                  : partial::punch_holes(shape.data, 5, 0.2);
          auto mesh = cli::MeshD::build_strided(p.mesh.positions.data(), p.mesh.vertex_count(), 24,
                                                p.mesh.triangles.data(), p.mesh.triangles.size(),
                                                partial::build_options());
          auto sig = mesh ? bm::retrieval_signature(*mesh, 20, layout, batch)
                          : bm::Result<cli::Maps>(mesh.status());
          if (!sig) return 1;
          query = std::move(*sig);
        }
        auto ranked = bm::rank_collection(query, signatures, bm::RankingOptions::paper(), batch);
        if (!ranked) return 1;
        int position = 0;
        bool hit3 = false, hit5 = false;
        for (const auto& [c, score, d] : *ranked) {
          if (c == q)
            continue;  // the query itself (or, for a partial query, its complete original)
          ++position;
          if (shapes.at(collection[c]).category == shape.category) {
            hit3 = hit3 || position <= 3;
            hit5 = hit5 || position <= 5;
          }
          if (position >= 5) break;
        }
        qs.hits3 += hit3;
        qs.hits5 += hit5;
        ++qs.queries;
      }
      std::fprintf(stderr, "bilateral_eval: retrieval with %s queries, %s layout done (%.0f s)\n",
                   qs.name.c_str(), layout_name.c_str(), cli::seconds_since(start));
      query_sets.push_back(qs);
    }
  }

  // ---- outputs
  write_curves(output + "/curves.csv", figure_tosca, methods);
  if (!scape.pairs.empty()) write_curves(output + "/scape_curves.csv", figure_scape, methods);
  std::ofstream study_csv(output + "/study.csv");
  study_csv << "theta,bins,error,fraction,fraction_flips_accepted\n";
  for (std::size_t t = 0; t < thetas.size(); ++t)
    for (std::size_t n = 0; n < bin_counts.size(); ++n)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        study_csv << thetas[t] << ',' << bin_counts[n] << ',' << e << ','
                  << fraction_below(study[t][n].first, e) << ','
                  << fraction_below(study[t][n].second, e) << '\n';
      }
  std::ofstream layout_csv(output + "/layout_study.csv");
  layout_csv << "sides,across,theta,error,fraction,fraction_flips_accepted\n";
  for (std::size_t l = 0; l < layouts.size(); ++l)
    for (std::size_t t = 0; t < layout_thetas.size(); ++t)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        layout_csv << layouts[l].first << ',' << layouts[l].second << ',' << layout_thetas[t] << ','
                   << e << ',' << fraction_below(layout_study[l][t].first, e) << ','
                   << fraction_below(layout_study[l][t].second, e) << '\n';
      }
  std::ofstream retrieval_csv(output + "/retrieval.csv");
  retrieval_csv << "layout,queries,count,top3,top5\n";
  for (const auto& qs : query_sets) {
    retrieval_csv << qs.layout << ',' << qs.name << ',' << qs.queries << ','
                  << static_cast<double>(qs.hits3) / qs.queries << ','
                  << static_cast<double>(qs.hits5) / qs.queries << '\n';
  }

  std::ostringstream md;
  md << "# bilateral_eval results\n\n";
  md << "Datasets `" << data_dir << "` (" << pairs.size() << " test pairs, " << shapes.size()
     << " shapes)";
  if (!scape.pairs.empty())
    md << " and `" << scape_dir << "` (" << scape.pairs.size() << " pairs, " << scape.shapes.size()
       << " shapes)";
  md << "; " << features << " farthest-point features per shape, top " << percent(top)
     << " of the matches of each pair.\n\n";
  md << "## Correspondence: share of matches with error <= 0.10 (Figure 11 (a), (b): TOSCA)\n\n";
  md << "Error = geodesic distance on B from the matched vertex to the ground truth / sqrt(area "
        "B). "
        "Shape A is complete, cut by a plane along its principal axis (the share of area removed, "
        "after keeping the "
        "largest piece, is given), or has 5 geodesic holes. Cells: plain / symmetric flips "
        "accepted.\n\n";
  figure_11_table(md, figure_tosca, methods);
  md << "bilateral-oriented: " << oriented_layout.bins << " bins along x " << oriented_layout.sides
     << " sides x " << oriented_layout.across
     << " across the path (MapOptions::oriented() unless --sides/--across say otherwise). -strips: "
        "distances on "
        "Graph::strips (unfolded segments across up to 3 edges) instead of the mesh edges; errors "
        "are measured on the edge "
        "graph for every row. sihks: the scale-invariant heat kernel signature (tools/sihks.hpp: "
        "100 eigenpairs, "
        "first 10 Fourier magnitudes), nearest under L1.\n\n";
  if (!scape.pairs.empty()) {
    md << "## Correspondence on SCAPE (Figure 11 (c), (d): complete shapes)\n\n";
    md << "Each model against its partner in pairs.txt; the same vertex id is the same point on "
          "every mesh; symmetric flips "
          "from the landmarks' mirror pairs (support/dataset.hpp). Cells: share <= 0.10, plain / "
          "flips accepted.\n\n";
    figure_11_table(md, figure_scape, methods);
  }
  if (study_every > 0) {
    md << "## theta x bins (Figure 13): share of matches with error <= 0.10, flips accepted\n\n";
    md << "40% plane cuts, path region, every " << study_every << "th test pair (" << sample.size()
       << " pairs).\n\n| theta |";
    for (std::size_t n : bin_counts) md << ' ' << n << " bins |";
    md << "\n|---|";
    for (std::size_t n = 0; n < bin_counts.size(); ++n) md << "---|";
    md << '\n';
    for (std::size_t t = 0; t < thetas.size(); ++t) {
      md << "| " << thetas[t] << " |";
      for (std::size_t n = 0; n < bin_counts.size(); ++n)
        md << ' ' << percent(fraction_below(study[t][n].second, 0.10)) << " |";
      md << '\n';
    }
    md << "\n## sides x across x theta (beyond the paper): share of matches with error <= 0.10, "
          "plain / flips accepted\n\n";
    md << "The same pairs; 20 bins along the path, path region. sides 2 tells left from right of "
          "the directed path; across "
          "splits the distance to the path.\n\n| sides x across |";
    for (double t : layout_thetas) md << " theta " << t << " |";
    md << "\n|---|";
    for (std::size_t t = 0; t < layout_thetas.size(); ++t) md << "---|";
    md << '\n';
    for (std::size_t l = 0; l < layouts.size(); ++l) {
      md << "| " << layouts[l].first << " x " << layouts[l].second << " |";
      for (std::size_t t = 0; t < layout_thetas.size(); ++t) {
        md << ' ' << percent(fraction_below(layout_study[l][t].first, 0.10)) << " / "
           << percent(fraction_below(layout_study[l][t].second, 0.10)) << " |";
      }
      md << '\n';
    }
    md << '\n';
  }
  if (study_every > 0) {
    md << "## Consistent correspondence (eq. 2-3, beyond the paper): share of matches with error "
          "<= 0.10, plain / flips accepted\n\n";
    md << "Oriented maps; every " << study_every
       << "th test pair of each dataset. alpha weighs the geodesic term in the affinity; "
          "candidates: features of B per feature of A, the most voted; neighbours: the matches "
          "that locate each match on B (0: matches stay on B's features). Rows: alpha x "
          "candidates at 20 neighbours, then the neighbours at alpha 0, 2 candidates "
          "(ConsistentOptions' defaults).\n\n| setting |";
    for (const char* c : study_columns) md << ' ' << c << " |";
    md << "\n|---|---|---|---|---|\n";
    for (std::size_t s = 0; s < settings.size(); ++s) {
      md << "| " << settings[s].name << " |";
      for (std::size_t c = 0; c < 4; ++c)
        md << ' ' << percent(fraction_below(consistent_study[s][c].first, 0.10)) << " / "
           << percent(fraction_below(consistent_study[s][c].second, 0.10)) << " |";
      md << '\n';
    }
    md << '\n';
  }
  md << "## Retrieval (Table 1): top-3 / top-5 hit rates\n\n";
  md << "Signatures: bilateral maps of 20 farthest-point samples (380 maps), eq. (5). Collection: "
        "the "
     << collection.size()
     << " complete shapes. A hit: a shape of the query's class among the first k, the query itself "
        "(or, for a partial "
        "query, its complete original) excluded.\n\n| signatures | queries | count | top-3 | top-5 "
        "|\n|---|---|---|---|---|\n";
  for (const auto& qs : query_sets) {
    md << "| " << qs.layout << " | " << qs.name << " | " << qs.queries << " | "
       << percent(static_cast<double>(qs.hits3) / qs.queries) << " | "
       << percent(static_cast<double>(qs.hits5) / qs.queries) << " |\n";
  }
  md << "\nTotal time " << static_cast<long>(cli::seconds_since(start)) << " s with "
     << batch.threads << " threads.\n";
  std::ofstream(output + "/summary.md") << md.str();
  std::fputs(md.str().c_str(), stdout);
  return 0;
}
