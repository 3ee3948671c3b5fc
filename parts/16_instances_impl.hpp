// --------------------------------------------------------------------------------------------
// 16. Compiled once, definitions
// --------------------------------------------------------------------------------------------
// parts/16_instances_impl.hpp; the declarations: parts/16_instances.hpp

#ifdef BILATERAL_MAP_INSTANTIATE
BILATERAL_MAP_SCALAR_TEMPLATES(template, float)
BILATERAL_MAP_SCALAR_TEMPLATES(template, double)
BILATERAL_MAP_TEMPLATES(template, float, std::uint32_t)
BILATERAL_MAP_TEMPLATES(template, double, std::uint32_t)
BILATERAL_MAP_TEMPLATES(template, float, std::int32_t)
BILATERAL_MAP_TEMPLATES(template, double, std::int32_t)
#endif
