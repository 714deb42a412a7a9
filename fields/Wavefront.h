#pragma once
// Wavefront distance map (paper 3.2, RPP [17]): breadth-first expansion from the goal cell
// through free cells, 6-connected in 3D and 4-connected on a planar (one-layer) grid.
// distance = number of free-cell steps to the goal times the voxel size [m]; the goal
// cell is 0; occupied and unreachable cells hold kUnreached.

#include <cstdint>
#include <memory>

#include "fields/Grid.h"

namespace clamber {

constexpr float kUnreached = -1.0f;

struct DistanceMap {
  GridFrame frame;
  glm::ivec3 goalCell{0};
  DenseGrid<float> distance;  // metres, or kUnreached
  std::size_t reachedCells = 0;
  double buildSeconds = 0.0;
};

// Throws InputError when goalCell lies outside the grid or in an occupied cell.
DistanceMap computeWavefront(const GridFrame& frame, const DenseGrid<std::uint8_t>& occupancy,
                             const glm::ivec3& goalCell);

}  // namespace clamber
