// retrieval_scale: query time against collection size, up to 10^4 signatures.
//
//   retrieval_scale COLLECTION.bmc [--sizes 200,1000,3000,10000] [--shortlists 0,50,100,200]
//                   [--build-shortlist 50] [--queries 5] [--threads 2]
//
// The collection file (bilateral_retrieve --save) is replicated to each size: every copy of
// a signature has each value scaled by a factor in [0.95, 1.05] and each map renormalised
// to sum 1 (seeded, so runs repeat). Each size is built once with local scaling and the
// build shortlist (threads across the distances); then each query, a member's signature,
// is ranked on one thread (BatchOptions::threads = 1) at each shortlist, interleaved:
// shortlist s1 query 1, s2 query 1, ..., s1 query 2, ... Prints the medians.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "../tools/collection.hpp"
#include "stats.hpp"

namespace bm = bilateral_map;

namespace {

std::vector<std::size_t> parse_list(const std::string& text) {
  std::vector<std::size_t> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t comma = text.find(',', at);
    out.push_back(
        std::stoul(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at)));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

cli::Maps perturbed(const cli::Maps& set, std::mt19937_64& random) {
  std::uniform_real_distribution<double> factor(0.95, 1.05);
  cli::Maps out = set;
  for (std::size_t k = 0; k < out.map_count(); ++k) {
    if (out.states[k] != bm::MapState::defined) continue;
    double* x = out.values.data() + k * out.values_per_map();
    double sum = 0;
    for (std::size_t b = 0; b < out.values_per_map(); ++b) sum += (x[b] *= factor(random));
    for (std::size_t b = 0; b < out.values_per_map(); ++b) x[b] /= sum;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: retrieval_scale COLLECTION.bmc [--sizes ...] [--shortlists ...] "
                 "[--build-shortlist M]\n"
                 "                       [--queries Q] [--threads N]\n");
    return 2;
  }
  std::vector<std::size_t> sizes = {200, 1000, 3000, 10000}, shortlists = {0, 50, 100, 200};
  std::size_t build_shortlist = 50, queries = 5;
  bm::BatchOptions build;
  build.threads = 2;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--sizes")
      sizes = parse_list(value);
    else if (flag == "--shortlists")
      shortlists = parse_list(value);
    else if (flag == "--build-shortlist")
      build_shortlist = std::stoul(value);
    else if (flag == "--queries")
      queries = std::stoul(value);
    else if (flag == "--threads")
      build.threads = static_cast<unsigned>(std::stoul(value));
    else {
      std::fprintf(stderr, "retrieval_scale: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  auto source = collection::load(argv[1], "retrieval_scale");
  if (!source) {
    std::fprintf(stderr, "retrieval_scale: %s\n", source.status().message().c_str());
    return 1;
  }
  std::printf("| signatures | build (s, %u threads, shortlist %zu) |", build.threads,
              build_shortlist);
  for (std::size_t s : shortlists) std::printf(" query, shortlist %zu (ms) |", s);
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < shortlists.size(); ++i) std::printf("---|");
  std::printf("\n");
  using clock = std::chrono::steady_clock;
  for (std::size_t size : sizes) {
    std::mt19937_64 random(size);
    bm::RankingOptions ranking = bm::RankingOptions::hub_aware();
    ranking.shortlist = build_shortlist;
    collection::Collection held(source->recipe(), ranking);
    const auto start = clock::now();
    for (std::size_t i = 0; i < size; ++i) {
      const cli::Maps& original = source->signature(i % source->size());
      if (!held.add(i < source->size() ? original : perturbed(original, random), std::to_string(i),
                    build)
               .ok())
        return 1;
    }
    const double built = std::chrono::duration<double>(clock::now() - start).count();
    // The same collection (radii as built) queried at every shortlist.
    std::vector<std::vector<double>> times(shortlists.size());
    bm::BatchOptions one;
    one.threads = 1;
    for (std::size_t q = 0; q < queries; ++q) {
      const cli::Maps& query = held.signature((q * 7919) % size);
      for (std::size_t s = 0; s < shortlists.size(); ++s) {
        held.set_shortlist(shortlists[s]);
        const auto t0 = clock::now();
        auto ranked = held.rank(query, one);
        times[s].push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
        if (!ranked) return 1;
      }
    }
    std::printf("| %zu | %.1f |", size, built);
    for (const auto& t : times) std::printf(" %.1f |", stats::median(t));
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
