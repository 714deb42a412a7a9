#pragma once
// The whole of `clamber field` short of writing the file: load a mesh, voxelise it and run
// the wavefront from a goal point (paper 3.2). Used by the CLI and the Python module.

#include <cstddef>
#include <string>

#include <glm/vec3.hpp>

#include "fields/Voxelize.h"
#include "fields/Wavefront.h"
#include "geometry/Mesh.h"

namespace clamber {

struct GoalField {
  VoxelField voxels;
  DistanceMap distance;
  glm::dvec3 goal{0.0};  // internal frame (metres, +Y up)
};

// `goalInFileAxes` is in metres on the mesh file's axes (frame.up says which is up).
// Throws InputError("MESH: reason") for an unreadable mesh, a voxel size that is not a
// positive finite number, a grid over memoryCapBytes, a goal outside the mesh bounds or
// in an occupied cell.
GoalField computeGoalField(const std::string& meshPath, const WorldFrame& frame, double voxelSize,
                           const glm::dvec3& goalInFileAxes, std::size_t memoryCapBytes);

}  // namespace clamber
