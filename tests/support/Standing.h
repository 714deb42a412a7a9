#pragma once
// Whether the humanoid can stand with its pelvis at a point: used by tests/scenes3d_test.cpp on
// the bundled 3D scenes and by bench/standing_check.cpp on any scene (bench/corpus3d's).

#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "geometry/Collision.h"
#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/scene/Environment.h"

namespace clamber::testing {

using glm::dvec3;

// The surface point straight below `p` (within `depth` metres), by bisection on segment hits
// to 1 mm; false when there is none.
inline bool groundBelow(const CollisionWorld& world, const dvec3& p, double depth, dvec3& ground) {
  const glm::vec3 top(p + dvec3(0, 0.3, 0));
  double lo = 0.0, hi = depth + 0.3;  // hits within [0, hi] below `top`
  if (!world.segmentHits(top, top - glm::vec3(0, float(hi), 0))) return false;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (world.segmentHits(top, top - glm::vec3(0, float(mid), 0)) ? hi : lo) = mid;
  }
  ground = dvec3(top) - dvec3(0, hi, 0);
  return true;
}

// Why the humanoid cannot stand with its pelvis at `root` facing `forward`, or "" when it can:
// from its standing pose, each foot is put by the humanoid's own leg IK on the ground straight
// below its sole (a slope or a step under one foot is taken by the legs), and then every
// link's capsule (the feet trimmed where they rest, as in a planned frame) must be clear of
// the surface by more than -1 cm.
inline std::string standingProblem(const Environment& environment, const CharacterModel& humanoid, const dvec3& root,
                            const dvec3& forward) {
  Config q = humanoid.standingPose(root, forward);
  Pose pose;
  humanoid.forwardKinematics(q, pose);
  const Skeleton& skeleton = humanoid.skeleton();
  const CollisionWorld& world = *environment.collision;
  for (int foot : {kLeftFoot, kRightFoot}) {
    const std::string& name = skeleton.effectors[std::size_t(foot)].name;
    Hold hold;
    if (!groundBelow(world, pose[skeleton.effectors[std::size_t(foot)].joint], 0.3, hold.point))
      return name + " has no ground within 0.3 m below it";
    hold.normal = dvec3(0, 1, 0);
    if (!humanoid.reachHold(q, foot, hold, &world)) return name + " cannot reach the ground below it";
  }
  humanoid.forwardKinematics(q, pose);
  const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
  std::vector<Capsule> capsules;
  frameCapsules(skeleton, joints, {{kLeftFoot, 0}, {kRightFoot, 0}}, capsules);
  for (std::size_t l = 0; l < capsules.size(); ++l)
    if (world.capsuleClearance(capsules[l], 0.05f) < -0.01f) return skeleton.links[l].name + " is in a solid";
  return "";
}

}  // namespace clamber::testing
