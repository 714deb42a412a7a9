// humanoid kinematics: forward kinematics, re-rooting, limb IK with the swivel angle, feet
// flat on sloped holds, limits, limb coordinates and step bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"
#include "geometry/Error.h"
#include "geometry/Slice.h"
#include "src/character/Humanoid.h"
#include "tests/support/Meshes.h"

namespace clamber {
namespace {

std::unique_ptr<CharacterModel> humanoid() { return makeCharacter("humanoid", nullptr); }

Pose poseOf(const CharacterModel& c, const Config& q) {
  Pose pose;
  c.forwardKinematics(q, pose);
  return pose;
}

int joint(const CharacterModel& c, const char* name) {
  for (std::size_t i = 0; i < c.skeleton().joints.size(); ++i)
    if (c.skeleton().joints[i].name == name) return int(i);
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

int effectorJoint(const CharacterModel& c, int effector) { return c.skeleton().effectors[std::size_t(effector)].joint; }

// A random configuration within the joint limits, pelvis at `root`, any heading.
Config randomConfig(const CharacterModel& c, std::mt19937_64& random, const glm::dvec3& root) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Config q = c.standingPose(root, {1, 0, 0});
  for (int j = 0; j < c.dof(); ++j) {
    if (c.isRootTranslation(j)) continue;
    const double lo = std::max(c.lower(j), -7.0), hi = std::min(c.upper(j), 7.0);
    q[j] = lo + unit(random) * (hi - lo);
  }
  return q;
}

TEST(Humanoid, HasTheDegreesOfFreedomOfTheIssue) {
  auto c = humanoid();
  EXPECT_GE(c->dof(), 25);
  EXPECT_EQ(c->dof(), 31);
  const PlaneFrame plane{glm::dvec3(0.0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0)};
  EXPECT_THROW(makeCharacter("humanoid", &plane), InputError);  // a spatial character
  EXPECT_EQ(c->coordinateName(3), "yaw");
  EXPECT_EQ(c->coordinateName(22), "l_knee");
  EXPECT_EQ(c->coordinateName(30), "r_ankle_inversion");
  for (const SkeletonLink& link : c->skeleton().links) EXPECT_GT(link.radius, 0.0) << link.name;  // capsules
}

TEST(Humanoid, LinkLengthsHoldInEveryPosture) {
  auto c = humanoid();
  std::mt19937_64 random(7);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose pose = poseOf(*c, randomConfig(*c, random, {1, 1, -2}));
    for (const SkeletonLink& link : c->skeleton().links)
      EXPECT_NEAR(glm::length(pose[link.to] - pose[link.from]), link.length, 1e-9) << link.name;
  }
}

TEST(Humanoid, StandingPoseHasAdultProportionsAndFacesForward) {
  auto c = humanoid();
  const glm::dvec3 forward = glm::normalize(glm::dvec3(1, 0, 1));
  const Pose pose = poseOf(*c, c->standingPose({0, 0.92, 0}, forward));
  const Landmarks& l = c->landmarks();
  const double crown = pose[l.headTop].y + c->skeleton().links[2].radius;
  EXPECT_NEAR(crown, 1.75, 0.03);                          // 1.75 m tall with the head's capsule
  EXPECT_NEAR(pose[l.neck].y, 1.42, 0.02);                 // shoulder height
  for (int side = 0; side < 2; ++side) {
    const glm::dvec3 foot = pose[l.feet[side]];
    EXPECT_NEAR(foot.y, 0.0, 0.02);                        // soles on the ground
    EXPECT_LT(pose[l.hands[side]].y, 0.95);                // arms hang
    const glm::dvec3 toe = pose[joint(*c, side == 0 ? "l_toe" : "r_toe")];
    const glm::dvec3 ankle = pose[joint(*c, side == 0 ? "l_ankle" : "r_ankle")];
    EXPECT_GT(glm::dot(glm::normalize(toe - ankle), forward), 0.95);  // toes point the way it faces
    EXPECT_NEAR(toe.y, ankle.y, 0.01);                                // the foot is level
  }
  // Left is left: the left shoulder lies to the left of the facing direction.
  const glm::dvec3 left = glm::cross(glm::dvec3(0, 1, 0), forward);
  EXPECT_GT(glm::dot(pose[l.shoulders[0]] - pose[l.neck], left), 0.15);
  EXPECT_LT(glm::dot(pose[l.shoulders[1]] - pose[l.neck], left), -0.15);
  EXPECT_TRUE(c->withinLimits(c->standingPose({0, 0.92, 0}, forward)));
}

TEST(Humanoid, AnchorPlacesAFootExactlyAndFlat) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  q[4] = 0.1;    // leaning forward
  q[22] = 0.25;  // left knee bent (the shin leans forward; the ankle's range covers it)
  const Hold hold{{2.0, 0.5, 1.0}, glm::normalize(glm::dvec3(0.2, 1.0, 0.1))};
  c->anchorAtHold(q, kLeftFoot, hold);
  const Pose pose = poseOf(*c, q);
  EXPECT_LT(glm::length(pose[effectorJoint(*c, kLeftFoot)] - hold.point), 1e-9);
  const glm::dvec3 soleUp = glm::normalize(pose[joint(*c, "l_ankle")] - pose[joint(*c, "l_foot")]);
  EXPECT_GT(glm::dot(soleUp, hold.normal), 1.0 - 1e-9);
}

