#include "fields/Potential.h"

#include <cmath>
#include <limits>
#include <utility>

#include "geometry/Error.h"

// Interpolation over the 8 (planar: 4) cell centres around a point, using only the corners the
// wavefront reached and renormalising their weights: next to a wall the potential continues the
// free side instead of being dragged towards kUnreached. Called on the planner's hot path: no
// allocation, no virtual call, one pass over the corners.

namespace clamber {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Blend {
  double weightedSum = 0.0;
  double weight = 0.0;
};

// Blend of reached corners around `world`; weight 0 when none (with positive weight) is reached
// or the point lies outside the cells' extent.
Blend blendReached(const DistanceMap& map, const glm::dvec3& world) {
  Blend blend;
  const DenseGrid<float>& grid = map.distance;
  const glm::ivec3 dims = grid.box.dims();
  const bool planar = dims.z == 1;
  // Continuous coordinates relative to the box: cell centres at integers.
  const glm::dvec3 index = map.frame.toIndex(world) - glm::dvec3(grid.box.min);
  // Outside the cells' extent (half a cell beyond the outer centres), NaN included. A planar
  // map ignores the distance off its plane (the 2D world is the plane).
  if (!(index.x >= -0.5 && index.x <= dims.x - 0.5 && index.y >= -0.5 && index.y <= dims.y - 0.5))
    return blend;
  if (!planar && !(index.z >= -0.5 && index.z <= dims.z - 0.5)) return blend;

  const double floorX = std::floor(index.x), floorY = std::floor(index.y);
  const int x0 = int(floorX), y0 = int(floorY);
  const double fx = index.x - floorX, fy = index.y - floorY;
  const double weightX[2] = {1.0 - fx, fx}, weightY[2] = {1.0 - fy, fy};
  // A corner one step beyond the box (only within the half-cell margin) counts as unreached.
  const bool insideX[2] = {x0 >= 0, x0 + 1 < dims.x}, insideY[2] = {y0 >= 0, y0 + 1 < dims.y};
  const std::ptrdiff_t rowStride = dims.x;
  const std::ptrdiff_t layerStride = std::ptrdiff_t(dims.x) * dims.y;
  const float* values = grid.values.data();

  int z0 = 0;
  double weightZ[2] = {1.0, 0.0};
  bool insideZ[2] = {true, false};
  if (!planar) {
    const double floorZ = std::floor(index.z);
    z0 = int(floorZ);
    const double fz = index.z - floorZ;
    weightZ[0] = 1.0 - fz;
    weightZ[1] = fz;
    insideZ[0] = z0 >= 0;
    insideZ[1] = z0 + 1 < dims.z;
  }
  for (int c = 0; c < 2; ++c) {
    if (!insideZ[c] || weightZ[c] == 0.0) continue;
    for (int b = 0; b < 2; ++b) {
      if (!insideY[b]) continue;
      const double weightZY = weightZ[c] * weightY[b];
      if (weightZY == 0.0) continue;
      const std::ptrdiff_t rowStart = (z0 + c) * layerStride + (y0 + b) * rowStride + x0;
      for (int a = 0; a < 2; ++a) {
        if (!insideX[a]) continue;
        const float d = values[rowStart + a];
        const double w = weightZY * weightX[a];
        if (d < 0.0f || w == 0.0) continue;  // kUnreached: occupied or cut off
        blend.weightedSum += w * double(d);
        blend.weight += w;
      }
    }
  }
  return blend;
}

}  // namespace

Potential::Potential(std::shared_ptr<const DistanceMap> map) : map_(std::move(map)) {
  if (!map_) throw InputError("potential: no distance map");
  if (map_->distance.values.size() != map_->distance.box.cellCount())
    throw InputError("potential: distance map values do not match its cell box");
}

double Potential::operator()(const glm::dvec3& world) const {
  const Blend blend = blendReached(*map_, world);
  return blend.weight > 0.0 ? blend.weightedSum / blend.weight : kInfinity;
}

bool Potential::reachable(const glm::dvec3& world) const { return blendReached(*map_, world).weight > 0.0; }

}  // namespace clamber
