// The SI-HKS baseline (support/sihks.hpp): the Laplacian's spectrum on a sphere, and the
// signature's invariance to uniform scaling and rigid motion. Built when Eigen and Spectra
// are found (bilateral_map_tests_sihks).

#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>

#include "shapes.hpp"
#include "sihks.hpp"

namespace {

sihks::Signatures signatures_of(const mesh_io::MeshData& data) {
  sihks::Signatures out;
  std::string error;
  REQUIRE_MESSAGE(sihks::compute(data, sihks::Options{}, out, error), error);
  REQUIRE(out.defined.size() == data.vertex_count());
  return out;
}

// The largest difference between two vertices' signatures, relative to the first's size.
double largest_relative_difference(const sihks::Signatures& a, const sihks::Signatures& b) {
  double worst = 0;
  for (std::size_t v = 0; v < a.defined.size(); ++v) {
    REQUIRE(a.defined[v] == b.defined[v]);
    if (!a.defined[v]) continue;
    double size = 0, difference = 0;
    for (std::size_t f = 0; f < a.coefficients; ++f) {
      size += std::abs(a.of(v)[f]);
      difference += std::abs(a.of(v)[f] - b.of(v)[f]);
    }
    worst = std::max(worst, difference / size);
  }
  return worst;
}

}  // namespace

TEST_CASE("sihks: the cotangent Laplacian of a sphere has the eigenvalues l(l+1)/r^2, 2l+1 times") {
  const double radius = 2;
  const mesh_io::MeshData sphere = shapes::icosphere(3, radius);  // 642 vertices
  const sihks::Laplacian laplacian = sihks::laplacian(sphere);
  sihks::Spectrum spectrum;
  std::string error;
  REQUIRE(sihks::smallest_eigenpairs(laplacian, 16, spectrum, error));
  REQUIRE(spectrum.values.size() == 16);
  // The solver works on the unit-area mesh: lambda' = lambda * 4 pi r^2 = 4 pi l(l+1).
  CHECK(spectrum.values[0] == doctest::Approx(0).epsilon(1e-9).scale(1));
  Eigen::Index k = 1;
  for (int l = 1; l <= 3; ++l) {
    for (int m = 0; m < 2 * l + 1; ++m, ++k) {
      const double expected = 4 * std::acos(-1.0) * l * (l + 1);
      INFO("l = " << l << ", eigenvalue " << k);
      CHECK(std::abs(spectrum.values[k] - expected) / expected <
            0.03);  // 0.5% at l = 1, 2.2% at l = 3
    }
  }
  // The eigenvectors are M-orthonormal.
  const Eigen::MatrixXd gram =
      spectrum.vectors.transpose() * laplacian.mass.asDiagonal() * spectrum.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("sihks: a uniformly scaled copy has the same signature") {
  const mesh_io::MeshData shape = shapes::blob(3);
  mesh_io::MeshData scaled = shape;
  for (double& x : scaled.positions) x *= 37.5;
  const sihks::Signatures a = signatures_of(shape), b = signatures_of(scaled);
  CHECK(largest_relative_difference(a, b) < 1e-6);
  // Not trivially: vertices differ from each other far more than that.
  double spread = 0;
  for (std::size_t f = 0; f < a.coefficients; ++f)
    spread += std::abs(a.of(0)[f] - a.of(a.defined.size() / 2)[f]);
  CHECK(spread > 1e-3);
}

TEST_CASE("sihks: a rigidly moved copy has the same signature") {
  const mesh_io::MeshData shape = shapes::blob(3);
  mesh_io::MeshData moved = shape;
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (std::size_t v = 0; v < moved.vertex_count(); ++v) {
    double* p = moved.positions.data() + 3 * v;
    const double x = c * p[0] - s * p[2], z = s * p[0] + c * p[2];
    p[0] = x + 4;
    p[1] -= 2;
    p[2] = z + 1;
  }
  CHECK(largest_relative_difference(signatures_of(shape), signatures_of(moved)) < 1e-6);
}

TEST_CASE(
    "sihks: vertices on no face of nonzero area have no signature; too small a mesh is an error") {
  mesh_io::MeshData shape = shapes::icosphere(2);
  shape.positions.insert(shape.positions.end(), {5.0, 5.0, 5.0});  // a vertex on no face
  const sihks::Signatures s = signatures_of(shape);
  CHECK_FALSE(s.defined.back());
  CHECK(s.defined.front());
  const cli::Maps maps =
      sihks::feature_maps(s, {0, static_cast<std::uint32_t>(shape.vertex_count() - 1)});
  CHECK(maps.states[0] == bilateral_map::MapState::defined);
  CHECK(maps.states[1] == bilateral_map::MapState::empty_region);

  mesh_io::MeshData broken = shapes::icosphere(2);
  broken.positions[0] = std::nan("");  // the faces around vertex 0 add nothing
  const sihks::Signatures without = signatures_of(broken);
  CHECK_FALSE(without.defined[0]);
  for (std::size_t v = 1; v < broken.vertex_count(); ++v) {
    if (!without.defined[v]) continue;
    for (std::size_t f = 0; f < without.coefficients; ++f) REQUIRE(std::isfinite(without.of(v)[f]));
  }

  mesh_io::MeshData triangle;  // only the constant mode: h does not change, the signature is 0
  triangle.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  triangle.triangles = {0, 1, 2};
  const sihks::Signatures constant = signatures_of(triangle);
  for (std::size_t v = 0; v < 3; ++v) {
    CHECK(constant.defined[v]);
    for (std::size_t f = 0; f < constant.coefficients; ++f) CHECK(constant.of(v)[f] == 0);
  }

  mesh_io::MeshData flat;
  flat.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0};  // one face of zero area
  flat.triangles = {0, 1, 2};
  sihks::Signatures none;
  std::string error;
  CHECK_FALSE(sihks::compute(flat, sihks::Options{}, none, error));
  CHECK(error.find("fewer than 3 vertices") != std::string::npos);
}

