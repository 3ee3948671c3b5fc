// instances.hpp - the library's templates for the types this repository's tests and tools
// use most (Scalar double and float, Index std::uint32_t), declared `extern template` here with
// the header's own lists (BILATERAL_MAP_TEMPLATES, section 18 of the header) and instantiated
// once, in instances_double.cpp and instances_float.cpp (the target bilateral_map_support,
// support/CMakeLists.txt), so that each test and tool does not compile them again. Two units,
// so that a parallel build makes both at once; the int32_t instances of the header's
// BILATERAL_MAP_EXTERN_TEMPLATES mode are not needed here. A user of the header needs none of
// this file.

#ifndef BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>

#include <cstdint>

#ifndef BILATERAL_MAP_DEFINE_INSTANCES
namespace bilateral_map {
BILATERAL_MAP_SCALAR_TEMPLATES(extern template, double)
BILATERAL_MAP_SCALAR_TEMPLATES(extern template, float)
BILATERAL_MAP_TEMPLATES(extern template, double, std::uint32_t)
BILATERAL_MAP_TEMPLATES(extern template, float, std::uint32_t)
}  // namespace bilateral_map
#endif

#endif  // BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED
