// A second translation unit including the header: a missing `inline` fails to link.
#include <bilateral_map/bilateral_map.hpp>

const char* second_unit_error_name() {
  return bilateral_map::error_name(bilateral_map::Error::cancelled);
}
