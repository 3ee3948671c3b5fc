// On TOSCA shapes (when the dataset sits beside the checkout): match() gives the matches of the
// step-by-step functions with the same options, low_confidence tells pairs of the same class
// from pairs with no correspondence (a cat and a man, a horse and a man), and a pair once
// mapped half turned around comes out right: victoria21 -> victoria4, whose 70-sample candidate
// (0.31) loses to the 50-sample one (0.27) while its rival is right (0.05; docs/evaluation.md,
// study 21). Exits 1 on a failed check, naming it.
//   tosca_match DIR

#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "dataset.hpp"
#include "mesh_io.hpp"
#include "pair_error.hpp"
#include "partial.hpp"

#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"
#endif

namespace bm = bilateral_map;
using MeshD = bm::Mesh<double, std::uint32_t>;

namespace {

MeshD load(const std::string& path) {
  const mesh_io::ReadResult read = mesh_io::read_mesh(path);
  if (!read.ok) std::fprintf(stderr, "%s\n", read.error.c_str()), std::exit(2);
  auto mesh = MeshD::build_strided(read.mesh.positions.data(), read.mesh.vertex_count(), 24,
                                   read.mesh.triangles.data(), read.mesh.triangles.size());
  if (!mesh)
    std::fprintf(stderr, "%s: %s\n", path.c_str(), mesh.status().message().c_str()), std::exit(2);
  return std::move(*mesh);
}

// The ground truth: line i of corres/NAME.vts is the 1-based vertex of NAME at common point i.
std::vector<std::uint32_t> truth(const std::string& dir, const std::string& name,
                                 const MeshD& mesh) {
  std::vector<std::uint32_t> out;
  if (!dataset::detail::read_indices(dir + "corres/" + name + ".vts", out, mesh.vertex_count()))
    std::fprintf(stderr, "%s: missing or bad ground truth\n", name.c_str()), std::exit(2);
  return out;
}

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  failures += !ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: tosca_match DIR\n"), 2;
  const std::string dir = std::string(argv[1]) + "/";
  bm::MatchOptions options;
  options.execution.threads = 2;
  options.candidates = 1;  // one sparse matching, to compare with the step-by-step functions
  options.rival = false;
  const MeshD cat0 = load(dir + "cat0.off"), cat1 = load(dir + "cat1.off");
  auto c = bm::match(cat0, cat1, options);
  if (!c) return std::fprintf(stderr, "%s\n", c.status().message().c_str()), 1;
  // Sampled alike (MatchOptions::alike): the smaller by count, the larger at its spacing.
  const bool cat0_smaller = !(cat1.total_area() < cat0.total_area());
  auto first = bm::farthest_point_fields(cat0_smaller ? cat0 : cat1, options.samples,
                                         options.sampling, options.execution);
  if (!first) return 1;
  bm::SamplingOptions alike = options.sampling;
  alike.spacing = first->spacing();
  alike.min_samples = options.samples;
  auto second = bm::farthest_point_fields(cat0_smaller ? cat1 : cat0, options.max_samples, alike,
                                          options.execution);
  if (!second) return 1;
  auto fa = cat0_smaller ? std::move(first) : std::move(second);
  auto fb = cat0_smaller ? std::move(second) : std::move(first);
  auto ma = bm::bilateral_maps(cat0, *fa, options.maps, nullptr, options.execution);
  auto mb = bm::bilateral_maps(cat1, *fb, options.maps, nullptr, options.execution);
  if (!ma || !mb) return 1;
  auto steps =
      bm::consistent_correspondence(*ma, *fa, *mb, *fb, options.consistent, options.execution);
  if (!steps) return 1;
  bool same = steps->size() == c->matches.size();
  for (std::size_t k = 0; same && k < steps->size(); ++k)
    same = (*steps)[k].a == c->matches[k].a && (*steps)[k].b == c->matches[k].b;
  check(same, "match(cat0, cat1) gives the matches of the step-by-step functions");
  auto dense =
      bm::dense_correspondence(cat0, cat1, *steps, options.dense_options, options.execution);
  auto basis_a = bm::laplacian_basis(cat0, options.spectral);
  auto basis_b = bm::laplacian_basis(cat1, options.spectral);
  auto refined = dense && basis_a && basis_b
                     ? bm::refine_dense(cat0, cat1, *dense, *basis_a, *basis_b,
                                        options.refine_options, options.execution)
                     : bm::Result<bm::DenseCorrespondence<double, std::uint32_t>>(
                           bm::Status(bm::Error::invalid_argument, "no dense map or basis"));
  bm::RefineOptions free = options.refine_options;  // a whole pair's map is polished
  free.reach = std::numeric_limits<double>::infinity();
  auto polished =
      refined ? bm::refine_dense(cat0, cat1, *refined, *basis_a, *basis_b, free, options.execution)
              : refined;
  check(c->refined && polished && polished->image == c->dense.image,
        "and the same dense map, refined, then polished (MatchOptions::polish)");
  check(!c->low_confidence, "cat0 -> cat1 is not flagged");
  const struct {
    const char *a, *b;
    bool low;
  } pairs[] = {{"david0", "david1", false}, {"cat0", "david0", true}, {"horse0", "michael0", true}};
  bm::MatchOptions defaults;  // the flags as the tool sees them
  defaults.execution.threads = 2;
  for (const auto& p : pairs) {
    auto found = bm::match(load(dir + p.a + ".off"), load(dir + p.b + ".off"), defaults);
    check(found && found->low_confidence == p.low,
          std::string(p.a) + " -> " + p.b + (p.low ? " is flagged" : " is not flagged"));
  }
  const MeshD victoria21 = load(dir + "victoria21.off"), victoria4 = load(dir + "victoria4.off");
  auto turned = bm::match(victoria21, victoria4, defaults);
  const double error =
      turned ? pair_error(victoria4, turned->dense, truth(dir, "victoria21", victoria21),
                          truth(dir, "victoria4", victoria4), 25)
             : 1.0;
  std::printf("victoria21 -> victoria4: mean error %.3f\n", error);
  check(turned && error < 0.1 && !turned->low_confidence,
        "victoria21 -> victoria4 is mapped right (not half turned), unflagged");
  // A part of half of B's area whose candidates are both flagged and half turned, and whose
  // rival is right (MatchOptions::rival on a small part; docs/evaluation.md, study 25).
  const mesh_io::ReadResult michael15 = mesh_io::read_mesh(dir + "michael15.off");
  if (!michael15.ok) return std::fprintf(stderr, "%s\n", michael15.error.c_str()), 2;
  const partial::Partial cut = partial::cut_by_plane(michael15.mesh, 0.4);
  auto part = MeshD::build_strided(cut.mesh.positions.data(), cut.mesh.vertex_count(), 24,
                                   cut.mesh.triangles.data(), cut.mesh.triangles.size(),
                                   partial::build_options());
  if (!part) return std::fprintf(stderr, "%s\n", part.status().message().c_str()), 2;
  const MeshD michael8 = load(dir + "michael8.off");
  const std::vector<std::uint32_t> whole_a = truth(dir, "michael15", load(dir + "michael15.off"));
  const std::vector<std::uint32_t> whole_b = truth(dir, "michael8", michael8);
  std::vector<std::uint32_t> of_original(michael15.mesh.vertex_count(), 0xffffffffu);
  for (std::size_t v = 0; v < cut.original_vertex.size(); ++v)
    of_original[cut.original_vertex[v]] = static_cast<std::uint32_t>(v);
  std::vector<std::uint32_t> on_a, on_b;  // the common points the part keeps
  for (std::size_t i = 0; i < std::min(whole_a.size(), whole_b.size()); ++i) {
    if (of_original[whole_a[i]] == 0xffffffffu) continue;
    on_a.push_back(of_original[whole_a[i]]);
    on_b.push_back(whole_b[i]);
  }
  auto small = bm::match(*part, michael8, defaults);
  const double small_error = small ? pair_error(michael8, small->dense, on_a, on_b, 10) : 1.0;
  std::printf("michael15 cut by 40%% -> michael8: mean error %.3f, rival %d\n", small_error,
              small && small->rival);
  check(small && small_error < 0.1 && small->rival,
        "michael15 cut by 40% -> michael8 is mapped right, by the rival of a flagged candidate");
  return failures ? 1 : 0;
}