// Targets around each limb root; every accepted solution holds the target to 1e-6 m and
// keeps every coordinate within its limits; refusals leave q untouched.
TEST(Humanoid, ReachHoldsContactsToMicrometresWithinLimits) {
  auto c = humanoid();
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> offset(-0.7, 0.7);
  int solved[kEffectorCount] = {};
  for (int trial = 0; trial < 400; ++trial) {
    Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
    for (int effector = 0; effector < kEffectorCount; ++effector) {
      const glm::dvec3 root = poseOf(*c, q)[c->limbRootJoint(effector)];
      const glm::dvec3 target = root + glm::dvec3(offset(random), offset(random) - (isHand(effector) ? 0.0 : 0.4),
                                                  offset(random));
      const Hold hold{target, isHand(effector) ? glm::dvec3(0.0) : glm::dvec3(0, 1, 0)};
      Config attempt = q;
      if (!c->reachHold(attempt, effector, hold, nullptr)) {
        for (int j = 0; j < c->dof(); ++j) EXPECT_EQ(attempt[j], q[j]);
        continue;
      }
      ++solved[effector];
      EXPECT_TRUE(c->withinLimits(attempt));
      const Pose pose = poseOf(*c, attempt);
      EXPECT_LT(glm::length(pose[effectorJoint(*c, effector)] - target), 1e-6);
      // The limb's coordinates are the only ones that changed.
      const std::vector<int> limb = c->limbCoordinates(effector);
      for (int j = 0; j < c->dof(); ++j)
        if (std::find(limb.begin(), limb.end(), j) == limb.end()) {
          EXPECT_EQ(attempt[j], q[j]) << j;
        }
    }
  }
  for (int effector = 0; effector < kEffectorCount; ++effector)
    // A fair share of the box is reachable; fewer for feet, which must also lie flat on the
    // level ground within the ankle's 70 degrees of flexion.
    EXPECT_GT(solved[effector], isHand(effector) ? 60 : 20) << "effector " << effector;
}

TEST(Humanoid, ReachRefusesTargetsBeyondTheLimb) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  const glm::dvec3 hip = poseOf(*c, q)[c->limbRootJoint(kLeftFoot)];
  const double leg = c->limbLength(kLeftFoot);
  EXPECT_FALSE(c->reachHold(q, kLeftFoot, Hold{hip - glm::dvec3(0, leg + 0.01, 0), {0, 1, 0}}, nullptr));
  EXPECT_TRUE(c->reachHold(q, kLeftFoot, Hold{hip + glm::dvec3(0.1, -leg + 0.03, 0), {0, 1, 0}}, nullptr));
  const glm::dvec3 shoulder = poseOf(*c, q)[c->limbRootJoint(kRightHand)];
  EXPECT_FALSE(c->reach(q, kRightHand, shoulder + glm::dvec3(0.0, 0.0, c->limbLength(kRightHand) + 0.01)));
}

// The ankle takes the slope: on a ramp falling 15 degrees ahead and on a 10-degree cross
// slope the sole lies flat, the toes point the way the body faces and the knee forward.
TEST(Humanoid, FootLiesFlatOnASlopeAndTheKneePointsForward) {
  auto c = humanoid();
  const double downhill = 15.0 * 3.14159265358979 / 180.0, across = 10.0 * 3.14159265358979 / 180.0;
  for (double yaw : {0.0, 1.2, -2.5}) {
    const glm::dvec3 forward(std::cos(yaw), 0.0, -std::sin(yaw));
    const glm::dvec3 right = glm::cross(forward, glm::dvec3(0, 1, 0));
    const glm::dvec3 normals[] = {std::cos(downhill) * glm::dvec3(0, 1, 0) + std::sin(downhill) * forward,
                                  std::cos(across) * glm::dvec3(0, 1, 0) + std::sin(across) * right};
    for (const glm::dvec3& normal : normals) {
      Config q = c->standingPose({0, 0.92, 0}, forward);
      const glm::dvec3 hip = poseOf(*c, q)[c->limbRootJoint(kRightFoot)];
      const Hold hold{hip + 0.1 * forward + glm::dvec3(0, -0.86, 0), normal};
      ASSERT_TRUE(c->reachHold(q, kRightFoot, hold, nullptr)) << yaw;
      const Pose pose = poseOf(*c, q);
      const glm::dvec3 ankle = pose[joint(*c, "r_ankle")], toe = pose[joint(*c, "r_toe")];
      EXPECT_LT(glm::length(pose[effectorJoint(*c, kRightFoot)] - hold.point), 1e-6);
      EXPECT_GT(glm::dot(glm::normalize(ankle - pose[effectorJoint(*c, kRightFoot)]), normal), 1.0 - 1e-9);
      EXPECT_NEAR(glm::dot(toe - ankle, normal), 0.0, 1e-9);  // the toe line lies on the slope
      EXPECT_GT(glm::dot(glm::normalize(toe - ankle), forward), 0.9);
      // The knee lies in front of the hip-ankle line.
      const glm::dvec3 knee = pose[joint(*c, "r_knee")];
      const glm::dvec3 axis = glm::normalize(ankle - hip);
      const glm::dvec3 out = (knee - hip) - glm::dot(knee - hip, axis) * axis;
      EXPECT_GT(glm::dot(out, forward), 0.03);
    }
  }
}

