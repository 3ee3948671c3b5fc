// --------------------------------------------------------------------------------------------
// 15. Spectral basis, definitions
// --------------------------------------------------------------------------------------------
// parts/15_spectral_impl.hpp; the declarations: parts/15_spectral.hpp

namespace detail {

// The discretised operator on the vertices that lie on a face (its rows): the stiffness L by
// its entries (i, j, value) with i >= j, duplicates summed later, and the lumped mass.
struct Operator {
  std::vector<Id> vertex_of_row;
  std::vector<Id> row_of_vertex;  // no_id for a vertex in no face
  std::vector<std::array<std::size_t, 2>> at;
  std::vector<double> value;
  std::vector<double> mass;
  std::size_t size() const noexcept { return vertex_of_row.size(); }
};

// The faces the operator is made of: those of the pieces (faces joined by an edge or a vertex)
// that hold at least 1e-9 of the area. A speck has eigenvalues of its own that its few
// rounding errors decide, the constant one among them; it gets no rows (0 in every vector).
template <class Scalar, class Index>
std::vector<char> operator_faces(const Mesh<Scalar, Index>& mesh) {
  UnionFind pieces(mesh.vertex_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    pieces.unite(mesh.corner(f, 0), mesh.corner(f, 1));
    pieces.unite(mesh.corner(f, 0), mesh.corner(f, 2));
  }
  std::vector<double> area(mesh.vertex_count(), 0.0);
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    area[pieces.find(mesh.corner(f, 0))] += static_cast<double>(mesh.face_area(f));
  const double least = 1e-9 * static_cast<double>(mesh.total_area());
  std::vector<char> kept(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    kept[f] = area[pieces.find(mesh.corner(f, 0))] >= least;
  return kept;
}

// Cotangent stiffness and lumped mass of the mesh scaled to area 1, in the mesh's frame.
template <class Scalar, class Index>
Operator cotangent_operator(const Mesh<Scalar, Index>& mesh) {
  Operator op;
  const std::vector<char> kept = operator_faces(mesh);
  op.row_of_vertex.assign(mesh.vertex_count(), no_id);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3 && kept[f]; ++k) {
      const Id v = mesh.corner(f, k);
      if (op.row_of_vertex[v] != no_id) continue;
      op.row_of_vertex[v] = static_cast<Id>(op.vertex_of_row.size());
      op.vertex_of_row.push_back(v);
    }
  }
  op.mass.assign(op.size(), 0.0);
  const double unit = mesh.unit();
  const double to_area_one = 1 / (static_cast<double>(mesh.total_area()) / (unit * unit));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (!kept[f]) continue;
    Vec3 x[3];
    Id row[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = frame_point(mesh, mesh.corner(f, k));
      row[k] = op.row_of_vertex[mesh.corner(f, k)];
    }
    Vec3 edge[3];  // edge[k]: the one opposite corner k
    double squares = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 &from = x[(k + 1) % 3], &to = x[(k + 2) % 3];
      edge[k] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
      squares += edge[k][0] * edge[k][0] + edge[k][1] * edge[k][1] + edge[k][2] * edge[k][2];
    }
    const Vec3 normal = cross(edge[2], edge[1]);
    const double area =
        0.5 * std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    // cot of the angle at corner k is -e_i.e_j / (2 A) over the two other edges: the local
    // stiffness is the Gram matrix of the edges over 4A, positive semidefinite for any A > 0.
    // A sliver (smallest angle below about 1e-4 degrees) is taken at that area.
    const double clamped = std::max(area, 1e-6 * squares);
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double dot =
          edge[i][0] * edge[j][0] + edge[i][1] * edge[j][1] + edge[i][2] * edge[j][2];
      const double w = -dot / (4 * clamped);  // (cot of the angle at k) / 2
      const Id a = std::max(row[i], row[j]), b = std::min(row[i], row[j]);
      op.at.push_back({a, b});
      op.value.push_back(-w);
      op.at.push_back({row[i], row[i]});
      op.value.push_back(w);
      op.at.push_back({row[j], row[j]});
      op.value.push_back(w);
      op.mass[row[k]] += area * to_area_one / 3;
    }
  }
  return op;
}

