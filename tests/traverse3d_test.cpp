// Traversing in `clamber plan` (src/legs/climb/Traverse.h): the gap beside a wall of holds found
// ahead, and traverse3d planned end to end over two seeds (walk, climb across, walk; verified;
// over the gap the humanoid hangs on its hands with the feet on the jugs, the hands moving
// sideways from hold to hold).
#include <chrono>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/planner/Planner.h"
#include "src/legs/climb/Traverse.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
using clamber::testing::planWithSeed;
using clamber::testing::segmentModes;
using clamber::testing::solvedAndVerified;

namespace {

const std::string kTraverse = std::string(CLAMBER_SOURCE_DIR) + "/meshes/traverse3d/scene.json";
const std::string kClimbWall = std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/scene.json";
constexpr double kGap0 = 0.0, kGap1 = 2.0;  // tools/make_scenes.py traverse3d: the gap along z

// traverse3d's gap (z 0..2) beside the wall x = 1: found, the wall's outward normal -x, the
// standing places 0.8 m out from the face before and after it. climbwall3d has no gap.
TEST(Traverse, FindsTheGapBesideTheWall) {
  const Scene scene = loadScene(kTraverse);
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  const std::optional<FoundTraverse> found = findTraverseAhead(*environment, scene.startRoot, scene.goalRoot, PlannerParams{});
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->wall.outward.x, -1.0, 1e-6);
  EXPECT_NEAR(found->nearPlace.x, 0.2, 0.01);
  EXPECT_NEAR(found->farPlace.x, 0.2, 0.01);
  EXPECT_LT(found->nearPlace.z, kGap0);
  EXPECT_GT(found->farPlace.z, kGap1);
  EXPECT_NEAR(found->ground, 0.0, 1e-3);

  const Scene up = loadScene(kClimbWall);
  const std::unique_ptr<Environment> upEnvironment = buildEnvironment(up, false);
  EXPECT_FALSE(findTraverseAhead(*upEnvironment, up.startRoot, up.goalRoot, PlannerParams{}).has_value());
}

// traverse3d over two seeds, as `clamber plan` makes it: solved and verified; walk (to the
// wall, stepping round to face it), climb (from the first hand's grab to the last hand off),
// walk (stepping round, on to the goal). Every frame with the pelvis over the gap holds with a
// hand and has no foot on the ground; the hands' holds go along the wall, from before the gap
// to beyond it; the climb ends with both feet on the far ground.
TEST(Traverse, Traverse3dPlansWalkClimbAcrossWalkAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kTraverse, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    EXPECT_EQ(report.modesUsed, (std::vector<std::string>{"walk", "climb"})) << seed;
    ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk})) << seed;
    const Motion& motion = plan.result.motion;
    const MotionSegment& climb = report.segments[1];
    int overGap = 0;
    double firstHandZ = 1e9, lastHandZ = -1e9;
    int handMoves = 0;
    for (std::size_t f = 0; f < motion.frames.size(); ++f) {
      const MotionFrame& frame = motion.frames[f];
      bool hand = false, footOnGround = false;
      for (const Contact& c : frame.contacts) {
        const glm::dvec3& p = motion.grasps[std::size_t(c.grasp)].p;
        if (isHand(c.effector)) {
          hand = true;
          if (f >= climb.firstFrame && f <= climb.lastFrame) {
            firstHandZ = std::min(firstHandZ, p.z);
            lastHandZ = std::max(lastHandZ, p.z);
          }
        } else if (p.y < 0.05) {
          footOnGround = true;
        }
      }
      const double z = frame.jointsWorld[0].z;
      if (z > kGap0 + 0.15 && z < kGap1 - 0.15) {
        ++overGap;
        EXPECT_TRUE(hand) << "seed " << seed << " frame " << f;
        EXPECT_FALSE(footOnGround) << "seed " << seed << " frame " << f;
      }
      if (f > 0 && f <= climb.lastFrame && f >= climb.firstFrame)
        for (const Contact& c : frame.contacts)
          if (isHand(c.effector)) {
            bool same = false;
            for (const Contact& before : motion.frames[f - 1].contacts) same |= before.effector == c.effector && before.grasp == c.grasp;
            handMoves += !same;
          }
    }
    EXPECT_GT(overGap, 50) << seed;
    EXPECT_LT(firstHandZ, kGap0) << seed;   // the first holds before the gap
    EXPECT_GT(lastHandZ, kGap1) << seed;    // the last beyond it
    EXPECT_GE(handMoves, 8) << seed;        // hand over hand along the wall
    const MotionFrame& off = motion.frames[climb.lastFrame];
    int farFeet = 0;
    for (const Contact& c : off.contacts)
      if (!isHand(c.effector)) farFeet += motion.grasps[std::size_t(c.grasp)].p.y < 0.05 && motion.grasps[std::size_t(c.grasp)].p.z > kGap1;
    EXPECT_EQ(farFeet, 2) << seed;
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - plan.environment->scene.goalRoot), plan.environment->scene.goalTolerance) << seed;
  }
}

}  // namespace
}  // namespace clamber
