// Planar sections: hand-made meshes whose section is known, and total lengths checked
// against a plane-triangle crossing sum computed here, independently of CGAL.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "geometry/Slice.h"

namespace clamber {
namespace {

constexpr double kPi = 3.14159265358979323846;

// --- meshes -------------------------------------------------------------------------------

// Axis-aligned cube [corner, corner + side], 8 shared vertices, 12 triangles.
TriangleMesh makeCube(const glm::vec3& corner, float side) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(corner + side * glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  const unsigned quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

// Every triangle with its own three vertices (as STL stores them).
TriangleMesh unweld(const TriangleMesh& mesh) {
  TriangleMesh m;
  for (const glm::uvec3& t : mesh.triangles) {
    const auto base = static_cast<unsigned>(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back(mesh.vertices[t[k]]);
    m.triangles.emplace_back(base, base + 1, base + 2);
  }
  return m;
}

// Height field y = h(x, z) on [0, sizeX] x [0, sizeZ]: an open surface (a terrain).
double terrainHeight(double x, double z) { return 0.3 * std::sin(x) * std::cos(z) + 0.1 * x; }

TriangleMesh makeTerrain(int cellsX, int cellsZ, double sizeX, double sizeZ) {
  TriangleMesh m;
  for (int j = 0; j <= cellsZ; ++j)
    for (int i = 0; i <= cellsX; ++i) {
      const double x = sizeX * i / cellsX, z = sizeZ * j / cellsZ;
      m.vertices.emplace_back(x, terrainHeight(x, z), z);
    }
  auto id = [&](int i, int j) { return static_cast<unsigned>(j * (cellsX + 1) + i); };
  for (int j = 0; j < cellsZ; ++j)
    for (int i = 0; i < cellsX; ++i) {
      m.triangles.emplace_back(id(i, j), id(i, j + 1), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i + 1, j));
    }
  return m;
}

TriangleMesh makeUvSphere(const glm::dvec3& centre, double radius, int rings, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(centre + glm::dvec3(0, radius, 0));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = kPi * r / rings, phi = 2 * kPi * s / segments;
      m.vertices.emplace_back(centre + radius * glm::dvec3(std::sin(theta) * std::cos(phi),
                                                           std::cos(theta),
                                                           std::sin(theta) * std::sin(phi)));
    }
  m.vertices.emplace_back(centre - glm::dvec3(0, radius, 0));
  const auto south = static_cast<unsigned>(m.vertices.size() - 1);
  auto id = [&](int r, int s) { return static_cast<unsigned>(1 + (r - 1) * segments + s % segments); };
  for (int s = 0; s < segments; ++s) {
    m.triangles.emplace_back(0, id(1, s + 1), id(1, s));
    m.triangles.emplace_back(south, id(rings - 1, s), id(rings - 1, s + 1));
    for (int r = 1; r < rings - 1; ++r) {
      m.triangles.emplace_back(id(r, s), id(r, s + 1), id(r + 1, s + 1));
      m.triangles.emplace_back(id(r, s), id(r + 1, s + 1), id(r + 1, s));
    }
  }
  return m;
}

// Torus around the Y axis through `centre`.
TriangleMesh makeTorus(const glm::dvec3& centre, double major, double minor, int around, int tube) {
  TriangleMesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double a = 2 * kPi * i / around, b = 2 * kPi * j / tube;
      const double ring = major + minor * std::cos(b);
      m.vertices.emplace_back(centre + glm::dvec3(ring * std::cos(a), minor * std::sin(b),
                                                  ring * std::sin(a)));
    }
  auto id = [&](int i, int j) { return static_cast<unsigned>((i % around) * tube + j % tube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

// --- independent references ---------------------------------------------------------------

// Sum over triangles of the length of the segment where the plane crosses each one, for
// planes through no vertex (each crossed triangle then has exactly two crossed edges).
double crossingLengthSum(const TriangleMesh& mesh, const PlaneFrame& plane) {
  double total = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    glm::dvec3 p[3];
    double d[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = glm::dvec3(mesh.vertices[t[k]]);
      d[k] = plane.signedDistance(p[k]);
    }
    std::vector<glm::dvec3> hits;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if ((d[k] < 0) != (d[l] < 0)) hits.push_back(p[k] + (d[k] / (d[k] - d[l])) * (p[l] - p[k]));
    }
    if (hits.size() == 2) total += glm::length(hits[1] - hits[0]);
  }
  return total;
}

double minAbsVertexDistance(const TriangleMesh& mesh, const PlaneFrame& plane) {
  double best = HUGE_VAL;
  for (const glm::vec3& v : mesh.vertices)
    best = std::min(best, std::abs(plane.signedDistance(glm::dvec3(v))));
  return best;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                             const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double bruteForceDistance(const TriangleMesh& mesh, const glm::dvec3& p) {
  double best = HUGE_VAL;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 q = closestOnTriangle(p, glm::dvec3(mesh.vertices[t[0]]),
                                           glm::dvec3(mesh.vertices[t[1]]),
                                           glm::dvec3(mesh.vertices[t[2]]));
    best = std::min(best, glm::length(p - q));
  }
  return best;
}

double distanceToSegment2(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

double distanceToSection2(const Section& section, const glm::dvec2& p) {
  double best = HUGE_VAL;
  for (const Polyline2& line : section.polylines) {
    const std::size_t n = line.points.size();
    for (std::size_t i = 0; i + 1 < n + (line.closed ? 1 : 0); ++i)
      best = std::min(best, distanceToSegment2(p, line.points[i], line.points[(i + 1) % n]));
  }
  return best;
}

double signedArea(const Polyline2& line) {
  double twice = 0.0;
  const std::size_t n = line.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 &a = line.points[i], &b = line.points[(i + 1) % n];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

// Rigid motion from a seeded stream, applied to a mesh (so nothing is axis-aligned).
TriangleMesh randomlyMoved(const TriangleMesh& mesh, std::mt19937& random) {
  std::uniform_real_distribution<double> angle(0.0, 2 * kPi), shift(-2.0, 2.0);
  const double a = angle(random), b = angle(random);
  const glm::dvec3 offset(shift(random), shift(random), shift(random));
  TriangleMesh m = mesh;
  for (glm::vec3& v : m.vertices) {
    glm::dvec3 p(v);
    p = glm::dvec3(std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y, p.z);
    p = glm::dvec3(p.x, std::cos(b) * p.y - std::sin(b) * p.z, std::sin(b) * p.y + std::cos(b) * p.z);
    v = glm::vec3(p + offset);
  }
  return m;
}

// --- PlaneFrame ---------------------------------------------------------------------------

TEST(PlaneFrame, ZNormalGivesWorldAxes) {
  const PlaneFrame f = PlaneFrame::fromPointNormal({1, 2, 3}, {0, 0, 5});
  EXPECT_NEAR(glm::length(f.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(f.u - glm::dvec3(1, 0, 0)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(f.v - glm::dvec3(0, 1, 0)), 0.0, 1e-15);
}

TEST(PlaneFrame, XNormalFollowsUEqualsVCrossNormal) {
  // v = (0,1,0); u = v x n = (0,1,0) x (1,0,0) = (0,0,-1).
  const PlaneFrame f = PlaneFrame::fromPointNormal({0, 0, 0}, {1, 0, 0});
  EXPECT_NEAR(glm::length(f.u - glm::dvec3(0, 0, -1)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(f.v - glm::dvec3(0, 1, 0)), 0.0, 1e-15);
}

TEST(PlaneFrame, TiltedFrameIsOrthonormalAndRoundTrips) {
  const glm::dvec3 origin(0.5, -1.0, 2.0);
  const PlaneFrame f = PlaneFrame::fromPointNormal(origin, {0.3, 0.7, -0.4});
  EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-14);
  EXPECT_NEAR(glm::length(f.u), 1.0, 1e-14);
  EXPECT_NEAR(glm::length(f.v), 1.0, 1e-14);
  EXPECT_NEAR(glm::dot(f.u, f.v), 0.0, 1e-14);
  EXPECT_NEAR(glm::dot(f.u, f.normal), 0.0, 1e-14);
  EXPECT_NEAR(glm::dot(f.v, f.normal), 0.0, 1e-14);
  EXPECT_GT(f.v.y, 0.0);  // v points up
  // v is up projected onto the plane: up = (up.n) n + |proj| v.
  const glm::dvec3 up(0, 1, 0);
  const glm::dvec3 projected = up - glm::dot(up, f.normal) * f.normal;
  EXPECT_NEAR(glm::length(projected / glm::length(projected) - f.v), 0.0, 1e-14);

  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    const glm::dvec2 q(coordinate(random), coordinate(random));
    const glm::dvec3 w = f.toWorld(q);
    EXPECT_NEAR(f.signedDistance(w), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(f.toPlane(w) - q), 0.0, 1e-12);
    // Off the plane: toPlane is the orthogonal projection, signedDistance the offset.
    const double offset = coordinate(random);
    const glm::dvec3 off = w + offset * f.normal;
    EXPECT_NEAR(f.signedDistance(off), offset, 1e-12);
    EXPECT_NEAR(glm::length(f.toPlane(off) - q), 0.0, 1e-12);
  }
  EXPECT_NEAR(glm::length(f.toWorld({0, 0}) - origin), 0.0, 0.0);
}

TEST(PlaneFrame, DegenerateNormalsAreInputErrors) {
  for (const glm::dvec3& n : {glm::dvec3(0, 0, 0), glm::dvec3(NAN, 0, 1), glm::dvec3(0, INFINITY, 1)})
    EXPECT_THROW(PlaneFrame::fromPointNormal({0, 0, 0}, n), InputError) << n.x << "," << n.y << "," << n.z;
  EXPECT_THROW(PlaneFrame::fromPointNormal({NAN, 0, 0}, {0, 0, 1}), InputError);
  try {
    PlaneFrame::fromPointNormal({0, 0, 0}, {0, 0, 0});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "plane normal (0,0,0) is zero or not finite");
  }
  EXPECT_NO_THROW(PlaneFrame::fromPointNormal({0, 0, 0}, {1e-3, 1, 0}));  // steep but usable
  EXPECT_FALSE(PlaneFrame::fromPointNormal({0, 0, 0}, {1e-3, 1, 0}).horizontal());
}

// The documented rule for horizontal planes: u = +X, v = normal x u, normal snapped to +-Y.
TEST(PlaneFrame, HorizontalPlanesGetAPlanViewFrame) {
  const PlaneFrame above = PlaneFrame::fromPointNormal({1, 2, 3}, {0, 5, 0});
  EXPECT_TRUE(above.horizontal());
  EXPECT_EQ(above.normal, glm::dvec3(0, 1, 0));
  EXPECT_EQ(above.u, glm::dvec3(1, 0, 0));
  EXPECT_EQ(above.v, glm::dvec3(0, 0, -1));
  const PlaneFrame below = PlaneFrame::fromPointNormal({0, 0, 0}, {1e-9, -1, 0});  // within tolerance
  EXPECT_TRUE(below.horizontal());
  EXPECT_EQ(below.normal, glm::dvec3(0, -1, 0));
  EXPECT_EQ(below.u, glm::dvec3(1, 0, 0));
  EXPECT_EQ(below.v, glm::dvec3(0, 0, 1));
  for (const PlaneFrame& f : {above, below}) {
    EXPECT_NEAR(glm::length(glm::cross(f.u, f.v) - f.normal), 0.0, 1e-15);
    const glm::dvec3 w = f.toWorld({0.25, -0.5});
    EXPECT_NEAR(glm::length(f.toPlane(w) - glm::dvec2(0.25, -0.5)), 0.0, 1e-12);
    EXPECT_NEAR(f.signedDistance(w), 0.0, 1e-12);
  }
}

// --- sliceMesh ----------------------------------------------------------------------------

void expectUnitSquareSection(const Section& s, double x0, double y0, double side) {
  ASSERT_EQ(s.polylines.size(), 1u);
  const Polyline2& line = s.polylines[0];
  EXPECT_TRUE(line.closed);
  ASSERT_GE(line.points.size(), 4u);
  glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const glm::dvec2& p : line.points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    const double toBoundary = std::min(std::min(std::abs(p.x - x0), std::abs(p.x - x0 - side)),
                                       std::min(std::abs(p.y - y0), std::abs(p.y - y0 - side)));
    EXPECT_NEAR(toBoundary, 0.0, 1e-6) << p.x << "," << p.y;
  }
  EXPECT_NEAR(lo.x, x0, 1e-6);
  EXPECT_NEAR(lo.y, y0, 1e-6);
  EXPECT_NEAR(hi.x, x0 + side, 1e-6);
  EXPECT_NEAR(hi.y, y0 + side, 1e-6);
  EXPECT_NEAR(std::abs(signedArea(line)), side * side, 1e-5);
  EXPECT_NEAR(s.totalLength(), 4 * side, 1e-5);
  // No repeated consecutive points, and the closing point is not repeated.
  for (std::size_t i = 0; i < line.points.size(); ++i)
    EXPECT_GT(glm::length(line.points[i] - line.points[(i + 1) % line.points.size()]), 1e-6);
}

TEST(SliceMesh, CubeGivesClosedSquare) {
  const TriangleMesh cube = makeCube({1, 2, 3}, 2);
  // Plane z = 4 (through the middle); origin (0.5, 0, 4) shifts plane coordinates by -0.5 in u.
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0.5, 0, 4}, {0, 0, 1});
  const Section s = sliceMesh(cube, plane);
  expectUnitSquareSection(s, 0.5, 2.0, 2.0);
  EXPECT_NEAR(s.totalLength(), crossingLengthSum(cube, plane), 1e-5);
}

TEST(SliceMesh, UnweldedDegenerateAndDuplicatedCubeGivesTheSameSquare) {
  TriangleMesh cube = unweld(makeCube({1, 2, 3}, 2));
  // A repeated-index triangle, a zero-area (collinear) one, and a duplicate face.
  cube.triangles.emplace_back(0, 0, 1);
  const auto base = static_cast<unsigned>(cube.vertices.size());
  cube.vertices.push_back({1, 2, 3.5f});
  cube.vertices.push_back({2, 2, 3.5f});
  cube.vertices.push_back({3, 2, 3.5f});
  cube.triangles.emplace_back(base, base + 1, base + 2);
  cube.triangles.push_back(cube.triangles[3]);
  const Section s = sliceMesh(cube, PlaneFrame::fromPointNormal({0, 0, 4}, {0, 0, 1}));
  expectUnitSquareSection(s, 1.0, 2.0, 2.0);
}

TEST(SliceMesh, InconsistentlyOrientedCubeGivesTheSameSquare) {
  // Two faces wound the wrong way (exporters do this): not a valid halfedge mesh as given.
  TriangleMesh cube = makeCube({1, 2, 3}, 2);
  std::swap(cube.triangles[4][1], cube.triangles[4][2]);
  std::swap(cube.triangles[9][1], cube.triangles[9][2]);
  expectUnitSquareSection(sliceMesh(cube, PlaneFrame::fromPointNormal({0, 0, 4}, {0, 0, 1})), 1.0, 2.0, 2.0);
}

TEST(SliceMesh, CracksAtTJunctionsAreStitchedIntoOneLoop) {
  // Faces x = 1 and x = 3 get an extra vertex on one vertical edge that the neighbouring
  // face y = 2 does not use (T-junctions); the zero-area slivers that would "close" the
  // cracks are dropped by the cleaning. The slicer sees two boundaries and cuts two open
  // pieces whose ends coincide in pairs.
  TriangleMesh cube = makeCube({1, 2, 3}, 2);
  const auto m1 = static_cast<unsigned>(cube.vertices.size());
  cube.vertices.push_back({1, 2, 4.5f});  // on edge 0-4
  cube.vertices.push_back({3, 2, 3.7f});  // on edge 1-5
  const unsigned m2 = m1 + 1;
  for (std::size_t t = 0; t < 12; ++t) {
    if (cube.triangles[t] == glm::uvec3(0, 4, 6)) {
      cube.triangles[t] = glm::uvec3(0, m1, 6);
      cube.triangles.emplace_back(m1, 4, 6);
    }
    if (cube.triangles[t] == glm::uvec3(1, 7, 5)) {
      cube.triangles[t] = glm::uvec3(1, 7, m2);
      cube.triangles.emplace_back(m2, 7, 5);
    }
  }
  ASSERT_EQ(cube.triangles.size(), 14u);
  cube.triangles.emplace_back(0, 4, m1);  // slivers
  cube.triangles.emplace_back(1, m2, 5);
  const Section s = sliceMesh(cube, PlaneFrame::fromPointNormal({0, 0, 4}, {0, 0, 1}));
  expectUnitSquareSection(s, 1.0, 2.0, 2.0);
}

TEST(SliceMesh, NonManifoldFinDoesNotCrashAndKeepsItsLength) {
  // A fin triangle on the cube edge x=3, y=2: that edge is then used by three faces.
  TriangleMesh mesh = makeCube({1, 2, 3}, 2);
  const auto fin = static_cast<unsigned>(mesh.vertices.size());
  mesh.vertices.push_back({4, 1, 4.5f});
  mesh.triangles.emplace_back(1, 5, fin);  // vertices 1 = (3,2,3), 5 = (3,2,5)
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0, 0, 4}, {0, 0, 1});
  const Section s = sliceMesh(mesh, plane);
  // Square 8 plus the fin's crossing from (3,2,4) to (11/3, 4/3, 4).
  const double finLength = std::sqrt(2.0) * 2.0 / 3.0;
  EXPECT_NEAR(crossingLengthSum(mesh, plane), 8.0 + finLength, 1e-6);
  EXPECT_NEAR(s.totalLength(), 8.0 + finLength, 1e-5);
}

