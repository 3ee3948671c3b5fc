// bilateral_map._core - the header as a NumPy module (pybind11).
//
// Meshes are Mesh<double, std::uint32_t>. Vertices come in as (n, 3) float32 or float64
// arrays and are read in place (rows may be strided); faces as (m, 3) arrays of any integer
// type (uint32 rows are read in place, other types are checked and converted). Results are
// NumPy arrays; the large ones (fields, maps) are views on the C++ object that owns them.
// Every call that computes releases the GIL; the progress callback takes it back to run.
// Errors raise ValueError with the header's message (RuntimeError when cancelled).

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <bilateral_map/bilateral_map.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
namespace bm = bilateral_map;

namespace {

using Mesh = bm::Mesh<double, std::uint32_t>;
using Fields = bm::GeodesicFields<double, std::uint32_t>;
using MapSet = bm::MapSet<double, std::uint32_t>;
using Match = bm::Match<double, std::uint32_t>;

// ---- errors

// A progress callback's own exception, kept while the C++ side unwinds by cancelling.
struct Progress {
  py::object callback;
  std::exception_ptr error;
};

[[noreturn]] void raise(const bm::Status& status) {
  if (status.code() == bm::Error::cancelled) throw std::runtime_error(status.message());
  throw py::value_error(status.message());
}

template <class T>
T value_or_raise(bm::Result<T>&& result, Progress* progress = nullptr) {
  if (progress != nullptr && progress->error) std::rethrow_exception(progress->error);
  if (!result) raise(result.status());
  return std::move(*result);
}

// Execution whose progress callback runs the Python one under the GIL; an exception in
// it cancels the work and is raised again afterwards.
bm::Execution batch_options(unsigned threads, Progress& progress) {
  bm::Execution batch;
  batch.threads = threads;
  if (!progress.callback.is_none()) {
    batch.progress = [&progress](std::size_t done, std::size_t total) {
      py::gil_scoped_acquire gil;
      try {
        py::object answer = progress.callback(done, total);
        return answer.is_none() || answer.cast<bool>();
      } catch (...) {
        progress.error = std::current_exception();
        return false;
      }
    };
  }
  return batch;
}

// Runs the C++ side without the GIL; returns what it returns.
template <class Work>
auto without_gil(Work&& work) {
  py::gil_scoped_release release;
  return work();
}

// ---- arrays in

// Vertices: an (n, 3) float32 or float64 array. Rows whose three coordinates are adjacent are
// read in place through the header's strided build; anything else is copied first.
template <class Scalar>
bm::Result<Mesh> build_from(const py::array& vertices, const std::uint32_t* faces,
                            std::size_t face_values, const bm::BuildOptions& options) {
  auto array = py::array_t<Scalar>::ensure(vertices);
  if (array.strides(1) != static_cast<py::ssize_t>(sizeof(Scalar))) {
    array = py::array_t<Scalar, py::array::c_style | py::array::forcecast>::ensure(vertices);
  }
  const auto* base = static_cast<const Scalar*>(array.data());
  const std::size_t n = static_cast<std::size_t>(array.shape(0));
  const std::size_t stride =
      n > 1 ? static_cast<std::size_t>(array.strides(0)) : 3 * sizeof(Scalar);
  return without_gil(
      [&] { return Mesh::build_strided(base, n, stride, faces, face_values, options); });
}

void require_rows_of_three(const py::array& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
      shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw py::value_error(std::string(name) + " must have shape (n, 3), got " + shape +
                          (a.ndim() == 1 ? ",)" : ")"));
  }
}

// Faces: (m, 3) of any integer type; uint32 C-contiguous arrays are read in place.
std::vector<std::uint32_t> faces_as_uint32(const py::array& faces,
                                           py::array_t<std::uint32_t>& in_place) {
  require_rows_of_three(faces, "faces");
  if (faces.dtype().kind() != 'i' && faces.dtype().kind() != 'u') {
    throw py::value_error("faces must be an integer array, got dtype " +
                          std::string(py::str(faces.dtype())));
  }
  if (py::isinstance<py::array_t<std::uint32_t, py::array::c_style>>(faces)) {
    in_place = faces.cast<py::array_t<std::uint32_t, py::array::c_style>>();
    return {};
  }
  auto checked = [&](auto value, py::ssize_t i) {
    const bool negative = value < 0;
    if (negative || static_cast<std::uint64_t>(value) >
                        std::uint64_t{std::numeric_limits<std::uint32_t>::max()} - 1) {
      throw py::value_error("face " + std::to_string(i / 3) + " corner " + std::to_string(i % 3) +
                            " refers to vertex " + std::to_string(value) +
                            (negative ? ", which is negative" : ", beyond 32-bit vertex ids"));
    }
    return static_cast<std::uint32_t>(value);
  };
  std::vector<std::uint32_t> out(static_cast<std::size_t>(faces.size()));
  if (faces.dtype().kind() == 'u') {
    auto wide =
        py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(faces);
    for (py::ssize_t i = 0; i < wide.size(); ++i)
      out[static_cast<std::size_t>(i)] = checked(wide.data()[i], i);
  } else {
    auto wide = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(faces);
    for (py::ssize_t i = 0; i < wide.size(); ++i)
      out[static_cast<std::size_t>(i)] = checked(wide.data()[i], i);
  }
  return out;
}

