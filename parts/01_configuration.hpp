// ============================================================================================
// 1. Configuration and version
// ============================================================================================

#define BILATERAL_MAP_VERSION_MAJOR 0
#define BILATERAL_MAP_VERSION_MINOR 2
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

namespace bilateral_map {
inline namespace v0_2 {