TEST(SliceMesh, PlaneThroughCubeFaceDoesNotCrash) {
  // Coplanar with the bottom face and through vertices: stays inside the square's outline.
  const TriangleMesh cube = makeCube({1, 2, 3}, 2);
  const Section s = sliceMesh(cube, PlaneFrame::fromPointNormal({0, 0, 3}, {0, 0, 1}));
  for (const Polyline2& line : s.polylines)
    for (const glm::dvec2& p : line.points) {
      EXPECT_GE(p.x, 1 - 1e-9);
      EXPECT_LE(p.x, 3 + 1e-9);
      EXPECT_GE(p.y, 2 - 1e-9);
      EXPECT_LE(p.y, 4 + 1e-9);
    }
  EXPECT_LE(s.totalLength(), 8.0 + 1e-9);
}

TEST(SliceMesh, TerrainGivesOneOpenPolylineBetweenItsBorders) {
  const TriangleMesh terrain = makeTerrain(20, 15, 4.0, 3.0);
  const double z = 1.37;
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0, 0, z}, {0, 0, 1});
  const Section s = sliceMesh(terrain, plane);
  ASSERT_EQ(s.polylines.size(), 1u);
  const Polyline2& line = s.polylines[0];
  EXPECT_FALSE(line.closed);
  ASSERT_GE(line.points.size(), 2u);
  glm::dvec2 left = line.points.front(), right = line.points.back();
  if (left.x > right.x) std::swap(left, right);
  EXPECT_NEAR(left.x, 0.0, 1e-6);
  EXPECT_NEAR(right.x, 4.0, 1e-6);
  // On the border edges the surface is the linear interpolation between grid rows.
  const double cellZ = 3.0 / 15, j0 = std::floor(z / cellZ), t = z / cellZ - j0;
  auto borderHeight = [&](double x) {
    return (1 - t) * terrainHeight(x, j0 * cellZ) + t * terrainHeight(x, (j0 + 1) * cellZ);
  };
  EXPECT_NEAR(left.y, borderHeight(0.0), 1e-5);
  EXPECT_NEAR(right.y, borderHeight(4.0), 1e-5);
  // Monotone in x: a height field crossed by a vertical plane.
  for (std::size_t i = 1; i < line.points.size(); ++i)
    EXPECT_NE(line.points[i].x > line.points[i - 1].x, line.points.front().x > line.points.back().x);
  EXPECT_NEAR(s.totalLength(), crossingLengthSum(terrain, plane), 1e-5);
}

