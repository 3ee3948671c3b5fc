// mesh_io.hpp - strict OFF, OBJ and PLY readers for the bilateral_map tools.
//
// Not part of the library (the header does no I/O): the tools, examples and tests share it. Each
// reader returns the triangles of a file or one error line naming the file, the line (or
// byte offset) and what is wrong. Polygons with more than three corners are triangulated as
// fans and counted; counts are checked against the file size before anything is allocated.

#ifndef BILATERAL_MAP_SUPPORT_MESH_IO_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_MESH_IO_HPP_INCLUDED

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace mesh_io {

struct MeshData {
  std::vector<double> positions;          // x, y, z per vertex
  std::vector<std::uint32_t> triangles;   // 3 per triangle, 0-based
  std::size_t polygons_triangulated = 0;  // faces with more than 3 corners, split into fans
  std::size_t vertex_count() const { return positions.size() / 3; }
};

struct ReadResult {
  bool ok = false;
  std::string error;  // "file:line: what is wrong" when !ok
  MeshData mesh;
};

namespace detail {

inline bool is_space(char c);

// Splits text into lines and whitespace-separated tokens, tracking line numbers.
class Lines {
 public:
  Lines(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}
  // The next line that is not empty or a comment (# ...); false at end of text.
  bool next(std::string_view& line) {
    while (position_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', position_), text_.size());
      line = text_.substr(position_, end - position_);
      position_ = end + 1;
      ++line_number_;
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      for (char c : line) {
        if (!is_space(c)) return true;
      }
    }
    return false;
  }
  std::size_t line_number() const { return line_number_; }
  std::size_t remaining_bytes() const {
    return position_ < text_.size() ? text_.size() - position_ : 0;
  }
  std::string where() const { return name_ + ":" + std::to_string(line_number_) + ": "; }
  const std::string& name() const { return name_; }

 private:
  std::string_view text_;
  std::string name_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// A finite decimal number, the whole token (no hexadecimal, no nan or inf, at most 64 chars).
inline bool parse_double(std::string_view token, double& out, std::string& why) {
  if (token.size() > 64) {
    why = "number is too long (" + std::to_string(token.size()) + " characters)";
    return false;
  }
  std::string_view t = token;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto result =
      std::from_chars(t.data(), t.data() + t.size(), out, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range) {
    why = "number '" + std::string(token) + "' is out of range";
    return false;
  }
  if (result.ec != std::errc() || result.ptr != t.data() + t.size()) {
    why = "'" + std::string(token) + "' is not a decimal number";
    return false;
  }
  if (!std::isfinite(out)) {
    why = "'" + std::string(token) + "' is not finite";
    return false;
  }
  return true;
}

inline bool parse_integer(std::string_view token, long long& out, std::string& why) {
  if (token.size() > 24) {
    why = "integer is too long";
    return false;
  }
  std::string_view t = token;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto result = std::from_chars(t.data(), t.data() + t.size(), out);
  if (result.ec == std::errc::result_out_of_range) {
    why = "integer '" + std::string(token) + "' is out of range";
    return false;
  }
  if (result.ec != std::errc() || result.ptr != t.data() + t.size()) {
    why = "'" + std::string(token) + "' is not an integer";
    return false;
  }
  return true;
}

inline ReadResult fail(std::string message) {
  ReadResult r;
  r.error = std::move(message);
  return r;
}

// Appends a polygon as a fan of triangles.
inline void add_polygon(MeshData& mesh, const std::vector<std::uint32_t>& corners) {
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[k], corners[k + 1]});
  }
  if (corners.size() > 3) ++mesh.polygons_triangulated;
}

constexpr long long max_vertices =
    static_cast<long long>(std::numeric_limits<std::uint32_t>::max()) - 1;

}  // namespace detail

// ---------------------------------------------------------------------------------- OFF ---

