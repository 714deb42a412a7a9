#pragma once
// A hand-made 3D motion for tests of the 3D outputs (verify, preview, report) while no 3D
// planner exists: an 11-joint stick figure walks a straight line on a horizontal floor.
//
// Joints: pelvis (root), neck, head, l/r knee, l/r foot, l/r elbow, l/r hand. Legs are two
// 0.55 m links from the pelvis (the knee placed by two-link IK, bending forward); arms hang
// rigidly from the neck. The pelvis stays `pelvisHeight` above the floor and advances 0.3 m
// per step of 24 frames; the swinging foot lifts at most 0.12 m and lands 0.15 m ahead of the
// pelvis, where a new load grasp is made. The stance foot holds its grasp exactly (no drift)
// unless `skatePerFrame` slides it. The walk ends with a closing step, feet side by side.

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "src/motion/Motion.h"

namespace clamber::testing {

struct Walk3dOptions {
  glm::dvec3 start{0.0, 0.95, 0.0};      // pelvis at frame 0 [m]
  glm::dvec3 direction{1.0, 0.0, 0.0};   // horizontal walking direction (normalised here)
  int steps = 6;                         // full steps before the closing step
  double pelvisHeight = 0.95;            // above the floor [m]
  double skatePerFrame = 0.0;            // stance foot slides this far forward per frame [m]
  bool kneeBackward = false;             // bend the knees the wrong way (a limit violation)
};

namespace walker3d {
constexpr double kThigh = 0.55, kShin = 0.55, kSpine = 0.5, kHead = 0.25;
constexpr double kHipHalfWidth = 0.1, kShoulderHalfWidth = 0.2, kUpperArmDrop = 0.3, kForearm = 0.3;
constexpr double kStep = 0.3, kLead = 0.15, kLift = 0.12;
constexpr int kFramesPerStep = 24;
enum Joint { kPelvis, kNeck, kHeadTop, kLeftKnee, kLeftFoot, kRightKnee, kRightFoot, kLeftElbow, kLeftHand,
             kRightElbow, kRightHand, kJointCount };
}  // namespace walker3d

inline Skeleton walker3dSkeleton(const glm::dvec3& kneeAxis) {
  using namespace walker3d;
  Skeleton s;
  s.joints = {{"pelvis", -1}, {"neck", 0},    {"head", 1},     {"l_knee", 0}, {"l_foot", 3}, {"r_knee", 0},
              {"r_foot", 5},  {"l_elbow", 1}, {"l_hand", 7},   {"r_elbow", 1}, {"r_hand", 9}};
  const double upperArm = std::sqrt(kUpperArmDrop * kUpperArmDrop + kShoulderHalfWidth * kShoulderHalfWidth);
  auto link = [](const char* name, int from, int to, double length, double radius) {
    SkeletonLink l;
    l.name = name;
    l.from = from;
    l.to = to;
    l.length = length;
    l.radius = radius;
    return l;
  };
  s.links = {link("spine", 0, 1, kSpine, 0.12),      link("head", 1, 2, kHead, 0.09),
             link("l_thigh", 0, 3, kThigh, 0.06),    link("l_shin", 3, 4, kShin, 0.04),
             link("r_thigh", 0, 5, kThigh, 0.06),    link("r_shin", 5, 6, kShin, 0.04),
             link("l_upper_arm", 1, 7, upperArm, 0.04), link("l_forearm", 7, 8, kForearm, 0.035),
             link("r_upper_arm", 1, 9, upperArm, 0.04), link("r_forearm", 9, 10, kForearm, 0.035)};
  s.effectors = {{"l_foot", kLeftFoot, 3}, {"r_foot", kRightFoot, 5}, {"l_hand", kLeftHand, 7},
                 {"r_hand", kRightHand, 9}};
  // Knees bend forward only: the shin turns backwards from the thigh about the walk's right.
  s.limits = {{"l_knee", 2, 3, kneeAxis, 0.0, -2.6, 0.0}, {"r_knee", 4, 5, kneeAxis, 0.0, -2.6, 0.0}};
  return s;
}

inline Motion walker3dMotion(const Walk3dOptions& options = {}) {
  using namespace walker3d;
  using glm::dvec3;
  const dvec3 up(0.0, 1.0, 0.0);
  const dvec3 forward = glm::normalize(dvec3(options.direction.x, 0.0, options.direction.z));
  const dvec3 right = glm::cross(forward, up);
  const double floorY = options.start.y - options.pelvisHeight;

  Motion motion;
  motion.fps = 30.0;
  motion.skeleton = walker3dSkeleton(right);

  // Distances along `forward` from the start: the pelvis and each foot (0 left, 1 right).
  double feet[2] = {0.0, 0.0};
  int grasp[2] = {0, 1};
  auto footPoint = [&](int side, double along, double lift) {
    return dvec3(options.start.x, floorY, options.start.z) + along * forward +
           (side == 0 ? -kHipHalfWidth : kHipHalfWidth) * right + lift * up;
  };
  for (int side = 0; side < 2; ++side)
    motion.grasps.push_back({footPoint(side, 0.0, 0.0), up, GraspType::Load, 1.0, -1});

  auto knee = [&](const dvec3& hip, const dvec3& foot, double thigh) {
    const dvec3 d = foot - hip;
    const double length = glm::length(d);
    const dvec3 axis = d / length;
    dvec3 bend = forward - glm::dot(forward, axis) * axis;
    bend = glm::normalize(options.kneeBackward ? -bend : bend);
    const double along = 0.5 * length;  // equal links
    return hip + along * axis + std::sqrt(std::max(0.0, thigh * thigh - along * along)) * bend;
  };
  auto frameAt = [&](double pelvisAlong, const dvec3 footPositions[2], bool holds[2]) {
    MotionFrame frame;
    frame.mode = Mode::Walk;
    const dvec3 pelvis = options.start + pelvisAlong * forward;
    const dvec3 neck = pelvis + kSpine * up;
    std::vector<dvec3>& j = frame.jointsWorld;
    j.resize(kJointCount);
    j[kPelvis] = pelvis;
    j[kNeck] = neck;
    j[kHeadTop] = neck + kHead * up;
    j[kLeftFoot] = footPositions[0];
    j[kRightFoot] = footPositions[1];
    j[kLeftKnee] = knee(pelvis, footPositions[0], kThigh);
    j[kRightKnee] = knee(pelvis, footPositions[1], kThigh);
    j[kLeftElbow] = neck - kUpperArmDrop * up - kShoulderHalfWidth * right;
    j[kRightElbow] = neck - kUpperArmDrop * up + kShoulderHalfWidth * right;
    j[kLeftHand] = j[kLeftElbow] - kForearm * up;
    j[kRightHand] = j[kRightElbow] - kForearm * up;
    frame.q = {pelvis.x, pelvis.y, pelvis.z};
    for (int side = 0; side < 2; ++side)
      if (holds[side]) frame.contacts.push_back({side, grasp[side]});
    return frame;
  };

  dvec3 placed[2] = {footPoint(0, 0.0, 0.0), footPoint(1, 0.0, 0.0)};
  bool holds[2] = {true, true};
  double pelvis = 0.0;
  motion.frames.push_back(frameAt(pelvis, placed, holds));
  // Steps alternate right, left, ...; the last one closes the feet side by side.
  for (int step = 0; step <= options.steps; ++step) {
    const bool closing = step == options.steps;
    const int swing = step % 2 == 0 ? 1 : 0, stance = 1 - swing;
    const double pelvisFrom = pelvis, pelvisTo = pelvis + (closing ? kLead : kStep);
    const double footFrom = feet[swing], footTo = closing ? feet[stance] : pelvisTo + kLead;
    for (int i = 1; i <= kFramesPerStep; ++i) {
      const double t = double(i) / kFramesPerStep;
      pelvis = pelvisFrom + t * (pelvisTo - pelvisFrom);
      feet[stance] += options.skatePerFrame;
      placed[stance] = footPoint(stance, feet[stance], 0.0);
      const bool landed = i == kFramesPerStep;
      const double lift = landed ? 0.0 : kLift * std::sqrt(std::sin(M_PI * t));
      placed[swing] = footPoint(swing, footFrom + t * (footTo - footFrom), lift);
      holds[swing] = landed;
      if (landed) {
        feet[swing] = footTo;
        grasp[swing] = int(motion.grasps.size());
        motion.grasps.push_back({placed[swing], up, GraspType::Load, 1.0, -1});
      }
      motion.frames.push_back(frameAt(pelvis, placed, holds));
    }
  }
  return motion;
}

}  // namespace clamber::testing