TEST(SliceMesh, DiagonalPlaneOnTerrainEndsOnBorders) {
  const TriangleMesh terrain = makeTerrain(20, 15, 4.0, 3.0);
  const PlaneFrame plane = PlaneFrame::fromPointNormal({2.01, 0, 1.5}, {1, 0.2, 1.1});
  const Section s = sliceMesh(terrain, plane);
  ASSERT_EQ(s.polylines.size(), 1u);
  EXPECT_FALSE(s.polylines[0].closed);
  for (const glm::dvec2& end : {s.polylines[0].points.front(), s.polylines[0].points.back()}) {
    const glm::dvec3 w = plane.toWorld(end);
    const double toBorder = std::min(std::min(std::abs(w.x), std::abs(w.x - 4.0)),
                                     std::min(std::abs(w.z), std::abs(w.z - 3.0)));
    EXPECT_NEAR(toBorder, 0.0, 1e-5) << w.x << "," << w.z;
  }
  EXPECT_NEAR(s.totalLength(), crossingLengthSum(terrain, plane), 1e-5);
}

TEST(SliceMesh, PlaneThatMissesGivesEmptySection) {
  const Section s = sliceMesh(makeCube({1, 2, 3}, 2), PlaneFrame::fromPointNormal({0, 0, 10}, {0, 0, 1}));
  EXPECT_TRUE(s.polylines.empty());
  EXPECT_EQ(s.totalLength(), 0.0);
  EXPECT_TRUE(sliceMesh(TriangleMesh{}, PlaneFrame{}).polylines.empty());
}