// The rows' neighbours through the stiffness' off-diagonal entries, as compressed rows.
inline void row_graph(const Operator& op, std::vector<std::size_t>& start,
                      std::vector<Id>& neighbour) {
  const std::size_t n = op.size();
  start.assign(n + 1, 0);
  for (const auto& e : op.at) {
    if (e[0] == e[1]) continue;
    ++start[e[0] + 1];
    ++start[e[1] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  neighbour.resize(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const auto& e : op.at) {
    if (e[0] == e[1]) continue;
    neighbour[fill[e[0]]++] = static_cast<Id>(e[1]);
    neighbour[fill[e[1]]++] = static_cast<Id>(e[0]);
  }
}

// A nested-dissection order of the rows by coordinate bisection: a set is split at the
// median of its longest extent, the vertices of the smaller side that touch the other side
// are its separator, and the order is the two halves' (recursively), then the separator. A
// factor's fill stays within the separators' fronts: O(n log n) entries on a surface.
class Dissection {
 public:
  Dissection(const std::vector<Vec3>& position, const std::vector<std::size_t>& start,
             const std::vector<Id>& neighbour)
      : position_(position), start_(start), neighbour_(neighbour), side_(position.size(), 0) {}

  std::vector<Id> order() {
    std::vector<Id> all(position_.size());
    std::iota(all.begin(), all.end(), Id{0});
    order_.clear();
    split(all);
    return std::move(order_);
  }

 private:
  static constexpr std::size_t leaf = 64;
  void split(std::vector<Id> set) {
    if (set.size() <= leaf) {
      order_.insert(order_.end(), set.begin(), set.end());
      return;
    }
    std::size_t axis = 0;
    double widest = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      double low = infinity<double>(), high = -infinity<double>();
      for (const Id v : set)
        low = std::min(low, position_[v][k]), high = std::max(high, position_[v][k]);
      if (high - low > widest) widest = high - low, axis = k;
    }
    const auto middle = set.begin() + static_cast<std::ptrdiff_t>(set.size() / 2);
    std::nth_element(set.begin(), middle, set.end(), [&](Id a, Id b) {
      return position_[a][axis] != position_[b][axis] ? position_[a][axis] < position_[b][axis]
                                                      : a < b;
    });
    std::vector<Id> left(set.begin(), middle), right(middle, set.end());
    for (const Id v : left) side_[v] = 1;
    for (const Id v : right) side_[v] = 2;
    std::vector<Id> touch_left, touch_right;  // vertices of each side next to the other
    for (const std::vector<Id>* part : {&left, &right}) {
      const std::uint8_t own = part == &left ? 1 : 2, other = part == &left ? 2 : 1;
      for (const Id v : *part) {
        for (std::size_t p = start_[v]; p < start_[v + 1]; ++p) {
          if (side_[neighbour_[p]] == other) {
            (own == 1 ? touch_left : touch_right).push_back(v);
            break;
          }
        }
      }
    }
    const bool cut_left = touch_left.size() <= touch_right.size();
    const std::vector<Id>& separator = cut_left ? touch_left : touch_right;
    for (const Id v : set) side_[v] = 0;
    for (const Id v : separator) side_[v] = 3;
    std::vector<Id>& cut = cut_left ? left : right;
    cut.erase(std::remove_if(cut.begin(), cut.end(), [&](Id v) { return side_[v] == 3; }),
              cut.end());
    for (const Id v : separator) side_[v] = 0;
    split(std::move(left));
    split(std::move(right));
    order_.insert(order_.end(), separator.begin(), separator.end());
  }

  const std::vector<Vec3>& position_;
  const std::vector<std::size_t>& start_;
  const std::vector<Id>& neighbour_;
  std::vector<std::uint8_t> side_;
  std::vector<Id> order_;
};

// L L^T of a symmetric positive definite matrix given by its upper triangle column by column
// (column k: rows i <= k), up-looking (row k of L by a sparse triangular solve along the
// elimination tree; Davis, "Direct Methods for Sparse Linear Systems", 2006, sections 4.1-4.6).
// L is kept by columns, each column's diagonal first.
class SparseCholesky {
 public:
  // False when the matrix is not positive definite.
  bool factor(std::size_t n, const std::vector<std::size_t>& start, const std::vector<Id>& row,
              const std::vector<double>& value) {
    n_ = n;
    elimination_tree(start, row);
    count_columns(start, row);
    return numeric(start, row, value);
  }
  std::size_t size() const noexcept { return n_; }
  std::size_t nonzeros() const noexcept { return lx_.size(); }
  // Solves L L^T x = b in place for `width` right-hand sides stored row by row (b[i * width + c]).
  void solve(double* b, std::size_t width) const;

 private:
  void elimination_tree(const std::vector<std::size_t>& start, const std::vector<Id>& row);
  std::size_t row_pattern(std::size_t k, const std::vector<std::size_t>& start,
                          const std::vector<Id>& row);
  void count_columns(const std::vector<std::size_t>& start, const std::vector<Id>& row);
  bool numeric(const std::vector<std::size_t>& start, const std::vector<Id>& row,
               const std::vector<double>& value);

  std::size_t n_ = 0;
  std::vector<Id> parent_, stack_, mark_;
  std::vector<std::size_t> lp_;
  std::vector<Id> li_;
  std::vector<double> lx_;
};

inline void SparseCholesky::elimination_tree(const std::vector<std::size_t>& start,
                                             const std::vector<Id>& row) {
  parent_.assign(n_, no_id);
  std::vector<Id> ancestor(n_, no_id);
  for (std::size_t k = 0; k < n_; ++k) {
    for (std::size_t p = start[k]; p < start[k + 1]; ++p) {
      for (Id i = row[p]; i != no_id && i < k;) {
        const Id next = ancestor[i];
        ancestor[i] = static_cast<Id>(k);
        if (next == no_id) parent_[i] = static_cast<Id>(k);
        i = next;
      }
    }
  }
}

// The columns of row k of L, into stack_[top, n): each row of A's column k climbs the tree to
// a marked vertex, so the pattern comes in an order in which every column's updates are done.
inline std::size_t SparseCholesky::row_pattern(std::size_t k, const std::vector<std::size_t>& start,
                                               const std::vector<Id>& row) {
  std::size_t top = n_;
  const Id stamp = static_cast<Id>(k);
  mark_[k] = stamp;
  for (std::size_t p = start[k]; p < start[k + 1]; ++p) {
    std::size_t length = 0;
    for (Id i = row[p]; i < k && mark_[i] != stamp; i = parent_[i]) {
      stack_[length++] = i;  // the path, leaf first, at the bottom of stack_
      mark_[i] = stamp;
    }
    while (length > 0) stack_[--top] = stack_[--length];
  }
  return top;
}

inline void SparseCholesky::count_columns(const std::vector<std::size_t>& start,
                                          const std::vector<Id>& row) {
  stack_.assign(n_, 0);
  mark_.assign(n_, no_id);
  std::vector<std::size_t> count(n_, 1);  // the diagonal
  for (std::size_t k = 0; k < n_; ++k) {
    for (std::size_t t = row_pattern(k, start, row); t < n_; ++t) ++count[stack_[t]];
  }
  lp_.assign(n_ + 1, 0);
  for (std::size_t j = 0; j < n_; ++j) lp_[j + 1] = lp_[j] + count[j];
}

inline bool SparseCholesky::numeric(const std::vector<std::size_t>& start,
                                    const std::vector<Id>& row, const std::vector<double>& value) {
  li_.assign(lp_[n_], 0);
  lx_.assign(lp_[n_], 0.0);
  std::vector<std::size_t> next(lp_.begin(), lp_.end() - 1);
  std::vector<double> x(n_, 0.0);
  mark_.assign(n_, no_id);
  for (std::size_t k = 0; k < n_; ++k) {
    const std::size_t top = row_pattern(k, start, row);
    for (std::size_t p = start[k]; p < start[k + 1]; ++p) x[row[p]] = value[p];
    double d = x[k];
    x[k] = 0;
    for (std::size_t t = top; t < n_; ++t) {
      const Id i = stack_[t];
      const double lki = x[i] / lx_[lp_[i]];
      x[i] = 0;
      for (std::size_t p = lp_[i] + 1; p < next[i]; ++p) x[li_[p]] -= lx_[p] * lki;
      d -= lki * lki;
      li_[next[i]] = static_cast<Id>(k);
      lx_[next[i]++] = lki;
    }
    if (!(d > 0)) return false;
    li_[next[k]] = static_cast<Id>(k);
    lx_[next[k]++] = std::sqrt(d);
  }
  return true;
}

inline void SparseCholesky::solve(double* b, std::size_t width) const {
  for (std::size_t j = 0; j < n_; ++j) {  // L y = b, by columns
    double* bj = b + j * width;
    const double diagonal = lx_[lp_[j]];
    for (std::size_t c = 0; c < width; ++c) bj[c] /= diagonal;
    for (std::size_t p = lp_[j] + 1; p < lp_[j + 1]; ++p) {
      double* bi = b + std::size_t{li_[p]} * width;
      for (std::size_t c = 0; c < width; ++c) bi[c] -= lx_[p] * bj[c];
    }
  }
  for (std::size_t j = n_; j-- > 0;) {  // L^T x = y
    double* bj = b + j * width;
    for (std::size_t p = lp_[j] + 1; p < lp_[j + 1]; ++p) {
      const double* bi = b + std::size_t{li_[p]} * width;
      for (std::size_t c = 0; c < width; ++c) bj[c] -= lx_[p] * bi[c];
    }
    const double diagonal = lx_[lp_[j]];
    for (std::size_t c = 0; c < width; ++c) bj[c] /= diagonal;
  }
}

// Eigenvalues (ascending) and eigenvectors (columns of `vectors`, n x n row by row) of a dense
// symmetric matrix `a` (n x n, row by row; overwritten): Householder reduction to tridiagonal
// form, then the implicit QL method (tred2 and tql2 of EISPACK, as JAMA has them). JAMA walks
// its matrix down the columns; here the matrix is kept by columns (v[j * n + i] is entry i, j:
// for the symmetric input, the same array as by rows), so that those walks are contiguous and
// the eigenvectors come out one after the other. The arithmetic is JAMA's, in its order.
inline void householder_tridiagonal(std::size_t n, std::vector<double>& v, std::vector<double>& d,
                                    std::vector<double>& e) {
  auto at = [&](std::size_t i, std::size_t j) -> double& { return v[j * n + i]; };
  for (std::size_t j = 0; j < n; ++j) d[j] = at(n - 1, j);
  for (std::size_t i = n - 1; i > 0; --i) {
    double scale = 0, h = 0;
    for (std::size_t k = 0; k < i; ++k) scale += std::abs(d[k]);
    if (scale == 0) {
      e[i] = d[i - 1];
      for (std::size_t j = 0; j < i; ++j) d[j] = at(i - 1, j), at(i, j) = 0, at(j, i) = 0;
    } else {
      for (std::size_t k = 0; k < i; ++k) d[k] /= scale, h += d[k] * d[k];
      double f = d[i - 1], g = std::sqrt(h);
      if (f > 0) g = -g;
      e[i] = scale * g;
      h -= f * g;
      d[i - 1] = f - g;
      for (std::size_t j = 0; j < i; ++j) e[j] = 0;
      for (std::size_t j = 0; j < i; ++j) {
        f = d[j];
        at(j, i) = f;
        g = e[j] + at(j, j) * f;
        for (std::size_t k = j + 1; k < i; ++k) g += at(k, j) * d[k], e[k] += at(k, j) * f;
        e[j] = g;
      }
      f = 0;
      for (std::size_t j = 0; j < i; ++j) e[j] /= h, f += e[j] * d[j];
      const double hh = f / (h + h);
      for (std::size_t j = 0; j < i; ++j) e[j] -= hh * d[j];
      for (std::size_t j = 0; j < i; ++j) {
        f = d[j], g = e[j];
        for (std::size_t k = j; k < i; ++k) at(k, j) -= f * e[k] + g * d[k];
        d[j] = at(i - 1, j);
        at(i, j) = 0;
      }
    }
    d[i] = h;
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {  // accumulate the transformations
    at(n - 1, i) = at(i, i);
    at(i, i) = 1;
    const double h = d[i + 1];
    if (h != 0) {
      for (std::size_t k = 0; k <= i; ++k) d[k] = at(k, i + 1) / h;
      for (std::size_t j = 0; j <= i; ++j) {
        double g = 0;
        for (std::size_t k = 0; k <= i; ++k) g += at(k, i + 1) * at(k, j);
        for (std::size_t k = 0; k <= i; ++k) at(k, j) -= g * d[k];
      }
    }
    for (std::size_t k = 0; k <= i; ++k) at(k, i + 1) = 0;
  }
  for (std::size_t j = 0; j < n; ++j) d[j] = at(n - 1, j), at(n - 1, j) = 0;
  at(n - 1, n - 1) = 1;
  e[0] = 0;
}

inline void tridiagonal_ql(std::size_t n, std::vector<double>& v, std::vector<double>& d,
                           std::vector<double>& e) {
  for (std::size_t i = 1; i < n; ++i) e[i - 1] = e[i];
  e[n - 1] = 0;
  double f = 0, largest = 0;
  const double eps = std::numeric_limits<double>::epsilon();
  for (std::size_t l = 0; l < n; ++l) {
    largest = std::max(largest, std::abs(d[l]) + std::abs(e[l]));
    std::size_t m = l;
    while (m < n && std::abs(e[m]) > eps * largest) ++m;
    if (m > l) {
      for (int iteration = 0; iteration < 60 && std::abs(e[l]) > eps * largest; ++iteration) {
        double g = d[l], p = (d[l + 1] - g) / (2 * e[l]), r = std::hypot(p, 1.0);
        if (p < 0) r = -r;
        d[l] = e[l] / (p + r);
        d[l + 1] = e[l] * (p + r);
        const double dl1 = d[l + 1];
        double h = g - d[l];
        for (std::size_t i = l + 2; i < n; ++i) d[i] -= h;
        f += h;
        p = d[m];
        double c = 1, c2 = 1, c3 = 1, s = 0, s2 = 0;
        const double el1 = e[l + 1];
        for (std::size_t i = m; i-- > l;) {
          c3 = c2, c2 = c, s2 = s;
          g = c * e[i], h = c * p, r = std::hypot(p, e[i]);
          e[i + 1] = s * r, s = e[i] / r, c = p / r;
          p = c * d[i] - s * g;
          d[i + 1] = h + s * (c * g + s * d[i]);
          double* column1 = &v[(i + 1) * n];  // the rotation of columns i and i + 1
          double* column = &v[i * n];
          for (std::size_t k = 0; k < n; ++k) {
            double& vk1 = column1[k];
            double& vk = column[k];
            h = vk1;
            vk1 = s * vk + c * h;
            vk = c * vk - s * h;
          }
        }
        p = -s * s2 * c3 * el1 * e[l] / dl1;
        e[l] = s * p;
        d[l] = c * p;
      }
    }
    d[l] += f;
    e[l] = 0;
  }
}

// Eigenvalues ascending; vectors[i * n + k] is component i of eigenvector k.
inline void symmetric_eigen(std::size_t n, std::vector<double> a, std::vector<double>& values,
                            std::vector<double>& vectors) {
  values.assign(n, 0.0);
  std::vector<double> e(n, 0.0);
  if (n == 1) {
    values[0] = a[0];
    vectors.assign(1, 1.0);
    return;
  }
  householder_tridiagonal(n, a, values, e);
  tridiagonal_ql(n, a, values, e);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return values[x] != values[y] ? values[x] < values[y] : x < y;
  });
  vectors.assign(n * n, 0.0);
  std::vector<double> sorted(n);
  for (std::size_t k = 0; k < n; ++k) {
    sorted[k] = values[order[k]];
    for (std::size_t i = 0; i < n; ++i) vectors[i * n + k] = a[order[k] * n + i];
  }
  values = std::move(sorted);
}

