// --------------------------------------------------------------------------------------------
// 16. Spectral refinement, definitions
// --------------------------------------------------------------------------------------------
// parts/16_refine_impl.hpp; the declarations: parts/16_refine.hpp

namespace detail {

inline Status check_refine_options(const RefineOptions& o) {
  if (o.first == 0 || o.last < o.first || o.step == 0) {
    return failure(Error::invalid_argument, "the spectral sizes must satisfy 1 <= first <= last ",
                   "and step >= 1, got first ", o.first, ", last ", o.last, ", step ", o.step);
  }
  if (Status status = check_non_negative("area_ratio", o.area_ratio); !status) return status;
  if (!(o.reach >= 0)) {  // +inf is allowed: no bound
    return failure(Error::invalid_argument, "reach must be >= 0 (or +inf), got ", o.reach);
  }
  if (static_cast<unsigned>(o.search) > 1) {
    return failure(Error::invalid_argument, "search is ", static_cast<unsigned>(o.search),
                   ", which is neither local nor exact");
  }
  return {};
}

// A basis is of its mesh, and whole.
template <class Scalar, class Index>
Status check_basis(const Mesh<Scalar, Index>& mesh, const SpectralBasis<Scalar, Index>& basis,
                   const char* shape) {
  if (basis.mesh_id != mesh.id() || basis.vertex_count != mesh.vertex_count()) {
    return failure(Error::invalid_argument, "the basis of ", shape,
                   " was computed on another mesh (mesh ", hex(basis.mesh_id), ", ",
                   basis.vertex_count, " vertices) than the one given (", mesh_name(mesh), ")");
  }
  if (basis.count == 0 || basis.values.size() != basis.count ||
      basis.vectors.size() != basis.count * basis.vertex_count ||
      basis.mass.size() != basis.vertex_count) {
    return failure(Error::invalid_argument, "the basis of ", shape, " is not whole: ", basis.count,
                   " pairs on ", basis.vertex_count, " vertices need as many values, ",
                   basis.count * basis.vertex_count, " vector entries and ", basis.vertex_count,
                   " masses; it has ", basis.values.size(), ", ", basis.vectors.size(), " and ",
                   basis.mass.size());
  }
  return {};
}

template <class Scalar, class Index>
Status check_dense_map(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                       const DenseCorrespondence<Scalar, Index>& map) {
  if (map.image.size() != mesh_a.vertex_count()) {
    return failure(Error::invalid_argument, "the dense map has ", map.image.size(),
                   " images for the ", mesh_a.vertex_count(), " vertices of A");
  }
  const std::size_t n = map.image.size();
  if (map.confidence.size() != n || map.face.size() != map.barycentric.size() ||
      (!map.face.empty() && map.face.size() != n)) {
    return failure(Error::invalid_argument, "the dense map is not whole: ", n, " images need as ",
                   "many confidences, and as many faces and weights or none; it has ",
                   map.confidence.size(), ", ", map.face.size(), " and ", map.barycentric.size());
  }
  if (!(std::isfinite(static_cast<double>(map.scale)) && map.scale >= 0)) {
    return failure(Error::invalid_argument, "the dense map's scale must be finite and >= 0 ",
                   "(0: unknown), got ", static_cast<double>(map.scale));
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (map.image[v] != map.unmatched && !mesh_b.contains(map.image[v])) {
      return failure(Error::index_out_of_range, "vertex ", v, " of A maps to vertex ", map.image[v],
                     ", but B has ", mesh_b.vertex_count(), " vertices");
    }
  }
  return {};
}

// A map A -> B and the bases it is read in: each basis of its mesh, the map whole and in range.
template <class Scalar, class Index>
Status check_map_and_bases(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                           const DenseCorrespondence<Scalar, Index>& map,
                           const SpectralBasis<Scalar, Index>& basis_a,
                           const SpectralBasis<Scalar, Index>& basis_b) {
  Status status = check_basis(mesh_a, basis_a, "A");
  if (status) status = check_basis(mesh_b, basis_b, "B");
  if (status) status = check_dense_map(mesh_a, mesh_b, map);
  return status;
}

// The functional map's spectral sizes in one iteration: k_A, and k_B = k_A / ratio.
struct SpectralSizes {
  std::size_t a = 0, b = 0;
};

// k_A at the start. A part's lowest eigenfunctions are shaped by its cut more than by the
// surface it shares with the whole, and a map started on them loses what the input had (a
// plane cut of 40% of a blob: 0.125 -> 0.16 from 8, 0.015 from 32). So the part's side starts
// at first / share eigenfunctions, share = its area over the whole's: A's when A is the part
// (r < 1), B's k_B = k_A / r when B is (r > 1).
inline std::size_t first_size(std::size_t first, double ratio) {
  const double start =
      ratio < 1 ? static_cast<double>(first) / ratio : static_cast<double>(first) * ratio * ratio;
  return static_cast<std::size_t>(std::lround(std::min(start, 1e6)));
}

// One spectral step of ZoomOut for the map `image` (internal ids, no_id: unmatched): C by
// least squares over the mapped vertices, then G = Phi_B C^T, row by row (n_B x k_A). With
// `flip` < k_B, B's eigenfunction `flip` counts with its sign turned (flipped_map).
class ZoomOutStep {
 public:
  template <class Scalar, class Index>
  ZoomOutStep(const SpectralBasis<Scalar, Index>& a, const SpectralBasis<Scalar, Index>& b)
      : phi_a_(a.vectors.data()),
        phi_b_(b.vectors.data()),
        mass_a_(a.mass.data()),
        count_a_(a.count),
        count_b_(b.count),
        na_(a.vertex_count),
        nb_(b.vertex_count) {}

