// Grasp extraction: hand-built meshes whose grasps are known (the counts below are worked
// out in the comments from the default GraspParams), sections of a box and a bar, and
// `clamber grasps` as a user runs it.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "tests/support/RunClamber.h"
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "geometry/Orientation.h"
#include "geometry/Slice.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// --- meshes -------------------------------------------------------------------------------

// Appends the axis-aligned box [lo, hi] (8 vertices, 12 outward-wound triangles).
void addBox(TriangleMesh& m, const glm::dvec3& lo, const glm::dvec3& hi) {
  const auto base = static_cast<unsigned>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x : lo.x, (i >> 1) & 1 ? hi.y : lo.y, (i >> 2) & 1 ? hi.z : lo.z);
  const unsigned quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

// A closed regular prism along +Z (a round bar): `sides`-gon of `radius` centred at (x, y),
// from z0 to z1, outward wound.
void addPrismZ(TriangleMesh& m, double x, double y, double radius, int sides, double z0, double z1) {
  const auto base = static_cast<unsigned>(m.vertices.size());
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < sides; ++k) {
      const double angle = 2 * kPi * (k + 0.5) / sides;  // flat-free bottom: no vertex straight down
      m.vertices.emplace_back(x + radius * std::cos(angle), y + radius * std::sin(angle), end ? z1 : z0);
    }
  const auto s = static_cast<unsigned>(sides);
  for (unsigned k = 0; k < s; ++k) {
    const unsigned a = base + k, b = base + (k + 1) % s;
    m.triangles.emplace_back(a, b, b + s);  // sides, counter-clockwise seen from outside
    m.triangles.emplace_back(a, b + s, a + s);
  }
  for (unsigned k = 1; k + 1 < s; ++k) {
    m.triangles.emplace_back(base, base + k + 1, base + k);              // z0 cap faces -Z
    m.triangles.emplace_back(base + s, base + s + k, base + s + k + 1);  // z1 cap faces +Z
  }
}

glm::dvec3 faceNormal(const TriangleMesh& m, int face) {
  const glm::uvec3& t = m.triangles[static_cast<std::size_t>(face)];
  const glm::dvec3 a(m.vertices[t.x]), b(m.vertices[t.y]), c(m.vertices[t.z]);
  return glm::normalize(glm::cross(b - a, c - a));
}

// Distance from p to triangle `face` (brute force: plane distance when the projection is
// inside, else the nearest edge).
double distanceToFace(const TriangleMesh& m, int face, const glm::dvec3& p) {
  const glm::uvec3& t = m.triangles[static_cast<std::size_t>(face)];
  const glm::dvec3 v[3] = {glm::dvec3(m.vertices[t.x]), glm::dvec3(m.vertices[t.y]), glm::dvec3(m.vertices[t.z])};
  const glm::dvec3 n = faceNormal(m, face);
  const glm::dvec3 q = p - glm::dot(p - v[0], n) * n;
  bool inside = true;
  for (int k = 0; k < 3; ++k)
    if (glm::dot(glm::cross(v[(k + 1) % 3] - v[k], q - v[k]), n) < -1e-12) inside = false;
  if (inside) return std::abs(glm::dot(p - v[0], n));
  double best = HUGE_VAL;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 a = v[k], d = v[(k + 1) % 3] - v[k];
    const double s = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
    best = std::min(best, glm::length(p - (a + s * d)));
  }
  return best;
}

// Every point lies on its face (within the contract's 0.01 m), with a unit normal that
// points out of that face.
void expectOnTheirFaces(const TriangleMesh& m, const std::vector<GraspPoint>& grasps) {
  for (const GraspPoint& g : grasps) {
    ASSERT_GE(g.face, 0);
    ASSERT_LT(g.face, static_cast<int>(m.triangles.size()));
    EXPECT_LE(distanceToFace(m, g.face, g.p), 0.01) << g.p.x << " " << g.p.y << " " << g.p.z;
    EXPECT_NEAR(glm::length(g.n), 1.0, 1e-9);
    EXPECT_GT(glm::dot(g.n, faceNormal(m, g.face)), 0.0);
    EXPECT_GE(g.score, 0.0);
    EXPECT_LE(g.score, 1.0);
  }
}

std::vector<GraspPoint> ofType(const std::vector<GraspPoint>& grasps, GraspType type) {
  std::vector<GraspPoint> out;
  for (const GraspPoint& g : grasps)
    if (g.type == type) out.push_back(g);
  return out;
}

bool near(double a, double b, double tolerance = 1e-5) { return std::abs(a - b) <= tolerance; }

// --- 3D -----------------------------------------------------------------------------------

// Five solid steps, tread 0.2 m, rise 0.15 m, 1.2 m wide (z in [0, 1.2]), floating (no floor).
// A tread admits only a foot along z (x +-0.05 fits in 0.2 m; along x or diagonally it does
// not), so each tread has one row at x = 0.2k + 0.1 and z in {0.3, 0.5, 0.7, 0.9} (z = 0.1
// and 1.1 would put the foot's end over the side): 4 per tread.
TEST(Grasps, StaircaseHasOneFootholdRowPerTread) {
  TriangleMesh m;
  for (int k = 0; k < 5; ++k) addBox(m, {0.2 * k, 0.0, 0.0}, {0.2 * (k + 1), 0.15 * (k + 1), 1.2});
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  const std::vector<GraspPoint> loads = ofType(grasps, GraspType::Load);
  ASSERT_EQ(loads.size(), 20u);
  std::map<int, int> perTread;
  for (const GraspPoint& g : loads) {
    const int k = static_cast<int>(std::floor(g.p.x / 0.2));
    ++perTread[k];
    EXPECT_TRUE(near(g.p.x, 0.2 * k + 0.1)) << g.p.x;
    EXPECT_TRUE(near(g.p.y, 0.15 * (k + 1))) << g.p.y;
    EXPECT_TRUE(near(g.n.y, 1.0));
    const double zRow = (g.p.z - 0.1) / 0.2;
    EXPECT_TRUE(near(zRow, std::round(zRow))) << g.p.z;
    EXPECT_GE(g.p.z, 0.3 - 1e-6);
    EXPECT_LE(g.p.z, 0.9 + 1e-6);
  }
  for (int k = 0; k < 5; ++k) EXPECT_EQ(perTread[k], 4) << "tread " << k;
  // Nothing on the risers: every point sits on a tread's height.
  for (const GraspPoint& g : grasps) {
    const double level = g.p.y / 0.15;
    EXPECT_TRUE(near(level, std::round(level), 1e-4)) << g.p.y;
  }
}