// The shifted stiffness K = L - sigma M of the operator's rows in the order `order`, as the
// upper triangle by columns (duplicates summed), for SparseCholesky.
inline void shifted_upper(const Operator& op, const std::vector<Id>& order, double sigma,
                          std::vector<std::size_t>& start, std::vector<Id>& row,
                          std::vector<double>& value) {
  const std::size_t n = op.size();
  std::vector<Id> rank(n);
  for (std::size_t i = 0; i < n; ++i) rank[order[i]] = static_cast<Id>(i);
  std::vector<std::pair<std::uint64_t, double>> entries;  // (column << 32 | row, value)
  entries.reserve(op.at.size() + n);
  for (std::size_t e = 0; e < op.at.size(); ++e) {
    const Id a = rank[op.at[e][0]], b = rank[op.at[e][1]];
    entries.push_back({std::uint64_t{std::max(a, b)} << 32 | std::min(a, b), op.value[e]});
  }
  for (std::size_t i = 0; i < n; ++i)
    entries.push_back({std::uint64_t{rank[i]} << 32 | rank[i], -sigma * op.mass[i]});
  std::sort(entries.begin(), entries.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  start.assign(n + 1, 0);
  row.clear();
  value.clear();
  for (std::size_t e = 0; e < entries.size();) {
    const std::uint64_t key = entries[e].first;
    double sum = 0;
    for (; e < entries.size() && entries[e].first == key; ++e) sum += entries[e].second;
    row.push_back(static_cast<Id>(key & 0xffffffffu));
    value.push_back(sum);
    ++start[(key >> 32) + 1];
  }
  for (std::size_t j = 0; j < n; ++j) start[j + 1] += start[j];
}

// The k smallest eigenpairs of L phi = lambda M phi of a small operator, densely: the
// symmetric M^(-1/2) L M^(-1/2).
inline void dense_eigenpairs(const Operator& op, std::size_t k, std::vector<double>& values,
                             std::vector<double>& vectors) {
  const std::size_t n = op.size();
  std::vector<double> a(n * n, 0.0), inverse_root(n);
  for (std::size_t i = 0; i < n; ++i) inverse_root[i] = 1 / std::sqrt(op.mass[i]);
  for (std::size_t e = 0; e < op.at.size(); ++e) {
    const std::size_t i = op.at[e][0], j = op.at[e][1];
    const double w = op.value[e] * inverse_root[i] * inverse_root[j];
    a[i * n + j] += w;
    if (i != j) a[j * n + i] += w;
  }
  std::vector<double> all_values, all_vectors;
  symmetric_eigen(n, std::move(a), all_values, all_vectors);
  values.assign(all_values.begin(), all_values.begin() + static_cast<std::ptrdiff_t>(k));
  vectors.assign(n * k, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < k; ++c)
      vectors[i * k + c] = all_vectors[i * n + c] * inverse_root[i];
}

// Block Lanczos for the largest eigenvalues theta of Op = K^-1 M, self-adjoint in the M inner
// product, with full reorthogonalisation (each new block against every earlier vector; a
// second pass where the first lost more than half a vector's length, "twice is enough").
// Lanczos vectors are kept one after the other (basis_[j * n + i]), in the factor's order; a
// block in work is kept row by row (w[i * block + c]), so that every loop runs over the
// block's 8 values of a row.
class BlockLanczos {
 public:
  static constexpr std::size_t block = 8;
  BlockLanczos(const SparseCholesky& factor, std::vector<double> mass)
      : factor_(factor), mass_(std::move(mass)), n_(mass_.size()) {}

  // The `want` largest theta, descending, and their vectors (n x want, row by row).
  Status run(std::size_t want, double tolerance, const Execution& execution,
             std::vector<double>& theta, std::vector<double>& vectors);

 private:
  using Block = std::vector<double>;  // n x block, row by row
  // Rows are taken in runs of this many, so that a run of the block (or of the Ritz vectors)
  // stays in the first-level cache while every basis vector passes over it; each entry still
  // gets its terms in the order of the basis vectors, so the sums are the same to the bit.
  static constexpr std::size_t run_rows = 64, ritz_rows = 16;
  // f(begin, end) for each run [begin, end) of `rows` rows, in order.
  template <class F>
  void for_each_run(std::size_t rows, F&& f) const {
    for (std::size_t begin = 0; begin < n_; begin += rows) f(begin, std::min(n_, begin + rows));
  }
  void project(Block& w, std::size_t first, std::size_t last, std::vector<double>& h) const;
  void orthogonalise(Block& w, std::vector<double>& diagonal) const;
  void next_block(Block& w, std::vector<double>& coupling);
  void random_column(Block& w, std::size_t c) {
    for (std::size_t i = 0; i < n_; ++i) {
      seed_ = seed_ * 6364136223846793005ull + 1442695040888963407ull;
      w[i * block + c] = static_cast<double>(seed_ >> 11) / 9007199254740992.0 - 0.5;
    }
  }
  bool converged(std::size_t blocks, std::size_t want, double tolerance,
                 const std::vector<double>& last_coupling, std::vector<double>& theta,
                 std::vector<double>& ritz) const;

  const SparseCholesky& factor_;
  std::vector<double> mass_;
  std::size_t n_;
  std::vector<double> basis_;                  // the Lanczos vectors
  std::vector<std::vector<double>> diagonal_;  // per block: V_j^T M Op V_j
  std::vector<std::vector<double>> coupling_;  // per block: R_j, Op V_j = ... + V_(j+1) R_j
  std::uint64_t seed_ = 0x9E3779B97F4A7C15ull;
};

// Subtracts from w its components along basis vectors [first, last), putting them in h:
// h[(j - first) * block + c] = <q_j, w_c>_M.
inline void BlockLanczos::project(Block& w, std::size_t first, std::size_t last,
                                  std::vector<double>& h) const {
  h.assign((last - first) * block, 0.0);
  for_each_run(run_rows, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = first; j < last; ++j) {
      const double* q = &basis_[j * n_];
      double sum[block];  // a local copy, which the compiler keeps in registers
      std::copy_n(&h[(j - first) * block], block, sum);
      for (std::size_t i = begin; i < end; ++i) {
        const double t = q[i] * mass_[i];
        const double* row = &w[i * block];
        for (std::size_t c = 0; c < block; ++c) sum[c] += t * row[c];
      }
      std::copy_n(sum, block, &h[(j - first) * block]);
    }
  });
  for_each_run(run_rows, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = first; j < last; ++j) {
      const double* q = &basis_[j * n_];
      const double* coefficient = &h[(j - first) * block];
      for (std::size_t i = begin; i < end; ++i) {
        double* row = &w[i * block];
        for (std::size_t c = 0; c < block; ++c) row[c] -= q[i] * coefficient[c];
      }
    }
  });
}

