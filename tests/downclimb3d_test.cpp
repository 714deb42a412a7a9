// Climbing down in `clamber plan` (src/legs/climb/DownClimb.h): the edge found ahead on the ground
// the way stands on, and downclimb3d planned end to end over two seeds (walk, climb down, walk;
// verified; the feet going down the jugs ahead of the hands).
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/motion/Motion.h"
#include "src/legs/climb/ClimbRoute.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
using clamber::testing::planWithSeed;
using clamber::testing::segmentModes;
using clamber::testing::solvedAndVerified;

namespace {

const std::string kDownClimb = std::string(CLAMBER_SOURCE_DIR) + "/meshes/downclimb3d/scene.json";
const std::string kClimbWall = std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/scene.json";
constexpr double kFaceX = 1.0, kTop = 2.45;  // tools/make_scenes.py downclimb3d

// downclimb3d's platform edge, ahead of the start on the way to the goal below: its face looks
// to -x (along the way), its top is the ground the start stands on, its foot the ground below.
// climbwall3d's wall, climbed up, is no way down.
TEST(DownClimb, FindsTheEdgeAheadOnTheGroundItStandsOn) {
  const Scene scene = loadScene(kDownClimb);
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  const std::vector<FoundWall> walls = findDownClimbsAhead(*environment, scene.startRoot, scene.goalRoot);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_NEAR(walls[0].wall.outward.x, -1.0, 1e-6);
  EXPECT_NEAR(walls[0].edge.x, kFaceX, 1e-6);
  EXPECT_NEAR(walls[0].topGround, kTop, 1e-3);
  EXPECT_NEAR(walls[0].startGround, 0.0, 1e-3);
  EXPECT_TRUE(findClimbWallsAhead(*environment, scene.startRoot, scene.goalRoot).empty());

  const Scene up = loadScene(kClimbWall);
  const std::unique_ptr<Environment> upEnvironment = buildEnvironment(up, false);
  EXPECT_TRUE(findDownClimbsAhead(*upEnvironment, up.startRoot, up.goalRoot).empty());
}

struct HeldHeights {
  double lowestHand = 1e9, highestHand = -1e9, highestFoot = -1e9;
  int hands = 0, feet = 0;
};

HeldHeights heldHeights(const Motion& motion, const MotionFrame& frame) {
  HeldHeights h;
  for (const Contact& c : frame.contacts) {
    const double y = motion.grasps[std::size_t(c.grasp)].p.y;
    if (isHand(c.effector)) h.lowestHand = std::min(h.lowestHand, y), h.highestHand = std::max(h.highestHand, y), ++h.hands;
    else h.highestFoot = std::max(h.highestFoot, y), ++h.feet;
  }
  return h;
}

// downclimb3d over two seeds, as `clamber plan` makes it: solved and verified; walk (on the
// platform to the edge, stepping round), climb (a hand holds from the top edge down to the
// last jug), walk (stepping round at the foot, to the goal). Going down, the feet are on jugs
// below the hands whenever both hold on the face; the hands start on the top edge and end lower; the feet
// come onto the ground at the wall's foot before the hands let go.
TEST(DownClimb, DownClimb3dPlansWalkClimbDownWalkAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kDownClimb, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    EXPECT_EQ(report.modesUsed, (std::vector<std::string>{"walk", "climb"})) << seed;
    ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk})) << seed;
    const Motion& motion = plan.result.motion;
    const MotionSegment& climb = report.segments[1];
    // The first walk stays on the platform; the last ends on the ground at the goal.
    for (std::size_t f = 0; f < climb.firstFrame; ++f) ASSERT_GT(motion.frames[f].jointsWorld[0].y, kTop) << seed << " " << f;
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - plan.environment->scene.goalRoot), plan.environment->scene.goalTolerance) << seed;
    const HeldHeights first = heldHeights(motion, motion.frames[climb.firstFrame]);
    const HeldHeights last = heldHeights(motion, motion.frames[climb.lastFrame]);
    ASSERT_GE(first.hands, 1) << seed;
    EXPECT_NEAR(first.lowestHand, kTop, 0.03) << seed;  // the hands onto the top edge first
    ASSERT_GE(last.hands, 1) << seed;
    EXPECT_LT(last.lowestHand, 1.5) << seed;            // and last low down the face
    ASSERT_EQ(last.feet, 2) << seed;
    EXPECT_NEAR(last.highestFoot, 0.0, 1e-3) << seed;   // both feet on the ground at its foot
    // Going down: the highest hand held and the highest foot on a jug never rise (feet onto
    // lower jugs first, the hands following); whenever hands and feet hold on the face, the
    // feet are 0.45 m or more below the hands.
    double handWas = 1e9, footWas = 1e9;
    int footJugs = 0;
    for (std::size_t f = climb.firstFrame; f <= climb.lastFrame; ++f) {
      const HeldHeights h = heldHeights(motion, motion.frames[f]);
      ASSERT_GE(h.hands, 1) << "seed " << seed << " frame " << f;
      EXPECT_LE(h.highestHand, handWas + 1e-9) << "seed " << seed << " frame " << f;
      handWas = h.highestHand;
      if (h.feet == 0 || h.highestFoot > kTop - 0.1 || h.highestFoot < 0.1) continue;  // (on the top, on the ground)
      EXPECT_LT(h.highestFoot, h.lowestHand - 0.45) << "seed " << seed << " frame " << f;
      EXPECT_LE(h.highestFoot, footWas + 1e-9) << "seed " << seed << " frame " << f;
      if (h.highestFoot < footWas - 1e-9) ++footJugs;
      footWas = h.highestFoot;
    }
    EXPECT_GE(footJugs, 3) << seed;  // the feet on three heights of jugs at least on the way
  }
}

}  // namespace
}  // namespace clamber
