#pragma once
// Voxelisation of a triangle mesh into an occupancy grid and a narrow-band distance field.
//
// Occupancy follows the paper (section 3.2, after RPP [17]): a cell is free only when
// more than half of it is free space. Here a cell the surface passes through (exact
// triangle/box overlap) is occupied, and a cell entirely inside a closed mesh is occupied;
// every other cell is free. For open meshes (terrains, rooms) only surface cells are
// occupied. The signed distance (closed meshes) or unsigned distance (open meshes) comes
// from OpenVDB's meshToVolume and is kept as an OpenVDB grid for export.

#include <cstddef>
#include <memory>

#include "fields/Grid.h"
#include "geometry/Mesh.h"

namespace clamber {

// Free room kept around a mesh's bounds when planning or building a field for it: a standing
// character's height, so a goal standing on the mesh's top (a rock, a roof) lies in the grid. [m]
constexpr double kStandingRoomMetres = 2.5;

struct VoxelizeOptions {
  GridFrame frame;                          // voxel size [m, > 0], origin and axes
  bool planar = false;                      // 2D: only the layer k = 0 (axisW is the plane normal)
  int paddingCells = 2;                     // free margin around the mesh bounds [cells, >= 0]
  double sdfBandVoxels = 2.0;               // narrow band half-width of the sdf [voxels, >= 1]:
                                            // 2 is the widest OpenVDB fills without its band
                                            // expansion pass (bench: band 3 costs ~40 % more)
  std::size_t memoryCapBytes = std::size_t(4) << 30;  // refuse grids needing more [bytes]
  // Compute the distance grid (for export, `clamber field`). The planner reads occupancy
  // only and turns it off: on a section whose mesh holds a level-sized floor or sky
  // triangle, meshToVolume's 3D band around it was most of a planar field's build time.
  bool withSdf = true;
};

// Opaque handle on the OpenVDB distance grid (defined in the .cpp: no OpenVDB in headers).
struct SdfVolume;

struct VoxelField {
  GridFrame frame;
  bool planar = false;
  bool signedDistance = false;              // true when the mesh was closed
  DenseGrid<std::uint8_t> occupancy;        // 1 occupied, 0 free
  std::shared_ptr<const SdfVolume> sdf;  // null when built with withSdf = false
  double buildSeconds = 0.0;
  double sdfSeconds = 0.0;        // part of buildSeconds spent in OpenVDB's meshToVolume
  double occupancySeconds = 0.0;  // part spent on surface overlap and interior fill
};

// Throws InputError when the grid would exceed memoryCapBytes ("voxel size 0.001 needs
// 37 GiB, cap is 4 GiB"), or the voxel size is not a positive finite number.
VoxelField voxelize(const TriangleMesh& mesh, const VoxelizeOptions& options);

// Bytes voxelize() would need for this mesh and options (the memory-cap check).
std::size_t estimateVoxelizeBytes(const TriangleMesh& mesh, const VoxelizeOptions& options);

}  // namespace clamber