// A 2 x 1 x 1 m box on a floor slab. Its top edges are hybrid where a foot fits beside them:
// along an x edge (z = 0 or 1) at x = 0.3 .. 1.7 (8), along a z edge at z = 0.3, 0.5, 0.7
// (3): 22, scored 0.5 * 0.9 + 0.5 * foot > 0.7. At x = 0.1 and 1.9 (z = 0.1 and 0.9) the foot
// would stick out past the corner, but a toe (0.10 m inward, 0.05 m to either side) fits:
// 8 more hybrids, scored 0.5 * 0.9 + 0.25 = 0.7; no pendent edge point is left. No grasp on
// the vertical edges or the buried base. The top face: rows z = 0.3 .. 0.7 take any x (10
// each, foot along z); rows z = 0.1 and 0.9 need the foot along x, x = 0.3 .. 1.7 (8 each):
// 46 load.
TEST(Grasps, BoxLedgeHasHybridTopEdgesOnly) {
  TriangleMesh m;
  addBox(m, {-2.0, -0.1, -2.0}, {4.0, 0.0, 3.0});  // floor slab
  addBox(m, {0.0, 0.0, 0.0}, {2.0, 1.0, 1.0});
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  int hybrid = 0, toeHybrid = 0, pendent = 0, topLoad = 0;
  for (const GraspPoint& g : grasps) {
    const bool overBox = g.p.x > -0.05 && g.p.x < 2.05 && g.p.z > -0.05 && g.p.z < 1.05;
    EXPECT_FALSE(g.p.y > 0.01 && g.p.y < 0.99) << "on a vertical edge or face: " << g.p.x << " " << g.p.y;
    if (!overBox) continue;
    const bool onTopEdge = near(g.p.y, 1.0) && (near(g.p.x, 0.0) || near(g.p.x, 2.0) || near(g.p.z, 0.0) || near(g.p.z, 1.0));
    if (g.type == GraspType::Hybrid) {
      const bool atEnd = near(std::min(g.p.x, 2.0 - g.p.x), 0.1) || near(std::min(g.p.z, 1.0 - g.p.z), 0.1);
      ++(g.score > 0.7 + 1e-6 ? hybrid : toeHybrid);
      EXPECT_EQ(g.score > 0.7 + 1e-6, !atEnd) << g.p.x << " " << g.p.z << " score " << g.score;
      EXPECT_TRUE(onTopEdge) << g.p.x << " " << g.p.y << " " << g.p.z;
      EXPECT_GT(g.n.y, 0.7);  // the bisector of top and side: (side + up) / sqrt(2)
    } else if (g.type == GraspType::Pendent) {
      ++pendent;
      EXPECT_TRUE(onTopEdge) << g.p.x << " " << g.p.y << " " << g.p.z;
    } else if (near(g.p.y, 1.0)) {
      ++topLoad;
    }
    EXPECT_FALSE(near(g.p.y, 0.0) && g.type != GraspType::Load) << "on the buried base edge";
  }
  EXPECT_EQ(hybrid, 22);
  EXPECT_EQ(toeHybrid, 8);
  EXPECT_EQ(pendent, 0);
  EXPECT_EQ(topLoad, 46);
}

// A Quake III level winds every face clockwise (each normal into the solid): the box ledge
// wound so, floor, top and faces alike, gives exactly the grasps of the one wound right. The
// old rule (each down-facing face under open sky flipped by itself) turned the top and the
// floor up and left the faces inwards, so the top edges had the same winding on both faces
// and gave no hybrid points at all.
TEST(Grasps, LedgeWoundClockwiseGivesTheSameGrasps) {
  TriangleMesh right;
  addBox(right, {-2.0, -0.1, -2.0}, {4.0, 0.0, 3.0});
  addBox(right, {0.0, 0.0, 0.0}, {2.0, 1.0, 1.0});
  TriangleMesh clockwise = right;
  for (glm::uvec3& t : clockwise.triangles) std::swap(t.y, t.z);
  EXPECT_GE(countDownFacingUnderOpenSky(clockwise), 2u);  // the box's top, at least
  TriangleMesh turned = clockwise;
  EXPECT_EQ(orientByFreeSpace(turned), clockwise.triangles.size());
  EXPECT_EQ(turned.triangles, right.triangles);
  const std::vector<GraspPoint> expected = extractGrasps(right), got = extractGrasps(clockwise);
  ASSERT_GE(ofType(expected, GraspType::Hybrid).size(), 30u);  // the box's top edges: 22 + 8 toes
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].type, expected[i].type);
    EXPECT_NEAR(glm::length(got[i].p - expected[i].p), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(got[i].n - expected[i].n), 0.0, 1e-9);
  }
  // Wound right, nothing turns.
  TriangleMesh same = right;
  EXPECT_EQ(orientByFreeSpace(same), 0u);
}

// A wall (face x = 0) with two jugs stuck to it, 0.35 m apart as on a climbing route:
// boxes `depth` deep and 0.05 m tall, tops at y = 1.5 and 1.85, z in [0.4, 1.6].
TriangleMesh wallWithJugs(double depth) {
  TriangleMesh m;
  addBox(m, {0.0, 0.0, 0.0}, {1.0, 3.0, 2.0});
  for (double top : {1.5, 1.85}) addBox(m, {-depth, top - 0.05, 0.4}, {0.0, top, 1.6});
  return m;
}

// The toe rule: no foot stands on the lower 0.12 m jug (the jug above leaves no freeHeight
// over it), but its top takes a toe (toeLength 0.10 m inward, footWidth/2 to either side),
// so its outer top edge is hybrid at the z lattice 0.5 .. 1.5 (6 points; a toe there spans
// z +-0.05, inside [0.4, 1.6]), normal (-1, 1, 0)/sqrt(2), scored 0.5 * 0.9 + 0.25. The edge
// buried against the wall (x = 0) is no hold (its upward probe lies on the wall), nor are the
// jug's underside edges. The top edges of the end caps (x = -0.1, z = 0.4 and 1.6) take no
// toe (it would stick out past the front), so they stay pendent. Nothing is a foothold.
// The upper jug has open space above: a foot along the edge fits 0.06 m inside it, so its
// inner lattice points score as a foothold and only its two end points need the toe.
TEST(Grasps, JugTakesAToeAlongItsOuterTopEdge) {
  const TriangleMesh m = wallWithJugs(0.12);
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  std::map<double, std::vector<double>> hybridZ;  // by jug top
  int capPendent = 0;
  for (const GraspPoint& g : grasps) {
    if (g.p.y > 2.0) continue;  // the wall's top
    EXPECT_TRUE(near(g.p.y, 1.5) || near(g.p.y, 1.85)) << g.p.x << " " << g.p.y << " " << g.p.z;
    EXPECT_NE(g.type, GraspType::Load);
    if (g.type == GraspType::Hybrid) {
      EXPECT_TRUE(near(g.p.x, -0.12)) << g.p.x << " " << g.p.z;
      EXPECT_NEAR(g.n.x, -std::sqrt(0.5), 1e-6);
      EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-6);
      const bool end = near(g.p.z, 0.5) || near(g.p.z, 1.5);
      if (near(g.p.y, 1.5) || end) EXPECT_NEAR(g.score, 0.7, 1e-6) << g.p.y << " " << g.p.z;
      else EXPECT_GT(g.score, 0.7 + 1e-6) << g.p.y << " " << g.p.z;
      hybridZ[std::round(g.p.y * 100) / 100].push_back(g.p.z);
    } else {
      EXPECT_TRUE(near(g.p.x, -0.1) && (near(g.p.z, 0.4) || near(g.p.z, 1.6))) << g.p.x << " " << g.p.z;
      ++capPendent;
    }
  }
  ASSERT_EQ(hybridZ.size(), 2u);
  for (auto& [top, zs] : hybridZ) {
    ASSERT_EQ(zs.size(), 6u) << top;
    std::sort(zs.begin(), zs.end());
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(near(zs[i], 0.5 + 0.2 * i)) << top << " " << zs[i];
  }
  EXPECT_EQ(capPendent, 4);
}

// A jug shallower than toeLength (0.08 m) is a handhold only: its outer top edge is pendent.
// So is the lower 0.12 m jug when the toe asks for 0.15 m.
TEST(Grasps, JugShallowerThanAToeStaysPendent) {
  auto lowerJugHolds = [](const TriangleMesh& m, const GraspParams& params, double x) {
    std::map<GraspType, int> types;
    for (const GraspPoint& g : extractGrasps(m, params))
      if (near(g.p.y, 1.5) && near(g.p.x, x)) ++types[g.type];
    return types;
  };
  std::map<GraspType, int> types = lowerJugHolds(wallWithJugs(0.08), GraspParams{}, -0.08);
  EXPECT_EQ(types[GraspType::Pendent], 6);
  EXPECT_EQ(types[GraspType::Hybrid], 0);
  EXPECT_EQ(types[GraspType::Load], 0);
  GraspParams longToe;
  longToe.toeLength = 0.15;
  types = lowerJugHolds(wallWithJugs(0.12), longToe, -0.12);
  EXPECT_EQ(types[GraspType::Pendent], 6);
  EXPECT_EQ(types[GraspType::Hybrid], 0);
}

// A square bar (0.06 m, along x) and a round one (16-gon, radius 0.035 m, along z): pendent
// points along their undersides at the spacing, nothing to stand on.
TEST(Grasps, HorizontalBarsGivePendentPointsAlongThem) {
  TriangleMesh m;
  addBox(m, {0.0, 1.97, -0.03}, {2.0, 2.03, 0.03});
  addPrismZ(m, 5.0, 2.0, 0.035, 16, 0.0, 2.0);
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  std::vector<double> squareX, roundZ;
  for (const GraspPoint& g : grasps) {
    EXPECT_EQ(g.type, GraspType::Pendent) << g.p.x << " " << g.p.y << " " << g.p.z;
    EXPECT_LT(g.n.y, -0.9);
    if (g.p.x < 3.0) {
      EXPECT_TRUE(near(g.p.y, 1.97));
      EXPECT_TRUE(near(g.p.z, 0.0));
      squareX.push_back(g.p.x);
    } else {
      EXPECT_TRUE(near(g.p.x, 5.0));
      EXPECT_LT(g.p.y, 2.0 - 0.03);  // the underside of the round bar
      roundZ.push_back(g.p.z);
    }
  }
  // Lattice 0.1, 0.3, .., 1.9 along each bar (clear of the end caps by half a hand).
  ASSERT_EQ(squareX.size(), 10u);
  ASSERT_EQ(roundZ.size(), 10u);
  std::sort(squareX.begin(), squareX.end());
  std::sort(roundZ.begin(), roundZ.end());
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(near(squareX[i], 0.1 + 0.2 * i)) << squareX[i];
    EXPECT_TRUE(near(roundZ[i], 0.1 + 0.2 * i)) << roundZ[i];
  }
}

// A 2 x 2 m floor walled in on four sides: footholds on the 0.2 m lattice (x, z = 0.1 ..
// 1.9), except the four corner points, where no foot orientation keeps clear of both walls.
TEST(Grasps, WalledFloorHasALoadGridAwayFromWalls) {
  TriangleMesh m;
  addBox(m, {0.0, -0.1, 0.0}, {2.0, 0.0, 2.0});
  addBox(m, {-0.2, -0.1, -0.2}, {0.0, 1.0, 2.2});
  addBox(m, {2.0, -0.1, -0.2}, {2.2, 1.0, 2.2});
  addBox(m, {0.0, -0.1, -0.2}, {2.0, 1.0, 0.0});
  addBox(m, {0.0, -0.1, 2.0}, {2.0, 1.0, 2.2});
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  std::vector<GraspPoint> floor;
  for (const GraspPoint& g : grasps)
    if (near(g.p.y, 0.0)) floor.push_back(g);
  ASSERT_EQ(floor.size(), 96u);
  for (const GraspPoint& g : floor) {
    EXPECT_EQ(g.type, GraspType::Load);
    const double i = (g.p.x - 0.1) / 0.2, k = (g.p.z - 0.1) / 0.2;
    EXPECT_TRUE(near(i, std::round(i)) && near(k, std::round(k))) << g.p.x << " " << g.p.z;
    EXPECT_GE(std::min({g.p.x, g.p.z, 2.0 - g.p.x, 2.0 - g.p.z}), 0.1 - 1e-6);  // >= footWidth/2 from walls
    const bool corner = (near(g.p.x, 0.1) || near(g.p.x, 1.9)) && (near(g.p.z, 0.1) || near(g.p.z, 1.9));
    EXPECT_FALSE(corner);
  }
}

// Too narrow for a foot (0.08 m < footWidth), too thick to be a bar: edges to hold only.
TEST(Grasps, NarrowBeamHasNoFootholds) {
  TriangleMesh m;
  addBox(m, {0.0, 0.5, 0.06}, {2.0, 0.6, 0.14});
  const std::vector<GraspPoint> grasps = extractGrasps(m);
  expectOnTheirFaces(m, grasps);
  EXPECT_TRUE(ofType(grasps, GraspType::Load).empty());
  EXPECT_TRUE(ofType(grasps, GraspType::Hybrid).empty());
  EXPECT_FALSE(ofType(grasps, GraspType::Pendent).empty());
}

// A low roof 0.5 m over a floor leaves no room to stand or crawl; outside it there is.
TEST(Grasps, NoFootholdsUnderALowRoof) {
  TriangleMesh m;
  addBox(m, {0.0, -0.1, 0.0}, {4.0, 0.0, 2.0});
  addBox(m, {1.0, 0.5, -1.0}, {3.0, 0.6, 3.0});
  int under = 0, outside = 0;
  for (const GraspPoint& g : extractGrasps(m)) {
    if (g.type != GraspType::Load || !near(g.p.y, 0.0)) continue;
    if (g.p.x > 1.0 && g.p.x < 3.0) ++under;
    else ++outside;
  }
  EXPECT_EQ(under, 0);
  EXPECT_GT(outside, 0);
}

// A triangle soup (every triangle with its own vertices, as STL stores them) is welded
// first: the same grasps as the shared-vertex mesh.
TEST(Grasps, TriangleSoupGivesTheSameGrasps) {
  TriangleMesh shared;
  addBox(shared, {-2.0, -0.1, -2.0}, {4.0, 0.0, 3.0});
  addBox(shared, {0.0, 0.0, 0.0}, {2.0, 1.0, 1.0});
  addBox(shared, {0.0, 1.97, -0.03}, {2.0, 2.03, 0.03});
  TriangleMesh soup;
  for (const glm::uvec3& t : shared.triangles) {
    const auto base = static_cast<unsigned>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(shared.vertices[t[k]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  const std::vector<GraspPoint> a = extractGrasps(shared), b = extractGrasps(soup);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].type, b[i].type);
    EXPECT_EQ(a[i].face, b[i].face);
    EXPECT_LE(glm::length(a[i].p - b[i].p), 1e-9);
  }
  EXPECT_FALSE(ofType(a, GraspType::Hybrid).empty());
  EXPECT_FALSE(ofType(a, GraspType::Pendent).empty());
}

TEST(Grasps, EmptyAndVerticalMeshesGiveNothing) {
  EXPECT_TRUE(extractGrasps(TriangleMesh{}).empty());
  TriangleMesh wall;
  wall.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_TRUE(extractGrasps(wall).empty());
}

// An open terrain, gently rolling, cells x cells quads over size x size metres, its faces wound
// so every normal points down (common in game data) when `flipped`.
TriangleMesh rollingTerrain(int cells, double size, bool flipped) {
  TriangleMesh m;
  for (int i = 0; i <= cells; ++i)
    for (int k = 0; k <= cells; ++k) {
      const double x = size * i / cells, z = size * k / cells;
      m.vertices.emplace_back(x, 0.1 * std::sin(x) * std::cos(z), z);
    }
  auto id = [&](int i, int k) { return static_cast<unsigned>(i * (cells + 1) + k); };
  for (int i = 0; i < cells; ++i)
    for (int k = 0; k < cells; ++k) {
      const unsigned a = id(i, k), b = id(i + 1, k), c = id(i + 1, k + 1), d = id(i, k + 1);
      if (flipped) {
        m.triangles.emplace_back(a, b, c);
        m.triangles.emplace_back(a, c, d);
      } else {
        m.triangles.emplace_back(a, c, b);
        m.triangles.emplace_back(a, d, c);
      }
    }
  return m;
}

