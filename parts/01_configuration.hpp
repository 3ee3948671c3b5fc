// ============================================================================================
// 1. Configuration and version
// ============================================================================================

#define BILATERAL_MAP_VERSION_MAJOR 0
#define BILATERAL_MAP_VERSION_MINOR 3
#define BILATERAL_MAP_VERSION_PATCH 0
#define BILATERAL_MAP_VERSION                                                \
  (BILATERAL_MAP_VERSION_MAJOR * 10000 + BILATERAL_MAP_VERSION_MINOR * 100 + \
   BILATERAL_MAP_VERSION_PATCH)

#ifndef BILATERAL_MAP_ASSERT
#include <cassert>
#define BILATERAL_MAP_ASSERT(condition) assert(condition)
#endif

// Whether this build has exceptions: without them there is nothing for the thread pool to
// carry back to the caller (undefined again at the end of the header).
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define BILATERAL_MAP_EXCEPTIONS 1
#include <exception>
#include <stdexcept>
#else
#define BILATERAL_MAP_EXCEPTIONS 0
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#ifndef BILATERAL_MAP_NO_THREADS
#include <thread>
#endif
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

// The inline namespace carries the version and the threading mode, so that two embedded
// versions, or units built with and without BILATERAL_MAP_NO_THREADS, never share a symbol:
// mixing them fails at link time instead of breaking the one-definition rule in silence.
#ifdef BILATERAL_MAP_NO_THREADS
#define BILATERAL_MAP_ABI_NAMESPACE v0_3_no_threads
#else
#define BILATERAL_MAP_ABI_NAMESPACE v0_3
#endif

namespace bilateral_map {
inline namespace BILATERAL_MAP_ABI_NAMESPACE {