TEST(SliceMesh, BadIndicesAndNonFiniteVerticesAreInputErrors) {
  TriangleMesh mesh = makeCube({0, 0, 0}, 1);
  mesh.triangles.emplace_back(0, 1, 99);
  EXPECT_THROW(sliceMesh(mesh, PlaneFrame{}), InputError);
  mesh = makeCube({0, 0, 0}, 1);
  mesh.vertices[3].x = NAN;
  EXPECT_THROW(sliceMesh(mesh, PlaneFrame{}), InputError);
}

TEST(SliceMesh, LengthsMatchCrossingSumOnRandomClosedMeshes) {
  std::mt19937 random(2024);
  std::uniform_real_distribution<double> direction(-1.0, 1.0), offset(-0.6, 0.6);
  const TriangleMesh shapes[] = {makeUvSphere({0, 0, 0}, 1.0, 24, 32),
                                 makeTorus({0, 0, 0}, 1.0, 0.35, 48, 20)};
  int checked = 0;
  for (const TriangleMesh& shape : shapes)
    for (int trial = 0; trial < 6; ++trial) {
      const TriangleMesh mesh = randomlyMoved(shape, random);
      glm::dvec3 centre(0.0);
      for (const glm::vec3& v : mesh.vertices) centre += glm::dvec3(v);
      centre /= double(mesh.vertices.size());
      glm::dvec3 normal(direction(random), direction(random), direction(random));
      if (std::abs(glm::normalize(normal).y) > 0.99) normal.x += 1.0;
      const PlaneFrame plane = PlaneFrame::fromPointNormal(
          centre + glm::dvec3(offset(random), offset(random), offset(random)), normal);
      if (minAbsVertexDistance(mesh, plane) < 1e-7) continue;  // reference needs a generic plane
      const Section s = sliceMesh(mesh, plane);
      const double reference = crossingLengthSum(mesh, plane);
      EXPECT_GT(reference, 0.0);
      EXPECT_NEAR(s.totalLength(), reference, 1e-6 * reference);
      for (const Polyline2& line : s.polylines) EXPECT_TRUE(line.closed);  // closed meshes
      ++checked;
    }
  EXPECT_GE(checked, 10);
}

TEST(SliceMesh, TorusCutThroughItsAxisGivesTwoLoops) {
  const TriangleMesh torus = makeTorus({0.1, 0.2, 0.3}, 1.0, 0.35, 48, 20);
  // A plane containing the (vertical) axis, tilted off the vertex rows.
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0.1, 0.2, 0.3}, {std::sin(0.05), 0, std::cos(0.05)});
  const Section s = sliceMesh(torus, plane);
  ASSERT_EQ(s.polylines.size(), 2u);
  for (const Polyline2& line : s.polylines) {
    EXPECT_TRUE(line.closed);
    // Each loop is nearly the tube's circle of radius 0.35 (polygon area a bit smaller).
    EXPECT_NEAR(std::abs(signedArea(line)), kPi * 0.35 * 0.35, 0.03);
  }
  EXPECT_NEAR(s.totalLength(), crossingLengthSum(torus, plane), 1e-6);
}

TEST(SliceMesh, SectionPointsLieOnTheMesh) {
  std::mt19937 random(5);
  const TriangleMesh sphere = randomlyMoved(makeUvSphere({0, 0, 0}, 1.0, 12, 16), random);
  const PlaneFrame plane = PlaneFrame::fromPointNormal(glm::dvec3(sphere.vertices[7]) + glm::dvec3(0.01, 0.02, 0.03),
                                                       {0.2, 0.5, 0.7});
  const Section s = sliceMesh(sphere, plane);
  ASSERT_FALSE(s.polylines.empty());
  for (const Polyline2& line : s.polylines)
    for (const glm::dvec2& p : line.points) EXPECT_LT(bruteForceDistance(sphere, plane.toWorld(p)), 1e-5);
}

// --- extrudeSection -----------------------------------------------------------------------

// Horizontal cuts against analytic answers. Box [1,3]x[2,4]x[3,5] at y = 3: the square
// x in [1,3], z in [3,5]; with u = +X, v = -Z and origin (0,3,0) that is a in [1,3], b in [-5,-3].
TEST(SliceMesh, HorizontalCutOfABoxIsItsFootprint) {
  const TriangleMesh cube = makeCube({1, 2, 3}, 2);
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0, 3, 0}, {0, 1, 0});
  const Section s = sliceMesh(cube, plane);
  expectUnitSquareSection(s, 1.0, -5.0, 2.0);
  EXPECT_NEAR(s.totalLength(), crossingLengthSum(cube, plane), 1e-5);
  // Seen from above with u x v = up, the loop's corners are where the rule puts them.
  for (const glm::dvec2& p : s.polylines[0].points) {
    const glm::dvec3 w = plane.toWorld(p);
    EXPECT_NEAR(w.y, 3.0, 1e-9);
    EXPECT_NEAR(std::min(std::abs(w.x - 1), std::abs(w.x - 3)) * std::min(std::abs(w.z - 3), std::abs(w.z - 5)), 0.0, 1e-6);
  }
}

// A sphere of radius R cut at height h above its centre: a circle of radius sqrt(R^2 - h^2)
// around the centre's projection. The UV sphere's vertices lie on the sphere and its rings are
// horizontal, so every section point is within the chord sagitta of the circle.
TEST(SliceMesh, HorizontalCutOfASphereIsACircle) {
  const glm::dvec3 centre(0.5, 1.0, -2.0);
  const double radius = 1.5, height = 0.6;
  const int segments = 64;
  const TriangleMesh sphere = makeUvSphere(centre, radius, 48, segments);
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0, centre.y + height, 0}, {0, 1, 0});
  const Section s = sliceMesh(sphere, plane);
  ASSERT_EQ(s.polylines.size(), 1u);
  EXPECT_TRUE(s.polylines[0].closed);
  const double circle = std::sqrt(radius * radius - height * height);
  const glm::dvec2 middle = plane.toPlane(centre);
  EXPECT_NEAR(middle.x, 0.5, 1e-12);
  EXPECT_NEAR(middle.y, 2.0, 1e-12);  // b = -z
  // The ring polygons between latitude rings: allow the sagitta of a segment and of a ring step.
  const double tolerance = radius * (1 - std::cos(kPi / segments)) + radius * (1 - std::cos(kPi / 48)) + 1e-6;
  for (const glm::dvec2& p : s.polylines[0].points) EXPECT_NEAR(glm::length(p - middle), circle, tolerance);
  EXPECT_NEAR(s.totalLength(), 2 * kPi * circle, 2 * kPi * circle * 0.01);
  // Counter-clockwise seen from above (+Y), in the (u, v) frame whose u x v is +Y: area positive or
  // negative by the mesh's winding, but its size is the disc's.
  EXPECT_NEAR(std::abs(signedArea(s.polylines[0])), kPi * circle * circle, kPi * circle * circle * 0.02);
}

TEST(ExtrudeSection, DistanceIsPlanarDistanceAndSlabOffset) {
  const PlaneFrame plane = PlaneFrame::fromPointNormal({0.2, 0.1, 0.4}, {0.3, 0.2, 1.0});
  Section section;
  section.plane = plane;
  section.polylines.push_back({true, {{0, 0}, {2, 0}, {2, 1}, {0, 1.5}}});
  section.polylines.push_back({false, {{3, 0}, {4, 1}, {5, 0.5}}});
  const double h = 0.25;
  const TriangleMesh wall = extrudeSection(section, h);
  EXPECT_EQ(wall.triangles.size(), 2u * (4 + 2));
  std::mt19937 random(11);
  std::uniform_real_distribution<double> a(-1.0, 6.0), b(-1.0, 2.5), across(-0.8, 0.8);
  for (int i = 0; i < 300; ++i) {
    const glm::dvec2 q(a(random), b(random));
    const double offset = i % 3 == 0 ? 0.0 : across(random);
    const glm::dvec3 p = plane.toWorld(q) + offset * plane.normal;
    const double inPlane = distanceToSection2(section, q);
    const double outOfSlab = std::max(0.0, std::abs(offset) - h);
    EXPECT_NEAR(bruteForceDistance(wall, p), std::hypot(inPlane, outOfSlab), 1e-5);
  }
  EXPECT_THROW(extrudeSection(section, 0.0), InputError);
  EXPECT_THROW(extrudeSection(section, NAN), InputError);
}

TEST(ExtrudeSection, SlicedCubeWallSpansTheSlab) {
  const Section s = sliceMesh(makeCube({1, 2, 3}, 2), PlaneFrame::fromPointNormal({0, 0, 4}, {0, 0, 1}));
  const TriangleMesh wall = extrudeSection(s, 0.1);
  ASSERT_FALSE(wall.vertices.empty());
  for (const glm::vec3& v : wall.vertices) EXPECT_NEAR(std::abs(v.z - 4.0f), 0.1f, 1e-6f);
  EXPECT_NEAR(bruteForceDistance(wall, {2, 3, 4}), 1.0, 1e-6);     // centre to the walls
  EXPECT_NEAR(bruteForceDistance(wall, {3.5, 3, 4}), 0.5, 1e-6);   // outside, beside x = 3
}

// --- command line -------------------------------------------------------------------------

struct CommandResult {
  int exitCode = -1;
  std::string stderrText;
};

class SliceCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("clamber_slice_test_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  // Cube [corner, corner+side] as OBJ (1-based indices, quads: the loader triangulates).
  std::string writeCubeObj(const std::string& name, const glm::vec3& corner, float side) const {
    const TriangleMesh cube = makeCube(corner, side);
    std::ofstream out(path(name));
    for (const glm::vec3& v : cube.vertices) out << "v " << v.x << " " << v.y << " " << v.z << "\n";
    for (const glm::uvec3& t : cube.triangles)
      out << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
    return path(name);
  }

  CommandResult run(const std::string& arguments) const {
    const std::string errFile = path("stderr.txt");
    const std::string command = std::string(CLAMBER_BINARY) + " slice " + arguments + " 2>" + errFile;
    FILE* pipe = ::popen(command.c_str(), "r");
    CommandResult result;
    if (!pipe) return result;
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) {
    }
    const int status = ::pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream err(errFile);
    result.stderrText.assign(std::istreambuf_iterator<char>(err), {});
    return result;
  }

  static nlohmann::json readJson(const std::string& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  }

  static int lineCount(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  }

  static void expectVector(const nlohmann::json& value, const glm::dvec3& expected) {
    ASSERT_TRUE(value.is_array());
    ASSERT_EQ(value.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(value[k].get<double>(), expected[k], 1e-9) << value.dump();
  }

  std::filesystem::path folder_;
};

TEST_F(SliceCommand, CubeSliceJsonAndSvg) {
  const std::string mesh = writeCubeObj("cube.obj", {1, 2, 3}, 2);
  const CommandResult r = run(mesh + " --origin 0,0,4 --normal 0,0,2 -o " + path("s.json") +
                              " --svg " + path("s.svg"));
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  const nlohmann::json j = readJson(path("s.json"));
  EXPECT_EQ(j["format"], "clamber.slice/1");
  expectVector(j["origin"], {0, 0, 4});
  expectVector(j["normal"], {0, 0, 1});
  expectVector(j["u"], {1, 0, 0});
  expectVector(j["v"], {0, 1, 0});
  ASSERT_EQ(j["polylines"].size(), 1u);
  const nlohmann::json& line = j["polylines"][0];
  EXPECT_EQ(line["closed"], true);
  Section s;
  Polyline2 poly;
  poly.closed = true;
  for (const auto& p : line["points"]) {
    ASSERT_EQ(p.size(), 2u);
    poly.points.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  s.polylines.push_back(poly);
  expectUnitSquareSection(s, 1.0, 2.0, 2.0);

  std::ifstream svgIn(path("s.svg"));
  const std::string svg((std::istreambuf_iterator<char>(svgIn)), {});
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("fill-rule=\"evenodd\""), std::string::npos);  // the filled square
}

TEST_F(SliceCommand, UpZAndScaleAreHonoured) {
  // In a +Z-up file, normal +Y is horizontal; v is the file's up (0,0,1), u = v x n.
  const std::string mesh = writeCubeObj("cube.obj", {0, 0, 0}, 1);
  const CommandResult r = run(mesh + " --up z --scale 2 --origin 0.5,0.5,0.5 --normal 0,1,0 -o " + path("s.json"));
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  const nlohmann::json j = readJson(path("s.json"));
  expectVector(j["normal"], {0, 1, 0});
  expectVector(j["v"], {0, 0, 1});
  expectVector(j["u"], {-1, 0, 0});
  expectVector(j["origin"], {1, 1, 1});  // metres: the scaled file point
  ASSERT_EQ(j["polylines"].size(), 1u);
  double length = 0.0;
  const auto& points = j["polylines"][0]["points"];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& a = points[i];
    const auto& b = points[(i + 1) % points.size()];
    length += std::hypot(b[0].get<double>() - a[0].get<double>(), b[1].get<double>() - a[1].get<double>());
  }
  EXPECT_NEAR(length, 8.0, 1e-5);  // a 2 m square

}

