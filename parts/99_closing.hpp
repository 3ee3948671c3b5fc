}  // namespace v0_2
}  // namespace bilateral_map

#undef BILATERAL_MAP_EXCEPTIONS

#endif  // BILATERAL_MAP_HPP_INCLUDED