inline ReadResult read_off(std::string_view text, const std::string& name) {
  using namespace detail;
  Lines lines(text, name);
  std::string_view line;
  std::string why;
  if (!lines.next(line)) return fail(name + ": empty file (expected 'OFF')");
  auto first = tokens(line);
  if (first.empty() || first[0] != "OFF")
    return fail(lines.where() + "expected 'OFF' on the first line");
  first.erase(first.begin());
  if (first.empty()) {
    if (!lines.next(line))
      return fail(lines.where() + "file ends before the vertex and face counts");
    first = tokens(line);
  }
  if (first.size() < 2) return fail(lines.where() + "expected 'vertices faces [edges]'");
  long long nv = 0, nf = 0;
  if (!parse_integer(first[0], nv, why) || !parse_integer(first[1], nf, why))
    return fail(lines.where() + why);
  if (nv < 0 || nf < 0) return fail(lines.where() + "negative vertex or face count");
  if (nv > max_vertices)
    return fail(lines.where() + "vertex count " + std::to_string(nv) + " exceeds 2^32-2");
  // Each vertex takes at least 5 bytes ("0 0 0"), each face at least 6 ("3 0 1 2" less a
  // separator): a count the rest of the file cannot hold is refused before allocating.
  const unsigned long long need =
      static_cast<unsigned long long>(nv) * 5 + static_cast<unsigned long long>(nf) * 6;
  if (need > lines.remaining_bytes() + 1) {
    return fail(lines.where() + "declares " + std::to_string(nv) + " vertices and " +
                std::to_string(nf) + " faces, but only " + std::to_string(lines.remaining_bytes()) +
                " bytes follow");
  }
  ReadResult r;
  r.mesh.positions.reserve(static_cast<std::size_t>(3 * nv));
  for (long long v = 0; v < nv; ++v) {
    if (!lines.next(line))
      return fail(lines.where() + "file ends after " + std::to_string(v) + " of " +
                  std::to_string(nv) + " vertices");
    const auto t = tokens(line);
    if (t.size() < 3)
      return fail(lines.where() + "vertex " + std::to_string(v) + " needs 3 coordinates");
    for (int k = 0; k < 3; ++k) {
      double c = 0;
      if (!parse_double(t[static_cast<std::size_t>(k)], c, why))
        return fail(lines.where() + "vertex " + std::to_string(v) + ": " + why);
      r.mesh.positions.push_back(c);
    }
  }
  std::vector<std::uint32_t> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(line))
      return fail(lines.where() + "file ends after " + std::to_string(f) + " of " +
                  std::to_string(nf) + " faces");
    const auto t = tokens(line);
    long long n = 0;
    if (t.empty() || !parse_integer(t[0], n, why))
      return fail(lines.where() + "face " + std::to_string(f) + ": " + (t.empty() ? "empty" : why));
    if (n < 3)
      return fail(lines.where() + "face " + std::to_string(f) + " has " + std::to_string(n) +
                  " corners (at least 3 needed)");
    if (static_cast<unsigned long long>(n) + 1 > t.size()) {
      return fail(lines.where() + "face " + std::to_string(f) + " declares " + std::to_string(n) +
                  " corners but lists " + std::to_string(t.size() - 1));
    }
    corners.clear();
    for (long long k = 1; k <= n; ++k) {
      long long index = 0;
      if (!parse_integer(t[static_cast<std::size_t>(k)], index, why))
        return fail(lines.where() + "face " + std::to_string(f) + ": " + why);
      if (index < 0 || index >= nv) {
        return fail(lines.where() + "face " + std::to_string(f) + " refers to vertex " +
                    std::to_string(index) + ", but there are " + std::to_string(nv) + " vertices");
      }
      corners.push_back(static_cast<std::uint32_t>(index));
    }
    add_polygon(r.mesh, corners);
  }
  if (lines.next(line))
    return fail(lines.where() + "unexpected data after the " + std::to_string(nf) +
                " declared faces");
  r.ok = true;
  return r;
}

// ---------------------------------------------------------------------------------- OBJ ---

