// Rises of 0.45-1.0 m in 3D (src/legs/climb/ScrambleRoute.h, docs/climb3d.md "Rises of
// 0.45-1.0 m"): meshes/rise3d's 0.65 m block across the way, above the walker's high step and
// below chest height, is found as a scramble and planned end to end over two seeds (walk,
// climb, walk; verified), both hands on the top before a foot leaves the ground, the hands no
// further than 0.45 m past the rim, and the feet then standing on the top.
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/legs/climb/ScrambleRoute.h"
#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
using clamber::testing::planWithSeed;
using clamber::testing::segmentModes;
using clamber::testing::solvedAndVerified;

namespace {

const std::string kRise = std::string(CLAMBER_SOURCE_DIR) + "/meshes/rise3d/scene.json";
constexpr double kTop = 0.65, kFace = 2.0;  // tools/make_scenes.py rise3d: the block's top and face x

TEST(Rise3d, FindsTheBlockAsALowScramble) {
  const std::unique_ptr<Environment> environment = buildEnvironment(loadScene(kRise), false);
  const std::optional<FoundScramble> found = findScramble(*environment);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->top - found->ground, kTop, 1e-3);
  EXPECT_NEAR(found->face, kFace, 0.03);
}

int handsOnTop(const Motion& motion, const MotionFrame& frame, double& furthest) {
  int hands = 0;
  for (const Contact& c : frame.contacts) {
    const glm::dvec3& p = motion.grasps[std::size_t(c.grasp)].p;
    if (isHand(c.effector) && p.y > kTop - 0.05) ++hands, furthest = std::max(furthest, p.x);
  }
  return hands;
}

int feetOnGround(const Motion& motion, const MotionFrame& frame) {
  int feet = 0;
  for (const Contact& c : frame.contacts)
    if (!isHand(c.effector) && motion.grasps[std::size_t(c.grasp)].p.y < 0.05) ++feet;
  return feet;
}

TEST(Rise3d, PlansHandsOnTheTopThenFeetUpAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kRise, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk})) << seed;
    const Motion& motion = plan.result.motion;
    // Both hands on the top while both feet are still on the ground, before any frame with a
    // foot off the ground in the climb.
    std::optional<std::size_t> handsFirst, footUp;
    double furthest = 0.0;
    for (std::size_t f = report.segments[1].firstFrame; f <= report.segments[1].lastFrame; ++f) {
      const int hands = handsOnTop(motion, motion.frames[f], furthest);
      const int feet = feetOnGround(motion, motion.frames[f]);
      if (!handsFirst && hands == 2 && feet == 2) handsFirst = f;
      if (!footUp && hands == 2 && feet < 2) footUp = f;
    }
    ASSERT_TRUE(handsFirst.has_value()) << "seed " << seed << ": no frame with both hands on the top, feet on the ground";
    ASSERT_TRUE(footUp.has_value()) << "seed " << seed << ": no foot left the ground with the hands on the top";
    EXPECT_LT(*handsFirst, *footUp) << seed;
    EXPECT_LT(furthest, kFace + 0.45 + 0.06) << "seed " << seed << ": a hand further than the rule's 0.45 m past the rim";
    // The walk on starts with both feet on the top.
    const MotionFrame& standing = motion.frames[report.segments[2].firstFrame];
    int feetUp = 0;
    for (const Contact& c : standing.contacts)
      if (!isHand(c.effector) && motion.grasps[std::size_t(c.grasp)].p.y > kTop - 0.05) ++feetUp;
    EXPECT_EQ(feetUp, 2) << seed;
  }
}

}  // namespace
}  // namespace clamber
