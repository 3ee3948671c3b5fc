// bilateral_retrieval_eval: retrieval on a collection, for every ranking (paper Section 4.2,
// and the hub-aware rankings of docs/matching.md).
//
//   bilateral_retrieval_eval --data DIR [--classes FILE] [--name NAME] [--output results]
//                            [--points 20] [--member-points 30] [--threads 2]
//
// Every mesh of DIR is a complete shape of the collection; the queries are the complete
// shapes (each ranked against the others), each shape with 40% of its area cut away by a
// plane, and each with five holes (20% of the area), ranked against the complete shapes
// with its own original left out. For each ranking and k: top-1, top-3 and top-5 hit rates
// (a shape of the query's class first / among the first 3 / 5) and the largest number of
// top-5 lists one shape appears in (hubness). Then the shortlist's cost in hits, and the
// partial ranking (Ranking::partial: the query-to-shape half of eq. (5), no radii) with members
// of the queries' points and of --member-points.
//
// Writes OUTPUT/retrieval_NAME.csv and OUTPUT/retrieval_NAME.md.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "collection.hpp"
#include "partial.hpp"

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_retrieval_eval --data DIR [--classes FILE] [--name NAME] [--output DIR]\n"
    "                                [--points N] [--member-points M] [--threads N]\n"
    "\n"
    "Scores retrieval on the collection in DIR (every .off/.obj/.ply) for complete, cut (40%)\n"
    "and holed (5 holes, 20%) queries, with eq. (5), local scaling and CSLS at several k,\n"
    "the shortlist at several sizes, and the partial ranking (members of N and of M points,\n"
    "default 30). Classes: --classes lines 'A-B name' of file numbers\n"
    "(watertight10's classes.txt), or else a file name's letters before its first digit.\n"
    "Writes OUTPUT/retrieval_NAME.csv and .md (NAME: the directory's name).\n";

struct Score {
  std::string queries, ranking;
  std::size_t k = 0, shortlist = 0, count = 0, top1 = 0, top3 = 0, top5 = 0, largest_top5 = 0;
};