// Faces wound the wrong way are oriented by free space: the down-wound terrain gives exactly
// the load points of the up-wound one, with normals up, in 3D and in a 2D section.
TEST(Grasps, TerrainWoundUpsideDownStillGivesLoadPoints) {
  const TriangleMesh up = rollingTerrain(20, 4.0, false), down = rollingTerrain(20, 4.0, true);
  EXPECT_EQ(countDownFacingUnderOpenSky(up), 0u);
  EXPECT_EQ(countDownFacingUnderOpenSky(down), down.triangles.size());
  const std::vector<GraspPoint> expected = extractGrasps(up), got = extractGrasps(down);
  ASSERT_GT(ofType(expected, GraspType::Load).size(), 100u);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].type, expected[i].type);
    EXPECT_NEAR(glm::length(got[i].p - expected[i].p), 0.0, 1e-9);
    EXPECT_GT(got[i].n.y, 0.9);
  }
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0, 0, 2.05}, {0, 0, 1});
  const std::vector<GraspPoint> section = extractSectionGrasps(sliceMesh(down, plane));
  EXPECT_GE(ofType(section, GraspType::Load).size(), 15u);
  for (const GraspPoint& g : section) EXPECT_GT(g.n.y, 0.9);
  // A closed box keeps its bottom face (its top is above it); a top wound inwards is flipped back.
  TriangleMesh box;
  addBox(box, {0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(countDownFacingUnderOpenSky(box), 0u);
  TriangleMesh wrongTop = box;
  for (glm::uvec3& t : wrongTop.triangles)
    if (wrongTop.vertices[t.x].y == 1.0f && wrongTop.vertices[t.y].y == 1.0f && wrongTop.vertices[t.z].y == 1.0f)
      std::swap(t.y, t.z);
  EXPECT_EQ(orientByFreeSpace(wrongTop), 2u);
  EXPECT_EQ(wrongTop.triangles, box.triangles);
}

TEST(Grasps, BadParametersAreInputErrors) {
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {1, 1, 1});
  GraspParams params;
  params.spacing = 0.0;
  EXPECT_THROW(extractGrasps(m, params), InputError);
  params = {};
  params.slopeLimitDeg = 95;
  EXPECT_THROW(extractGrasps(m, params), InputError);
  params = {};
  params.toeLength = 0.0;
  EXPECT_THROW(extractGrasps(m, params), InputError);
  params = {};
  params.toeLength = params.footLength + 0.01;  // a toe is part of the foot
  EXPECT_THROW(extractGrasps(m, params), InputError);
  EXPECT_THROW(extractSectionGrasps(Section{}, params), InputError);
  params = {};
  params.spacing = 1e-4;  // 10^8 lattice samples on a 1 m^2 top: refused, not attempted
  EXPECT_THROW(extractGrasps(m, params), InputError);
  TriangleMesh bad = m;
  bad.vertices[3].y = std::nanf("");
  EXPECT_THROW(extractGrasps(bad), InputError);
  bad = m;
  bad.triangles[0].z = 99;
  EXPECT_THROW(extractGrasps(bad), InputError);
}

// --- 2D -----------------------------------------------------------------------------------

void expectInPlane(const Section& section, const std::vector<GraspPoint>& grasps) {
  for (const GraspPoint& g : grasps) {
    EXPECT_NEAR(section.plane.signedDistance(g.p), 0.0, 1e-9);
    EXPECT_NEAR(glm::dot(g.n, section.plane.normal), 0.0, 1e-9);
    EXPECT_EQ(g.face, -1);
    EXPECT_GE(g.polyline, 0);
  }
}

