#pragma once
// Grasp points (paper 3): points of the environment a hand or foot may hold or stand on.
//   load    - load-bearing: a foothold (standing surface)
//   pendent - a handhold to hang from (bar, ledge edge, jug)
//   hybrid  - either
// Positions and normals are in the internal frame (metres, +Y up).
//
// extractGrasps / extractSectionGrasps find them automatically from surface geometry
// (docs/grasps.md): footholds on a lattice over up-facing surfaces with room for a foot
// and free space above (friction holds on slopes within the friction cone), handholds along
// convex roughly horizontal edges, rounded or chamfered rims and thin bars, hybrids on the
// top edges of ledges and jugs a toe fits on, and lips to hang from: the edge where a
// slab's underside meets its side, with room below for a hanging body.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Mesh.h"
#include "geometry/Slice.h"

namespace clamber {

enum class GraspType { Load, Pendent, Hybrid };

const char* graspTypeName(GraspType type);            // "load", "pendent", "hybrid"
bool parseGraspType(const std::string& name, GraspType& out);  // false on unknown names

struct GraspPoint {
  glm::dvec3 p{0.0};            // on the surface
  glm::dvec3 n{0.0, 1.0, 0.0};  // outward surface normal, unit
  GraspType type = GraspType::Load;
  double score = 1.0;           // [0, 1], higher is a better hold
  int face = -1;                // source triangle index, -1 when typed by hand or from a section
  int polyline = -1;            // section grasps: index into Section::polylines; else -1
};

// Tunables of grasp extraction. Defaults are for a 1.75 m human, in metres and degrees.
// extractGrasps / extractSectionGrasps throw InputError when a field is outside its range.
struct GraspParams {
  // Load-bearing surface: outward normal within this angle of up.   [deg] (0, 90)
  double slopeLimitDeg = 35;
  // Friction holds (2D and 3D). Surfaces steeper than slopeLimitDeg whose normal is still
  // within this angle of up (a friction cone about the push against gravity, mu = tan 60 =
  // 1.7: rock, rough ground) get load points too, for hands and feet pressing on a slope
  // (scrambling: docs/locomotion.md); no one stands on them with the feet alone. Equal to
  // slopeLimitDeg: none.  [deg] [slopeLimitDeg, 90)
  double frictionConeDeg = 60;
  // A face is inside the cone when its normal's up component is at least cos(frictionConeDeg)
  // less this: a face at exactly the cone's angle (a 60 degree terrain, tan 60 = 1.732 per
  // metre) has a normal a few 1e-5 either side of cos 60 once its vertices are rounded to
  // float, and counted by chance. 5e-4 of the cosine is 0.03 degrees at 60.
  static constexpr double kConeCosineTolerance = 5e-4;
  // Sample spacing on surfaces (a world-aligned lattice) and along edges.  [m] > 0
  double spacing = 0.2;
  // Flat room a foot needs: a footLength x footWidth rectangle, centred on the point, in
  // one of four orientations (0, 45, 90, 135 deg about up), on the same surface.  [m] > 0
  double footLength = 0.25, footWidth = 0.10;
  // Flat room a toe needs: a holdable edge becomes hybrid when a footWidth-wide strip this
  // deep (from the edge, inward across its upper face) is free, so a jug shallower than a
  // whole foot is still a foothold (a climber stands on it with the front of the foot).
  // Load points still need the whole foot.  [m] (0, footLength]
  double toeLength = 0.10;
  // "The same surface": footprint samples lie within this height of the tangent plane
  // at the point (a stair riser is a different surface).  [m] > 0
  double footHeightTolerance = 0.05;
  // Room tests run this far above the surface, so they do not touch it.  [m] > 0
  double footLift = 0.03;
  // Free space needed above a foothold: no surface within this height. 0.8 m lets a
  // crawling figure (highest point about 0.75 m) use a 1 m tunnel.  [m] > footLift
  double freeHeight = 0.8;
  // Hand size: probes at handWidth/2 off each face of an edge must be free.  [m] > 0
  double handWidth = 0.09;
  // An edge is holdable when its faces' normals differ by more than this, and it is
  // convex (bulges outward).  [deg] (0, 180)
  double edgeAngleDeg = 60;
  // Rounded rims: a blunt convex vertex (2D) or edge (3D, walked across in the plane normal
  // to it) is judged over this much arc, the total turn of the surface across it against
  // edgeAngleDeg, so a rounded or chamfered rim (many blunt facets) holds like a sharp one.
  // About a hand's contact width.  [m] (0, 0.5]
  double rimWidth = 0.10;
  // Edges and bars count as roughly horizontal while |direction.y| is below this.  [0, 1]
  double edgeMaxRise = 0.5;
  // A closed part thinner than this across its long axis is a bar (held around).  [m] > 0
  double barMaxThickness = 0.08;
  // ... and at least this long.  [m] >= 0
  double barMinLength = 0.18;
  // Lips (a slab's edge hooked from below, for hanging): free space this deep below the
  // lip, out from its side, for a hanging body (arms, trunk and bent legs).  [m] > 0
  double lipHangRoom = 1.3;
  // Points closer than mergeFraction * spacing are merged, keeping the better type
  // (hybrid, then pendent, then load) and then the higher score. Just under 1/2, so that
  // lattice points half a spacing from an edge survive.  (0, 1]
  double mergeFraction = 0.45;
};

// Grasp points of a mesh (internal frame), in a deterministic order that does not depend
// on vertex numbering: load points by triangle, then edge and bar points by face and
// position, then lip points (pendent, a slab's underside edge; none closer than the merge
// radius to an earlier point). Single-threaded; about 1.2 s for 1M triangles (docs/grasps.md).
// Throws InputError for non-finite vertices, out-of-range indices, bad params, or a
// spacing so small that more than 5e7 samples would be made.
// `face` is the triangle the point lies on (for an edge point: the upper of its two faces).
// A mesh with no usable surface gives an empty vector, not an error.
std::vector<GraspPoint> extractGrasps(const TriangleMesh& mesh, const GraspParams& params = {});

// 2D: grasps on a plane section, returned in the internal world frame (points on the
// plane, normals in the plane): footholds on upward-facing segments with footLength of
// walkable length, pendent points at holdable convex corners (hybrid when the upper
// adjacent segment is walkable for toeLength beside the corner) and at the lowest point of
// thin closed polygons (bar cross-sections). `face` is -1; `polyline` names the polyline
// the point lies on. `freePoints` (world points known to be in free space: a scene's start and
// goal roots) orient open segments by the side they reach (geometry/Orientation.h).
std::vector<GraspPoint> extractSectionGrasps(const Section& section, const GraspParams& params = {},
                                             const std::vector<glm::dvec3>& freePoints = {});

}  // namespace clamber