  Status compute(const std::vector<Id>& image, SpectralSizes k, const Execution& execution,
                 std::size_t flip = npos);
  // |Phi_A[i] - G[j]|^2 over the first k_A coefficients.
  double cost(std::size_t i, std::size_t j) const {
    const double* x = phi_a_ + i * count_a_;
    const double* g = g_.data() + j * k_.a;
    double sum = 0;
    for (std::size_t c = 0; c < k_.a; ++c) sum += (x[c] - g[c]) * (x[c] - g[c]);
    return sum;
  }
  double norm(std::size_t i) const {
    const double* x = phi_a_ + i * count_a_;
    double sum = 0;
    for (std::size_t c = 0; c < k_.a; ++c) sum += x[c] * x[c];
    return sum;
  }
  const double* g_row(std::size_t j) const { return g_.data() + j * k_.a; }
  const double* a_row(std::size_t i) const { return phi_a_ + i * count_a_; }
  std::size_t size_a() const noexcept { return k_.a; }

 private:
  const double *phi_a_, *phi_b_, *mass_a_;
  std::size_t count_a_, count_b_, na_, nb_;
  SpectralSizes k_;
  std::vector<double> c_, g_;
};

inline Status ZoomOutStep::compute(const std::vector<Id>& image, SpectralSizes k,
                                   const Execution& execution, std::size_t flip) {
  k_ = k;
  // C in chunks of 1024 vertices, summed in chunk order: the same bits for any thread count.
  const std::size_t chunks = (na_ + 1023) / 1024, size = k.a * k.b;
  std::vector<double> partial(chunks * size, 0.0);
  Status status = parallel_for(chunks, quiet(execution), [&](unsigned, std::size_t chunk) {
    double* c = partial.data() + chunk * size;
    for (std::size_t i = 1024 * chunk; i < std::min(na_, 1024 * chunk + 1024); ++i) {
      if (image[i] == no_id) continue;
      const double* x = phi_a_ + i * count_a_;
      const double* y = phi_b_ + std::size_t{image[i]} * count_b_;
      for (std::size_t r = 0; r < k.a; ++r) {
        const double w = mass_a_[i] * x[r];
        for (std::size_t s = 0; s < k.b; ++s) c[r * k.b + s] += w * y[s];
      }
    }
  });
  if (!status) return status;
  // C transposed (k_B x k_A), so that each row of G is a sum of C's rows scaled by Phi_B[j]:
  // an update the compiler vectorises, where a dot product per entry is a serial reduction.
  c_.assign(size, 0.0);
  for (std::size_t chunk = 0; chunk < chunks; ++chunk)
    for (std::size_t r = 0; r < k.a; ++r)
      for (std::size_t s = 0; s < k.b; ++s) c_[s * k.a + r] += partial[chunk * size + r * k.b + s];
  if (flip < k.b)
    for (std::size_t r = 0; r < k.a; ++r) c_[flip * k.a + r] = -c_[flip * k.a + r];
  g_.assign(nb_ * k.a, 0.0);
  return parallel_for((nb_ + 1023) / 1024, quiet(execution), [&](unsigned, std::size_t chunk) {
    for (std::size_t j = 1024 * chunk; j < std::min(nb_, 1024 * chunk + 1024); ++j) {
      const double* y = phi_b_ + j * count_b_;
      double* g = g_.data() + j * k.a;
      for (std::size_t s = 0; s < k.b; ++s) {
        const double* row = c_.data() + s * k.a;
        const double ys = y[s];
        for (std::size_t r = 0; r < k.a; ++r) g[r] += row[r] * ys;
      }
    }
  });
}

// A map's images as B's internal (canonical) vertices, no_id where unmatched.
template <class Scalar, class Index>
std::vector<Id> internal_images(const Mesh<Scalar, Index>& mesh_b,
                                const DenseCorrespondence<Scalar, Index>& map) {
  std::vector<Id> image(map.image.size(), no_id);
  for (std::size_t v = 0; v < image.size(); ++v) {
    if (map.image[v] != map.unmatched)
      image[v] = static_cast<Id>(mesh_b.canonical_vertex(map.image[v]));
  }
  return image;
}

// The vertices of B within `reach` (a share of sqrt(area(B)); +inf: on the components of B the
// images reach) of the map's images.
template <class Scalar, class Index>
Result<std::vector<char>> within_reach(const Mesh<Scalar, Index>& mesh_b,
                                       const std::vector<Id>& image, double reach) {
  std::vector<char> hit(mesh_b.vertex_count(), 0);
  std::vector<Index> sources;
  for (const Id j : image) {
    if (j != no_id && !hit[j]) hit[j] = 1, sources.push_back(static_cast<Index>(j));
  }
  const Scalar bound =
      static_cast<Scalar>(reach * std::sqrt(static_cast<double>(mesh_b.total_area())));
  auto distance = geodesic_distances(mesh_b, sources, bound);
  if (!distance) return distance.status();
  for (std::size_t j = 0; j < hit.size(); ++j)
    hit[j] = (*distance)[j] <= bound && std::isfinite((*distance)[j]);
  return hit;
}

// Every mapped vertex of A to its nearest row of G among the vertices of B `allowed`: by
// walks from its current image, or by all of them. With `seed_stride` > 0 a walk starts instead
// from the nearest among every seed_stride-th vertex of B (flipped_map: its images lie across the
// body from the current ones, and a walk from those stops in the first valley).
template <class Scalar, class Index>
Status nearest_rows(const Mesh<Scalar, Index>& mesh_b, const ZoomOutStep& step, Search search,
                    const std::vector<char>& allowed, std::vector<Id>& image,
                    const Execution& execution, std::size_t seed_stride = 0) {
  const std::size_t na = image.size(), nb = mesh_b.vertex_count();
  return parallel_for((na + 255) / 256, quiet(execution), [&](unsigned, std::size_t block) {
    for (std::size_t i = 256 * block; i < std::min(na, 256 * block + 256); ++i) {
      if (image[i] == no_id) continue;
      auto cost = [&](std::size_t j) { return allowed[j] ? step.cost(i, j) : infinity<double>(); };
      if (search == Search::local) {
        double best = infinity<double>();
        for (std::size_t j = 0; seed_stride > 0 && j < nb; j += seed_stride) {
          const double c = cost(j);
          if (c < best) best = c, image[i] = static_cast<Id>(j);
        }
        image[i] = descend(mesh_b, image[i], cost, best);
        continue;
      }
      double best = infinity<double>();
      for (std::size_t j = 0; j < nb; ++j) {
        if (!allowed[j]) continue;  // also every vertex in no face
        const double c = cost(j);
        if (c < best) best = c, image[i] = static_cast<Id>(j);
      }
    }
  });
}

// The refined map in the caller's terms: images, confidences, and surface points (of the
// faces around each image, the point whose interpolated G rows are nearest to Phi_A[i]).
template <class Scalar, class Index>
void refined_result(const Mesh<Scalar, Index>& mesh_b, const ZoomOutStep& step,
                    const std::vector<Id>& image, DenseCorrespondence<Scalar, Index>& out) {
  using Out = DenseCorrespondence<Scalar, Index>;
  const bool surface = !out.face.empty();
  const std::size_t k = step.size_a();
  std::vector<double> y(3 * k), x(k);
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image[i] == no_id) continue;
    out.image[i] = static_cast<Index>(image[i]);
    const double norm = std::sqrt(step.norm(i));
    const double residual = norm > 0 ? std::sqrt(step.cost(i, image[i])) / norm : 1.0;
    out.confidence[i] = static_cast<Scalar>(std::max(0.0, 1 - residual));
    if (!surface) continue;
    std::copy(step.a_row(i), step.a_row(i) + k, x.begin());
    double best = infinity<double>();
    for (const Id* f = mesh_b.faces_begin(image[i]); f != mesh_b.faces_end(image[i]); ++f) {
      for (int c = 0; c < 3; ++c) {
        const double* g = step.g_row(mesh_b.corner(*f, c));
        std::copy(g, g + k,
                  y.begin() + static_cast<std::ptrdiff_t>(c) * static_cast<std::ptrdiff_t>(k));
      }
      const auto [w, d] =
          nearest_on_triangle(x.data(), y.data(), y.data() + k, y.data() + 2 * k, k);
      if (d < best) {
        best = d;
        const bool turned = mesh_b.face_turned(*f);
        out.face[i] = mesh_b.input_face(*f);
        out.barycentric[i] = {static_cast<Scalar>(w[0]), static_cast<Scalar>(w[turned ? 2 : 1]),
                              static_cast<Scalar>(w[turned ? 1 : 2])};
      }
    }
    if (!(best < infinity<double>())) out.face[i] = Out::no_face;
  }
}

// The map turned by a sign of B's spectrum (MatchOptions::spectral_flips): its C at `size`
// eigenfunctions on both shapes with B's eigenfunction `flip` negated, and every mapped vertex of A
// moved to its nearest row of Phi_B C^T on the components of B the map reaches, by a walk from
// the nearest among every flip_stride-th of those vertices (nearest_rows). Images only (the
// refinement that follows places the surface points). A body turned half around keeps every
// eigenfunction of the lowest few but one, whose sign it turns (on SCAPE's two half-turned pairs
// the fourth, docs/evaluation.md, study 28).
inline constexpr std::size_t flip_stride = 8;

template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> flipped_map(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const DenseCorrespondence<Scalar, Index>& map, const SpectralBasis<Scalar, Index>& basis_a,
    const SpectralBasis<Scalar, Index>& basis_b, std::size_t size, std::size_t flip,
    const Execution& execution) {
  std::vector<Id> image = internal_images(mesh_b, map);
  auto allowed = within_reach(mesh_b, image, infinity<double>());
  if (!allowed) return allowed.status();
  ZoomOutStep step(basis_a, basis_b);
  Status status = step.compute(image, {size, size}, execution, flip);
  if (status)
    status = nearest_rows(mesh_b, step, Search::local, *allowed, image, execution, flip_stride);
  if (!status) return status;
  DenseCorrespondence<Scalar, Index> out = map;
  for (std::size_t v = 0; v < image.size(); ++v)
    if (image[v] != no_id) out.image[v] = static_cast<Index>(image[v]);
  for (const auto& [vertex, canonical] : mesh_a.welded()) out.image[vertex] = out.image[canonical];
  return out;
}

// r = scaled_share at the map's scale.
template <class Scalar, class Index>
double scaled_area_ratio(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                         const DenseCorrespondence<Scalar, Index>& map) {
  return scaled_share(mesh_a, mesh_b, static_cast<double>(map.scale));
}

// The ratio refine_dense and match()'s choice of a partial pair's rival work with: `given`
// when above 0, else the map's scaled_area_ratio; clamped, since past a million to one no
// basis of either shape resolves the other.
template <class Scalar, class Index>
double area_ratio_of(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                     const DenseCorrespondence<Scalar, Index>& map, double given) {
  return std::clamp(given > 0 ? given : scaled_area_ratio(mesh_a, mesh_b, map), 1e-6, 1e6);
}

}  // namespace detail

template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> refine_dense(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const DenseCorrespondence<Scalar, Index>& map, const SpectralBasis<Scalar, Index>& basis_a,
    const SpectralBasis<Scalar, Index>& basis_b, const RefineOptions& options,
    const Execution& execution) {
  Status status = detail::check_mesh(mesh_a, "mesh A");
  if (status) status = detail::check_mesh(mesh_b, "mesh B");
  if (status) status = detail::check_refine_options(options);
  if (status) status = detail::check_map_and_bases(mesh_a, mesh_b, map, basis_a, basis_b);
  if (!status) return status;
  const double ratio = detail::area_ratio_of(mesh_a, mesh_b, map, options.area_ratio);
  std::vector<Id> image = detail::internal_images(mesh_b, map);
  auto allowed = detail::within_reach(mesh_b, image, options.reach);
  if (!allowed) return allowed.status();
  detail::ZoomOutStep step(basis_a, basis_b);
  // The sizes stop where B's basis does: k_B = k_A / r must stay within it.
  const double b_cap =
      std::min(static_cast<double>(basis_b.count) * ratio, static_cast<double>(basis_a.count));
  const std::size_t last = std::max<std::size_t>(
      1, std::min({options.last, basis_a.count, static_cast<std::size_t>(b_cap)}));
  const std::size_t first = std::min(detail::first_size(options.first, ratio), last);
  const std::size_t steps = (last - first) / options.step + 1;
  for (std::size_t s = 0; s < steps; ++s) {
    detail::SpectralSizes k;
    k.a = first + s * options.step;
    k.b = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(
               std::min(static_cast<double>(k.a) / ratio, static_cast<double>(basis_b.count)))));
    status = step.compute(image, k, execution);
    if (status)
      status = detail::nearest_rows(mesh_b, step, options.search, *allowed, image, execution);
    if (!status) return status;
    if (execution.progress && !execution.progress(s + 1, steps)) return detail::cancelled();
  }
  DenseCorrespondence<Scalar, Index> out = map;
  detail::refined_result(mesh_b, step, image, out);
  for (const auto& [vertex, canonical] : mesh_a.welded()) {
    out.image[vertex] = out.image[canonical];
    out.confidence[vertex] = out.confidence[canonical];
  }
  return out;
}

