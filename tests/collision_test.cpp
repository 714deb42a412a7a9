// CollisionWorld against brute force: every query is recomputed over all triangles in
// double precision with a deliberately different method (point-triangle closest point by
// Voronoi regions, segment distance by golden-section search over the convex function
// s -> distance(a + s(b-a), triangle)), on a closed room with a pillar, a random soup and
// an open terrain.
#include "geometry/Collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Error.h"

namespace clamber {
namespace {

using glm::dvec3;

// ---------------------------------------------------------------- test meshes

// Adds an axis-aligned box whose faces are split into `cells` x `cells` quads.
// inward = true turns the faces to point inside (a room); orientation does not matter to
// the queries, but it keeps the meshes honest.
void addBox(TriangleMesh& mesh, glm::vec3 lower, glm::vec3 upper, int cells, bool inward) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const unsigned base = static_cast<unsigned>(mesh.vertices.size());
      for (int i = 0; i <= cells; ++i) {
        for (int j = 0; j <= cells; ++j) {
          glm::vec3 p;
          p[axis] = side ? upper[axis] : lower[axis];
          p[u] = lower[u] + (upper[u] - lower[u]) * static_cast<float>(i) / cells;
          p[v] = lower[v] + (upper[v] - lower[v]) * static_cast<float>(j) / cells;
          mesh.vertices.push_back(p);
        }
      }
      const bool flip = (side == 0) != inward;
      for (int i = 0; i < cells; ++i) {
        for (int j = 0; j < cells; ++j) {
          const unsigned a = base + i * (cells + 1) + j, b = a + (cells + 1), c = b + 1, d = a + 1;
          if (flip) {
            mesh.triangles.push_back({a, c, b});
            mesh.triangles.push_back({a, d, c});
          } else {
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
          }
        }
      }
    }
  }
}

TriangleMesh roomWithPillar() {
  TriangleMesh mesh;
  addBox(mesh, {0, 0, 0}, {6, 3, 5}, 4, true);
  addBox(mesh, {2.5f, 0, 2}, {3.1f, 3, 2.7f}, 2, false);
  return mesh;
}

TriangleMesh triangleSoup(unsigned seed, int count) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> where(0.0f, 5.0f), offset(-0.6f, 0.6f);
  TriangleMesh mesh;
  for (int t = 0; t < count; ++t) {
    const glm::vec3 centre(where(random), where(random), where(random));
    const unsigned base = static_cast<unsigned>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k)
      mesh.vertices.push_back(centre + glm::vec3(offset(random), offset(random), offset(random)));
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  return mesh;
}

TriangleMesh terrain(int cells, float size) {
  TriangleMesh mesh;
  for (int i = 0; i <= cells; ++i) {
    for (int j = 0; j <= cells; ++j) {
      const float x = size * i / cells, z = size * j / cells;
      mesh.vertices.push_back({x, 0.6f * std::sin(0.9f * x) * std::cos(0.7f * z) + 0.1f * x, z});
    }
  }
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const unsigned a = i * (cells + 1) + j, b = a + (cells + 1);
      mesh.triangles.push_back({a, a + 1, b + 1});
      mesh.triangles.push_back({a, b + 1, b});
    }
  }
  return mesh;
}

// ---------------------------------------------------------------- brute force

struct RefTriangle {
  dvec3 a, b, c;
  dvec3 lower, upper;
};

std::vector<RefTriangle> referenceTriangles(const TriangleMesh& mesh) {
  std::vector<RefTriangle> out;
  for (const auto& t : mesh.triangles) {
    RefTriangle r{dvec3(mesh.vertices[t.x]), dvec3(mesh.vertices[t.y]), dvec3(mesh.vertices[t.z]),
                  {}, {}};
    r.lower = glm::min(glm::min(r.a, r.b), r.c);
    r.upper = glm::max(glm::max(r.a, r.b), r.c);
    out.push_back(r);
  }
  return out;
}

