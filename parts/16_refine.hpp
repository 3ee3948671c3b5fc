// ============================================================================================
// 16. Spectral refinement of the dense map (ZoomOut)
// ============================================================================================
// parts/16_refine.hpp; the definitions: parts/16_refine_impl.hpp
//
// Beyond the paper: the dense map of section 14 places each vertex by its distances to a few
// landmarks, so it is as good as they are near it and no better. ZoomOut (Melzi, Ren, Rodola,
// Sharma, Wonka, Ovsjanikov 2019) refines the map as a whole, in the Laplace-Beltrami bases of
// the two shapes (section 15), growing the spectral size from `first` to `last`:
//   C = Phi_A+ Phi_B[T]            (k_A x k_B: the map as a functional map, by least squares
//                                   over the vertices T maps; Phi_A+ = Phi_A^T M_A)
//   T(i) = argmin_j | Phi_A[i] - (Phi_B C^T)[j] |   for every vertex i that T maps
// (the conversion that gave 0.027 on a human pair where the other, nearest Phi_B[j] to
// (Phi_A C)[i], gave 0.050). When A is a part of B, or B of A, their bases do not span the
// same surface: B gets k_B = k_A / r eigenfunctions for A's k_A, r = s^2 area(A) / area(B)
// with s the map's scale (Rodola et al. 2017: a part's spectrum is the whole's, thinned by its
// share of the area). The nearest row is found by a walk on B's graph from the current image,
// downhill (Search::local, near-linear), or among every vertex of B (Search::exact, the
// reference). Vertices the map leaves unmatched stay unmatched.

struct RefineOptions {
  std::size_t first = 20;  // eigenfunctions of A at the start
  std::size_t last = 100;  // at the end (at most A's basis)
  std::size_t step = 4;    // added per iteration
  // r = the area of A over the area of its image on B (0: s^2 area(A) / area(B), s the map's
  // scale); B gets k_A / r eigenfunctions, at most its basis.
  double area_ratio = 0;
  // The refined images stay within this geodesic distance, as a share of sqrt(area(B)), of
  // the input's images: where A covers a part of B, the rows of Phi_B C^T outside that part
  // mean nothing, and without a bound the images of a part drift out to them. +inf: no bound
  // (the images stay on the components of B the input's reach).
  double reach = 0.05;
  Search search = Search::local;
};

// The map refined: image, confidence (1 - the spectral residual |Phi_A[i] - (Phi_B C^T)[T(i)]|
// over |Phi_A[i]|, in [0, 1]) and, when the map had them, surface points; the rest is the
// input's. basis_a and basis_b are of mesh_a and mesh_b (refused otherwise, by name).
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> refine_dense(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const DenseCorrespondence<Scalar, Index>& map, const SpectralBasis<Scalar, Index>& basis_a,
    const SpectralBasis<Scalar, Index>& basis_b, const RefineOptions& options = {},
    const Execution& execution = {});

// How well a dense map keeps the shapes' wave kernel signatures (Aubry, Schlickewei and Cremers
// 2011): the mean over A's mapped vertices, weighted by their mass, of the L1 distance between
// the WKS of a vertex and that of its image, each signature at `energies` log-spaced energies
// of its own basis's spectrum (from its second eigenvalue to its last) and normalised to sum
// 1. 0: the same everywhere; a map of a shape onto itself that is right scores near 0, one that
// turns the body half around (which no orientation test sees) scores higher. Comparable
// between maps of the same pair of shapes and bases, not between pairs. No mapped vertex: 2.
template <class Scalar, class Index>
Result<double> signature_distance(const Mesh<Scalar, Index>& mesh_a,
                                  const Mesh<Scalar, Index>& mesh_b,
                                  const DenseCorrespondence<Scalar, Index>& map,
                                  const SpectralBasis<Scalar, Index>& basis_a,
                                  const SpectralBasis<Scalar, Index>& basis_b,
                                  std::size_t energies = 60);

// How well a dense map keeps the shapes' signed mean curvature: the mean over A's mapped
// vertices away from its boundary (more than a smoothing radius, unless that leaves less than
// a quarter of A: then those off it), weighted by their mass, of |H_A(v) - H_B(T(v))|. Each H
// is the mean curvature (positive where the surface bulges the way its faces face; outward once the
// mesh is built), smoothed over about `radius` sqrt(area(B)) and in units of 1 / sqrt(area(B)),
// A's lengths taken at `area_ratio` r = its area over its image's (0: s^2 area(A) / area(B), s
// the map's scale, as refine_dense takes it). Where signature_distance cannot see it, this
// can: a human body turned half around is an isometry of itself to within what the maps
// resolve (the geodesic distortion of the half-turned maps of every 4th SCAPE pair is no
// higher than the right ones'), but the face, the feet, the knees and the hands are not shaped
// alike front and back. Comparable between maps of the same pair of shapes, not between pairs.
// Costs O(n min(4096, (radius / mean edge)^2)) per shape; radius in (0, 0.1]. No mapped vertex:
// +inf.
template <class Scalar, class Index>
Result<double> curvature_distance(const Mesh<Scalar, Index>& mesh_a,
                                  const Mesh<Scalar, Index>& mesh_b,
                                  const DenseCorrespondence<Scalar, Index>& map,
                                  double radius = 0.04, double area_ratio = 0);
