// Voxelisation (fields/Voxelize.h) and FIELD.vdb (fields/VdbExport.h) on tiny hand-made
// meshes whose every cell can be worked out by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "fields/VdbExport.h"
#include "fields/Voxelize.h"
#include "geometry/Error.h"
#include "tests/support/Meshes.h"

namespace clamber {
namespace {

using clamber::testing::makeBox;

TriangleMesh makeQuad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d) {
  TriangleMesh mesh;
  mesh.vertices = {a, b, c, d};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

VoxelizeOptions optionsWithVoxel(double voxelSize) {
  VoxelizeOptions options;
  options.frame.voxelSize = voxelSize;
  return options;
}

bool inRange(int v, int lo, int hi) { return v >= lo && v <= hi; }

std::size_t countOccupied(const DenseGrid<std::uint8_t>& grid) {
  std::size_t n = 0;
  for (std::uint8_t v : grid.values) n += v;
  return n;
}

// The box [0,1] x [0,0.5] x [0,0.75] at voxel 0.25 spans index [0,4] x [0,2] x [0,3]: its
// faces pass through cell centres, so the surface cells are that block's shell and the
// cells i 1..3, j 1, k 1..2 are inside.
TEST(Voxelize, ClosedBoxCellByCell) {
  const TriangleMesh box3 = makeBox({0, 0, 0}, {1, 0.5f, 0.75f});
  const VoxelField field = voxelize(box3, optionsWithVoxel(0.25));
  EXPECT_TRUE(field.signedDistance);
  EXPECT_TRUE(analyseMesh(box3).closed());
  EXPECT_EQ(field.occupancy.box.min, glm::ivec3(-2, -2, -2));
  EXPECT_EQ(field.occupancy.box.max, glm::ivec3(6, 4, 5));
  const CellBox& box = field.occupancy.box;
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i) {
        const bool expected = inRange(i, 0, 4) && inRange(j, 0, 2) && inRange(k, 0, 3);
        EXPECT_EQ(field.occupancy.at({i, j, k}), expected ? 1 : 0) << i << "," << j << "," << k;
      }
  EXPECT_EQ(countOccupied(field.occupancy), 60u);
}

// Same box without its top (+y) face: open, so only the cells the surface passes through
// are occupied; the inside (i 1..3, j 1..2, k 1..2) stays free.
TEST(Voxelize, OpenBoxOnlySurfaceCells) {
  const TriangleMesh open = makeBox({0, 0, 0}, {1, 0.5f, 0.75f}, 3);
  const VoxelField field = voxelize(open, optionsWithVoxel(0.25));
  EXPECT_FALSE(field.signedDistance);
  EXPECT_FALSE(analyseMesh(open).closed());
  const CellBox& box = field.occupancy.box;
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i) {
        const bool inBlock = inRange(i, 0, 4) && inRange(j, 0, 2) && inRange(k, 0, 3);
        const bool onRemainingFace = i == 0 || i == 4 || j == 0 || k == 0 || k == 3;
        EXPECT_EQ(field.occupancy.at({i, j, k}), inBlock && onRemainingFace ? 1 : 0) << i << "," << j << "," << k;
      }
  EXPECT_EQ(countOccupied(field.occupancy), 48u);
}

// A fin on the box's edge (0,0,0)-(1,0,0) makes that edge non-manifold: not closed, so
// the box's inside cells stay free and only the surface (box shell plus fin) is occupied.
TEST(Voxelize, NonManifoldEdgeIsNotClosed) {
  TriangleMesh mesh = makeBox({0, 0, 0}, {1, 0.5f, 0.75f});
  mesh.vertices.push_back({0.5f, -0.5f, 0.0f});
  mesh.triangles.push_back({0, 1, unsigned(mesh.vertices.size() - 1)});
  EXPECT_FALSE(analyseMesh(mesh).closed());
  const VoxelField field = voxelize(mesh, optionsWithVoxel(0.25));
  EXPECT_FALSE(field.signedDistance);
  EXPECT_EQ(field.occupancy.at({2, 1, 1}), 0);   // inside the box
  EXPECT_EQ(field.occupancy.at({2, -1, 0}), 1);  // on the fin (y -0.25, z 0)
  EXPECT_EQ(field.occupancy.at({2, -1, 1}), 0);  // beside the fin
}