// Closest point on a triangle by Voronoi regions (Ericson 5.1.5), in double.
dvec3 closestPointOnTriangle(const dvec3& p, const RefTriangle& t) {
  const dvec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return t.a;
  const dvec3 bp = p - t.b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return t.b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return t.a + ab * (d1 / (d1 - d3));
  const dvec3 cp = p - t.c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return t.c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return t.a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return t.a + ab * (vb * denom) + ac * (vc * denom);
}

double pointTriangle(const dvec3& p, const RefTriangle& t) {
  return glm::length(p - closestPointOnTriangle(p, t));
}

// Golden-section search: distance from a point moving along the segment to a convex set
// is convex in the segment parameter.
double segmentTriangle(const dvec3& a, const dvec3& b, const RefTriangle& t) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0, hi = 1;
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double f1 = pointTriangle(a + (b - a) * x1, t), f2 = pointTriangle(a + (b - a) * x2, t);
  for (int i = 0; i < 80; ++i) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = pointTriangle(a + (b - a) * x1, t);
    } else {
      lo = x1; x1 = x2; f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = pointTriangle(a + (b - a) * x2, t);
    }
  }
  return std::min({f1, f2, pointTriangle(a, t), pointTriangle(b, t)});
}

// Distance between two boxes: a lower bound on the distance of anything inside them.
double boxGap(const dvec3& lo1, const dvec3& hi1, const dvec3& lo2, const dvec3& hi2) {
  const dvec3 gap = glm::max(dvec3(0.0), glm::max(lo1 - hi2, lo2 - hi1));
  return glm::length(gap);
}

double bruteSegmentDistance(const std::vector<RefTriangle>& tris, const dvec3& a, const dvec3& b) {
  double best = 1e30;
  const dvec3 lo = glm::min(a, b), hi = glm::max(a, b);
  for (const auto& t : tris) {
    if (boxGap(lo, hi, t.lower, t.upper) >= best) continue;
    best = std::min(best, segmentTriangle(a, b, t));
  }
  return best;
}

double brutePointDistance(const std::vector<RefTriangle>& tris, const dvec3& p) {
  double best = 1e30;
  for (const auto& t : tris) best = std::min(best, pointTriangle(p, t));
  return best;
}

// ---------------------------------------------------------------- random queries

struct Query {
  Capsule capsule;
  float maxClearance;
};

std::vector<Query> randomQueries(const TriangleMesh& mesh, unsigned seed, int count) {
  glm::vec3 lower(1e30f), upper(-1e30f);
  for (const auto& v : mesh.vertices) {
    lower = glm::min(lower, v);
    upper = glm::max(upper, v);
  }
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Query> out;
  for (int i = 0; i < count; ++i) {
    glm::vec3 a;
    for (int k = 0; k < 3; ++k) a[k] = lower[k] - 0.3f + (upper[k] - lower[k] + 0.6f) * unit(random);
    glm::vec3 direction(unit(random) - 0.5f, unit(random) - 0.5f, unit(random) - 0.5f);
    const float length = (i % 17 == 0) ? 0.0f : 1.2f * unit(random);  // some degenerate
    const glm::vec3 b = a + (glm::length(direction) > 1e-3f ? glm::normalize(direction) : glm::vec3(1, 0, 0)) * length;
    Query q;
    q.capsule = {a, b, 0.01f + 0.3f * unit(random)};
    q.maxClearance = 0.05f + 0.5f * unit(random);
    out.push_back(q);
  }
  return out;
}

void checkAgainstBruteForce(const TriangleMesh& mesh, unsigned seed, int count) {
  const CollisionWorld world(mesh);
  const auto tris = referenceTriangles(mesh);
  ASSERT_EQ(world.triangleCount(), mesh.triangles.size());
  int hits = 0, intersecting = 0, clearanceBelowMax = 0;
  for (const Query& q : randomQueries(mesh, seed, count)) {
    const dvec3 a(q.capsule.a), b(q.capsule.b);
    const double axisDistance = bruteSegmentDistance(tris, a, b);
    const float r = q.capsule.radius;

    // pointDistance from the first end.
    const double pointRef = brutePointDistance(tris, a);
    const float maxDistance = 1.0f;
    EXPECT_NEAR(world.pointDistance(q.capsule.a, maxDistance), std::min(pointRef, 1.0), 1e-4)
        << "point " << a.x << "," << a.y << "," << a.z;

    // segmentHits: skip the few cases within 1e-5 m of touching, where float and double
    // may honestly disagree.
    if (std::abs(axisDistance) > 1e-5 || axisDistance == 0.0) {
      const bool expected = axisDistance < 1e-5;
      hits += expected;
      EXPECT_EQ(world.segmentHits(q.capsule.a, q.capsule.b), expected)
          << "segment distance " << axisDistance;
    }

    // capsuleClearance to 1e-4.
    const double clearanceRef = std::min(axisDistance - r, double(q.maxClearance));
    clearanceBelowMax += clearanceRef < q.maxClearance;
    EXPECT_NEAR(world.capsuleClearance(q.capsule, q.maxClearance), clearanceRef, 1e-4)
        << "axis distance " << axisDistance << " radius " << r;

    // capsuleIntersects with and without tolerance (skip near-ties).
    for (const float tolerance : {0.0f, 0.01f}) {
      const double margin = axisDistance - (r - tolerance);
      if (std::abs(margin) < 1e-4) continue;
      const bool expected = margin < 0;
      intersecting += expected;
      EXPECT_EQ(world.capsuleIntersects(q.capsule, tolerance), expected)
          << "axis distance " << axisDistance << " radius " << r << " tolerance " << tolerance;
    }
  }
  // The query mix must exercise both answers, or the test proves little.
  EXPECT_GT(hits, count / 50);
  EXPECT_LT(hits, count - count / 50);
  EXPECT_GT(intersecting, count / 20);
  EXPECT_LT(intersecting, 2 * count - count / 20);
  EXPECT_GT(clearanceBelowMax, count / 20);
}

TEST(CollisionWorld, RoomWithPillarMatchesBruteForce) { checkAgainstBruteForce(roomWithPillar(), 1, 3000); }
TEST(CollisionWorld, TriangleSoupMatchesBruteForce) { checkAgainstBruteForce(triangleSoup(7, 800), 2, 2000); }
TEST(CollisionWorld, TerrainMatchesBruteForce) { checkAgainstBruteForce(terrain(24, 8.0f), 3, 3000); }

// ---------------------------------------------------------------- hand-made cases