// The header's own eigen-solver (laplacian_basis, section 15) against Spectra on the same
// discretisation (sihks::laplacian: cotangent stiffness, lumped mass, unit area): eigenvalues
// within 1e-6, relative, and the same eigenspaces (principal angles: every vector of the
// header's lies in the span of Spectra's vectors of the same eigenvalue, within 1e-6).
TEST_CASE("laplacian_basis: the eigenpairs Spectra finds") {
  for (const int levels : {3, 4}) {  // 642 vertices (dense), 2562 (block Lanczos)
    const mesh_io::MeshData blob = shapes::jittered(shapes::blob(levels), 0.004, 5);
    const sihks::Laplacian laplacian = sihks::laplacian(blob);
    sihks::Spectrum spectrum;
    std::string error;
    const std::size_t count = 60;
    REQUIRE_MESSAGE(sihks::smallest_eigenpairs(laplacian, count + 10, spectrum, error), error);
    std::vector<std::uint32_t> indices(blob.triangles.begin(), blob.triangles.end());
    auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build_strided(
        blob.positions.data(), blob.vertex_count(), 24, indices.data(), indices.size());
    REQUIRE(mesh.ok());
    bilateral_map::SpectralOptions options;
    options.count = count;
    auto basis = bilateral_map::laplacian_basis(*mesh, options);
    REQUIRE(basis.ok());
    INFO(blob.vertex_count() << " vertices");
    for (std::size_t i = 1; i < count; ++i) {
      INFO("eigenvalue " << i << ": " << basis->values[i] << " and "
                         << spectrum.values[Eigen::Index(i)]);
      CHECK(std::abs(basis->values[i] - spectrum.values[Eigen::Index(i)]) <=
            1e-6 * spectrum.values[Eigen::Index(i)]);
    }
    for (std::size_t i = 0; i + 1 < count; ++i) {
      // The squared length of phi_i's projection on Spectra's vectors of eigenvalues within
      // 1e-3 of its own.
      double inside = 0;
      for (Eigen::Index j = 0; j < spectrum.values.size(); ++j) {
        if (std::abs(spectrum.values[j] - basis->values[i]) > 1e-3 * (1 + basis->values[i]))
          continue;
        double dot = 0;
        for (std::size_t v = 0; v < blob.vertex_count(); ++v) {
          const std::ptrdiff_t r = laplacian.row_of_vertex[v];
          if (r >= 0) dot += laplacian.mass[r] * basis->row(v)[i] * spectrum.vectors(r, j);
        }
        inside += dot * dot;
      }
      INFO("vector " << i);
      CHECK(inside >= 1 - 1e-6);
    }
  }
}
