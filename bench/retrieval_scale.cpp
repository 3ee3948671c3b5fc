// retrieval_scale: building a collection and ranking a query against it, up to 10^5
// signatures: build time, query time, memory, and the fitted growth of each.
//
//   retrieval_scale COLLECTION.bmc [--sizes 1000,3000,10000,30000,100000] [--shortlists 50,100]
//                   [--build-shortlist 20] [--queries 5] [--threads 2]
//
// The collection file (bilateral_retrieve --save) is replicated to each size: every copy of
// a signature has each value scaled by a factor in [0.95, 1.05] and each map renormalised
// to sum 1 (seeded, so runs repeat). Each size is built once with local scaling and the
// build shortlist (threads across the distances and the scans); then each query, a member's
// signature, is ranked on one thread (Execution::threads = 1) at each shortlist,
// interleaved: shortlist s1 query 1, s2 query 1, ..., s1 query 2, ... Prints the medians,
// the resident memory after each build (Linux: /proc/self/status), and the least-squares
// exponent of each column against the size.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "collection.hpp"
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

// The resident set of this process in MB (0 where /proc is not there).
double resident_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  }
  return 0;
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
  std::vector<std::size_t> sizes = {1000, 3000, 10000, 30000, 100000}, shortlists = {50, 100};
  std::size_t build_shortlist = 20, queries = 5;
  bm::Execution build;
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
  std::printf("| signatures | build (s, %u threads, shortlist %zu) | memory after build (MB) |",
              build.threads, build_shortlist);
  for (std::size_t s : shortlists) std::printf(" query, shortlist %zu (ms) |", s);
  std::printf("\n|---|---|---|");
  for (std::size_t i = 0; i < shortlists.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::vector<double> sizes_done, build_times, memories;
  std::vector<std::vector<double>> query_times(shortlists.size());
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
    const double memory = resident_mb();
    // The same collection (radii as built) queried at every shortlist.
    std::vector<std::vector<double>> times(shortlists.size());
    bm::Execution one;
    one.threads = 1;
    for (std::size_t q = 0; q < queries; ++q) {
      const cli::Maps& query = held.signature((q * 7919) % size);
      for (std::size_t s = 0; s < shortlists.size(); ++s) {
        held.set_shortlist(shortlists[s]);
        const auto t0 = clock::now();
        auto ranked = held.rank(query, bm::npos, one);
        times[s].push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
        if (!ranked) return 1;
      }
    }
    std::printf("| %zu | %.1f | %.0f |", size, built, memory);
    for (const auto& t : times) std::printf(" %.1f |", stats::median(t));
    std::printf("\n");
    std::fflush(stdout);
    sizes_done.push_back(static_cast<double>(size));
    build_times.push_back(built);
    memories.push_back(memory);
    for (std::size_t s = 0; s < shortlists.size(); ++s)
      query_times[s].push_back(stats::median(times[s]));
  }
  if (sizes_done.size() >= 2) {
    std::printf("\nfitted growth (least squares, size^e): build e = %.2f, memory e = %.2f",
                stats::fitted_exponent(sizes_done, build_times),
                stats::fitted_exponent(sizes_done, memories));
    for (std::size_t s = 0; s < shortlists.size(); ++s) {
      std::printf(", query (shortlist %zu) e = %.2f", shortlists[s],
                  stats::fitted_exponent(sizes_done, query_times[s]));
    }
    std::printf("\n");
  }
  return 0;
}
