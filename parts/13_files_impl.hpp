// --------------------------------------------------------------------------------------------
// 13. Signature files, definitions
// --------------------------------------------------------------------------------------------
// parts/13_files_impl.hpp; the declarations: parts/13_files.hpp

namespace detail {

// Version 2 (library 0.2): every map set carries its mesh id and its recipe. Version 3: a
// signature file also holds the name of its shape, so that a collection assembled from
// signature files names its members as one built in one process does; a collection file, the
// points of its queries. Version 2 files are still read (no name; queries of the members'
// points).
inline constexpr std::uint32_t oldest_format_version = 2, file_format_version = 3;
inline constexpr std::uint32_t byte_order_mark = 0x01020304;
inline constexpr std::size_t file_header_size = 40;
inline constexpr const char* signature_magic = "BMAPSIG\n";
inline constexpr const char* collection_magic = "BMAPCOL\n";

inline std::uint64_t fnv1a(const unsigned char* data, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ull;
  return hash;
}

// Little-endian, byte by byte, so files move between machines.
struct ByteWriter {
  std::vector<unsigned char> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u32(std::uint32_t v) {
    for (unsigned i = 0; i < 4; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (unsigned i = 0; i < 8; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  template <class Scalar>
  void scalar(Scalar v) {
    if constexpr (sizeof(Scalar) == 4) {
      std::uint32_t bits;
      std::memcpy(&bits, &v, 4);
      u32(bits);
    } else {
      f64(v);
    }
  }
  void text(const std::string& s) {
    u64(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
};

// Reads what ByteWriter wrote; every read checks that the bytes are there, and the first
// shortfall is kept as the error (later reads then fail quietly).
class ByteReader {
 public:
  ByteReader() = default;
  ByteReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t remaining() const noexcept { return size_ - at_; }
  const Status& status() const noexcept { return status_; }
  bool ok() const noexcept { return status_.ok(); }
  void fail(Status status) {
    if (status_) status_ = std::move(status);
  }
  bool take(std::size_t n, const char* what) {
    if (!status_) return false;
    if (remaining() < n) {
      fail(failure(Error::invalid_argument, "the file is truncated: ", what, " needs ", n,
                   " bytes at offset ", at_, ", ", remaining(), " are left"));
      return false;
    }
    return true;
  }
  std::uint64_t u(unsigned bytes, const char* what) {
    if (!take(bytes, what)) return 0;
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bytes; ++i) v |= std::uint64_t{data_[at_ + i]} << (8 * i);
    at_ += bytes;
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u(8, what);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  template <class Scalar>
  Scalar scalar(const char* what) {
    if constexpr (sizeof(Scalar) == 4) {
      const std::uint32_t bits = static_cast<std::uint32_t>(u(4, what));
      Scalar v;
      std::memcpy(&v, &bits, 4);
      return v;
    } else {
      return static_cast<Scalar>(f64(what));
    }
  }
  // A count of items of `item_bytes` each that must still fit in the file: a corrupted count
  // fails here instead of allocating.
  std::size_t count(std::size_t item_bytes, const char* what) {
    const std::uint64_t n = u(8, what);
    if (ok() && n > remaining() / std::max<std::size_t>(item_bytes, 1)) {
      fail(failure(Error::invalid_argument, "the file is truncated or corrupted: ", what, " is ", n,
                   ", but only ", remaining(), " bytes follow"));
      return 0;
    }
    return static_cast<std::size_t>(n);
  }
  std::string text(const char* what) {
    const std::size_t n = count(1, what);
    if (!ok()) return {};
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }

 private:
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t at_ = 0;
  Status status_;
};

template <class Scalar, class Index>
std::vector<unsigned char> envelope(const char* magic, const std::vector<unsigned char>& payload) {
  ByteWriter w;
  for (std::size_t i = 0; i < 8; ++i) w.u8(static_cast<std::uint8_t>(magic[i]));
  w.u32(file_format_version);
  w.u32(byte_order_mark);
  w.u32(BILATERAL_MAP_VERSION);
  w.u8(sizeof(Scalar));
  w.u8(sizeof(Index));
  w.u8(0);
  w.u8(0);
  w.u64(payload.size());
  w.u64(fnv1a(payload.data(), payload.size()));
  w.bytes.insert(w.bytes.end(), payload.begin(), payload.end());
  return std::move(w.bytes);
}

// Checks the header and the payload's length and hash; returns a reader on the payload and
// the file's format version.
template <class Scalar>
Result<std::pair<ByteReader, std::uint32_t>> open_envelope(const unsigned char* bytes,
                                                           std::size_t size, const char* magic,
                                                           const char* other_magic,
                                                           const char* kind) {
  if (bytes == nullptr && size > 0)
    return failure(Error::invalid_argument, "the ", kind, " bytes are null");
  if (size < file_header_size) {
    return failure(Error::invalid_argument, "the file is truncated: ", size,
                   " bytes, the header alone has ", file_header_size);
  }
  if (std::memcmp(bytes, magic, 8) != 0) {
    const bool other = std::memcmp(bytes, other_magic, 8) == 0;
    return failure(Error::invalid_argument, other ? "this is not a " : "not a bilateral_map ", kind,
                   other ? " file: it holds the other kind (signature or collection)"
                         : " file: its first 8 bytes differ");
  }
  ByteReader header(bytes + 8, file_header_size - 8);
  const std::uint64_t version = header.u(4, "the version"),
                      mark = header.u(4, "the byte-order mark");
  const std::uint64_t library = header.u(4, "the library version"),
                      scalar = header.u(1, "the scalar size");
  const std::uint64_t index = header.u(1, "the index size"),
                      reserved = header.u(2, "the reserved bytes");
  const std::uint64_t length = header.u(8, "the payload length"),
                      hash = header.u(8, "the payload hash");
  if (mark != byte_order_mark) {
    return failure(Error::invalid_argument, "the byte-order mark is ", mark, ", not ",
                   byte_order_mark, ": the file is corrupted or was not written by bilateral_map");
  }
  if (version == 1) {
    return failure(Error::invalid_argument, "file format version 1 (library version ", library,
                   ") does not record how its maps were made (region, theta, graph); this "
                   "library reads version ",
                   file_format_version, ": make the ", kind, " again");
  }
  if (version < oldest_format_version || version > file_format_version) {
    return failure(Error::invalid_argument, "file format version ", version, " (library version ",
                   library, ") is not a version this library reads (", oldest_format_version,
                   " to ", file_format_version, ")");
  }
  if (scalar != sizeof(Scalar)) {
    return failure(Error::invalid_argument, "the file holds ", scalar, "-byte scalars; this ", kind,
                   " type has ", sizeof(Scalar), "-byte ones (float is 4, double 8)");
  }
  if ((index != 1 && index != 2 && index != 4 && index != 8) || reserved != 0) {
    return failure(Error::invalid_argument, "the header is corrupted: index size ", index,
                   ", reserved bytes ", reserved);
  }
  if (length != size - file_header_size) {
    return failure(Error::invalid_argument, "the file is ",
                   length < size - file_header_size ? "too long" : "truncated",
                   ": the header announces ", length, " payload bytes, ", size - file_header_size,
                   " follow");
  }
  const unsigned char* payload = bytes + file_header_size;
  if (fnv1a(payload, size - file_header_size) != hash) {
    return failure(Error::invalid_argument,
                   "the file is corrupted: its payload does not match the hash in its header");
  }
  return std::pair<ByteReader, std::uint32_t>(ByteReader(payload, size - file_header_size),
                                              static_cast<std::uint32_t>(version));
}

// A map set's provenance and recipe, then its points, states and values.
template <class Scalar, class Index>
void write_map_set(ByteWriter& w, const MapSet<Scalar, Index>& set) {
  const MapRecipe& r = set.recipe;
  w.u64(set.mesh_id);
  w.u8(static_cast<std::uint8_t>(r.kind));
  w.u64(r.layout.bins);
  w.u64(r.layout.sides);
  w.u64(r.layout.across);
  w.u8(static_cast<std::uint8_t>(r.layout.region));
  w.f64(r.layout.theta);
  w.f64(r.layout.tau);
  w.f64(r.geodesic.scale);
  w.f64(r.geodesic.radius_reference);
  w.u8(static_cast<std::uint8_t>(r.graph));
  w.u64(r.strip_depth);
  w.u8(r.face_property ? 1 : 0);
  w.u64(set.points.size());
  for (Index p : set.points) w.u64(static_cast<std::uint64_t>(p));
  for (MapState s : set.states) w.u8(static_cast<std::uint8_t>(s));
  for (Scalar v : set.values) w.scalar(v);
}

// A recipe as written, checked: one the library makes (check_map_options), known enums, a
// strip depth only on the strips graph, a positive scale and a radius reference >= 0.
inline MapRecipe read_recipe(ByteReader& r) {
  MapRecipe recipe;
  const std::uint64_t kind = r.u(1, "the maps' kind");
  recipe.layout.bins = static_cast<std::size_t>(r.u(8, "the bins"));
  recipe.layout.sides = static_cast<std::size_t>(r.u(8, "the sides"));
  recipe.layout.across = static_cast<std::size_t>(r.u(8, "the across bins"));
  const std::uint64_t region = r.u(1, "the region");
  recipe.layout.theta = r.f64("theta");
  recipe.layout.tau = r.f64("tau");
  recipe.geodesic.scale = r.f64("the geodesic scale");
  recipe.geodesic.radius_reference = r.f64("the radius reference");
  const std::uint64_t graph = r.u(1, "the graph");
  recipe.strip_depth = static_cast<std::size_t>(r.u(8, "the strip depth"));
  const std::uint64_t property = r.u(1, "the property flag");
  if (!r.ok()) return recipe;
  const bool strips = graph == static_cast<std::uint64_t>(Graph::strips);
  const bool depth_ok =
      strips ? recipe.strip_depth >= 2 && recipe.strip_depth <= 8 : recipe.strip_depth == 0;
  if (kind > 1 || region > 1 || graph > 2 || !depth_ok || property > 1) {
    r.fail(failure(Error::invalid_argument, "the maps' recipe is invalid: kind ", kind, ", region ",
                   region, ", graph ", graph, ", strip depth ", recipe.strip_depth,
                   ", property flag ", property));
    return recipe;
  }
  recipe.kind = static_cast<MapKind>(kind);
  recipe.layout.region = static_cast<Region>(region);
  recipe.graph = static_cast<Graph>(graph);
  recipe.face_property = property == 1;
  Status status = check_map_options(recipe.layout);
  if (status) status = check_positive("the geodesic scale", recipe.geodesic.scale);
  if (status) status = check_non_negative("the radius reference", recipe.geodesic.radius_reference);
  if (status && recipe.kind == MapKind::single_point && recipe.layout.size() != recipe.layout.bins)
    status = failure(Error::invalid_argument, "single-point maps have 1 side and 1 across bin");
  if (!status)
    r.fail(failure(Error::invalid_argument, "the maps' recipe is invalid: ", status.message()));
  recipe.geodesic.bins = recipe.layout.bins;
  return recipe;
}

// A map set as written, checked value by value: a recipe the library can make, points the
// Index type holds, known states, finite non-negative values, zero for undefined maps.
template <class Scalar, class Index>
MapSet<Scalar, Index> read_map_set(ByteReader& r) {
  MapSet<Scalar, Index> set;
  set.mesh_id = r.u(8, "the mesh id");
  set.recipe = read_recipe(r);
  const std::size_t n = r.count(8, "the point count");
  if (!r.ok()) return set;
  set.points.resize(n);
  for (std::size_t i = 0; i < n && r.ok(); ++i) {
    const std::uint64_t p = r.u(8, "a point");
    if (r.ok() && p >= static_cast<std::uint64_t>(std::numeric_limits<Index>::max())) {
      r.fail(failure(Error::too_large, "point ", i, " is vertex ", p,
                     ", which the index type cannot hold"));
    }
    set.points[i] = static_cast<Index>(p);
  }
  const std::size_t size = set.values_per_map();
  const std::size_t count = set.pairwise() ? (n < 2 ? 0 : n * (n - 1)) : n;
  if (!r.ok() || !r.take(count, "the map states") || !r.take(count * size, "the map values"))
    return set;
  set.states.resize(count);
  for (std::size_t k = 0; k < count && r.ok(); ++k) {
    const std::uint64_t s = r.u(1, "a map state");
    if (s > static_cast<std::uint64_t>(MapState::empty_region)) {
      r.fail(failure(Error::invalid_argument, "map ", k, " has state ", s,
                     ", which is none of the four"));
    }
    set.states[k] = static_cast<MapState>(s);
  }
  if (!r.ok() || !r.take(count * size * sizeof(Scalar), "the map values")) return set;
  set.values.resize(count * size);
  for (std::size_t i = 0; i < set.values.size() && r.ok(); ++i) {
    const Scalar v = r.scalar<Scalar>("a map value");
    const bool defined = set.states[i / size] == MapState::defined;
    if (!std::isfinite(v) || v < 0 || (!defined && v != 0)) {
      r.fail(failure(Error::invalid_argument, "value ", i % size, " of map ", i / size, " is ", v,
                     defined ? ": values are finite and >= 0" : ": an undefined map is all zero"));
    }
    set.values[i] = v;
  }
  return set;
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_signature(const MapSet<Scalar, Index>& signature,
                                                  const std::string& name) {
  Status status = detail::check_map_set(signature, "the signature");
  if (!status) return status;
  detail::ByteWriter w;
  detail::write_map_set(w, signature);
  w.text(name);
  return detail::envelope<Scalar, Index>(detail::signature_magic, w.bytes);
}

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> load_signature(const unsigned char* bytes, std::size_t size,
                                             std::string* name) {
  auto opened = detail::open_envelope<Scalar>(bytes, size, detail::signature_magic,
                                              detail::collection_magic, "signature");
  if (!opened) return opened.status();
  detail::ByteReader& r = opened->first;
  MapSet<Scalar, Index> set = detail::read_map_set<Scalar, Index>(r);
  std::string named = opened->second >= 3 ? r.text("the shape's name") : std::string();
  if (r.ok() && r.remaining() > 0) {
    r.fail(detail::failure(Error::invalid_argument, "the file is corrupted: ", r.remaining(),
                           " bytes follow the ", opened->second >= 3 ? "name" : "map set"));
  }
  if (!r.ok()) return r.status();
  if (name) *name = std::move(named);
  return set;
}

template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_collection(const Collection<Scalar, Index>& collection) {
  Status status = detail::check_collection(collection.recipe_, collection.ranking_);
  if (!status) return status;
  detail::ByteWriter w;
  const SignatureRecipe& recipe = collection.recipe_;
  w.u64(recipe.points);
  w.u64(recipe.maps.bins);
  w.u64(recipe.maps.sides);
  w.u64(recipe.maps.across);
  w.u8(static_cast<std::uint8_t>(recipe.maps.region));
  w.f64(recipe.maps.theta);
  w.f64(recipe.maps.tau);
  w.u8(static_cast<std::uint8_t>(recipe.graph));
  w.u64(recipe.strip_depth);
  w.u64(recipe.query_points);
  w.u8(static_cast<std::uint8_t>(collection.ranking_.ranking));
  w.u64(collection.ranking_.neighbours);
  w.u64(collection.ranking_.shortlist);
  w.u64(collection.size());
  for (std::size_t i = 0; i < collection.size(); ++i) {
    w.text(collection.names_[i]);
    detail::write_map_set(w, collection.signatures_[i]);
    w.u64(collection.nearest_[i].size());
    for (Scalar d : collection.nearest_[i]) w.scalar(d);
  }
  return detail::envelope<Scalar, Index>(detail::collection_magic, w.bytes);
}

template <class Scalar, class Index>
Result<Collection<Scalar, Index>> load_collection(const unsigned char* bytes, std::size_t size) {
  auto opened = detail::open_envelope<Scalar>(bytes, size, detail::collection_magic,
                                              detail::signature_magic, "collection");
  if (!opened) return opened.status();
  detail::ByteReader& r = opened->first;
  SignatureRecipe recipe;
  RankingOptions ranking;
  recipe.points = static_cast<std::size_t>(r.u(8, "the recipe's points"));
  recipe.maps.bins = static_cast<std::size_t>(r.u(8, "the recipe's bins"));
  recipe.maps.sides = static_cast<std::size_t>(r.u(8, "the recipe's sides"));
  recipe.maps.across = static_cast<std::size_t>(r.u(8, "the recipe's across bins"));
  const std::uint64_t region = r.u(1, "the recipe's region");
  recipe.maps.theta = r.f64("the recipe's theta");
  recipe.maps.tau = r.f64("the recipe's tau");
  const std::uint64_t graph = r.u(1, "the recipe's graph");
  recipe.strip_depth = static_cast<std::size_t>(r.u(8, "the recipe's strip depth"));
  if (opened->second >= 3)
    recipe.query_points = static_cast<std::size_t>(r.u(8, "the recipe's query points"));
  const std::uint64_t method = r.u(1, "the ranking");
  ranking.neighbours = static_cast<std::size_t>(r.u(8, "the ranking's neighbours"));
  ranking.shortlist = static_cast<std::size_t>(r.u(8, "the ranking's shortlist"));
  if (!r.ok()) return r.status();
  recipe.maps.region = static_cast<Region>(region);
  recipe.graph = static_cast<Graph>(graph);
  ranking.ranking = static_cast<Ranking>(method);
  Status status = region > 1 || graph > 2 || method > 3
                      ? detail::failure(Error::invalid_argument,
                                        "the collection's recipe or ranking is invalid: region ",
                                        region, ", graph ", graph, ", strip depth ",
                                        recipe.strip_depth, ", ranking ", method)
                      : detail::check_collection(recipe, ranking);
  if (!status) return status;
  Collection<Scalar, Index> collection(recipe, ranking);
  const std::size_t count = r.count(1, "the shape count");
  for (std::size_t i = 0; i < count && r.ok(); ++i) {
    std::string name = r.text("a shape's name");
    MapSet<Scalar, Index> signature = detail::read_map_set<Scalar, Index>(r);
    std::vector<Scalar> nearest(r.count(sizeof(Scalar), "a shape's neighbour count"));
    for (Scalar& d : nearest) d = r.scalar<Scalar>("a neighbour distance");
    if (!r.ok()) break;
    const bool sorted = std::is_sorted(nearest.begin(), nearest.end());
    const bool valid = std::all_of(nearest.begin(), nearest.end(),
                                   [](Scalar d) { return std::isfinite(d) && d >= 0; });
    if (nearest.size() > ranking.neighbours || !sorted || !valid) {
      return detail::failure(Error::invalid_argument, "shape ", i, " ('", name,
                             "') has an invalid list of ", nearest.size(),
                             " neighbour distances (at most ", ranking.neighbours,
                             ", ascending, finite, >= 0)");
    }
    status =
        detail::check_member(recipe, signature, "shape " + std::to_string(i) + " ('" + name + "')");
    if (!status) return status;
    collection.summaries_.push_back(detail::signature_summary(signature));
    detail::append_summary_vector(signature, collection.vectors_);
    collection.signatures_.push_back(std::move(signature));
    collection.names_.push_back(std::move(name));
    collection.nearest_.push_back(std::move(nearest));
  }
  if (r.ok() && r.remaining() > 0) {
    r.fail(detail::failure(Error::invalid_argument, "the file is corrupted: ", r.remaining(),
                           " bytes follow the last shape"));
  }
  if (!r.ok()) return r.status();
  return collection;
}
