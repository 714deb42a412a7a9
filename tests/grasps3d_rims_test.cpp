// The 3D grasp pass on rounded and chamfered rims (judged over rimWidth, as the 2D sections
// are) and friction holds on slopes within the friction cone. Every mesh is a 2D profile
// extruded along z, so the known answers are the 2D ones (tests/grasps_test.cpp,
// SectionGrasps.RoundedRim* and ChamferedRim*) repeated at each point of the z lattice.
#include <cmath>
#include <map>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geometry/Grasps.h"
#include "geometry/Mesh.h"

namespace clamber {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDepth = 1.2;  // every profile is extruded over z in [0, 1.2]

// A convex counter-clockwise XY polygon extruded over z in [0, kDepth], outward wound (side
// quads as two triangles, caps as fans).
TriangleMesh extrude(const std::vector<glm::dvec2>& profile) {
  TriangleMesh m;
  const auto n = static_cast<unsigned>(profile.size());
  for (double z : {0.0, kDepth})
    for (const glm::dvec2& p : profile) m.vertices.emplace_back(p.x, p.y, z);
  for (unsigned k = 0; k < n; ++k) {
    const unsigned a = k, b = (k + 1) % n;
    m.triangles.emplace_back(a, b, b + n);
    m.triangles.emplace_back(a, b + n, a + n);
  }
  for (unsigned k = 1; k + 1 < n; ++k) {
    m.triangles.emplace_back(0, k + 1, k);          // z = 0 cap faces -z
    m.triangles.emplace_back(n, n + k, n + k + 1);  // z = kDepth cap faces +z
  }
  return m;
}

// The profile of a 2 x 1 m block whose two top corners are quarter circles of radius r in
// `facets` facets (a tessellated cylinder edge), or 45-degree chamfers of leg r (facets 1).
std::vector<glm::dvec2> blockProfile(double r, int facets) {
  if (facets == 1) return {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0 - r}, {2.0 - r, 1.0}, {r, 1.0}, {0.0, 1.0 - r}};
  std::vector<glm::dvec2> points = {{0.0, 0.0}, {2.0, 0.0}};
  for (int k = 0; k <= facets; ++k) {
    const double angle = 0.5 * kPi * k / facets;
    points.emplace_back(2.0 - r + r * std::cos(angle), 1.0 - r + r * std::sin(angle));
  }
  for (int k = 0; k <= facets; ++k) {
    const double angle = 0.5 * kPi + 0.5 * kPi * k / facets;
    points.emplace_back(r + r * std::cos(angle), 1.0 - r + r * std::sin(angle));
  }
  return points;
}

// Hand holds (pendent or hybrid) away from the end caps (whose own sharp edges hold too).
std::vector<GraspPoint> rimHolds(const TriangleMesh& m, const GraspParams& params = {}) {
  std::vector<GraspPoint> out;
  for (const GraspPoint& g : extractGrasps(m, params))
    if (g.type != GraspType::Load && g.p.z > 0.05 && g.p.z < kDepth - 0.05) out.push_back(g);
  return out;
}

// Holds by side of the block (-1 left rim, +1 right rim), each side's z values.
std::map<int, std::vector<double>> zBySide(const std::vector<GraspPoint>& holds) {
  std::map<int, std::vector<double>> out;
  for (const GraspPoint& g : holds) out[g.p.x > 1.0 ? 1 : -1].push_back(g.p.z);
  for (auto& [side, zs] : out) std::sort(zs.begin(), zs.end());
  return out;
}

void expectOnTheZLattice(const std::vector<GraspPoint>& holds) {
  const std::map<int, std::vector<double>> bySide = zBySide(holds);
  ASSERT_EQ(bySide.size(), 2u);
  for (const auto& [side, zs] : bySide) {
    ASSERT_EQ(zs.size(), 6u) << "side " << side;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(zs[static_cast<std::size_t>(i)], 0.1 + 0.2 * i, 1e-9);
  }
}

