#include "src/scene/Environment.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "fields/Clearance.h"
#include "geometry/Error.h"

namespace clamber {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::dvec3 closestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Outward normal at a hand-placed grasp: the mean normal of the triangles nearest to it
// (a corner of a ledge gets the bisector of its two faces), and the distance to them.
glm::dvec3 surfaceNormalNear(const TriangleMesh& mesh, const glm::dvec3& p, double& distance) {
  double best = std::numeric_limits<double>::infinity();
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 q = closestOnTriangle(p, mesh.vertices[t.x], mesh.vertices[t.y], mesh.vertices[t.z]);
    best = std::min(best, glm::length(p - q));
  }
  std::vector<glm::dvec3> faceNormals;  // distinct normals: a quad's two halves count once
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = mesh.vertices[t.x], b = mesh.vertices[t.y], c = mesh.vertices[t.z];
    if (glm::length(p - closestOnTriangle(p, a, b, c)) > best + 1e-4) continue;
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double area = glm::length(n);
    if (area < 1e-12) continue;
    const glm::dvec3 unit = n / area;
    bool known = false;
    for (const glm::dvec3& m : faceNormals) known = known || glm::dot(m, unit) > 0.999;
    if (!known) faceNormals.push_back(unit);
  }
  glm::dvec3 sum(0.0);
  for (const glm::dvec3& m : faceNormals) sum += m;
  distance = best;
  const double length = glm::length(sum);
  return length > 1e-9 ? sum / length : glm::dvec3(0, 1, 0);
}

}  // namespace

// How far the centre of mass stays from surfaces in the potential [m]: a torso's radius and
// as much again, so a climber's body hangs off the face and a crawler's back clears the roof.
constexpr double kBodyClearance = 0.22;

static std::string goalTooClose() { return "goal.root: closer than " + std::to_string(kBodyClearance) + " m to a surface"; }

void checkGoalRoom(const Environment& env) {
  const Scene& scene = env.scene;
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::vec3& v : env.mesh.vertices) {
    lo = glm::min(lo, glm::dvec3(v));
    hi = glm::max(hi, glm::dvec3(v));
  }
  const glm::dvec3 room(kStandingRoomMetres);
  if (glm::any(glm::lessThan(scene.goalRoot, lo - room)) || glm::any(glm::greaterThan(scene.goalRoot, hi + room)))
    throw InputError(scene.path, "goal.root: outside the environment's grid");
  const glm::vec3 goal(scene.goalRoot);
  if (env.collision->capsuleIntersects(Capsule{goal, goal, float(kBodyClearance)})) throw InputError(scene.path, goalTooClose());
}

std::unique_ptr<Environment> buildEnvironment(const Scene& scene, bool withField) {
  auto env = std::make_unique<Environment>();
  env->scene = scene;
  env->mesh = loadMesh(scene.meshPath, scene.meshFrame);
  env->solidsClosed = analyseMesh(env->mesh).closed();

  if (scene.space == Space::Planar) {
    env->section = sliceMesh(env->mesh, *scene.plane);
    if (env->section->polylines.empty())
      throw InputError(scene.path, "plane: the plane does not cut the mesh " + scene.meshPath);
    env->collision = std::make_unique<CollisionWorld>(extrudeSection(*env->section, 1.0));
  } else {
    env->collision = std::make_unique<CollisionWorld>(env->mesh);
  }

  // 3D: a root inside a solid is caught here, before any field is built (in 2D the
  // section's field and the start posture report it).
  if (scene.space == Space::Spatial && env->solidsClosed) {
    if (env->collision->insideClosed(glm::vec3(scene.startRoot)))
      throw InputError(scene.path, "start.root: inside a solid of the mesh " + scene.meshPath);
    if (env->collision->insideClosed(glm::vec3(scene.goalRoot)))
      throw InputError(scene.path, "goal.root: inside a solid of the mesh " + scene.meshPath);
  }

  if (scene.autoGrasps) {
    // From the surface (geometry/Grasps.h): in 2D from the plane's section, so every point
    // lies on the 2D world the planner sees.
    env->grasps = scene.plane ? extractSectionGrasps(*env->section, scene.graspParams, {scene.startRoot, scene.goalRoot})
                               : extractGrasps(env->mesh, scene.graspParams);
    if (env->grasps.empty()) throw InputError(scene.path, "grasps: \"auto\" found no usable grasp surface on the mesh");
  }
  for (std::size_t i = 0; i < scene.grasps.size(); ++i) {
    GraspPoint g = scene.grasps[i];
    const std::string element = "grasps[" + std::to_string(i) + "]";
    if (scene.plane) g.p -= scene.plane->signedDistance(g.p) * scene.plane->normal;
    double distance = 0.0;
    const glm::dvec3 surfaceNormal = surfaceNormalNear(env->mesh, g.p, distance);
    if (distance > 0.05)
      throw InputError(scene.path, element + ": not on a surface (" + std::to_string(distance) + " m from the mesh)");
    if (glm::length(g.n) < 0.5) g.n = surfaceNormal;
    if (scene.plane) {
      g.n -= glm::dot(g.n, scene.plane->normal) * scene.plane->normal;
      if (glm::length(g.n) < 1e-6) g.n = scene.plane->v;
      g.n = glm::normalize(g.n);
    }
    if (env->solidsClosed && env->collision->insideClosed(glm::vec3(g.p + 0.02 * g.n)))
      throw InputError(scene.path, element + ": inside a wall");
    env->grasps.push_back(g);
  }
  if (env->grasps.empty()) throw InputError(scene.path, "grasps: the scene has no grasp points");

  if (withField) {
    VoxelizeOptions options;
    options.frame.voxelSize = scene.planner.voxelSize;
    options.withSdf = false;  // the planner reads occupancy and the wavefront only
    if (scene.plane) {
      options.planar = true;
      options.frame.origin = scene.plane->origin;
      options.frame.axisU = scene.plane->u;
      options.frame.axisV = scene.plane->v;
      options.frame.axisW = scene.plane->normal;
    }
    // Room above the highest surface for a standing character.
    options.paddingCells = int(std::ceil(kStandingRoomMetres / scene.planner.voxelSize));
    VoxelField voxels;
    try {
      voxels = voxelize(env->mesh, options);
    } catch (const InputError& e) {
      throw InputError(scene.path, std::string("planner.voxel: ") + e.what());
    }
    const glm::ivec3 goalCell = voxels.frame.cellOf(scene.goalRoot);
    if (!voxels.occupancy.box.contains(goalCell))
      throw InputError(scene.path, "goal.root: outside the environment's grid");
    if (voxels.occupancy.at(goalCell))
      throw InputError(scene.path, "goal.root: inside an obstacle");
    // The centre of mass keeps a torso's width (kBodyClearance) off every surface.
    const DenseGrid<std::uint8_t> clearance =
        dilateOccupancy(voxels.occupancy, kBodyClearance / scene.planner.voxelSize);
    if (clearance.at(goalCell)) throw InputError(scene.path, goalTooClose());
    auto map = std::make_shared<DistanceMap>(computeWavefront(voxels.frame, clearance, goalCell));
    env->fieldVoxels = voxels.occupancy.values.size();
    env->fieldBuildSeconds = voxels.buildSeconds + map->buildSeconds;
    env->distance = map;
    env->potential = std::make_unique<Potential>(map);
  }
  return env;
}

}  // namespace clamber
