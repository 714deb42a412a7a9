// Scrambling onto a rounded top in `clamber plan` (src/legs/climb/ScrambleRoute.h): the obstacle
// found between start and goal, and meshes/boulder3d end to end (walk, climb, walk; verified),
// the hands on holds of the top while the feet are off the ground; from other starts, the same
// standing start at the rock's foot.
#include <chrono>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/legs/climb/ScrambleRoute.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
using clamber::testing::planWithSeed;
using clamber::testing::segmentModes;
using clamber::testing::solvedAndVerified;

namespace {

const std::string kBoulder = std::string(CLAMBER_SOURCE_DIR) + "/meshes/boulder3d/scene.json";
constexpr double kTop = 1.4;  // tools/make_scenes.py boulder3d: the top's height; the ground is at 0

TEST(Scramble3d, FindsTheBoulderBetweenStartAndGoal) {
  const std::unique_ptr<Environment> environment = buildEnvironment(loadScene(kBoulder), false);
  const std::optional<FoundScramble> found = findScramble(*environment);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->forward.x, 1.0, 1e-6);
  EXPECT_NEAR(found->ground, 0.0, 1e-3);
  EXPECT_NEAR(found->top, kTop, 1e-3);
  // The ellipsoid's widest ring is at x = 2.0, 0.55 m up: the surface is 0.3 m above the
  // ground first just before it (the start stands at x = 0).
  EXPECT_GT(found->face, 1.9);
  EXPECT_LT(found->face, 2.05);
}

// A top lower than 0.45 m is stepped onto, one higher than 1.7 m is a wall: no scramble.
TEST(Scramble3d, NoScrambleWhereTheGoalIsOnTheGround) {
  Scene scene = loadScene(kBoulder);
  scene.goalRoot.y = 0.9;
  scene.goalRoot.x = 6.0;
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  EXPECT_FALSE(findScramble(*environment).has_value());
}

bool handsOnTheTop(const Motion& motion, const MotionFrame& frame) {
  int hands = 0;
  for (const Contact& c : frame.contacts)
    if (isHand(c.effector) && motion.grasps[std::size_t(c.grasp)].p.y > kTop - 0.15) ++hands;
  return hands == 2;
}

bool feetOffTheGround(const Motion& motion, const MotionFrame& frame) {
  for (const Contact& c : frame.contacts)
    if (!isHand(c.effector) && motion.grasps[std::size_t(c.grasp)].p.y < 0.05) return false;
  return true;
}

// boulder3d over two seeds, as `clamber plan` makes it: solved and verified; walk to its foot,
// climb (a hand holds from the first grab to the hands lifted off on the top), walk on the
// top to the goal; at some frame both hands hold points of the top while no foot is on the
// ground (the press-up and the feet on the flank), and the last walk is on the top.
TEST(Scramble3d, Boulder3dPlansWalkClimbWalkAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kBoulder, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    EXPECT_EQ(report.modesUsed, (std::vector<std::string>{"walk", "climb"})) << seed;
    ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk})) << seed;
    const Motion& motion = plan.result.motion;
    bool pressed = false;
    for (std::size_t f = report.segments[1].firstFrame; f <= report.segments[1].lastFrame; ++f)
      pressed = pressed || (handsOnTheTop(motion, motion.frames[f]) && feetOffTheGround(motion, motion.frames[f]));
    EXPECT_TRUE(pressed) << "seed " << seed << ": no frame with both hands on the top and the feet off the ground";
    const MotionFrame& standing = motion.frames[report.segments[2].firstFrame];
    for (const Contact& c : standing.contacts) {
      EXPECT_FALSE(isHand(c.effector)) << seed;
      EXPECT_GT(motion.grasps[std::size_t(c.grasp)].p.y, kTop - 0.1) << "seed " << seed << ": a foot not on the top";
    }
  }
}

// The frame before the first hand holds: the standing start the scramble steps into.
const MotionFrame& standingStart(const Motion& motion) {
  for (std::size_t f = 1; f < motion.frames.size(); ++f)
    for (const Contact& c : motion.frames[f].contacts)
      if (isHand(c.effector)) return motion.frames[f - 1];
  return motion.frames.back();
}

// Item 1 of the scramble's robustness: the walker arriving from further on (x = 0.5 and 1.0
// instead of 0: a shorter walk, another last stride and arm swing) steps into the same
// standing start, both feet down, no hand holding, and the scramble goes up from there.
TEST(Scramble3d, StartsStandingAtTheSamePlaceWhereverTheWalkComesFrom) {
  std::vector<glm::dvec3> pelvises;
  for (double startX : {0.5, 1.0})
    for (unsigned long long seed : {1ull, 2ull}) {
      Scene scene = loadScene(kBoulder);
      scene.startRoot.x = startX;
      scene.planner.seed = seed;
      const ScenePlan plan = planScene(scene, std::chrono::steady_clock::now(), nullptr);
      ASSERT_TRUE(solvedAndVerified(plan)) << "start x " << startX << ", seed " << seed;
      ASSERT_EQ(segmentModes(plan.result.report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk}))
          << startX << " " << seed;
      const MotionFrame& start = standingStart(plan.result.motion);
      int feet = 0;
      for (const Contact& c : start.contacts) feet += isHand(c.effector) ? 0 : 1;
      EXPECT_EQ(feet, 2) << startX << " " << seed;
      EXPECT_EQ(start.contacts.size(), 2u) << startX << " " << seed;
      pelvises.push_back(start.jointsWorld[0]);
    }
  // (The place comes from the rock: the top's rim less a hand's reach, before the face.)
  for (const glm::dvec3& pelvis : pelvises) {
    EXPECT_LT(glm::length(pelvis - pelvises.front()), 1e-6);
    EXPECT_GT(pelvis.x, 1.5);
    EXPECT_LT(pelvis.x, 1.9);
  }
}

}  // namespace
}  // namespace clamber
