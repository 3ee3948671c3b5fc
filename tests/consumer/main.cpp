// A user's program: one include, one target.
#include <bilateral_map/bilateral_map.hpp>

#include <cstdio>

int main() {
  const float xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const unsigned short tris[] = {0, 1, 2, 1, 3, 2};
  auto mesh = bilateral_map::Mesh<float, unsigned short>::build_strided(xyz, 4, 12, tris, 6);
  if (!mesh) return 1;
  auto map = bilateral_map::pair_map(*mesh, static_cast<unsigned short>(0),
                                     static_cast<unsigned short>(3));
  if (!map || map->state != bilateral_map::MapState::defined) return 1;
  std::printf("consumer ok, version %d\n", BILATERAL_MAP_VERSION);
  return 0;
}
