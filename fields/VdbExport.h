#pragma once
// FIELD.vdb (see CONTRACT.md): grids `occupancy` (BoolGrid), `distance` (FloatGrid,
// background -1, active on reached cells) and `sdf` (FloatGrid, level-set class), one
// shared transform, metadata goal, voxel_size, units = "m". Written atomically.

#include <string>

#include "fields/Voxelize.h"
#include "fields/Wavefront.h"

namespace clamber {

void writeFieldVdb(const std::string& path, const VoxelField& voxels, const DistanceMap& distance,
                   const glm::dvec3& goalWorld);
// The same file's bytes, for an OutputSet that writes it with other files (`path` names it in
// errors). Throws InputError when OpenVDB cannot serialise the grids.
std::string fieldVdbBytes(const std::string& path, const VoxelField& voxels, const DistanceMap& distance,
                          const glm::dvec3& goalWorld);

// Reading back (tests, tools): the three grids as dense copies over the distance box.
struct FieldReadback {
  double voxelSize = 0.0;
  glm::dvec3 goal{0.0};
  std::string units;
  DenseGrid<std::uint8_t> occupancy;   // 1 where active-and-true
  DenseGrid<float> distance;           // kUnreached where inactive
  DenseGrid<float> sdf;                // value at each cell (background outside the band)
  bool sdfIsLevelSet = false;
  GridFrame frame;                     // rebuilt from the distance grid's transform
  bool sameTransform = false;          // all three grids carry the same transform
};
FieldReadback readFieldVdb(const std::string& path);

}  // namespace clamber