// A square plate at y = 0.3 (voxel 1) over x, z in [0.2, 2.7]: it crosses cells j = 0,
// i and k 0..3 (cell c covers [c - 0.5, c + 0.5]), and nothing else.
TEST(Voxelize, HorizontalPlateCrossesOneLayer) {
  const TriangleMesh plate = makeQuad({0.2f, 0.3f, 0.2f}, {2.7f, 0.3f, 0.2f}, {2.7f, 0.3f, 2.7f}, {0.2f, 0.3f, 2.7f});
  const VoxelField field = voxelize(plate, optionsWithVoxel(1.0));
  EXPECT_FALSE(field.signedDistance);
  EXPECT_EQ(field.occupancy.box.min, glm::ivec3(-2, -2, -2));
  EXPECT_EQ(field.occupancy.box.max, glm::ivec3(5, 2, 5));
  const CellBox& box = field.occupancy.box;
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i)
        EXPECT_EQ(field.occupancy.at({i, j, k}), (j == 0 && inRange(i, 0, 3) && inRange(k, 0, 3)) ? 1 : 0)
            << i << "," << j << "," << k;
}

// A tilted plate y = 0.37x + 0.61z + 0.13 over x, z in [0, 6] (voxel 1). For a cell whose
// x-z square lies inside the plate, the plate meets the cell exactly when the plane does:
// |0.37x - y + 0.61z + 0.13| <= (0.37 + 1 + 0.61) / 2 at its centre. Many cells of the
// triangles' bounding boxes fail that, so a bounding-box test would not pass.
TEST(Voxelize, TiltedPlateMatchesPlaneBoxTest) {
  auto height = [](float x, float z) { return 0.37f * x + 0.61f * z + 0.13f; };
  const TriangleMesh plate = makeQuad({0, height(0, 0), 0}, {6, height(6, 0), 0}, {6, height(6, 6), 6},
                                      {0, height(0, 6), 6});
  const VoxelField field = voxelize(plate, optionsWithVoxel(1.0));
  const CellBox& box = field.occupancy.box;
  int checked = 0, occupied = 0, freeInBounds = 0;
  for (int k = 1; k <= 5; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = 1; i <= 5; ++i) {
        const double numerator = 0.37 * i - j + 0.61 * k + 0.13;
        const double radius = 0.5 * (0.37 + 1.0 + 0.61);
        if (std::abs(std::abs(numerator) - radius) < 1e-4) continue;  // touching: either answer
        const bool expected = std::abs(numerator) < radius;
        EXPECT_EQ(field.occupancy.at({i, j, k}), expected ? 1 : 0) << i << "," << j << "," << k;
        ++checked;
        occupied += expected;
        if (!expected && j >= 0 && j <= int(std::ceil(height(6, 6)))) ++freeInBounds;
      }
  EXPECT_GT(checked, 100);
  EXPECT_GT(occupied, 25);
  EXPECT_GT(freeInBounds, 50);
}

// Planar grid, plane z = 0 (world axes): the box [0,1] x [0,0.5] x [-0.3,0.4] crosses it in
// the rectangle [0,1] x [0,0.5] = index [0,4] x [0,2]. Only k = 0 exists; the box's ±z faces
// are off the plane and mark nothing.
TEST(Voxelize, PlanarSectionOfClosedBox) {
  VoxelizeOptions options = optionsWithVoxel(0.25);
  options.planar = true;
  const VoxelField field = voxelize(makeBox({0, 0, -0.3f}, {1, 0.5f, 0.4f}), options);
  EXPECT_TRUE(field.planar);
  EXPECT_EQ(field.occupancy.box.min, glm::ivec3(-2, -2, 0));
  EXPECT_EQ(field.occupancy.box.max, glm::ivec3(6, 4, 0));
  const CellBox& box = field.occupancy.box;
  for (int j = box.min.y; j <= box.max.y; ++j)
    for (int i = box.min.x; i <= box.max.x; ++i)
      EXPECT_EQ(field.occupancy.at({i, j, 0}), (inRange(i, 0, 4) && inRange(j, 0, 2)) ? 1 : 0) << i << "," << j;
}