inline ReadResult read_obj(std::string_view text, const std::string& name) {
  using namespace detail;
  Lines lines(text, name);
  std::string_view line;
  std::string why;
  ReadResult r;
  std::vector<std::uint32_t> corners;
  while (lines.next(line)) {
    const auto t = tokens(line);
    if (t[0] == "v") {
      if (t.size() < 4) return fail(lines.where() + "a vertex needs 3 coordinates");
      if (r.mesh.vertex_count() >= static_cast<std::size_t>(max_vertices))
        return fail(lines.where() + "more than 2^32-2 vertices");
      for (std::size_t k = 1; k <= 3; ++k) {
        double c = 0;
        if (!parse_double(t[k], c, why)) return fail(lines.where() + why);
        r.mesh.positions.push_back(c);
      }
    } else if (t[0] == "f") {
      if (t.size() < 4)
        return fail(lines.where() + "a face has " + std::to_string(t.size() - 1) +
                    " corners (at least 3 needed)");
      corners.clear();
      const long long nv = static_cast<long long>(r.mesh.vertex_count());
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string_view vertex = t[k].substr(0, t[k].find('/'));  // v, v/vt, v//vn, v/vt/vn
        long long index = 0;
        if (!parse_integer(vertex, index, why)) return fail(lines.where() + why);
        // 1-based; negative counts back from the last vertex read so far.
        const long long resolved = index > 0 ? index - 1 : nv + index;
        if (index == 0 || resolved < 0 || resolved >= nv) {
          return fail(lines.where() + "face refers to vertex " + std::to_string(index) + ", but " +
                      std::to_string(nv) + " vertices are defined so far");
        }
        corners.push_back(static_cast<std::uint32_t>(resolved));
      }
      add_polygon(r.mesh, corners);
    } else if (t[0] == "vt" || t[0] == "vn" || t[0] == "vp" || t[0] == "g" || t[0] == "o" ||
               t[0] == "s" || t[0] == "usemtl" || t[0] == "mtllib" || t[0] == "l" || t[0] == "p") {
      continue;  // texture, normals, grouping and materials do not change the surface
    } else {
      return fail(lines.where() + "unknown OBJ statement '" + std::string(t[0].substr(0, 32)) +
                  "'");
    }
  }
  if (r.mesh.positions.empty() && r.mesh.triangles.empty())
    return fail(name + ": no vertices or faces (empty or not an OBJ file)");
  r.ok = true;
  return r;
}

// ---------------------------------------------------------------------------------- PLY ---

namespace detail {

struct PlyProperty {
  std::string name;
  int size = 0;     // bytes of the scalar (or of each list item)
  char kind = 'f';  // 'i' signed, 'u' unsigned, 'f' floating
  bool is_list = false;
  int count_size = 0;  // bytes of the list count
  char count_kind = 'u';
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

inline bool ply_type(std::string_view t, int& size, char& kind) {
  struct Entry {
    const char* a;
    const char* b;
    int size;
    char kind;
  };
  static const Entry table[] = {{"char", "int8", 1, 'i'},     {"uchar", "uint8", 1, 'u'},
                                {"short", "int16", 2, 'i'},   {"ushort", "uint16", 2, 'u'},
                                {"int", "int32", 4, 'i'},     {"uint", "uint32", 4, 'u'},
                                {"float", "float32", 4, 'f'}, {"double", "float64", 8, 'f'}};
  for (const auto& e : table) {
    if (t == e.a || t == e.b) {
      size = e.size;
      kind = e.kind;
      return true;
    }
  }
  return false;
}

// Reads one little-endian binary value as double; false if it would run past the end.
inline bool read_binary(std::string_view data, std::size_t& at, int size, char kind, double& out) {
  if (data.size() - at < static_cast<std::size_t>(size) || at > data.size()) return false;
  unsigned char b[8] = {0};
  std::memcpy(b, data.data() + at, static_cast<std::size_t>(size));
  at += static_cast<std::size_t>(size);
  std::uint64_t u = 0;
  for (int k = size - 1; k >= 0; --k) u = (u << 8) | b[k];
  if (kind == 'f') {
    if (size == 4) {
      std::uint32_t w = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &w, 4);
      out = f;
    } else {
      double d;
      std::memcpy(&d, &u, 8);
      out = d;
    }
  } else if (kind == 'i') {
    const int bits = 8 * size;
    const std::int64_t s = bits == 64 ? static_cast<std::int64_t>(u)
                                      : static_cast<std::int64_t>(u << (64 - bits)) >> (64 - bits);
    out = static_cast<double>(s);
  } else {
    out = static_cast<double>(u);
  }
  return true;
}

}  // namespace detail