std::vector<std::uint32_t> vertex_list(const py::object& points, const char* name) {
  auto array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(points);
  if (!array || array.ndim() != 1)
    throw py::value_error(std::string(name) + "s must be a 1-D sequence of vertex ids");
  std::vector<std::uint32_t> out;
  for (py::ssize_t i = 0; i < array.size(); ++i) {
    const std::int64_t v = array.data()[i];
    if (v < 0 || v > std::int64_t{std::numeric_limits<std::uint32_t>::max()} - 1) {
      throw py::value_error(std::string(name) + " " + std::to_string(i) + " is vertex " +
                            std::to_string(v) + ", which is out of range");
    }
    out.push_back(static_cast<std::uint32_t>(v));
  }
  return out;
}

// Matches as a (k, 2) or (k, 3) array of vertex ids a, b (a third column, votes, ignored).
std::vector<Match> match_list(const py::object& matches) {
  auto array =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(matches);
  if (!array || array.ndim() != 2 || array.shape(1) < 2 || array.shape(1) > 3)
    throw py::value_error("matches must be a (k, 2) or (k, 3) array of vertex ids a, b");
  std::vector<Match> out;
  const auto m = array.unchecked<2>();
  for (py::ssize_t i = 0; i < array.shape(0); ++i) {
    Match match;
    for (int side = 0; side < 2; ++side) {
      const std::int64_t v = m(i, side);
      if (v < 0 || v > std::int64_t{std::numeric_limits<std::uint32_t>::max()} - 1) {
        throw py::value_error("match " + std::to_string(i) + ": " + (side ? "B" : "A") +
                              " vertex " + std::to_string(v) + " is out of range");
      }
      (side ? match.b : match.a) = static_cast<std::uint32_t>(v);
    }
    out.push_back(match);
  }
  return out;
}

std::uint32_t vertex_id(long long v, const char* role) {
  if (v < 0 || v > static_cast<long long>(std::numeric_limits<std::uint32_t>::max()) - 1) {
    throw py::value_error(std::string(role) + " vertex " + std::to_string(v) + " is out of range");
  }
  return static_cast<std::uint32_t>(v);
}

// ---- options from names

template <class Enum>
Enum enum_of(const std::string& name, std::initializer_list<std::pair<const char*, Enum>> choices,
             const char* what) {
  std::string list;
  for (const auto& [text, value] : choices) {
    if (name == text) return value;
    list += (list.empty() ? "" : ", ") + std::string(text);
  }
  throw py::value_error(std::string(what) + " must be one of " + list + ", got '" + name + "'");
}

bm::Region region_of(const std::string& name) {
  return enum_of<bm::Region>(name, {{"path", bm::Region::path}, {"fuzzy", bm::Region::fuzzy}},
                             "region");
}

const char* state_name(bm::MapState state) { return bm::map_state_name(state); }

// ---- arrays out

// A read-only view of `data` owned by `owner` (kept alive as the array's base).
template <class T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, const py::object& owner) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
  for (std::size_t k = shape.size(); k-- > 1;) strides[k - 1] = strides[k] * shape[k];
  py::array_t<T> out(shape, strides, data, owner);
  py::detail::array_proxy(out.ptr())->flags &=
      ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;  // the owner's results, read-only
  return out;
}

