// ============================================================================================
// 13. Signature files: binary, versioned, checked
// ============================================================================================
// parts/13_files.hpp; the definitions: parts/13_files_impl.hpp
//
// A signature (MapSet) or a Collection as bytes, for the caller to write and read as files.
// Layout, all integers little-endian whatever the machine, scalars as their IEEE-754 bits:
//   magic (8 bytes: "BMAPSIG" or "BMAPCOL", then a newline), format version (u32),
//   byte-order mark 0x01020304 (u32), library version BILATERAL_MAP_VERSION (u32), scalar
//   bytes (u8: 4 or 8), index bytes (u8), two zero bytes, payload length (u64), FNV-1a
//   64-bit hash of the payload (u64), then the payload (docs/matching.md).
// Loading checks every field and count against the bytes there are: a truncated, corrupted
// or mismatched file (another scalar type, layout or version) is an error that says which.
// A signature file also holds the name of its shape (a mesh's path, say: the name it takes
// in a collection assembled from such files); load_signature gives it back through `name`.
template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_signature(const MapSet<Scalar, Index>& signature,
                                                  const std::string& name = {});
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> load_signature(const unsigned char* bytes, std::size_t size,
                                             std::string* name = nullptr);
template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_collection(const Collection<Scalar, Index>& collection);
template <class Scalar, class Index>
Result<Collection<Scalar, Index>> load_collection(const unsigned char* bytes, std::size_t size);