// A foot in the air (no hold, as on a step's arc) is levelled as far as the ankle allows;
// the sole point still lands on the target and the toes stay above the sole's level.
TEST(Humanoid, FootInTheAirReachesItsTargetWithTheToesUp) {
  auto c = humanoid();
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> offset(-0.35, 0.35), lift(0.0, 0.3);
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
    const glm::dvec3 target(offset(random), lift(random), -0.09 + 0.3 * offset(random));
    if (!c->reach(q, kLeftFoot, target)) continue;
    ++solved;
    const Pose pose = poseOf(*c, q);
    const glm::dvec3 sole = pose[effectorJoint(*c, kLeftFoot)];
    EXPECT_LT(glm::length(sole - target), 1e-6);
    EXPECT_GE(pose[joint(*c, "l_toe")].y - sole.y, HumanoidDimensions{}.footRadius - 1e-9);
    EXPECT_TRUE(c->withinLimits(q));
  }
  EXPECT_GT(solved, 100);
}

// Swivel choice: a box where the preferred knee would be makes the IK turn the knee aside.
TEST(Humanoid, SwivelTurnsTheKneeAwayFromAnObstacle) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  // The left leg reaching a high step ahead: the knee comes far forward and up.
  const glm::dvec3 hip = poseOf(*c, q)[c->limbRootJoint(kLeftFoot)];
  const Hold step{hip + glm::dvec3(0.35, -0.55, 0.0), {0, 1, 0}};
  Config free = q;
  ASSERT_TRUE(c->reachHold(free, kLeftFoot, step, nullptr));
  const glm::dvec3 knee = poseOf(*c, free)[joint(*c, "l_knee")];
  const glm::vec3 k(knee);
  CollisionWorld world(testing::makeBox(k - glm::vec3(0.03f), k + glm::vec3(0.03f)));  // a thin post
  Config avoided = q;
  ASSERT_TRUE(c->reachHold(avoided, kLeftFoot, step, &world));
  const Pose pose = poseOf(*c, avoided);
  EXPECT_LT(glm::length(pose[effectorJoint(*c, kLeftFoot)] - step.point), 1e-6);
  EXPECT_GT(glm::length(pose[joint(*c, "l_knee")] - knee), 0.09);  // a different swivel
  EXPECT_TRUE(c->withinLimits(avoided));
  for (const char* link : {"l_thigh", "l_shin"}) {
    for (const SkeletonLink& l : c->skeleton().links)
      if (l.name == link) {
        EXPECT_FALSE(world.capsuleIntersects(linkCapsule(l, pose[l.from], pose[l.to], false, false)));
      }
  }
}

// reachHoldNear keeps the knee of the posture it is given (a leg moving a centimetre at a time
// must not flip between swivels), where reachHold takes the first valid swivel in preference.
TEST(Humanoid, ReachHoldNearKeepsTheGivenPosturesKnee) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  const glm::dvec3 hip = poseOf(*c, q)[c->limbRootJoint(kLeftFoot)];
  const Hold step{hip + glm::dvec3(0.35, -0.55, 0.0), {0, 1, 0}};
  Config preferred = q;
  ASSERT_TRUE(c->reachHold(preferred, kLeftFoot, step, nullptr));
  const glm::vec3 k(poseOf(*c, preferred)[joint(*c, "l_knee")]);
  CollisionWorld world(testing::makeBox(k - glm::vec3(0.03f), k + glm::vec3(0.03f)));
  Config aside = q;
  ASSERT_TRUE(c->reachHold(aside, kLeftFoot, step, &world));  // another swivel, round the post
  const glm::dvec3 asideKnee = poseOf(*c, aside)[joint(*c, "l_knee")];
  ASSERT_GT(glm::length(asideKnee - glm::dvec3(k)), 0.09);
  // Without the post the preferred swivel is valid again, but the nearest to `aside` is kept.
  Config near = q;
  ASSERT_TRUE(c->reachHoldNear(near, kLeftFoot, step, nullptr, aside));
  const Pose pose = poseOf(*c, near);
  EXPECT_LT(glm::length(pose[effectorJoint(*c, kLeftFoot)] - step.point), 1e-6);
  EXPECT_LT(glm::length(pose[joint(*c, "l_knee")] - asideKnee), 1e-6);
  EXPECT_TRUE(c->withinLimits(near));
}

