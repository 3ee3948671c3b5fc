// collection.hpp - what the retrieval tools share: the meshes a command line names (files,
// directories, list files), signatures made in parallel across shapes, collection files, and
// the classes of a collection for scoring and pictures.

#ifndef BILATERAL_MAP_SUPPORT_COLLECTION_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_COLLECTION_HPP_INCLUDED

#include <algorithm>
#include <cstring>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"

namespace collection {

namespace bm = bilateral_map;
using Collection = bm::Collection<double, std::uint32_t>;

inline bool is_mesh_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".off" || ext == ".obj" || ext == ".ply";
}

inline bool is_signature_file(const std::filesystem::path& p) { return p.extension() == ".bms"; }
inline bool is_block_file(const std::filesystem::path& p) { return p.extension() == ".bmb"; }

// A path as given: a directory stands for its files of the kind (default: mesh files, .off,
// .obj and .ply) in name order.
inline bool expand_path(const std::string& path, std::vector<std::string>& out, const char* tool,
                        bool (*of_kind)(const std::filesystem::path&) = is_mesh_file) {
  std::error_code error;
  if (!std::filesystem::is_directory(path, error)) {
    out.push_back(path);
    return true;
  }
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(path, error)) {
    if (entry.is_regular_file(error) && of_kind(entry.path()))
      found.push_back(entry.path().string());
  }
  if (error) {
    std::fprintf(stderr, "%s: %s: cannot list the directory (%s)\n", tool, path.c_str(),
                 error.message().c_str());
    return false;
  }
  std::sort(found.begin(), found.end());
  out.insert(out.end(), found.begin(), found.end());
  return true;
}

// The paths listed in a file, one per line (blank lines and lines starting with # skipped),
// as given: expand_path expands the directories among them.
inline bool read_list(const std::string& path, std::vector<std::string>& out, const char* tool) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "%s: %s: cannot read the list\n", tool, path.c_str());
    return false;
  }
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return true;
}

