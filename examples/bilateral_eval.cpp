// bilateral_eval: the paper's Section 4 experiments on a dataset with ground truth.
//
//   bilateral_eval [--data ../shared/data/tosca5k] [--output results] [--features 50]
//                  [--top 0.5] [--study-every 8] [--threads 2] [--pairs N] [--sides 2 --across 2]
//
// 1. Correspondence error (Figure 11): every test pair (A, B), A complete, cut by a plane
//    (20%, 40%, 60% of the area removed) or with holes; bilateral maps (path, fuzzy, and the
//    oriented layout of --sides/--across; path and oriented also on the strips graph) against
//    geodesic maps at 20..100% scale. Error of a match = geodesic distance on B (edge graph,
//    for every method) from the matched vertex to the ground truth, / sqrt(area B); with and
//    without symmetric flips.
// 2. theta x bins study (Figure 13) and sides x across x theta study on the 40% cuts, over
//    every k-th test pair.
// 3. Retrieval hit rates (Table 1): complete and partial queries against the complete shapes,
//    with the paper's and the oriented signatures.
//
// Writes OUTPUT/curves.csv, OUTPUT/study.csv, OUTPUT/layout_study.csv, OUTPUT/retrieval.csv
// and OUTPUT/summary.md.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "partial.hpp"

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_eval [--data DIR] [--output DIR] [--features N] [--top F] [--study-every K]\n"
    "                      [--threads N] [--pairs N] [--sides S] [--across A]\n"
    "\n"
    "Runs the correspondence, theta x bins and retrieval experiments of the paper on a\n"
    "dataset laid out as ../shared/data/tosca5k (NAME.off, corres/NAME.vts, corres/NAME.sym.vts,\n"
    "test_pairs.txt) and writes curves.csv, study.csv, layout_study.csv, retrieval.csv and\n"
    "summary.md to the output directory (default: results).\n"
    "\n"
    "  --features N     feature points per shape (default 50)\n"
    "  --top F          fraction of the matches evaluated, best first (default 0.5)\n"
    "  --study-every K  theta x bins study on every K-th test pair (default 8; 0: skip)\n"
    "  --pairs N        only the first N test pairs (default: all)\n"
    "  --sides S --across A   the layout of the oriented rows (default 2 and 2: the preset)\n"
    "  --threads N      worker threads (default 2)\n";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool read_indices(const std::string& path, std::vector<std::uint32_t>& out, std::size_t vertex_count) {
  std::ifstream in(path);
  if (!in) return false;
  long long v = 0;
  while (in >> v) {
    if (v < 1 || static_cast<std::size_t>(v) > vertex_count) return false;
    out.push_back(static_cast<std::uint32_t>(v - 1));
  }
  return !out.empty();
}

struct Shape {
  std::string name, category;
  mesh_io::MeshData data;
  cli::MeshD mesh;
  std::vector<std::uint32_t> vts, sym;
  std::vector<std::uint32_t> nearest_sample;  // per vertex: index into vts of the nearest listed vertex
  double sqrt_area = 0;
};

// For every vertex, the ground-truth sample nearest to it (geodesically): a multi-source
// search from the listed vertices, labels carried down the shortest-path tree.
std::vector<std::uint32_t> nearest_samples(const cli::MeshD& mesh, const std::vector<std::uint32_t>& vts) {
  std::vector<std::uint32_t> first(mesh.vertex_count(), 0xffffffffu);
  for (std::size_t i = vts.size(); i-- > 0;) first[mesh.canonical_vertex(vts[i])] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> sources;
  for (std::size_t v = 0; v < first.size(); ++v)
    if (first[v] != 0xffffffffu) sources.push_back(static_cast<std::uint32_t>(v));
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  std::vector<std::uint32_t> label(mesh.vertex_count(), 0);
  if (!solver.run(sources.data(), sources.size()).ok()) return label;
  for (const auto v : solver.settled()) {
    const auto pred = solver.predecessor_id(v);
    label[v] = pred == bm::detail::no_id ? first[v] : label[pred];
  }
  for (std::size_t v = 0; v < label.size(); ++v) label[v] = label[mesh.canonical_vertex(static_cast<std::uint32_t>(v))];
  return label;
}

struct NamedMethod {
  std::string name;
  cli::Method method;
  bm::Graph graph = bm::Graph::edges;  // the graph of the method's distances
};

