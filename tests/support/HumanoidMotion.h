#pragma once
// A 3D motion of the humanoid made from its forward kinematics, for tests of verify and the
// BVH writer while no 3D planner exists: the humanoid stands with both feet on load grasps
// and moves its trunk, head and arms (optionally its pelvis too: it then turns on the spot
// and tilts, the feet following the pelvis, no longer holding their grasps exactly).
// Every frame's joints_world is forward kinematics of its q, so q and positions agree.

#include <cmath>
#include <memory>
#include <string>

#include <glm/vec3.hpp>

#include "src/character/Character.h"
#include "src/motion/Motion.h"

namespace clamber::testing {

struct HumanoidMotionOptions {
  glm::dvec3 root{0.0, 1.0, 0.0};  // pelvis at frame 0 [m]
  int frames = 90;
  bool movePelvis = false;         // yaw through 1.5 rad, pitch and roll by up to 0.2 rad
};

inline int coordinateIndex(const CharacterModel& character, const std::string& name) {
  for (int j = 0; j < character.dof(); ++j)
    if (character.coordinateName(j) == name) return j;
  return -1;
}

// Sets frame.q and joints_world from `q`.
inline void setConfiguration(const CharacterModel& character, const Config& q, MotionFrame& frame) {
  Pose pose;
  character.forwardKinematics(q, pose);
  frame.q.assign(q.values.begin(), q.values.begin() + q.size);
  frame.jointsWorld.assign(pose.joints.begin(), pose.joints.begin() + pose.size);
}

// The motion; `soleHeight` gets the height of the feet's sole points at frame 0 (where a
// floor's top belongs).
inline Motion humanoidMotion(const CharacterModel& character, const HumanoidMotionOptions& options,
                             double* soleHeight = nullptr) {
  Motion motion;
  motion.fps = 30.0;
  motion.skeleton = character.skeleton();
  const Config standing = character.standingPose(options.root, glm::dvec3(1, 0, 0));
  Pose pose;
  character.forwardKinematics(standing, pose);
  for (int effector : {kLeftFoot, kRightFoot}) {
    GraspPoint grasp;
    grasp.p = pose[motion.skeleton.effectors[std::size_t(effector)].joint];
    grasp.n = glm::dvec3(0, 1, 0);
    grasp.type = GraspType::Load;
    motion.grasps.push_back(grasp);
  }
  if (soleHeight) *soleHeight = motion.grasps[0].p.y;
  struct Swing {
    const char* coordinate;
    double amplitude;  // [rad]
  };
  const Swing trunk[] = {{"thoracic_twist", 0.4},  {"lumbar_flexion", 0.15},       {"lumbar_lateral", 0.1},
                         {"neck_rotation", 0.5},   {"neck_flexion", 0.2},          {"l_shoulder_flexion", 0.6},
                         {"r_shoulder_abduction", 0.5}, {"l_shoulder_rotation", 0.4}, {"l_elbow", 0.25},
                         {"r_elbow", 0.25}};  // elbows stay bent: 0.3 rad at rest
  const Swing pelvis[] = {{"pitch", 0.2}, {"roll", 0.1}};
  for (int f = 0; f < options.frames; ++f) {
    const double phase = std::sin(2.0 * 3.14159265358979 * f / options.frames);
    Config q = standing;
    for (const Swing& swing : trunk) q[coordinateIndex(character, swing.coordinate)] += swing.amplitude * phase;
    if (options.movePelvis) {
      for (const Swing& swing : pelvis) q[coordinateIndex(character, swing.coordinate)] += swing.amplitude * phase;
      q[coordinateIndex(character, "yaw")] += 1.5 * f / options.frames;
    }
    MotionFrame frame;
    frame.mode = Mode::Walk;
    setConfiguration(character, q, frame);
    frame.contacts = {{kLeftFoot, 0}, {kRightFoot, 1}};
    motion.frames.push_back(frame);
  }
  return motion;
}

}  // namespace clamber::testing