// The three-term recurrence first (the components along the last two blocks, which are most
// of w), then w against every basis vector, once, and once more while a vector lost more
// than a third of its length to it. `diagonal` gets the last block's share (T's diagonal).
inline void BlockLanczos::orthogonalise(Block& w, std::vector<double>& diagonal) const {
  const std::size_t count = basis_.size() / n_;
  const std::size_t local = count >= 2 * block ? count - 2 * block : 0;
  std::vector<double> h;
  auto add_last_block = [&](std::size_t first) {
    const std::size_t last = count - block;
    for (std::size_t r = 0; r < block; ++r)
      for (std::size_t c = 0; c < block; ++c)
        diagonal[r * block + c] += h[(last - first + r) * block + c];
  };
  project(w, local, count, h);
  add_last_block(local);
  auto norms = [&] {
    std::array<double, block> out{};
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t c = 0; c < block; ++c)
        out[c] += mass_[i] * w[i * block + c] * w[i * block + c];
    return out;
  };
  for (int pass = 0; pass < 2; ++pass) {
    const auto before = norms();
    project(w, 0, count, h);
    add_last_block(0);
    const auto after = norms();
    bool kept = true;
    for (std::size_t c = 0; c < block; ++c) kept = kept && after[c] > 0.5 * before[c];
    if (kept) break;
  }
}