// The box [0,2] x [0,1] cut at z = 0: its top (a = 0.3 .. 1.7: a centred 0.25 m foot fits)
// gives 8 footholds, its two top corners are hybrid, its bottom corners nothing.
TEST(SectionGrasps, SliceOfABox) {
  TriangleMesh m;
  addBox(m, {0.0, 0.0, -1.0}, {2.0, 1.0, 1.0});
  const Section section = sliceMesh(m, PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  const std::vector<GraspPoint> grasps = extractSectionGrasps(section);
  expectInPlane(section, grasps);
  const auto loads = ofType(grasps, GraspType::Load), hybrids = ofType(grasps, GraspType::Hybrid);
  ASSERT_EQ(loads.size(), 8u);
  for (const GraspPoint& g : loads) {
    EXPECT_TRUE(near(g.p.y, 1.0));
    EXPECT_GE(g.p.x, 0.3 - 1e-6);
    EXPECT_LE(g.p.x, 1.7 + 1e-6);
    EXPECT_TRUE(near(g.n.y, 1.0));
  }
  ASSERT_EQ(hybrids.size(), 2u);
  for (const GraspPoint& g : hybrids) {
    EXPECT_TRUE(near(g.p.y, 1.0));
    EXPECT_TRUE(near(g.p.x, 0.0) || near(g.p.x, 2.0));
    EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
  }
  EXPECT_EQ(grasps.size(), 10u);
}

// A 0.06 m bar cut across: one pendent point at the middle of its underside.
TEST(SectionGrasps, SliceOfABar) {
  TriangleMesh m;
  addBox(m, {0.97, 1.97, -1.0}, {1.03, 2.03, 1.0});
  const Section section = sliceMesh(m, PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  const std::vector<GraspPoint> grasps = extractSectionGrasps(section);
  expectInPlane(section, grasps);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_EQ(grasps[0].type, GraspType::Pendent);
  EXPECT_NEAR(grasps[0].p.x, 1.0, 1e-6);
  EXPECT_NEAR(grasps[0].p.y, 1.97, 1e-6);
  EXPECT_NEAR(grasps[0].n.y, -1.0, 1e-9);
}

// The toe rule in 2D: the wall with two jugs cut at z = 1. A 0.12 m jug top is too short for
// a foot (0.25 m) but takes a toe (0.10 m): its outer top corner is hybrid, normal
// (-1, 1)/sqrt(2), scored 0.5 * 0.9 + 0.25; its corner against the wall and its underside
// corners give nothing. A 0.08 m jug's outer top corner stays pendent (score 0.9).
TEST(SectionGrasps, JugTakesAToeAtItsOuterTopCorner) {
  for (double depth : {0.12, 0.08}) {
    const TriangleMesh m = wallWithJugs(depth);
    const Section section = sliceMesh(m, PlaneFrame::fromPointNormal({0, 0, 1}, {0, 0, 1}));
    const std::vector<GraspPoint> grasps = extractSectionGrasps(section);
    expectInPlane(section, grasps);
    std::vector<double> tops;
    for (const GraspPoint& g : grasps) {
      if (g.p.y > 2.0) continue;  // the wall's top
      EXPECT_EQ(g.type, depth > 0.1 ? GraspType::Hybrid : GraspType::Pendent) << depth << " " << g.p.y;
      EXPECT_NEAR(g.p.x, -depth, 1e-6);
      EXPECT_NEAR(g.n.x, -std::sqrt(0.5), 1e-9);
      EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
      EXPECT_NEAR(g.score, depth > 0.1 ? 0.7 : 0.9, 1e-9);
      tops.push_back(g.p.y);
    }
    std::sort(tops.begin(), tops.end());
    ASSERT_EQ(tops.size(), 2u) << depth;
    EXPECT_NEAR(tops[0], 1.5, 1e-6);
    EXPECT_NEAR(tops[1], 1.85, 1e-6);
  }
}

// Hand-made sections: the winding of a loop and the direction of an open ground line do
// not change the answer.
TEST(SectionGrasps, WindingAndDirectionDoNotMatter) {
  Section ccw;
  ccw.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  ccw.polylines.push_back({true, {{0, 0}, {2, 0}, {2, 1}, {0, 1}}});
  Section cw = ccw;
  std::reverse(cw.polylines[0].points.begin(), cw.polylines[0].points.end());
  EXPECT_EQ(extractSectionGrasps(ccw).size(), 10u);
  EXPECT_EQ(extractSectionGrasps(cw).size(), 10u);

  // Ground from a = -1 to 3: lattice a = -0.9 .. 2.9, minus the two ends where a centred
  // foot would hang over: 18 footholds.
  for (bool reversed : {false, true}) {
    Section ground;
    ground.plane = ccw.plane;
    ground.polylines.push_back({false, {{-1, 0}, {1, 0}, {3, 0}}});
    if (reversed) std::reverse(ground.polylines[0].points.begin(), ground.polylines[0].points.end());
    const std::vector<GraspPoint> grasps = extractSectionGrasps(ground);
    ASSERT_EQ(grasps.size(), 18u) << reversed;
    for (const GraspPoint& g : grasps) {
      EXPECT_EQ(g.type, GraspType::Load);
      EXPECT_TRUE(near(g.n.y, 1.0));
    }
  }
}

// Friction holds: a 45 degree flank gets load points (normal 45 deg from up) within the
// friction cone (60 deg), a 70 degree one none; with the cone at the slope limit, neither.
TEST(SectionGrasps, FrictionHoldsOnSlopesWithinTheCone) {
  Section section;
  section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  // Ground, a 45 deg flank up to 1.2 m, a 1 m top, a 70 deg flank down: one closed solid.
  const double drop = 1.2 / std::tan(70 * M_PI / 180);
  section.polylines.push_back({true, {{-1, -0.5}, {8, -0.5}, {8, 0}, {4.2 + drop, 0}, {4.2, 1.2}, {3.2, 1.2}, {2, 0}, {-1, 0}}});
  auto onFlanks = [](const std::vector<GraspPoint>& grasps, double& flank45, double& flank70) {
    flank45 = flank70 = 0;
    for (const GraspPoint& g : grasps) {
      if (g.type != GraspType::Load || g.p.y < 0.05 || g.p.y > 1.15) continue;
      if (g.p.x < 3.2) {
        ++flank45;
        EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
        EXPECT_NEAR(g.n.x, -std::sqrt(0.5), 1e-9);
      } else {
        ++flank70;
      }
    }
  };
  double flank45 = 0, flank70 = 0;
  onFlanks(extractSectionGrasps(section), flank45, flank70);
  // The 45 deg flank spans a = 2 .. 3.2; lattice 2.1 .. 3.1 less the ends where a centred
  // foot (0.25 m along the slope, 0.088 m across a) would leave it: 2.1 .. 3.1 all fit.
  EXPECT_EQ(flank45, 6);
  EXPECT_EQ(flank70, 0);
  GraspParams none;
  none.frictionConeDeg = none.slopeLimitDeg;
  onFlanks(extractSectionGrasps(section, none), flank45, flank70);
  EXPECT_EQ(flank45, 0);
  GraspParams bad;
  bad.frictionConeDeg = 30;  // below slopeLimitDeg
  EXPECT_THROW(extractSectionGrasps(section, bad), InputError);
  bad.frictionConeDeg = 90;
  EXPECT_THROW(extractSectionGrasps(section, bad), InputError);
}

// A terrain face at exactly 60 degrees (the cone's angle) whose vertices were rounded to float
// 26 m below the origin, as a mesh file gives them (ETR's inception course, etr-slope-60): every
// 1 m segment is inside the cone and carries friction holds, not only those whose rounding fell
// on the right side of cos 60. A face 0.1 degree steeper carries none.
TEST(SectionGrasps, FrictionHoldsOnAFaceAtTheConesAngle) {
  auto face = [](double degrees) {
    Section section;
    section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
    const double rise = std::tan(degrees * M_PI / 180), base = -26.0;
    std::vector<glm::dvec2> line{{-2.0, double(float(base))}};
    for (int i = 0; i <= 6; ++i) line.push_back({double(i), double(float(base + rise * i))});
    line.push_back({8.0, double(float(base + rise * 6))});
    section.polylines.push_back({false, line});
    std::vector<int> perSegment(6, 0);
    for (const GraspPoint& g : extractSectionGrasps(section))
      if (g.type == GraspType::Load && g.p.x > 0.0 && g.p.x < 6.0) ++perSegment[std::size_t(g.p.x)];
    return perSegment;
  };
  for (int count : face(60.0)) EXPECT_GE(count, 1);
  for (int count : face(60.1)) EXPECT_EQ(count, 0);
}

// Open polylines are oriented segment by segment by where the free space is
// (geometry/Orientation.h). A room cut as one open chain (floor to the right, up a wall,
// ceiling back to the left) has no side "up on the whole" (floor and ceiling cancel: the old
// rule put the floor's normal down); a terrain beside it runs right to left, an upper floor
// over the room left to right. Every segment's outward normal is known.
TEST(SectionGrasps, OpenPolylinesOrientedPerSegmentByFreeSpace) {
  Section section;
  section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  section.polylines.push_back({false, {{0, 0}, {2, 0}, {4, 0}, {4, 2.5}, {2, 2.5}, {0, 2.5}}});
  section.polylines.push_back({false, {{9, 0.5}, {7.5, 0.2}, {6, 0}}});
  section.polylines.push_back({false, {{0, 2.7}, {4, 2.7}}});  // the roof's top over the ceiling
  // A 0.2 m block on a floor that runs on under it (game data, the floor its own polyline):
  // the floor below the block's top is another polyline's, so it does not count.
  section.polylines.push_back({false, {{8, 0}, {14, 0}}});
  section.polylines.push_back({false, {{10, 0}, {10, 0.2}, {12, 0.2}, {12, 0}}});
  const SectionSides sides = orientSectionByFreeSpace(section);
  ASSERT_EQ(sides.side.size(), 5u);
  // Outward normals: floor up, wall into the room (-a), ceiling down; terrain up; roof top up.
  auto normal = [&](std::size_t line, std::size_t i) {
    const glm::dvec2 d = section.polylines[line].points[i + 1] - section.polylines[line].points[i];
    return double(sides.side[line][i]) * glm::dvec2(d.y, -d.x) / glm::length(d);
  };
  const std::vector<glm::dvec2> room = {{0, 1}, {0, 1}, {-1, 0}, {0, -1}, {0, -1}};
  for (std::size_t i = 0; i < room.size(); ++i) {
    EXPECT_NEAR(normal(0, i).x, room[i].x, 1e-9) << i;
    EXPECT_NEAR(normal(0, i).y, room[i].y, 1e-9) << i;
  }
  for (std::size_t i = 0; i < 2; ++i) EXPECT_GT(normal(1, i).y, 0.9) << i;
  EXPECT_NEAR(normal(2, 0).y, 1.0, 1e-9);
  EXPECT_NEAR(normal(3, 0).y, 1.0, 1e-9);
  EXPECT_NEAR(normal(4, 1).y, 1.0, 1e-9);  // the block's top
  EXPECT_NEAR(normal(4, 0).x, -1.0, 1e-9);  // its sides face out
  EXPECT_NEAR(normal(4, 2).x, 1.0, 1e-9);
  // Segments whose side differs from the whole-polyline rule: the room's floor, wall and
  // ceiling (that rule puts the outside on the right for a chain whose ends are level).
  EXPECT_EQ(sides.openSegments, 12u);
  EXPECT_EQ(sides.reorientedSegments, 5u);
  // So the room's floor carries footholds (a = 0.1 .. 3.9 less the ends: 0.3 .. 3.7, and not
  // under the wall), normals up; the roof's top too; the ceiling none.
  std::size_t roomFloor = 0;
  for (const GraspPoint& g : extractSectionGrasps(section)) {
    if (g.type != GraspType::Load) continue;
    EXPECT_GT(g.n.y, 0.9);
    EXPECT_TRUE(near(g.p.y, 0.0) || near(g.p.y, 2.7) || near(g.p.y, 0.2) || g.p.x > 5.9) << g.p.x << " " << g.p.y;
    if (g.polyline == 0) ++roomFloor;
  }
  EXPECT_EQ(roomFloor, 18u);
}

// A slab whose top, side and underside are one open chain (OpenArena's fr-oa-ledge-0.8: a
// 0.81 m block over a room), a floor of its own 10 m below: the 2D rule counts the underside
// below the top and takes the top for a ceiling (and the underside for a floor). Points known
// free (a start above the slab, a goal in the room below it) reach the top and the underside
// the short way, the slab's inside only the long way round its open end, so each face takes
// the side where the free space is. Known answer: top up, side -a, underside down, floor up.
TEST(SectionGrasps, FreePointsReachOrientAFloorAboveItsOwnUnderside) {
  Section section;
  section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  section.polylines.push_back({false, {{4, -0.8}, {0, -0.8}, {0, 0}, {4, 0}}});  // the slab
  section.polylines.push_back({false, {{-3, -10}, {7, -10}}});                      // the floor
  auto normal = [&](const SectionSides& sides, std::size_t line, std::size_t i) {
    const glm::dvec2 d = section.polylines[line].points[i + 1] - section.polylines[line].points[i];
    return double(sides.side[line][i]) * glm::dvec2(d.y, -d.x) / glm::length(d);
  };
  const SectionSides parity = orientSectionByFreeSpace(section);
  EXPECT_NEAR(normal(parity, 0, 2).y, -1.0, 1e-9);  // the 2D rule alone: top down,
  EXPECT_NEAR(normal(parity, 0, 0).y, 1.0, 1e-9);   // underside up
  const SectionSides reached = orientSectionByFreeSpace(section, {{2.0, 0.9}, {2.0, -5.0}});
  EXPECT_NEAR(normal(reached, 0, 2).y, 1.0, 1e-9);   // top
  EXPECT_NEAR(normal(reached, 0, 1).x, -1.0, 1e-9);  // side
  EXPECT_NEAR(normal(reached, 0, 0).y, -1.0, 1e-9);  // underside
  EXPECT_NEAR(normal(reached, 1, 0).y, 1.0, 1e-9);   // the floor below
  EXPECT_EQ(reached.byReach, 4u);
  EXPECT_GE(reached.reachOverruled, 2u);
  // So the top carries footholds once the free points are given (world points, plane z = 0).
  auto onTop = [&](const std::vector<glm::dvec3>& freePoints) {
    std::size_t count = 0;
    for (const GraspPoint& g : extractSectionGrasps(section, {}, freePoints))
      if (g.type == GraspType::Load && near(g.p.y, 0.0) && g.n.y > 0.9) ++count;
    return count;
  };
  EXPECT_EQ(onTop({}), 0u);
  EXPECT_GE(onTop({{2.0, 0.9, 0.0}, {2.0, -5.0, 0.0}}), 10u);
}

// A thin slab seen edge on: one open segment with free space on both sides (OpenArena's
// h2-oa-ledge-0.8, a 0.81 m ledge whose front and underside the cut missed). The goal stands
// on it near its left end, the start on the floor below; a tall wall rises from its top at
// a = 4, so the slab's last half metre has the room right of the wall above it, reached
// only the long way. Left of the wall both sides are reached the short way and neither 1 m
// sooner (the goal is 0.3 m from the slab's end): no side by the reach there, and the two
// points past the wall (bottom reached, top not) turned the whole segment face down. Known
// answer: free space on both sides of a slab that is not steep makes its top the outward
// side, so the segment faces up and its top carries footholds.
TEST(SectionGrasps, AThinSlabWithFreeSpaceOnBothSidesFacesUp) {
  Section section;
  section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  section.polylines.push_back({false, {{-6, 0}, {12, 0}}});            // the floor
  section.polylines.push_back({false, {{2, 0.8}, {4.5, 0.8}, {6, 0.8}}});  // the slab
  section.polylines.push_back({false, {{4, 0.8}, {4, 10}}});           // the wall on it
  const std::vector<glm::dvec2> freePoints = {{-3.0, 0.9}, {2.3, 1.7}};
  const SectionSides sides = orientSectionByFreeSpace(section, freePoints);
  auto normalY = [&](std::size_t line, std::size_t i) {
    const glm::dvec2 d = section.polylines[line].points[i + 1] - section.polylines[line].points[i];
    return double(sides.side[line][i]) * -d.x / glm::length(d);
  };
  EXPECT_NEAR(normalY(1, 0), 1.0, 1e-9);   // the slab left of the wall (and 0.5 m past it): up
  EXPECT_NEAR(normalY(0, 0), 1.0, 1e-9);   // the floor
  std::size_t onTop = 0;
  for (const GraspPoint& g : extractSectionGrasps(section, {}, {{-3.0, 0.9, 0.0}, {2.3, 1.7, 0.0}}))
    if (g.type == GraspType::Load && near(g.p.y, 0.8) && g.n.y > 0.9 && g.p.x > 2.0 && g.p.x < 4.0) ++onTop;
  EXPECT_GE(onTop, 8u);
}

// The bundled course cut at z = 0 reproduces every hand-placed handhold of its scene.json,
// type and normal: the jugs' outer top corners up the climbing wall (hybrid by the toe
// rule), the wall's top corner, the bars and the landing's edge. So its scene-auto.json
// offers a climber the same holds.
// Rounded and chamfered rims (GraspParams::rimWidth). The section of a 2 x 1 m block
// standing on nothing, counter-clockwise, whose two top corners are replaced by `corner`:
// a quarter circle of radius r in `facets` segments (a tessellated cylinder edge cut across),
// or a 45-degree chamfer of leg c (facets = 1).
Section blockWithTopCorners(double r, int facets) {
  Section section;
  section.plane = PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1});
  Polyline2 loop;
  loop.closed = true;
  loop.points = {{0.0, 0.0}, {2.0, 0.0}};
  for (int k = 0; k <= facets; ++k) {  // right top corner, from the side up to the top
    const double angle = 0.5 * kPi * k / facets;
    loop.points.emplace_back(2.0 - r + r * std::cos(angle), 1.0 - r + r * std::sin(angle));
  }
  for (int k = 0; k <= facets; ++k) {  // left top corner, from the top down to the side
    const double angle = 0.5 * kPi + 0.5 * kPi * k / facets;
    loop.points.emplace_back(r + r * std::cos(angle), 1.0 - r + r * std::sin(angle));
  }
  if (facets == 1) {  // a chamfer: the same two points per corner, joined by one segment
    loop.points = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0 - r}, {2.0 - r, 1.0}, {r, 1.0}, {0.0, 1.0 - r}};
  }
  section.polylines.push_back(loop);
  return section;
}