std::vector<NamedMethod> methods_of_figure_11(const bm::DescriptorOptions& oriented_layout) {
  std::vector<NamedMethod> out;
  cli::Method path, fuzzy, oriented;
  fuzzy.options.region = bm::Region::fuzzy;
  oriented.options = oriented_layout;
  out.push_back({"bilateral-path", path});
  out.push_back({"bilateral-fuzzy", fuzzy});
  out.push_back({"bilateral-oriented", oriented});
  out.push_back({"bilateral-path-strips", path, bm::Graph::strips});
  out.push_back({"bilateral-oriented-strips", oriented, bm::Graph::strips});
  for (int s : {20, 40, 60, 80, 100}) {
    cli::Method g;
    g.geodesic = true;
    g.scale = s / 100.0;
    out.push_back({"geodesic-" + std::to_string(s), g});
  }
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
  std::vector<std::uint32_t> original;  // vertex of the described mesh -> vertex of the shape
  std::vector<std::size_t> graph_of;    // per method: index into graphs
  std::vector<cli::Maps> maps;          // one per method
};

bool describe(const mesh_io::MeshData& data, std::vector<std::uint32_t> original, std::size_t features,
              const std::vector<NamedMethod>& methods, const bm::BatchOptions& batch, Described& out, const std::string& name) {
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
      bm::BuildOptions options = partial::build_options();
      options.graph = m.graph;
      auto mesh = cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24, data.triangles.data(),
                                            data.triangles.size(), options);
      if (!mesh) return fail(mesh.status());
      out.graphs.push_back({m.graph, std::move(*mesh), {}, {}});
      Described::OnGraph& on = out.graphs.back();
      auto fields = bm::farthest_point_fields(on.mesh, features, bm::SamplingOptions{-1, batch});
      if (!fields) return fail(fields.status());
      on.fields = std::move(*fields);
      if (m.graph == bm::Graph::edges) {
        on.error_fields = on.fields;
      } else {
        options.graph = bm::Graph::edges;
        auto edges = cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24, data.triangles.data(),
                                               data.triangles.size(), options);
        auto error_fields = edges ? bm::geodesic_fields(*edges, on.fields.sources, batch) : bm::Result<cli::Fields>(edges.status());
        if (!error_fields) return fail(error_fields.status());
        on.error_fields = std::move(*error_fields);
      }
    }
    out.graph_of.push_back(g);
    auto maps = cli::describe(out.graphs[g].mesh, out.graphs[g].fields, m.method, batch);
    if (!maps) return fail(maps.status());
    out.maps.push_back(std::move(*maps));
  }
  return true;
}

// Errors of the top matches of A (described) to B (complete, described), normalised by sqrt(area B).
void match_errors(const Shape& a, const Described& da, const Shape& b, const Described& db, std::size_t method,
                  const cli::Method& m, double top, const bm::BatchOptions& batch, std::vector<double>& plain,
                  std::vector<double>& flipped) {
  auto matches = cli::correspond(da.maps[method], db.maps[method], m, batch);
  if (!matches) return;
  const std::size_t count = cli::top_count(matches->size(), top);
  const cli::Fields& error_fields = db.graphs[db.graph_of[method]].error_fields;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& match = (*matches)[k];
    const std::uint32_t original = da.original.empty() ? match.a : da.original[match.a];
    const std::uint32_t sample = a.nearest_sample[original];
    const double* from_b = error_fields.distances(match.feature_b);
    const double d = from_b[b.vts[sample]] / b.sqrt_area;
    const double ds = from_b[b.sym[sample]] / b.sqrt_area;
    plain.push_back(d);
    flipped.push_back(std::min(d, ds));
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
  int kind;  // 0 complete, 1 plane cut, 2 holes
  double fraction;
};