// Scores one query set: rows[q] holds the eq. (5) distance of query q to every shape (+inf
// where not compared), `own[q]` the shape left out (the query itself or its original).
Score score_rows(const std::vector<std::vector<double>>& rows, const std::vector<std::size_t>& own,
                 const std::vector<double>& radii, bm::Ranking ranking, std::size_t k,
                 const std::vector<std::string>& classes) {
  Score s;
  s.k = k;
  s.count = rows.size();
  std::vector<std::size_t> in_top5(classes.size(), 0);
  for (std::size_t q = 0; q < rows.size(); ++q) {
    std::vector<double> others;
    for (std::size_t x = 0; x < rows[q].size(); ++x) {
      if (x != own[q]) others.push_back(rows[q][x]);
    }
    const double r_query = bm::neighbourhood_radius(others, k);
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t x = 0; x < rows[q].size(); ++x) {
      if (x == own[q] || !std::isfinite(rows[q][x])) continue;
      order.push_back({bm::ranking_score(rows[q][x], r_query, radii[x], ranking), x});
    }
    std::sort(order.begin(), order.end());
    bool hit1 = false, hit3 = false, hit5 = false;
    for (std::size_t r = 0; r < std::min<std::size_t>(5, order.size()); ++r) {
      ++in_top5[order[r].second];
      const bool same = classes[order[r].second] == classes[own[q]];
      hit1 = hit1 || (r == 0 && same);
      hit3 = hit3 || (r < 3 && same);
      hit5 = hit5 || same;
    }
    s.top1 += hit1;
    s.top3 += hit3;
    s.top5 += hit5;
  }
  s.largest_top5 = *std::max_element(in_top5.begin(), in_top5.end());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const char* tool = "bilateral_retrieval_eval";
  std::string data_dir, classes_file, name, output = "results";
  std::size_t points = 20, member_points_dense = 30;
  bm::Execution batch;
  batch.threads = 2;
  cli::Arguments args(argc, argv, tool);
  while (args.next()) {
    cli::Flag flag = args.threads(batch);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    if (args.help(usage)) return 0;
    if (args.is("--data")) {
      if (!args.value(data_dir)) return args.usage_error("--data needs a directory");
    } else if (args.is("--classes")) {
      if (!args.value(classes_file)) return args.usage_error("--classes needs a file");
    } else if (args.is("--name")) {
      if (!args.value(name)) return args.usage_error("--name needs a word");
    } else if (args.is("--points")) {
      if (!args.size_value(points) || points < 2)
        return args.usage_error("--points needs an integer >= 2");
    } else if (args.is("--member-points")) {
      if (!args.size_value(member_points_dense) || member_points_dense < 2)
        return args.usage_error("--member-points needs an integer >= 2");
    } else {
      return args.usage_error("unknown argument " + args.current());
    }
  }
  if (data_dir.empty()) return args.usage_error("give --data DIR");
  if (name.empty()) name = std::filesystem::path(data_dir).lexically_normal().filename().string();
  if (name.empty())
    name = std::filesystem::path(data_dir).lexically_normal().parent_path().filename().string();
  collection::Classes classes;
  if (!classes_file.empty() && !classes.read(classes_file, tool)) return 1;
  std::vector<std::string> paths;
  if (!collection::expand_path(data_dir, paths, tool) || paths.empty()) {
    std::fprintf(stderr, "%s: %s: no meshes\n", tool, data_dir.c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  const unsigned threads =
      batch.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : batch.threads;
  bm::SignatureRecipe recipe;
  recipe.points = points;

  // Complete shapes, then the partial queries made from them.
  collection::Signatures complete =
      collection::make_signatures(paths, recipe, true, threads, true, tool);
  if (complete.skipped() > 0) {
    std::fprintf(stderr, "%s: %zu meshes could not be used\n", tool, complete.skipped());
    return 1;
  }
  const std::size_t n = paths.size();
  std::vector<std::string> class_of(n);
  for (std::size_t i = 0; i < n; ++i) class_of[i] = classes.of(paths[i]);
  std::fprintf(stderr, "%s: %zu signatures (%.0f s)\n", tool, n, cli::seconds_since(start));
  struct QuerySet {
    std::string name;
    std::vector<cli::Maps> maps;
  };
  std::vector<QuerySet> sets = {{"complete", complete.maps}, {"cut40", {}}, {"holes", {}}};
  for (std::size_t s = 1; s < sets.size(); ++s) {
    sets[s].maps.resize(n);
    std::vector<char> ok(n, 0);
    cli::parallel_each(n, threads, [&](std::size_t i) {
      const partial::Partial p = s == 1 ? partial::cut_by_plane(complete.data[i], 0.4)
                                        : partial::punch_holes(complete.data[i], 5, 0.2);
      auto mesh = cli::MeshD::build_strided(p.mesh.positions.data(), p.mesh.vertex_count(), 24,
                                            p.mesh.triangles.data(), p.mesh.triangles.size(),
                                            partial::build_options());
      if (!mesh) return;
      auto sig = bm::retrieval_signature(*mesh, points);
      if (!sig) return;
      sets[s].maps[i] = std::move(*sig);
      ok[i] = 1;
    });
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i]) {
        std::fprintf(stderr, "%s: %s: the %s query could not be made\n", tool, paths[i].c_str(),
                     sets[s].name.c_str());
        return 1;
      }
    }
    std::fprintf(stderr, "%s: %s queries (%.0f s)\n", tool, sets[s].name.c_str(),
                 cli::seconds_since(start));
  }

  // Eq. (5) between every query and every shape: the complete matrix is symmetric.
  std::vector<std::vector<std::vector<double>>> rows(
      sets.size(), std::vector<std::vector<double>>(n, std::vector<double>(n)));
  cli::parallel_each(n * n, threads, [&](std::size_t item) {
    const std::size_t q = item / n, x = item % n;
    if (x < q) return;
    const double d = *bm::set_distance(complete.maps[q], complete.maps[x]);
    rows[0][q][x] = rows[0][x][q] = d;
  });
  for (std::size_t s = 1; s < sets.size(); ++s) {
    cli::parallel_each(n * n, threads, [&](std::size_t item) {
      rows[s][item / n][item % n] =
          *bm::set_distance(sets[s].maps[item / n], complete.maps[item % n]);
    });
  }
  std::fprintf(stderr, "%s: distances (%.0f s)\n", tool, cli::seconds_since(start));
  std::vector<std::size_t> own(n);
  for (std::size_t i = 0; i < n; ++i) own[i] = i;

  std::vector<Score> scores;
  const char* ranking_names[] = {"set-distance", "local-scaling", "csls"};
  for (std::size_t k : {5u, 10u, 20u}) {
    std::vector<double> radii(n);
    for (std::size_t x = 0; x < n; ++x) {
      std::vector<double> others;
      for (std::size_t y = 0; y < n; ++y) {
        if (y != x) others.push_back(rows[0][x][y]);
      }
      radii[x] = bm::neighbourhood_radius(others, k);
    }
    for (int r = 0; r < 3; ++r) {
      if (r == 0 && k != 10) continue;  // eq. (5) has no k
      for (std::size_t s = 0; s < sets.size(); ++s) {
        Score score = score_rows(rows[s], own, radii, static_cast<bm::Ranking>(r), k, class_of);
        score.queries = sets[s].name;
        score.ranking = ranking_names[r];
        if (r == 0) score.k = 0;
        scores.push_back(score);
      }
    }
  }

  // Every query of each set ranked by a Collection (its own original left out), scored.
  auto score_collection = [&](const collection::Collection& held, const std::string& ranking,
                              std::size_t k, std::size_t shortlist) {
    for (std::size_t s = 0; s < sets.size(); ++s) {
      Score score;
      score.queries = sets[s].name;
      score.ranking = ranking;
      score.k = k;
      score.shortlist = shortlist;
      score.count = n;
      std::vector<std::size_t> in_top5(n, 0);
      for (std::size_t q = 0; q < n; ++q) {
        auto ranked = held.rank(sets[s].maps[q], q, batch);
        if (!ranked) {
          std::fprintf(stderr, "%s: %s\n", tool, ranked.status().message().c_str());
          return false;
        }
        bool hit3 = false, hit5 = false;
        for (std::size_t r = 0; r < std::min<std::size_t>(5, ranked->size()); ++r) {
          const std::size_t x = (*ranked)[r].shape;
          ++in_top5[x];
          const bool same = class_of[x] == class_of[q];
          score.top1 += r == 0 && same;
          hit3 = hit3 || (r < 3 && same);
          hit5 = hit5 || same;
        }
        score.top3 += hit3;
        score.top5 += hit5;
      }
      score.largest_top5 = *std::max_element(in_top5.begin(), in_top5.end());
      scores.push_back(score);
    }
    return true;
  };

  // The library's own path, for the recommended ranking: a Collection, each complete shape
  // ranked against the others, must give the scores computed above from the matrix.
  for (std::size_t shortlist : {0u, 10u, 20u, 40u}) {
    bm::RankingOptions options = bm::RankingOptions::hub_aware();
    options.shortlist = shortlist;
    collection::Collection held(recipe, options);
    for (std::size_t i = 0; i < n; ++i) {
      if (!held.add(complete.maps[i], paths[i], batch)) return 1;
    }
    if (!score_collection(held, "local-scaling", options.neighbours, shortlist)) return 1;
    std::fprintf(stderr, "%s: collection with shortlist %zu (%.0f s)\n", tool, shortlist,
                 cli::seconds_since(start));
  }

  // The partial ranking (query to shape, no radii), with members of the queries' points and
  // with denser members (--member-points): a part's maps then find nearer ones in the whole.
  for (const std::size_t member_points : {points, member_points_dense}) {
    bm::SignatureRecipe members = recipe;
    members.points = member_points;
    collection::Signatures denser;
    if (member_points != points) {
      denser = collection::make_signatures(paths, members, true, threads, false, tool);
      if (denser.skipped() > 0) return 1;
    }
    bm::RankingOptions options;
    options.ranking = bm::Ranking::partial;
    collection::Collection held(members, options);
    for (std::size_t i = 0; i < n; ++i) {
      if (!held.add(member_points == points ? complete.maps[i] : denser.maps[i], paths[i], batch))
        return 1;
    }
    if (!score_collection(held, "partial, members of " + std::to_string(member_points) + " points",
                          0, 0))
      return 1;
    std::fprintf(stderr, "%s: partial ranking, members of %zu points (%.0f s)\n", tool,
                 member_points, cli::seconds_since(start));
  }

  std::filesystem::create_directories(output);
  std::ofstream csv(output + "/retrieval_" + name + ".csv");
  std::ofstream md(output + "/retrieval_" + name + ".md");
  csv << "queries,ranking,k,shortlist,count,top1,top3,top5,largest_top5\n";
  md << "# Retrieval on " << name << "\n\n"
     << n << " shapes, " << points << "-point signatures (" << points * (points - 1)
     << " paper-layout maps each); queries: each complete shape against the others, and each shape "
        "cut by 40% "
        "or with 5 holes (20%) against the complete shapes, its original left out. Hit rates: a "
        "shape of the "
        "query's class first / among the first 3 / 5. Largest top-5 count: how many top-5 lists "
        "the most "
        "frequent shape is in (hubness). Rows with a shortlist rank through `Collection` "
        "(shortlist 0: "
        "every shape compared exactly).\n\n"
     << "Regenerate: `bilateral_retrieval_eval --data " << data_dir
     << (classes_file.empty() ? std::string() : " --classes " + classes_file) << " --threads "
     << threads << "`\n\n"
     << "| queries | ranking | k | shortlist | top-1 | top-3 | top-5 | largest top-5 count |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const Score& s : scores) {
    auto rate = [&](std::size_t hits) {
      return static_cast<double>(hits) / static_cast<double>(s.count);
    };
    csv << s.queries << ',' << s.ranking << ',' << s.k << ',' << s.shortlist << ',' << s.count
        << ',' << rate(s.top1) << ',' << rate(s.top3) << ',' << rate(s.top5) << ','
        << s.largest_top5 << '\n';
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %s | %s | %zu | %.3f | %.3f | %.3f | %zu |\n",
                  s.queries.c_str(), s.ranking.c_str(), s.k ? std::to_string(s.k).c_str() : "-",
                  s.shortlist, rate(s.top1), rate(s.top3), rate(s.top5), s.largest_top5);
    md << line;
  }
  md << "\nTotal time " << static_cast<long>(cli::seconds_since(start)) << " s on " << threads
     << " threads.\n";
  csv.close();
  md.close();
  if (!csv || !md) {
    std::fprintf(stderr, "%s: cannot write to %s\n", tool, output.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s: done (%.0f s)\n", tool, cli::seconds_since(start));
  return 0;
}
