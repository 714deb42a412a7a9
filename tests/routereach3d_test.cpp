// The 3D route reaching its obstacles from further away (issue 11; src/route/RoutePlanner.h,
// the swing leg's standing start in src/legs/swing/SwingPlanner.h): bundled scenes with their
// start moved back, so that a walk comes first and the obstacle's leg starts from its last
// frame. Each is planned as `clamber plan` plans it (planScene: plan, then verify) over two
// seeds, and the frames where the first hand takes hold are checked against the standing start
// the leg needs (under the first rung, facing the slab).
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
namespace {

using testing::segmentModes;
using testing::solvedAndVerified;

const std::string kMeshes = std::string(CLAMBER_SOURCE_DIR) + "/meshes/";
constexpr double kPi = 3.14159265358979323846;

// `path`'s scene with its start root moved to `start`, planned with `seed`.
ScenePlan plannedFrom(const std::string& path, const glm::dvec3& start, unsigned long long seed) {
  Scene scene = loadScene(path);
  scene.startRoot = start;
  scene.planner.seed = seed;
  return planScene(scene, std::chrono::steady_clock::now(), nullptr);
}

// The last frame before any hand holds: the standing posture the reach up starts from.
const MotionFrame& lastFrameBeforeAHandHolds(const Motion& motion) {
  std::size_t k = 0;
  while (k + 1 < motion.frames.size()) {
    bool hand = false;
    for (const Contact& c : motion.frames[k + 1].contacts) hand |= isHand(c.effector);
    if (hand) break;
    ++k;
  }
  return motion.frames[k];
}

bool bothFeetDown(const MotionFrame& frame) {
  int feet = 0;
  for (const Contact& c : frame.contacts) feet += isHand(c.effector) ? 0 : 1;
  return feet == 2;
}

const std::vector<Mode> kWalkSwingDropWalk{Mode::Walk, Mode::Swing, Mode::Free, Mode::Walk};

// bars3d with the start 1.35 m back and 0.2 m aside: the walk there ends a few centimetres
// lower than the standing pose and past the first rung (the way is slanted: a side rail's
// underside is the nearest hold ahead); the body steps into the standing start 0.1 m before
// the first rung it hangs from, and reaches up from there.
TEST(RouteReach3d, BarsAfterAWalkReachedFromTheStandingStartUnderTheFirstRung) {
  for (unsigned long long seed : {1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ScenePlan plan = plannedFrom(kMeshes + "bars3d/scene.json", glm::dvec3(0.45 - 1.35, 0.9, 0.2), seed);
    ASSERT_TRUE(solvedAndVerified(plan));
    EXPECT_EQ(segmentModes(plan.result.report), kWalkSwingDropWalk);
    const Motion& motion = plan.result.motion;
    const MotionFrame& ready = lastFrameBeforeAHandHolds(motion);
    EXPECT_TRUE(bothFeetDown(ready));
    // Rungs along z, 0.375 m apart from x = 0.55 (tools/make_scenes.py bars3d): standing
    // 0.1 m before one of them, not where the walk ended (its pelvis at 0.88 m).
    const double beforeRung = std::fmod(ready.jointsWorld[0].x - 0.55 + 0.1 + 10 * 0.375, 0.375);
    EXPECT_LT(std::min(beforeRung, 0.375 - beforeRung), 0.01) << ready.jointsWorld[0].x;
    EXPECT_GT(ready.jointsWorld[0].y, 0.89);
    EXPECT_LE(glm::length(motion.frames.back().jointsWorld[0] - glm::dvec3(5.6, 0.5, 0.0)), 0.3);
  }
}

// ledgehang3d with the start 1.2 m back (x = -1.0): the walk ends facing ahead, the lip's
// grips one ahead of the other beside the body; it steps round to face the slab (+z) before
// a hand reaches up.
TEST(RouteReach3d, LipAfterAWalkReachedFacingTheSlab) {
  for (unsigned long long seed : {1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ScenePlan plan = plannedFrom(kMeshes + "ledgehang3d/scene.json", glm::dvec3(-1.0, 0.9, 0.0), seed);
    ASSERT_TRUE(solvedAndVerified(plan));
    EXPECT_EQ(segmentModes(plan.result.report), kWalkSwingDropWalk);
    const MotionFrame& ready = lastFrameBeforeAHandHolds(plan.result.motion);
    EXPECT_TRUE(bothFeetDown(ready));
    // Yaw turns the body's x onto its facing: (cos, 0, -sin) = +z at -pi/2.
    EXPECT_NEAR(std::remainder(ready.q[3] + kPi / 2.0, 2.0 * kPi), 0.0, 0.01);
    EXPECT_NEAR(ready.jointsWorld[0].z, 0.2 - 0.1, 0.01);  // 0.1 m out from the lip (z = 0.2)
  }
}

}  // namespace
}  // namespace clamber
