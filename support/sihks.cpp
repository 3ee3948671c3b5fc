// sihks.cpp - the SI-HKS baseline's definitions (sihks.hpp says what each step does), in one
// unit, so that the eigen-solver's templates are compiled once per build.

#include "sihks.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>

namespace sihks {

namespace detail {

inline Eigen::Vector3d position(const mesh_io::MeshData& data, std::uint32_t v) {
  return {data.positions[3 * v], data.positions[3 * v + 1], data.positions[3 * v + 2]};
}

// cot of the angle between u and v; finite for any face of nonzero area.
inline double cotangent(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return u.dot(v) / u.cross(v).norm();
}

}  // namespace detail

// Step 1. Faces of zero area (or with a vertex index out of range) add nothing.
Laplacian laplacian(const mesh_io::MeshData& data) {
  const std::size_t n = data.vertex_count();
  std::vector<char> used(n, 0);
  double total_area = 0;
  std::vector<std::pair<std::size_t, double>> faces;  // the faces that count, with their areas
  for (std::size_t f = 0; f + 2 < data.triangles.size(); f += 3) {
    const std::uint32_t a = data.triangles[f], b = data.triangles[f + 1], c = data.triangles[f + 2];
    if (a >= n || b >= n || c >= n) continue;
    const double area = 0.5 * (detail::position(data, b) - detail::position(data, a))
                                  .cross(detail::position(data, c) - detail::position(data, a))
                                  .norm();
    if (!(area > 0) || !std::isfinite(area)) continue;
    faces.push_back({f, area});
    total_area += area;
    used[a] = used[b] = used[c] = 1;
  }
  Laplacian out;
  out.row_of_vertex.assign(n, -1);
  std::ptrdiff_t rows = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (used[v]) out.row_of_vertex[v] = rows++;
  out.mass = Eigen::VectorXd::Zero(rows);
  if (rows == 0) return out;
  // Unit area: cotangents do not change, areas divide by the total.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * faces.size());
  for (const auto& [f, face_area] : faces) {
    const std::uint32_t v[3] = {data.triangles[f], data.triangles[f + 1], data.triangles[f + 2]};
    const Eigen::Vector3d x[3] = {detail::position(data, v[0]), detail::position(data, v[1]),
                                  detail::position(data, v[2])};
    const double area = face_area / total_area;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // the edge (i, j) opposite corner k
      const double w = 0.5 * detail::cotangent(x[i] - x[k], x[j] - x[k]);
      const std::ptrdiff_t ri = out.row_of_vertex[v[i]], rj = out.row_of_vertex[v[j]];
      entries.emplace_back(ri, rj, -w);
      entries.emplace_back(rj, ri, -w);
      entries.emplace_back(ri, ri, w);
      entries.emplace_back(rj, rj, w);
      out.mass[out.row_of_vertex[v[k]]] += area / 3;
    }
  }
  out.stiffness.resize(rows, rows);
  out.stiffness.setFromTriplets(entries.begin(), entries.end());
  return out;
}

// Step 2. False, with the reason in `error`, when the solver does not converge.
bool smallest_eigenpairs(const Laplacian& laplacian, std::size_t count, Spectrum& out,
                         std::string& error) {
  const Eigen::Index rows = laplacian.stiffness.rows();
  if (rows < 3) {
    error = "the mesh has fewer than 3 vertices on faces of nonzero area";
    return false;
  }
  // Lanczos can return a larger eigenvalue in place of the last copy of a repeated one (on a
  // sphere, with 16 asked, the 16th came out 19.4 instead of 11.8): ask for a margin more and
  // keep the smallest `count`.
  const Eigen::Index wanted = std::min<Eigen::Index>(static_cast<Eigen::Index>(count), rows - 2);
  const Eigen::Index nev =
      std::min<Eigen::Index>(wanted + std::max<Eigen::Index>(10, wanted / 5), rows - 2);
  const Eigen::Index ncv = std::min<Eigen::Index>(std::max<Eigen::Index>(2 * nev + 1, 20), rows);
  Eigen::SparseMatrix<double> mass(rows, rows);
  std::vector<Eigen::Triplet<double>> diagonal;
  for (Eigen::Index i = 0; i < rows; ++i) diagonal.emplace_back(i, i, laplacian.mass[i]);
  mass.setFromTriplets(diagonal.begin(), diagonal.end());
  // W - sigma M is positive definite for sigma < 0; on the unit-area mesh lambda_2 is of
  // order 10, so a shift of -0.01 is close to zero and far from singular.
  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using MassOp = Spectra::SparseSymMatProd<double>;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  try {  // Spectra reports a failed factorisation by throwing
    Op op(laplacian.stiffness, mass);
    MassOp mass_op(mass);
    Spectra::SymGEigsShiftSolver<Op, MassOp, Spectra::GEigsMode::ShiftInvert> solver(
        op, mass_op, nev, ncv, -0.01);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    if (solver.info() != Spectra::CompInfo::Successful) {
      error = "the eigen-solver did not converge";
      return false;
    }
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
  } catch (const std::exception& e) {
    error = std::string("the eigen-solver failed: ") + e.what();
    return false;
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return values[a] < values[b]; });
  const Eigen::Index kept = std::min(wanted, values.size());
  out.values.resize(kept);
  out.vectors.resize(rows, kept);
  for (Eigen::Index k = 0; k < kept; ++k) {
    out.values[k] =
        std::max(0.0, values[order[static_cast<std::size_t>(k)]]);  // lambda_1 = 0 up to rounding
    out.vectors.col(k) = vectors.col(order[static_cast<std::size_t>(k)]);
  }
  return true;
}