// A file's bytes; false when it cannot be opened.
inline bool read_file(const std::string& path, std::vector<unsigned char>& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

inline bool read_bytes(const std::string& path, std::vector<unsigned char>& bytes,
                       const char* tool) {
  if (read_file(path, bytes)) return true;
  std::fprintf(stderr, "%s: %s: cannot open\n", tool, path.c_str());
  return false;
}

// Writes the file whole or not at all: to a temporary name beside it, then renamed over it,
// so that a job killed half way (or a full disk) never leaves a half file under the name.
inline bool write_bytes(const std::string& path, const std::vector<unsigned char>& bytes,
                        const char* tool) {
  const std::string temporary = path + ".part";
  std::ofstream out(temporary, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  std::error_code error;
  if (out) std::filesystem::rename(temporary, path, error);
  if (!out || error) {
    std::fprintf(stderr, "%s: %s: cannot write%s%s\n", tool, path.c_str(), error ? ": " : "",
                 error ? error.message().c_str() : "");
    std::filesystem::remove(temporary, error);
    return false;
  }
  return true;
}

inline bm::Result<Collection> load(const std::string& path, const char* tool) {
  std::vector<unsigned char> bytes;
  if (!read_bytes(path, bytes, tool))
    return bm::Status(bm::Error::invalid_argument, "cannot read " + path);
  return bm::load_collection<double, std::uint32_t>(bytes.data(), bytes.size());
}

// A collection of the ranking from signature files (bilateral_retrieve --signature), in the
// order given, each member named as its file names it (a version 2 file, which holds no name:
// by the file's path). The recipe is the first file's; a file that cannot be read, or was
// made otherwise, is refused with its path and the reason, and nothing is returned. The
// queries' points are `query_points` (0: the members'). With
// `inserted`, no distance is computed (the radii come from blocks, below). `fingerprint`, when
// given, receives a hash of the files' bytes in order and of the ranking: what blocks of the
// same assembly share.
inline bm::Result<Collection> assemble(const std::vector<std::string>& files,
                                       const bm::RankingOptions& ranking, std::size_t query_points,
                                       const bm::Execution& batch, bool inserted = false,
                                       std::uint64_t* fingerprint = nullptr) {
  Collection held;
  std::vector<std::uint64_t> hashes = {ranking.neighbours, ranking.shortlist,
                                       static_cast<std::uint64_t>(ranking.ranking)};
  for (const std::string& file : files) {
    auto refused = [&](const bm::Status& why) {
      return bm::Status(why.code(), file + ": " + why.message());
    };
    std::vector<unsigned char> bytes;
    if (!read_file(file, bytes))
      return refused(bm::Status(bm::Error::invalid_argument, "cannot open"));
    std::string name;
    auto signature = bm::load_signature<double, std::uint32_t>(bytes.data(), bytes.size(), &name);
    if (!signature) return refused(signature.status());
    if (name.empty()) name = file;
    hashes.push_back(bm::detail::fnv1a(bytes.data(), bytes.size()));
    if (held.size() == 0) {
      bm::SignatureRecipe recipe = bm::signature_recipe(*signature);
      recipe.query_points = query_points;
      held = Collection(recipe, ranking);
    }
    bm::Status added = inserted ? held.insert(std::move(*signature), name)
                                : held.add(std::move(*signature), name, batch);
    if (!added) return refused(added);
  }
  if (fingerprint) {
    *fingerprint = bm::detail::fnv1a(reinterpret_cast<const unsigned char*>(hashes.data()),
                                     hashes.size() * sizeof(std::uint64_t));
  }
  return held;
}

// A block of a collection's build (--assemble --block i/n): the distances that members
// [(i-1)N/n, iN/n) compute against those before them. Its file: "BMAPBLK\n", format version
// 1, i, n, the member count N and the assembly's fingerprint, the distances (added, member:
// u64; distance: f64 bits), then an FNV-1a hash of all that; little-endian, as the library's
// files (tools only: the header knows the distances, not the files of blocks).
struct Block {
  std::uint64_t index = 0, blocks = 0, members = 0, fingerprint = 0;
  std::vector<bm::MemberDistance<double>> distances;
};

inline std::pair<std::size_t, std::size_t> block_members(std::uint64_t index, std::uint64_t blocks,
                                                         std::size_t members) {
  auto at = [&](std::uint64_t b) { return static_cast<std::size_t>(b * members / blocks); };
  return {at(index - 1), at(index)};
}

inline std::vector<unsigned char> save_block(const Block& block) {
  std::vector<unsigned char> out(std::begin("BMAPBLK\n"), std::begin("BMAPBLK\n") + 8);
  auto u64 = [&](std::uint64_t v) {
    for (unsigned i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  u64(1);
  for (std::uint64_t v : {block.index, block.blocks, block.members, block.fingerprint,
                          static_cast<std::uint64_t>(block.distances.size())})
    u64(v);
  for (const auto& d : block.distances) {
    std::uint64_t bits;
    std::memcpy(&bits, &d.distance, 8);
    u64(d.added);
    u64(d.member);
    u64(bits);
  }
  u64(bm::detail::fnv1a(out.data(), out.size()));
  return out;
}

inline bm::Result<Block> load_block(const std::vector<unsigned char>& bytes) {
  auto bad = [](const std::string& why) { return bm::Status(bm::Error::invalid_argument, why); };
  constexpr std::size_t head = 8 + 6 * 8;
  if (bytes.size() < head + 8 || std::memcmp(bytes.data(), "BMAPBLK\n", 8) != 0)
    return bad("not a block file of bilateral_retrieve --block (or truncated before its header)");
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < 8; ++i) v |= std::uint64_t{bytes[at + i]} << (8 * i);
    return v;
  };
  if (u64(8) != 1) return bad("block file format version " + std::to_string(u64(8)) + ", not 1");
  Block block;
  block.index = u64(16);
  block.blocks = u64(24);
  block.members = u64(32);
  block.fingerprint = u64(40);
  const std::uint64_t count = u64(48);
  if (count > (bytes.size() - head - 8) / 24 || bytes.size() != head + 24 * count + 8)
    return bad("the file is truncated or corrupted: its length does not fit its count");
  if (bm::detail::fnv1a(bytes.data(), bytes.size() - 8) != u64(bytes.size() - 8))
    return bad("the file is corrupted: it does not match its hash");
  if (block.blocks == 0 || block.index == 0 || block.index > block.blocks)
    return bad("block " + std::to_string(block.index) + " of " + std::to_string(block.blocks));
  for (std::uint64_t k = 0; k < count; ++k) {
    bm::MemberDistance<double> d;
    const std::uint64_t bits = u64(head + 24 * k + 16);
    d.added = static_cast<std::size_t>(u64(head + 24 * k));
    d.member = static_cast<std::size_t>(u64(head + 24 * k + 8));
    std::memcpy(&d.distance, &bits, 8);
    block.distances.push_back(d);
  }
  return block;
}

// The distances of the block files, all N blocks of the assembly once each, offered to the
// members of `held` (inserted, with no distance yet). A file of another assembly (other
// signature files, order or ranking), a block missing or given twice is refused by name.
inline bm::Status merge_blocks(const std::vector<std::string>& files, std::uint64_t fingerprint,
                               Collection& held) {
  std::vector<std::string> seen;  // per block: the file that gave it
  std::vector<bm::MemberDistance<double>> all;
  for (const std::string& file : files) {
    auto refused = [&](const std::string& why) {
      return bm::Status(bm::Error::invalid_argument, file + ": " + why);
    };
    std::vector<unsigned char> bytes;
    if (!read_file(file, bytes)) return refused("cannot open");
    auto block = load_block(bytes);
    if (!block) return refused(block.status().message());
    if (block->members != held.size() || block->fingerprint != fingerprint) {
      return refused("a block of another assembly (" + std::to_string(block->members) +
                     " members; other signature files, another order or another ranking)");
    }
    if (seen.empty()) seen.resize(static_cast<std::size_t>(block->blocks));
    if (block->blocks != seen.size()) {
      return refused("block " + std::to_string(block->index) + " of " +
                     std::to_string(block->blocks) + ", the others are of " +
                     std::to_string(seen.size()));
    }
    std::string& by = seen[static_cast<std::size_t>(block->index - 1)];
    if (!by.empty()) return refused("block " + std::to_string(block->index) + " is also in " + by);
    by = file;
    const auto [first, last] = block_members(block->index, block->blocks, held.size());
    for (const auto& d : block->distances) {
      if (d.added < first || d.added >= last)
        return refused("a distance of member " + std::to_string(d.added) + ", not of the block");
    }
    all.insert(all.end(), block->distances.begin(), block->distances.end());
  }
  for (std::size_t b = 0; b < seen.size(); ++b) {
    if (seen[b].empty()) {
      return bm::Status(
          bm::Error::invalid_argument,
          "block " + std::to_string(b + 1) + " of " + std::to_string(seen.size()) + " is missing");
    }
  }
  return held.offer(all);
}

// The signature of each mesh, made by `threads` workers, one shape each at a time (a shape's
// maps on one thread: across shapes the work divides evenly). A mesh that cannot be loaded
// or described is reported on stderr and left empty (ok[i] false); the others go on.
struct Signatures {
  std::vector<cli::Maps> maps;
  std::vector<char> ok;
  std::vector<mesh_io::MeshData> data;  // the meshes as read, when asked for
  std::size_t skipped() const {
    return static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 0));
  }
};

