// A scramble as a later leg of a route (src/route/RoutePlanner.h, src/legs/climb/ScrambleRoute.h):
// meshes/barsboulder3d — bars3d's monkey bars onto a landing, a walk across it, boulder3d's
// rock scrambled up, a walk on its top — found in order and planned end to end.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/legs/climb/ScrambleRoute.h"
#include "src/character/SceneCharacter.h"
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

const std::string kMeshes = std::string(CLAMBER_SOURCE_DIR) + "/meshes/";
const std::string kBarsBoulder = kMeshes + "barsboulder3d/scene.json";
constexpr double kLanding = -0.4, kTop = 1.0, kRockX = 8.0;  // tools/make_scenes.py barsboulder3d

// From the landing the rock is found ahead: its face before the ellipsoid's widest ring
// (x = 7.0), its top 1.4 m above the landing, the walk to it ending before the face and the
// next leg looked for from its top. A wall of 2.45 m (climbwall3d) is no rock.
TEST(ScrambleRoute3d, FindsTheRockAheadFromTheLanding) {
  const Scene scene = loadScene(kBarsBoulder);
  const std::unique_ptr<Environment> env = buildEnvironment(scene, false);
  const std::unique_ptr<CharacterModel> character = makeSceneCharacter(scene);
  const glm::dvec3 landing(4.8, kLanding + 0.9, 0.0);
  const std::optional<ScrambleAhead> rock = findScrambleAhead(*env, *character, landing, scene.goalRoot, 0.9);
  ASSERT_TRUE(rock.has_value());
  EXPECT_NEAR(rock->found.ground, kLanding, 1e-3);
  EXPECT_NEAR(rock->found.top, kTop, 1e-3);
  EXPECT_GT(landing.x + rock->along, 6.9);
  EXPECT_LT(landing.x + rock->along, 7.05);
  EXPECT_LT(rock->entry.x, landing.x + rock->along - 0.3);
  EXPECT_GT(rock->exit.x, 7.3);
  EXPECT_NEAR(rock->exit.y, kTop + 0.9, 0.05);

  const Scene wall = loadScene(kMeshes + "climbwall3d/scene.json");
  const std::unique_ptr<Environment> wallEnv = buildEnvironment(wall, false);
  EXPECT_FALSE(findScrambleAhead(*wallEnv, *character, wall.startRoot, wall.goalRoot, 0.9).has_value());
}

// barsboulder3d over two seeds: solved and verified; walk, swing, free (the drop), walk across
// the landing, climb (the scramble), walk on the top; the scramble's first hand goes onto the
// rock from both feet on the landing, and the last walk stands on the top.
TEST(ScrambleRoute3d, BarsBoulder3dSwingsWalksScramblesAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kBarsBoulder, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    ASSERT_EQ(segmentModes(report),
              (std::vector<Mode>{Mode::Walk, Mode::Swing, Mode::Free, Mode::Walk, Mode::Climb, Mode::Walk}))
        << "seed " << seed;
    const Motion& motion = plan.result.motion;
    // The walk across the landing: every foothold on the landing, and it goes at least 1.5 m.
    const MotionSegment& across = report.segments[3];
    for (std::size_t f = across.firstFrame; f <= across.lastFrame; ++f)
      for (const Contact& c : motion.frames[f].contacts)
        EXPECT_NEAR(motion.grasps[std::size_t(c.grasp)].p.y, kLanding, 0.02) << "seed " << seed << " frame " << f;
    EXPECT_GT(motion.frames[across.lastFrame].jointsWorld[0].x - motion.frames[across.firstFrame].jointsWorld[0].x, 1.5)
        << seed;
    // The scramble's first frame: a hand on the rock above the landing.
    bool handOnRock = false;
    for (const Contact& c : motion.frames[report.segments[4].firstFrame].contacts)
      handOnRock = handOnRock || (isHand(c.effector) && motion.grasps[std::size_t(c.grasp)].p.y > kLanding + 0.5);
    EXPECT_TRUE(handOnRock) << seed;
    const MotionSegment& on = report.segments[5];
    for (const Contact& c : motion.frames[on.firstFrame].contacts)
      EXPECT_GT(motion.grasps[std::size_t(c.grasp)].p.y, kTop - 0.1) << "seed " << seed << ": a foot not on the top";
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - glm::dvec3(kRockX + 0.1, kTop + 0.9, 0.0)), 0.3) << seed;
  }
}

}  // namespace
}  // namespace clamber