TEST(CollisionWorld, SingleTriangleByHand) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  const CollisionWorld world(mesh);
  EXPECT_NEAR(world.pointDistance({0.2f, 0.2f, 0.5f}, 10), 0.5f, 1e-6);
  EXPECT_NEAR(world.pointDistance({-3, 0, 4}, 10), 5.0f, 1e-5);
  EXPECT_FLOAT_EQ(world.pointDistance({-3, 0, 4}, 2), 2.0f);
  EXPECT_TRUE(world.segmentHits({0.2f, 0.2f, -1}, {0.2f, 0.2f, 1}));
  EXPECT_FALSE(world.segmentHits({0.2f, 0.2f, 0.1f}, {0.2f, 0.2f, 1}));
  EXPECT_FALSE(world.segmentHits({2, 2, -1}, {2, 2, 1}));
  // A capsule piercing the middle: axis distance 0, clearance -radius.
  const Capsule piercing{{0.2f, 0.2f, -1}, {0.2f, 0.2f, 1}, 0.1f};
  EXPECT_NEAR(world.capsuleClearance(piercing, 1), -0.1f, 1e-6);
  EXPECT_TRUE(world.capsuleIntersects(piercing));
  // Parallel to the x edge (y = 0) at y = -0.5, z = 0: distance 0.5 to that edge.
  const Capsule beside{{0.2f, -0.5f, 0}, {0.8f, -0.5f, 0}, 0.2f};
  EXPECT_NEAR(world.capsuleClearance(beside, 1), 0.3f, 1e-6);
  EXPECT_FALSE(world.capsuleIntersects(beside));
  EXPECT_FALSE(world.capsuleIntersects(beside, 0.0f));
  const Capsule fat{beside.a, beside.b, 0.6f};
  EXPECT_TRUE(world.capsuleIntersects(fat));
  EXPECT_FALSE(world.capsuleIntersects(fat, 0.15f));  // penetrates 0.1 < tolerance 0.15
  // Above the face, axis parallel to it: distance is the height.
  const Capsule above{{0.1f, 0.1f, 0.4f}, {0.5f, 0.3f, 0.4f}, 0.25f};
  EXPECT_NEAR(world.capsuleClearance(above, 1), 0.15f, 1e-6);
  EXPECT_FLOAT_EQ(world.capsuleClearance(above, 0.1f), 0.1f);  // capped at maxClearance
  const Capsule capsules[] = {beside, above, fat};
  EXPECT_FALSE(world.anyCapsuleIntersects(capsules, 2));
  EXPECT_TRUE(world.anyCapsuleIntersects(capsules, 3));
  // Zero-length segment is a point: hits only on the surface.
  EXPECT_TRUE(world.segmentHits({0.3f, 0.3f, 0}, {0.3f, 0.3f, 0}));
  EXPECT_FALSE(world.segmentHits({0.3f, 0.3f, 0.01f}, {0.3f, 0.3f, 0.01f}));
}

TEST(CollisionWorld, DegenerateTriangleActsAsItsEdges) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // collinear
  mesh.triangles = {{0, 1, 2}};
  const CollisionWorld world(mesh);
  EXPECT_NEAR(world.pointDistance({1.5f, 0.3f, 0.4f}, 10), 0.5f, 1e-6);
  EXPECT_NEAR(world.capsuleClearance({{1, 1, -1}, {1, 1, 1}, 0.5f}, 2), 0.5f, 1e-6);
  EXPECT_TRUE(world.capsuleIntersects({{1, 0.3f, -1}, {1, 0.3f, 1}, 0.5f}));
}

TEST(CollisionWorld, InsideClosedCube) {
  TriangleMesh mesh;
  addBox(mesh, {0, 0, 0}, {1, 1, 1}, 1, false);  // 12 triangles, diagonals through face centres
  const CollisionWorld world(mesh);
  EXPECT_TRUE(world.insideClosed({0.5f, 0.5f, 0.5f}));  // +X ray meets the x=1 face's diagonal
  EXPECT_TRUE(world.insideClosed({0.1f, 0.9f, 0.2f}));
  EXPECT_TRUE(world.insideClosed({0.9f, 0.0001f, 0.9999f}));
  EXPECT_FALSE(world.insideClosed({-1.0f, 0.5f, 0.5f}));  // enters and leaves: 2 crossings
  EXPECT_FALSE(world.insideClosed({-1.0f, 0.25f, 0.25f}));
  EXPECT_FALSE(world.insideClosed({2.0f, 0.5f, 0.5f}));
  EXPECT_FALSE(world.insideClosed({0.5f, 1.5f, 0.5f}));
  // Random points against the obvious answer.
  std::mt19937 random(5);
  std::uniform_real_distribution<float> coordinate(-0.5f, 1.5f);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 p(coordinate(random), coordinate(random), coordinate(random));
    const bool expected = p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1 && p.z > 0 && p.z < 1;
    inside += expected;
    EXPECT_EQ(world.insideClosed(p), expected) << p.x << "," << p.y << "," << p.z;
  }
  EXPECT_GT(inside, 100);
  // Grid-aligned points whose +X rays run through the tessellated room's edges.
  const CollisionWorld room(roomWithPillar());
  for (float y : {0.75f, 1.5f, 2.25f})
    for (float z : {1.25f, 2.5f, 3.75f}) {
      EXPECT_TRUE(room.insideClosed({0.5f, y, z}));
      EXPECT_FALSE(room.insideClosed({-0.5f, y, z}));
    }
  EXPECT_FALSE(room.insideClosed({2.8f, 1.5f, 2.35f}));  // inside the pillar: two solids deep
}

