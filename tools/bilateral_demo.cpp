// bilateral_demo: the library's main job on shapes it makes itself, with pictures.
//
//   bilateral_demo [-o demo_out] [--features 50] [--threads 1]
//
// Makes an articulated figure, a second pose of it (joints bent: same connectivity, so the
// ground truth is exact) and a partial copy (an arm and part of the torso cut away), matches
// both to the original with bilateral maps, prints the matches' errors and the time of each
// step, and writes SVG pictures (and a coloured PLY) into the output folder.

#include <chrono>
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "figure.hpp"
#include "partial.hpp"
#include "svg.hpp"

namespace bm = bilateral_map;

namespace {

const char* const usage =
    "usage: bilateral_demo [-o DIR] [--features N] [--threads N]\n"
    "\n"
    "Makes an articulated figure, a re-posed copy and a partial copy, matches both copies to\n"
    "the original with bilateral maps, prints a report, and writes into DIR (default demo_out):\n"
    "  map.svg       one bilateral map (p, q) and its reverse (q, p): ROI by bin, path, "
    "histograms\n"
    "  map.ply       the same region as a coloured mesh for MeshLab or Blender\n"
    "  oriented.svg  the oriented map of the same pair: ROI by side and distance to the path\n"
    "  matches.svg   correspondences original -> posed and original -> partial\n"
    "  dense.svg     the dense map partial -> re-posed (consistent correspondence, then\n"
    "                dense_correspondence and refine_dense), the partial copy in the colours\n"
    "                of its images\n"
    "The matching uses oriented maps (MapOptions::oriented(): 20 bins along x 2 sides x\n"
    "2 across), the layout that wins the evaluation on TOSCA.\n";

struct Timer {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  }
};

struct Shape {
  std::string name;
  mesh_io::MeshData data;
  std::vector<std::uint32_t> original;  // vertex -> vertex of the rest pose (empty: identity)
  cli::MeshD mesh;
  cli::Fields fields;
  cli::Maps maps;
};

std::uint32_t nearest_vertex(const mesh_io::MeshData& m, figure::Vec p) {
  using figure::operator-;
  std::uint32_t best = 0;
  double best_d = 1e300;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const figure::Vec q = {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
    const double d = figure::dot(q - p, q - p);
    if (d < best_d) {
      best_d = d;
      best = static_cast<std::uint32_t>(v);
    }
  }
  return best;
}

// The face colours of a ROI: bin colours in the region, grey elsewhere.
std::vector<svg::Color> roi_colors(const cli::MeshD& mesh,
                                   const bm::RegionOfInterest<double, std::uint32_t>& roi,
                                   std::size_t bins) {
  std::vector<svg::Color> colors(mesh.report().input_faces, svg::grey());
  for (std::size_t k = 0; k < roi.faces.size(); ++k)
    colors[mesh.input_face(roi.faces[k])] = svg::bin_color(roi.face_bins[k], bins);
  return colors;
}

std::vector<double> histogram_of(const cli::MeshD& mesh,
                                 const bm::RegionOfInterest<double, std::uint32_t>& roi,
                                 std::size_t bins) {
  std::vector<double> h(bins, 0.0);
  for (std::size_t k = 0; k < roi.faces.size(); ++k)
    h[roi.face_bins[k]] += mesh.face_area(roi.faces[k]);
  double total = 0;
  for (double x : h) total += x;
  for (double& x : h) x /= total > 0 ? total : 1;
  return h;
}

const double* point_of(const mesh_io::MeshData& m, std::uint32_t v) {
  return &m.positions[3 * std::size_t{v}];
}

