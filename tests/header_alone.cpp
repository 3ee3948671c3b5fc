#include <bilateral_map/bilateral_map.hpp>
