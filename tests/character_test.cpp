// planar10 kinematics: forward kinematics, re-rooting, limb IK, limits and step bounds.
#include <gtest/gtest.h>

#include <random>

#include <glm/geometric.hpp>

#include "geometry/Slice.h"
#include "src/locomotion/Heuristics.h"
#include "src/character/Planar10.h"

namespace clamber {
namespace {

PlaneFrame zPlane() { return PlaneFrame{glm::dvec3(0.0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0)}; }

TEST(Planar10, LinkLengthsHoldInEveryPosture) {
  auto character = makePlanar10(zPlane(), 1.0);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Config q = character->standingPose({1, 1, 0}, {1, 0, 0});
    for (int j = 2; j < character->dof(); ++j)
      q[j] = character->lower(j) + unit(random) * (character->upper(j) - character->lower(j));
    Pose pose;
    character->forwardKinematics(q, pose);
    for (const SkeletonLink& link : character->skeleton().links) {
      EXPECT_NEAR(glm::length(pose[link.to] - pose[link.from]), link.length, 1e-9) << link.name;
      EXPECT_NEAR(pose[link.to].z, 0.0, 1e-12);
    }
  }
}

TEST(Planar10, StandingPoseHangsLimbsDown) {
  auto character = makePlanar10(zPlane(), 1.0);
  Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
  Pose pose;
  character->forwardKinematics(q, pose);
  const Landmarks& l = character->landmarks();
  EXPECT_GT(pose[l.headTop].y, pose[l.neck].y);
  EXPECT_GT(pose[l.neck].y, pose[l.pelvis].y);
  for (int side = 0; side < 2; ++side) {
    EXPECT_LT(pose[l.feet[side]].y, 0.1);  // legs reach the ground from 0.9 m
    EXPECT_LT(pose[l.hands[side]].y, pose[l.neck].y - 0.4);
  }
}

TEST(Planar10, AnchorPlacesEffectorExactly) {
  auto character = makePlanar10(zPlane(), 1.0);
  Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
  q[2] = 0.4;
  character->anchorAt(q, kLeftFoot, glm::dvec3(3.0, 0.5, 0.0));
  Pose pose;
  character->forwardKinematics(q, pose);
  EXPECT_NEAR(glm::length(pose[character->skeleton().effectors[kLeftFoot].joint] - glm::dvec3(3.0, 0.5, 0.0)), 0.0, 1e-9);
}

TEST(Planar10, ReachHoldsContactsToMicrometres) {
  auto character = makePlanar10(zPlane(), 1.0);
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> offset(-0.6, 0.6);
  int solved = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
    for (int effector = 0; effector < kEffectorCount; ++effector) {
      Pose pose;
      character->forwardKinematics(q, pose);
      const glm::dvec3 root = pose[character->limbRootJoint(effector)];
      const glm::dvec3 target = root + glm::dvec3(offset(random), offset(random) - 0.3, 0.0);
      Config attempt = q;
      if (!character->reach(attempt, effector, target)) {
        // Refusals leave q untouched.
        for (int j = 0; j < character->dof(); ++j) EXPECT_EQ(attempt[j], q[j]);
        continue;
      }
      ++solved;
      EXPECT_TRUE(character->withinLimits(attempt));
      character->forwardKinematics(attempt, pose);
      const int joint = character->skeleton().effectors[std::size_t(effector)].joint;
      EXPECT_LT(glm::length(pose[joint] - target), 1e-6);
    }
  }
  EXPECT_GT(solved, 400);  // most targets within the limb's annulus are reachable
}

// reach's bend pre-test (the law of cosines against the elbow's or knee's limit) may only
// refuse what the exact test refuses: every limb posture within the limits, bends up to the
// limit included, is found again from its own limb end.
TEST(Planar10, ReachFindsEveryPostureWithinTheLimits) {
  auto character = makePlanar10(zPlane(), 1.0);
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int tried = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
    for (int j = 2; j < character->dof(); ++j)  // lean and joints; the bend near its limit every fourth trial
      q[j] = character->lower(j) + (character->upper(j) - character->lower(j)) * (trial % 4 == 0 && j % 2 == 1 && j > 3 ? 0.999 : unit(random));
    Pose pose;
    character->forwardKinematics(q, pose);
    for (int effector = 0; effector < kEffectorCount; ++effector) {
      const int joint = character->skeleton().effectors[std::size_t(effector)].joint;
      const double length = character->limbLength(effector);
      const double distance = glm::length(pose[joint] - pose[character->limbRootJoint(effector)]);
      if (distance > length - 1e-6) continue;  // a straight limb: the annulus' edge
      ++tried;
      Config attempt = q;
      const std::vector<int> limb = character->limbCoordinates(effector);
      for (int j : limb) attempt[j] = 0.5 * (character->lower(j) + character->upper(j));
      ASSERT_TRUE(character->reach(attempt, effector, pose[joint])) << "trial " << trial << " effector " << effector;
      for (int j : limb) EXPECT_NEAR(attempt[j], q[j], 1e-7);
    }
  }
  EXPECT_GT(tried, 7000);
}