TEST_F(SliceCommand, NegativeComponentsParseAsValues) {
  // "-1,..." must not be taken for an option; u = v x n = (0,1,0) x (0,0,-1) = (-1,0,0).
  const std::string mesh = writeCubeObj("cube.obj", {1, 2, 3}, 2);
  const CommandResult r = run(mesh + " --origin -1,0,4 --normal 0,0,-1 -o " + path("s.json"));
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  const nlohmann::json j = readJson(path("s.json"));
  expectVector(j["origin"], {-1, 0, 4});
  expectVector(j["normal"], {0, 0, -1});
  expectVector(j["u"], {-1, 0, 0});
  ASSERT_EQ(j["polylines"].size(), 1u);
  for (const auto& p : j["polylines"][0]["points"]) {
    // a = -(x - (-1)) for x in [1, 3]
    EXPECT_GE(p[0].get<double>(), -4.0 - 1e-9);
    EXPECT_LE(p[0].get<double>(), -2.0 + 1e-9);
  }
}

TEST_F(SliceCommand, PlaneThatMissesIsBadInput) {
  const std::string mesh = writeCubeObj("cube.obj", {1, 2, 3}, 2);
  for (const std::string& plane : {std::string("--origin 0,0,40 --normal 0,0,1"), std::string("--origin 0,40,0 --normal 0,1,0")}) {
    const CommandResult r = run(mesh + " " + plane + " -o " + path("s.json") + " --svg " + path("s.svg"));
    EXPECT_EQ(r.exitCode, 2) << plane;
    EXPECT_EQ(lineCount(r.stderrText), 1) << r.stderrText;
    EXPECT_NE(r.stderrText.find("misses the mesh"), std::string::npos) << r.stderrText;
    EXPECT_NE(r.stderrText.find(mesh), std::string::npos) << r.stderrText;
    EXPECT_FALSE(std::filesystem::exists(path("s.json")));
    EXPECT_FALSE(std::filesystem::exists(path("s.svg")));
  }
}

TEST_F(SliceCommand, HorizontalPlaneFollowsTheDocumentedRule) {
  // +Y-up file: u = +X, v = -Z. +Z-up file: the same rule in the internal frame is u = +X, v = +Y.
  const std::string mesh = writeCubeObj("cube.obj", {1, 2, 3}, 2);
  CommandResult r = run(mesh + " --origin 0,3,0 --normal 0,1,0 -o " + path("y.json"));
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  nlohmann::json j = readJson(path("y.json"));
  expectVector(j["normal"], {0, 1, 0});
  expectVector(j["u"], {1, 0, 0});
  expectVector(j["v"], {0, 0, -1});
  Section s;
  auto readLine = [](const nlohmann::json& line) {
    Polyline2 poly;
    poly.closed = line["closed"].get<bool>();
    for (const auto& p : line["points"]) poly.points.emplace_back(p[0].get<double>(), p[1].get<double>());
    return poly;
  };
  ASSERT_EQ(j["polylines"].size(), 1u);
  s.polylines.push_back(readLine(j["polylines"][0]));
  expectUnitSquareSection(s, 1.0, -5.0, 2.0);

  r = run(mesh + " --up z --origin 0,0,4 --normal 0,0,1 -o " + path("z.json"));
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  j = readJson(path("z.json"));
  expectVector(j["normal"], {0, 0, 1});
  expectVector(j["u"], {1, 0, 0});
  expectVector(j["v"], {0, 1, 0});
  s.polylines = {readLine(j["polylines"][0])};
  expectUnitSquareSection(s, 1.0, 2.0, 2.0);  // x in [1,3], y in [2,4] as read from above
}

TEST_F(SliceCommand, BadInputExitsTwoWithOneLineAndNoOutput) {
  const std::string mesh = writeCubeObj("cube.obj", {1, 2, 3}, 2);
  const std::string out = " -o " + path("s.json");
  const std::string cases[] = {
      mesh + " --origin 0,0,4 --normal 0,0,0" + out,    // zero
      mesh + " --origin 0,0,4 --normal 1,2" + out,      // not three numbers
      mesh + " --origin 0,0,nan --normal 0,0,1" + out,  // not finite
      mesh + " --origin 0,0,4 --normal 0,0,1 --scale -1" + out,
      mesh + " --origin 0,0,4 --normal 0,0,1 --up x" + out,
      path("missing.obj") + " --origin 0,0,4 --normal 0,0,1" + out,
      mesh + " --normal 0,0,1" + out,  // no origin
  };
  for (const std::string& arguments : cases) {
    const CommandResult r = run(arguments);
    EXPECT_EQ(r.exitCode, 2) << arguments;
    EXPECT_EQ(lineCount(r.stderrText), 1) << arguments << "\n" << r.stderrText;
    EXPECT_FALSE(std::filesystem::exists(path("s.json"))) << arguments;
  }
  // Output folder that does not exist: exit 2, nothing written.
  const CommandResult r = run(mesh + " --origin 0,0,4 --normal 0,0,1 -o " + path("no/such/s.json"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(lineCount(r.stderrText), 1) << r.stderrText;
}

}  // namespace
}  // namespace clamber