// A 4 cm radius in 8 facets of 11.25 degrees: no facet pair is sharp (edgeAngleDeg 60), but
// across a hand's 10 cm the surface turns the whole 90 degrees, so each rim holds at every
// z = 0.1 .. 1.1 (6 each), at the facet edge at 45 degrees (the rim's middle), normal
// (+-1, 1, 0)/sqrt(2). Hybrid: a foot fits on the top beside the inner four (scored above
// 0.5 * 0.9 + 0.25), only a toe at z = 0.1 and 1.1 (the foot would stick out past a cap).
TEST(Grasps3dRims, TessellatedCylinderEdgeHoldsAtItsMiddle) {
  const double r = 0.04;
  const TriangleMesh block = extrude(blockProfile(r, 8));
  const std::vector<GraspPoint> holds = rimHolds(block);
  expectOnTheZLattice(holds);
  for (const GraspPoint& g : holds) {
    const double side = g.p.x > 1.0 ? 1.0 : -1.0;
    const double centreX = side > 0 ? 2.0 - r : r, centreY = 1.0 - r;
    EXPECT_NEAR(g.p.x, centreX + side * r * std::sqrt(0.5), 1e-6) << g.p.z;
    EXPECT_NEAR(g.p.y, centreY + r * std::sqrt(0.5), 1e-6) << g.p.z;
    EXPECT_NEAR(g.n.x, side * std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.n.z, 0.0, 1e-9);
    EXPECT_EQ(g.type, GraspType::Hybrid);
    const bool end = std::abs(g.p.z - 0.1) < 1e-6 || std::abs(g.p.z - 1.1) < 1e-6;
    if (end) EXPECT_NEAR(g.score, 0.5 * 0.9 + 0.25, 1e-6) << g.p.z;
    else EXPECT_GT(g.score, 0.5 * 0.9 + 0.25 + 1e-6) << g.p.z;
  }
}

// Narrower hands judge less of the arc: over 2 cm the 4 cm rim turns 0.02 / 0.04 rad = 29
// degrees; a 25 cm radius turns 0.10 / 0.25 rad = 23 degrees over 10 cm. Neither holds.
TEST(Grasps3dRims, WideRadiusOrNarrowHandGivesNoHold) {
  GraspParams narrow;
  narrow.rimWidth = 0.02;
  EXPECT_TRUE(rimHolds(extrude(blockProfile(0.04, 8)), narrow).empty());
  EXPECT_TRUE(rimHolds(extrude(blockProfile(0.25, 16))).empty());
  // Top loads are still there (the pass only adds hand holds).
  int loads = 0;
  for (const GraspPoint& g : extractGrasps(extrude(blockProfile(0.25, 16))))
    loads += g.type == GraspType::Load && std::abs(g.p.y - 1.0) < 1e-6;
  EXPECT_GT(loads, 0);
}

