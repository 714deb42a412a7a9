#pragma once
// Everything the planner and the verifier know about a scene's world, built once:
// the mesh, its collision world, the grasp points and (for planning) the wavefront field.
//
// For a 2D scene the world is the plane's section of the mesh: collision queries run
// against the extruded section, the field is one layer of cells in the plane, and grasps
// are projected onto the plane.

#include <memory>
#include <optional>
#include <vector>

#include "fields/Potential.h"
#include "fields/Voxelize.h"
#include "fields/Wavefront.h"
#include "geometry/Collision.h"
#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "geometry/Slice.h"
#include "src/scene/Scene.h"

namespace clamber {

struct Environment {
  Scene scene;
  TriangleMesh mesh;                         // internal frame
  std::optional<Section> section;            // 2D scenes
  std::unique_ptr<CollisionWorld> collision; // 2D: extruded section; 3D: the mesh
  bool solidsClosed = false;                 // inside tests are meaningful
  std::vector<GraspPoint> grasps;            // internal frame
  // Planning only (buildEnvironment(scene, true)):
  std::shared_ptr<const DistanceMap> distance;
  std::unique_ptr<Potential> potential;
  std::size_t fieldVoxels = 0;
  double fieldBuildSeconds = 0.0;
};

// Loads the mesh, cuts the section (2D), builds the collision world, places the grasps
// (from the scene's list or, for "auto", from the surface) and, when withField, the
// occupancy and wavefront distance to the goal. Throws InputError on bad scenes.
std::unique_ptr<Environment> buildEnvironment(const Scene& scene, bool withField);

// The goal checks buildEnvironment makes with the field, for a plan built without one,
// against the mesh itself: goal.root within the grid the field would have had (the mesh's
// bounds and kStandingRoomMetres around them) and at least kBodyClearance from every surface
// (which covers "inside an obstacle"). Throws InputError with the field's messages.
void checkGoalRoom(const Environment& env);

}  // namespace clamber
