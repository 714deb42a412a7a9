#pragma once
// Collision queries against one environment mesh, answered by Embree (one BVH).
//
// Every planner and verifier collision query goes through CollisionWorld. All query
// methods are const and thread-safe: any number of threads may query one world at once.
// Distances are in metres. For 2D planning the world is built from the extruded plane
// section (see Slice.h), and queries made in the plane measure against that section.

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Mesh.h"

namespace clamber {

// A link's collision shape: the segment a-b swept by a sphere of `radius`.
struct Capsule {
  glm::vec3 a{0.0f}, b{0.0f};
  float radius = 0.0f;
};

class CollisionWorld {
 public:
  explicit CollisionWorld(const TriangleMesh& mesh);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // True when the closed segment a-b crosses or touches a triangle.
  bool segmentHits(const glm::vec3& a, const glm::vec3& b) const;

  // Distance from p to the nearest surface point, or `maxDistance` when none is closer.
  float pointDistance(const glm::vec3& p, float maxDistance) const;

  // Distance from the capsule's axis segment to the surface minus its radius:
  // > 0 clear by that much, <= 0 touching or penetrating by -value. Values above
  // `maxClearance` are reported as `maxClearance` (the query stops looking further).
  float capsuleClearance(const Capsule& capsule, float maxClearance) const;

  // True when the capsule comes closer to the surface than radius - tolerance
  // (early exit; cheaper than capsuleClearance).
  bool capsuleIntersects(const Capsule& capsule, float tolerance = 0.0f) const;

  // True when any capsule intersects (early exit over the batch).
  bool anyCapsuleIntersects(const Capsule* capsules, std::size_t count, float tolerance = 0.0f) const;

  // True inside a closed solid: the parity of surface crossings along a ray from p, by a
  // majority of three rays (near +X, +Y, +Z). Hits at one place along a ray count once per
  // facing, so a ray through an edge between two triangles crosses once, and a face two
  // solids share (coincident triangles facing opposite ways) is crossed twice: a point in
  // either of two boxes that touch across a face is inside. Orientation-independent (an
  // inward-wound box's interior is inside too); where solids overlap, parity holds (a point
  // in two solids at once is outside). Meaningful only for closed meshes (or closed polygons
  // of a section).
  bool insideClosed(const glm::vec3& p) const;

  std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clamber
