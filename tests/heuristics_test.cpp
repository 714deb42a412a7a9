// Posture heuristics (paper Table 1) on hand-made planar10 poses.
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/Slice.h"
#include "src/locomotion/Heuristics.h"
#include "src/locomotion/Locomotion.h"
#include "src/character/Humanoid.h"
#include "src/character/Planar10.h"

namespace clamber {
namespace {

// planar10 in the x-y plane, standing at x = 0 facing +x. Built in a function rather than in a
// default member initialiser: GCC 12 warned about a dangling temporary there (-Wdangling-pointer).
std::unique_ptr<CharacterModel> planarCharacter() {
  const PlaneFrame plane{glm::dvec3(0.0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0)};
  return makePlanar10(plane, 1.0);
}

struct Posed {
  std::unique_ptr<CharacterModel> character = planarCharacter();
  Config q = character->standingPose(glm::dvec3(0, 0.9, 0), glm::dvec3(1, 0, 0));
  Pose pose;
  PostureInput input(const std::vector<glm::dvec3>& supports = {}) {
    character->forwardKinematics(q, pose);
    PostureInput in;
    in.pose = &pose;
    in.centreOfMass = character->centreOfMass(pose);
    in.landmarks = &character->landmarks();
    in.supports = supports;
    in.contactCount = int(supports.size());
    return in;
  }
};

TEST(Heuristics, EveryValueIsAtLeastOne) {
  Posed p;
  const HeuristicWeights w;
  for (double lean : {-1.0, 0.0, 0.5, 1.5}) {
    p.q[2] = lean;
    const PostureInput in = p.input({{0.0, 0.0, 0.0}});
    for (double v : {balance(in, w), uprightSpine(in, w), limbCounter(in, w), comfyLimbs(in, w), headUp(in, w),
                     handDown(in, w), kneesDown(in, w)})
      EXPECT_GE(v, 1.0);
  }
}

TEST(Heuristics, UprightStanceBeatsALean) {
  Posed upright, leaning;
  leaning.q[2] = 0.8;
  const std::vector<glm::dvec3> feet = {{-0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}};
  const PostureInput a = upright.input(feet), b = leaning.input(feet);
  EXPECT_LT(uprightSpine(a, {}), uprightSpine(b, {}));
  EXPECT_LT(discomfort(Mode::Walk, a), discomfort(Mode::Walk, b));
  EXPECT_NEAR(uprightSpine(a, {}), 1.0 + std::pow(0.05 / 0.35, 2), 1e-9);  // standingPose leans 0.05 rad
}

// walkingPelvis by hand: tilt and yaw beyond their free angles cost 1 + (excess / scale)^2.
TEST(Heuristics, WalkingPelvisUprightAndFacingTheWayAhead) {
  const std::unique_ptr<CharacterModel> humanoid = makeHumanoid();
  const HeuristicWeights w;
  auto value = [&](double yaw, double pitch, double roll) {
    Config q = humanoid->standingPose({0, 0.95, 0}, {1, 0, 0});
    q[3] = yaw;
    q[4] = pitch;
    q[5] = roll;
    Pose pose;
    humanoid->forwardKinematics(q, pose);
    PostureInput in;
    in.pose = &pose;
    in.travel = glm::dvec3(1, 0, 0);
    return walkingPelvis(in, w);
  };
  EXPECT_NEAR(value(0.0, 0.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(value(0.2, 0.1, -0.1), 1.0, 1e-12);                 // within the free angles
  EXPECT_NEAR(value(0.75, 0.0, 0.0), 1.0 + std::pow(0.5 / 0.25, 2), 1e-9);   // turned 0.75 rad off
  EXPECT_NEAR(value(-0.75, 0.0, 0.0), value(0.75, 0.0, 0.0), 1e-9);
  EXPECT_NEAR(value(0.0, 0.45, 0.0), 1.0 + std::pow(0.3 / 0.15, 2), 1e-9);   // leaning 0.45 rad forward
  EXPECT_NEAR(value(0.0, 0.0, 0.45), value(0.0, 0.45, 0.0), 1e-9);           // or sideways
  // Travel unknown: the facing does not count.
  Config q = humanoid->standingPose({0, 0.95, 0}, {1, 0, 0});
  q[3] = 1.5;
  Pose pose;
  humanoid->forwardKinematics(q, pose);
  PostureInput in;
  in.pose = &pose;
  EXPECT_NEAR(walkingPelvis(in, w), 1.0, 1e-12);  // turned 1.5 rad, upright
}

TEST(Heuristics, WalkingPelvisIsInertForAPlanarCharacter) {
  Posed p;
  p.q[2] = 0.8;
  PostureInput in = p.input({{0.0, 0.0, 0.0}});
  in.travel = glm::dvec3(0, 0, 1);
  EXPECT_EQ(walkingPelvis(in, {}), 1.0);
}

TEST(Heuristics, BalanceWantsTheCentreOfMassOverTheFeet) {
  Posed p;
  const PostureInput over = p.input({{0.0, 0.0, 0.0}});
  EXPECT_DOUBLE_EQ(balance(over, {}), 1.0);
  Posed q;
  const PostureInput behind = q.input({{0.5, 0.0, 0.0}});  // foot half a metre ahead
  EXPECT_GT(balance(behind, {}), 10.0);
  // Between two feet is balanced whatever the spread.
  const PostureInput between = q.input({{-0.4, 0.0, 0.0}, {0.4, 0.0, 0.0}});
  EXPECT_DOUBLE_EQ(balance(between, {}), 1.0);
}

TEST(Heuristics, HeadUpAndHandDown) {
  Posed p, q;
  q.q[3] = -0.9;  // chin on chest
  q.q[2] = 1.2;   // bent over
  EXPECT_LT(headUp(p.input(), {}), headUp(q.input(), {}));
  Posed armsUp;
  armsUp.q[4] = armsUp.q[6] = 3.0;  // both arms overhead
  EXPECT_DOUBLE_EQ(handDown(p.input(), {}), 1.0);
  EXPECT_GT(handDown(armsUp.input(), {}), 5.0);
}

TEST(Heuristics, LimbCounterPrefersMoreHolds) {
  PostureInput in;
  double previous = 1e9;
  for (int count = 0; count <= 4; ++count) {
    in.contactCount = count;
    const double value = limbCounter(in, {});
    EXPECT_LT(value, previous);
    previous = value;
  }
  EXPECT_DOUBLE_EQ(previous, 1.0);
}

TEST(Heuristics, ComfyLimbsDislikeLockedAndFoldedJoints) {
  Posed relaxed, locked, folded;
  for (int j : {5, 7, 9, 11}) {
    relaxed.q[j] = 0.8;
    locked.q[j] = 0.0;
    folded.q[j] = 2.5;
  }
  EXPECT_LT(comfyLimbs(relaxed.input(), {}), comfyLimbs(locked.input(), {}));
  EXPECT_LT(comfyLimbs(relaxed.input(), {}), comfyLimbs(folded.input(), {}));
}

TEST(Heuristics, KneesDownWhenCrawling) {
  Posed kneesLow, kneesHigh;
  kneesLow.q[2] = kneesHigh.q[2] = 1.5;    // torso horizontal
  kneesLow.q[8] = kneesLow.q[10] = 1.5;    // thighs straight down from a horizontal torso
  kneesHigh.q[8] = kneesHigh.q[10] = 0.0;  // thighs along the torso line
  EXPECT_LT(kneesDown(kneesLow.input(), {}), kneesDown(kneesHigh.input(), {}));
}

TEST(Locomotion, ClassifiesContactSets) {
  std::vector<GraspPoint> grasps(4);
  grasps[0].type = GraspType::Load;
  grasps[1].type = GraspType::Load;
  grasps[2].type = GraspType::Pendent;
  grasps[3].type = GraspType::Load;
  Contacts c;
  EXPECT_EQ(classify(c, grasps), Mode::Free);
  c.grasp[kLeftFoot] = 0;
  EXPECT_EQ(classify(c, grasps), Mode::Walk);
  c.grasp[kLeftHand] = 3;
  EXPECT_EQ(classify(c, grasps), Mode::Crawl);  // hand pressing on a floor point
  c.grasp[kRightHand] = 2;
  EXPECT_EQ(classify(c, grasps), Mode::Climb);  // a hand on a handhold
  c.grasp[kLeftFoot] = -1;
  c.grasp[kLeftHand] = -1;
  EXPECT_EQ(classify(c, grasps), Mode::Swing);
}

TEST(Locomotion, EdgesOfFigure8) {
  const Mode all[] = {Mode::Walk, Mode::Crawl, Mode::Climb, Mode::Swing};
  for (Mode m : all) EXPECT_TRUE(edgeExists(m, m)) << modeName(m);  // self-loops regrasp
  EXPECT_TRUE(edgeExists(Mode::Walk, Mode::Crawl));
  EXPECT_TRUE(edgeExists(Mode::Crawl, Mode::Walk));
  EXPECT_TRUE(edgeExists(Mode::Walk, Mode::Climb));
  EXPECT_TRUE(edgeExists(Mode::Climb, Mode::Swing));
  EXPECT_FALSE(edgeExists(Mode::Walk, Mode::Swing));
  EXPECT_FALSE(edgeExists(Mode::Crawl, Mode::Climb));
  EXPECT_FALSE(edgeExists(Mode::Crawl, Mode::Swing));
  EXPECT_FALSE(edgeExists(Mode::Walk, Mode::Free));
}

TEST(Locomotion, GraspUseByMode) {
  const LocomotionParams p;
  GraspPoint floor, wallHold, bar;
  floor.type = GraspType::Load;
  wallHold.type = GraspType::Hybrid;
  wallHold.n = {-1, 0, 0};
  bar.type = GraspType::Pendent;
  bar.n = {0, -1, 0};
  EXPECT_TRUE(canUse(Mode::Walk, kLeftFoot, floor, p));
  EXPECT_FALSE(canUse(Mode::Walk, kLeftHand, floor, p));     // no hands when walking
  EXPECT_FALSE(canUse(Mode::Walk, kLeftFoot, wallHold, p));  // a wall is not a floor
  EXPECT_TRUE(canUse(Mode::Crawl, kLeftHand, floor, p));
  EXPECT_TRUE(canUse(Mode::Climb, kLeftFoot, wallHold, p));
  EXPECT_FALSE(canUse(Mode::Climb, kLeftFoot, bar, p));
  EXPECT_TRUE(canUse(Mode::Swing, kRightHand, bar, p));
  EXPECT_FALSE(canUse(Mode::Swing, kRightFoot, floor, p));
}

// Friction holds (load points steeper than 35 deg, up to 60): no foot stands on one alone,
// a crawler (scrambler) presses on it with hands and feet; steeper than 60 deg, nothing.
TEST(Locomotion, FrictionHoldsAreForHandsAndFeetTogether) {
  const LocomotionParams p;
  auto slope = [](double degrees) {
    GraspPoint g;
    g.type = GraspType::Load;
    g.n = {std::sin(degrees * M_PI / 180), std::cos(degrees * M_PI / 180), 0};
    return g;
  };
  const GraspPoint gentle = slope(30), steep = slope(45), steeper = slope(58), cliff = slope(65);
  EXPECT_FALSE(frictionHold(gentle, p));
  EXPECT_TRUE(standable(gentle, p));
  for (const GraspPoint* g : {&steep, &steeper}) {
    EXPECT_TRUE(frictionHold(*g, p));
    EXPECT_FALSE(standable(*g, p));
    EXPECT_FALSE(canUse(Mode::Walk, kLeftFoot, *g, p));
    EXPECT_TRUE(canUse(Mode::Crawl, kLeftHand, *g, p));
    EXPECT_TRUE(canUse(Mode::Crawl, kRightFoot, *g, p));
  }
  EXPECT_FALSE(canUse(Mode::Crawl, kLeftHand, cliff, p));
  // A face at the cone's own angle is inside it, also a few 1e-5 of its normal off (rounded
  // vertices, etr-slope-60); 0.1 degree beyond it is not.
  GraspPoint edgeOfCone = slope(60);
  edgeOfCone.n = {std::sqrt(1 - 0.49998 * 0.49998), 0.49998, 0};
  EXPECT_TRUE(canUse(Mode::Crawl, kLeftHand, edgeOfCone, p));
  EXPECT_FALSE(canUse(Mode::Crawl, kLeftHand, slope(60.1), p));
  // A hybrid rim (bisector normal n.y 0.71) stays a foothold: only load points are friction holds.
  GraspPoint rim;
  rim.type = GraspType::Hybrid;
  rim.n = glm::normalize(glm::dvec3(-1, 1, 0));
  EXPECT_FALSE(frictionHold(rim, p));
  EXPECT_TRUE(canUse(Mode::Walk, kLeftFoot, rim, p));
}

}  // namespace
}  // namespace clamber