// The planner's grid (withSdf = false, src/scene/Environment.cpp): the same occupancy cell for
// cell, in 3D and on a plane, with no distance grid; a plate 40 m wide (a level's floor) under
// a 1 m box drops the sdf band's bytes from the memory estimate.
TEST(Voxelize, WithoutSdfSameOccupancyNoDistanceGrid) {
  TriangleMesh scene = makeBox({0, 0, -0.3f}, {1, 0.5f, 0.4f});
  const TriangleMesh floor = makeQuad({-20, -0.1f, -20}, {-20, -0.1f, 20}, {20, -0.1f, 20}, {20, -0.1f, -20});
  const std::uint32_t base = std::uint32_t(scene.vertices.size());
  scene.vertices.insert(scene.vertices.end(), floor.vertices.begin(), floor.vertices.end());
  for (const glm::uvec3& t : floor.triangles) scene.triangles.push_back(t + glm::uvec3(base));
  for (bool planar : {false, true}) {
    VoxelizeOptions with = optionsWithVoxel(0.25), without = with;
    with.planar = without.planar = planar;
    without.withSdf = false;
    const VoxelField a = voxelize(scene, with), b = voxelize(scene, without);
    EXPECT_TRUE(a.sdf != nullptr);
    EXPECT_TRUE(b.sdf == nullptr);
    EXPECT_EQ(b.sdfSeconds, 0.0);
    ASSERT_EQ(a.occupancy.box.min, b.occupancy.box.min);
    ASSERT_EQ(a.occupancy.box.max, b.occupancy.box.max);
    EXPECT_EQ(a.occupancy.values, b.occupancy.values) << "planar " << planar;
    EXPECT_GT(countOccupied(b.occupancy), 0u);
    EXPECT_LT(estimateVoxelizeBytes(scene, without), estimateVoxelizeBytes(scene, with));
  }
}

// The same box without its +z face is open: the section's ring only, interior i 1..3, j 1 free.
TEST(Voxelize, PlanarSectionOfOpenBoxIsRingOnly) {
  VoxelizeOptions options = optionsWithVoxel(0.25);
  options.planar = true;
  const VoxelField field = voxelize(makeBox({0, 0, -0.3f}, {1, 0.5f, 0.4f}, 5), options);
  const CellBox& box = field.occupancy.box;
  for (int j = box.min.y; j <= box.max.y; ++j)
    for (int i = box.min.x; i <= box.max.x; ++i) {
      const bool ring = inRange(i, 0, 4) && inRange(j, 0, 2) && (i == 0 || i == 4 || j == 0 || j == 2);
      EXPECT_EQ(field.occupancy.at({i, j, 0}), ring ? 1 : 0) << i << "," << j;
    }
  EXPECT_EQ(countOccupied(field.occupancy), 12u);
}

// A rotated plane: x = 0.5, with u = +y, v = +z. The box [0,1] x [0,0.5] x [0,0.75] is cut
// in y, z = [0,0.5] x [0,0.75] = index u [0,2], v [0,3]; inside: u 1, v 1..2.
TEST(Voxelize, PlanarRotatedFrame) {
  VoxelizeOptions options = optionsWithVoxel(0.25);
  options.planar = true;
  options.frame.origin = {0.5, 0.0, 0.0};
  options.frame.axisU = {0, 1, 0};
  options.frame.axisV = {0, 0, 1};
  options.frame.axisW = {1, 0, 0};
  const VoxelField field = voxelize(makeBox({0, 0, 0}, {1, 0.5f, 0.75f}), options);
  EXPECT_EQ(field.occupancy.box.min, glm::ivec3(-2, -2, 0));
  EXPECT_EQ(field.occupancy.box.max, glm::ivec3(4, 5, 0));
  const CellBox& box = field.occupancy.box;
  for (int j = box.min.y; j <= box.max.y; ++j)
    for (int i = box.min.x; i <= box.max.x; ++i)
      EXPECT_EQ(field.occupancy.at({i, j, 0}), (inRange(i, 0, 2) && inRange(j, 0, 3)) ? 1 : 0) << i << "," << j;
}

TEST(Voxelize, RefusesBadVoxelSizes) {
  const TriangleMesh box = makeBox({0, 0, 0}, {1, 1, 1});
  for (double bad : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      voxelize(box, optionsWithVoxel(bad));
      ADD_FAILURE() << "voxel size " << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("voxel size must be a positive"), std::string::npos) << e.what();
    }
  }
}

// A unit cube at 1 mm: (1000 + 1 + 2*2)^3 = 1.015e9 cells at >= 9 bytes each is over 4 GiB.
TEST(Voxelize, MemoryCapMessage) {
  const TriangleMesh cube = makeBox({0, 0, 0}, {1, 1, 1});
  const VoxelizeOptions options = optionsWithVoxel(0.001);
  const double cells = 1005.0 * 1005.0 * 1005.0;
  const std::size_t bytes = estimateVoxelizeBytes(cube, options);
  EXPECT_GE(double(bytes), 9.0 * cells);
  EXPECT_LT(double(bytes), 12.0 * cells);
  char gib[32];
  std::snprintf(gib, sizeof gib, "%.1f", double(bytes) / double(std::size_t(1) << 30));
  try {
    voxelize(cube, options);
    ADD_FAILURE() << "no memory-cap error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "voxel size 0.001 m needs " + std::string(gib) + " GiB for 1.02e9 cells, more than the 4 GiB cap");
  }
  // The same grid passes under a larger cap (checked without building it: estimate only).
  EXPECT_LT(double(estimateVoxelizeBytes(cube, optionsWithVoxel(0.01))), 4.0 * double(std::size_t(1) << 30));
}

