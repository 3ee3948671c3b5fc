// --------------------------------------------------------------------------------------------
// 17. One call, definitions
// --------------------------------------------------------------------------------------------
// parts/17_match_impl.hpp; the declarations: parts/17_match.hpp

namespace detail {

// match()'s progress scale: each shape's samples and maps 2,000, the sparse matching 1,000,
// the dense map 5,000 (on proxies: 1,000 of it the proxies' map), of which the refinement
// takes 2,000 when asked.
inline constexpr std::size_t match_total = 10000;

// The error of one shape's stage, naming the shape.
inline Status about(const Status& status, const char* shape) {
  return Status(status.code(), std::string(shape) + ": " + status.message());
}

// One shape's samples and their maps, on [begin, begin + 2000) of match()'s scale.
template <class Scalar, class Index>
struct Described {
  GeodesicFields<Scalar, Index> fields;
  MapSet<Scalar, Index> maps;
};

template <class Scalar, class Index>
Result<Described<Scalar, Index>> describe_shape(const Mesh<Scalar, Index>& mesh,
                                                const MatchOptions& options, std::size_t begin,
                                                const char* shape) {
  const Execution& execution = options.execution;
  auto fields = farthest_point_fields(mesh, options.samples, options.sampling,
                                      phase_of(execution, begin, begin + 500, match_total));
  if (!fields) return about(fields.status(), shape);
  auto maps = bilateral_maps(mesh, *fields, options.maps, nullptr,
                             phase_of(execution, begin + 500, begin + 2000, match_total));
  if (!maps) return about(maps.status(), shape);
  return Described<Scalar, Index>{std::move(*fields), std::move(*maps)};
}

// The share of A's area on faces whose three corners the dense map maps.
template <class Scalar, class Index>
Scalar dense_coverage(const Mesh<Scalar, Index>& a, const DenseCorrespondence<Scalar, Index>& map) {
  double covered = 0, total = 0;
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    const double area = static_cast<double>(a.face_area(f));
    total += area;
    bool mapped = true;
    for (int k = 0; k < 3; ++k) mapped = mapped && map.image[a.corner(f, k)] != map.unmatched;
    if (mapped) covered += area;
  }
  return static_cast<Scalar>(total > 0 ? covered / total : 0);
}

// The share of A's area on faces whose nearest sample (by the fields' face distances) was
// matched.
template <class Scalar, class Index>
Scalar sparse_coverage(const Mesh<Scalar, Index>& a, const GeodesicFields<Scalar, Index>& fields,
                       const Matches<Scalar, Index>& matches) {
  std::vector<char> matched(fields.size(), 0);
  for (const auto& m : matches) matched[m.feature_a] = 1;
  double covered = 0, total = 0;
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    const double area = static_cast<double>(a.face_area(f));
    total += area;
    std::size_t nearest = npos;
    Scalar least = infinity<Scalar>();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields.face_distances(i)[f] < least) least = fields.face_distances(i)[f], nearest = i;
    }
    if (nearest != npos && matched[nearest]) covered += area;
  }
  return static_cast<Scalar>(total > 0 ? covered / total : 0);
}

inline Status check_match_options(const MatchOptions& options) {
  if (options.samples < 2) {
    return failure(Error::invalid_argument, "samples must be at least 2 (a bilateral map has two ",
                   "points), got ", options.samples);
  }
  if (!options.refine) return {};
  if (Status status = check_spectral_options(options.spectral); !status) return status;
  return check_refine_options(options.refine_options);
}

// `map` refined in both shapes' bases (one shape per thread), on [begin, begin + 2000) of
// match()'s scale. Where a shape has no basis, `refined` stays false and the map as it is.
template <class Scalar, class Index>
Status refine_stage(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                    const MatchOptions& options, std::size_t begin,
                    DenseCorrespondence<Scalar, Index>& map, bool& refined) {
  const Mesh<Scalar, Index>* mesh[2] = {&a, &b};
  std::vector<Result<SpectralBasis<Scalar, Index>>> basis(
      2, Status(Error::invalid_argument, "not computed"));
  Status status = parallel_for(2, phase_of(options.execution, begin, begin + 1500, match_total),
                               [&](unsigned, std::size_t s) {
                                 basis[s] =
                                     laplacian_basis(*mesh[s], options.spectral, Execution{});
                               });
  if (!status) return status;
  refined = false;
  if (!basis[0] || !basis[1]) return {};
  auto better = refine_dense(a, b, map, *basis[0], *basis[1], options.refine_options,
                             phase_of(options.execution, begin + 1500, begin + 2000, match_total));
  if (!better) return better.status();
  map = std::move(*better);
  refined = true;
  return {};
}

// The sparse stage on the meshes given (the shapes or their proxies): both described, then
// consistent correspondence, on [0, 5000) of match()'s scale. `described_a` keeps A's samples.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> sparse_stage(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const MatchOptions& options,
                                            Described<Scalar, Index>& described_a) {
  auto da = describe_shape(a, options, 0, "mesh A");
  if (!da) return da.status();
  auto db = describe_shape(b, options, 2000, "mesh B");
  if (!db) return db.status();
  described_a = std::move(*da);
  return consistent_correspondence(described_a.maps, described_a.fields, db->maps, db->fields,
                                   options.consistent,
                                   phase_of(options.execution, 4000, 5000, match_total));
}

// The proxies' matches for the full dense map: with `refine`, each match's image on B moved
// to that of the proxies' refined dense map (on [5000, 8000) of match()'s scale); else as
// they are.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> refined_landmarks(const Mesh<Scalar, Index>& a,
                                                 const Mesh<Scalar, Index>& b,
                                                 Matches<Scalar, Index> matches,
                                                 const MatchOptions& options, bool& refined) {
  if (!options.refine) return matches;
  auto map = dense_correspondence(a, b, matches, options.dense_options,
                                  phase_of(options.execution, 5000, 6000, match_total));
  if (!map) return map.status();
  Status status = refine_stage(a, b, options, 6000, *map, refined);
  if (!status) return status;
  for (auto& m : matches) {
    if (map->image[m.a] != map->unmatched) m.b = map->image[m.a];
  }
  return matches;
}

// The correspondence from its parts: the flag (see Correspondence::low_confidence) from A's
// `samples`, and the last progress report.
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> finish_match(Correspondence<Scalar, Index> out,
                                                   std::size_t samples,
                                                   const MatchOptions& options) {
  double distance = 0;
  for (const auto& m : out.matches) distance += static_cast<double>(m.distance);
  const double matched = static_cast<double>(out.matches.size());
  const bool few = matched < min_matched_share * static_cast<double>(samples);
  const bool apart = matched > 0 && distance / matched > max_match_distance;
  out.low_confidence = out.coverage < static_cast<Scalar>(low_coverage) || (few && apart) ||
                       (options.dense && out.dense.low_confidence);
  const Execution& execution = options.execution;
  if (execution.progress && !execution.progress(match_total, match_total)) return cancelled();
  return out;
}

}  // namespace detail

template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const MatchOptions& options) {
  Status status = detail::check_mesh(a, "mesh A");
  if (status) status = detail::check_mesh(b, "mesh B");
  if (status) status = detail::check_match_options(options);
  if (!status) return status;
  detail::Described<Scalar, Index> described_a;
  auto matches = detail::sparse_stage(a, b, options, described_a);
  if (!matches) return matches.status();
  Correspondence<Scalar, Index> out;
  out.matches = std::move(*matches);
  if (options.dense) {
    const std::size_t end = options.refine ? 8000 : detail::match_total;
    auto dense =
        dense_correspondence(a, b, out.matches, options.dense_options,
                             detail::phase_of(options.execution, 5000, end, detail::match_total));
    if (!dense) return dense.status();
    out.dense = std::move(*dense);
    if (options.refine) status = detail::refine_stage(a, b, options, 8000, out.dense, out.refined);
    if (!status) return status;
    out.coverage = detail::dense_coverage(a, out.dense);
  } else {
    out.coverage = detail::sparse_coverage(a, described_a.fields, out.matches);
  }
  return detail::finish_match(std::move(out), described_a.fields.size(), options);
}

template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const MatchOptions& options) {
  Status status = detail::check_mesh(a, "mesh A");
  if (status) status = detail::check_mesh(b, "mesh B");
  if (status) status = detail::check_proxy(proxy_a, "A");
  if (status) status = detail::check_proxy(proxy_b, "B");
  if (status) status = detail::check_match_options(options);
  if (!status) return status;
  detail::Described<Scalar, Index> described_a;
  auto coarse = detail::sparse_stage(proxy_a.mesh, proxy_b.mesh, options, described_a);
  if (!coarse) return coarse.status();
  auto lifted = lift_matches(*coarse, proxy_a, a, proxy_b, b);
  if (!lifted) return lifted.status();
  Correspondence<Scalar, Index> out;
  out.matches = std::move(*lifted);
  if (!options.dense) {
    out.coverage = detail::sparse_coverage(proxy_a.mesh, described_a.fields, *coarse);
    return detail::finish_match(std::move(out), described_a.fields.size(), options);
  }
  auto landmarks =
      detail::refined_landmarks(proxy_a.mesh, proxy_b.mesh, *coarse, options, out.refined);
  if (!landmarks) return landmarks.status();
  auto dense =
      dense_correspondence(a, b, proxy_a, proxy_b, *landmarks, options.dense_options,
                           detail::phase_of(options.execution, options.refine ? 8000 : 5000,
                                            detail::match_total, detail::match_total));
  if (!dense) return dense.status();
  out.dense = std::move(*dense);
  out.coverage = detail::dense_coverage(a, out.dense);
  return detail::finish_match(std::move(out), described_a.fields.size(), options);
}
