// Wavefront distance map and potential (paper 3.2): hand-computed grids, cell by cell, and a
// brute-force cross-check against a textbook std::queue BFS.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "fields/Potential.h"
#include "fields/Wavefront.h"
#include "geometry/Error.h"

namespace clamber {
namespace {

constexpr double kVoxel = 0.1;
constexpr int X = -1;  // "unreached" in the hand-written tables
// Distances are stored as float: interpolated values carry ~1e-8 m of rounding.
constexpr double kTolerance = 1e-6;

GridFrame frameWithVoxel(double voxel) {
  GridFrame frame;
  frame.voxelSize = voxel;
  return frame;
}

DenseGrid<std::uint8_t> emptyGrid(const glm::ivec3& min, const glm::ivec3& dims) {
  CellBox box;
  box.min = min;
  box.max = min + dims - glm::ivec3(1);
  return DenseGrid<std::uint8_t>(box, 0);
}

// Expected steps per cell -> expected distance, exactly as promised: steps * voxel, in float.
float stepsToDistance(int steps) { return steps < 0 ? kUnreached : float(double(steps) * kVoxel); }

std::string cellName(const glm::ivec3& c) {
  return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) + ")";
}

// 7x5 planar box, wall at column i = 3 with a doorway at row j = 1, goal at the lower-left
// corner. Box min is offset from the origin so absolute cell indices are exercised.
//   j=4:  4 5 6 X 8 9 10
//   j=3:  3 4 5 X 7 8 9
//   j=2:  2 3 4 X 6 7 8
//   j=1:  1 2 3 4 5 6 7      <- doorway (3,1): 3 + 1 steps
//   j=0:  0 1 2 X 6 7 8      right side: 4 + |i-3| + |j-1|
const glm::ivec3 kDoorMin{10, -2, 5};
const int kDoorSteps[5][7] = {
    {0, 1, 2, X, 6, 7, 8},  // j = 0
    {1, 2, 3, 4, 5, 6, 7},  // j = 1
    {2, 3, 4, X, 6, 7, 8},  // j = 2
    {3, 4, 5, X, 7, 8, 9},  // j = 3
    {4, 5, 6, X, 8, 9, 10}, // j = 4
};

DenseGrid<std::uint8_t> doorwayGrid() {
  DenseGrid<std::uint8_t> occupancy = emptyGrid(kDoorMin, {7, 5, 1});
  for (int j = 0; j < 5; ++j)
    if (j != 1) occupancy.at(kDoorMin + glm::ivec3(3, j, 0)) = 1;
  return occupancy;
}

std::shared_ptr<const DistanceMap> doorwayMap() {
  return std::make_shared<const DistanceMap>(
      computeWavefront(frameWithVoxel(kVoxel), doorwayGrid(), kDoorMin));
}

TEST(Wavefront, PlanarDoorwayEveryCell) {
  const DistanceMap map = computeWavefront(frameWithVoxel(kVoxel), doorwayGrid(), kDoorMin);
  EXPECT_EQ(map.goalCell, kDoorMin);
  EXPECT_EQ(map.distance.box.min, kDoorMin);
  ASSERT_EQ(map.distance.values.size(), 35u);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) {
      const glm::ivec3 cell = kDoorMin + glm::ivec3(i, j, 0);
      EXPECT_FLOAT_EQ(map.distance.at(cell), stepsToDistance(kDoorSteps[j][i])) << cellName(cell);
    }
  EXPECT_EQ(map.reachedCells, 35u - 4u);
  EXPECT_GE(map.buildSeconds, 0.0);
}

// 4x4x3 room: layer k = 1 is a solid slab except a hole at (3,3,1); goal at (0,0,0).
//   k = 0: i + j;  hole: 3 + 3 + 1 = 7;  k = 2: 8 + (3 - i) + (3 - j).
int roomSteps(int i, int j, int k) {
  if (k == 0) return i + j;
  if (k == 1) return (i == 3 && j == 3) ? 7 : X;
  return 8 + (3 - i) + (3 - j);
}

DenseGrid<std::uint8_t> slabRoomGrid() {
  DenseGrid<std::uint8_t> occupancy = emptyGrid({0, 0, 0}, {4, 4, 3});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      if (!(i == 3 && j == 3)) occupancy.at({i, j, 1}) = 1;
  return occupancy;
}

TEST(Wavefront, RoomWithSlabAndHoleEveryCell) {
  const DistanceMap map = computeWavefront(frameWithVoxel(kVoxel), slabRoomGrid(), {0, 0, 0});
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        EXPECT_FLOAT_EQ(map.distance.at({i, j, k}), stepsToDistance(roomSteps(i, j, k)))
            << cellName({i, j, k});
  EXPECT_EQ(map.reachedCells, 16u + 1u + 16u);
}

