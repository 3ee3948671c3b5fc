// ============================================================================================
// 2. Errors as values
// ============================================================================================
// No function in this header throws on bad input: every function that can fail on the
// caller's data returns a Status or a Result<T> whose message names the offending element
// (vertex, face, edge, option) in the caller's own numbering. The one throw of the header is
// a programmer's error, not the data's: reading a Result that holds an error (below). What it
// cannot turn into a value is the standard library's: running out of memory
// (std::bad_alloc, or termination under -fno-exceptions), and whatever the caller's own code
// throws from inside a call (a vertex accessor, a progress callback) passes through.

enum class Error : std::uint8_t {
  none = 0,
  empty_mesh,             // no vertices or no triangles left
  bad_index_count,        // the index count is not a multiple of 3
  index_out_of_range,     // a face or a query names a vertex that does not exist
  non_finite_coordinate,  // a vertex coordinate is NaN or infinite
  too_large,              // more elements than the index type (or 32-bit internal ids) can hold
  non_manifold_edge,      // an edge shared by more than two faces (NonManifoldPolicy::reject)
  non_orientable,         // no consistent orientation exists (a Moebius strip, ...)
  invalid_argument,       // an option or a value outside its domain
  cancelled,              // a progress callback asked to stop
};

inline const char* error_name(Error code) noexcept {
  switch (code) {
    case Error::none: return "none";
    case Error::empty_mesh: return "empty_mesh";
    case Error::bad_index_count: return "bad_index_count";
    case Error::index_out_of_range: return "index_out_of_range";
    case Error::non_finite_coordinate: return "non_finite_coordinate";
    case Error::too_large: return "too_large";
    case Error::non_manifold_edge: return "non_manifold_edge";
    case Error::non_orientable: return "non_orientable";
    case Error::invalid_argument: return "invalid_argument";
    case Error::cancelled: return "cancelled";
  }
  return "unknown";
}

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error code, std::string message) : code_(code), message_(std::move(message)) {}
  bool ok() const noexcept { return code_ == Error::none; }
  explicit operator bool() const noexcept { return ok(); }
  Error code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }

 private:
  Error code_ = Error::none;
  std::string message_;
};

// Thrown (where exceptions are on) by a Result read while it holds an error; what() is the
// error's message.
#if BILATERAL_MAP_EXCEPTIONS
class BadResultAccess : public std::logic_error {
 public:
  explicit BadResultAccess(const std::string& message) : std::logic_error(message) {}
};
#endif

namespace detail {

// Reading a Result that holds an error stops in every build, never hands out a default
// value: with exceptions it throws BadResultAccess, without it prints the message to stderr
// and aborts.
[[noreturn]] inline void bad_result_access(const Status& status) {
  const std::string message =
      "bilateral_map: a Result was read while it holds an error (check it first): " +
      std::string(error_name(status.code())) + ": " + status.message();
#if BILATERAL_MAP_EXCEPTIONS
  throw BadResultAccess(message);
#else
  std::fprintf(stderr, "%s\n", message.c_str());
  std::abort();
#endif
}

}  // namespace detail

// A value or the Status that says why there is none. Read it only after checking: value()
// (and *, ->) on an error is a programmer error and stops the program (bad_result_access). On
// a temporary Result, value() and * move the value out and return it by value, so
// `Mesh m = *Mesh::build(...)` moves and `const Mesh& m = *Mesh::build(...)` binds to a value
// that lives as long as m.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}         // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    BILATERAL_MAP_ASSERT(!status_.ok() && "a Result is built from a failed Status only");
  }
  bool ok() const noexcept { return status_.ok(); }
  explicit operator bool() const noexcept { return ok(); }
  const Status& status() const noexcept { return status_; }
  const T& value() const& {
    if (!ok()) detail::bad_result_access(status_);
    return value_;
  }
  T& value() & {
    if (!ok()) detail::bad_result_access(status_);
    return value_;
  }
  T value() && {
    if (!ok()) detail::bad_result_access(status_);
    return std::move(value_);
  }
  // The value, or `fallback` when there is none.
  T value_or(T fallback) const& { return ok() ? value_ : std::move(fallback); }
  T value_or(T fallback) && { return ok() ? std::move(value_) : std::move(fallback); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T operator*() && { return std::move(*this).value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  T value_{};
  Status status_;
};

namespace detail {

inline void append_part(std::string& out, const char* part) { out += part; }
inline void append_part(std::string& out, const std::string& part) { out += part; }
// Numbers of every arithmetic type print as numbers, chars too (an Index of char type), so a
// single character goes in as a string.
template <class T>
void append_part(std::string& out, const T& part) {
  static_assert(std::is_arithmetic<T>::value, "message parts are strings or numbers");
  if constexpr (std::is_floating_point<T>::value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(part));
    out += buffer;
  } else if constexpr (std::is_signed<T>::value) {
    out += std::to_string(static_cast<long long>(part));
  } else {
    out += std::to_string(static_cast<unsigned long long>(part));
  }
}

template <class... Parts>
Status failure(Error code, const Parts&... parts) {
  std::string message;
  (append_part(message, parts), ...);
  return Status(code, std::move(message));
}

// The checks every numeric option goes through, so that each message reads the same.
inline Status check_positive(const char* name, double value) {
  if (value > 0 && std::isfinite(value)) return {};
  return failure(Error::invalid_argument, name, " must be finite and > 0, got ", value);
}
inline Status check_non_negative(const char* name, double value) {
  if (value >= 0 && std::isfinite(value)) return {};
  return failure(Error::invalid_argument, name, " must be finite and >= 0, got ", value);
}

inline Status cancelled() {
  return failure(Error::cancelled, "cancelled by the progress callback");
}

// What a challenger's failure leaves to the call (a rival, a flip): a cancel stops the call; any
// other failure sets the challenger aside and the map kept so far stands.
inline Status only_cancel(const Status& status) {
  return status.code() == Error::cancelled ? status : Status{};
}

}  // namespace detail