namespace detail {

// Every vertex's wave kernel signature at `energies` log-spaced energies e_t over the basis's
// own spectrum, log lambda_2 to log lambda_k (the first eigenvalue, 0, carries no shape), with
// the spread sigma = 7 (high - low) / E of Aubry et al., each row normalised to sum 1
// (vertex_count x energies, row by row; a row stays 0 where the vertex has no signature).
template <class Scalar, class Index>
std::vector<double> wave_kernel_signatures(const SpectralBasis<Scalar, Index>& basis,
                                           std::size_t energies) {
  const std::size_t k = basis.count, n = basis.vertex_count;
  std::vector<double> out(n * energies, 0.0);
  if (k < 3) return out;
  std::vector<double> log_value(k, 0.0);
  for (std::size_t i = 1; i < k; ++i) log_value[i] = std::log(std::max(basis.values[i], 1e-12));
  const double low = log_value[1], high = std::max(log_value[k - 1], low + 1e-9);
  const double sigma = 7 * (high - low) / static_cast<double>(energies);
  // The filters g_t(lambda_i), each column normalised to sum 1 over i.
  std::vector<double> filter((k - 1) * energies);
  for (std::size_t t = 0; t < energies; ++t) {
    const double e = low + (high - low) * static_cast<double>(t) /
                               static_cast<double>(std::max<std::size_t>(1, energies - 1));
    double sum = 0;
    for (std::size_t i = 1; i < k; ++i) {
      const double x = (e - log_value[i]) / sigma;
      sum += filter[(i - 1) * energies + t] = std::exp(-0.5 * x * x);
    }
    for (std::size_t i = 1; i < k && sum > 0; ++i) filter[(i - 1) * energies + t] /= sum;
  }
  for (std::size_t v = 0; v < n; ++v) {
    double* row = out.data() + v * energies;
    for (std::size_t i = 1; i < k; ++i) {
      const double phi = basis.row(v)[i];
      for (std::size_t t = 0; t < energies; ++t)
        row[t] += phi * phi * filter[(i - 1) * energies + t];
    }
    double total = 0;
    for (std::size_t t = 0; t < energies; ++t) total += row[t];
    for (std::size_t t = 0; t < energies && total > 0; ++t) row[t] /= total;
  }
  return out;
}

// The mean over A's mapped vertices, weighted by their mass, of the L1 distance between
// signature rows (`energies` each) of a vertex and of its image; 2 with none.
template <class Scalar, class Index>
double signature_gap(const DenseCorrespondence<Scalar, Index>& map, const std::vector<double>& mass,
                     const std::vector<double>& wa, const std::vector<double>& wb,
                     std::size_t energies) {
  double sum = 0, total = 0;
  for (std::size_t v = 0; v < map.image.size(); ++v) {
    if (map.image[v] == map.unmatched) continue;
    const double* x = wa.data() + v * energies;
    const double* y = wb.data() + std::size_t{map.image[v]} * energies;
    double d = 0;
    for (std::size_t t = 0; t < energies; ++t) d += std::abs(x[t] - y[t]);
    sum += mass[v] * d;
    total += mass[v];
  }
  return total > 0 ? sum / total : 2.0;
}

// A vertex field and the mass each vertex counts with.
struct VertexField {
  std::vector<double> value, mass;
};

// Every vertex's signed mean curvature H, in units of 1 / sqrt(area) (a sphere's is sqrt(4 pi)
// at any size): H n = L x / (2 m), L the cotangent stiffness, m the lumped
// mass (the basis's operator; Meyer et al. 2003 take Voronoi areas, which are closer at a vertex
// of other than six neighbours: an icosphere's five-neighbour vertices come out 14% high) and
// n the vertex normal, so H > 0 where the surface bulges the way its faces face. Clamped to
// +-200: a sliver's estimate is noise. Then smoothed over about
// `radius` sqrt(area): each pass moves every value halfway to the mass-weighted mean of its
// neighbours', (radius / mean edge)^2 passes, at most 4,096 (a radius of about 0.1 at a million
// vertices; edges finer than that are smoothed over less, and no mesh makes the work unbounded).
// The mass is the lumped mass (area 1), 0 for a vertex in no face (whose H is 0) or on the
// boundary (whose H is the rim's, not the surface's).
template <class Scalar, class Index>
VertexField smoothed_mean_curvature(const Mesh<Scalar, Index>& mesh, double radius) {
  const Operator op = cotangent_operator(mesh);
  const std::size_t n = op.size();
  const double unit = static_cast<double>(mesh.unit());
  const double to_unit =
      unit / std::sqrt(static_cast<double>(mesh.total_area()));  // frame -> area 1
  std::vector<Vec3> x(n), lx(n, Vec3{0, 0, 0});
  for (std::size_t r = 0; r < n; ++r) {
    x[r] = frame_point(mesh, op.vertex_of_row[r]);
    for (double& c : x[r]) c *= to_unit;
  }
  for (std::size_t e = 0; e < op.at.size(); ++e) {
    const auto [i, j] = op.at[e];
    for (std::size_t c = 0; c < 3; ++c) {
      lx[i][c] += op.value[e] * x[j][c];
      if (i != j) lx[j][c] += op.value[e] * x[i][c];
    }
  }
  std::vector<double> h(n, 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    if (!(op.mass[r] > 0)) continue;
    const Vec3 normal = unit_normal(mesh, op.vertex_of_row[r]);  // 0 where there is none
    const double along = lx[r][0] * normal[0] + lx[r][1] * normal[1] + lx[r][2] * normal[2];
    h[r] = std::clamp(along / (2 * op.mass[r]), -200.0, 200.0);
  }
  std::vector<std::size_t> start;
  std::vector<Id> neighbour;
  row_graph(op, start, neighbour);
  double edges = 0;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t k = start[r]; k < start[r + 1]; ++k) {
      const Vec3& y = x[neighbour[k]];
      edges += std::sqrt((x[r][0] - y[0]) * (x[r][0] - y[0]) + (x[r][1] - y[1]) * (x[r][1] - y[1]) +
                         (x[r][2] - y[2]) * (x[r][2] - y[2]));
    }
  }
  const double mean_edge = start[n] > 0 ? edges / static_cast<double>(start[n]) : 0;
  const double wanted = mean_edge > 0 ? std::pow(radius / mean_edge, 2) : 0;
  const auto passes = static_cast<std::size_t>(std::lround(std::min(wanted, 4096.0)));
  std::vector<double> next(n);
  for (std::size_t pass = 0; pass < passes; ++pass) {
    for (std::size_t r = 0; r < n; ++r) {
      double sum = 0, weight = 0;
      for (std::size_t k = start[r]; k < start[r + 1]; ++k)
        sum += op.mass[neighbour[k]] * h[neighbour[k]], weight += op.mass[neighbour[k]];
      next[r] = weight > 0 ? 0.5 * h[r] + 0.5 * sum / weight : h[r];
    }
    h.swap(next);
  }
  VertexField out{std::vector<double>(mesh.vertex_count(), 0.0),
                  std::vector<double>(mesh.vertex_count(), 0.0)};
  for (std::size_t r = 0; r < n; ++r) {
    out.value[op.vertex_of_row[r]] = h[r];
    out.mass[op.vertex_of_row[r]] = op.mass[r];
  }
  for (const Id v : boundary_vertices(mesh)) out.mass[v] = 0;
  for (const auto& [vertex, canonical] : mesh.welded()) out.value[vertex] = out.value[canonical];
  return out;
}