TEST(Wavefront, PlanarIsFourConnectedNotDiagonal) {
  // 3x3 with (1,0) and (0,1) blocked: (1,1) touches the goal diagonally, but 4-connected the
  // goal has no free neighbour, so nothing else is reached.
  DenseGrid<std::uint8_t> occupancy = emptyGrid({0, 0, 0}, {3, 3, 1});
  occupancy.at({1, 0, 0}) = 1;
  occupancy.at({0, 1, 0}) = 1;
  const DistanceMap map = computeWavefront(frameWithVoxel(kVoxel), occupancy, {0, 0, 0});
  EXPECT_EQ(map.reachedCells, 1u);
  EXPECT_FLOAT_EQ(map.distance.at({1, 1, 0}), kUnreached);
  EXPECT_FLOAT_EQ(map.distance.at({2, 2, 0}), kUnreached);
}

TEST(Wavefront, EnclosedPocketStaysUnreached) {
  // 5x5x3 open box; the centre cell (2,2,1) is enclosed by its six neighbours.
  DenseGrid<std::uint8_t> occupancy = emptyGrid({-3, 0, 2}, {5, 5, 3});
  const glm::ivec3 pocket{-1, 2, 3};
  const glm::ivec3 around[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::ivec3& d : around) occupancy.at(pocket + d) = 1;
  const DistanceMap map = computeWavefront(frameWithVoxel(kVoxel), occupancy, {-3, 0, 2});
  EXPECT_FLOAT_EQ(map.distance.at(pocket), kUnreached);
  for (const glm::ivec3& d : around) EXPECT_FLOAT_EQ(map.distance.at(pocket + d), kUnreached);
  EXPECT_EQ(map.reachedCells, 75u - 7u);
  // The far corner is still Manhattan-reachable: 4 + 4 + 2 steps.
  EXPECT_FLOAT_EQ(map.distance.at({1, 4, 4}), stepsToDistance(10));
}