template <class T>
py::array_t<T> copy_of(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::dict report_of(const bm::BuildReport& r) {
  py::dict d;
  d["input_vertices"] = r.input_vertices;
  d["input_faces"] = r.input_faces;
  d["degenerate_faces_dropped"] = r.degenerate_faces_dropped;
  d["duplicate_faces_dropped"] = r.duplicate_faces_dropped;
  d["non_manifold_faces_dropped"] = r.non_manifold_faces_dropped;
  d["faces_reoriented"] = r.faces_reoriented;
  d["components_turned_outward"] = r.components_turned_outward;
  d["vertices_welded"] = r.vertices_welded;
  d["isolated_vertices"] = r.isolated_vertices;
  d["boundary_edges"] = r.boundary_edges;
  d["components"] = r.components;
  d["unfolded_arcs"] = r.unfolded_arcs;
  d["holes_bridged"] = r.holes_bridged;
  d["bridge_arcs"] = r.bridge_arcs;
  return d;
}

// A dense map as the dict the module returns (image -1: unmatched; face -1: none).
py::dict dense_dict(const bm::DenseCorrespondence<double, std::uint32_t>& map,
                    bool surface_points) {
  using Dense = bm::DenseCorrespondence<double, std::uint32_t>;
  const auto n = static_cast<py::ssize_t>(map.image.size());
  py::array_t<std::int64_t> image(n), face(surface_points ? n : 0);
  py::array_t<double> barycentric({surface_points ? n : py::ssize_t{0}, py::ssize_t{3}});
  auto im = image.mutable_unchecked<1>();
  auto fa = face.mutable_unchecked<1>();
  auto ba = barycentric.mutable_unchecked<2>();
  for (py::ssize_t v = 0; v < n; ++v) {
    const auto i = static_cast<std::size_t>(v);
    im(v) = map.image[i] == Dense::unmatched ? -1 : std::int64_t{map.image[i]};
    if (!surface_points) continue;
    fa(v) = map.face[i] == Dense::no_face ? -1 : static_cast<std::int64_t>(map.face[i]);
    for (py::ssize_t k = 0; k < 3; ++k) ba(v, k) = map.barycentric[i][static_cast<std::size_t>(k)];
  }
  py::array_t<std::int64_t> landmarks(
      {static_cast<py::ssize_t>(map.landmarks.size()), py::ssize_t{2}});
  auto la = landmarks.mutable_unchecked<2>();
  for (std::size_t k = 0; k < map.landmarks.size(); ++k) {
    la(static_cast<py::ssize_t>(k), 0) = map.landmarks[k].first;
    la(static_cast<py::ssize_t>(k), 1) = map.landmarks[k].second;
  }
  py::dict out;
  out["image"] = image;
  out["confidence"] = copy_of(map.confidence);
  out["face"] = face;
  out["barycentric"] = barycentric;
  out["landmarks"] = landmarks;
  out["scale"] = map.scale;
  out["rounds"] = map.rounds;
  out["offered"] = map.offered;
  out["agreed"] = map.agreed;
  out["turned_over"] = map.turned_over;
  out["low_confidence"] = map.low_confidence;
  return out;
}

py::array_t<std::int64_t> matches_array(const std::vector<Match>& matches, bool votes) {
  py::array_t<std::int64_t> out(
      {static_cast<py::ssize_t>(matches.size()), py::ssize_t{votes ? 3 : 2}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < matches.size(); ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    m(i, 0) = matches[k].a;
    m(i, 1) = matches[k].b;
    if (votes) m(i, 2) = static_cast<std::int64_t>(matches[k].votes);
  }
  return out;
}

using PropertyArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

const std::vector<double>* property_of(const Mesh& mesh, const std::optional<PropertyArray>& faces,
                                       std::vector<double>& storage) {
  if (!faces) return nullptr;
  if (faces->ndim() != 1)
    throw py::value_error("face_property must be 1-D, one value per input face");
  storage = value_or_raise(
      bm::face_property_from_faces(mesh, faces->data(), static_cast<std::size_t>(faces->size())));
  return &storage;
}

// ---- retrieval

bm::RankingOptions ranking_options(const std::string& ranking, std::size_t neighbours,
                                   std::size_t shortlist) {
  bm::RankingOptions options;
  options.neighbours = neighbours;
  options.shortlist = shortlist;
  if (ranking == "local_scaling") {
    options.ranking = bm::Ranking::local_scaling;
  } else if (ranking == "csls") {
    options.ranking = bm::Ranking::csls;
  } else if (ranking == "partial") {
    options.ranking = bm::Ranking::partial;
  } else if (ranking != "set_distance") {
    throw py::value_error(
        "ranking must be 'set_distance', 'local_scaling', 'csls' or 'partial', got '" + ranking +
        "'");
  }
  return options;
}

py::tuple ranked_arrays(const std::vector<bm::Ranked<double>>& ranked) {
  std::vector<std::int64_t> index;
  std::vector<double> score, distance;
  for (const auto& entry : ranked) {
    index.push_back(static_cast<std::int64_t>(entry.shape));
    score.push_back(entry.score);
    distance.push_back(entry.distance);
  }
  return py::make_tuple(copy_of(index), copy_of(score), copy_of(distance));
}

py::bytes as_bytes(const std::vector<unsigned char>& bytes) {
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// A Collection whose recipe is its first member's (none before one is added).
struct PyCollection {
  bm::RankingOptions ranking;
  std::optional<bm::Collection<double, std::uint32_t>> held;
};

std::size_t member(const PyCollection& c, std::size_t i) {
  const std::size_t size = c.held ? c.held->size() : 0;
  if (i >= size) {
    throw py::index_error("member " + std::to_string(i) + " of a collection of " +
                          std::to_string(size));
  }
  return i;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "Bilateral maps for partial shape matching (van Kaick, Zhang, Hamarneh 2013), from the "
      "bilateral_map C++ header.";
  m.attr("__version__") = std::to_string(BILATERAL_MAP_VERSION_MAJOR) + "." +
                          std::to_string(BILATERAL_MAP_VERSION_MINOR) + "." +
                          std::to_string(BILATERAL_MAP_VERSION_PATCH);

  // ---- options
  py::class_<bm::MapOptions>(
      m, "MapOptions",
      "Map options: bins along the path, theta (path region width / delta), region ('path' or "
      "'fuzzy'), tau (fuzzy threshold), sides (1, or 2: left and right of p->q), across (bins of "
      "distance to the path).")
      .def(py::init([](std::size_t bins, double theta, const std::string& region, double tau,
                       std::size_t sides, std::size_t across) {
             bm::MapOptions o;
             o.bins = bins;
             o.theta = theta;
             o.region = region_of(region);
             o.tau = tau;
             o.sides = sides;
             o.across = across;
             return o;
           }),
           py::arg("bins") = 20, py::arg("theta") = 0.3, py::arg("region") = "path",
           py::arg("tau") = 0.3, py::arg("sides") = 1, py::arg("across") = 1)
      .def_static("paper", &bm::MapOptions::paper,
                  "The paper's layout (the defaults): 20 bins, theta 0.3.")
      .def_static("oriented", &bm::MapOptions::oriented,
                  "20 along x 2 sides x 2 across, theta 0.5: tells left from right.")
      .def_readwrite("bins", &bm::MapOptions::bins)
      .def_readwrite("theta", &bm::MapOptions::theta)
      .def_property(
          "region",
          [](const bm::MapOptions& o) { return o.region == bm::Region::path ? "path" : "fuzzy"; },
          [](bm::MapOptions& o, const std::string& r) { o.region = region_of(r); })
      .def_readwrite("tau", &bm::MapOptions::tau)
      .def_readwrite("sides", &bm::MapOptions::sides)
      .def_readwrite("across", &bm::MapOptions::across)
      .def("size", &bm::MapOptions::size, "Values per map: bins x sides x across.")
      .def("__repr__", [](const bm::MapOptions& o) {
        return "MapOptions(bins=" + std::to_string(o.bins) + ", theta=" + std::to_string(o.theta) +
               ", region='" + (o.region == bm::Region::path ? "path" : "fuzzy") +
               "', tau=" + std::to_string(o.tau) + ", sides=" + std::to_string(o.sides) +
               ", across=" + std::to_string(o.across) + ")";
      });

  // ---- mesh
  py::class_<Mesh, std::shared_ptr<Mesh>>(
      m, "Mesh", "A triangle mesh built once from NumPy arrays, then shared by every query.")
      .def(py::init([](const py::array& vertices, const py::array& faces,
                       const std::string& non_manifold, bool weld, double weld_distance,
                       const std::string& orientation, const std::string& graph,
                       std::size_t strip_depth) {
             require_rows_of_three(vertices, "vertices");
             if (vertices.dtype().kind() != 'f' ||
                 (vertices.dtype().itemsize() != 4 && vertices.dtype().itemsize() != 8)) {
               throw py::value_error("vertices must be float32 or float64, got dtype " +
                                     std::string(py::str(vertices.dtype())));
             }
             bm::BuildOptions options;
             options.non_manifold =
                 enum_of<bm::NonManifoldPolicy>(non_manifold,
                                                {{"reject", bm::NonManifoldPolicy::reject},
                                                 {"drop_faces", bm::NonManifoldPolicy::drop_faces}},
                                                "non_manifold");
             options.weld = weld;
             options.weld_distance = weld_distance;
             options.orientation =
                 enum_of<bm::Orientation>(orientation,
                                          {{"outward", bm::Orientation::outward},
                                           {"consistent", bm::Orientation::consistent}},
                                          "orientation");
             options.graph = enum_of<bm::Graph>(graph,
                                                {{"edges", bm::Graph::edges},
                                                 {"unfolded", bm::Graph::unfolded},
                                                 {"strips", bm::Graph::strips}},
                                                "graph");
             options.strip_depth = strip_depth;
             py::array_t<std::uint32_t> in_place;
             const std::vector<std::uint32_t> converted = faces_as_uint32(faces, in_place);
             const std::uint32_t* index =
                 converted.empty() ? (in_place ? in_place.data() : nullptr) : converted.data();
             const std::size_t count = static_cast<std::size_t>(3 * faces.shape(0));
             auto mesh = vertices.dtype().itemsize() == 4
                             ? build_from<float>(vertices, index, count, options)
                             : build_from<double>(vertices, index, count, options);
             return std::make_shared<Mesh>(value_or_raise(std::move(mesh)));
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("non_manifold") = "reject",
           py::arg("weld") = false, py::arg("weld_distance") = 0.0,
           py::arg("orientation") = "outward", py::arg("graph") = "edges",
           py::arg("strip_depth") = 3)
      .def_property_readonly("vertex_count", &Mesh::vertex_count)
      .def_property_readonly("face_count", &Mesh::face_count)
      .def_property_readonly("edge_count", &Mesh::edge_count)
      .def_property_readonly("component_count", &Mesh::component_count)
      .def_property_readonly("total_area", &Mesh::total_area)
      .def_property_readonly(
          "report", [](const Mesh& mesh) { return report_of(mesh.report()); },
          "What the build changed or found.")
      .def_property_readonly(
          "faces",
          [](const Mesh& mesh) {
            py::array_t<std::uint32_t> out(
                {static_cast<py::ssize_t>(mesh.face_count()), py::ssize_t{3}});
            auto f = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < mesh.face_count(); ++k) {
              const auto t = mesh.face_vertices(k);
              for (py::ssize_t c = 0; c < 3; ++c)
                f(static_cast<py::ssize_t>(k), c) = t[static_cast<std::size_t>(c)];
            }
            return out;
          },
          "The kept faces, oriented, as (face_count, 3) vertex ids.")
      .def_property_readonly(
          "face_areas", [](const Mesh& mesh) { return copy_of(mesh.face_areas()); },
          "Area of each kept face.")
      .def(
          "input_face",
          [](const Mesh& mesh, std::size_t f) {
            if (f >= mesh.face_count())
              throw py::value_error("face " + std::to_string(f) + " is out of range");
            return mesh.input_face(f);
          },
          py::arg("face"), "The caller's index of a kept face.");

  // ---- fields
  py::class_<Fields, std::shared_ptr<Fields>>(
      m, "Fields",
      "Distance fields of feature points: distances (k, vertex_count), sources, paths.")
      .def_property_readonly("sources", [](const Fields& f) { return copy_of(f.sources); })
      .def_property_readonly("distances",
                             [](const std::shared_ptr<Fields>& f) {
                               return view(f->vertex_distance.data(),
                                           {static_cast<py::ssize_t>(f->size()),
                                            static_cast<py::ssize_t>(f->vertex_count)},
                                           py::cast(f));
                             })
      .def("__len__", &Fields::size)
      .def(
          "path",
          [](const Fields& f, std::size_t i, long long target) {
            return copy_of(value_or_raise(f.path(i, vertex_id(target, "target"))));
          },
          py::arg("i"), py::arg("target"),
          "The shortest path from source i to target, source first (empty if unreachable).");

  // ---- map sets
  py::class_<MapSet, std::shared_ptr<MapSet>>(
      m, "MapSet", "A set of maps: values (count, size), states, and for pairwise sets the pairs.")
      .def_property_readonly("values",
                             [](const std::shared_ptr<MapSet>& s) {
                               return view(s->values.data(),
                                           {static_cast<py::ssize_t>(s->map_count()),
                                            static_cast<py::ssize_t>(s->values_per_map())},
                                           py::cast(s));
                             })
      .def_property_readonly("points", [](const MapSet& s) { return copy_of(s.points); })
      .def_property_readonly("states",
                             [](const MapSet& s) {
                               py::list out;
                               for (const auto state : s.states) out.append(state_name(state));
                               return out;
                             })
      .def_property_readonly("defined",
                             [](const MapSet& s) {
                               py::array_t<bool> out(static_cast<py::ssize_t>(s.states.size()));
                               for (std::size_t k = 0; k < s.states.size(); ++k)
                                 out.mutable_data()[k] = s.states[k] == bm::MapState::defined;
                               return out;
                             })
      .def_property_readonly("pairs",
                             [](const MapSet& s) {
                               if (!s.pairwise())
                                 throw py::value_error("single-point map sets have no pairs");
                               py::array_t<std::int64_t> out(
                                   {static_cast<py::ssize_t>(s.map_count()), py::ssize_t{2}});
                               auto p = out.mutable_unchecked<2>();
                               for (std::size_t k = 0; k < s.map_count(); ++k) {
                                 const auto [i, j] = s.pair_of(k);
                                 p(static_cast<py::ssize_t>(k), 0) = static_cast<std::int64_t>(i);
                                 p(static_cast<py::ssize_t>(k), 1) = static_cast<std::int64_t>(j);
                               }
                               return out;
                             })
      .def_property_readonly("pairwise", &MapSet::pairwise)
      .def_property_readonly("size", &MapSet::values_per_map)
      .def_property_readonly("sides", [](const MapSet& s) { return s.recipe.layout.sides; })
      .def_property_readonly("across", [](const MapSet& s) { return s.recipe.layout.across; })
      .def("__len__", &MapSet::map_count);

  // ---- geodesics and sampling
  m.def(
      "geodesic_distances",
      [](const Mesh& mesh, const py::object& sources, double bound) {
        const auto ids = vertex_list(sources, "source");
        auto d = without_gil([&] { return bm::geodesic_distances(mesh, ids, bound); });
        return copy_of(value_or_raise(std::move(d)));
      },
      py::arg("mesh"), py::arg("sources"),
      py::arg("bound") = std::numeric_limits<double>::infinity(),
      "Distances from the nearest source to every vertex (inf: unreachable or beyond the bound).");
  m.def(
      "shortest_path",
      [](const Mesh& mesh, long long source, long long target) {
        const std::uint32_t s = vertex_id(source, "source"), t = vertex_id(target, "target");
        auto path = without_gil([&] { return bm::shortest_path(mesh, s, t); });
        return copy_of(value_or_raise(std::move(path)));
      },
      py::arg("mesh"), py::arg("source"), py::arg("target"),
      "Vertex ids from source to target (empty if unreachable).");
  m.def(
      "farthest_point_fields",
      [](const Mesh& mesh, std::size_t count, long long seed, unsigned threads,
         const py::object& progress) {
        Progress p{progress, nullptr};
        bm::SamplingOptions options;
        options.seed = seed;
        const bm::Execution batch = batch_options(threads, p);
        auto fields =
            without_gil([&] { return bm::farthest_point_fields(mesh, count, options, batch); });
        return std::make_shared<Fields>(value_or_raise(std::move(fields), &p));
      },
      py::arg("mesh"), py::arg("count"), py::arg("seed") = -1, py::arg("threads") = 1,
      py::arg("progress") = py::none(),
      "Geodesic farthest-point sampling; the fields it computes are kept.");
  m.def(
      "geodesic_fields",
      [](const Mesh& mesh, const py::object& points, unsigned threads, const py::object& progress) {
        const auto ids = vertex_list(points, "point");
        Progress p{progress, nullptr};
        const bm::Execution batch = batch_options(threads, p);
        auto fields = without_gil([&] { return bm::geodesic_fields(mesh, ids, batch); });
        return std::make_shared<Fields>(value_or_raise(std::move(fields), &p));
      },
      py::arg("mesh"), py::arg("points"), py::arg("threads") = 1, py::arg("progress") = py::none(),
      "The distance fields of your own points.");

  // ---- maps
  m.def(
      "pair_map",
      [](const Mesh& mesh, long long p, long long q, const bm::MapOptions& options) {
        const std::uint32_t a = vertex_id(p, "p"), b = vertex_id(q, "q");
        auto map = without_gil([&] { return bm::pair_map(mesh, a, b, options); });
        auto d = value_or_raise(std::move(map));
        return py::make_tuple(copy_of(d.values), state_name(d.state));
      },
      py::arg("mesh"), py::arg("p"), py::arg("q"), py::arg("options") = bm::MapOptions{},
      "The map of the ordered pair (p, q): (values, state).");
  m.def(
      "pair_region",
      [](const Mesh& mesh, long long p, long long q, const bm::MapOptions& options) {
        const std::uint32_t a = vertex_id(p, "p"), b = vertex_id(q, "q");
        auto roi = without_gil([&] { return bm::pair_region(mesh, a, b, options); });
        auto r = value_or_raise(std::move(roi));
        py::dict out;
        out["state"] = state_name(r.state);
        out["delta"] = r.delta;
        out["path"] = copy_of(r.path);
        out["faces"] = copy_of(r.faces);
        out["bins"] = copy_of(r.face_bins);
        return out;
      },
      py::arg("mesh"), py::arg("p"), py::arg("q"), py::arg("options") = bm::MapOptions{},
      "The region of interest of (p, q): its faces (indices of the input triangles) with the bin "
      "of each, the path, "
      "delta, state.");
  m.def(
      "bilateral_maps",
      [](const Mesh& mesh, const Fields& fields, const bm::MapOptions& options, unsigned threads,
         const py::object& progress,
         const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>>&
             face_property) {
        std::vector<double> storage;
        const std::vector<double>* property = property_of(mesh, face_property, storage);
        Progress p{progress, nullptr};
        const bm::Execution batch = batch_options(threads, p);
        auto maps =
            without_gil([&] { return bm::bilateral_maps(mesh, fields, options, property, batch); });
        return std::make_shared<MapSet>(value_or_raise(std::move(maps), &p));
      },
      py::arg("mesh"), py::arg("fields"), py::arg("options") = bm::MapOptions{},
      py::arg("threads") = 1, py::arg("progress") = py::none(),
      py::arg("face_property") = py::none(),
      "All n(n-1) maps of the fields' sources, row by row (pairs gives (i, j) of each).");
  m.def(
      "geodesic_maps",
      [](const Mesh& mesh, const Fields& fields, double scale, std::size_t bins,
         double radius_reference) {
        const bm::GeodesicMapOptions options{scale, bins, radius_reference};
        auto maps = without_gil([&] { return bm::geodesic_maps(mesh, fields, options); });
        return std::make_shared<MapSet>(value_or_raise(std::move(maps)));
      },
      py::arg("mesh"), py::arg("fields"), py::arg("scale") = bm::GeodesicMapOptions{}.scale,
      py::arg("bins") = 20, py::arg("radius_reference") = 0.0,
      "The paper's single-point baseline: bins of d_p out to scale x the largest distance.");

  // ---- matching and retrieval
  m.def(
      "vote_correspondence",
      [](const MapSet& a, const MapSet& b, unsigned threads) {
        Progress p{py::none(), nullptr};
        const bm::Execution batch = batch_options(threads, p);
        auto matches = without_gil([&] { return bm::vote_correspondence(a, b, batch); });
        return matches_array(value_or_raise(std::move(matches)), true);
      },
      py::arg("a"), py::arg("b"), py::arg("threads") = 1,
      "Matches by voting (paper 4.1), best first: (k, 3) array of a, b, votes.");
  m.def(
      "consistent_correspondence",
      [](const MapSet& a, const Fields& fields_a, const MapSet& b, const Fields& fields_b,
         std::size_t candidates, double alpha, std::size_t rounds, std::size_t neighbours,
         unsigned threads) {
        Progress p{py::none(), nullptr};
        bm::ConsistentOptions options;
        options.candidates = candidates;
        options.alpha = alpha;
        options.rounds = rounds;
        options.neighbours = neighbours;
        const bm::Execution batch = batch_options(threads, p);
        auto matches = without_gil([&] {
          return bm::consistent_correspondence(a, fields_a, b, fields_b, options, batch);
        });
        auto found = value_or_raise(std::move(matches));
        std::vector<double> score;
        for (const auto& match : found) score.push_back(match.score);
        return py::make_tuple(matches_array(found, false), copy_of(score));
      },
      py::arg("a"), py::arg("fields_a"), py::arg("b"), py::arg("fields_b"),
      py::arg("candidates") = bm::ConsistentOptions{}.candidates,
      py::arg("alpha") = bm::ConsistentOptions{}.alpha,
      py::arg("rounds") = bm::ConsistentOptions{}.rounds,
      py::arg("neighbours") = bm::ConsistentOptions{}.neighbours, py::arg("threads") = 1,
      "Matches that fit together (eq. 2-3), best first: ((k, 2) array of a, b; scores in [0, 1]).");
  m.def(
      "dense_correspondence",
      [](const Mesh& a, const Mesh& b, const py::object& matches, bool mirror, std::size_t nearest,
         std::size_t rounds, bool surface_points, const std::string& search, unsigned threads) {
        Progress p{py::none(), nullptr};
        bm::DenseOptions options;
        options.mirror = mirror;
        options.nearest = nearest;
        options.rounds = rounds;
        options.surface_points = surface_points;
        if (search != "local" && search != "exact")
          throw py::value_error("search must be 'local' or 'exact', got '" + search + "'");
        options.search = search == "local" ? bm::Search::local : bm::Search::exact;
        const bm::Execution batch = batch_options(threads, p);
        // The array's vertex pairs are taken as of a -> b (an array has no provenance).
        const bm::Matches<double, std::uint32_t> list(match_list(matches), a.id(), b.id());
        auto found =
            without_gil([&] { return bm::dense_correspondence(a, b, list, options, batch); });
        py::dict out = dense_dict(value_or_raise(std::move(found)), surface_points);
        return out;
      },
      py::arg("a"), py::arg("b"), py::arg("matches"), py::arg("mirror") = false,
      py::arg("nearest") = bm::DenseOptions{}.nearest,
      py::arg("rounds") = bm::DenseOptions{}.rounds, py::arg("surface_points") = false,
      py::arg("search") = "local", py::arg("threads") = 1,
      "Every vertex of A mapped onto B from matches ((k, 2) of a, b, best first): a dict of "
      "image (-1: unmatched), confidence, face and barycentric (with surface_points; face -1: "
      "unmatched), landmarks, scale, rounds, offered, agreed, turned_over, low_confidence.");
  m.def(
      "nearest_correspondence",
      [](const MapSet& a, const MapSet& b) {
        auto matches =
            without_gil([&] { return bm::nearest_correspondence(a, b, bm::Execution{}); });
        auto found = value_or_raise(std::move(matches));
        std::vector<double> distance;
        for (const auto& match : found) distance.push_back(match.distance);
        return py::make_tuple(matches_array(found, false), copy_of(distance));
      },
      py::arg("a"), py::arg("b"),
      "The single-point baseline: ((k, 2) array of a, b; distances), nearest first.");
  m.def(
      "match",
      [](const Mesh& a, const Mesh& b, std::size_t samples, bool alike, std::size_t max_samples,
         bool oriented, bool dense, bool refine, std::size_t candidates, bool rival,
         bool regional_rival, bool rival_each_candidate, bool polish, bool spectral_flips,
         bool part_mirror, bool part_curvature, bool surface_points, unsigned threads,
         const py::object& progress) {
        Progress p{progress, nullptr};
        bm::MatchOptions options;
        options.samples = samples;
        options.alike = alike;
        options.max_samples = max_samples;
        if (!oriented) options.maps = bm::MapOptions::paper();
        options.dense = dense;
        options.refine = refine;
        options.candidates = candidates;
        options.rival = rival;
        options.regional_rival = regional_rival;
        options.rival_each_candidate = rival_each_candidate;
        options.polish = polish;
        options.spectral_flips = spectral_flips;
        options.part_mirror = part_mirror;
        options.part_curvature = part_curvature;
        options.dense_options.surface_points = surface_points;
        options.execution = batch_options(threads, p);
        auto found = without_gil([&] { return bm::match(a, b, options); });
        const auto c = value_or_raise(std::move(found), &p);
        std::vector<double> score;
        for (const auto& m : c.matches) score.push_back(m.score);
        py::dict out;
        out["matches"] = matches_array(c.matches, false);
        out["scores"] = copy_of(score);
        out["dense"] =
            dense ? py::object(dense_dict(c.dense, surface_points)) : py::object(py::none());
        out["refined"] = c.refined;
        out["samples"] = c.samples;
        out["samples_b"] = c.samples_b;
        out["sides"] = c.sides;
        out["signature_distance"] = c.signature_distance;
        out["curvature_distance"] = c.curvature_distance;
        out["rival"] = c.rival;
        out["regional_rival"] = c.regional_rival;
        out["spectral_flip"] = c.spectral_flip;
        out["part_mirror"] = c.part_mirror;
        out["coverage"] = c.coverage;
        out["low_confidence"] = c.low_confidence;
        return out;
      },
      py::arg("a"), py::arg("b"), py::arg("samples") = bm::MatchOptions{}.samples,
      py::arg("alike") = bm::MatchOptions{}.alike,
      py::arg("max_samples") = bm::MatchOptions{}.max_samples, py::arg("oriented") = true,
      py::arg("dense") = true, py::arg("refine") = true,
      py::arg("candidates") = bm::MatchOptions{}.candidates,
      py::arg("rival") = bm::MatchOptions{}.rival,
      py::arg("regional_rival") = bm::MatchOptions{}.regional_rival,
      py::arg("rival_each_candidate") = bm::MatchOptions{}.rival_each_candidate,
      py::arg("polish") = bm::MatchOptions{}.polish,
      py::arg("spectral_flips") = bm::MatchOptions{}.spectral_flips,
      py::arg("part_mirror") = bm::MatchOptions{}.part_mirror,
      py::arg("part_curvature") = bm::MatchOptions{}.part_curvature,
      py::arg("surface_points") = false, py::arg("threads") = 1, py::arg("progress") = py::none(),
      "Two meshes to their correspondence A -> B in one call (the library's match): a dict of "
      "matches ((k, 2) of a, b, best first), scores, dense (the dict of dense_correspondence, "
      "refined as a whole unless refine=False; None with dense=False), refined, samples and "
      "samples_b (on A and B: `samples` on the smaller shape, the larger at its spacing unless "
      "alike=False), sides (2 with oriented=True, 1 when a shape has orientation seams), "
      "signature_distance and curvature_distance (of the candidate kept, which is chosen by the "
      "second), rival and regional_rival (the kept map is the rival's, and the regional "
      "rival's: MatchOptions::regional_rival; each candidate's rivals are made unless "
      "rival_each_candidate=False, then the best one's alone; a whole pair's kept map is refined "
      "once more without the reach bound unless polish=False), spectral_flip (B's eigenfunction "
      "whose sign the kept map's flip turned, 0: none; MatchOptions::spectral_flips, unless "
      "spectral_flips=False), part_mirror (a small part's kept map is its mirror image's: "
      "MatchOptions::part_mirror, unless part_mirror=False; a small part's sparse matching is "
      "weighed by curvature unless part_curvature=False: MatchOptions::part_curvature), "
      "coverage (the share of A's area mapped) and low_confidence.");
  m.def(
      "retrieval_signature",
      [](const Mesh& mesh, std::size_t points, const bm::MapOptions& options, unsigned threads) {
        Progress p{py::none(), nullptr};
        const bm::Execution batch = batch_options(threads, p);
        auto signature =
            without_gil([&] { return bm::retrieval_signature(mesh, points, options, batch); });
        return std::make_shared<MapSet>(value_or_raise(std::move(signature)));
      },
      py::arg("mesh"), py::arg("points") = 20, py::arg("options") = bm::MapOptions{},
      py::arg("threads") = 1, "The maps of `points` farthest-point samples (paper 4.2).");
  m.def(
      "set_distance",
      [](const MapSet& a, const MapSet& b) {
        auto d = without_gil([&] { return bm::set_distance(a, b); });
        return value_or_raise(std::move(d));
      },
      py::arg("a"), py::arg("b"),
      "Eq. (5): the nearest-map distances summed both ways (inf if a side has no defined map).");
  m.def(
      "partial_distance",
      [](const MapSet& query, const MapSet& shape) {
        auto d = without_gil([&] { return bm::partial_distance(query, shape); });
        return value_or_raise(std::move(d));
      },
      py::arg("query"), py::arg("shape"),
      "The directed half of eq. (5), for partial queries: the mean over the query's maps of the "
      "distance to the shape's nearest map (inf if a side has no defined map).");
  m.def(
      "rank_collection",
      [](const MapSet& query, const std::vector<std::shared_ptr<MapSet>>& collection,
         const std::string& ranking, std::size_t neighbours, unsigned threads) {
        std::vector<MapSet> sets;
        for (const auto& s : collection) sets.push_back(*s);
        const bm::RankingOptions options = ranking_options(ranking, neighbours, 0);
        Progress p{py::none(), nullptr};
        const bm::Execution batch = batch_options(threads, p);
        auto ranked = without_gil([&] { return bm::rank_collection(query, sets, options, batch); });
        return ranked_arrays(value_or_raise(std::move(ranked)));
      },
      py::arg("query"), py::arg("collection"), py::arg("ranking") = "set_distance",
      py::arg("neighbours") = 10, py::arg("threads") = 1,
      "The collection by increasing score against the query: (indices, scores, distances: "
      "eq. (5), or partial_distance with ranking='partial').");

  // ---- collections and signature files
  py::class_<PyCollection>(
      m, "Collection",
      "Signatures held once, with each member's r_k, to rank queries against (the C++ "
      "Collection). Its recipe is its first member's; a collection file (bilateral_retrieve "
      "--save or --assemble) loads with Collection.load.")
      .def(py::init([](const std::string& ranking, std::size_t neighbours, std::size_t shortlist) {
             PyCollection c;
             c.ranking = ranking_options(ranking, neighbours, shortlist);
             bm::Status status = bm::detail::check_ranking(c.ranking);
             if (!status) raise(status);
             return c;
           }),
           py::arg("ranking") = "local_scaling", py::arg("neighbours") = 10,
           py::arg("shortlist") = 0)
      .def(
          "add",
          [](PyCollection& c, const MapSet& signature, const std::string& name, unsigned threads) {
            if (!c.held) c.held.emplace(bm::signature_recipe(signature), c.ranking);
            Progress p{py::none(), nullptr};
            const bm::Execution batch = batch_options(threads, p);
            bm::Status status = without_gil([&] { return c.held->add(signature, name, batch); });
            if (!status) {
              if (c.held->size() == 0) c.held.reset();  // the recipe was that signature's
              raise(status);
            }
          },
          py::arg("signature"), py::arg("name"), py::arg("threads") = 1,
          "Adds a signature of the collection's recipe under a name (a path, say).")
      .def(
          "rank",
          [](const PyCollection& c, const MapSet& query, unsigned threads, std::int64_t exclude) {
            if (!c.held) return ranked_arrays({});
            Progress p{py::none(), nullptr};
            const bm::Execution batch = batch_options(threads, p);
            const std::size_t left_out = exclude < 0 ? bm::npos : static_cast<std::size_t>(exclude);
            auto ranked = without_gil([&] { return c.held->rank(query, left_out, batch); });
            return ranked_arrays(value_or_raise(std::move(ranked)));
          },
          py::arg("query"), py::arg("threads") = 1, py::arg("exclude") = -1,
          "The members by increasing score against the query: (indices, scores, distances); "
          "exclude (a member's index) leaves that member out.")
      .def("__len__", [](const PyCollection& c) { return c.held ? c.held->size() : 0; })
      .def(
          "name", [](const PyCollection& c, std::size_t i) { return c.held->name(member(c, i)); },
          py::arg("i"))
      .def(
          "radius",
          [](const PyCollection& c, std::size_t i) { return c.held->radius(member(c, i)); },
          py::arg("i"), "r_k of member i.")
      .def(
          "signature",
          [](const PyCollection& c, std::size_t i) {
            return std::make_shared<MapSet>(c.held->signature(member(c, i)));
          },
          py::arg("i"))
      .def_property_readonly(
          "ranking",
          [](const PyCollection& c) {
            const char* names[] = {"set_distance", "local_scaling", "csls", "partial"};
            return std::string(names[static_cast<int>(c.ranking.ranking)]);
          })
      .def(
          "save",
          [](const PyCollection& c) {
            const bm::Collection<double, std::uint32_t> empty(bm::SignatureRecipe{}, c.ranking);
            auto bytes = bm::save_collection(c.held ? *c.held : empty);
            return as_bytes(value_or_raise(std::move(bytes)));
          },
          "The collection as the bytes of a collection file (.bmc).")
      .def_static(
          "load",
          [](const py::bytes& data) {
            const std::string raw = data;
            auto loaded = bm::load_collection<double, std::uint32_t>(
                reinterpret_cast<const unsigned char*>(raw.data()), raw.size());
            PyCollection c;
            c.held = value_or_raise(std::move(loaded));
            c.ranking = c.held->ranking();
            return c;
          },
          py::arg("data"), "A collection from the bytes of a collection file.");
  m.def(
      "save_signature",
      [](const MapSet& signature, const std::string& name) {
        return as_bytes(value_or_raise(bm::save_signature(signature, name)));
      },
      py::arg("signature"), py::arg("name") = "",
      "The bytes of a signature file (.bms) holding the signature and its shape's name.");
  m.def(
      "load_signature",
      [](const py::bytes& data) {
        const std::string raw = data;
        std::string name;
        auto loaded = bm::load_signature<double, std::uint32_t>(
            reinterpret_cast<const unsigned char*>(raw.data()), raw.size(), &name);
        return py::make_tuple(std::make_shared<MapSet>(value_or_raise(std::move(loaded))), name);
      },
      py::arg("data"), "(signature, name) from the bytes of a signature file.");
}