// Near a part's boundary its curvature is not the whole's: the smoothing there averages over
// one side only (the surface beyond the rim is missing), so H_A differs from H_B under the
// right map, by enough to favour a wrong one (a cut SCAPE body kept half turned, 0.735 ->
// 0.147: study 18 of docs/evaluation.md, where one radius did as well as two on SCAPE and
// better on TOSCA). curvature_distance leaves out A's vertices within rim_margin smoothing
// radii of its boundary, by the edge graph's distance, unless that leaves less than rim_keep
// of A's mass (a narrow part: a strip, a small cap), where it keeps them.
inline constexpr double rim_margin = 1;
inline constexpr double rim_keep = 0.25;

// Sets to 0 the mass of A's vertices within `reach` (in the mesh's lengths) of its boundary,
// as above.
template <class Scalar, class Index>
void leave_out_rim(const Mesh<Scalar, Index>& mesh, double reach, VertexField& field) {
  const std::vector<Id> rim = boundary_vertices(mesh);
  if (rim.empty()) return;
  GeodesicSolver<Scalar, Index> solver(mesh);
  solver.run_ids(rim.data(), rim.size(), static_cast<Scalar>(reach));
  double all = 0, near = 0;
  for (const double m : field.mass) all += m;
  for (const Id v : solver.settled()) near += field.mass[v];
  if (all - near < rim_keep * all) return;
  for (const Id v : solver.settled()) field.mass[v] = 0;
}