TEST(Wavefront, GoalInsideObstacleIsInputError) {
  try {
    computeWavefront(frameWithVoxel(kVoxel), doorwayGrid(), kDoorMin + glm::ivec3(3, 2, 0));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("goal cell (13,0,5)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
  }
}

TEST(Wavefront, GoalOutsideGridIsInputError) {
  for (const glm::ivec3& goal : {kDoorMin - glm::ivec3(1, 0, 0), kDoorMin + glm::ivec3(7, 0, 0),
                                 kDoorMin + glm::ivec3(0, 5, 0), kDoorMin + glm::ivec3(0, 0, 1)}) {
    try {
      computeWavefront(frameWithVoxel(kVoxel), doorwayGrid(), goal);
      FAIL() << "expected InputError for " << cellName(goal);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("outside the grid"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(computeWavefront(frameWithVoxel(kVoxel), DenseGrid<std::uint8_t>(), {0, 0, 0}), InputError);
}

TEST(Wavefront, MalformedInputIsInputError) {
  DenseGrid<std::uint8_t> shortValues = doorwayGrid();
  shortValues.values.pop_back();
  EXPECT_THROW(computeWavefront(frameWithVoxel(kVoxel), shortValues, kDoorMin), InputError);
  EXPECT_THROW(computeWavefront(frameWithVoxel(0.0), doorwayGrid(), kDoorMin), InputError);
  EXPECT_THROW(computeWavefront(frameWithVoxel(std::nan("")), doorwayGrid(), kDoorMin), InputError);
}

// ---- brute force ------------------------------------------------------------------------

// Textbook BFS: std::queue, bounds checks, integer steps; -1 = unreached.
std::vector<int> textbookSteps(const DenseGrid<std::uint8_t>& occupancy, const glm::ivec3& goal) {
  const glm::ivec3 dims = occupancy.box.dims();
  std::vector<int> steps(occupancy.values.size(), -1);
  const bool planar = dims.z == 1;
  const glm::ivec3 moves[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::queue<glm::ivec3> queue;
  steps[occupancy.index(goal)] = 0;
  queue.push(goal);
  while (!queue.empty()) {
    const glm::ivec3 cell = queue.front();
    queue.pop();
    for (int m = 0; m < (planar ? 4 : 6); ++m) {
      const glm::ivec3 next = cell + moves[m];
      if (!occupancy.box.contains(next) || occupancy.at(next) != 0) continue;
      int& s = steps[occupancy.index(next)];
      if (s >= 0) continue;
      s = steps[occupancy.index(cell)] + 1;
      queue.push(next);
    }
  }
  return steps;
}

void crossCheck(const glm::ivec3& min, const glm::ivec3& dims, double fill, std::uint32_t seed) {
  std::mt19937 random(seed);
  std::bernoulli_distribution occupied(fill);
  DenseGrid<std::uint8_t> occupancy = emptyGrid(min, dims);
  for (auto& v : occupancy.values) v = occupied(random) ? 1 : 0;
  std::uniform_int_distribution<int> pickX(0, dims.x - 1), pickY(0, dims.y - 1), pickZ(0, dims.z - 1);
  const glm::ivec3 goal = min + glm::ivec3(pickX(random), pickY(random), pickZ(random));
  occupancy.at(goal) = 0;

  const std::vector<int> expected = textbookSteps(occupancy, goal);
  const DistanceMap map = computeWavefront(frameWithVoxel(kVoxel), occupancy, goal);
  std::size_t expectedReached = 0, mismatches = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    expectedReached += expected[i] >= 0;
    if (map.distance.values[i] != stepsToDistance(expected[i]) && ++mismatches <= 5)
      ADD_FAILURE() << "seed " << seed << " cell #" << i << ": " << map.distance.values[i] << " vs "
                    << stepsToDistance(expected[i]);
  }
  EXPECT_EQ(mismatches, 0u) << "seed " << seed;
  EXPECT_EQ(map.reachedCells, expectedReached) << "seed " << seed;
}

TEST(Wavefront, MatchesTextbookBfsOnRandom3DGrids) {
  const double fills[] = {0.0, 0.1, 0.25, 0.35, 0.5};
  for (std::uint32_t seed = 1; seed <= 20; ++seed)
    crossCheck({-7, 3, 11}, {30, 30, 30}, fills[seed % 5], seed);
}

TEST(Wavefront, MatchesTextbookBfsOnOddShapes) {
  // Non-cubic and degenerate extents catch stride mix-ups; z = 1 is the planar case.
  const glm::ivec3 shapes[] = {{17, 30, 9}, {1, 40, 7}, {40, 1, 3}, {5, 6, 2}, {30, 30, 1}, {200, 3, 1}, {1, 1, 1}};
  std::uint32_t seed = 100;
  for (const glm::ivec3& dims : shapes)
    for (double fill : {0.1, 0.3}) crossCheck({2, -5, 0}, dims, fill, ++seed);
}

// ---- potential --------------------------------------------------------------------------

glm::dvec3 doorwayWorld(double i, double j, double w = 0.0) {
  // frame: origin 0, world axes; index = absolute cell coordinates.
  return glm::dvec3((kDoorMin.x + i) * kVoxel, (kDoorMin.y + j) * kVoxel, (kDoorMin.z + w) * kVoxel);
}

TEST(Potential, ExactAtCellCentres) {
  const Potential potential(doorwayMap());
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) {
      const double value = potential(doorwayWorld(i, j));
      if (kDoorSteps[j][i] < 0) {
        EXPECT_TRUE(std::isinf(value)) << i << "," << j;
        EXPECT_FALSE(potential.reachable(doorwayWorld(i, j)));
      } else {
        EXPECT_NEAR(value, kDoorSteps[j][i] * kVoxel, kTolerance) << i << "," << j;
        EXPECT_TRUE(potential.reachable(doorwayWorld(i, j)));
      }
    }
}

TEST(Potential, LinearBetweenReachedCells) {
  const Potential potential(doorwayMap());
  // Along row 0 between (0,0) = 0 and (1,0) = 1 step.
  for (double t : {0.1, 0.25, 0.5, 0.9}) EXPECT_NEAR(potential(doorwayWorld(t, 0)), t * kVoxel, kTolerance);
  // Inside the open left part the field is i + j, which bilinear interpolation reproduces.
  EXPECT_NEAR(potential(doorwayWorld(0.3, 1.7)), 2.0 * kVoxel, kTolerance);
  EXPECT_NEAR(potential(doorwayWorld(1.25, 2.5)), 3.75 * kVoxel, kTolerance);
}

TEST(Potential, RenormalisedNextToWall) {
  const Potential potential(doorwayMap());
  // Between (2,2) = 4 and the wall cell (3,2): only (2,2) counts, whatever the fraction.
  EXPECT_NEAR(potential(doorwayWorld(2.4, 2.0)), 4 * kVoxel, kTolerance);
  // Square (2..3, 2..3): reached (2,2) = 4 and (2,3) = 5, equal weights -> 4.5.
  EXPECT_NEAR(potential(doorwayWorld(2.5, 2.5)), 4.5 * kVoxel, kTolerance);
  // Square (2..3, 0..1): (2,0) = 2, (2,1) = 3, (3,1) = 4 reached, (3,0) wall. At (2.5, 0.5)
  // the three weights are 1/4 each -> (2 + 3 + 4) / 3.
  EXPECT_NEAR(potential(doorwayWorld(2.5, 0.5)), 3.0 * kVoxel, kTolerance);
  // Square (2..3, 1..2) at (2.25, 1.5): weights (2,1) .375, (3,1) .125, (2,2) .375, (3,2) wall.
  EXPECT_NEAR(potential(doorwayWorld(2.25, 1.5)), (0.375 * 3 + 0.125 * 4 + 0.375 * 4) / 0.875 * kVoxel, kTolerance);
}

TEST(Potential, InfiniteInPocketsAndOutside) {
  DenseGrid<std::uint8_t> occupancy = emptyGrid({0, 0, 0}, {5, 5, 1});
  for (const glm::ivec3& c : {glm::ivec3(2, 1, 0), glm::ivec3(1, 2, 0), glm::ivec3(3, 2, 0), glm::ivec3(2, 3, 0)})
    occupancy.at(c) = 1;  // (2,2) is a free pocket nobody reaches
  const Potential potential(
      std::make_shared<const DistanceMap>(computeWavefront(frameWithVoxel(kVoxel), occupancy, {0, 0, 0})));
  const glm::dvec3 pocket(0.2, 0.2, 0.0);
  EXPECT_TRUE(std::isinf(potential(pocket)));
  EXPECT_GT(potential(pocket), 0.0);
  EXPECT_FALSE(potential.reachable(pocket));
  // On the lines from the pocket centre to its walls only the pocket and walls weigh: +inf.
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(0.2, 0.23, 0.0))));
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(0.18, 0.2, 0.0))));
  // Off those lines the free diagonal cell (1,3) = 4 steps gets weight: finite again.
  EXPECT_NEAR(potential(glm::dvec3(0.17, 0.22, 0.0)), 4 * kVoxel, kTolerance);
  // Outside the box, NaN: +inf.
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(-0.06, 0.0, 0.0))));
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(0.0, 0.46, 0.0))));
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(0.46, 0.0, 0.0))));
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(0.0, -0.051, 0.0))));
  EXPECT_TRUE(std::isinf(potential(glm::dvec3(std::nan(""), 0.0, 0.0))));
  EXPECT_FALSE(potential.reachable(glm::dvec3(1e30, 0.0, 0.0)));
  // Within the half-cell margin of the box the edge cell alone counts.
  EXPECT_NEAR(potential(glm::dvec3(-0.04, 0.0, 0.0)), 0.0, kTolerance);
  EXPECT_NEAR(potential(glm::dvec3(0.44, 0.0, 0.0)), 4 * kVoxel, kTolerance);
}