// M-orthonormalises the block into the next Lanczos vectors (appended to the basis), with R
// (upper triangular) in `coupling`; a vector that vanishes (the Krylov space is exhausted) is
// replaced by a random direction orthogonal to everything, coupled by 0.
inline void BlockLanczos::next_block(Block& w, std::vector<double>& coupling) {
  coupling.assign(block * block, 0.0);
  const std::size_t first = basis_.size();
  basis_.resize(first + block * n_);
  for (std::size_t c = 0; c < block; ++c) {
    double* out = &basis_[first + c * n_];
    for (std::size_t i = 0; i < n_; ++i) out[i] = w[i * block + c];
    auto dot = [&](const double* x, const double* y) {
      double sum = 0;
      for (std::size_t i = 0; i < n_; ++i) sum += x[i] * mass_[i] * y[i];
      return sum;
    };
    const double before = std::sqrt(std::max(0.0, dot(out, out)));
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t r = 0; r < c; ++r) {
        const double* q = &basis_[first + r * n_];
        const double coefficient = dot(q, out);
        coupling[r * block + c] += coefficient;
        for (std::size_t i = 0; i < n_; ++i) out[i] -= coefficient * q[i];
      }
    }
    double norm = std::sqrt(std::max(0.0, dot(out, out)));
    if (!(norm > 1e-10 * before) || !(norm > 0)) {
      for (std::size_t r = 0; r < c; ++r) coupling[r * block + c] = 0;
      random_column(w, c);
      for (std::size_t i = 0; i < n_; ++i) out[i] = w[i * block + c];
      for (int pass = 0; pass < 2; ++pass) {
        for (std::size_t j = 0; j < first / n_ + c; ++j) {
          const double* q = &basis_[j * n_];
          const double coefficient = dot(q, out);
          for (std::size_t i = 0; i < n_; ++i) out[i] -= coefficient * q[i];
        }
      }
      norm = std::sqrt(std::max(0.0, dot(out, out)));
    } else {
      coupling[c * block + c] = norm;
    }
    for (std::size_t i = 0; i < n_; ++i) out[i] /= norm;
  }
}