std::string temporaryPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("clamber_voxelize_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// A DistanceMap made by hand over the field's box: free cells with i + j + k even are
// "reached" with distance (i + 2j + 3k + 20) * S, the rest unreached.
DistanceMap handMadeDistance(const VoxelField& field) {
  DistanceMap map;
  map.frame = field.frame;
  map.distance = DenseGrid<float>(field.occupancy.box, kUnreached);
  const CellBox& box = field.occupancy.box;
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i)
        if (!field.occupancy.at({i, j, k}) && (i + j + k) % 2 == 0) {
          map.distance.at({i, j, k}) = float((i + 2 * j + 3 * k + 20) * field.frame.voxelSize);
          ++map.reachedCells;
        }
  return map;
}

TEST(VdbExport, RoundTripOfAllThreeGrids) {
  const VoxelField field = voxelize(makeBox({0, 0, 0}, {1, 0.5f, 0.75f}), optionsWithVoxel(0.25));
  const DistanceMap distance = handMadeDistance(field);
  const std::string path = temporaryPath("roundtrip.vdb");
  const glm::dvec3 goal(-0.25, 0.5, 1.0);
  writeFieldVdb(path, field, distance, goal);
  const FieldReadback back = readFieldVdb(path);
  std::filesystem::remove(path);

  EXPECT_EQ(back.units, "m");
  EXPECT_DOUBLE_EQ(back.voxelSize, 0.25);
  EXPECT_EQ(back.goal, goal);
  EXPECT_TRUE(back.sdfIsLevelSet);
  EXPECT_TRUE(back.sameTransform);
  EXPECT_EQ(back.frame.origin, glm::dvec3(0.0));
  EXPECT_EQ(back.frame.axisU, glm::dvec3(1, 0, 0));
  EXPECT_EQ(back.frame.axisV, glm::dvec3(0, 1, 0));
  EXPECT_EQ(back.frame.axisW, glm::dvec3(0, 0, 1));
  ASSERT_EQ(back.occupancy.box.min, field.occupancy.box.min);
  ASSERT_EQ(back.occupancy.box.max, field.occupancy.box.max);
  EXPECT_EQ(back.occupancy.values, field.occupancy.values);
  EXPECT_EQ(back.distance.values, distance.distance.values);

  // sdf by hand: cell (2,1,1) is one voxel from the faces j = 0, j = 2 and k = 0; (-1,1,1)
  // one voxel outside x = 0; the grid corner (-2,-2,-2) is sqrt(12) > 3 voxels out (beyond
  // the default band), so it reads the exterior background band * 0.25.
  EXPECT_NEAR(back.sdf.at({2, 1, 1}), -0.25f, 0.01f);
  EXPECT_NEAR(back.sdf.at({-1, 1, 1}), 0.25f, 0.01f);
  EXPECT_NEAR(back.sdf.at({-2, -2, -2}), float(VoxelizeOptions().sdfBandVoxels * 0.25), 1e-6f);
  // Sign agrees with occupancy off the surface: inside cells negative, outside positive.
  const CellBox& box = back.sdf.box;
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i) {
        const bool inside = inRange(i, 1, 3) && j == 1 && inRange(k, 1, 2);
        const bool outside = !(inRange(i, 0, 4) && inRange(j, 0, 2) && inRange(k, 0, 3));
        if (inside) {
          EXPECT_LT(back.sdf.at({i, j, k}), 0.0f) << i << "," << j << "," << k;
        }
        if (outside) {
          EXPECT_GT(back.sdf.at({i, j, k}), 0.0f) << i << "," << j << "," << k;
        }
      }
}

