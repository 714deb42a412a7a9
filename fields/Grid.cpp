#include "fields/Grid.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace clamber {

glm::dvec3 GridFrame::cellCentre(const glm::ivec3& cell) const {
  return origin + voxelSize * (double(cell.x) * axisU + double(cell.y) * axisV + double(cell.z) * axisW);
}

glm::dvec3 GridFrame::toIndex(const glm::dvec3& world) const {
  const glm::dvec3 d = world - origin;
  return glm::dvec3(glm::dot(d, axisU), glm::dot(d, axisV), glm::dot(d, axisW)) / voxelSize;
}

glm::ivec3 GridFrame::cellOf(const glm::dvec3& world) const {
  const glm::dvec3 index = toIndex(world);
  return glm::ivec3(int(std::floor(index.x + 0.5)), int(std::floor(index.y + 0.5)),
                    int(std::floor(index.z + 0.5)));
}

std::size_t CellBox::cellCount() const {
  const glm::ivec3 d = dims();
  if (d.x <= 0 || d.y <= 0 || d.z <= 0) return 0;
  return std::size_t(d.x) * std::size_t(d.y) * std::size_t(d.z);
}

bool CellBox::contains(const glm::ivec3& c) const {
  return c.x >= min.x && c.y >= min.y && c.z >= min.z && c.x <= max.x && c.y <= max.y && c.z <= max.z;
}

}  // namespace clamber
