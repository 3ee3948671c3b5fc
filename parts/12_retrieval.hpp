// ============================================================================================
// 12. Retrieval: set-to-set distance (paper Section 4.2, eq. 5), rankings, collections
// ============================================================================================
// parts/12_retrieval.hpp; the definitions: parts/12_retrieval_impl.hpp

// The signature of a shape: the bilateral maps of its `points` farthest-point samples.
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> retrieval_signature(const Mesh<Scalar, Index>& mesh,
                                                  std::size_t points = 20,
                                                  const MapOptions& options = {},
                                                  const Execution& execution = {});
// Eq. (5): sum over F1 of the distance to the nearest map of F2, plus the same from F2 to F1.
// Undefined maps take no part; +inf when either set has no defined map.
template <class Scalar, class Index>
Result<Scalar> set_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2);
// The directed half of eq. (5), for partial queries: the mean over the query's defined maps of
// the distance to the nearest defined map of the shape. A part of a shape finds its maps in the
// whole, while the whole's maps that the part lacks, which the other half of eq. (5) adds,
// count for nothing; the mean (not the sum) lets queries of different sizes compare. A query
// map with open bins (MapSet::open_bins: where its region may meet the part's boundary, and
// have lost surface) is compared on its other bins, both maps renormalised there, and takes no
// part when they hold less than a quarter of it; a query left with none is compared on all its
// bins. On watertight10's queries with 5 holes this lifted top-3 from 0.790 to 0.935
// (docs/evaluation.md). +inf when either set has no defined map.
template <class Scalar, class Index>
Result<Scalar> partial_distance(const MapSet<Scalar, Index>& query,
                                const MapSet<Scalar, Index>& shape);

// Hubness: under eq. (5) a few shapes lie near everything, so on a collection of unlike
// shapes they come up for every query (Radovanovic, Nanopoulos, Ivanovic 2010). Rescaling
// each distance by how far the two shapes usually are from their own neighbours removes most
// of it: r_k(x) is the mean eq. (5) distance from x to its k nearest other shapes.
enum class Ranking : std::uint8_t {
  set_distance,   // eq. (5) as it is: the paper's Table 1, the default
  local_scaling,  // D(q, x) / sqrt(r_k(q) r_k(x))  (Zelnik-Manor and Perona 2004)
  csls,           // D(q, x) - (r_k(q) + r_k(x)) / 2  (Conneau et al. 2018)
  // For queries that are parts of shapes: partial_distance(q, x), plus a quarter of the mean
  // distance from the better half of x's maps to their nearest in q (the part of x that q
  // has), both on the query maps' closed bins. Radii of the directed distance (the k nearest
  // members, towards or from a shape) made it worse on every collection tried (docs/evaluation.md),
  // so it has none: adding a shape costs nothing.
  partial,
};

struct RankingOptions {
  Ranking ranking = Ranking::set_distance;
  std::size_t neighbours = 10;  // k of r_k (1 to 1024)
  // 0: every shape's eq. (5) distance is computed. n > 0: only the n shapes whose summaries
  // are nearest get one (eq. (5) between the maps of the first 6 points of each signature:
  // a coarser farthest-point sampling); the others are left out of the ranking, and r_k is
  // taken over the n. In a collection of more than 8n shapes, the summaries are compared only
  // among the 8n nearest by a vector of 80 values per shape (the histograms of where its maps'
  // quantiles lie), so that a query or an addition scans the collection in milliseconds.
  std::size_t shortlist = 0;
  static RankingOptions paper() { return {}; }
  // The recommended ranking for collections (docs/evaluation.md): local scaling, k = 10.
  static RankingOptions hub_aware() {
    RankingOptions options;
    options.ranking = Ranking::local_scaling;
    return options;
  }
};

// One result of a ranking: the shape, the score it was ordered by (increasing; ties: lower
// shape), and its distance to the query (eq. (5); with Ranking::partial, partial_distance,
// which the score adds the shape's side to).
template <class Scalar>
struct Ranked {
  std::size_t shape = 0;
  Scalar score = 0;
  Scalar distance = 0;
};

// r_k of a shape from its eq. (5) distances to the other shapes: the mean of the k smallest
// finite ones (of all, if fewer); +inf when none is finite.
template <class Scalar>
Scalar neighbourhood_radius(std::vector<Scalar> distances, std::size_t k);
// The score of distance d between shapes of radii r_query and r_shape. A pair with a radius
// that is zero or infinite (a shape with k exact copies, a collection of one) keeps d.
template <class Scalar>
Scalar ranking_score(Scalar d, Scalar r_query, Scalar r_shape, Ranking ranking);

