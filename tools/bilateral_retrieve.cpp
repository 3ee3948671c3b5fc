// bilateral_retrieve: ranks shapes by their signatures (paper Section 4.2), against each other
// or against a collection built once.
//
//   bilateral_retrieve [options] MESH|DIR...                 each mesh against the others
//   bilateral_retrieve [options] --save C.bmc MESH|DIR...    the same, and write the collection
//   bilateral_retrieve --collection C.bmc [--threads N] [--repair] [--partial] QUERY...
//   bilateral_retrieve [recipe] --signature MESH -o S.bms    one mesh's signature, for a job
//   bilateral_retrieve [ranking] --assemble -o C.bmc S.bms|DIR...   a collection of those
//   bilateral_retrieve [ranking] --assemble --block I/N -o B.bmb S.bms|DIR...   its radii in blocks
//   bilateral_retrieve [ranking] --assemble --merge B.bmb|DIR -o C.bmc S.bms|DIR...
//
// Prints one line per mesh (or query): its path, then the other shapes in ranked order (a
// query that is a member of the collection, by path, is left out of its own ranking).
// Meshes that cannot be loaded are reported on stderr and skipped; the exit status is then 3.

#include <cstdio>
#include <string>

#include "collection.hpp"
#include "svg.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_retrieve [options] MESH|DIR...\n"
    "       bilateral_retrieve --collection FILE [--threads N] [--repair] [--partial] [-o F] "
    "QUERY...\n"
    "       bilateral_retrieve [recipe options] --signature MESH -o S.bms\n"
    "       bilateral_retrieve [ranking options] --assemble [--block I/N | --merge B] -o F "
    "S.bms|DIR...\n"
    "\n"
    "Prints, for each mesh given, one line: the mesh's path followed by all the other paths in\n"
    "ranked order. A shape's signature is the set of bilateral maps of its N farthest-point\n"
    "samples (default 20, so 380 maps); two signatures are compared by eq. (5) of the paper\n"
    "(sum of nearest-map L1 distances, both ways), rescaled by the ranking. A directory stands\n"
    "for its .off, .obj and .ply files in name order. A query that is a member of the collection\n"
    "(the same path) is left out of its own ranking. A mesh that cannot be loaded is reported\n"
    "on stderr and skipped; the exit status is then 3 (2: bad command line, 1: failure).\n"
    "\n"
    "  --ranking R      local-scaling (default: it removes hub shapes, docs/matching.md),\n"
    "                   csls, set-distance (eq. (5) as the paper ranks), or partial (its\n"
    "                   query-to-shape half, for queries that are parts of shapes)\n"
    "  --partial        rank the queries by the partial ranking, whatever the collection's\n"
    "                   (--collection) or --ranking; stderr says which ranking was used\n"
    "  --neighbours K   k of the rescaling (default 10)\n"
    "  --query-points N the queries' signatures have N points (default: the members'); a\n"
    "                   collection records it (--save, --assemble), and --collection uses it.\n"
    "                   Members denser than the queries suit partial queries (docs/evaluation.md)\n"
    "  --shortlist M    compare exactly only the M shapes nearest by summary (default 0: all)\n"
    "  --points N --sides S --across A --region R --graph G   the signature recipe\n"
    "                   (defaults: 20, 1, 1, path, edges: the paper's)\n"
    "  --list F         also the meshes listed in F, one path per line\n"
    "  --save F         write the meshes' signatures as a collection file\n"
    "  --collection F   rank the QUERY meshes against the collection in F, made as it says\n"
    "  --signature MESH write MESH's signature to the file -o names (.bms), for one job of a\n"
    "                   batch (docs/tools.md: GNU parallel, Slurm)\n"
    "  --assemble       make the collection -o names from signature files (a directory: its\n"
    "                   .bms files in name order), with their recipe and the --ranking: the\n"
    "                   same file as --save of the same meshes in the same order. Any file\n"
    "                   that cannot be read or was made otherwise is refused, by name, and\n"
    "                   nothing is written\n"
    "  --block I/N      with --assemble: write to -o only block I of N of the distances that\n"
    "                   give the members their r_k (the members from (I-1)/N to I/N of the\n"
    "                   list, each against those before it), to compute blocks apart\n"
    "  --merge B        with --assemble: take those distances from block files (a directory:\n"
    "                   its .bmb files; repeatable), all N blocks once each, instead of\n"
    "                   computing them: the same collection file\n"
    "  -o, --output F   write the rankings to F instead of standard output\n"
    "  --svg F          also draw the first --svg-rows queries (default 6) with their first five\n"
    "                   results, framed green when of the query's class (--classes F: lines\n"
    "                   'A-B name' of file numbers; default: a file name's letters before a "
    "digit)\n";

