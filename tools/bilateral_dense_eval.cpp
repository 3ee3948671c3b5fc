// bilateral_dense_eval: dense correspondence errors on a dataset with dense ground truth.
//
//   bilateral_dense_eval [--data ../shared/data/tosca5k] [--output results] [--every 1]
//                        [--features 50] [--threads 2] [--matching consistent|voting]
//                        [--nearest K] [--rounds R] [--refine N] [--top S]
//                        [--search local|exact] [--spectral K] [--match C] [--no-rival]
//                        [--no-regional-rival] [--best-candidate-rivals] [--no-polish]
//                        [--no-spectral-flips] [--no-part-mirror] [--no-part-curvature]
//                        [--same-count]
//                        [--max-samples M] [--consistent-candidates K] [--alpha A]
//                        [--skip-bordered]
//                        [--bridge-holes S]
//                        [--remeshed | --remeshed-only] [--variants LIST]
//                        [--per-pair]
//
// For every test pair (A, B) (every k-th with --every k): A complete, cut by a plane (40% of
// the area) or with five holes (20%), B complete. Oriented maps of 50 farthest-point samples,
// consistent correspondence (or voting), then dense_correspondence (DenseOptions' defaults,
// or the flags'), and with --spectral K refine_dense (RefineOptions' defaults, last K) in
// bases of K eigenfunctions (computed once per shape, not in the timed dense step). The data is in
// either layout of dataset.hpp: TOSCA (corres/NAME.vts: 5000 points, point i of A corresponds to
// point i of B) or SCAPE (every vertex, the same id on every mesh). About 500 ground-truth points
// per shape are scored (every 10th on TOSCA, every 25th on SCAPE): the error of a point is the
// geodesic distance on B (edge graph) from the image of A's point to B's point, / sqrt(area of B);
// "with flips" also accepts B's symmetric point. Unmatched points count as errors above every
// threshold. With --remeshed (needs meshoptimizer), three more sets of A: re-tessellated parts
// (remesh.hpp) of a third of the area (a plane cut), a fifth (a geodesic ball) and half (24
// holes); about 500 of a part's vertices are scored, each a point on an edge of the dataset
// shape whose two ends are ground-truth points, its distance interpolated between theirs.
// Every set also scores the sparse matches (the share within 0.10). Writes
// OUTPUT/dense_NAME.md and dense_curves_NAME.csv.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "dataset.hpp"
#include "partial.hpp"
#include "remesh.hpp"

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_dense_eval [--data DIR] [--output DIR] [--every K] [--features N] [--threads "
    "N]\n"
    "                            [--matching consistent|voting] [--nearest K] [--rounds R]\n"
    "                            [--refine N] [--top S] [--search local|exact] [--spectral K]\n"
    "                            [--match C] [--no-rival] [--no-regional-rival]\n"
    "                            [--best-candidate-rivals] [--no-polish] [--no-spectral-flips]\n"
    "                            [--no-part-mirror] [--no-part-curvature] [--same-count]\n"
    "                            [--max-samples M]\n"
    "                            [--consistent-candidates K] [--alpha A] [--skip-bordered]\n"
    "                            [--bridge-holes S]\n"
    "                            [--remeshed | --remeshed-only] [--variants LIST]\n"
    "                            [--per-pair]\n"
    "\n"
    "Dense correspondence on the test pairs of DIR (laid out as ../shared/data/tosca5k or as\n"
    "../shared/data/scape): A complete, cut by 40% or with holes, against B complete; writes\n"
    "dense_NAME.md and dense_curves_NAME.csv to the output directory (default results).\n"
    "The landmarks come from consistent correspondence (default) or voting; --nearest,\n"
    "--rounds, --refine, --top and --search set DenseOptions' nearest, rounds,\n"
    "refine_points, top and search; --spectral K refines the map in Laplace-Beltrami bases\n"
    "of K eigenfunctions (refine_dense, RefineOptions' defaults with last K; 0, the default:\n"
    "not refined); --match C makes each pair by bm::match instead (its samples, C candidates,\n"
    "refined with --spectral, and each one's rivals; all of it timed; --no-rival: without\n"
    "MatchOptions' rival; --no-regional-rival: without its regional_rival;\n"
    "--best-candidate-rivals: the rivals of the best candidate alone, not of each\n"
    "(MatchOptions' rival_each_candidate false); --no-polish: a whole pair's map is not\n"
    "refined again without the reach (MatchOptions' polish false); --no-spectral-flips: nor\n"
    "challenged by its spectral flips (MatchOptions' spectral_flips false); --no-part-mirror: a\n"
    "small part's map is not challenged by its mirror image (MatchOptions' part_mirror false);\n"
    "--no-part-curvature: nor its sparse matching weighed by curvature (MatchOptions'\n"
    "part_curvature false); --same-count: the\n"
    "same sample count on both shapes, not alike; --max-samples M: MatchOptions' max_samples); "
    "--consistent-candidates\n"
    "K, --alpha A and --skip-bordered set ConsistentOptions' candidates, alpha and\n"
    "skip_bordered; --bridge-holes S builds every shape with BuildOptions' bridge_holes S;\n"
    "--remeshed adds re-tessellated parts of a third and a fifth of the area and with half\n"
    "of it in holes (needs meshoptimizer;\n"
    "--remeshed-only: those alone); --variants LIST runs the sets named, of complete, cut40,\n"
    "holes, part33, ball20 and holes50, comma-separated (--remeshed-only is\n"
    "part33,ball20,holes50); --per-pair prints a line per pair (its mean errors,\n"
    "landmarks, share turned over, with --match the samples, signature_distance and\n"
    "curvature_distance of the kept map and whether it is the rival's (1) or the regional\n"
    "rival's (2), whether each of the\n"
    "first ten sparse matches is within 0.10) to standard output.\n";

constexpr std::size_t scored_points = 500;  // ground-truth points scored per shape, about

// The sets of A (see main): complete; cut by 40% or with five holes (the original tessellation);
// re-tessellated parts (remesh.hpp): a plane cut keeping a third of the area, a geodesic ball
// of a fifth, and 24 holes removing half.
constexpr const char* variant_names[] = {"complete", "cut40",  "holes",
                                         "part33",   "ball20", "holes50"};
constexpr int variant_count = 6;
const std::vector<char> default_variants = {1, 1, 1, 0, 0, 0};  // without --variants

// The sets run, comma-separated.
std::string variant_list(const std::vector<char>& run) {
  std::string out;
  for (int v = 0; v < variant_count; ++v)
    if (run[static_cast<std::size_t>(v)])
      out += (out.empty() ? "" : ",") + std::string(variant_names[v]);
  return out;
}

// Which sets a comma-separated list names; false on a name that is none of them.
bool parse_variants(const std::string& list, std::vector<char>& run) {
  run.assign(variant_count, 0);
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    const auto* found = std::find(std::begin(variant_names), std::end(variant_names), name);
    if (found == std::end(variant_names)) return false;
    run[static_cast<std::size_t>(found - std::begin(variant_names))] = 1;
    begin = end + 1;
  }
  return true;
}

