// --------------------------------------------------------------------------------------------
// 18. Compiled once, definitions
// --------------------------------------------------------------------------------------------
// parts/18_instances_impl.hpp; the declarations: parts/18_instances.hpp

#ifdef BILATERAL_MAP_INSTANTIATE
BILATERAL_MAP_SCALAR_TEMPLATES(template, float)
BILATERAL_MAP_SCALAR_TEMPLATES(template, double)
BILATERAL_MAP_TEMPLATES(template, float, std::uint32_t)
BILATERAL_MAP_TEMPLATES(template, double, std::uint32_t)
BILATERAL_MAP_TEMPLATES(template, float, std::int32_t)
BILATERAL_MAP_TEMPLATES(template, double, std::int32_t)
#endif

// The extern declarations come after every definition, nested classes (Mesh::Builder)
// included, so that they cover every member.
#if defined(BILATERAL_MAP_EXTERN_TEMPLATES) && !defined(BILATERAL_MAP_INSTANTIATE)
BILATERAL_MAP_SCALAR_TEMPLATES(extern template, float)
BILATERAL_MAP_SCALAR_TEMPLATES(extern template, double)
BILATERAL_MAP_TEMPLATES(extern template, float, std::uint32_t)
BILATERAL_MAP_TEMPLATES(extern template, double, std::uint32_t)
BILATERAL_MAP_TEMPLATES(extern template, float, std::int32_t)
BILATERAL_MAP_TEMPLATES(extern template, double, std::int32_t)
#endif
