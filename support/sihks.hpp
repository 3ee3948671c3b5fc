// sihks.hpp - the scale-invariant heat kernel signature (SI-HKS; Bronstein and Kokkinos,
// "Scale-invariant heat kernel signatures for non-rigid shape recognition", CVPR 2010), the
// paper's second single-point baseline (Figures 10 and 11): "the first 10 coefficients for
// the signature", each feature matched to the most similar one.
//
// Not part of the library: it needs an eigen-solver, Eigen and Spectra (Debian:
// libeigen3-dev, libspectra-dev). CMake defines BILATERAL_MAP_HAVE_SPECTRA for the tools
// when both are found; without them the tools build, and say what they skip.
//
// The steps, each a function below:
//   1. cotangent Laplacian W (stiffness) and lumped mass M (a third of each incident face's
//      area), on the mesh scaled to unit area, so that the steps below see the same numbers
//      at any scale;
//   2. the smallest eigenpairs W phi = lambda M phi, by shift-invert Lanczos (Spectra),
//      phi normalised so that phi^T M phi = 1;
//   3. the heat kernel signature h(x, t) = sum_i exp(-lambda_i t) phi_i(x)^2 at log-sampled
//      times t_j = t_0 alpha^(j step), t_0 = 4 ln 10 / lambda_max (Sun, Ovsjanikov and
//      Guibas 2009: the truncated sum is accurate from there on);
//   4. a scaling of the shape by s multiplies h by 1/s^2 and shifts it in log-time: the
//      difference of log h between consecutive times removes the factor, the magnitude of
//      its discrete Fourier transform the shift (Bronstein and Kokkinos, Section 3); the
//      first `coefficients` magnitudes (frequencies 0, 1, ...) are the signature.
// Step 1 already makes the signature of a uniformly scaled copy equal to the original's (up
// to the solver's tolerance); step 4 is what keeps a partial shape's signature close to its
// whole's, whose spectrum differs by more than a scale.
//
// The definitions are in sihks.cpp, compiled once into the library bilateral_map_sihks (the
// eigen-solver's templates are slow to compile).

#ifndef BILATERAL_MAP_SUPPORT_SIHKS_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_SIHKS_HPP_INCLUDED

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <cstdint>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mesh_io.hpp"

namespace sihks {

struct Options {
  std::size_t eigenpairs = 100;   // smallest eigenpairs of the Laplacian (fewer on small meshes)
  double alpha = 2;               // log-time base
  double step = 1.0 / 16;         // log-time step (Bronstein and Kokkinos: 1/16)
  double octaves = 12;            // log-time window from t_0: alpha^12 t_0
  std::size_t coefficients = 10;  // Fourier magnitudes kept (the paper: the first 10)
};

// The Laplacian of step 1 on the vertices that lie on a face of nonzero area ("rows").
struct Laplacian {
  Eigen::SparseMatrix<double> stiffness;      // W: rows x rows, symmetric, positive semidefinite
  Eigen::VectorXd mass;                       // M: lumped, positive
  std::vector<std::ptrdiff_t> row_of_vertex;  // per input vertex: its row, or -1
};

struct Spectrum {
  Eigen::VectorXd values;   // increasing; of the unit-area mesh
  Eigen::MatrixXd vectors;  // rows x values.size(), M-orthonormal
};

// Per input vertex, `coefficients` values; `defined` is false for vertices on no face of
// nonzero area (or whose heat signal vanished: more components than eigenpairs).
struct Signatures {
  std::size_t coefficients = 0;
  std::vector<double> values;  // vertex_count x coefficients
  std::vector<bool> defined;
  const double* of(std::size_t vertex) const { return values.data() + vertex * coefficients; }
};

// Step 1. Faces of zero area (or with a vertex index out of range) add nothing.
Laplacian laplacian(const mesh_io::MeshData& data);
// Step 2. False, with the reason in `error`, when the solver does not converge.
bool smallest_eigenpairs(const Laplacian& laplacian, std::size_t count, Spectrum& out,
                         std::string& error);
// Steps 3 and 4, for every vertex.
Signatures signatures(const Laplacian& laplacian, const Spectrum& spectrum, const Options& options);
// Steps 1 to 4. False, with the reason in `error`, when the eigen-solver fails.
bool compute(const mesh_io::MeshData& data, const Options& options, Signatures& out,
             std::string& error);
// The feature points' signatures as a single-point map set, for
// bilateral_map::nearest_correspondence (L1), like the geodesic maps of the other baseline.
cli::Maps feature_maps(const Signatures& signatures, const std::vector<std::uint32_t>& points);
// What the tools call: the SI-HKS maps of the feature points of a mesh, or why not.
bilateral_map::Result<cli::Maps> describe(const mesh_io::MeshData& data,
                                          const std::vector<std::uint32_t>& points,
                                          const Options& options = {});

}  // namespace sihks

#endif  // BILATERAL_MAP_SUPPORT_SIHKS_HPP_INCLUDED