// Open mesh: the sdf is unsigned (never negative) but still of class level set; a rotated
// planar frame survives the trip through the VDB transform.
TEST(VdbExport, RoundTripOpenMeshRotatedPlane) {
  VoxelizeOptions options = optionsWithVoxel(0.25);
  options.planar = true;
  options.frame.origin = {0.5, 0.0, 0.0};
  options.frame.axisU = {0, 1, 0};
  options.frame.axisV = {0, 0, 1};
  options.frame.axisW = {1, 0, 0};
  const VoxelField field = voxelize(makeBox({0, 0, 0}, {1, 0.5f, 0.75f}, 3), options);
  const DistanceMap distance = handMadeDistance(field);
  const std::string path = temporaryPath("planar.vdb");
  writeFieldVdb(path, field, distance, {0.5, 0.1, 0.1});
  const FieldReadback back = readFieldVdb(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(back.sdfIsLevelSet);
  EXPECT_TRUE(back.sameTransform);
  EXPECT_NEAR(glm::length(back.frame.origin - options.frame.origin), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(back.frame.axisU - options.frame.axisU), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(back.frame.axisV - options.frame.axisV), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(back.frame.axisW - options.frame.axisW), 0.0, 1e-12);
  EXPECT_EQ(back.occupancy.values, field.occupancy.values);
  EXPECT_EQ(back.distance.values, distance.distance.values);
  for (float v : back.sdf.values) EXPECT_GE(v, 0.0f);
  // Cell (u 1, v 1) = world (0.5, 0.25, 0.25): 0.25 from the faces y = 0 and z = 0.
  EXPECT_NEAR(back.sdf.at({1, 1, 0}), 0.25f, 0.01f);
}

TEST(VdbExport, MissingFileIsInputError) {
  EXPECT_THROW(readFieldVdb(temporaryPath("does-not-exist.vdb")), InputError);
}

}  // namespace
}  // namespace clamber

namespace clamber {
namespace {

TriangleMesh unite(const std::vector<TriangleMesh>& parts) {
  TriangleMesh all;
  for (const TriangleMesh& part : parts) {
    const unsigned base = unsigned(all.vertices.size());
    all.vertices.insert(all.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const glm::uvec3& t : part.triangles) all.triangles.push_back(t + glm::uvec3(base));
  }
  return all;
}

// A room closed on all six sides by 0.2 m slabs (each a closed box; slabs overlap at the
// corners). The air inside is enclosed, yet free: only the slabs are solid.
TEST(Voxelize, EnclosedRoomAirStaysFree) {
  const float t = 0.2f;
  const TriangleMesh room = unite({makeBox({0, 0, 0}, {2, t, 2}), makeBox({0, 2 - t, 0}, {2, 2, 2}),
                                   makeBox({0, 0, 0}, {t, 2, 2}), makeBox({2 - t, 0, 0}, {2, 2, 2}),
                                   makeBox({0, 0, 0}, {2, 2, t}), makeBox({0, 0, 2 - t}, {2, 2, 2})});
  const VoxelField field = voxelize(room, optionsWithVoxel(0.1));
  ASSERT_TRUE(field.signedDistance);
  // Cell centres at multiples of 0.1: the slabs cover indices 0..2 and 18..20 on each axis.
  for (int k = 0; k <= 20; ++k)
    for (int j = 0; j <= 20; ++j)
      for (int i = 0; i <= 20; ++i) {
        const bool wall = i <= 2 || i >= 18 || j <= 2 || j >= 18 || k <= 2 || k >= 18;
        ASSERT_EQ(field.occupancy.at({i, j, k}), wall ? 1 : 0) << i << "," << j << "," << k;
      }
}

// Two overlapping cubes are solid in their union, including the overlap (parity would
// call the overlap empty).
TEST(Voxelize, OverlappingSolidsAreTheirUnion) {
  const TriangleMesh both = unite({makeBox({0, 0, 0}, {1, 1, 1}), makeBox({0.5f, 0.5f, 0.5f}, {1.5f, 1.5f, 1.5f})});
  const VoxelField field = voxelize(both, optionsWithVoxel(0.125));
  EXPECT_EQ(field.occupancy.at({6, 6, 6}), 1);   // (0.75, 0.75, 0.75): inside both
  EXPECT_EQ(field.occupancy.at({2, 2, 2}), 1);   // inside the first only
  EXPECT_EQ(field.occupancy.at({10, 10, 10}), 1);  // inside the second only
  EXPECT_EQ(field.occupancy.at({10, 2, 2}), 0);  // (1.25, 0.25, 0.25): outside both
  VoxelizeOptions planar = optionsWithVoxel(0.125);
  planar.planar = true;
  planar.frame.origin = {0.0, 0.0, 0.75};  // the plane z = 0.75 cuts both cubes
  const VoxelField slice = voxelize(both, planar);
  EXPECT_EQ(slice.occupancy.at({6, 6, 0}), 1);
  EXPECT_EQ(slice.occupancy.at({2, 2, 0}), 1);
  EXPECT_EQ(slice.occupancy.at({10, 10, 0}), 1);
  EXPECT_EQ(slice.occupancy.at({10, 2, 0}), 0);
}

}  // namespace
}  // namespace clamber