// Rayleigh-Ritz on the block tridiagonal T of the first `blocks` blocks; true when the
// `want` largest Ritz values have residuals |R s_last| below tolerance times theta. `theta`
// gets them, descending, and `ritz` their coefficient vectors (m x want, row by row).
inline bool BlockLanczos::converged(std::size_t blocks, std::size_t want, double tolerance,
                                    const std::vector<double>& last_coupling,
                                    std::vector<double>& theta, std::vector<double>& ritz) const {
  const std::size_t m = blocks * block;
  std::vector<double> t(m * m, 0.0);
  for (std::size_t j = 0; j < blocks; ++j) {
    for (std::size_t r = 0; r < block; ++r) {
      for (std::size_t c = 0; c < block; ++c) {
        const double a = 0.5 * (diagonal_[j][r * block + c] + diagonal_[j][c * block + r]);
        t[(j * block + r) * m + j * block + c] = a;
        if (j + 1 < blocks) {
          const double b = coupling_[j][r * block + c];  // T[j+1, j] = R_j
          t[((j + 1) * block + r) * m + j * block + c] = b;
          t[(j * block + c) * m + (j + 1) * block + r] = b;
        }
      }
    }
  }
  std::vector<double> values, vectors;
  symmetric_eigen(m, std::move(t), values, vectors);
  theta.assign(want, 0.0);
  ritz.assign(m * want, 0.0);
  bool all = true;
  for (std::size_t w = 0; w < want; ++w) {
    const std::size_t column = m - 1 - w;  // the largest first
    theta[w] = values[column];
    for (std::size_t i = 0; i < m; ++i) ritz[i * want + w] = vectors[i * m + column];
    double residual = 0;  // |R s_last|: R times the Ritz vector's last block
    for (std::size_t r = 0; r < block; ++r) {
      double sum = 0;
      for (std::size_t c = 0; c < block; ++c)
        sum += last_coupling[r * block + c] * vectors[((blocks - 1) * block + c) * m + column];
      residual += sum * sum;
    }
    all = all && std::sqrt(residual) <= tolerance * std::abs(theta[w]);
  }
  return all;
}