inline ReadResult read_ply(std::string_view text, const std::string& name) {
  using namespace detail;
  // Header: ASCII lines up to and including "end_header".
  const std::size_t header_end = text.find("end_header");
  if (text.substr(0, 3) != "ply")
    return fail(name + ": not a PLY file (expected 'ply' on the first line)");
  if (header_end == std::string_view::npos) return fail(name + ": PLY header has no 'end_header'");
  std::size_t body = text.find('\n', header_end);
  body = body == std::string_view::npos ? text.size() : body + 1;
  Lines lines(text.substr(0, body), name);
  std::string_view line;
  std::string why;
  lines.next(line);  // "ply"
  bool binary = false, format_seen = false;
  std::vector<PlyElement> elements;
  while (lines.next(line)) {
    const auto t = tokens(line);
    if (t[0] == "format") {
      if (t.size() < 2) return fail(lines.where() + "format needs a value");
      if (t[1] == "ascii")
        binary = false;
      else if (t[1] == "binary_little_endian")
        binary = true;
      else if (t[1] == "binary_big_endian")
        return fail(lines.where() +
                    "binary_big_endian PLY is not supported (convert to little endian or ASCII)");
      else
        return fail(lines.where() + "unknown PLY format '" + std::string(t[1].substr(0, 32)) + "'");
      format_seen = true;
    } else if (t[0] == "element") {
      long long count = 0;
      if (t.size() < 3 || !parse_integer(t[2], count, why) || count < 0)
        return fail(lines.where() + "element needs a name and a count >= 0");
      elements.push_back({std::string(t[1]), static_cast<unsigned long long>(count), {}});
    } else if (t[0] == "property") {
      if (elements.empty()) return fail(lines.where() + "property before any element");
      PlyProperty p;
      if (t.size() >= 5 && t[1] == "list") {
        p.is_list = true;
        if (!ply_type(t[2], p.count_size, p.count_kind) || p.count_kind == 'f' ||
            !ply_type(t[3], p.size, p.kind))
          return fail(lines.where() + "bad list property types");
        p.name = std::string(t[4]);
      } else if (t.size() >= 3 && ply_type(t[1], p.size, p.kind)) {
        p.name = std::string(t[2]);
      } else {
        return fail(lines.where() + "bad property line");
      }
      elements.back().properties.push_back(p);
    } else if (t[0] == "comment" || t[0] == "obj_info") {
      continue;
    } else if (t[0] == "end_header") {
      break;
    } else {
      return fail(lines.where() + "unknown PLY header line '" + std::string(t[0].substr(0, 32)) +
                  "'");
    }
  }
  if (!format_seen) return fail(name + ": PLY header has no format line");
  const std::string_view data = text.substr(body);
  // Refuse counts the data cannot hold before allocating: each element needs at least its
  // fixed bytes (binary) or two characters per property (ASCII).
  unsigned long long need = 0;
  for (const auto& e : elements) {
    // Items of no size would let any count through the size check below.
    if (e.count > 0 && e.properties.empty())
      return fail(name + ": element '" + e.name + "' has " + std::to_string(e.count) +
                  " items but no properties");
    unsigned long long per = 0;
    for (const auto& p : e.properties)
      per += binary ? static_cast<unsigned long long>(p.is_list ? p.count_size : p.size) : 2;
    if (per > 0 && e.count > (std::numeric_limits<unsigned long long>::max() - need) / per)
      return fail(name + ": element '" + e.name + "' count is absurdly large");
    need += per * e.count;
  }
  if (need > data.size()) {
    return fail(name + ": the header declares at least " + std::to_string(need) +
                " bytes of data, but the file has " + std::to_string(data.size()));
  }
  ReadResult r;
  Lines data_lines(data, name);
  std::size_t at = 0;  // binary read position in data
  std::vector<std::uint32_t> corners;
  std::vector<std::string_view> row;
  std::size_t row_at = 0;
  for (const auto& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int x = -1, y = -1, z = -1, indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (is_vertex && !p.is_list && p.name == "x") x = static_cast<int>(k);
      if (is_vertex && !p.is_list && p.name == "y") y = static_cast<int>(k);
      if (is_vertex && !p.is_list && p.name == "z") z = static_cast<int>(k);
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = static_cast<int>(k);
    }
    if (is_vertex && (x < 0 || y < 0 || z < 0))
      return fail(name + ": PLY vertex element lacks x, y or z");
    if (is_face && indices < 0)
      return fail(name + ": PLY face element lacks a vertex_indices list");
    if (is_vertex) {
      if (e.count > static_cast<unsigned long long>(max_vertices))
        return fail(name + ": more than 2^32-2 vertices");
      r.mesh.positions.reserve(static_cast<std::size_t>(3 * e.count));
    }
    const std::string where_element = name + ": element '" + e.name + "' ";
    for (unsigned long long item = 0; item < e.count; ++item) {
      if (!binary) {
        if (!data_lines.next(line))
          return fail(data_lines.where() + "file ends inside element '" + e.name + "' " +
                      std::to_string(item));
        row = tokens(line);
        row_at = 0;
      }
      auto next_value = [&](int size, char kind, double& out) -> bool {
        if (binary) return read_binary(data, at, size, kind, out);
        if (row_at >= row.size()) return false;
        if (kind == 'f') return parse_double(row[row_at++], out, why);
        long long i = 0;
        if (!parse_integer(row[row_at++], i, why)) return false;
        out = static_cast<double>(i);
        return true;
      };
      const std::size_t item_at = at;  // the location is formatted only for an error
      auto where_item = [&]() {
        return binary ? where_element + std::to_string(item) + " (byte " +
                            std::to_string(body + item_at) + "): "
                      : data_lines.where();
      };
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        double value = 0;
        if (!p.is_list) {
          if (!next_value(p.size, p.kind, value))
            return fail(where_item() + (why.empty() ? "data ends inside the element" : why));
          if (p.kind == 'f' && !std::isfinite(value))
            return fail(where_item() + "property '" + p.name + "' is not finite");
          if (static_cast<int>(k) == x) xyz[0] = value;
          if (static_cast<int>(k) == y) xyz[1] = value;
          if (static_cast<int>(k) == z) xyz[2] = value;
          continue;
        }
        double count = 0;
        if (!next_value(p.count_size, p.count_kind, count))
          return fail(where_item() + (why.empty() ? "data ends inside the element" : why));
        if (count < 0 || count > 1e6)
          return fail(where_item() + "list '" + p.name + "' has " +
                      std::to_string(static_cast<long long>(count)) + " items");
        if (static_cast<int>(k) == indices) {
          if (count < 3)
            return fail(where_item() + "face has " + std::to_string(static_cast<long long>(count)) +
                        " corners (at least 3 needed)");
          corners.clear();
        }
        for (long long c = 0; c < static_cast<long long>(count); ++c) {
          if (!next_value(p.size, p.kind, value))
            return fail(where_item() + (why.empty() ? "data ends inside the list" : why));
          if (static_cast<int>(k) == indices) {
            if (!(value >= 0) || value >= static_cast<double>(r.mesh.vertex_count()) ||
                value != std::floor(value)) {
              return fail(where_item() + "face refers to vertex " +
                          std::to_string(static_cast<long long>(value)) + ", but there are " +
                          std::to_string(r.mesh.vertex_count()) + " vertices");
            }
            corners.push_back(static_cast<std::uint32_t>(value));
          }
        }
        if (static_cast<int>(k) == indices) add_polygon(r.mesh, corners);
      }
      if (is_vertex) r.mesh.positions.insert(r.mesh.positions.end(), xyz, xyz + 3);
    }
  }
  if (binary && at != data.size()) {
    return fail(name + ": " + std::to_string(data.size() - at) +
                " bytes follow the last element (the counts disagree with the data)");
  }
  if (!binary && data_lines.next(line))
    return fail(data_lines.where() + "unexpected data after the last element");
  r.ok = true;
  return r;
}