partial::Partial make_variant(const Shape& shape, const Variant& v) {
  if (v.kind == 1) return partial::cut_by_plane(shape.data, v.fraction);
  return partial::punch_holes(shape.data, 5, v.fraction);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data_dir = "../shared/data/tosca5k", output = "results";
  std::size_t features = 50, study_every = 8, max_pairs = 0;
  double top = 0.5;
  bm::BatchOptions batch;
  batch.threads = 2;
  bm::DescriptorOptions oriented_layout = bm::DescriptorOptions::oriented();
  cli::Arguments args(argc, argv, "bilateral_eval");
  while (args.next()) {
    cli::Flag flag = args.threads(batch);
    if (flag == cli::Flag::other && (args.is("--sides") || args.is("--across"))) flag = args.descriptor(oriented_layout);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    if (args.is("-h") || args.is("--help")) {
      std::fputs(usage, stdout);
      return 0;
    } else if (args.is("--data")) {
      if (!args.value(data_dir)) return args.usage_error("--data needs a directory");
    } else if (args.is("--output") || args.is("-o")) {  // a directory here, hence not args.output()
      if (!args.value(output)) return args.usage_error("--output needs a directory");
    } else if (args.is("--features")) {
      if (!args.size_value(features) || features < 2) return args.usage_error("--features needs an integer >= 2");
    } else if (args.is("--top")) {
      if (!args.number_value(top) || !(top > 0 && top <= 1)) return args.usage_error("--top needs a fraction in (0, 1]");
    } else if (args.is("--study-every")) {
      if (!args.size_value(study_every)) return args.usage_error("--study-every needs an integer >= 0");
    } else if (args.is("--pairs")) {
      if (!args.size_value(max_pairs)) return args.usage_error("--pairs needs an integer");
    } else {
      return args.usage_error("unknown argument " + args.current());
    }
  }
  const auto start = std::chrono::steady_clock::now();

  // ---- the dataset
  std::vector<std::pair<std::string, std::string>> pairs;
  {
    std::ifstream in(data_dir + "/test_pairs.txt");
    if (!in) {
      std::fprintf(stderr, "bilateral_eval: %s/test_pairs.txt: cannot open file\n", data_dir.c_str());
      return 1;
    }
    std::string a, b;
    while (in >> a >> b) pairs.push_back({a, b});
    if (max_pairs > 0 && pairs.size() > max_pairs) pairs.resize(max_pairs);
  }
  std::set<std::string> names;
  for (const auto& [a, b] : pairs) names.insert({a, b});
  std::map<std::string, Shape> shapes;
  for (const auto& name : names) {
    Shape s;
    s.name = name;
    s.category = name.substr(0, name.find_first_of("0123456789"));
    if (!cli::load_mesh(data_dir + "/" + name + ".off", cli::Loading{true, bm::Graph::edges}, "bilateral_eval", s.mesh, &s.data)) return 1;
    if (!read_indices(data_dir + "/corres/" + name + ".vts", s.vts, s.mesh.vertex_count()) ||
        !read_indices(data_dir + "/corres/" + name + ".sym.vts", s.sym, s.mesh.vertex_count()) || s.vts.size() != s.sym.size()) {
      std::fprintf(stderr, "bilateral_eval: %s: missing or bad ground truth in corres/\n", name.c_str());
      return 1;
    }
    s.nearest_sample = nearest_samples(s.mesh, s.vts);
    s.sqrt_area = std::sqrt(static_cast<double>(s.mesh.total_area()));
    shapes.emplace(name, std::move(s));
  }
  std::fprintf(stderr, "bilateral_eval: %zu shapes, %zu test pairs (%.0f s)\n", shapes.size(), pairs.size(), seconds_since(start));

  // ---- 1. correspondence (Figure 11)
  const auto methods = methods_of_figure_11(oriented_layout);
  std::map<std::string, Described> complete;
  for (const auto& [name, s] : shapes) {
    if (!describe(s.data, {}, features, methods, batch, complete[name], name)) return 1;
  }
  std::fprintf(stderr, "bilateral_eval: described %zu complete shapes (%.0f s)\n", complete.size(), seconds_since(start));
  const std::vector<Variant> variants = {{"complete", 0, 0}, {"cut20", 1, 0.2}, {"cut40", 1, 0.4}, {"cut60", 1, 0.6}, {"holes", 2, 0.2}};
  // errors[variant][method] = (plain, with flips)
  std::vector<std::vector<std::pair<std::vector<double>, std::vector<double>>>> errors(
      variants.size(), std::vector<std::pair<std::vector<double>, std::vector<double>>>(methods.size()));
  std::map<std::string, double> removed;  // mean removed area per variant
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    const Variant& variant = variants[vi];
    std::map<std::string, Described> partials;
    double removed_sum = 0;
    for (const auto& [a, b] : pairs) {
      if (variant.kind == 0 || partials.count(a)) continue;
      partial::Partial p = make_variant(shapes.at(a), variant);
      removed_sum += p.removed_area_fraction;
      if (!describe(p.mesh, p.original_vertex, features, methods, batch, partials[a], a + "-" + variant.name)) return 1;
    }
    if (!partials.empty()) removed[variant.name] = removed_sum / static_cast<double>(partials.size());
    for (const auto& [a, b] : pairs) {
      const Described& da = variant.kind == 0 ? complete.at(a) : partials.at(a);
      for (std::size_t m = 0; m < methods.size(); ++m) {
        match_errors(shapes.at(a), da, shapes.at(b), complete.at(b), m, methods[m].method, top, batch, errors[vi][m].first,
                     errors[vi][m].second);
      }
    }
    std::fprintf(stderr, "bilateral_eval: correspondence on %s pairs done (%.0f s)\n", variant.name.c_str(), seconds_since(start));
  }

  // ---- 2. studies on the 40% cuts of every k-th pair: theta x bins (Figure 13), and
  //         sides x across x theta (beyond the paper)
  std::vector<std::pair<std::string, std::string>> sample;
  std::map<std::string, partial::Partial> cuts;
  if (study_every > 0) {
    for (std::size_t k = 0; k < pairs.size(); k += study_every) sample.push_back(pairs[k]);
    for (const auto& [a, b] : sample) {
      if (!cuts.count(a)) cuts[a] = partial::cut_by_plane(shapes.at(a).data, 0.4);
    }
  }
  // Errors (plain, flips accepted) of one descriptor setting over the sample; false on failure.
  auto study_errors = [&](const cli::Method& method, std::pair<std::vector<double>, std::vector<double>>& out) {
    const std::vector<NamedMethod> one = {{"study", method}};
    std::map<std::string, Described> da, db;
    for (const auto& [a, b] : sample) {
      if (!da.count(a) && !describe(cuts.at(a).mesh, cuts.at(a).original_vertex, features, one, batch, da[a], a)) return false;
      if (!db.count(b) && !describe(shapes.at(b).data, {}, features, one, batch, db[b], b)) return false;
      match_errors(shapes.at(a), da.at(a), shapes.at(b), db.at(b), 0, method, top, batch, out.first, out.second);
    }
    return true;
  };
  using Errors = std::pair<std::vector<double>, std::vector<double>>;
  const std::vector<double> thetas = {0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<std::size_t> bin_counts = {10, 20, 30};
  std::vector<std::vector<Errors>> study(thetas.size(), std::vector<Errors>(bin_counts.size()));
  const std::vector<double> layout_thetas = {0.2, 0.3, 0.4, 0.5};
  const std::vector<std::pair<std::size_t, std::size_t>> layouts = {{1, 1}, {1, 2}, {1, 3}, {2, 1}, {2, 2}, {2, 3}};
  std::vector<std::vector<Errors>> layout_study(layouts.size(), std::vector<Errors>(layout_thetas.size()));
  if (study_every > 0) {
    for (std::size_t t = 0; t < thetas.size(); ++t) {
      for (std::size_t n = 0; n < bin_counts.size(); ++n) {
        cli::Method method;
        method.options.theta = thetas[t];
        method.options.bins = bin_counts[n];
        if (!study_errors(method, study[t][n])) return 1;
      }
      std::fprintf(stderr, "bilateral_eval: study theta %.1f done (%.0f s)\n", thetas[t], seconds_since(start));
    }
    for (std::size_t l = 0; l < layouts.size(); ++l) {
      for (std::size_t t = 0; t < layout_thetas.size(); ++t) {
        cli::Method method;
        method.options.sides = layouts[l].first;
        method.options.across = layouts[l].second;
        method.options.theta = layout_thetas[t];
        if (!study_errors(method, layout_study[l][t])) return 1;
      }
      std::fprintf(stderr, "bilateral_eval: layout study %zu x %zu done (%.0f s)\n", layouts[l].first, layouts[l].second,
                   seconds_since(start));
    }
  }

  // ---- 3. retrieval (Table 1): 20-point signatures, complete collection, each layout
  std::vector<std::string> collection(names.begin(), names.end());
  struct QuerySet {
    std::string name, layout;
    int hits3 = 0, hits5 = 0, queries = 0;
  };
  std::vector<QuerySet> query_sets;
  const std::vector<std::pair<std::string, bm::DescriptorOptions>> signature_layouts = {{"paper", bm::DescriptorOptions::paper()},
                                                                                      {"oriented", oriented_layout}};
  for (const auto& [layout_name, layout] : signature_layouts) {
    std::vector<cli::Maps> signatures;
    for (const auto& name : collection) {
      auto sig = bm::retrieval_signature(shapes.at(name).mesh, 20, layout, batch);
      if (!sig) {
        std::fprintf(stderr, "bilateral_eval: %s: %s\n", name.c_str(), sig.status().message().c_str());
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
          partial::Partial p = qs.name == "cut40" ? partial::cut_by_plane(shape.data, 0.4) : partial::punch_holes(shape.data, 5, 0.2);
          auto mesh = cli::MeshD::build_strided(p.mesh.positions.data(), p.mesh.vertex_count(), 24, p.mesh.triangles.data(),
                                                p.mesh.triangles.size(), partial::build_options());
          auto sig = mesh ? bm::retrieval_signature(*mesh, 20, layout, batch) : bm::Result<cli::Maps>(mesh.status());
          if (!sig) return 1;
          query = std::move(*sig);
        }
        auto ranked = bm::rank_collection(query, signatures, bm::RankingOptions::paper(), batch);
        if (!ranked) return 1;
        int position = 0;
        bool hit3 = false, hit5 = false;
        for (const auto& [c, score, d] : *ranked) {
          if (c == q) continue;  // the query itself (or, for a partial query, its complete original)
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
      std::fprintf(stderr, "bilateral_eval: retrieval with %s queries, %s layout done (%.0f s)\n", qs.name.c_str(), layout_name.c_str(),
                   seconds_since(start));
      query_sets.push_back(qs);
    }
  }

  // ---- outputs
  if (std::system(("mkdir -p '" + output + "'").c_str()) != 0) {
    std::fprintf(stderr, "bilateral_eval: cannot create %s\n", output.c_str());
    return 1;
  }
  std::ofstream curves(output + "/curves.csv");
  curves << "variant,method,error,fraction,fraction_flips_accepted\n";
  for (std::size_t vi = 0; vi < variants.size(); ++vi)
    for (std::size_t m = 0; m < methods.size(); ++m)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        curves << variants[vi].name << ',' << methods[m].name << ',' << e << ',' << fraction_below(errors[vi][m].first, e) << ','
               << fraction_below(errors[vi][m].second, e) << '\n';
      }
  std::ofstream study_csv(output + "/study.csv");
  study_csv << "theta,bins,error,fraction,fraction_flips_accepted\n";
  for (std::size_t t = 0; t < thetas.size(); ++t)
    for (std::size_t n = 0; n < bin_counts.size(); ++n)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        study_csv << thetas[t] << ',' << bin_counts[n] << ',' << e << ',' << fraction_below(study[t][n].first, e) << ','
                  << fraction_below(study[t][n].second, e) << '\n';
      }
  std::ofstream layout_csv(output + "/layout_study.csv");
  layout_csv << "sides,across,theta,error,fraction,fraction_flips_accepted\n";
  for (std::size_t l = 0; l < layouts.size(); ++l)
    for (std::size_t t = 0; t < layout_thetas.size(); ++t)
      for (int step = 0; step <= 25; ++step) {
        const double e = step / 100.0;
        layout_csv << layouts[l].first << ',' << layouts[l].second << ',' << layout_thetas[t] << ',' << e << ','
                   << fraction_below(layout_study[l][t].first, e) << ',' << fraction_below(layout_study[l][t].second, e) << '\n';
      }
  std::ofstream retrieval_csv(output + "/retrieval.csv");
  retrieval_csv << "layout,queries,count,top3,top5\n";
  for (const auto& qs : query_sets) {
    retrieval_csv << qs.layout << ',' << qs.name << ',' << qs.queries << ',' << static_cast<double>(qs.hits3) / qs.queries << ','
                  << static_cast<double>(qs.hits5) / qs.queries << '\n';
  }

  std::ostringstream md;
  md << "# bilateral_eval results\n\n";
  md << "Dataset `" << data_dir << "`: " << pairs.size() << " test pairs, " << shapes.size() << " shapes, " << features
     << " farthest-point features per shape, top " << percent(top) << " of the matches of each pair.\n\n";
  md << "## Correspondence: share of matches with error <= 0.10 (Figure 11)\n\n";
  md << "Error = geodesic distance on B from the matched vertex to the ground truth / sqrt(area B). "
        "Shape A is complete, cut by a plane along its principal axis (the share of area removed, after keeping the "
        "largest piece, is given), or has 5 geodesic holes. Cells: plain / symmetric flips accepted.\n\n";
  md << "| method |";
  for (const auto& v : variants) md << ' ' << v.name << (removed.count(v.name) ? " (" + percent(removed[v.name]) + " removed)" : "") << " |";
  md << "\n|---|";
  for (std::size_t vi = 0; vi < variants.size(); ++vi) md << "---|";
  md << '\n';
  std::size_t first_geodesic = 0;
  while (!methods[first_geodesic].method.geodesic) ++first_geodesic;
  std::vector<std::size_t> best_geodesic(variants.size(), first_geodesic);
  for (std::size_t vi = 0; vi < variants.size(); ++vi)
    for (std::size_t m = first_geodesic; m < methods.size(); ++m)
      if (fraction_below(errors[vi][m].second, 0.10) > fraction_below(errors[vi][best_geodesic[vi]].second, 0.10)) best_geodesic[vi] = m;
  for (std::size_t m = 0; m <= methods.size(); ++m) {
    md << "| " << (m == methods.size() ? std::string("geodesic, best scale") : methods[m].name) << " |";
    for (std::size_t vi = 0; vi < variants.size(); ++vi) {
      const std::size_t mm = m == methods.size() ? best_geodesic[vi] : m;
      md << ' ' << percent(fraction_below(errors[vi][mm].first, 0.10)) << " / " << percent(fraction_below(errors[vi][mm].second, 0.10));
      if (m == methods.size()) md << " (" << methods[mm].name.substr(9) << "%)";
      md << " |";
    }
    md << '\n';
  }
  md << "\nMatches evaluated per cell: " << errors[0][0].first.size() << " (bilateral, complete) and "
     << errors[0][first_geodesic].first.size() << " (geodesic, complete). bilateral-oriented: " << oriented_layout.bins
     << " bins along x " << oriented_layout.sides << " sides x " << oriented_layout.across
     << " across the path (DescriptorOptions::oriented() unless --sides/--across say otherwise). -strips: distances on "
        "Graph::strips (unfolded segments across up to 3 edges) instead of the mesh edges; errors are measured on the edge "
        "graph for every row.\n\n";
  if (study_every > 0) {
    md << "## theta x bins (Figure 13): share of matches with error <= 0.10, flips accepted\n\n";
    md << "40% plane cuts, path region, every " << study_every << "th test pair (" << sample.size() << " pairs).\n\n| theta |";
    for (std::size_t n : bin_counts) md << ' ' << n << " bins |";
    md << "\n|---|";
    for (std::size_t n = 0; n < bin_counts.size(); ++n) md << "---|";
    md << '\n';
    for (std::size_t t = 0; t < thetas.size(); ++t) {
      md << "| " << thetas[t] << " |";
      for (std::size_t n = 0; n < bin_counts.size(); ++n) md << ' ' << percent(fraction_below(study[t][n].second, 0.10)) << " |";
      md << '\n';
    }
    md << "\n## sides x across x theta (beyond the paper): share of matches with error <= 0.10, plain / flips accepted\n\n";
    md << "The same pairs; 20 bins along the path, path region. sides 2 tells left from right of the directed path; across "
          "splits the distance to the path.\n\n| sides x across |";
    for (double t : layout_thetas) md << " theta " << t << " |";
    md << "\n|---|";
    for (std::size_t t = 0; t < layout_thetas.size(); ++t) md << "---|";
    md << '\n';
    for (std::size_t l = 0; l < layouts.size(); ++l) {
      md << "| " << layouts[l].first << " x " << layouts[l].second << " |";
      for (std::size_t t = 0; t < layout_thetas.size(); ++t) {
        md << ' ' << percent(fraction_below(layout_study[l][t].first, 0.10)) << " / " << percent(fraction_below(layout_study[l][t].second, 0.10))
           << " |";
      }
      md << '\n';
    }
    md << '\n';
  }
  md << "## Retrieval (Table 1): top-3 / top-5 hit rates\n\n";
  md << "Signatures: bilateral maps of 20 farthest-point samples (380 maps), eq. (5). Collection: the " << collection.size()
     << " complete shapes. A hit: a shape of the query's class among the first k, the query itself (or, for a partial "
        "query, its complete original) excluded.\n\n| signatures | queries | count | top-3 | top-5 |\n|---|---|---|---|---|\n";
  for (const auto& qs : query_sets) {
    md << "| " << qs.layout << " | " << qs.name << " | " << qs.queries << " | " << percent(static_cast<double>(qs.hits3) / qs.queries) << " | "
       << percent(static_cast<double>(qs.hits5) / qs.queries) << " |\n";
  }
  md << "\nTotal time " << static_cast<long>(seconds_since(start)) << " s with " << batch.threads << " threads.\n";
  std::ofstream(output + "/summary.md") << md.str();
  std::fputs(md.str().c_str(), stdout);
  return 0;
}