// A region's shortest path in red, and its two ends marked and named.
void draw_path(svg::Canvas& canvas, const svg::View& view, const mesh_io::MeshData& data,
               const std::vector<std::uint32_t>& path,
               const std::array<std::pair<std::uint32_t, const char*>, 2>& ends) {
  std::vector<std::array<double, 2>> line;
  for (auto v : path) {
    const auto s = view.project(point_of(data, v));
    line.push_back({s[0], s[1]});
  }
  canvas.polyline(line, {0.85, 0.05, 0.05}, 2.5);
  for (const auto& [v, label] : ends) {
    const auto s = view.project(point_of(data, v));
    canvas.circle(s[0], s[1], 6, {1, 1, 1});
    canvas.text(s[0] + 9, s[1] - 6, label, 15, "start", true);
  }
}

bool draw_map(const Shape& rest, std::uint32_t p, std::uint32_t q, const std::string& dir) {
  bm::MapOptions options;
  svg::Canvas canvas(1000, 560);
  canvas.text(500, 26,
              "A bilateral map is directional: the region between p and q, binned by distance from "
              "the first point",
              15, "middle", true);
  std::vector<svg::Color> first_colors;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t a = side == 0 ? p : q, b = side == 0 ? q : p;
    auto roi = bm::pair_region(rest.mesh, a, b, options);
    if (!roi) return false;
    const double x0 = side * 500.0;
    const svg::View view(rest.data, x0 + 10, 40, 300, 500, 0.35, 0.1);
    const auto colors = roi_colors(rest.mesh, *roi, options.bins);
    if (side == 0) first_colors = colors;
    canvas.mesh(rest.data, colors, view, true);
    draw_path(canvas, view, rest.data, roi->path,
              {{{a, side == 0 ? "p" : "q"}, {b, side == 0 ? "q" : "p"}}});
    canvas.histogram(x0 + 320, 200, 165, 150, histogram_of(rest.mesh, *roi, options.bins),
                     side == 0 ? "map (p, q)" : "map (q, p)");
    canvas.text(x0 + 402, 390, side == 0 ? "bins by distance from p" : "bins by distance from q",
                11, "middle");
    canvas.text(x0 + 402, 420, std::to_string(roi->faces.size()) + " faces in the region", 11,
                "middle");
  }
  canvas.text(500, 548,
              "grey: outside the region of interest; red: the shortest path; theta = 0.3, 20 bins",
              12, "middle");
  return canvas.save(dir + "/map.svg") &&
         svg::write_colored_ply(dir + "/map.ply", rest.data, first_colors);
}

// The oriented map of (p, q) from the front and from the back: the ROI tinted by side of the
// directed path and by distance to it, and the 80 values as a grid.
bool draw_oriented_map(const Shape& rest, std::uint32_t p, std::uint32_t q,
                       const std::string& dir) {
  const auto options = bm::MapOptions::oriented();
  auto roi = bm::pair_region(rest.mesh, p, q, options);
  if (!roi) return false;
  svg::Canvas canvas(1000, 560);
  canvas.text(500, 26,
              "An oriented map tells left from right: the region of (p, q) by side of the path p "
              "-> q and by distance to it",
              15, "middle", true);
  std::vector<svg::Color> colors(rest.mesh.report().input_faces, svg::grey());
  for (std::size_t k = 0; k < roi->faces.size(); ++k) {
    colors[rest.mesh.input_face(roi->faces[k])] =
        svg::layout_color(roi->face_bins[k], options.bins, options.sides, options.across);
  }
  std::vector<double> h(options.size(), 0.0);
  double total = 0;
  for (std::size_t k = 0; k < roi->faces.size(); ++k) {
    h[roi->face_bins[k]] += rest.mesh.face_area(roi->faces[k]);
    total += rest.mesh.face_area(roi->faces[k]);
  }
  for (double& x : h) x /= total > 0 ? total : 1;
  for (int back = 0; back < 2; ++back) {
    const svg::View view(rest.data, 10 + 250.0 * back, 40, 240, 460, back ? 3.14159 + 0.35 : 0.35,
                         0.1);
    canvas.mesh(rest.data, colors, view, true);
    draw_path(canvas, view, rest.data, roi->path, {{{p, "p"}, {q, "q"}}});
    canvas.text(130 + 250.0 * back, 520, back ? "from the back" : "from the front", 12, "middle");
  }
  canvas.grid_histogram(600, 200, 380, 120, h, options.bins, options.sides, options.across,
                        "bins along the path, from p to q");
  canvas.text(790, 360, "80 values: 20 along x 2 sides x 2 across (MapOptions::oriented())", 12,
              "middle");
  canvas.text(790, 380, "darker: right of p -> q; paler: farther from the path", 12, "middle");
  canvas.text(500, 548, "grey: outside the region of interest; red: the shortest path; theta = 0.5",
              12, "middle");
  return canvas.save(dir + "/oriented.svg");
}