// The collection ordered by the ranking's score against the query. For local scaling and
// CSLS it first computes every pairwise distance of the collection (n(n-1)/2 eq. (5)
// distances): for repeated queries build a Collection once.
template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> rank_collection(
    const MapSet<Scalar, Index>& query, const std::vector<MapSet<Scalar, Index>>& collection,
    const RankingOptions& ranking = {}, const Execution& execution = {});

// How a collection's signatures are made, so that a query is made the same way.
struct SignatureRecipe {
  std::size_t points = 20;
  MapOptions maps;              // the layout of every signature's maps
  Graph graph = Graph::edges;   // the graph the meshes are built with (BuildOptions::graph)
  std::size_t strip_depth = 3;  // BuildOptions::strip_depth, for Graph::strips
  // The points of the queries' signatures (0: `points`). Members may be denser than queries:
  // a part's maps then find nearer ones in the whole (with 30-point members, 20-point queries
  // cut by 40% rank 0.855 top-3 on watertight10 against 0.800 with 20-point members,
  // docs/evaluation.md). Only the tools read it (a query can have any points).
  std::size_t query_points = 0;
};

// The recipe a signature was made with (its points and its maps' layout and graph): a
// collection of signatures read from files takes its first one's.
template <class Scalar, class Index>
SignatureRecipe signature_recipe(const MapSet<Scalar, Index>& set);

// One eq. (5) distance of a collection's build: between the member whose addition computed
// it and an earlier one.
template <class Scalar>
struct MemberDistance {
  std::size_t added = 0;
  std::size_t member = 0;
  Scalar distance = 0;
};

// Signatures held once, with each shape's k smallest distances to the others (its r_k), to
// be ranked against new shapes. Adding a shape computes its distances to the others (to the
// shortlist, with RankingOptions::shortlist; not at all for eq. (5), which needs no r_k).
// For a shape that already has k others it can only lower r_k: the new shape replaces the
// farthest of its k nearest when it is nearer; before that, r_k is the mean over all others.
template <class Scalar, class Index>
class Collection {
 public:
  Collection() = default;
  Collection(const SignatureRecipe& recipe, const RankingOptions& ranking);

  // Adds a signature made with the recipe (same points and layout), under a name of the
  // caller's (a file path, say). Fails, adding nothing, on another layout or a cancel.
  Status add(MapSet<Scalar, Index> signature, std::string name, const Execution& execution = {});
  // The shapes ranked against the query; `exclude` (a member's index) leaves that member out
  // of the ranking and of the query's r_k, to rank a member against the others.
  Result<std::vector<Ranked<Scalar>>> rank(const MapSet<Scalar, Index>& query,
                                           std::size_t exclude = npos,
                                           const Execution& execution = {}) const;

  std::size_t size() const noexcept { return signatures_.size(); }
  const MapSet<Scalar, Index>& signature(std::size_t i) const { return signatures_[i]; }
  const std::string& name(std::size_t i) const { return names_[i]; }
  Scalar radius(std::size_t i) const;  // r_k of member i
  const SignatureRecipe& recipe() const noexcept { return recipe_; }
  const RankingOptions& ranking() const noexcept { return ranking_; }
  // The shortlist of the queries (and adds) from now on; the radii stay as they were made.
  void set_shortlist(std::size_t shortlist) noexcept { ranking_.shortlist = shortlist; }

  // Building in blocks, for batch engines (docs/tools.md). insert() adds a signature as add()
  // does but computes no distance; distances(first, last) computes the ones add() computes for
  // members first..last-1, each against the members before it (so blocks of members can be
  // computed apart, on other machines); offer() gives each distance to the r_k of both its
  // members. Inserting every member, then offering every block's distances, in any order,
  // makes the collection add() makes, to the bit.
  Status insert(MapSet<Scalar, Index> signature, std::string name);
  Result<std::vector<MemberDistance<Scalar>>> distances(std::size_t first, std::size_t last,
                                                        const Execution& execution = {}) const;
  Status offer(const std::vector<MemberDistance<Scalar>>& distances);

 private:
  template <class S, class I>
  friend Result<std::vector<unsigned char>> save_collection(const Collection<S, I>& collection);
  template <class S, class I>
  friend Result<Collection<S, I>> load_collection(const unsigned char* bytes, std::size_t size);
  Result<std::vector<std::size_t>> candidates(const MapSet<Scalar, Index>& summary,
                                              const Scalar* vector, std::size_t exclude,
                                              std::size_t until, const Execution& execution) const;

  SignatureRecipe recipe_;
  RankingOptions ranking_;
  std::vector<MapSet<Scalar, Index>> signatures_;
  std::vector<std::string> names_;
  std::vector<std::vector<Scalar>> nearest_;      // per member: its k smallest distances, ascending
  std::vector<MapSet<Scalar, Index>> summaries_;  // per member: the shortlist's summary
  std::vector<Scalar> vectors_;  // per member, vector_length values: its summary vector
};
