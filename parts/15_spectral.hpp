// ============================================================================================
// 15. Spectral basis: the Laplace-Beltrami eigenpairs of a mesh
// ============================================================================================
// parts/15_spectral.hpp; the definitions: parts/15_spectral_impl.hpp
//
// Beyond the paper: the basis in which the dense map is refined as a whole (section 16). The
// operator is discretised the standard way: the cotangent stiffness matrix L (Pinkall and
// Polthier 1993), L_ij = -(cot a_ij + cot b_ij) / 2 over the two angles facing edge ij, and the
// lumped mass M, a third of the area of each face around a vertex. Boundaries are free
// (Neumann): nothing is added for them. A degenerate triangle is clamped, not dropped: its
// cotangents are those of a triangle of area at least 1e-6 of its edges' squared lengths,
// which keeps L positive semidefinite. A piece of the mesh with less than 1e-9 of its area (a
// speck) is left out: its vertices have 0 in every vector. The mesh is taken scaled to total area
// 1, so that two shapes' bases compare whatever their sizes (eigenvalues 4 pi k on average, by
// Weyl's law).
//
// The k smallest eigenpairs of L phi = lambda M phi come from block Lanczos (block of 8, so
// that eigenvalues of multiplicity up to 8, a sphere's and other symmetric shapes', come with
// all their vectors) on (L - sigma M)^-1 M, with sigma = -1e-2 (shift and invert: the smallest
// eigenvalues become the largest and converge first), in the M inner product, every new block
// orthogonalised against all earlier ones. (L - sigma M) is factorised once, L L^T by rows
// (up-looking Cholesky) after a nested-dissection order by coordinate bisection, which on a
// surface keeps the factor to a few dozen entries per row. Meshes of up to 600 vertices on
// faces are solved directly (dense). Several components give one zero eigenvalue each.

struct SpectralOptions {
  std::size_t count = 100;  // eigenpairs (at most the vertices on faces)
  // A pair is converged when the residual of (L - sigma M)^-1 M y = theta y is below this
  // times theta: its eigenvalue is then good to about tolerance^2 over the relative gap to the
  // next (1e-7 of it for 100 pairs of a TOSCA shape).
  double tolerance = 1e-4;
};

template <class Scalar, class Index>
struct SpectralBasis {
  std::uint64_t mesh_id = 0;     // Mesh::id() of the mesh it was computed on
  std::size_t vertex_count = 0;  // the mesh's vertices (rows of `vectors`)
  std::size_t count = 0;         // eigenpairs
  std::vector<double> values;    // ascending, count of them, for the mesh of area 1
  // vertex_count x count, row by row: vectors[v * count + i] = phi_i(v), M-orthonormal for the
  // mesh of area 1 (sum_v mass[v] phi_i(v) phi_j(v) = 1 if i = j, else 0). A vertex in no
  // face has 0; a welded-away one its canonical vertex's.
  std::vector<double> vectors;
  std::vector<double> mass;  // per vertex, lumped, summing to 1
  const double* row(std::size_t v) const { return vectors.data() + v * count; }
};

template <class Scalar, class Index>
Result<SpectralBasis<Scalar, Index>> laplacian_basis(const Mesh<Scalar, Index>& mesh,
                                                     const SpectralOptions& options = {},
                                                     const Execution& execution = {});
