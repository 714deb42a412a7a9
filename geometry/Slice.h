#pragma once
// Planar sections of a mesh (CGAL Polygon_mesh_slicer), for 2D planning.
//
// A plane is given by a point and a normal. Plane coordinates (a, b) of a world point
// are measured along u and v, where v is the world up (+Y) projected onto the plane and
// u = v x normal; the world point of (a, b) is origin + a*u + b*v. A horizontal plane
// (normal within ~0.06 degrees of +-Y) has no up in it: there the normal is snapped to
// +-Y, u = +X and v = normal x u (seen from above: +X right, -Z up the page). In every
// case u x v = normal.

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/Mesh.h"

namespace clamber {

struct PlaneFrame {
  glm::dvec3 origin{0.0};
  glm::dvec3 normal{0.0, 0.0, 1.0};
  glm::dvec3 u{1.0, 0.0, 0.0};
  glm::dvec3 v{0.0, 1.0, 0.0};

  // Throws InputError when the origin or normal is non-finite or the normal is zero.
  static PlaneFrame fromPointNormal(const glm::dvec3& origin, const glm::dvec3& normal);
  // True when the normal is along up: v is then not "up" (2D planning needs a vertical plane).
  bool horizontal() const;
  glm::dvec2 toPlane(const glm::dvec3& world) const;   // orthogonal projection
  glm::dvec3 toWorld(const glm::dvec2& plane) const;
  double signedDistance(const glm::dvec3& world) const;  // along the normal
};

struct Polyline2 {
  bool closed = false;               // closed: last point joins the first (not repeated)
  std::vector<glm::dvec2> points;    // plane coordinates, metres
};

struct Section {
  PlaneFrame plane;
  std::vector<Polyline2> polylines;
  double totalLength() const;
};

// Cuts `mesh` with the plane. Closed polylines where the mesh is closed, open ones where
// it is not (terrains). An empty section is returned, not thrown, when the plane misses.
Section sliceMesh(const TriangleMesh& mesh, const PlaneFrame& plane);

// The section as a thin wall of triangles perpendicular to the plane, from
// -halfThickness to +halfThickness along the normal: the 2D world for CollisionWorld.
TriangleMesh extrudeSection(const Section& section, double halfThickness);

}  // namespace clamber