// Hands oriented to their hold: the forearm comes from the hold's free side.
TEST(Humanoid, HandForearmComesFromTheFreeSideOfItsHold) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  const glm::dvec3 shoulder = poseOf(*c, q)[c->limbRootJoint(kLeftHand)];
  // A bar's underside above and ahead (normal down), a table top below (normal up), a wall
  // jug ahead (normal back towards the body).
  const Hold holds[] = {{shoulder + glm::dvec3(0.2, 0.45, 0.0), {0, -1, 0}},
                        {shoulder + glm::dvec3(0.35, -0.35, 0.0), {0, 1, 0}},
                        {shoulder + glm::dvec3(0.45, 0.1, -0.1), {-1, 0, 0}}};
  for (const Hold& hold : holds) {
    Config attempt = q;
    ASSERT_TRUE(c->reachHold(attempt, kLeftHand, hold, nullptr));
    const Pose pose = poseOf(*c, attempt);
    const glm::dvec3 hand = pose[effectorJoint(*c, kLeftHand)], elbow = pose[joint(*c, "l_elbow")];
    EXPECT_LT(glm::length(hand - hold.point), 1e-6);
    EXPECT_GE(glm::dot(elbow - hand, hold.normal), 0.0);
  }
}

// The random walk's step bound: one coordinate changed by its bound moves no joint more
// than the step length, in any posture and any heading (no gimbal lock to blow it up).
TEST(Humanoid, StepBoundsKeepEveryJointWithinTheStepLength) {
  auto c = humanoid();
  const double stepLength = HumanoidDimensions{}.stepLength;
  std::mt19937_64 random(3);
  double largest = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    Config q = randomConfig(*c, random, {0, 1, 0});
    const Pose before = poseOf(*c, q);
    for (int j = 0; j < c->dof(); ++j) {
      for (double sign : {-1.0, 1.0}) {
        Config moved = q;
        moved[j] += sign * c->stepBound(j);
        const Pose after = poseOf(*c, moved);
        for (int i = 0; i < before.size; ++i) {
          const double d = glm::length(after[i] - before[i]);
          largest = std::max(largest, d);
          EXPECT_LE(d, stepLength * (1.0 + 1e-9)) << c->coordinateName(j) << " joint " << i;
        }
      }
    }
  }
  EXPECT_GT(largest, 0.5 * stepLength);  // the bounds are not needlessly small
}

// Heading is one unbounded coordinate: turning on the spot several times is continuous.
TEST(Humanoid, TurningOnTheSpotIsContinuousPastAFullTurn) {
  auto c = humanoid();
  Config q = c->standingPose({0, 0.92, 0}, {1, 0, 0});
  q[4] = 1.5;  // leaning far forward, where Euler angles would lose a degree of freedom
  Pose previous = poseOf(*c, q);
  for (int step = 0; step < 2000; ++step) {
    q[3] += c->stepBound(3);
    const Pose pose = poseOf(*c, q);
    for (int i = 0; i < pose.size; ++i) EXPECT_LE(glm::length(pose[i] - previous[i]), 0.0201);
    previous = pose;
  }
  EXPECT_GT(q[3], 2 * 6.2832);
  EXPECT_TRUE(c->withinLimits(q));
}

TEST(Humanoid, ModePosturesStayWithinLimits) {
  auto c = humanoid();
  const Config q = c->standingPose({1, 0.92, 2}, {0, 0, 1});
  for (int mode = 0; mode < 4; ++mode) {
    const Config m = c->modePosture(mode, q);
    EXPECT_TRUE(c->withinLimits(m)) << mode;
    for (int j = 0; j < 4; ++j) EXPECT_EQ(m[j], q[j]);  // root position and heading unchanged
  }
  // Crawling: the back is level and the hands hang below the shoulders.
  const Pose crawl = poseOf(*c, c->modePosture(1, q));
  const Landmarks& l = c->landmarks();
  EXPECT_LT(std::fabs(crawl[l.neck].y - crawl[l.pelvis].y), 0.2);
  EXPECT_LT(crawl[l.hands[0]].y, crawl[l.shoulders[0]].y - 0.5);
}

}  // namespace
}  // namespace clamber