inline Status BlockLanczos::run(std::size_t want, double tolerance, const Execution& execution,
                                std::vector<double>& theta, std::vector<double>& vectors) {
  // The last pairs wanted converge once the space is about 2.5 to 3 times as large (on
  // meshes of 5K to 12K vertices, 100 pairs); convergence is checked from 2.5 times on, every
  // third block, and the space stops at 4 times (or all of it).
  const std::size_t most = std::min(n_ / block * block, std::max(4 * want, want + 12 * block));
  const std::size_t first_check = std::min(most, std::max(want * 5 / 2, want + 4 * block));
  Block w(n_ * block);
  basis_.reserve((most + block) * n_);  // growing it would copy every vector made so far
  for (std::size_t c = 0; c < block; ++c) random_column(w, c);
  std::vector<double> coupling, ritz;
  next_block(w, coupling);
  std::size_t blocks = 1, checked = 0;
  for (;; ++blocks) {
    const double* v = &basis_[(blocks - 1) * block * n_];  // Op V: K^-1 (M V), row by row
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t c = 0; c < block; ++c) w[i * block + c] = mass_[i] * v[c * n_ + i];
    factor_.solve(w.data(), block);
    std::vector<double> diagonal(block * block, 0.0);
    orthogonalise(w, diagonal);
    diagonal_.push_back(std::move(diagonal));
    const std::size_t m = blocks * block;
    const bool full = m + block > most;
    // The next block is made before the check, whose residuals need its R.
    next_block(w, coupling);
    coupling_.push_back(coupling);
    bool done = false;
    if ((m >= first_check && blocks >= checked + 3) || full) {
      done = converged(blocks, want, tolerance, coupling, theta, ritz);
      checked = blocks;
    }
    if (execution.progress && !execution.progress(std::min(m, most), most)) return cancelled();
    if (done || full) break;
  }
  // The Ritz vectors in the original space: the basis times the coefficients.
  const std::size_t m = blocks * block;
  vectors.assign(n_ * want, 0.0);
  for_each_run(ritz_rows, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = 0; j < m; ++j) {
      const double* q = &basis_[j * n_];
      const double* s = &ritz[j * want];
      for (std::size_t i = begin; i < end; ++i) {
        double* out = &vectors[i * want];
        for (std::size_t c = 0; c < want; ++c) out[c] += q[i] * s[c];
      }
    }
  });
  return {};
}