// ----------------------------------------------------------------------------- dispatch ---

inline ReadResult read_mesh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return detail::fail(path + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::string ext = path.substr(
      path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (text.empty()) return detail::fail(path + ": empty file");
  if (ext == ".off") return read_off(text, path);
  if (ext == ".obj") return read_obj(text, path);
  if (ext == ".ply") return read_ply(text, path);
  return detail::fail(path + ": unknown mesh format '" + ext + "' (expected .off, .obj or .ply)");
}

// Writes an OFF file (used by the evaluation for partial shapes and by tests).
inline bool write_off(const std::string& path, const MeshData& mesh) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) return false;
  std::fprintf(out, "OFF\n%zu %zu 0\n", mesh.vertex_count(), mesh.triangles.size() / 3);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    std::fprintf(out, "%.17g %.17g %.17g\n", mesh.positions[3 * v], mesh.positions[3 * v + 1],
                 mesh.positions[3 * v + 2]);
  }
  for (std::size_t f = 0; f + 2 < mesh.triangles.size(); f += 3) {
    std::fprintf(out, "3 %u %u %u\n", mesh.triangles[f], mesh.triangles[f + 1],
                 mesh.triangles[f + 2]);
  }
  return std::fclose(out) == 0;
}

}  // namespace mesh_io

#endif  // BILATERAL_MAP_SUPPORT_MESH_IO_HPP_INCLUDED