// Two solids that share a face: the face is there twice, facing opposite ways, and a ray
// from either box crosses it twice (out of one, into the other). Counting the coincident
// hits as one crossing flipped the answer for every point whose ray met the shared face.
TEST(CollisionWorld, InsideTwoBoxesSharingAFace) {
  for (int cells : {1, 3}) {
    TriangleMesh mesh;
    addBox(mesh, {0, 0, 0}, {1, 1, 1}, cells, false);
    addBox(mesh, {1, 0, 0}, {2, 1, 1}, cells, false);   // shares x = 1 with the first
    addBox(mesh, {0, 1, 0}, {1, 1.5f, 1}, cells, false);  // shares y = 1: the +Y ray's case
    const CollisionWorld world(mesh);
    EXPECT_TRUE(world.insideClosed({0.5f, 0.5f, 0.5f})) << cells;  // its rays meet both shared faces
    EXPECT_TRUE(world.insideClosed({1.5f, 0.5f, 0.5f})) << cells;
    EXPECT_TRUE(world.insideClosed({0.5f, 1.25f, 0.5f})) << cells;
    EXPECT_FALSE(world.insideClosed({-0.5f, 0.5f, 0.5f})) << cells;  // in front of both boxes
    EXPECT_FALSE(world.insideClosed({0.5f, -0.5f, 0.5f})) << cells;
    EXPECT_FALSE(world.insideClosed({1.5f, 1.25f, 0.5f})) << cells;  // the empty corner
    std::mt19937 random(11);
    std::uniform_real_distribution<float> coordinate(-0.5f, 2.5f);
    int inside = 0;
    for (int i = 0; i < 3000; ++i) {
      const glm::vec3 p(coordinate(random), coordinate(random), coordinate(random));
      const bool inZ = p.z > 0 && p.z < 1;
      const bool expected = inZ && ((p.x > 0 && p.x < 2 && p.y > 0 && p.y < 1) ||
                                    (p.x > 0 && p.x < 1 && p.y > 1 && p.y < 1.5f));
      inside += expected;
      ASSERT_EQ(world.insideClosed(p), expected) << cells << ": " << p.x << "," << p.y << "," << p.z;
    }
    EXPECT_GT(inside, 200);
  }
}

// Merged vertices (as an STL reader makes them): the shared face's triangles use the same
// vertex indices in both boxes, and the answer must not change.
TEST(CollisionWorld, InsideTwoBoxesSharingAFaceWithMergedVertices) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0},
                   {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {0, 1, 1}, {1, 1, 1}, {2, 1, 1}};
  // Each box as its 8 corner indices (x, y, z bits), faces outward.
  auto box = [&](unsigned x0) {
    const auto at = [&](int i) { return unsigned((i & 1) + x0 + ((i & 2) ? 3 : 0) + ((i & 4) ? 6 : 0)); };
    const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                              {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces) mesh.triangles.push_back({at(f[0]), at(f[1]), at(f[2])});
  };
  box(0);
  box(1);
  const CollisionWorld world(mesh);
  EXPECT_TRUE(world.insideClosed({0.5f, 0.5f, 0.5f}));
  EXPECT_TRUE(world.insideClosed({0.25f, 0.75f, 0.3f}));
  EXPECT_TRUE(world.insideClosed({1.5f, 0.5f, 0.5f}));
  EXPECT_FALSE(world.insideClosed({-0.5f, 0.5f, 0.5f}));
  EXPECT_FALSE(world.insideClosed({2.5f, 0.5f, 0.5f}));
}