inline Signatures make_signatures(const std::vector<std::string>& paths,
                                  const bm::SignatureRecipe& recipe, bool repair, unsigned threads,
                                  bool keep_data, const char* tool) {
  Signatures out;
  out.maps.resize(paths.size());
  out.ok.assign(paths.size(), 0);
  if (keep_data) out.data.resize(paths.size());
  cli::Loading loading;
  loading.repair = repair;
  loading.graph = recipe.graph;
  loading.strip_depth = recipe.strip_depth;
  std::mutex report;  // one stderr line at a time
  const unsigned count =
      std::max(1u, std::min<unsigned>(threads == 0 ? std::thread::hardware_concurrency() : threads,
                                      static_cast<unsigned>(paths.size())));
  cli::parallel_each(paths.size(), count, [&](std::size_t i) {
    {
      cli::MeshD mesh;
      mesh_io::MeshData data;
      if (!cli::load_mesh(paths[i], loading, tool, mesh, &data)) return;  // it says why on stderr
      auto signature = bm::retrieval_signature(mesh, recipe.points, recipe.maps);
      if (!signature) {
        std::lock_guard<std::mutex> lock(report);
        std::fprintf(stderr, "%s: %s: %s\n", tool, paths[i].c_str(),
                     signature.status().message().c_str());
        return;
      }
      out.maps[i] = std::move(*signature);
      out.ok[i] = 1;
      if (keep_data) out.data[i] = std::move(data);
    }
  });
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (!out.ok[i]) std::fprintf(stderr, "%s: %s: skipped\n", tool, paths[i].c_str());
  }
  return out;
}

// The class of each shape: "A-B name" lines give the numbers A..B in file names (as in
// watertight10's classes.txt); without a file, the letters of a file name before its first
// digit (TOSCA: cat0 -> cat).
class Classes {
 public:
  bool read(const std::string& path, const char* tool) {
    std::ifstream in(path);
    if (!in) {
      std::fprintf(stderr, "%s: %s: cannot read the classes\n", tool, path.c_str());
      return false;
    }
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      long first = 0, last = 0;
      char dash = 0;
      std::string name;
      if (!(fields >> first >> dash >> last >> name) || dash != '-' || last < first) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::fprintf(stderr, "%s: %s: '%s' is not a line 'A-B name'\n", tool, path.c_str(),
                     line.c_str());
        return false;
      }
      ranges_.push_back({first, last, name});
    }
    return true;
  }
  std::string of(const std::string& path) const {
    const std::string name = std::filesystem::path(path).stem().string();
    if (ranges_.empty()) return name.substr(0, name.find_first_of("0123456789"));
    const std::size_t digit = name.find_first_of("0123456789");
    if (digit == std::string::npos) return {};
    const long number = std::strtol(name.c_str() + digit, nullptr, 10);
    for (const auto& r : ranges_) {
      if (number >= r.first && number <= r.last) return r.name;
    }
    return {};
  }

 private:
  struct Range {
    long first, last;
    std::string name;
  };
  std::vector<Range> ranges_;
};

}  // namespace collection

#endif  // BILATERAL_MAP_SUPPORT_COLLECTION_HPP_INCLUDED