namespace {

struct Picture {
  std::string path;
  std::size_t rows = 6;
  collection::Classes classes;
};

// The query rows of the picture: each query and its first five results.
bool draw(const Picture& picture, const std::vector<std::string>& queries,
          const std::vector<mesh_io::MeshData>& query_meshes,
          const std::vector<std::vector<std::size_t>>& results,
          const std::vector<std::string>& names, const std::vector<mesh_io::MeshData>& meshes,
          const std::string& title) {
  const std::size_t drawn = std::min(picture.rows, queries.size());
  svg::Canvas canvas(6 * 150 + 40, 40 + 170 * static_cast<double>(drawn));
  canvas.text(470, 24, title, 15, "middle", true);
  auto base_name = [](const std::string& path) {
    return std::filesystem::path(path).filename().string();
  };
  for (std::size_t q = 0; q < drawn; ++q) {
    const double y = 40 + 170 * static_cast<double>(q);
    for (std::size_t k = 0; k < 6 && k <= results[q].size(); ++k) {
      const mesh_io::MeshData thumbnail =
          svg::simplify(k == 0 ? query_meshes[q] : meshes[results[q][k - 1]], 28);
      const std::string& name = k == 0 ? queries[q] : names[results[q][k - 1]];
      const double x = 20 + 150 * static_cast<double>(k) + (k > 0 ? 20 : 0);
      if (k > 0) {
        const bool same = picture.classes.of(name) == picture.classes.of(queries[q]);
        canvas.rect(x, y, 140, 150, {-1, -1, -1},
                    same ? svg::Color{0.1, 0.7, 0.2} : svg::Color{0.85, 0.2, 0.2});
      }
      canvas.mesh(thumbnail, {}, svg::View(thumbnail, x + 5, y + 5, 130, 125, 0.6, -1.35), true);
      canvas.text(x + 70, y + 146,
                  (k == 0 ? "query: " : std::to_string(k) + ". ") + base_name(name), 11, "middle",
                  k == 0);
    }
  }
  return canvas.save(picture.path);
}

}  // namespace

