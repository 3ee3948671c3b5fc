// bilateral_dense_eval: dense correspondence errors on a dataset with dense ground truth.
//
//   bilateral_dense_eval [--data ../shared/data/tosca5k] [--output results] [--every 1]
//                        [--features 50] [--threads 2] [--matching consistent|voting]
//                        [--nearest K] [--rounds R] [--refine N] [--top S]
//                        [--search local|exact] [--spectral K] [--match C] [--per-pair]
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
// threshold. Writes OUTPUT/dense_NAME.md and dense_curves_NAME.csv.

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

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_dense_eval [--data DIR] [--output DIR] [--every K] [--features N] [--threads "
    "N]\n"
    "                            [--matching consistent|voting] [--nearest K] [--rounds R]\n"
    "                            [--refine N] [--top S] [--search local|exact] [--spectral K]\n"
    "                            [--match C] [--per-pair]\n"
    "\n"
    "Dense correspondence on the test pairs of DIR (laid out as ../shared/data/tosca5k or as\n"
    "../shared/data/scape): A complete, cut by 40% or with holes, against B complete; writes\n"
    "dense_NAME.md and dense_curves_NAME.csv to the output directory (default results).\n"
    "The landmarks come from consistent correspondence (default) or voting; --nearest,\n"
    "--rounds, --refine, --top and --search set DenseOptions' nearest, rounds,\n"
    "refine_points, top and search; --spectral K refines the map in Laplace-Beltrami bases\n"
    "of K eigenfunctions (refine_dense, RefineOptions' defaults with last K; 0, the default:\n"
    "not refined); --match C makes each pair by bm::match instead (its samples, C candidates,\n"
    "refined with --spectral; all of it timed); --per-pair prints a line per pair (its mean "
    "errors,\n"
    "landmarks, share turned over) to standard output.\n";

constexpr std::size_t scored_points = 500;  // ground-truth points scored per shape, about

struct Described {
  cli::MeshD mesh;
  cli::Fields fields;
  cli::Maps maps;
  bm::SpectralBasis<double, std::uint32_t> basis;  // with --spectral
  std::vector<std::uint32_t>
      vertex_of_original;  // partial shapes: original vertex -> vertex, or -1
};

// A dataset shape with its description and the distances to its scored ground-truth points.
struct Scored {
  Described complete;
  std::vector<std::vector<float>> to_truth,
      to_symmetric;  // per scored point: distances on the shape
};

std::size_t spectral = 0;    // --spectral K: ZoomOut up to K eigenfunctions (0: none)
std::size_t candidates = 0;  // --match C: each pair by bm::match with C candidates (0: not)

bool describe(const mesh_io::MeshData& data, std::size_t features, Described& out) {
  auto mesh = cli::MeshD::build_strided(data.positions.data(), data.vertex_count(), 24,
                                        data.triangles.data(), data.triangles.size(),
                                        partial::build_options());
  if (!mesh) return false;
  out.mesh = std::move(*mesh);
  auto fields = bm::farthest_point_fields(out.mesh, features);
  if (!fields) return false;
  auto maps = bm::bilateral_maps(out.mesh, *fields, bm::MapOptions::oriented());
  if (!maps) return false;
  out.fields = std::move(*fields);
  out.maps = std::move(*maps);
  if (spectral > 0 && candidates == 0) {
    bm::SpectralOptions options;
    options.count = spectral;
    auto basis = bm::laplacian_basis(out.mesh, options);
    if (!basis) return false;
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

struct Result {
  std::vector<double> plain, flipped;  // one per evaluated ground-truth point (inf: unmatched)
  std::vector<double> seconds;         // dense step per pair
  std::size_t low_confidence = 0;  // pairs whose map is flagged DenseCorrespondence::low_confidence
  std::size_t refused = 0;         // pairs with no map (an error)
};

}  // namespace

int main(int argc, char** argv) {
  const char* tool = "bilateral_dense_eval";
  std::string data_dir = "../shared/data/tosca5k", output = "results";
  std::size_t every = 1, features = 50;
  unsigned threads = 2;
  bool voting = false, per_pair_lines = false;
  bm::DenseOptions dense_options;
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
  const char* variant_names[] = {"complete", "cut40", "holes"};
  std::vector<Result> results(3);
  for (int variant = 0; variant < 3; ++variant) {
    // The A side of each pair: the complete shape or its partial copy.
    std::map<std::string, Described> partials;
    if (variant > 0) {
      std::set<std::string> firsts;
      for (const auto& [a, b] : pairs) firsts.insert(a);
      const std::vector<std::string> list(firsts.begin(), firsts.end());
      for (const auto& a : list) partials[a];
      cli::parallel_each(list.size(), threads, [&](std::size_t i) {
        const dataset::Shape& s = data.shapes.at(list[i]);
        const partial::Partial p = variant == 1 ? partial::cut_by_plane(s.data, 0.4)
                                                : partial::punch_holes(s.data, 5, 0.2);
        Described& d = partials.at(list[i]);
        if (!describe(p.mesh, features, d)) {
          failed = true;
          return;
        }
        d.vertex_of_original.assign(s.mesh.vertex_count(), 0xffffffffu);
        for (std::size_t v = 0; v < p.original_vertex.size(); ++v)
          d.vertex_of_original[p.original_vertex[v]] = static_cast<std::uint32_t>(v);
      });
      if (failed) return 1;
    }
    std::vector<Result> per_pair(pairs.size());
    std::vector<std::string> lines(pairs.size());
    std::vector<std::size_t> chosen(pairs.size(), features);  // --match: the samples kept
    cli::parallel_each(pairs.size(), threads, [&](std::size_t k) {
      const dataset::Shape& a = data.shapes.at(pairs[k].first);
      const dataset::Shape& b_shape = data.shapes.at(pairs[k].second);
      const Scored& b = scored.at(pairs[k].second);
      const Described& da =
          variant == 0 ? scored.at(pairs[k].first).complete : partials.at(pairs[k].first);
      const auto t0 = std::chrono::steady_clock::now();
      using DenseResult = bm::Result<bm::DenseCorrespondence<double, std::uint32_t>>;
      DenseResult map = bm::Status(bm::Error::invalid_argument, "not made");
      if (candidates > 0) {  // the one call, samples to refined map (timed whole)
        bm::MatchOptions options;
        options.samples = features;
        options.dense_options = dense_options;
        options.refine = spectral > 0;
        options.spectral.count = spectral > 0 ? spectral : 1;
        options.refine_options.last = spectral;
        options.candidates = candidates;
        auto found = bm::match(da.mesh, b.complete.mesh, options);
        map = found ? DenseResult(found->dense) : DenseResult(found.status());
        if (found && per_pair_lines) chosen[k] = found->samples;
      } else {
        auto matches = voting ? bm::vote_correspondence(da.maps, b.complete.maps)
                              : bm::consistent_correspondence(da.maps, da.fields, b.complete.maps,
                                                              b.complete.fields);
        map = matches ? bm::dense_correspondence(da.mesh, b.complete.mesh, *matches, dense_options)
                      : DenseResult(matches.status());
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
      if (map && map->low_confidence) ++per_pair[k].low_confidence;
      per_pair[k].seconds.push_back(cli::seconds_since(t0));
      for (std::size_t g = 0, used = 0; g < a.truth.size(); g += truth_step, ++used) {
        const std::uint32_t va = variant == 0 ? a.truth[g] : da.vertex_of_original[a.truth[g]];
        if (va == 0xffffffffu) continue;  // cut away
        const std::uint32_t image =
            map ? map->image[va] : bm::DenseCorrespondence<double, std::uint32_t>::unmatched;
        double plain = std::numeric_limits<double>::infinity(), flipped = plain;
        if (image != bm::DenseCorrespondence<double, std::uint32_t>::unmatched) {
          plain = b.to_truth[used][image] / b_shape.sqrt_area;
          flipped =
              std::min(plain, static_cast<double>(b.to_symmetric[used][image]) / b_shape.sqrt_area);
        }
        per_pair[k].plain.push_back(plain);
        per_pair[k].flipped.push_back(flipped);
      }
      if (per_pair_lines && map) {
        char line[256];
        std::snprintf(
            line, sizeof line,
            "%s %s %s mean %.3f flips %.3f landmarks %zu agreed %zu/%zu turned %.3f rounds %zu "
            "samples %zu%s\n",
            variant_names[variant], pairs[k].first.c_str(), pairs[k].second.c_str(),
            mean(per_pair[k].plain), mean(per_pair[k].flipped), map->landmarks.size(), map->agreed,
            map->offered, static_cast<double>(map->turned_over), map->rounds, chosen[k],
            map->low_confidence ? " low-confidence" : "");
        lines[k] = line;
      }
    });
    for (const std::string& line : lines) std::fputs(line.c_str(), stdout);
    for (const Result& r : per_pair) {
      results[static_cast<std::size_t>(variant)].plain.insert(
          results[static_cast<std::size_t>(variant)].plain.end(), r.plain.begin(), r.plain.end());
      results[static_cast<std::size_t>(variant)].flipped.insert(
          results[static_cast<std::size_t>(variant)].flipped.end(), r.flipped.begin(),
          r.flipped.end());
      results[static_cast<std::size_t>(variant)].seconds.insert(
          results[static_cast<std::size_t>(variant)].seconds.end(), r.seconds.begin(),
          r.seconds.end());
      results[static_cast<std::size_t>(variant)].low_confidence += r.low_confidence;
      results[static_cast<std::size_t>(variant)].refused += r.refused;
    }
    std::fprintf(stderr, "%s: %s done (%.0f s)\n", tool, variant_names[variant],
                 cli::seconds_since(start));
  }

  const std::string& name = data.name;
  std::filesystem::create_directories(output);
  std::ofstream md(output + "/dense_" + name + ".md"),
      csv(output + "/dense_curves_" + name + ".csv");

  auto share = [](const std::vector<double>& e, double t) {
    std::size_t n = 0;
    for (double x : e) n += x <= t;
    return e.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(e.size());
  };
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
     << (candidates > 0 ? ", by `match` with " + std::to_string(candidates) + " candidates"
                        : std::string())
     << (spectral > 0 ? ", then `refine_dense` in bases of " + std::to_string(spectral) +
                            (candidates > 0 ? " eigenfunctions (all of it timed)"
                                            : " eigenfunctions (computed once per shape, "
                                              "outside the timed step)")
                      : std::string())
     << "; error of every " << truth_step << "th ground-truth point, geodesic on B / sqrt(area B). "
     << "Means and shares count unmatched points as error 1; flagged: pairs whose map has "
        "`low_confidence`; refused: pairs with no map.\n\n"
     << "Regenerate: `bilateral_dense_eval --data " << data_dir << " --every " << every
     << " --threads " << threads << (voting ? " --matching voting" : "")
     << (spectral > 0 ? " --spectral " + std::to_string(spectral) : std::string())
     << (candidates > 0 ? " --match " + std::to_string(candidates) : std::string()) << "`\n\n"
     << "| A | points | mean | mean, flips | <= 0.05 | <= 0.10 | <= 0.25 | <= 0.10, flips | "
        "unmatched | flagged | refused | dense step per pair (median s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "variant,threshold,plain,flips\n";
  for (std::size_t v = 0; v < 3; ++v) {
    const Result& r = results[v];
    char line[512];
    std::snprintf(
        line, sizeof line,
        "| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %zu | %.3f |\n",
        variant_names[v], r.plain.size(), mean(r.plain), mean(r.flipped), share(r.plain, 0.05),
        share(r.plain, 0.10), share(r.plain, 0.25), share(r.flipped, 0.10),
        1 - share(r.plain, std::numeric_limits<double>::max()), r.low_confidence, r.refused,
        median(r.seconds));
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