// curvature_distance for every map of one pair: both shapes' curvatures at A's share r of B's
// area, computed once. A's curvature is in B's units (divided by sqrt(r)) and smoothed over
// the same surface distance as B's (radius / sqrt(r) of A's own); its rim is left out.
template <class Scalar, class Index>
struct CurvatureScore {
  CurvatureScore() = default;
  CurvatureScore(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b, double r,
                 double radius)
      : a(smoothed_mean_curvature(mesh_a, radius / std::sqrt(r))),
        hb(smoothed_mean_curvature(mesh_b, radius).value) {
    const double to_b = 1 / std::sqrt(r);
    for (double& h : a.value) h *= to_b;
    const double smoothing = radius * std::sqrt(static_cast<double>(mesh_a.total_area()) / r);
    leave_out_rim(mesh_a, rim_margin * smoothing, a);
  }
  double operator()(const DenseCorrespondence<Scalar, Index>& map) const {
    double sum = 0, total = 0;
    for (std::size_t v = 0; v < map.image.size(); ++v) {
      if (map.image[v] == map.unmatched || !(a.mass[v] > 0)) continue;
      sum += a.mass[v] * std::abs(a.value[v] - hb[map.image[v]]);
      total += a.mass[v];
    }
    return total > 0 ? sum / total : infinity<double>();
  }
  VertexField a;           // A's curvature in B's units, and its mass (0: not counted)
  std::vector<double> hb;  // B's curvature
};

}  // namespace detail