int main(int argc, char** argv) {
  const char* tool = "bilateral_retrieve";
  std::vector<std::string> paths;
  bm::SignatureRecipe recipe;
  bm::RankingOptions ranking = bm::RankingOptions::hub_aware();
  bm::Execution batch;
  cli::Loading loading;
  std::string output, save, stored, single;
  std::size_t block_index = 0, block_count = 0;  // --block I/N
  std::size_t query_points = 0;                  // --query-points (0: not given)
  std::vector<std::string> merged;               // --merge
  bool partial = false, assemble = false, recipe_given = false;
  Picture picture;
  cli::Arguments args(argc, argv, tool);
  while (args.next()) {
    cli::Flag flag = args.region(recipe.maps);
    if (flag == cli::Flag::other && (args.is("--sides") || args.is("--across")))
      flag = args.map_layout(recipe.maps);
    if (flag == cli::Flag::taken || args.is("--points") || args.is("--graph")) recipe_given = true;
    if (flag == cli::Flag::other) flag = args.threads(batch);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::other && args.is("--bridge-holes"))  // not in SignatureRecipe yet
      return args.usage_error("--bridge-holes is not recorded in signature recipes: not here");
    if (flag == cli::Flag::other) flag = args.loading(loading);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    std::string value;
    if (args.help(usage)) return 0;
    if (args.is("--points")) {
      if (!args.size_value(recipe.points) || recipe.points < 2)
        return args.usage_error("--points needs an integer >= 2");
    } else if (args.is("--ranking")) {
      if (!args.value(value) || (value != "local-scaling" && value != "csls" &&
                                 value != "set-distance" && value != "partial")) {
        return args.usage_error("--ranking is local-scaling, csls, set-distance or partial");
      }
      ranking.ranking = value == "local-scaling" ? bm::Ranking::local_scaling
                        : value == "csls"        ? bm::Ranking::csls
                        : value == "partial"     ? bm::Ranking::partial
                                                 : bm::Ranking::set_distance;
    } else if (args.is("--partial")) {
      partial = true;
    } else if (args.is("--query-points")) {
      if (!args.size_value(query_points) || query_points < 2)
        return args.usage_error("--query-points needs an integer >= 2");
    } else if (args.is("--signature")) {
      if (!args.value(single)) return args.usage_error("--signature needs a mesh file");
    } else if (args.is("--assemble")) {
      assemble = true;
    } else if (args.is("--block")) {
      const std::size_t slash = args.value(value) ? value.find('/') : std::string::npos;
      if (slash == std::string::npos || !cli::parse_size(value.substr(0, slash), block_index) ||
          !cli::parse_size(value.substr(slash + 1), block_count) || block_index < 1 ||
          block_index > block_count || block_count > 1000000)
        return args.usage_error("--block needs I/N with 1 <= I <= N <= 1000000");
    } else if (args.is("--merge")) {
      if (!args.value(value)) return args.usage_error("--merge needs a block file or directory");
      const std::size_t before = merged.size();
      if (!collection::expand_path(value, merged, tool, collection::is_block_file)) return 1;
      if (merged.size() == before) return args.usage_error("--merge " + value + ": no .bmb files");
    } else if (args.is("--neighbours")) {
      if (!args.size_value(ranking.neighbours) || ranking.neighbours < 1 ||
          ranking.neighbours > 1024) {
        return args.usage_error("--neighbours needs an integer from 1 to 1024");
      }
    } else if (args.is("--shortlist")) {
      if (!args.size_value(ranking.shortlist))
        return args.usage_error("--shortlist needs an integer >= 0");
    } else if (args.is("--list")) {
      if (!args.value(value)) return args.usage_error("--list needs a file name");
      if (!collection::read_list(value, paths, tool)) return 1;
    } else if (args.is("--save")) {
      if (!args.value(save)) return args.usage_error("--save needs a file name");
    } else if (args.is("--collection")) {
      if (!args.value(stored)) return args.usage_error("--collection needs a file name");
    } else if (args.is("--svg")) {
      if (!args.value(picture.path)) return args.usage_error("--svg needs a file name");
    } else if (args.is("--svg-rows")) {
      if (!args.size_value(picture.rows) || picture.rows < 1)
        return args.usage_error("--svg-rows needs an integer >= 1");
    } else if (args.is("--classes")) {
      if (!args.value(value)) return args.usage_error("--classes needs a file name");
      if (!picture.classes.read(value, tool)) return 1;
    } else if (args.is_option()) {
      return args.usage_error("unknown option " + args.current());
    } else {
      paths.push_back(args.current());
    }
  }
  // The directories among the paths given (and listed): their mesh files, or with --assemble
  // their signature files.
  std::vector<std::string> given;
  given.swap(paths);
  for (const std::string& path : given) {
    if (!collection::expand_path(
            path, paths, tool, assemble ? collection::is_signature_file : collection::is_mesh_file))
      return 1;
  }
  if ((block_count > 0 || !merged.empty()) && !assemble)
    return args.usage_error("--block and --merge go with --assemble");
  if (!single.empty() || assemble) {
    if (!single.empty() && assemble)
      return args.usage_error("--signature and --assemble do not go together");
    if (output.empty())
      return args.usage_error(std::string(assemble ? "--assemble" : "--signature") +
                              " needs -o FILE");
    if (!stored.empty() || !save.empty() || partial || !picture.path.empty())
      return args.usage_error(
          "--collection, --save, --partial and --svg rank; they do not go with "
          "--signature or --assemble");
  }
  if (!single.empty()) {
    if (!paths.empty()) return args.usage_error("--signature takes one mesh, given with it");
    if (query_points > 0) return args.usage_error("--query-points does not go with --signature");
    recipe.graph = loading.graph;
    const collection::Signatures made =
        collection::make_signatures({single}, recipe, loading.repair, batch.threads, false, tool);
    if (!made.ok[0]) return 1;  // it said why
    auto bytes = bm::save_signature(made.maps[0], single);
    if (!bytes) {
      std::fprintf(stderr, "%s: %s: %s\n", tool, single.c_str(), bytes.status().message().c_str());
      return 1;
    }
    return collection::write_bytes(output, *bytes, tool) ? 0 : 1;
  }
  if (assemble) {
    if (recipe_given) {
      return args.usage_error(
          "--assemble takes the recipe from the signature files; leave out "
          "--points, --graph and the map options");
    }
    if (paths.empty()) return args.usage_error("--assemble needs signature files");
    if (block_count > 0 && !merged.empty())
      return args.usage_error("--block and --merge do not go together");
    std::uint64_t fingerprint = 0;
    auto held = collection::assemble(paths, ranking, query_points, batch,
                                     block_count > 0 || !merged.empty(), &fingerprint);
    if (held && block_count > 0) {
      collection::Block block{block_index, block_count, held->size(), fingerprint, {}};
      const auto [first, last] = collection::block_members(block_index, block_count, held->size());
      auto found = held->distances(first, last, batch);
      if (!found) {
        std::fprintf(stderr, "%s: %s\n", tool, found.status().message().c_str());
        return 1;
      }
      block.distances = std::move(*found);
      return collection::write_bytes(output, collection::save_block(block), tool) ? 0 : 1;
    }
    if (held && !merged.empty()) {
      bm::Status status = collection::merge_blocks(merged, fingerprint, *held);
      if (!status) held = status;
    }
    if (!held) {
      std::fprintf(stderr, "%s: %s (nothing written)\n", tool, held.status().message().c_str());
      return 1;
    }
    auto bytes = bm::save_collection(*held);
    if (!bytes) {
      std::fprintf(stderr, "%s: %s\n", tool, bytes.status().message().c_str());
      return 1;
    }
    return collection::write_bytes(output, *bytes, tool) ? 0 : 1;
  }
  if (!stored.empty() && !save.empty())
    return args.usage_error("--save and --collection do not go together");
  if (stored.empty() && paths.size() < 2) return args.usage_error("give at least two meshes");
  if (!stored.empty() && paths.empty()) return args.usage_error("give at least one query mesh");
  recipe.graph = loading.graph;

  // The collection: read from a file, or made from the meshes given.
  collection::Collection held;
  std::vector<mesh_io::MeshData> meshes;  // of the members, for the picture
  collection::Signatures queries;
  std::vector<std::size_t> member_of;  // per query: its index in the collection, or npos
  if (!stored.empty()) {
    auto loaded = collection::load(stored, tool);
    if (!loaded) {
      std::fprintf(stderr, "%s: %s: %s\n", tool, stored.c_str(), loaded.status().message().c_str());
      return 1;
    }
    held = std::move(*loaded);
    // The queries' points: --query-points, or the collection's, or its members'.
    bm::SignatureRecipe asked = held.recipe();
    if (query_points > 0) asked.query_points = query_points;
    if (asked.query_points > 0) asked.points = asked.query_points;
    queries = collection::make_signatures(paths, asked, loading.repair, batch.threads,
                                          !picture.path.empty(), tool);
    // A query that is a member (the same path) is left out of its own ranking.
    member_of.assign(paths.size(), std::size_t(-1));
    for (std::size_t q = 0; q < paths.size(); ++q) {
      for (std::size_t i = 0; i < held.size(); ++i) {
        if (held.name(i) == paths[q]) member_of[q] = i;
      }
    }
    if (!picture.path.empty()) {
      for (std::size_t i = 0; i < held.size(); ++i) {
        cli::MeshD unused;
        mesh_io::MeshData data;
        cli::Loading members = loading;
        members.graph = bm::Graph::edges;  // only drawn
        cli::load_mesh(held.name(i), members, tool, unused, &data);
        meshes.push_back(std::move(data));
      }
    }
  } else {
    recipe.query_points = query_points;
    queries = collection::make_signatures(paths, recipe, loading.repair, batch.threads,
                                          !picture.path.empty(), tool);
    held = collection::Collection(recipe, ranking);
    for (std::size_t i = 0; i < paths.size(); ++i) {
      member_of.push_back(queries.ok[i] ? held.size() : std::size_t(-1));
      if (!queries.ok[i]) continue;
      bm::Status added = held.add(queries.maps[i], paths[i], batch);
      if (!added) {
        std::fprintf(stderr, "%s: %s: %s\n", tool, paths[i].c_str(), added.message().c_str());
        return 1;
      }
      if (!picture.path.empty()) meshes.push_back(queries.data[i]);
    }
    if (held.size() < 2) {
      std::fprintf(stderr, "%s: fewer than two meshes could be used\n", tool);
      return 1;
    }
    if (!save.empty()) {
      auto bytes = bm::save_collection(held);
      if (!bytes) {
        std::fprintf(stderr, "%s: %s\n", tool, bytes.status().message().c_str());
        return 1;
      }
      if (!collection::write_bytes(save, *bytes, tool)) return 1;
    }
  }

  // --partial: the members again, in a collection of the partial ranking (which needs no
  // radii, so adding them costs nothing).
  if (partial && held.ranking().ranking != bm::Ranking::partial) {
    bm::RankingOptions by_part = held.ranking();
    by_part.ranking = bm::Ranking::partial;
    collection::Collection again(held.recipe(), by_part);
    for (std::size_t i = 0; i < held.size(); ++i) {
      bm::Status added = again.add(held.signature(i), held.name(i), batch);
      if (!added) {
        std::fprintf(stderr, "%s: %s\n", tool, added.message().c_str());
        return 1;
      }
    }
    held = std::move(again);
  }
  const char* names[] = {"eq. (5)", "eq. (5) with local scaling", "eq. (5) with CSLS",
                         "the partial distance (query to shape)"};
  const char* ranked_by = names[static_cast<int>(held.ranking().ranking)];
  std::fprintf(stderr, "%s: ranked by %s\n", tool, ranked_by);
  std::FILE* out = cli::open_output(output, tool);
  if (!out) return 1;
  std::vector<std::string> drawn_queries;
  std::vector<mesh_io::MeshData> drawn_meshes;
  std::vector<std::vector<std::size_t>> drawn_results;
  for (std::size_t q = 0; q < paths.size(); ++q) {
    if (!queries.ok[q]) continue;
    auto ranked = held.rank(queries.maps[q], member_of[q], batch);
    if (!ranked) {
      std::fprintf(stderr, "%s: %s: %s\n", tool, paths[q].c_str(),
                   ranked.status().message().c_str());
      return 1;
    }
    std::string line = paths[q];
    std::vector<std::size_t> results;
    for (const auto& entry : *ranked) {
      line += " " + held.name(entry.shape);
      results.push_back(entry.shape);
    }
    std::fprintf(out, "%s\n", line.c_str());
    if (!picture.path.empty() && drawn_queries.size() < picture.rows) {
      drawn_queries.push_back(paths[q]);
      drawn_meshes.push_back(queries.data[q]);
      drawn_results.push_back(std::move(results));
    }
  }
  const std::string title =
      std::string("Retrieval by ") + ranked_by + ": each query, then its first five results";
  std::vector<std::string> members;
  for (std::size_t i = 0; i < held.size(); ++i) members.push_back(held.name(i));
  if (!picture.path.empty() &&
      !draw(picture, drawn_queries, drawn_meshes, drawn_results, members, meshes, title)) {
    std::fprintf(stderr, "%s: %s: cannot write the picture\n", tool, picture.path.c_str());
    return 1;
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "%s: writing the rankings failed\n", tool);
  if (!written) return 1;
  return queries.skipped() > 0 ? 3 : 0;
}
