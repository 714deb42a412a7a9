#include "fields/GoalField.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "geometry/Error.h"

namespace clamber {
namespace {

std::string formatPoint(const glm::dvec3& p) {
  char text[128];
  std::snprintf(text, sizeof text, "(%g,%g,%g)", p.x, p.y, p.z);
  return text;
}

}  // namespace

GoalField computeGoalField(const std::string& meshPath, const WorldFrame& frame, double voxelSize,
                           const glm::dvec3& goalInFileAxes, std::size_t memoryCapBytes) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", voxelSize);
    throw InputError(meshPath, "voxel size must be a positive finite number of metres, got " + std::string(text));
  }
  const TriangleMesh triangles = loadMesh(meshPath, frame);

  // The goal is in metres on the mesh file's axes; the field lives in the internal frame.
  GoalField field;
  field.goal = frame.directionToInternal(goalInFileAxes);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::vec3& v : triangles.vertices) {
    lo = glm::min(lo, glm::dvec3(v));
    hi = glm::max(hi, glm::dvec3(v));
  }
  // The grid reaches kStandingRoomMetres past the mesh's bounds, as the planner's does, so a
  // goal standing on the mesh's top is inside it.
  lo -= glm::dvec3(kStandingRoomMetres);
  hi += glm::dvec3(kStandingRoomMetres);
  if (glm::any(glm::lessThan(field.goal, lo)) || glm::any(glm::greaterThan(field.goal, hi))) {
    const glm::dvec3 a = frame.directionToFile(lo), b = frame.directionToFile(hi);
    throw InputError(meshPath, "goal " + formatPoint(goalInFileAxes) +
                                   " is outside the grid (the mesh bounds and 2.5 m around them) [" +
                                   formatPoint(glm::min(a, b)) + ", " + formatPoint(glm::max(a, b)) + "]");
  }

  VoxelizeOptions voxelOptions;
  voxelOptions.frame.voxelSize = voxelSize;
  voxelOptions.paddingCells = int(std::ceil(kStandingRoomMetres / voxelSize));
  voxelOptions.memoryCapBytes = memoryCapBytes;
  try {
    field.voxels = voxelize(triangles, voxelOptions);
  } catch (const InputError& e) {
    throw InputError(meshPath, e.what());
  }

  const glm::ivec3 goalCell = field.voxels.frame.cellOf(field.goal);
  if (field.voxels.occupancy.at(goalCell)) {
    char cell[96];
    std::snprintf(cell, sizeof cell, "(%d,%d,%d)", goalCell.x, goalCell.y, goalCell.z);
    throw InputError(meshPath, "goal " + formatPoint(goalInFileAxes) + " is inside a wall: its cell " + cell +
                                   " is occupied");
  }
  field.distance = computeWavefront(field.voxels.frame, field.voxels.occupancy, goalCell);
  return field;
}

}  // namespace clamber