// Two boxes touching face to face (stacked courses of a stair, a block on the ground): a ray
// that meets the shared face crosses two coincident faces at one distance. The knee of the
// stairs2d motion stood 0.4 mm below such a face and a single ray called it inside.
TEST(CollisionWorld, InsideClosedBoxesTouchingFaceToFace) {
  TriangleMesh mesh;
  addBox(mesh, {0, 0, 0}, {4, 0.4f, 1}, 1, false);    // the lower course
  addBox(mesh, {1, 0.4f, 0}, {3, 0.8f, 1}, 1, false);  // the upper one, on top of it
  const CollisionWorld world(mesh);
  // Outside, left of both, 0.4 mm below the shared face: the +X ray enters the lower course
  // and leaves it through the shared face into the upper one.
  EXPECT_FALSE(world.insideClosed({-0.5f, 0.3996f, 0.5f}));
  EXPECT_FALSE(world.insideClosed({-0.5f, 0.4004f, 0.5f}));
  EXPECT_FALSE(world.insideClosed({0.5f, 0.6f, 0.5f}));  // above the lower course's open tread
  EXPECT_TRUE(world.insideClosed({0.5f, 0.3996f, 0.5f}));
  EXPECT_TRUE(world.insideClosed({2.0f, 0.3996f, 0.5f}));
  EXPECT_TRUE(world.insideClosed({2.0f, 0.4004f, 0.5f}));
  EXPECT_TRUE(world.insideClosed({2.0f, 0.6f, 0.5f}));
}

TEST(CollisionWorld, EmptyMeshHitsNothing) {
  const CollisionWorld world(TriangleMesh{});
  EXPECT_EQ(world.triangleCount(), 0u);
  EXPECT_FALSE(world.segmentHits({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(world.segmentHits({0, 0, 0}, {0, 0, 0}));
  EXPECT_FLOAT_EQ(world.pointDistance({0, 0, 0}, 3.0f), 3.0f);
  const Capsule capsule{{0, 0, 0}, {1, 0, 0}, 0.5f};
  EXPECT_FLOAT_EQ(world.capsuleClearance(capsule, 2.0f), 2.0f);
  EXPECT_FALSE(world.capsuleIntersects(capsule));
  EXPECT_FALSE(world.anyCapsuleIntersects(&capsule, 1));
  EXPECT_FALSE(world.insideClosed({0, 0, 0}));
}

TEST(CollisionWorld, BadInputThrowsInputError) {
  TriangleMesh outOfRange;
  outOfRange.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  outOfRange.triangles = {{0, 1, 3}};
  EXPECT_THROW(CollisionWorld{outOfRange}, InputError);
  TriangleMesh nonFinite = outOfRange;
  nonFinite.triangles = {{0, 1, 2}};
  nonFinite.vertices[1].y = std::nanf("");
  EXPECT_THROW(CollisionWorld{nonFinite}, InputError);
}

// ---------------------------------------------------------------- threads

struct Answers {
  std::vector<float> clearance, distance;
  std::vector<char> intersects, hits;
  bool operator==(const Answers& o) const {
    return clearance == o.clearance && distance == o.distance && intersects == o.intersects &&
           hits == o.hits;
  }
};

Answers answerAll(const CollisionWorld& world, const std::vector<Query>& queries) {
  Answers out;
  for (const Query& q : queries) {
    out.clearance.push_back(world.capsuleClearance(q.capsule, q.maxClearance));
    out.distance.push_back(world.pointDistance(q.capsule.b, 0.7f));
    out.intersects.push_back(world.capsuleIntersects(q.capsule, 0.005f));
    out.hits.push_back(world.segmentHits(q.capsule.a, q.capsule.b));
  }
  return out;
}

TEST(CollisionWorld, ConcurrentQueriesMatchSequential) {
  const TriangleMesh mesh = terrain(60, 8.0f);
  const CollisionWorld world(mesh);
  const auto queries = randomQueries(mesh, 11, 4000);
  const Answers sequential = answerAll(world, queries);
  constexpr int kThreads = 4;
  std::vector<Answers> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] { results[t] = answerAll(world, queries); });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_TRUE(results[t] == sequential) << "thread " << t;
}

}  // namespace
}  // namespace clamber
