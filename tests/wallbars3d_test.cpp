// Climb -> swing with no walk between (issue 11, item 2; src/legs/swing/ClimbToSwing.h) on the
// bundled wallbars3d: its bars, out of a standing reach, found over its wall of jugs; the
// climbing leg that stops on the wall under the first rung (no top-out), its frames passing
// verify's checks; and the whole plan (the route past the pit's lower-off, RoutePlanner.cpp),
// climb then swing, planned and verified.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/character/Character.h"
#include "src/motion/Verify.h"
#include "src/legs/swing/ClimbToSwing.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
namespace {

const std::string kWallBars3d = std::string(CLAMBER_SOURCE_DIR) + "/meshes/wallbars3d/scene.json";
// tools/make_scenes.py: the face x = 1 (jugs 0.22 m deep, the top row 1.75 m up), the rungs'
// undersides 2.10 m up across the way, the first at z = 0.45, 0.375 m apart along +z.
constexpr double kFaceX = 1.0, kJugFrontX = 0.78, kTopJugs = 1.75, kRungUnderside = 2.10, kFirstRungZ = 0.45;
constexpr double kRungSpacing = 0.375;
constexpr int kRungs = 11;

// The bars found from the start although no rung is in a standing reach, the wall under the
// first rung (its outward normal -x, its top holds the top row of jugs), the climb's goal on
// the face below the rung, as high as the holds go.
TEST(WallBars3d, BarsFoundOverTheWallFace) {
  const auto env = buildEnvironment(loadScene(kWallBars3d), false);
  EXPECT_FALSE(findMonkeyBars(*env));  // not from standing: the rungs are out of reach
  const PlannerParams params;
  const std::optional<WallUnderBars> found =
      findWallUnderBars(*env, env->scene.startRoot, env->scene.goalRoot, params.guide.walkPelvisHeight);
  ASSERT_TRUE(found);
  EXPECT_FALSE(found->bars.lip);
  EXPECT_EQ(found->bars.rungs.size(), 11u);
  EXPECT_GT(found->bars.forward.z, 0.99);
  for (int side : {0, 1}) {
    const GraspPoint& g = env->grasps[std::size_t(found->bars.rungs[0][std::size_t(side)])];
    EXPECT_NEAR(g.p.y, kRungUnderside, 0.01);
    EXPECT_NEAR(g.p.z, kFirstRungZ, 0.03);
  }
  EXPECT_NEAR(found->wall.wall.outward.x, -1.0, 1e-6);
  EXPECT_NEAR(found->wall.edge.x, kJugFrontX, 0.01);
  EXPECT_NEAR(found->wall.edge.y, kTopJugs, 0.01);
  EXPECT_NEAR(found->goal.point.x, found->wall.edge.x, 1e-9);
  EXPECT_NEAR(found->goal.point.y, kTopJugs, 0.01);
  EXPECT_NEAR(found->goal.point.z, kFirstRungZ, 0.03);
}

// The climbing leg with a goal on the wall: from the start at the wall's foot up to both
// hands on jugs near the goal and both feet on jugs, no top-out; walk then climb frames,
// every check of verify passing (its ends taken as the motion's own).
TEST(WallBars3d, ClimbStopsOnTheWallUnderTheFirstRungAndPassesVerify) {
  const auto env = buildEnvironment(loadScene(kWallBars3d), false);
  const std::unique_ptr<CharacterModel> humanoid = makeCharacter("humanoid", nullptr);
  const PlannerParams params;
  const std::optional<WallUnderBars> found =
      findWallUnderBars(*env, env->scene.startRoot, env->scene.goalRoot, params.guide.walkPelvisHeight);
  ASSERT_TRUE(found);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const PlanResult climbed =
      planClimbLeg(*env, *humanoid, params, found->wall, nullptr, 1, end, end, nullptr, "", nullptr, &found->goal);
  ASSERT_TRUE(climbed.report.solved) << climbed.report.failureReason;
  const Motion& motion = climbed.motion;
  ASSERT_FALSE(motion.frames.empty());
  const MotionFrame& last = motion.frames.back();
  EXPECT_EQ(last.mode, Mode::Climb);
  ASSERT_EQ(last.contacts.size(), 4u);
  for (const Contact& c : last.contacts) {
    const GraspPoint& g = motion.grasps[std::size_t(c.grasp)];
    EXPECT_NE(g.type, GraspType::Load) << "effector " << c.effector << " on the ground";
    EXPECT_GE(g.p.x, kJugFrontX - 0.01) << "effector " << c.effector << " off the jugs";  // on a jug's top
    EXPECT_LE(g.p.x, kFaceX) << "effector " << c.effector;
    if (c.effector == kLeftHand || c.effector == kRightHand) {
      EXPECT_LE(glm::length(g.p - found->goal.point), found->goal.radius + 1e-9);
    }
  }
  for (const MotionFrame& frame : motion.frames) EXPECT_TRUE(frame.mode == Mode::Walk || frame.mode == Mode::Climb);
  Environment& checked = *env;
  checked.scene.goalRoot = last.jointsWorld[0];
  const VerifyResult result = verifyMotion(checked, motion);
  EXPECT_TRUE(result.passed);
  for (const std::string& line : result.failures) ADD_FAILURE() << line;
}

// The grasp a hand holds in `frame`, or -1.
int handHold(const MotionFrame& frame, int hand) {
  for (const Contact& c : frame.contacts)
    if (c.effector == hand) return c.grasp;
  return -1;
}

// Seeds 1 and 2 planned as `clamber plan` plans them: solved and verified; the first swing
// segment straight after a climb (no walk between) and followed by the drop (free) and the
// walk on, only walking and climbing before it; the hands on the wall's jugs (both at once),
// then, every frame after the last on a jug, on the rungs, both of them on the first rung and
// at the end on the last.
TEST(WallBars3d, PlansClimbThenSwingWithNoWalkBetweenAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ScenePlan plan = testing::planWithSeed(kWallBars3d, seed);
    ASSERT_TRUE(testing::solvedAndVerified(plan));
    const std::vector<Mode> modes = testing::segmentModes(plan.result.report);
    std::size_t swing = 0;
    while (swing < modes.size() && modes[swing] != Mode::Swing) ++swing;
    ASSERT_LT(swing, modes.size());
    ASSERT_GT(swing, 0u);
    EXPECT_EQ(modes[swing - 1], Mode::Climb);
    EXPECT_EQ(std::vector<Mode>(modes.begin() + long(swing), modes.end()),
              (std::vector<Mode>{Mode::Swing, Mode::Free, Mode::Walk}));
    for (std::size_t k = 0; k < swing; ++k) EXPECT_TRUE(modes[k] == Mode::Walk || modes[k] == Mode::Climb);
    const Motion& motion = plan.result.motion;
    auto onJug = [&](int grasp) {
      return grasp >= 0 && motion.grasps[std::size_t(grasp)].p.x >= kJugFrontX - 0.01 &&
             motion.grasps[std::size_t(grasp)].p.x <= kFaceX;
    };
    auto onRung = [&](int grasp, int rung) {
      if (grasp < 0) return false;
      const GraspPoint& g = motion.grasps[std::size_t(grasp)];
      return g.n.y < -0.7 && std::abs(g.p.y - kRungUnderside) < 0.02 &&
             std::abs(g.p.z - (kFirstRungZ + kRungSpacing * rung)) < 0.03;
    };
    long bothOnJugs = -1, lastOnJug = -1;
    for (std::size_t f = 0; f < motion.frames.size(); ++f) {
      const int left = handHold(motion.frames[f], kLeftHand), right = handHold(motion.frames[f], kRightHand);
      if (onJug(left) && onJug(right) && bothOnJugs < 0) bothOnJugs = long(f);
      if (onJug(left) || onJug(right)) lastOnJug = long(f);
    }
    ASSERT_GE(bothOnJugs, 0);
    bool bothOnFirstRung = false;
    for (std::size_t f = std::size_t(lastOnJug) + 1; f < motion.frames.size(); ++f) {
      const int left = handHold(motion.frames[f], kLeftHand), right = handHold(motion.frames[f], kRightHand);
      for (int hold : {left, right})
        if (hold >= 0) {
          EXPECT_LT(motion.grasps[std::size_t(hold)].n.y, -0.7) << "frame " << f << ": a hand off the rungs";
        }
      bothOnFirstRung |= onRung(left, 0) && onRung(right, 0);
    }
    EXPECT_TRUE(bothOnFirstRung);
    // The last frame holding on: both hands on the last rung.
    long lastHeld = long(motion.frames.size()) - 1;
    while (lastHeld >= 0 && handHold(motion.frames[std::size_t(lastHeld)], kLeftHand) < 0) --lastHeld;
    ASSERT_GT(lastHeld, lastOnJug);
    EXPECT_TRUE(onRung(handHold(motion.frames[std::size_t(lastHeld)], kLeftHand), kRungs - 1));
    EXPECT_TRUE(onRung(handHold(motion.frames[std::size_t(lastHeld)], kRightHand), kRungs - 1));
  }
}

}  // namespace
}  // namespace clamber
