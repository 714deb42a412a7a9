#include "fields/Clearance.h"

#include <cmath>
#include <vector>

namespace clamber {

DenseGrid<std::uint8_t> dilateOccupancy(const DenseGrid<std::uint8_t>& occupancy, double radiusCells) {
  DenseGrid<std::uint8_t> grown = occupancy;
  const glm::ivec3 dims = occupancy.box.dims();
  const int r = int(std::floor(radiusCells));
  if (r <= 0 && radiusCells < 1.0) return grown;
  const bool planar = dims.z == 1;
  // Offsets of the ball (disk when planar), stamped around occupied cells that touch a free
  // one: interior cells have occupied neighbours all round, so they add nothing.
  std::vector<glm::ivec3> ball;
  for (int k = planar ? 0 : -r; k <= (planar ? 0 : r); ++k)
    for (int j = -r; j <= r; ++j)
      for (int i = -r; i <= r; ++i)
        if (i * i + j * j + k * k <= radiusCells * radiusCells && (i || j || k)) ball.emplace_back(i, j, k);
  const glm::ivec3 faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int z = occupancy.box.min.z; z <= occupancy.box.max.z; ++z)
    for (int y = occupancy.box.min.y; y <= occupancy.box.max.y; ++y)
      for (int x = occupancy.box.min.x; x <= occupancy.box.max.x; ++x) {
        const glm::ivec3 c(x, y, z);
        if (!occupancy.at(c)) continue;
        bool boundary = false;
        for (const glm::ivec3& f : faces) {
          const glm::ivec3 n = c + f;
          if (occupancy.box.contains(n) && !occupancy.at(n)) boundary = true;
        }
        if (!boundary) continue;
        for (const glm::ivec3& o : ball) {
          const glm::ivec3 n = c + o;
          if (occupancy.box.contains(n)) grown.at(n) = 1;
        }
      }
  return grown;
}

}  // namespace clamber