TEST(Planar10, ReachRefusesTargetsBeyondTheLimb) {
  auto character = makePlanar10(zPlane(), 1.0);
  Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
  EXPECT_FALSE(character->reach(q, kLeftFoot, glm::dvec3(0.0, 0.9 - 0.95, 0.0)));  // leg is 0.94 m
  EXPECT_TRUE(character->reach(q, kLeftFoot, glm::dvec3(0.1, 0.9 - 0.9, 0.0)));
}

TEST(Planar10, KneesBendForwardElbowsBack) {
  auto character = makePlanar10(zPlane(), 1.0);
  Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
  ASSERT_TRUE(character->reach(q, kLeftFoot, glm::dvec3(0.0, 0.2, 0.0)));
  Pose pose;
  character->forwardKinematics(q, pose);
  EXPECT_GT(pose[character->landmarks().knees[0]].x, 0.05);  // knee in front of the hip-foot line
}

TEST(Planar10, FacingBackwardsMirrorsTheBody) {
  auto forward = makePlanar10(zPlane(), 1.0), backward = makePlanar10(zPlane(), -1.0);
  Config q = forward->standingPose({0, 0.9, 0}, {1, 0, 0});
  q[2] = 0.6;  // lean forward
  Pose a, b;
  forward->forwardKinematics(q, a);
  backward->forwardKinematics(backward->standingPose({0, 0.9, 0}, {-1, 0, 0}), b);
  backward->forwardKinematics(q, b);
  for (int j = 0; j < a.size; ++j) {
    EXPECT_NEAR(a[j].x, -b[j].x, 1e-9);
    EXPECT_NEAR(a[j].y, b[j].y, 1e-9);
  }
}

TEST(Planar10, StepBoundsKeepEveryPointWithinTheStepLength) {
  auto character = makePlanar10(zPlane(), 1.0);
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double stepLength = Planar10Dimensions{}.stepLength;
  for (int trial = 0; trial < 300; ++trial) {
    Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
    for (int j = 2; j < character->dof(); ++j) q[j] = 0.5 * (character->lower(j) + character->upper(j));
    for (int j = 0; j < character->dof(); ++j) {
      Config moved = q;
      moved[j] += character->stepBound(j) * unit(random);
      Pose a, b;
      character->forwardKinematics(q, a);
      character->forwardKinematics(moved, b);
      for (int k = 0; k < a.size; ++k) EXPECT_LE(glm::length(a[k] - b[k]), stepLength + 1e-9) << j;
    }
  }
}

TEST(Planar10, HingeLimitsMatchCoordinates) {
  auto character = makePlanar10(zPlane(), 1.0);
  Config q = character->standingPose({0, 0.9, 0}, {1, 0, 0});
  q[5] = 1.2;   // l_elbow
  q[9] = 0.8;   // l_knee
  q[4] = 2.5;   // l_shoulder (arm overhead)
  Pose pose;
  character->forwardKinematics(q, pose);
  const Skeleton& s = character->skeleton();
  for (const HingeLimit& limit : s.limits) {
    const SkeletonLink& parent = s.links[std::size_t(limit.parentLink)];
    const SkeletonLink& child = s.links[std::size_t(limit.childLink)];
    const double angle = hingeAngle(limit, pose[parent.to] - pose[parent.from], pose[child.to] - pose[child.from]);
    EXPECT_GE(angle, limit.min) << limit.name;
    EXPECT_LE(angle, limit.max) << limit.name;
    if (limit.name == "l_elbow") {
      EXPECT_NEAR(angle, 1.2, 1e-9);
    }
    if (limit.name == "l_knee") {
      EXPECT_NEAR(angle, -0.8, 1e-9);
    }
    if (limit.name == "l_shoulder") {
      EXPECT_NEAR(angle, 2.5, 1e-9);
    }
  }
}

}  // namespace
}  // namespace clamber