bool draw_matches(const Shape& rest, const Shape& posed,
                  const std::vector<bm::Match<double, std::uint32_t>>& posed_matches,
                  const Shape& part,
                  const std::vector<bm::Match<double, std::uint32_t>>& part_matches,
                  const std::string& dir) {
  svg::Canvas canvas(1200, 620);
  canvas.text(600, 26,
              "Matches by voting over oriented bilateral maps (top half): the same colour is the "
              "same rest-pose feature",
              15, "middle", true);
  // All three at the original's scale, turned a little to show relief.
  const svg::View v_posed(rest.data, 10, 50, 380, 520, 0.3),
      v_rest(rest.data, 410, 50, 380, 520, 0.3), v_part(rest.data, 810, 50, 380, 520, 0.3);
  canvas.mesh(posed.data, {}, v_posed, true);
  canvas.mesh(rest.data, {}, v_rest, true);
  canvas.mesh(part.data, {}, v_part, true);
  canvas.text(200, 600, "re-posed copy", 13, "middle");
  canvas.text(600, 600, "original", 13, "middle");
  canvas.text(1000, 600, "partial copy (arm and shoulder cut away)", 13, "middle");
  const std::size_t n = rest.fields.size();
  for (int side = 0; side < 2; ++side) {
    const auto& matches = side == 0 ? posed_matches : part_matches;
    const Shape& other = side == 0 ? posed : part;
    const svg::View& view = side == 0 ? v_posed : v_part;
    const std::size_t count = cli::top_count(matches.size(), 0.5);
    for (std::size_t k = 0; k < count; ++k) {
      const auto& m = matches[k];
      const svg::Color c = svg::palette(m.feature_b, n);
      const auto a = view.project(point_of(other.data, m.a));
      const auto b = v_rest.project(point_of(rest.data, m.b));
      if (k < 12) canvas.line(a[0], a[1], b[0], b[1], {0.2, 0.35, 0.85}, 1.2, 0.55);
      canvas.circle(a[0], a[1], 5, c);
      canvas.circle(b[0], b[1], 5, c);
    }
  }
  return canvas.save(dir + "/matches.svg");
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "demo_out";
  std::size_t features = 50;
  bm::Execution batch;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    std::size_t v = 0;
    if (arg == "-h" || arg == "--help") {
      std::fputs(usage, stdout);
      return 0;
    } else if ((arg == "-o" || arg == "--output") && a + 1 < argc) {
      dir = argv[++a];
    } else if (arg == "--features" && a + 1 < argc && cli::parse_size(argv[++a], v) && v >= 4) {
      features = v;
    } else if (arg == "--threads" && a + 1 < argc && cli::parse_size(argv[++a], v) && v <= 1024) {
      batch.threads = static_cast<unsigned>(v);
    } else {
      std::fprintf(stderr, "bilateral_demo: bad argument %s (see --help)\n", arg.c_str());
      return 2;
    }
  }
  if (std::system(("mkdir -p '" + dir + "'").c_str()) != 0) {
    std::fprintf(stderr, "bilateral_demo: cannot create %s\n", dir.c_str());
    return 1;
  }
  Timer total;
  Timer t;
  Shape rest{"original", figure::make(), {}, {}, {}, {}};
  Shape posed{"re-posed", figure::pose(rest.data, {-0.9, 0.6, 0.45, -0.35}), {}, {}, {}, {}};
  // The partial copy: the right arm (x < -0.3) and the upper right of the torso removed.
  std::vector<char> keep(rest.data.triangles.size() / 3, 1);
  for (std::size_t f = 0; f < keep.size(); ++f) {
    const auto c = partial::detail::face_centroid(rest.data, f);
    if (c[0] < -0.3 || (c[0] < -0.05 && c[1] > 1.2 && c[1] < 1.55)) keep[f] = 0;
  }
  partial::Partial cut = partial::keep_faces(rest.data, keep);
  Shape part{"partial", cut.mesh, cut.original_vertex, {}, {}, {}};
  const double make_ms = t.ms();
  std::printf(
      "bilateral_demo: figure of %zu faces, re-posed copy, partial copy with %.0f%% of the area "
      "removed (%.0f ms)\n",
      rest.data.triangles.size() / 3, 100 * cut.removed_area_fraction, make_ms);

  for (Shape* s : {&rest, &posed, &part}) {
    Timer step;
    auto mesh = cli::MeshD::build_strided(s->data.positions.data(), s->data.vertex_count(), 24,
                                          s->data.triangles.data(), s->data.triangles.size());
    if (!mesh) {
      std::fprintf(stderr, "bilateral_demo: %s: %s\n", s->name.c_str(),
                   mesh.status().message().c_str());
      return 1;
    }
    s->mesh = std::move(*mesh);
    auto fields = bm::farthest_point_fields(s->mesh, features, bm::SamplingOptions{}, batch);
    if (!fields) return 1;
    s->fields = std::move(*fields);
    const double sample_ms = step.ms();
    auto maps = bm::bilateral_maps(s->mesh, s->fields, bm::MapOptions::oriented(), nullptr, batch);
    if (!maps) return 1;
    s->maps = std::move(*maps);
    std::printf("  %-9s %5zu faces: %zu samples %6.0f ms, %zu oriented maps %6.0f ms\n",
                s->name.c_str(), s->mesh.face_count(), features, sample_ms, s->maps.map_count(),
                step.ms() - sample_ms);
  }

  // Error of a match: geodesic distance on the original from the matched vertex to the true
  // one, over sqrt(area). The figure is left-right symmetric, so flips are shown apart.
  const double sqrt_area = std::sqrt(static_cast<double>(rest.mesh.total_area()));
  std::vector<bm::Match<double, std::uint32_t>> results[2];
  for (int side = 0; side < 2; ++side) {
    const Shape& s = side == 0 ? posed : part;
    Timer step;
    auto matches = bm::vote_correspondence(s.maps, rest.maps, batch);
    if (!matches) return 1;
    results[side] = *matches;
    const std::size_t count = cli::top_count(matches->size(), 0.5);
    std::size_t within5 = 0, within10 = 0, flipped = 0;
    double sum = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const auto& m = (*matches)[k];
      const std::uint32_t truth = s.original.empty() ? m.a : s.original[m.a];
      const double error = rest.fields.distances(m.feature_b)[truth] / sqrt_area;
      const double* p = point_of(rest.data, truth);
      const std::uint32_t mirror = nearest_vertex(rest.data, {-p[0], p[1], p[2]});
      const double mirror_error = rest.fields.distances(m.feature_b)[mirror] / sqrt_area;
      sum += error;
      within5 += error <= 0.05;
      within10 += error <= 0.10;
      flipped += error > 0.10 && mirror_error <= 0.10;
    }
    std::printf(
        "  %-9s -> original: %zu matches, top %zu evaluated: %zu within error 0.05, %zu within "
        "0.10, %zu more are left-right flips;"
        " mean error %.3f (%.0f ms)\n",
        s.name.c_str(), matches->size(), count, within5, within10, flipped,
        count ? sum / static_cast<double>(count) : 0.0, step.ms());
  }

  // The dense map of the partial copy onto the re-posed copy (both a part
  // and a pose apart), from the matches that fit together.
  Timer dense_step;
  auto fitting = bm::consistent_correspondence(part.maps, part.fields, posed.maps, posed.fields,
                                               bm::ConsistentOptions{}, batch);
  if (!fitting) return 1;
  auto first = bm::dense_correspondence(part.mesh, posed.mesh, *fitting, bm::DenseOptions{}, batch);
  if (!first) return 1;
  const double first_ms = dense_step.ms();
  // Then refined as a whole (ZoomOut) in both shapes' Laplace-Beltrami bases, as match() does.
  Timer refine_step;
  auto basis_part = bm::laplacian_basis(part.mesh, bm::SpectralOptions{}, batch);
  auto basis_posed = bm::laplacian_basis(posed.mesh, bm::SpectralOptions{}, batch);
  if (!basis_part || !basis_posed) return 1;
  auto dense =
      bm::refine_dense(part.mesh, posed.mesh, *first, *basis_part, *basis_posed, {}, batch);
  if (!dense) return 1;
  bm::GeodesicSolver<double, std::uint32_t> solver(posed.mesh);
  std::size_t unmatched = 0;  // of the scored vertices, the same before and after refinement
  for (std::size_t v = 0; v < first->image.size(); v += 7)
    unmatched += first->image[v] == first->unmatched;
  auto dense_error = [&](const bm::DenseCorrespondence<double, std::uint32_t>& map) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t v = 0; v < map.image.size(); v += 7, ++count) {
      if (map.image[v] == map.unmatched) {
        sum += 1;
        continue;
      }
      if (!solver.run(part.original[v])) return -1.0;
      sum += solver.distance_id(map.image[v]) / sqrt_area;
    }
    return sum / static_cast<double>(count);
  };
  const double before = dense_error(*first), after = dense_error(*dense);
  if (before < 0 || after < 0) return 1;
  std::printf(
      "  partial   -> re-posed, dense: %zu landmarks, mean error %.3f over every 7th vertex "
      "(%zu unmatched count as 1), %.0f%% of the area turned over (%.0f ms); refined: %.3f "
      "(%.0f ms)\n",
      first->landmarks.size(), before, unmatched, 100 * first->turned_over, first_ms, after,
      refine_step.ms());

  Timer drawing;
  // One map between the left hand and the head, in both directions.
  std::size_t hand = 0, head = 0;
  for (std::size_t i = 0; i < rest.fields.size(); ++i) {
    const double* p = point_of(rest.data, rest.fields.sources[i]);
    const double* h = point_of(rest.data, rest.fields.sources[hand]);
    const double* t2 = point_of(rest.data, rest.fields.sources[head]);
    if (p[0] > h[0]) hand = i;
    if (p[1] > t2[1]) head = i;
  }
  if (!draw_map(rest, rest.fields.sources[hand], rest.fields.sources[head], dir) ||
      !draw_oriented_map(rest, rest.fields.sources[hand], rest.fields.sources[head], dir) ||
      !draw_matches(rest, posed, results[0], part, results[1], dir) ||
      !svg::draw_dense(dir + "/dense.svg", part.data, posed.data,
                       svg::dense_colors(part.data, posed.data, dense->image, dense->unmatched),
                       "Dense map of the partial copy (left) onto the re-posed copy (right, "
                       "coloured by position)")) {
    std::fprintf(stderr, "bilateral_demo: cannot write the pictures into %s\n", dir.c_str());
    return 1;
  }
  std::printf(
      "  pictures: %s/map.svg, %s/map.ply, %s/oriented.svg, %s/matches.svg, %s/dense.svg (%.0f "
      "ms)\n",
      dir.c_str(), dir.c_str(), dir.c_str(), dir.c_str(), dir.c_str(), drawing.ms());
  std::printf("bilateral_demo: done in %.1f s\n", total.ms() / 1000);
  return 0;
}
