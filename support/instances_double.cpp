// The definitions of the double instances that instances.hpp declares extern (the float ones
// are in instances_float.cpp: two units, so that a parallel build makes both at once).

#define BILATERAL_MAP_DEFINE_INSTANCES
#include "instances.hpp"

namespace bilateral_map {
BILATERAL_MAP_SCALAR_TEMPLATES(template, double)
BILATERAL_MAP_TEMPLATES(template, double, std::uint32_t)
}  // namespace bilateral_map