struct Described {
  cli::MeshD mesh;
  cli::Fields fields;
  cli::Maps maps;
  bm::SpectralBasis<double, std::uint32_t> basis;  // with --spectral
  std::vector<std::uint32_t>
      vertex_of_original;               // cut and holed shapes: original vertex -> vertex, or -1
  std::vector<remesh::Point> original;  // per vertex: where it lies on the dataset's shape
  double kept_area = 1;                 // the share of the dataset shape's area
};

// A dataset shape with its description and the distances to its scored ground-truth points.
struct Scored {
  Described complete;
  std::vector<std::vector<float>> to_truth,
      to_symmetric;  // per scored point: distances on the shape
};

std::size_t spectral = 0;    // --spectral K: ZoomOut up to K eigenfunctions (0: none)
std::size_t candidates = 0;  // --match C: each pair by bm::match with C candidates (0: not)
double bridge_holes = 0;     // --bridge-holes S: BuildOptions::bridge_holes of every shape

// A number as printf's %g writes it (2, 0.5), for the regenerate line.
std::string shortest(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// False, having said why, when a stage refuses the shape.
bool describe(const mesh_io::MeshData& data, std::size_t features, Described& out,
              bm::BuildOptions build = partial::build_options()) {
  build.bridge_holes = bridge_holes;
  auto mesh = cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24,
                                        data.triangles.data(), data.triangles.size(), build);
  if (!mesh) {
    std::fprintf(stderr, "bilateral_dense_eval: %s\n", mesh.status().message().c_str());
    return false;
  }
  out.mesh = std::move(*mesh);
  auto fields = bm::farthest_point_fields(out.mesh, features);
  auto maps = fields ? bm::bilateral_maps(out.mesh, *fields, bm::MapOptions::oriented())
                     : bm::Result<cli::Maps>(fields.status());
  if (!maps) {
    std::fprintf(stderr, "bilateral_dense_eval: %s\n", maps.status().message().c_str());
    return false;
  }
  out.fields = std::move(*fields);
  out.maps = std::move(*maps);
  if (spectral > 0 && candidates == 0) {
    bm::SpectralOptions options;
    options.count = spectral;
    auto basis = bm::laplacian_basis(out.mesh, options);
    if (!basis) {
      std::fprintf(stderr, "bilateral_dense_eval: %s\n", basis.status().message().c_str());
      return false;
    }
    out.basis = std::move(*basis);
  }
  return true;
}

std::vector<float> distances_from(const cli::MeshD& mesh, std::uint32_t source) {
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  std::vector<float> out(mesh.vertex_count(), std::numeric_limits<float>::infinity());
  if (!solver.run(source).ok()) return out;
  for (std::size_t v = 0; v < out.size(); ++v)
    out[v] = static_cast<float>(solver.distance_id(static_cast<bm::Id>(v)));
  return out;
}

// Where a point of the dataset's shape A lies on B by the ground truth: B's points at the two
// ends of its original edge and their mirrors, with the edge's weight (remesh::Point).
struct Truth {
  std::uint32_t at[2], mirror[2];
  double t = 0;
};

// False when an end of the point's edge is no ground-truth point of A.
bool truth_of(const remesh::Point& p, const std::vector<std::uint32_t>& point_of_vertex,
              const dataset::Shape& b, Truth& out) {
  const std::uint32_t g[2] = {point_of_vertex[p.from], point_of_vertex[p.to]};
  for (std::size_t e = 0; e < 2; ++e) {
    if (g[e] == 0xffffffffu) return false;
    out.at[e] = b.truth[g[e]];
    out.mirror[e] = b.symmetric[g[e]];
  }
  out.t = p.t;
  return true;
}

// The error of `image` against the truth, / sqrt(area B): plain, and with the mirror accepted.
// The distance to a point of an edge is interpolated between its ends (both on B's graph).
std::pair<double, double> errors(const dataset::Shape& b, std::uint32_t image, const Truth& truth) {
  const std::vector<float> d = distances_from(b.mesh, image);
  auto at = [&](const std::uint32_t(&ends)[2]) {
    return ((1 - truth.t) * d[ends[0]] + truth.t * d[ends[1]]) / b.sqrt_area;
  };
  const double plain = at(truth.at);
  return {plain, std::min(plain, at(truth.mirror))};
}

struct Result {
  std::vector<double> plain, flipped;  // one per evaluated ground-truth point (inf: unmatched)
  std::vector<double> sparse;          // one per sparse match with ground truth: plain error
  std::vector<double> kept_area;       // A's share of the dataset shape's area, per pair
  std::vector<double> pair_mean;       // the mean plain error of each pair
  std::vector<double> seconds;         // dense step per pair
  // Pairs flagged low_confidence: with --match the one call's (Correspondence::low_confidence,
  // which adds coverage and the sparse matches' doubt), else the dense map's.
  std::size_t low_confidence = 0;
  std::size_t refused = 0;  // pairs with no map (an error)
};

}  // namespace