// Steps 3 and 4, for every vertex.
Signatures signatures(const Laplacian& laplacian, const Spectrum& spectrum,
                      const Options& options) {
  const std::size_t samples =
      static_cast<std::size_t>(std::lround(options.octaves / options.step)) + 1;
  const Eigen::Index k = spectrum.values.size();
  // Only constant modes (a mesh too small to have more): h does not change with time, so any
  // t_0 gives the same, all-zero, signature.
  const double t0 = spectrum.values[k - 1] > 0 ? 4 * std::log(10.0) / spectrum.values[k - 1] : 1.0;
  Eigen::MatrixXd decay(static_cast<Eigen::Index>(samples), k);  // exp(-lambda_i t_j)
  for (std::size_t j = 0; j < samples; ++j) {
    const double t = t0 * std::pow(options.alpha, static_cast<double>(j) * options.step);
    for (Eigen::Index i = 0; i < k; ++i)
      decay(static_cast<Eigen::Index>(j), i) = std::exp(-spectrum.values[i] * t);
  }
  const Eigen::MatrixXd heat = decay * spectrum.vectors.cwiseAbs2().transpose();  // samples x rows
  const double pi = std::acos(-1.0);
  const std::size_t d = samples - 1;  // differences of log h
  // The DFT's cos and sin, the same for every vertex.
  std::vector<double> cosine(options.coefficients * d), sine(options.coefficients * d);
  for (std::size_t f = 0; f < options.coefficients; ++f) {
    for (std::size_t j = 0; j < d; ++j) {
      const double angle = 2 * pi * static_cast<double>(f * j % d) / static_cast<double>(d);
      cosine[f * d + j] = std::cos(angle);
      sine[f * d + j] = std::sin(angle);
    }
  }
  Signatures out;
  out.coefficients = options.coefficients;
  const std::size_t n = laplacian.row_of_vertex.size();
  out.values.assign(n * options.coefficients, 0.0);
  out.defined.assign(n, false);
  std::vector<double> difference(d);
  for (std::size_t v = 0; v < n; ++v) {
    const std::ptrdiff_t row = laplacian.row_of_vertex[v];
    if (row < 0) continue;
    bool finite = true;
    for (std::size_t j = 0; j < d && finite; ++j) {
      const double h0 = heat(static_cast<Eigen::Index>(j), row),
                   h1 = heat(static_cast<Eigen::Index>(j + 1), row);
      finite = h0 > 0 && h1 > 0;
      difference[j] = finite ? std::log(h1) - std::log(h0) : 0;
    }
    if (!finite) continue;
    double* s = out.values.data() + v * options.coefficients;
    for (std::size_t f = 0; f < options.coefficients; ++f) {
      double re = 0, im = 0;
      for (std::size_t j = 0; j < d; ++j) {
        re += difference[j] * cosine[f * d + j];
        im -= difference[j] * sine[f * d + j];
      }
      s[f] = std::hypot(re, im);
    }
    out.defined[v] = true;
  }
  return out;
}

// Steps 1 to 4. False, with the reason in `error`, when the eigen-solver fails.
bool compute(const mesh_io::MeshData& data, const Options& options, Signatures& out,
             std::string& error) {
  const Laplacian l = laplacian(data);
  Spectrum spectrum;
  if (!smallest_eigenpairs(l, options.eigenpairs, spectrum, error)) return false;
  out = signatures(l, spectrum, options);
  return true;
}

// The feature points' signatures as a single-point map set, for
// bilateral_map::nearest_correspondence (L1), like the geodesic maps of the other baseline.
cli::Maps feature_maps(const Signatures& signatures, const std::vector<std::uint32_t>& points) {
  cli::Maps maps;
  maps.points = points;
  maps.recipe.kind = bilateral_map::MapKind::single_point;
  maps.recipe.layout.bins = signatures.coefficients;
  for (const std::uint32_t p : points) {
    const bool ok = p < signatures.defined.size() && signatures.defined[p];
    maps.states.push_back(ok ? bilateral_map::MapState::defined
                             : bilateral_map::MapState::empty_region);
    for (std::size_t f = 0; f < signatures.coefficients; ++f)
      maps.values.push_back(ok ? signatures.of(p)[f] : 0.0);
  }
  return maps;
}

// What the tools call: the SI-HKS maps of the feature points of a mesh, or why not.
bilateral_map::Result<cli::Maps> describe(const mesh_io::MeshData& data,
                                          const std::vector<std::uint32_t>& points,
                                          const Options& options) {
  Signatures signatures;
  std::string error;
  if (!compute(data, options, signatures, error))
    return bilateral_map::Status(bilateral_map::Error::invalid_argument, "SI-HKS: " + error);
  return feature_maps(signatures, points);
}

}  // namespace sihks
