#pragma once
// Private to fields/Voxelize.cpp and fields/VdbExport.cpp: the OpenVDB side of a VoxelField.
// Never include this from a public header (OpenVDB costs ~15 s per translation unit).

#include <openvdb/openvdb.h>

#include "fields/Grid.h"

namespace clamber {

// The narrow-band distance grid behind VoxelField::sdf (declared opaque in Voxelize.h).
struct SdfVolume {
  openvdb::FloatGrid::Ptr grid;
};

// Registers OpenVDB's grid types once per process (thread-safe).
void initializeOpenVdb();

// The GridFrame as an OpenVDB transform: index (i,j,k) -> origin + S*(i*axisU + j*axisV + k*axisW).
// World-aligned frames give a plain linear (scale + translate) map; rotated planar frames an
// affine map with the same voxel size.
openvdb::math::Transform::Ptr transformOf(const GridFrame& frame);

}  // namespace clamber