int main(int argc, char** argv) {
  const char* tool = "bilateral_dense_eval";
  std::string data_dir = "../shared/data/tosca5k", output = "results";
  std::size_t every = 1, features = 50, max_samples = bm::MatchOptions{}.max_samples;
  unsigned threads = 2;
  std::vector<char> run = default_variants;  // the sets of A (variant_names) to run
  bool voting = false, per_pair_lines = false, same_count = false, rival = bm::MatchOptions{}.rival,
       regional_rival = bm::MatchOptions{}.regional_rival,
       rival_each_candidate = bm::MatchOptions{}.rival_each_candidate,
       polish = bm::MatchOptions{}.polish, spectral_flips = bm::MatchOptions{}.spectral_flips,
       part_mirror = bm::MatchOptions{}.part_mirror,
       part_curvature = bm::MatchOptions{}.part_curvature;
  bm::DenseOptions dense_options;
  bm::ConsistentOptions consistent;
  cli::Arguments args(argc, argv, tool);
  while (args.next()) {
    const cli::Flag flag = args.features(features, 3);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    std::size_t t = 0;
    if (args.help(usage)) return 0;
    if (args.is("--data")) {
      if (!args.value(data_dir)) return args.usage_error("--data needs a directory");
    } else if (args.is("--output") || args.is("-o")) {
      if (!args.value(output)) return args.usage_error("--output needs a directory");
    } else if (args.is("--every")) {
      if (!args.size_value(every) || every < 1)
        return args.usage_error("--every needs an integer >= 1");
    } else if (args.is("--matching")) {
      std::string v;
      if (!args.value(v) || (v != "consistent" && v != "voting"))
        return args.usage_error("--matching is consistent or voting");
      voting = v == "voting";
    } else if (args.is("--nearest")) {
      if (!args.size_value(dense_options.nearest))
        return args.usage_error("--nearest needs an integer");
    } else if (args.is("--rounds")) {
      if (!args.size_value(dense_options.rounds))
        return args.usage_error("--rounds needs an integer");
    } else if (args.is("--refine")) {
      if (!args.size_value(dense_options.refine_points))
        return args.usage_error("--refine needs an integer");
    } else if (args.is("--spectral")) {
      if (!args.size_value(spectral)) return args.usage_error("--spectral needs an integer");
    } else if (args.is("--match")) {
      if (!args.size_value(candidates) || candidates < 1 || candidates > 8)
        return args.usage_error("--match needs a candidate count from 1 to 8");
    } else if (args.is("--alpha")) {
      if (!args.number_value(consistent.alpha) || !(consistent.alpha >= 0))
        return args.usage_error("--alpha needs a number >= 0");
    } else if (args.is("--consistent-candidates")) {
      if (!args.size_value(consistent.candidates))
        return args.usage_error("--consistent-candidates needs an integer");
    } else if (args.is("--skip-bordered")) {
      consistent.skip_bordered = true;
    } else if (args.is("--bridge-holes")) {
      if (!args.number_value(bridge_holes) || !(bridge_holes >= 0))
        return args.usage_error("--bridge-holes needs a number >= 0");
    } else if (args.is("--max-samples")) {
      if (!args.size_value(max_samples) || max_samples == 0)
        return args.usage_error("--max-samples needs an integer >= 1");
    } else if (args.is("--same-count")) {
      same_count = true;
    } else if (args.is("--no-rival")) {
      rival = false;
    } else if (args.is("--no-regional-rival")) {
      regional_rival = false;
    } else if (args.is("--best-candidate-rivals")) {
      rival_each_candidate = false;
    } else if (args.is("--no-polish")) {
      polish = false;
    } else if (args.is("--no-spectral-flips")) {
      spectral_flips = false;
    } else if (args.is("--no-part-mirror")) {
      part_mirror = false;
    } else if (args.is("--no-part-curvature")) {
      part_curvature = false;
    } else if (args.is("--remeshed") || args.is("--remeshed-only")) {
      for (int v = 3; v < variant_count; ++v) run[static_cast<std::size_t>(v)] = 1;
      if (args.is("--remeshed-only")) std::fill(run.begin(), run.begin() + 3, 0);
    } else if (args.is("--variants")) {
      std::string list;
      if (!args.value(list) || !parse_variants(list, run))
        return args.usage_error(
            "--variants needs a comma-separated list of complete, cut40, holes, part33, ball20 "
            "and holes50");
    } else if (args.is("--per-pair")) {
      per_pair_lines = true;
    } else if (args.is("--top")) {
      if (!args.number_value(dense_options.top) || !(dense_options.top > 0) ||
          dense_options.top > 1)
        return args.usage_error("--top needs a share in (0, 1]");
    } else if (args.is("--search")) {
      std::string v;
      if (!args.value(v) || (v != "local" && v != "exact"))
        return args.usage_error("--search is local or exact");
      dense_options.search = v == "local" ? bm::Search::local : bm::Search::exact;
    } else if (args.is("--threads")) {
      if (!args.size_value(t) || t < 1 || t > 1024)
        return args.usage_error("--threads needs an integer from 1 to 1024");
      threads = static_cast<unsigned>(t);
    } else {
      return args.usage_error("unknown argument " + args.current());
    }
  }
  if ((run[3] || run[4] || run[5]) && !remesh::available())
    return args.usage_error(
        "the re-tessellated parts need meshoptimizer (Debian: libmeshoptimizer-dev)");
  const auto start = std::chrono::steady_clock::now();
  dataset::Dataset data;
  if (!dataset::load(data_dir, every, threads, tool, data)) return 1;
  const auto& pairs = data.pairs;
  std::vector<std::string> names;
  for (const auto& [name, shape] : data.shapes) names.push_back(name);
  const std::size_t truth_step =
      std::max<std::size_t>(1, data.shapes.begin()->second.truth.size() / scored_points);
  std::map<std::string, Scored> scored;
  for (const auto& name : names) scored[name];
  std::atomic<bool> failed{false};
  cli::parallel_each(names.size(), threads, [&](std::size_t i) {
    const dataset::Shape& s = data.shapes.at(names[i]);
    Scored& out = scored.at(names[i]);
    if (!describe(s.data, features, out.complete)) {
      std::fprintf(stderr, "%s: %s: cannot describe\n", tool, names[i].c_str());
      failed = true;
      return;
    }
    for (std::uint32_t v = 0; v < s.mesh.vertex_count(); ++v)
      out.complete.original.push_back({v, v, 0});
    for (std::size_t g = 0; g < s.truth.size(); g += truth_step) {
      out.to_truth.push_back(distances_from(s.mesh, s.truth[g]));
      out.to_symmetric.push_back(distances_from(s.mesh, s.symmetric[g]));
    }
  });
  if (failed) return 1;
  std::fprintf(stderr, "%s: %zu shapes, %zu pairs (%.0f s)\n", tool, names.size(), pairs.size(),
               cli::seconds_since(start));

  // Unmatched points count as error 1 (the largest an error can reasonably be).
  auto mean = [](const std::vector<double>& e) {
    double sum = 0;
    for (double x : e) sum += std::isfinite(x) ? x : 1.0;
    return e.empty() ? 0.0 : sum / static_cast<double>(e.size());
  };
  auto share = [](const std::vector<double>& e, double t) {
    std::size_t n = 0;
    for (double x : e) n += x <= t;
    return e.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(e.size());
  };
  // The shapes of each variant of A (variant_names).
  auto make_part = [](const mesh_io::MeshData& m, int variant) {
    if (variant == 1) return partial::cut_by_plane(m, 0.4);
    if (variant == 2) return partial::punch_holes(m, 5, 0.2);
    return remesh::set_part(m, static_cast<std::size_t>(variant - 3));
  };
  // Per shape, its ground-truth point at each vertex (the first; -1: none).
  std::map<std::string, std::vector<std::uint32_t>> point_of_vertex;
  for (const auto& [name, shape] : data.shapes) {
    auto& of = point_of_vertex[name];
    of.assign(shape.mesh.vertex_count(), 0xffffffffu);
    for (std::size_t g = shape.truth.size(); g-- > 0;)
      of[shape.truth[g]] = static_cast<std::uint32_t>(g);
  }
  std::vector<Result> results(static_cast<std::size_t>(variant_count));
  for (int variant = 0; variant < variant_count; ++variant) {
    if (!run[static_cast<std::size_t>(variant)]) continue;
    // The A side of each pair: the complete shape or its partial copy.
    std::map<std::string, Described> partials;
    if (variant > 0) {
      std::set<std::string> firsts;
      for (const auto& [a, b] : pairs) firsts.insert(a);
      const std::vector<std::string> list(firsts.begin(), firsts.end());
      for (const auto& a : list) partials[a];
      cli::parallel_each(list.size(), threads, [&](std::size_t i) {
        const dataset::Shape& s = data.shapes.at(list[i]);
        const partial::Partial p = make_part(s.data, variant);
        remesh::Part part;
        if (variant < 3) {
          part = remesh::as_is(p);
        } else if (!remesh::retessellate(p, part)) {
          failed = true;
          return;
        }
        Described& d = partials.at(list[i]);
        if (!describe(part.mesh, features, d,
                      variant < 3 ? partial::build_options() : remesh::build_options())) {
          failed = true;
          return;
        }
        d.original = std::move(part.original);
        d.kept_area = 1 - p.removed_area_fraction;
        d.vertex_of_original.assign(s.mesh.vertex_count(), 0xffffffffu);
        if (variant < 3) {  // the inverse of `original` (not remeshed: vertices of the shape)
          for (std::size_t v = 0; v < d.original.size(); ++v)
            d.vertex_of_original[d.original[v].from] = static_cast<std::uint32_t>(v);
        }
      });
      if (failed) return 1;
    }
    std::vector<Result> per_pair(pairs.size());
    std::vector<std::string> lines(pairs.size());
    std::vector<std::size_t> chosen(pairs.size(), features);  // --match: the samples kept
    std::vector<double> score(pairs.size(), -1);              // and its signature_distance
    std::vector<double> curvature(pairs.size(), -1);          // and curvature_distance
    std::vector<char> rival_kept(pairs.size(), 0);            // whether it is the rival
    std::vector<std::size_t> flip_kept(pairs.size(), 0);      // its spectral_flip
    std::vector<char> mirror_kept(pairs.size(), 0);           // and part_mirror
    cli::parallel_each(pairs.size(), threads, [&](std::size_t k) {
      const dataset::Shape& a = data.shapes.at(pairs[k].first);
      const dataset::Shape& b_shape = data.shapes.at(pairs[k].second);
      const Scored& b = scored.at(pairs[k].second);
      const Described& da =
          variant == 0 ? scored.at(pairs[k].first).complete : partials.at(pairs[k].first);
      const std::vector<std::uint32_t>& truth_points = point_of_vertex.at(pairs[k].first);
      const auto t0 = std::chrono::steady_clock::now();
      using DenseResult = bm::Result<bm::DenseCorrespondence<double, std::uint32_t>>;
      DenseResult map = bm::Status(bm::Error::invalid_argument, "not made");
      bm::Matches<double, std::uint32_t> matches;
      bool flagged = false;  // see Result::low_confidence
      if (candidates > 0) {  // the one call, samples to refined map (timed whole)
        bm::MatchOptions options;
        options.samples = features;
        options.dense_options = dense_options;
        options.refine = spectral > 0;
        options.spectral.count = spectral > 0 ? spectral : 1;
        options.refine_options.last = spectral;
        options.candidates = candidates;
        options.rival = rival;
        options.regional_rival = regional_rival;
        options.rival_each_candidate = rival_each_candidate;
        options.polish = polish;
        options.spectral_flips = spectral_flips;
        options.part_mirror = part_mirror;
        options.part_curvature = part_curvature;
        options.alike = !same_count;
        options.max_samples = max_samples;
        options.consistent = consistent;
        auto found = bm::match(da.mesh, b.complete.mesh, options);
        map = found ? DenseResult(found->dense) : DenseResult(found.status());
        if (found) matches = found->matches;
        flagged = found && found->low_confidence;
        if (found && per_pair_lines) {
          chosen[k] = found->samples;
          score[k] = found->signature_distance;
          curvature[k] = found->curvature_distance;
          rival_kept[k] = found->regional_rival ? 2 : found->rival;
          flip_kept[k] = found->spectral_flip;
          mirror_kept[k] = found->part_mirror;
        }
      } else {
        auto sparse = voting ? bm::vote_correspondence(da.maps, b.complete.maps)
                             : bm::consistent_correspondence(da.maps, da.fields, b.complete.maps,
                                                             b.complete.fields, consistent);
        map = sparse ? bm::dense_correspondence(da.mesh, b.complete.mesh, *sparse, dense_options)
                     : DenseResult(sparse.status());
        if (sparse) matches = std::move(*sparse);
      }
      if (!map) {
        ++per_pair[k].refused;
        std::fprintf(stderr, "%s: %s -> %s (%s): %s\n", tool, pairs[k].first.c_str(),
                     pairs[k].second.c_str(), variant_names[variant],
                     map.status().message().c_str());
      }
      if (map && spectral > 0 && candidates == 0) {
        bm::RefineOptions refine;
        refine.last = spectral;
        map = bm::refine_dense(da.mesh, b.complete.mesh, *map, da.basis, b.complete.basis, refine);
      }
      if (candidates == 0) flagged = map && map->low_confidence;
      if (flagged) ++per_pair[k].low_confidence;
      per_pair[k].seconds.push_back(cli::seconds_since(t0));
      per_pair[k].kept_area.push_back(da.kept_area);
      constexpr auto unmatched = bm::DenseCorrespondence<double, std::uint32_t>::unmatched;
      const double inf = std::numeric_limits<double>::infinity();
      if (variant < 3) {  // the dataset's points, on distances computed once per shape of B
        for (std::size_t g = 0, used = 0; g < a.truth.size(); g += truth_step, ++used) {
          const std::uint32_t va = variant == 0 ? a.truth[g] : da.vertex_of_original[a.truth[g]];
          if (va == 0xffffffffu) continue;  // cut away
          const std::uint32_t image = map ? map->image[va] : unmatched;
          double plain = inf, flipped = plain;
          if (image != unmatched) {
            plain = b.to_truth[used][image] / b_shape.sqrt_area;
            flipped = std::min(
                plain, static_cast<double>(b.to_symmetric[used][image]) / b_shape.sqrt_area);
          }
          per_pair[k].plain.push_back(plain);
          per_pair[k].flipped.push_back(flipped);
        }
      } else {  // a remeshed part: about scored_points of its vertices, each a point of an edge
        const std::size_t step = std::max<std::size_t>(1, da.original.size() / scored_points);
        for (std::size_t v = 0; v < da.original.size(); v += step) {
          Truth truth;
          if (!truth_of(da.original[v], truth_points, b_shape, truth)) continue;
          const std::uint32_t image = map ? map->image[v] : unmatched;
          const auto [plain, flipped] =
              image == unmatched ? std::pair{inf, inf} : errors(b_shape, image, truth);
          per_pair[k].plain.push_back(plain);
          per_pair[k].flipped.push_back(flipped);
        }
      }
      per_pair[k].pair_mean.push_back(mean(per_pair[k].plain));
      for (const auto& m : matches) {  // the sparse matches with ground truth, plain
        Truth truth;
        if (truth_of(da.original[m.a], truth_points, b_shape, truth))
          per_pair[k].sparse.push_back(errors(b_shape, m.b, truth).first);
      }
      if (per_pair_lines && map) {
        std::string first;  // the first ten matches (best first): 1 within 0.10, 0 not
        for (std::size_t i = 0; i < std::min<std::size_t>(10, per_pair[k].sparse.size()); ++i)
          first += per_pair[k].sparse[i] <= 0.10 ? '1' : '0';
        char line[480];
        std::snprintf(
            line, sizeof line,
            "%s %s %s mean %.3f flips %.3f sparse %.2f area %.2f landmarks %zu agreed %zu/%zu "
            "turned %.3f rounds %zu samples %zu score %.4f curvature %.4f rival %d "
            "spectral-flip %zu part-mirror %d first %s%s\n",
            variant_names[variant], pairs[k].first.c_str(), pairs[k].second.c_str(),
            mean(per_pair[k].plain), mean(per_pair[k].flipped), share(per_pair[k].sparse, 0.10),
            da.kept_area, map->landmarks.size(), map->agreed, map->offered,
            static_cast<double>(map->turned_over), map->rounds, chosen[k], score[k], curvature[k],
            rival_kept[k], flip_kept[k], mirror_kept[k], first.c_str(),
            flagged ? " low-confidence" : "");
        lines[k] = line;
      }
    });
    for (const std::string& line : lines) std::fputs(line.c_str(), stdout);
    Result& total = results[static_cast<std::size_t>(variant)];
    for (const Result& r : per_pair) {
      total.plain.insert(total.plain.end(), r.plain.begin(), r.plain.end());
      total.flipped.insert(total.flipped.end(), r.flipped.begin(), r.flipped.end());
      total.sparse.insert(total.sparse.end(), r.sparse.begin(), r.sparse.end());
      total.seconds.insert(total.seconds.end(), r.seconds.begin(), r.seconds.end());
      total.kept_area.insert(total.kept_area.end(), r.kept_area.begin(), r.kept_area.end());
      total.pair_mean.insert(total.pair_mean.end(), r.pair_mean.begin(), r.pair_mean.end());
      total.low_confidence += r.low_confidence;
      total.refused += r.refused;
    }
    std::fprintf(stderr, "%s: %s done (%.0f s)\n", tool, variant_names[variant],
                 cli::seconds_since(start));
  }

  const std::string& name = data.name;
  std::filesystem::create_directories(output);
  std::ofstream md(output + "/dense_" + name + ".md"),
      csv(output + "/dense_curves_" + name + ".csv");

  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  md << "# Dense correspondence on " << name << "\n\n"
     << pairs.size() << " test pairs; oriented maps of " << features << " samples, "
     << (voting ? "voting" : "consistent correspondence") << ", `dense_correspondence` "
     << "(nearest " << dense_options.nearest << ", " << dense_options.rounds << " rounds of "
     << dense_options.refine_points << " points, "
     << (dense_options.search == bm::Search::local ? "local" : "exact") << " search)"
     << (candidates > 0
             ? ", by `match` with " + std::to_string(candidates) + " candidates" +
                   (rival ? " and the rival" : "") +
                   (rival && regional_rival ? " and the regional rival" : "") +
                   (rival ? (rival_each_candidate ? " of each candidate" : " of the best candidate")
                          : "") +
                   (spectral > 0 && polish ? ", the whole pairs' maps polished" : "") +
                   (spectral > 0 && spectral_flips
                        ? ", the whole pairs' maps challenged by their spectral flips"
                        : "") +
                   (spectral > 0 && part_mirror
                        ? ", the small parts' maps challenged by their mirror images"
                        : "") +
                   (part_curvature ? ", the small parts' matchings weighed by curvature" : "")
             : std::string())
     << (spectral > 0 ? ", then `refine_dense` in bases of " + std::to_string(spectral) +
                            (candidates > 0 ? " eigenfunctions (all of it timed)"
                                            : " eigenfunctions (computed once per shape, "
                                              "outside the timed step)")
                      : std::string())
     << "; error of every " << truth_step << "th ground-truth point, geodesic on B / sqrt(area B). "
     << "Means and shares count unmatched points as error 1; flagged: pairs flagged "
     << (candidates > 0 ? "`Correspondence::low_confidence`" : "`low_confidence` on the dense map")
     << "; refused: pairs with no map.\n\n"
     << "Regenerate: `bilateral_dense_eval --data " << data_dir << " --every " << every
     << " --threads " << threads << (voting ? " --matching voting" : "")
     << (spectral > 0 ? " --spectral " + std::to_string(spectral) : std::string())
     << (candidates > 0 ? " --match " + std::to_string(candidates) : std::string())
     << (candidates > 0 && !rival ? " --no-rival" : "")
     << (candidates > 0 && rival && !regional_rival ? " --no-regional-rival" : "")
     << (candidates > 0 && rival && !rival_each_candidate ? " --best-candidate-rivals" : "")
     << (candidates > 0 && spectral > 0 && !polish ? " --no-polish" : "")
     << (candidates > 0 && spectral > 0 && !spectral_flips ? " --no-spectral-flips" : "")
     << (candidates > 0 && spectral > 0 && !part_mirror ? " --no-part-mirror" : "")
     << (candidates > 0 && !part_curvature ? " --no-part-curvature" : "")
     << (same_count ? " --same-count" : "")
     << (max_samples != bm::MatchOptions{}.max_samples
             ? " --max-samples " + std::to_string(max_samples)
             : std::string())
     << (consistent.skip_bordered ? " --skip-bordered" : "")
     << (bridge_holes > 0 ? " --bridge-holes " + shortest(bridge_holes) : std::string())
     << (consistent.alpha > 0 ? " --alpha " + shortest(consistent.alpha) : std::string())
     << (consistent.candidates != bm::ConsistentOptions{}.candidates
             ? " --consistent-candidates " + std::to_string(consistent.candidates)
             : std::string())
     << (run != default_variants ? " --variants " + variant_list(run) : std::string()) << "`\n\n"
     << "| A | points | mean | mean, flips | <= 0.05 | <= 0.10 | <= 0.25 | <= 0.10, flips | "
        "unmatched | flagged | refused | dense step per pair (median s) | A's area | sparse <= "
        "0.10 | pairs with mean <= 0.10 |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "variant,threshold,plain,flips\n";
  for (std::size_t v = 0; v < results.size(); ++v) {
    const Result& r = results[v];
    if (r.kept_area.empty()) continue;  // a set not run (--variants)
    const auto [least, most] = std::minmax_element(r.kept_area.begin(), r.kept_area.end());
    std::size_t good = 0;
    for (double m : r.pair_mean) good += m <= 0.10;
    char line[640];
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %zu | %.3f "
                  "| %.2f-%.2f | %.3f | %zu of %zu |\n",
                  variant_names[v], r.plain.size(), mean(r.plain), mean(r.flipped),
                  share(r.plain, 0.05), share(r.plain, 0.10), share(r.plain, 0.25),
                  share(r.flipped, 0.10), 1 - share(r.plain, std::numeric_limits<double>::max()),
                  r.low_confidence, r.refused, median(r.seconds), *least, *most,
                  share(r.sparse, 0.10), good, r.pair_mean.size());
    md << line;
    for (int t = 0; t <= 25; ++t) {
      csv << variant_names[v] << ',' << t / 100.0 << ',' << share(r.plain, t / 100.0) << ','
          << share(r.flipped, t / 100.0) << '\n';
    }
  }
  md << "\nTotal time " << static_cast<long>(cli::seconds_since(start)) << " s on " << threads
     << " threads.\n";
  md.close();
  csv.close();
  if (!md || !csv) {
    std::fprintf(stderr, "%s: cannot write to %s\n", tool, output.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s: done (%.0f s)\n", tool, cli::seconds_since(start));
  return 0;
}