std::vector<GraspPoint> rimHolds(const Section& section) {
  std::vector<GraspPoint> holds;
  for (const GraspPoint& g : extractSectionGrasps(section))
    if (g.type != GraspType::Load) holds.push_back(g);
  return holds;
}

// A 4 cm radius in 8 facets of 11.25 degrees each: no facet pair is sharp, but across a
// hand's 10 cm the surface turns the whole 90 degrees, so each top rim holds once, at the
// facet vertex at 45 degrees (the middle of the arc), with normal (+-1, 1)/sqrt(2); a foot
// fits on the top beside it: hybrid. A 25 cm radius turns 0.10 / 0.25 rad = 23 degrees
// across 10 cm: no hold anywhere on it.
TEST(SectionGrasps, RoundedRimHoldsWhenItTurnsEnoughAcrossAHand) {
  const double r = 0.04;
  const std::vector<GraspPoint> holds = rimHolds(blockWithTopCorners(r, 8));
  ASSERT_EQ(holds.size(), 2u);
  for (const GraspPoint& g : holds) {
    EXPECT_EQ(g.type, GraspType::Hybrid);
    const double side = g.p.x > 1.0 ? 1.0 : -1.0;
    const glm::dvec2 centre(side > 0 ? 2.0 - r : r, 1.0 - r);
    EXPECT_NEAR(g.p.x, centre.x + side * r * std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.p.y, centre.y + r * std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.n.x, side * std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
  }
  // Narrower hands judge less of the arc: at 2 cm the rim turns only 0.02 / 0.04 rad = 29 degrees.
  GraspParams narrow;
  narrow.rimWidth = 0.02;
  for (const GraspPoint& g : extractSectionGrasps(blockWithTopCorners(r, 8), narrow))
    EXPECT_EQ(g.type, GraspType::Load);
  EXPECT_TRUE(rimHolds(blockWithTopCorners(0.25, 16)).empty());
}

// A 3 cm chamfer is two 45-degree corners 4.2 cm apart: 90 degrees across a hand, one hold
// per rim at one of its two corners. A 30 cm chamfer's corners are 42 cm apart and turn 45
// degrees each: no hold. A square corner (the box test above) holds as before.
TEST(SectionGrasps, ChamferedRimHoldsWhenItsCornersAreWithinAHand) {
  const double c = 0.03;
  const std::vector<GraspPoint> holds = rimHolds(blockWithTopCorners(c, 1));
  ASSERT_EQ(holds.size(), 2u);
  for (const GraspPoint& g : holds) {
    EXPECT_EQ(g.type, GraspType::Hybrid);
    const glm::dvec2 corner(g.p.x > 1.0 ? 2.0 : 0.0, 1.0);
    const glm::dvec2 p(g.p.x, g.p.y);
    EXPECT_NEAR(glm::length(p - corner), c, 1e-9);  // at one end of the chamfer
    EXPECT_NEAR(g.n.y, std::sqrt(0.5), 1e-9);
  }
  EXPECT_TRUE(rimHolds(blockWithTopCorners(0.3, 1)).empty());
}

TEST(SectionGrasps, BundledCourseMatchesItsHandPlacedHolds) {
  const std::string folder = std::string(CLAMBER_SOURCE_DIR) + "/meshes/course2d/";
  const TriangleMesh m = loadMesh(folder + "course.obj");
  const Section section = sliceMesh(m, PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  const std::vector<GraspPoint> grasps = extractSectionGrasps(section);
  expectInPlane(section, grasps);
  auto found = [&](double x, double y, GraspType type) -> const GraspPoint* {
    for (const GraspPoint& g : grasps)
      if (g.type == type && std::abs(g.p.x - x) < 0.01 && std::abs(g.p.y - y) < 0.01) return &g;
    return nullptr;
  };
  std::ifstream file(folder + "scene.json");
  const nlohmann::json scene = nlohmann::json::parse(file);
  int handholds = 0;
  for (const nlohmann::json& hand : scene["grasps"]) {
    GraspType type;
    ASSERT_TRUE(parseGraspType(hand["type"].get<std::string>(), type));
    if (type == GraspType::Load) continue;
    ++handholds;
    const double x = hand["p"][0].get<double>(), y = hand["p"][1].get<double>();
    const GraspPoint* g = found(x, y, type);
    ASSERT_NE(g, nullptr) << hand.dump();
    EXPECT_NEAR(g->n.x, hand["n"][0].get<double>(), 1e-5) << hand.dump();
    EXPECT_NEAR(g->n.y, hand["n"][1].get<double>(), 1e-5) << hand.dump();
  }
  EXPECT_EQ(handholds, 8 + 1 + 8 + 1);  // jugs, wall corner, bars, landing edge
  for (int i = 1; i <= 8; ++i) EXPECT_NE(found(11.88, 0.35 * i, GraspType::Hybrid), nullptr) << "jug " << i;
  EXPECT_NE(found(1.1, 0.0, GraspType::Load), nullptr);
  EXPECT_NE(found(8.1, 0.0, GraspType::Load), nullptr);   // under the tunnel roof (1.0 m): crawl room
  EXPECT_NE(found(13.1, 3.0, GraspType::Load), nullptr);  // the wall's platform
  for (const GraspPoint& g : grasps) {
    EXPECT_FALSE(g.p.x > 11.99 && g.p.x < 14.0 && g.p.y < 2.9) << "inside the climbing wall";
    EXPECT_FALSE(g.p.y < -0.01) << "under the ground";
  }
}

// The bundled climbing wall has no grasp list: its z = 0 section gives a hybrid at the outer
// top corner of each of the route's 9 jugs (x = 0.88, y = 0.35 .. 3.15), one at the top corner
// (1, 3.5), footholds on the ground before the wall and on its top, and no other hold on the
// face (the holds of other routes lie off the plane).
TEST(SectionGrasps, BundledClimbingWallHasAHoldOnEveryJug) {
  const TriangleMesh m = loadMesh(std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall2d/climbwall.obj");
  const Section section = sliceMesh(m, PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  const std::vector<GraspPoint> grasps = extractSectionGrasps(section);
  expectInPlane(section, grasps);
  std::vector<double> jugTops;
  int topLoads = 0, groundLoads = 0, topCorner = 0;
  for (const GraspPoint& g : grasps) {
    if (g.type == GraspType::Load) {
      if (near(g.p.y, 3.5) && g.p.x > 1.0 && g.p.x < 4.0) ++topLoads;
      if (near(g.p.y, 0.0) && g.p.x < 1.0) ++groundLoads;
      continue;
    }
    if (g.p.x > 1.1 || g.p.x < 0.5) continue;  // the ground's and the wall's far ends
    EXPECT_EQ(g.type, GraspType::Hybrid) << g.p.x << " " << g.p.y;
    if (near(g.p.x, 1.0) && near(g.p.y, 3.5)) {
      ++topCorner;
      continue;
    }
    EXPECT_NEAR(g.p.x, 0.88, 1e-6) << g.p.y;
    EXPECT_NEAR(g.n.x, -std::sqrt(0.5), 1e-9);
    jugTops.push_back(g.p.y);
  }
  std::sort(jugTops.begin(), jugTops.end());
  ASSERT_EQ(jugTops.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(jugTops[i], 0.35 * (i + 1), 1e-6);
  EXPECT_EQ(topCorner, 1);
  EXPECT_EQ(topLoads, 13);     // x = 1.3 .. 3.7: a centred foot fits on the 3 m top
  EXPECT_EQ(groundLoads, 13);  // x = -1.7 .. 0.7
}

// --- the CLI ------------------------------------------------------------------------------

using Result = clamber::testing::CliResult;
using clamber::testing::runClamber;
using clamber::testing::shellQuote;
std::string slurp(const std::string& path) { return clamber::testing::slurpFile(path); }

std::string temporaryPath(const std::string& name) {
  return (fs::temp_directory_path() / ("clamber_grasps_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Writes `mesh` as OBJ with each vertex mapped by `toFile`.
template <class F>
std::string writeObj(const std::string& name, const TriangleMesh& mesh, F&& toFile) {
  const std::string path = temporaryPath(name);
  std::ofstream out(path);
  out.precision(9);
  for (const glm::vec3& v : mesh.vertices) {
    const glm::dvec3 f = toFile(glm::dvec3(v));
    out << "v " << f.x << " " << f.y << " " << f.z << "\n";
  }
  for (const glm::uvec3& t : mesh.triangles) out << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
  return path;
}

TriangleMesh ledgeScene() {
  TriangleMesh m;
  addBox(m, {-2.0, -0.1, -2.0}, {4.0, 0.0, 3.0});
  addBox(m, {0.0, 0.0, 0.0}, {2.0, 1.0, 1.0});
  addBox(m, {0.0, 1.97, -0.03}, {2.0, 2.03, 0.03});
  return m;
}

glm::dvec3 readVector(const nlohmann::json& v) { return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; }

TEST(GraspsCli, WritesTheContractFormat) {
  const TriangleMesh mesh = ledgeScene();
  const std::string objPath = writeObj("ledge.obj", mesh, [](const glm::dvec3& p) { return p; });
  const std::string jsonPath = temporaryPath("ledge.json");
  const Result r = runClamber("grasps " + shellQuote(objPath) + " -o " + shellQuote(jsonPath));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(slurp(jsonPath));
  EXPECT_EQ(doc["format"], "clamber.grasps/1");
  const std::vector<GraspPoint> expected = extractGrasps(loadMesh(objPath));
  ASSERT_EQ(doc["grasps"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const nlohmann::json& g = doc["grasps"][i];
    EXPECT_EQ(g["id"], static_cast<int>(i));
    EXPECT_EQ(g["type"], graspTypeName(expected[i].type));
    EXPECT_EQ(g["face"], expected[i].face);
    EXPECT_LE(glm::length(readVector(g["p"]) - expected[i].p), 1e-5);
    EXPECT_LE(glm::length(readVector(g["n"]) - expected[i].n), 1e-5);
    EXPECT_NEAR(g["score"].get<double>(), expected[i].score, 1e-5);
    EXPECT_LE(distanceToFace(mesh, g["face"], readVector(g["p"])), 0.01);
  }
  std::map<std::string, int> types;
  for (const auto& g : doc["grasps"]) ++types[g["type"].get<std::string>()];
  EXPECT_GT(types["load"], 0);
  EXPECT_GT(types["pendent"], 0);
  EXPECT_GT(types["hybrid"], 0);

  // Without -o the same document goes to stdout.
  const Result toStdout = runClamber("grasps " + shellQuote(objPath));
  ASSERT_EQ(toStdout.exitCode, 0) << toStdout.err;
  EXPECT_EQ(toStdout.out, slurp(jsonPath));
  fs::remove(objPath);
  fs::remove(jsonPath);
}

// The same scene in centimetres with --scale 0.01, and Z-up with --up z: the same grasps,
// in metres, along the file's axes.
TEST(GraspsCli, ScaleAndUpAxisConvertBackToTheFile) {
  const TriangleMesh mesh = ledgeScene();
  const std::string metres = writeObj("m.obj", mesh, [](const glm::dvec3& p) { return p; });
  const std::string centimetres = writeObj("cm.obj", mesh, [](const glm::dvec3& p) { return p * 100.0; });
  const std::string zUp = writeObj("z.obj", mesh, [](const glm::dvec3& p) { return glm::dvec3(p.x, -p.z, p.y); });
  const Result a = runClamber("grasps " + shellQuote(metres));
  const Result b = runClamber("grasps " + shellQuote(centimetres) + " --scale 0.01");
  const Result c = runClamber("grasps " + shellQuote(zUp) + " --up z");
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  ASSERT_EQ(c.exitCode, 0) << c.err;
  const nlohmann::json ga = nlohmann::json::parse(a.out)["grasps"], gb = nlohmann::json::parse(b.out)["grasps"],
                       gc = nlohmann::json::parse(c.out)["grasps"];
  ASSERT_GT(ga.size(), 0u);
  ASSERT_EQ(ga.size(), gb.size());
  ASSERT_EQ(ga.size(), gc.size());
  auto zUpOf = [](const glm::dvec3& v) { return glm::dvec3(v.x, -v.z, v.y); };
  for (std::size_t i = 0; i < ga.size(); ++i) {
    EXPECT_LE(glm::length(readVector(ga[i]["p"]) - readVector(gb[i]["p"])), 1e-4);
    EXPECT_LE(glm::length(readVector(ga[i]["n"]) - readVector(gb[i]["n"])), 1e-5);
    EXPECT_LE(glm::length(zUpOf(readVector(ga[i]["p"])) - readVector(gc[i]["p"])), 1e-5);
    EXPECT_LE(glm::length(zUpOf(readVector(ga[i]["n"])) - readVector(gc[i]["n"])), 1e-5);
    EXPECT_EQ(ga[i]["type"], gb[i]["type"]);
    EXPECT_EQ(ga[i]["type"], gc[i]["type"]);
    EXPECT_EQ(ga[i]["face"], gc[i]["face"]);
  }
  for (const auto& path : {metres, centimetres, zUp}) fs::remove(path);
}

TEST(GraspsCli, PlyHasAHeaderAndOneColouredPointPerGrasp) {
  const std::string objPath = writeObj("ply.obj", ledgeScene(), [](const glm::dvec3& p) { return p; });
  const std::string jsonPath = temporaryPath("ply.json"), plyPath = temporaryPath("out.ply");
  const Result r = runClamber("grasps " + shellQuote(objPath) + " -o " + shellQuote(jsonPath) + " --ply " +
                              shellQuote(plyPath));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json grasps = nlohmann::json::parse(slurp(jsonPath))["grasps"];
  std::istringstream ply(slurp(plyPath));
  std::string line;
  std::vector<std::string> header;
  while (std::getline(ply, line) && line != "end_header") header.push_back(line);
  ASSERT_GE(header.size(), 3u);
  EXPECT_EQ(header[0], "ply");
  EXPECT_EQ(header[1], "format ascii 1.0");
  const std::string vertexLine = "element vertex " + std::to_string(grasps.size());
  EXPECT_NE(std::find(header.begin(), header.end(), vertexLine), header.end());
  for (const char* property : {"property float x", "property float nz", "property uchar red", "property uchar blue"})
    EXPECT_NE(std::find(header.begin(), header.end(), property), header.end()) << property;
  const std::map<std::string, std::array<int, 3>> colours = {
      {"load", {0, 200, 0}}, {"pendent", {220, 0, 0}}, {"hybrid", {255, 150, 0}}};
  std::size_t count = 0;
  while (std::getline(ply, line)) {
    std::istringstream fields(line);
    double x, y, z, nx, ny, nz;
    int red, green, blue;
    ASSERT_TRUE(fields >> x >> y >> z >> nx >> ny >> nz >> red >> green >> blue) << line;
    ASSERT_LT(count, grasps.size());
    EXPECT_LE(glm::length(glm::dvec3(x, y, z) - readVector(grasps[count]["p"])), 1e-5);
    const std::array<int, 3> expected = colours.at(grasps[count]["type"].get<std::string>());
    EXPECT_EQ(red, expected[0]);
    EXPECT_EQ(green, expected[1]);
    EXPECT_EQ(blue, expected[2]);
    ++count;
  }
  EXPECT_EQ(count, grasps.size());
  for (const auto& path : {objPath, jsonPath, plyPath}) fs::remove(path);
}

TEST(GraspsCli, BundledMeshesGiveLoadAndPendentPoints) {
  for (const char* mesh :
       {"/meshes/course2d/course.obj", "/meshes/climbwall2d/climbwall.obj", "/meshes/rooms3d/rooms.obj"}) {
    const Result r = runClamber("grasps " + shellQuote(std::string(CLAMBER_SOURCE_DIR) + mesh));
    ASSERT_EQ(r.exitCode, 0) << mesh << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    std::map<std::string, int> types;
    for (const auto& g : doc["grasps"]) ++types[g["type"].get<std::string>()];
    EXPECT_GT(types["load"], 0) << mesh;
    EXPECT_GT(types["pendent"] + types["hybrid"], 0) << mesh;
    EXPECT_GT(types["pendent"], 0) << mesh;
  }
}

TEST(GraspsCli, NoGraspSurfaceIsAWarningAndAnEmptyList) {
  const std::string path = temporaryPath("wall.obj");
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const std::string jsonPath = temporaryPath("wall.json");
  const Result r = runClamber("grasps " + shellQuote(path) + " -o " + shellQuote(jsonPath));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(slurp(jsonPath));
  EXPECT_EQ(doc["format"], "clamber.grasps/1");
  EXPECT_TRUE(doc["grasps"].is_array());
  EXPECT_TRUE(doc["grasps"].empty());
  fs::remove(path);
  fs::remove(jsonPath);
}

TEST(GraspsCli, BadInputIsOneLineAndExitTwo) {
  const std::string missing = temporaryPath("missing.obj");
  const std::string jsonPath = temporaryPath("never.json");
  for (const std::string& arguments :
       {"grasps " + shellQuote(missing) + " -o " + shellQuote(jsonPath),
        "grasps " + shellQuote(std::string(CLAMBER_SOURCE_DIR) + "/meshes/course2d/course.obj") + " --scale -1",
        "grasps " + shellQuote(std::string(CLAMBER_SOURCE_DIR) + "/meshes/course2d/course.obj") + " --up x"}) {
    const Result r = runClamber(arguments);
    EXPECT_EQ(r.exitCode, 2) << arguments;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_FALSE(fs::exists(jsonPath));
}

}  // namespace
}  // namespace clamber
