// The definitions of the float instances that instances.hpp declares extern.

#define BILATERAL_MAP_DEFINE_INSTANCES
#include "instances.hpp"

namespace bilateral_map {
BILATERAL_MAP_SCALAR_TEMPLATES(template, float)
BILATERAL_MAP_TEMPLATES(template, float, std::uint32_t)
}  // namespace bilateral_map