TEST(Potential, PlanarIgnoresDistanceOffThePlane) {
  const Potential potential(doorwayMap());
  EXPECT_NEAR(potential(doorwayWorld(1.25, 2.5, 3.7)), 3.75 * kVoxel, kTolerance);
}

TEST(Potential, TrilinearInRoomRenormalisedAgainstSlab) {
  const Potential potential(
      std::make_shared<const DistanceMap>(computeWavefront(frameWithVoxel(kVoxel), slabRoomGrid(), {0, 0, 0})));
  // Exact at every reached centre, +inf at slab centres.
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const double value = potential(glm::dvec3(i, j, k) * kVoxel);
        if (roomSteps(i, j, k) < 0)
          EXPECT_TRUE(std::isinf(value)) << cellName({i, j, k});
        else
          EXPECT_NEAR(value, roomSteps(i, j, k) * kVoxel, kTolerance) << cellName({i, j, k});
      }
  // Between layer 0 and the slab: the slab corners drop out, layer 0's bilinear (i + j) remains.
  EXPECT_NEAR(potential(glm::dvec3(0.6, 1.3, 0.5) * kVoxel), 1.9 * kVoxel, kTolerance);
  // Between hole (3,3,1) = 7 and (3,3,2) = 8, along k: linear.
  EXPECT_NEAR(potential(glm::dvec3(3.0, 3.0, 1.25) * kVoxel), 7.25 * kVoxel, kTolerance);
  // Full trilinear in layer 2's open region? The cube (1..2, 1..2, 1..2) has slab corners at
  // k = 1, so only layer 2 (8 + (3-i) + (3-j)) counts.
  EXPECT_NEAR(potential(glm::dvec3(1.5, 1.25, 1.6) * kVoxel), (8 + 1.5 + 1.75) * kVoxel, kTolerance);
}

TEST(Potential, RejectsMissingMap) { EXPECT_THROW(Potential(nullptr), InputError); }

}  // namespace
}  // namespace clamber