// A 3 cm chamfer is two 45-degree edges 4.2 cm apart: 90 degrees across a hand. Half the
// turn falls between them (a tie), so the hold goes on the upper one, where the chamfer meets
// the top: (2 - c, 1) on the right, (c, 1) on the left, normal the bisector of side and top.
// A 30 cm chamfer's edges are 42 cm apart and turn 45 degrees each: no hold.
TEST(Grasps3dRims, ChamferedBoxHoldsAtTheChamfersTopEdge) {
  const double c = 0.03;
  const std::vector<GraspPoint> holds = rimHolds(extrude(blockProfile(c, 1)));
  expectOnTheZLattice(holds);
  for (const GraspPoint& g : holds) {
    const double side = g.p.x > 1.0 ? 1.0 : -1.0;
    EXPECT_NEAR(g.p.x, side > 0 ? 2.0 - c : c, 1e-6);
    EXPECT_NEAR(g.p.y, 1.0, 1e-6);
    EXPECT_NEAR(g.n.x, side * std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
    EXPECT_EQ(g.type, GraspType::Hybrid);
  }
  EXPECT_TRUE(rimHolds(extrude(blockProfile(0.3, 1))).empty());
}

// A square-edged block keeps its sharp edges' holds exactly (the rim pass adds nothing).
TEST(Grasps3dRims, SharpEdgesAreUnchanged) {
  const std::vector<GraspPoint> holds = rimHolds(extrude({{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {0.0, 1.0}}));
  expectOnTheZLattice(holds);
  for (const GraspPoint& g : holds) {
    EXPECT_NEAR(g.p.x, g.p.x > 1.0 ? 2.0 : 0.0, 1e-9);
    EXPECT_NEAR(g.p.y, 1.0, 1e-9);
  }
}

// A floating wedge 1 m high whose slope rises to +x at `degrees`.
TriangleMesh wedge(double degrees) {
  const double run = 1.0 / std::tan(degrees * kPi / 180.0);
  return extrude({{0.0, 0.0}, {run, 0.0}, {run, 1.0}});
}

std::vector<GraspPoint> loads(const TriangleMesh& m, const GraspParams& params = {}) {
  std::vector<GraspPoint> out;
  for (const GraspPoint& g : extractGrasps(m, params))
    if (g.type == GraspType::Load) out.push_back(g);
  return out;
}

// Friction holds: a 50-degree slope is too steep to stand on (slopeLimitDeg 35) but inside
// the friction cone (60): load points on the XZ lattice where a foot's room fits on the
// slope. Its run is 1 / tan 50 = 0.839 m: x = 0.1 .. 0.7 take a foot along z (z = 0.3 .. 0.9,
// 4 each); x = 0.3 .. 0.7 also take one along x, which adds z = 0.1 and 1.1: 16 + 6 = 22.
// Flatness 0, so scores are at most 0.5. A 65-degree slope is outside the cone, and a cone
// equal to the slope limit turns friction holds off.
TEST(Grasps3dFriction, SlopeWithinTheConeGetsFrictionHolds) {
  const std::vector<GraspPoint> friction = loads(wedge(50.0));
  ASSERT_EQ(friction.size(), 22u);
  const glm::dvec3 slopeNormal(-std::sin(50.0 * kPi / 180.0), std::cos(50.0 * kPi / 180.0), 0.0);
  std::map<double, int> perColumn;
  for (const GraspPoint& g : friction) {
    EXPECT_NEAR(glm::dot(g.n, slopeNormal), 1.0, 1e-6);
    EXPECT_NEAR(g.p.y, g.p.x * std::tan(50.0 * kPi / 180.0), 1e-6);  // float vertices
    EXPECT_GT(g.score, 0.0);
    EXPECT_LE(g.score, 0.5);
    ++perColumn[std::round(g.p.x * 10) / 10];
  }
  EXPECT_EQ(perColumn[0.1], 4);
  EXPECT_EQ(perColumn[0.3], 6);
  EXPECT_EQ(perColumn[0.5], 6);
  EXPECT_EQ(perColumn[0.7], 6);

  EXPECT_TRUE(loads(wedge(65.0)).empty());
  GraspParams noFriction;
  noFriction.frictionConeDeg = noFriction.slopeLimitDeg;
  EXPECT_TRUE(loads(wedge(50.0), noFriction).empty());
  // A gentle 20-degree slope is walkable: its points are ordinary footholds (flatness > 0).
  for (const GraspPoint& g : loads(wedge(20.0))) EXPECT_GT(g.score, 0.5 * (std::cos(20.0 * kPi / 180.0) - std::cos(35.0 * kPi / 180.0)) / (1.0 - std::cos(35.0 * kPi / 180.0)) - 1e-9);
}

// Lips (hanging from a slab's edge, hooked from below): the pendent points facing down and
// out, away from the end caps, above 1.5 m (the slabs' undersides are 2 m up).
std::vector<GraspPoint> lips(const TriangleMesh& m) {
  std::vector<GraspPoint> out;
  for (const GraspPoint& g : rimHolds(m))
    if (g.n.y < -0.3 && g.p.y > 1.5) out.push_back(g);
  return out;
}

// Six lips along each underside edge of a slab [0, 1] m wide in x, on the z lattice.
void expectLipsOnBothEdges(const std::vector<GraspPoint>& found) {
  std::map<int, std::vector<double>> bySide;
  for (const GraspPoint& g : found) bySide[g.p.x > 0.5 ? 1 : -1].push_back(g.p.z);
  ASSERT_EQ(bySide.size(), 2u);
  for (auto& [side, zs] : bySide) {
    std::sort(zs.begin(), zs.end());
    ASSERT_EQ(zs.size(), 6u) << "side " << side;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(zs[static_cast<std::size_t>(i)], 0.1 + 0.2 * i, 1e-9);
  }
}

// Two meshes as one (the second's indices shifted).
TriangleMesh together(TriangleMesh a, const TriangleMesh& b) {
  const auto base = static_cast<unsigned>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const glm::uvec3& t : b.triangles) a.triangles.emplace_back(t.x + base, t.y + base, t.z + base);
  return a;
}

// A floor far below (3 m under the slabs): a lip must be over something.
TriangleMesh overAFloor(const TriangleMesh& slab) {
  return together(slab, extrude({{-1.0, -1.5}, {2.0, -1.5}, {2.0, -1.0}, {-1.0, -1.0}}));
}

// A slab 0.3 m thick with its underside 2 m up and 3 m of room below: both underside edges are
// lips, on the lattice along them, normal the bisector of the underside and the side; they
// come after every other point (the indices of the others stay as they were without lips).
TEST(Grasps3dLips, SlabUndersideEdgesAreLipsToHangFrom) {
  const TriangleMesh bare = extrude({{0.0, 2.0}, {1.0, 2.0}, {1.0, 2.3}, {0.0, 2.3}});
  EXPECT_TRUE(lips(bare).empty());  // over nothing: the world's underside
  const TriangleMesh slab = overAFloor(bare);
  const std::vector<GraspPoint> found = lips(slab);
  expectLipsOnBothEdges(found);
  for (const GraspPoint& g : found) {
    EXPECT_EQ(g.type, GraspType::Pendent);
    EXPECT_NEAR(g.p.y, 2.0, 1e-6);
    EXPECT_NEAR(g.p.x, g.p.x > 0.5 ? 1.0 : 0.0, 1e-6);
    EXPECT_NEAR(glm::dot(g.n, glm::normalize(glm::dvec3(g.p.x > 0.5 ? 1.0 : -1.0, -1.0, 0.0))), 1.0, 1e-6);
  }
  const std::vector<GraspPoint> all = extractGrasps(slab);
  bool lipSeen = false;
  for (const GraspPoint& g : all) {
    if (g.n.y < -0.3) lipSeen = true;
    else EXPECT_FALSE(lipSeen) << "a point found before the lips comes after one";
  }
}

// Judged over a hand's neighbourhood as rounded rims are: a 4 cm radius in 8 facets holds
// at its middle (the 45-degree facet edge); a slab 4 cm thick has its top within the hand's
// reach up the side (held over its top edge, no lip); a floor 0.9 m below leaves no room to
// hang (a tunnel's roof is no lip).
TEST(Grasps3dLips, RoundedLipsHoldThinSlabsAndLowRoofsDoNot) {
  const double r = 0.04;
  std::vector<glm::dvec2> rounded;
  for (int k = 0; k <= 8; ++k) {
    const double angle = kPi + 0.5 * kPi * k / 8;  // the lower left corner, from the side to the underside
    rounded.emplace_back(r + r * std::cos(angle), 2.0 + r + r * std::sin(angle));
  }
  for (int k = 0; k <= 8; ++k) {
    const double angle = 1.5 * kPi + 0.5 * kPi * k / 8;
    rounded.emplace_back(1.0 - r + r * std::cos(angle), 2.0 + r + r * std::sin(angle));
  }
  rounded.emplace_back(1.0, 2.3);
  rounded.emplace_back(0.0, 2.3);
  const std::vector<GraspPoint> found = lips(overAFloor(extrude(rounded)));
  expectLipsOnBothEdges(found);
  for (const GraspPoint& g : found) {
    EXPECT_NEAR(g.p.y, 2.0 + r - r * std::sin(0.25 * kPi), 1e-4);
    EXPECT_NEAR(std::abs(g.n.x), std::sqrt(0.5), 1e-3);
  }

  EXPECT_TRUE(lips(overAFloor(extrude({{0.0, 2.0}, {1.0, 2.0}, {1.0, 2.04}, {0.0, 2.04}}))).empty());
  const TriangleMesh floor = extrude({{-1.0, 0.6}, {2.0, 0.6}, {2.0, 1.1}, {-1.0, 1.1}});
  EXPECT_TRUE(lips(together(extrude({{0.0, 2.0}, {1.0, 2.0}, {1.0, 2.3}, {0.0, 2.3}}), floor)).empty());
}

}  // namespace
}  // namespace clamber