template <class Scalar, class Index>
Result<double> signature_distance(const Mesh<Scalar, Index>& mesh_a,
                                  const Mesh<Scalar, Index>& mesh_b,
                                  const DenseCorrespondence<Scalar, Index>& map,
                                  const SpectralBasis<Scalar, Index>& basis_a,
                                  const SpectralBasis<Scalar, Index>& basis_b,
                                  std::size_t energies) {
  Status status = detail::check_mesh(mesh_a, "mesh A");
  if (status) status = detail::check_mesh(mesh_b, "mesh B");
  if (status) status = detail::check_map_and_bases(mesh_a, mesh_b, map, basis_a, basis_b);
  if (status && (energies < 2 || energies > 1000)) {
    status = detail::failure(Error::invalid_argument, "energies must be between 2 and 1000, got ",
                             energies);
  }
  if (!status) return status;
  const std::vector<double> wa = detail::wave_kernel_signatures(basis_a, energies);
  const std::vector<double> wb = detail::wave_kernel_signatures(basis_b, energies);
  return detail::signature_gap(map, basis_a.mass, wa, wb, energies);
}

template <class Scalar, class Index>
Result<double> curvature_distance(const Mesh<Scalar, Index>& mesh_a,
                                  const Mesh<Scalar, Index>& mesh_b,
                                  const DenseCorrespondence<Scalar, Index>& map, double radius,
                                  double area_ratio) {
  Status status = detail::check_mesh(mesh_a, "mesh A");
  if (status) status = detail::check_mesh(mesh_b, "mesh B");
  if (status) status = detail::check_dense_map(mesh_a, mesh_b, map);
  if (status && !(radius > 0 && radius <= 0.1)) {
    status = detail::failure(Error::invalid_argument, "radius must be in (0, 0.1], got ", radius);
  }
  if (status) status = detail::check_non_negative("area_ratio", area_ratio);
  if (!status) return status;
  const double r = detail::area_ratio_of(mesh_a, mesh_b, map, area_ratio);
  return detail::CurvatureScore<Scalar, Index>(mesh_a, mesh_b, r, radius)(map);
}
