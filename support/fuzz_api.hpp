// The contracts between arguments, for the fuzz target fuzz_api.cpp and the replay of
// fuzz/regressions/api/ in the tests: the bytes choose a few small valid
// meshes (procedural shapes, jittered, scaled, on any graph; some share connectivity), make
// fields, map sets and matches on them with options of every kind, then call the public API
// with those arguments paired at random - fields of one mesh with another, map sets of two
// recipes, caller-filled aggregates with a byte changed, thread counts, a progress callback
// that cancels or throws. Every call must give an answer whose invariants hold, or an error
// with a message; nothing may crash, hang or trip a sanitizer.

#ifndef BILATERAL_MAP_SUPPORT_FUZZ_API_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_FUZZ_API_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the build
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "shapes.hpp"

namespace fuzz_api {

namespace bm = bilateral_map;
using Mesh = bm::Mesh<double, std::uint32_t>;
using Fields = bm::GeodesicFields<double, std::uint32_t>;
using Maps = bm::MapSet<double, std::uint32_t>;
using Matches = bm::Matches<double, std::uint32_t>;
using Proxy = bm::Proxy<double, std::uint32_t>;
using Basis = bm::SpectralBasis<double, std::uint32_t>;
using Dense = bm::DenseCorrespondence<double, std::uint32_t>;

inline void require(bool condition) {
  if (!condition) __builtin_trap();
}

// The fuzzer's bytes as a stream of small choices; past the end every choice is 0.
class Draw {
 public:
  Draw(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t below(std::size_t n) {
    if (n <= 1) return 0;
    std::size_t v = 0;
    for (std::size_t bytes = 0; bytes < (n > 256 ? 2u : 1u); ++bytes)
      v = v << 8 | (at_ < size_ ? data_[at_++] : 0u);
    return v % n;
  }
  bool coin() { return below(2) == 1; }
  bool done() const { return at_ >= size_; }
  template <class T>
  const T& pick(const std::vector<T>& from) {
    return from[below(from.size())];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

template <class T>
void require_error_or(const bm::Result<T>& r) {
  if (!r) require(!r.status().message().empty() && r.status().code() != bm::Error::none);
}

inline mesh_io::MeshData shape(Draw& d) {
  mesh_io::MeshData m;
  switch (d.below(4)) {
    case 0: m = shapes::icosphere(1 + static_cast<int>(d.below(2))); break;
    case 1: m = shapes::blob(1 + static_cast<int>(d.below(2))); break;
    case 2:
      m = shapes::grid(3 + static_cast<int>(d.below(5)), 3 + static_cast<int>(d.below(5)));
      break;
    default: m = shapes::cylinder(6 + static_cast<int>(d.below(6)), 3, 1.0, 2.0); break;
  }
  if (d.coin()) m = shapes::jittered(m, 0.01, static_cast<unsigned>(d.below(100)));
  const double scale = d.coin() ? 1e-3 * static_cast<double>(1 + d.below(1000)) : 1.0;
  for (double& x : m.positions) x *= scale;
  return m;
}

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
constexpr bool with_exceptions = true;
#else
constexpr bool with_exceptions = false;
#endif

// Threads, and a progress callback that lets the work run, cancels it, or throws.
inline bm::Execution batch(Draw& d) {
  bm::Execution b;
  b.threads = static_cast<unsigned>(d.below(5));  // 0: every hardware thread
  const std::size_t progress = d.below(4);
  const std::size_t at = d.below(8);
  if (progress == 1 || (progress == 2 && !with_exceptions)) {
    b.progress = [at](std::size_t done, std::size_t) { return done < at; };  // cancels
  } else if (progress == 2) {
    b.progress = [at](std::size_t done, std::size_t) -> bool {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
      if (done >= at) throw std::runtime_error("progress");
#else
      (void)done, (void)at;  // not reached: without exceptions this case cancels instead
#endif
      return true;
    };
  }
  return b;
}

// Runs a call that may throw only the progress callback's exception.
template <class Call>
void guarded(Call&& call) {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  try {
    call();
  } catch (const std::runtime_error& e) {
    require(std::string(e.what()) == "progress");
  }
#else
  call();
#endif
}

inline bm::MapOptions layout(Draw& d) {
  bm::MapOptions o;
  o.bins = 1 + d.below(24);
  o.region = d.coin() ? bm::Region::fuzzy : bm::Region::path;
  o.sides = o.region == bm::Region::path && d.coin() ? 2 : 1;
  o.across = 1 + d.below(3);
  o.theta = 0.1 * static_cast<double>(1 + d.below(6));
  o.tau = 0.1 * static_cast<double>(1 + d.below(6));
  if (d.below(16) == 0) o.theta = d.coin() ? 0.0 : std::nan("");  // a bad option
  return o;
}

inline void check_maps(const Maps& maps) {
  require(maps.values.size() == maps.map_count() * maps.values_per_map());
  for (std::size_t k = 0; k < maps.map_count(); ++k) {
    double sum = 0;
    for (std::size_t b = 0; b < maps.values_per_map(); ++b) {
      const double x = maps.map(k)[b];
      require(std::isfinite(x) && x >= 0);
      sum += x;
    }
    if (maps.states[k] == bm::MapState::defined) require(std::abs(sum - 1) < 1e-6);
  }
}

// A copy of the fields with one thing a caller might get wrong.
inline Fields damaged(const Fields& f, Draw& d) {
  Fields out = f;
  switch (d.below(6)) {
    case 0:
      if (!out.vertex_distance.empty()) out.vertex_distance.pop_back();
      break;
    case 1:
      if (!out.sources.empty())
        out.sources[d.below(out.sources.size())] = static_cast<std::uint32_t>(d.below(100000));
      break;
    case 2:
      if (!out.predecessor.empty())
        out.predecessor[d.below(out.predecessor.size())] =
            static_cast<bm::Id>(d.below(out.vertex_count + 2));
      break;
    case 3:
      if (!out.vertex_distance.empty())
        out.vertex_distance[d.below(out.vertex_distance.size())] = d.coin() ? -1.0 : std::nan("");
      break;
    case 4: out.mesh_id ^= 1; break;
    default: out.vertex_count += 1; break;
  }
  return out;
}

inline Maps damaged(const Maps& m, Draw& d) {
  Maps out = m;
  switch (d.below(6)) {
    case 0:
      if (!out.values.empty()) out.values.pop_back();
      break;
    case 4: out.open_bins.push_back(1); break;  // one entry too many
    case 1:
      if (!out.values.empty()) out.values[d.below(out.values.size())] = std::nan("");
      break;
    case 2:
      if (!out.states.empty())
        out.states[d.below(out.states.size())] = static_cast<bm::MapState>(9);
      break;
    case 3: out.points.push_back(0); break;
    default: out.recipe.layout.sides = 3; break;
  }
  return out;
}

inline void run(const std::uint8_t* data, std::size_t size) {
  Draw d(data, size);
  // Two to four meshes; the second may be the first re-posed (same connectivity).
  std::vector<Mesh> meshes;
  const std::size_t mesh_count = 2 + d.below(3);
  mesh_io::MeshData first;
  for (std::size_t i = 0; i < mesh_count; ++i) {
    mesh_io::MeshData m = i == 1 && d.coin() ? first : shape(d);
    if (i == 1) {
      for (std::size_t k = 0; k < m.positions.size(); k += 3) m.positions[k] *= 1.25;
    }
    if (i == 0) first = m;
    bm::BuildOptions options;
    options.graph = static_cast<bm::Graph>(d.below(3));
    options.strip_depth = 2 + d.below(3);
    options.bridge_holes = 0.5 * static_cast<double>(d.below(6));
    auto built = Mesh::build_strided(m.positions.data(), m.vertex_count(), 24, m.triangles.data(),
                                     m.triangles.size(), options);
    require(built.ok());
    meshes.push_back(std::move(*built));
  }
  std::vector<Fields> fields;
  std::vector<const Mesh*> fields_mesh;
  for (const Mesh& m : meshes) {
    bm::Execution execution;
    execution.threads = static_cast<unsigned>(d.below(3));
    auto f = bm::farthest_point_fields(m, 2 + d.below(6), bm::SamplingOptions{}, execution);
    require(f.ok());
    fields.push_back(std::move(*f));
    fields_mesh.push_back(&m);
  }
  std::vector<Maps> maps;
  std::vector<Matches> matches;
  for (int step = 0; step < 24 && !d.done(); ++step) {
    const std::size_t a = d.below(meshes.size()), b = d.below(meshes.size());
    const Mesh& mesh = meshes[a];
    const Fields& f = d.coin() ? fields[a] : fields[b];  // often another mesh's
    switch (d.below(17)) {
      case 0: {  // bilateral maps, possibly with a bad layout or the wrong fields
        bm::Execution options = batch(d);
        guarded([&] {
          const bm::MapOptions drawn = layout(d);
          const bool intact = d.coin();
          const Fields used = intact ? f : damaged(f, d);
          auto made = bm::bilateral_maps(mesh, used, drawn, nullptr, options);
          require_error_or(made);
          if (made) {
            require(&f == &fields[a] || mesh.id() == fields_mesh[b]->id());
            check_maps(*made);
            // The maps of the first points, copied from a set of them (match's candidates),
            // are the maps made afresh (fields of the mesh: damaged ones are not remade).
            const bool own = intact && (&f == &fields[a] || mesh.id() == fields_mesh[b]->id());
            const std::vector<std::uint32_t> leading(
                used.sources.begin(),
                used.sources.begin() + static_cast<std::ptrdiff_t>(2 + d.below(used.size() - 1)));
            auto prefix = bm::geodesic_fields(mesh, leading);
            auto known = prefix ? bm::bilateral_maps(mesh, *prefix, drawn)
                                : bm::Result<Maps>(prefix.status());
            if (own && known) {
              auto extended = bm::detail::bilateral_maps_extending(mesh, used, drawn, nullptr,
                                                                   options, &*known);
              require(extended.ok() && extended->values == made->values &&
                      extended->states == made->states && extended->bordered == made->bordered);
            }
            maps.push_back(std::move(*made));
          }
        });
        break;
      }
      case 1: {  // geodesic maps
        bm::GeodesicMapOptions g{0.2 * static_cast<double>(d.below(6)), d.below(30),
                                 d.coin() ? 0.0 : -1.0};
        auto made = bm::geodesic_maps(mesh, d.coin() ? f : damaged(f, d), g);
        require_error_or(made);
        if (made) {
          check_maps(*made);
          maps.push_back(std::move(*made));
        }
        break;
      }
      case 2: {  // voting or nearest matching between any two sets
        if (maps.empty()) break;
        const Maps& x = d.pick(maps);
        const Maps y = d.coin() ? d.pick(maps) : damaged(d.pick(maps), d);
        bm::Execution options = batch(d);
        guarded([&] {
          auto m =
              d.coin() ? bm::vote_correspondence(x, y, options) : bm::nearest_correspondence(x, y);
          require_error_or(m);
          if (m) {
            for (const auto& match : *m)
              require(match.feature_a < x.points.size() && match.feature_b < y.points.size());
            matches.push_back(std::move(*m));
          }
        });
        break;
      }
      case 3: {  // eq. (5), or its directed half
        if (maps.empty()) break;
        const bool partial = d.coin();
        Maps query = d.pick(maps);
        // The partial ranking's mask (MapSet::open_bins), as made, all open (no map left: the
        // query as it is) or every other bin open.
        const std::size_t mask = d.below(3);
        for (std::size_t k = 0; mask > 0 && k < query.open_bins.size(); ++k)
          query.open_bins[k] = mask == 1 || k % 2 == 0 ? 1 : 0;
        const auto shape = d.coin() ? d.pick(maps) : damaged(d.pick(maps), d);
        auto s = partial ? bm::partial_distance(query, shape) : bm::set_distance(query, shape);
        require_error_or(s);
        if (s) require(*s >= 0);
        break;
      }
      case 4: {  // collections of signatures of any recipe
        if (maps.empty()) break;
        bm::SignatureRecipe recipe{2 + d.below(6), layout(d), static_cast<bm::Graph>(d.below(3)),
                                   2 + d.below(3), d.below(3)};  // query points 1: invalid
        bm::RankingOptions ranking;
        ranking.ranking = static_cast<bm::Ranking>(d.below(5));  // 4: not a ranking
        ranking.neighbours = d.below(4);
        ranking.shortlist = d.below(3);
        bm::Collection<double, std::uint32_t> held(recipe, ranking);
        // Up to 12 members: more than 8 x shortlist, the summary vectors narrow the shortlist.
        const std::size_t members = 1 + d.below(12);
        const bool blocks = d.coin();  // insert, then the distances of two blocks, offered
        for (std::size_t k = 0; k < members; ++k) {
          const Maps& member = d.pick(maps);
          const std::size_t before = held.size();
          const bm::Status added = blocks ? held.insert(member, "m") : held.add(member, "m");
          require(added.ok() ? held.size() == before + 1 : held.size() == before);
        }
        if (blocks) {
          const std::size_t split = d.below(held.size() + 2);
          auto early = held.distances(0, split), late = held.distances(split, held.size());
          require_error_or(early);
          require_error_or(late);
          require(early.ok() == (split <= held.size()) && late.ok() == early.ok());
          if (late) require(held.offer(*late).ok());
          if (early) require(held.offer(*early).ok());
          require(!held.offer({{0, 0, 1.0}}).ok());
        }
        auto ranked = held.rank(d.pick(maps), d.below(4));
        require_error_or(ranked);
        if (ranked) require(ranked->size() <= held.size());
        auto file = bm::save_collection(held);
        require_error_or(file);
        if (file) {  // what saves, loads: the same shapes
          auto loaded = bm::load_collection<double, std::uint32_t>(file->data(), file->size());
          require(loaded.ok() && loaded->size() == held.size());
        } else {
          require(held.size() == 0);  // an invalid recipe or ranking holds nothing
        }
        std::vector<Maps> list;
        for (std::size_t k = 0; k < 3; ++k) list.push_back(d.pick(maps));
        require_error_or(bm::rank_collection(d.pick(maps), list, ranking));
        break;
      }
      case 5: {  // dense correspondence with matches of any meshes, options of every kind
        if (matches.empty()) break;
        const std::size_t c = d.below(meshes.size());
        bm::DenseOptions options;
        options.top = 0.25 * static_cast<double>(d.below(5));
        options.surface_points = d.coin();
        options.mirror = d.coin();
        options.nearest = d.below(12);
        options.rounds = d.below(3);
        options.refine_points = d.below(20);
        options.search = d.coin() ? bm::Search::local : bm::Search::exact;
        options.tolerance = d.coin() ? 0.3 : 0.25 * static_cast<double>(d.below(5)) - 0.25;
        options.agreement = d.coin() ? 0.8 : 0.5 * static_cast<double>(d.below(4)) - 0.5;
        options.unmatched = d.coin() ? 0.25 : 0.5 * static_cast<double>(d.below(4)) - 0.5;
        options.fill_part = d.coin();
        const bm::Execution execution = batch(d);
        guarded([&] {
          auto map = bm::dense_correspondence(mesh, meshes[c], d.pick(matches), options, execution);
          require_error_or(map);
          if (map) {
            const std::size_t n = mesh.vertex_count();
            require(map->image.size() == n && map->confidence.size() == n);
            require(map->face.size() == (options.surface_points ? n : 0));
            for (std::size_t v = 0; v < n; ++v) {
              require(map->image[v] == map->unmatched || map->image[v] < meshes[c].vertex_count());
              require(map->confidence[v] >= 0 && map->confidence[v] <= 1);
              if (options.surface_points && map->face[v] != map->no_face)
                require(map->face[v] < meshes[c].report().input_faces);
            }
            for (const auto& [la, lb] : map->landmarks)
              require(la < n && lb < meshes[c].vertex_count());
            require(map->agreed <= map->offered && map->turned_over >= 0 && map->turned_over <= 1);
          }
        });
        break;
      }
      case 12: {  // consistent correspondence: map sets with any fields, options of every kind
        if (maps.empty()) break;
        const Maps& x = d.pick(maps);
        const Maps& y = d.pick(maps);
        bm::ConsistentOptions options;
        options.candidates = d.below(6);
        options.alpha = d.coin() ? 0.0 : 0.5 * static_cast<double>(d.below(4)) - 0.5;
        options.rounds = d.below(4);
        options.neighbours = d.below(12);
        options.keep = 0.25 * static_cast<double>(d.below(5));
        options.skip_bordered = d.coin();
        const bm::Execution execution = batch(d);
        const Fields fx = d.coin() ? d.pick(fields) : damaged(d.pick(fields), d);
        const Fields& fy = d.pick(fields);
        guarded([&] {
          auto m = bm::consistent_correspondence(x, fx, y, fy, options, execution);
          require_error_or(m);
          if (!m) return;
          for (const auto& match : *m) {
            require(match.feature_a < x.points.size() && match.feature_b < y.points.size());
            require(match.score >= 0 && match.score <= 1 && match.b < fy.vertex_count);
          }
          matches.push_back(std::move(*m));
        });
        break;
      }
      case 6: {  // paths and distances from a solver, checked
        bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
        require(solver.run(static_cast<std::uint32_t>(d.below(mesh.vertex_count()))).ok());
        const std::uint32_t v = static_cast<std::uint32_t>(d.below(mesh.vertex_count() + 3));
        require_error_or(solver.path_to(v));
        require_error_or(solver.distance(v));
        require(solver.path_to(v).ok() == (v < mesh.vertex_count()));
        break;
      }
      case 7: {  // paths of (possibly damaged) fields
        const Fields g = d.coin() ? f : damaged(f, d);
        require_error_or(
            g.path(d.below(g.size() + 2), static_cast<std::uint32_t>(d.below(g.vertex_count + 3))));
        break;
      }
      case 8: {  // face values and properties of the wrong size or sign
        std::vector<double> values(d.coin() ? mesh.vertex_count() : d.below(20), 1.0);
        if (!values.empty() && d.coin()) values[d.below(values.size())] = -1;
        require_error_or(bm::face_values(mesh, values));
        require_error_or(bm::face_property_from_vertices(mesh, values.data(), values.size()));
        std::vector<double> per_face(d.coin() ? mesh.face_count() : d.below(20), 0.5);
        if (!per_face.empty() && d.coin()) per_face[d.below(per_face.size())] = -1;
        require_error_or(bm::bilateral_maps(mesh, fields[a], {}, &per_face));
        break;
      }
      case 9: {  // signature files of any set, damaged or not
        if (maps.empty()) break;
        const Maps m = d.coin() ? d.pick(maps) : damaged(d.pick(maps), d);
        const std::string name(d.below(40), 'n');
        auto bytes = bm::save_signature(m, name);
        require_error_or(bytes);
        if (!bytes) break;
        const bool damage = !bytes->empty() && d.coin();
        if (damage) (*bytes)[d.below(bytes->size())] ^= 0x10;
        std::string back;
        auto loaded =
            bm::load_signature<double, std::uint32_t>(bytes->data(), bytes->size(), &back);
        require_error_or(loaded);
        if (!damage) require(loaded.ok() && back == name);
        break;
      }
      case 13: {  // matches lifted through proxy vertex lists of any length and content
        if (matches.empty()) break;
        const std::size_t c = d.below(meshes.size());
        auto list = [&](std::size_t n) {
          std::vector<std::uint32_t> out(d.below(64));
          for (auto& v : out) v = static_cast<std::uint32_t>(d.below(n + 2));
          return out;
        };
        // Proxies: meshes of the set (often not the matches' own), lists of any length.
        const Proxy on_a{d.pick(meshes), list(mesh.vertex_count())},
            on_b{d.pick(meshes), list(meshes[c].vertex_count())};
        const Matches& found = d.pick(matches);
        auto lifted = bm::lift_matches(found, on_a, mesh, on_b, meshes[c]);
        require_error_or(lifted);
        if (lifted) {
          require(lifted->size() == found.size());
          for (const auto& m : *lifted) require(mesh.contains(m.a) && meshes[c].contains(m.b));
        }
        break;
      }
      case 14: {  // the one call, with options of every kind, sometimes through proxies
        bm::MatchOptions options;
        options.samples = d.below(12);
        options.sampling.min_component = d.coin() ? 0.05 : 0.5 * static_cast<double>(d.below(4));
        options.alike = d.coin();
        options.max_samples = d.below(20);
        if (d.coin()) options.sampling.spacing = 0.25 * static_cast<double>(d.below(5)) - 0.25;
        options.sampling.min_samples = d.below(4);
        options.maps = layout(d);
        options.consistent.candidates = 1 + d.below(3);
        options.dense = d.coin();
        options.dense_options.surface_points = d.coin();
        options.dense_options.rounds = d.below(2);
        options.refine = d.coin();
        options.spectral.count = d.below(3) * 8;
        options.refine_options.first = 1 + d.below(8);
        options.refine_options.last = d.below(24);
        options.candidates = d.below(4);
        options.rival = d.coin();
        options.regional_rival = d.coin();
        options.rival_each_candidate = d.coin();
        options.polish = d.coin();
        options.spectral_flips = d.coin();
        options.part_mirror = d.coin();
        options.part_curvature = d.coin();
        options.execution = batch(d);
        const Mesh& other = d.pick(meshes);
        guarded([&] {
          bm::Result<bm::Correspondence<double, std::uint32_t>> c =
              bm::Status(bm::Error::invalid_argument, "not made");
          if (d.coin()) {
            c = bm::match(mesh, other, options);
          } else {  // proxies: the meshes as their own, or another mesh of the set
            std::vector<std::uint32_t> own(mesh.vertex_count()), theirs(other.vertex_count());
            for (std::size_t v = 0; v < own.size(); ++v) own[v] = static_cast<std::uint32_t>(v);
            for (std::size_t v = 0; v < theirs.size(); ++v)
              theirs[v] = static_cast<std::uint32_t>(v);
            const Proxy pa{d.coin() ? mesh : d.pick(meshes), own}, pb{other, theirs};
            c = bm::match(mesh, other, pa, pb, options);
          }
          require_error_or(c);
          // A surface with orientation seams gets one-sided maps, never a refusal.
          require(c.ok() || c.status().code() != bm::Error::non_orientable);
          if (!c) return;
          require(c->sides == options.maps.sides || c->sides == 1);
          require(c->matches.mesh_a == mesh.id() && c->matches.mesh_b == other.id());
          require(c->coverage >= 0 && c->coverage <= 1);
          require(c->dense.image.size() == (options.dense ? mesh.vertex_count() : 0));
          require(!c->refined || (options.dense && options.refine));
          require(c->refined == (c->signature_distance >= 0));
          require(c->refined == (c->curvature_distance >= 0));
          for (const auto& m : c->matches)
            require(mesh.contains(m.a) && other.contains(m.b) && m.score >= 0 && m.score <= 1);
        });
        break;
      }
      case 15: {  // an empty and a moved-from mesh, passed where a mesh goes
        Mesh moved = meshes[a];
        const Mesh taken = std::move(moved);
        const Mesh empty = d.coin() ? std::move(moved) : Mesh{};  // what a move leaves, or nothing
        require(!bm::farthest_point_fields(empty, 4).ok());
        require(!bm::match(empty, taken).ok() && !bm::match(taken, empty).ok());
        require(!bm::bilateral_maps(empty, f).ok());
        if (!matches.empty())
          require(!bm::dense_correspondence(empty, taken, d.pick(matches)).ok());
        require(taken.id() == meshes[a].id());
        break;
      }
      case 16: {  // a basis with options of every kind; the map refined in bases of any mesh
        const std::size_t c = d.below(meshes.size());
        auto basis_of = [&](const Mesh& m) {
          bm::SpectralOptions options;
          options.count = d.coin() ? 1 + d.below(12) : d.below(3) * 3000;
          options.tolerance = d.coin() ? 1e-4 : 0.5 * static_cast<double>(d.below(4)) - 0.5;
          auto basis = bm::laplacian_basis(m, options, batch(d));
          require_error_or(basis);
          if (basis) {
            // More pairs than vertices on faces: all of them.
            require(basis->count >= 1 && basis->count <= options.count);
            require(basis->values.size() == basis->count);
            require(basis->vectors.size() == basis->count * m.vertex_count());
            for (std::size_t i = 1; i < basis->count; ++i)
              require(basis->values[i - 1] <= basis->values[i]);
          }
          return basis;
        };
        const auto basis_a = basis_of(d.coin() ? mesh : meshes[c]);
        const auto basis_b = basis_of(d.coin() ? meshes[c] : mesh);
        if (!basis_a || !basis_b) break;
        Dense map;  // images of any kind: in range, unmatched, past B's vertices
        const std::size_t na = d.below(2) ? mesh.vertex_count() : d.below(mesh.vertex_count() + 2);
        for (std::size_t v = 0; v < na; ++v) {
          const std::size_t pick = d.below(meshes[c].vertex_count() + 3);
          map.image.push_back(pick >= meshes[c].vertex_count() + 1
                                  ? (d.coin() ? Dense::unmatched : static_cast<std::uint32_t>(pick))
                                  : static_cast<std::uint32_t>(pick % meshes[c].vertex_count()));
        }
        map.confidence.assign(map.image.size(), 1.0);
        if (d.coin()) {
          map.face.assign(map.image.size(), 0);
          map.barycentric.assign(map.image.size(), {1.0, 0.0, 0.0});
        }
        map.scale = d.coin() ? 1.0 : 0.25 * static_cast<double>(d.below(9));
        bm::RefineOptions options;
        options.first = d.below(30);
        options.last = d.below(40);
        options.step = d.below(6);
        options.area_ratio = d.coin() ? 0 : 0.5 * static_cast<double>(d.below(5)) - 0.5;
        const double reaches[] = {0.05, std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::quiet_NaN()};
        options.reach =
            d.coin() ? reaches[d.below(3)] : 0.25 * static_cast<double>(d.below(5)) - 0.25;
        options.search = d.coin() ? bm::Search::local : bm::Search::exact;
        const bm::Execution execution = batch(d);
        guarded([&] {
          auto refined =
              bm::refine_dense(mesh, meshes[c], map, *basis_a, *basis_b, options, execution);
          require_error_or(refined);
          if (!refined) return;
          require(refined->image.size() == map.image.size());
          auto score = bm::signature_distance(mesh, meshes[c], *refined, *basis_a, *basis_b,
                                              d.below(5) * 20);
          require_error_or(score);
          if (score) require(*score >= 0 && *score <= 2);
          // Any radius, in range or not, and the ratio as refine_dense's.
          auto curvature = bm::curvature_distance(mesh, meshes[c], *refined,
                                                  0.03 * static_cast<double>(d.below(5)) - 0.01,
                                                  options.area_ratio);
          require_error_or(curvature);
          if (curvature) require(*curvature >= 0);  // +inf with no vertex counted
          for (std::size_t v = 0; v < map.image.size(); ++v) {
            require((refined->image[v] == Dense::unmatched) == (map.image[v] == Dense::unmatched));
            require(refined->image[v] == Dense::unmatched ||
                    refined->image[v] < meshes[c].vertex_count());
            require(refined->confidence[v] >= 0 && refined->confidence[v] <= 1);
            if (!map.face.empty() && refined->face[v] != Dense::no_face)
              require(refined->face[v] < meshes[c].report().input_faces);
          }
        });
        break;
      }
      case 10: {  // single pairs and regions of any two vertices
        const std::uint32_t p = static_cast<std::uint32_t>(d.below(mesh.vertex_count() + 2));
        const std::uint32_t q = static_cast<std::uint32_t>(d.below(mesh.vertex_count() + 2));
        require_error_or(bm::pair_map(mesh, p, q, layout(d)));
        require_error_or(bm::pair_region(mesh, p, q, layout(d)));
        break;
      }
      default: {  // fields of the caller's own points, on threads
        std::vector<std::uint32_t> points;
        for (std::size_t k = 0, n = d.below(5); k < n; ++k)
          points.push_back(static_cast<std::uint32_t>(d.below(mesh.vertex_count() + 2)));
        bm::Execution options = batch(d);
        guarded([&] { require_error_or(bm::geodesic_fields(mesh, points, options)); });
        break;
      }
    }
  }
}

}  // namespace fuzz_api

#endif  // BILATERAL_MAP_SUPPORT_FUZZ_API_HPP_INCLUDED