inline Status check_spectral_options(const SpectralOptions& options) {
  if (options.count == 0 || options.count > 4096)
    return failure(Error::invalid_argument, "count must be between 1 and 4096, got ",
                   options.count);
  return check_positive("tolerance", options.tolerance);
}

}  // namespace detail

template <class Scalar, class Index>
Result<SpectralBasis<Scalar, Index>> laplacian_basis(const Mesh<Scalar, Index>& mesh,
                                                     const SpectralOptions& options,
                                                     const Execution& execution) {
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status) status = detail::check_spectral_options(options);
  if (!status) return status;
  detail::Operator op = detail::cotangent_operator(mesh);
  const std::size_t n = op.size(), k = std::min(options.count, n);
  // A vertex whose faces all have no area has no mass: a floor keeps M invertible.
  for (double& m : op.mass) m = std::max(m, 1e-12 / static_cast<double>(n));
  std::vector<double> values, vectors;  // per row
  if (n <= 600) {
    detail::dense_eigenpairs(op, k, values, vectors);
  } else {
    std::vector<detail::Vec3> position(n);
    for (std::size_t i = 0; i < n; ++i)
      position[i] = detail::frame_point(mesh, op.vertex_of_row[i]);
    std::vector<std::size_t> graph_start;
    std::vector<Id> neighbour;
    detail::row_graph(op, graph_start, neighbour);
    const std::vector<Id> order = detail::Dissection(position, graph_start, neighbour).order();
    // lambda_1 of a shape of area 1 is of order 10, so sigma = -1e-2 converges fast. L is
    // positive semidefinite, but a mesh of clamped slivers can lose that to rounding: a larger
    // shift then keeps L - sigma M definite, at the cost of more Lanczos steps.
    double sigma = 0;
    detail::SparseCholesky factor;
    bool factored = false;
    for (const double shift : {-1e-2, -1.0, -1e2}) {
      std::vector<std::size_t> start;
      std::vector<Id> row;
      std::vector<double> value;
      detail::shifted_upper(op, order, shift, start, row, value);
      sigma = shift;
      if ((factored = factor.factor(n, start, row, value))) break;
    }
    if (!factored) {
      return detail::failure(Error::invalid_argument,
                             "the shifted Laplacian is not positive definite even shifted by 100 "
                             "(a face with a non-finite angle?)");
    }
    std::vector<double> mass(n);
    for (std::size_t i = 0; i < n; ++i) mass[i] = op.mass[order[i]];
    detail::BlockLanczos lanczos(factor, mass);
    std::vector<double> theta, permuted;
    status = lanczos.run(k, options.tolerance, execution, theta, permuted);
    if (!status) return status;
    values.resize(k);
    vectors.assign(n * k, 0.0);
    // theta = 1 / (lambda - sigma), largest first: lambda ascending.
    for (std::size_t c = 0; c < k; ++c) values[c] = sigma + 1 / theta[c];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < k; ++c)
        vectors[std::size_t{order[i]} * k + c] = permuted[i * k + c];
  }
  SpectralBasis<Scalar, Index> out;
  out.mesh_id = mesh.id();
  out.vertex_count = mesh.vertex_count();
  out.count = k;
  out.values = std::move(values);
  out.vectors.assign(mesh.vertex_count() * k, 0.0);
  out.mass.assign(mesh.vertex_count(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = op.vertex_of_row[i];
    out.mass[v] = op.mass[i];
    std::copy(vectors.begin() + static_cast<std::ptrdiff_t>(i * k),
              vectors.begin() + static_cast<std::ptrdiff_t>((i + 1) * k),
              out.vectors.begin() + static_cast<std::ptrdiff_t>(v * k));
  }
  for (const auto& [vertex, canonical] : mesh.welded()) {
    std::copy(out.row(canonical), out.row(canonical) + k,
              out.vectors.begin() + static_cast<std::ptrdiff_t>(std::size_t{vertex} * k));
  }
  return out;
}
