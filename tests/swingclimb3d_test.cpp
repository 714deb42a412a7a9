// From monkey bars straight onto a climbing wall (src/legs/swing/SwingToClimb.h, issue 11
// item 2): on the bundled barswall3d the wall is found beyond the last rung (and on bars3d,
// whose bars end over a landing, none is); the route takes the bars and the wall as one
// obstacle; from hanging on the last rung the feet go onto the wall's jugs and then the hands
// onto its holds, every frame exact, clear and continuous; and barswall3d planned end to end
// over two seeds (walk, swing, climb, walk), verified.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/character/Character.h"
#include "src/character/Skeleton.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/legs/swing/SwingPlanner.h"
#include "src/legs/swing/SwingToClimb.h"
#include "src/route/RoutePlanner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/PlannedScene.h"

namespace clamber {
namespace {

const std::string kMeshes = std::string(CLAMBER_SOURCE_DIR) + "/meshes/";
// tools/make_scenes.py barswall3d: the last rung's x, the wall's face and its top.
constexpr double kLastRungX = 0.55 + 6 * 0.375, kFaceX = kLastRungX + 0.75, kWallTop = 2.45;

struct Loaded {
  Scene scene;
  std::unique_ptr<Environment> env;
};

Loaded load(const std::string& name) {
  Loaded out{loadScene(kMeshes + name + "/scene.json"), nullptr};
  out.env = buildEnvironment(out.scene, false);
  return out;
}

int holdOf(const MotionFrame& frame, int effector) {
  for (const Contact& c : frame.contacts)
    if (c.effector == effector) return c.grasp;
  return -1;
}

TEST(SwingClimb3d, WallIsFoundBeyondTheLastRungOfBarswall3dOnly) {
  const Loaded barswall = load("barswall3d");
  const std::optional<MonkeyBars> bars = findMonkeyBars(*barswall.env);
  ASSERT_TRUE(bars.has_value());
  ASSERT_EQ(bars->rungs.size(), 7u);
  const std::optional<FoundWall> wall =
      wallBeyondLastRung(*barswall.env, *bars, barswall.scene.startRoot, barswall.scene.goalRoot);
  ASSERT_TRUE(wall.has_value());
  EXPECT_NEAR(wall->edge.x, kFaceX, 0.01);
  EXPECT_NEAR(wall->topGround, kWallTop, 0.01);
  EXPECT_NEAR(wall->wall.outward.x, -1.0, 1e-6);
  // bars3d's bars end over the landing: nothing in front of their last rung to climb.
  const Loaded bars3d = load("bars3d");
  const std::optional<MonkeyBars> landingBars = findMonkeyBars(*bars3d.env);
  ASSERT_TRUE(landingBars.has_value());
  EXPECT_FALSE(wallBeyondLastRung(*bars3d.env, *landingBars, bars3d.scene.startRoot, bars3d.scene.goalRoot).has_value());
}

TEST(SwingClimb3d, RouteTakesTheBarsAndTheWallAsOneLeg) {
  const Loaded barswall = load("barswall3d");
  const std::unique_ptr<CharacterModel> character = makeCharacter("humanoid", nullptr);
  std::vector<std::string> lines;
  const auto now = std::chrono::steady_clock::now();
  planRoute(*barswall.env, *character, PlannerParams{}, 1, now + std::chrono::seconds(30), now + std::chrono::seconds(30),
            [&](const std::string& line) { lines.push_back(line); });
  bool oneLeg = false;
  for (const std::string& line : lines)
    oneLeg |= line.rfind("route: 1 leg(s); swinging along the monkey bars", 0) == 0 &&
              line.find("onto the wall beyond") != std::string::npos;
  EXPECT_TRUE(oneLeg);
}

// From hanging on the last rung: a frame with both hands still on the rung and a foot on a
// jug of the wall; at the end all four limbs on the wall's holds; swing while only the hands
// hold, climb once a foot does; every held effector on its hold and no joint more than
// verify's 0.10 m from one frame to the next.
TEST(SwingClimb3d, FeetThenHandsGoFromTheLastRungOntoTheWall) {
  const Loaded barswall = load("barswall3d");
  const std::unique_ptr<CharacterModel> character = makeCharacter("humanoid", nullptr);
  const std::optional<MonkeyBars> bars = findMonkeyBars(*barswall.env);
  ASSERT_TRUE(bars.has_value());
  const std::optional<FoundWall> wall =
      wallBeyondLastRung(*barswall.env, *bars, barswall.scene.startRoot, barswall.scene.goalRoot);
  ASSERT_TRUE(wall.has_value());
  const PlannerParams params;
  const PlanResult hung = planSwingToLastRung(*barswall.env, *character, params, *bars, nullptr, 1,
                                              std::chrono::steady_clock::now() + std::chrono::seconds(30), nullptr);
  ASSERT_TRUE(hung.report.solved) << hung.report.failureReason;
  const MotionFrame& hanging = hung.motion.frames.back();
  const std::array<int, 2>& last = bars->rungs.back();
  ASSERT_EQ(holdOf(hanging, kLeftHand), last[0]);
  ASSERT_EQ(holdOf(hanging, kRightHand), last[1]);
  ASSERT_EQ(holdOf(hanging, kLeftFoot), -1);
  ASSERT_EQ(holdOf(hanging, kRightFoot), -1);

  std::string failure;
  const std::vector<GraspPoint>& grasps = hung.motion.grasps;
  const std::vector<MotionFrame> onto =
      barsOntoWallFrames(grasps, *character, *barswall.env->collision, wall->wall, hanging, 0, failure);
  ASSERT_FALSE(onto.empty()) << failure;
  bool rungAndJug = false;
  const MotionFrame* before = &hanging;
  for (const MotionFrame& frame : onto) {
    const bool onRung = holdOf(frame, kLeftHand) == last[0] && holdOf(frame, kRightHand) == last[1];
    bool footOnWall = false;
    for (int foot : {kLeftFoot, kRightFoot}) {
      const int h = holdOf(frame, foot);
      footOnWall |= h >= 0 && footHold(grasps[std::size_t(h)], wall->wall) && grasps[std::size_t(h)].p.x > kFaceX - 0.3;
    }
    rungAndJug |= onRung && footOnWall;
    EXPECT_EQ(frame.mode, footOnWall || holdOf(frame, kLeftFoot) >= 0 || holdOf(frame, kRightFoot) >= 0 ? Mode::Climb : Mode::Swing);
    for (const Contact& c : frame.contacts) {
      const int joint = character->skeleton().effectors[std::size_t(c.effector)].joint;
      EXPECT_LT(glm::length(frame.jointsWorld[std::size_t(joint)] - grasps[std::size_t(c.grasp)].p), 0.01);
    }
    double step = 0.0;
    for (std::size_t j = 0; j < frame.jointsWorld.size(); ++j)
      step = std::max(step, glm::length(frame.jointsWorld[j] - before->jointsWorld[j]));
    EXPECT_LE(step, 0.10);
    before = &frame;
  }
  EXPECT_TRUE(rungAndJug);
  const MotionFrame& end = onto.back();
  for (int hand : {kLeftHand, kRightHand}) {
    const int h = holdOf(end, hand);
    ASSERT_GE(h, 0);
    EXPECT_TRUE(handHold(grasps[std::size_t(h)], wall->wall));
  }
  for (int foot : {kLeftFoot, kRightFoot}) {
    const int h = holdOf(end, foot);
    ASSERT_GE(h, 0);
    EXPECT_TRUE(footHold(grasps[std::size_t(h)], wall->wall));
  }
}

// Seeds 1 and 2: solved and verified; segments walk (reaching up), swing, climb, walk (no
// free fall, no walk between the bars and the wall); a frame with both hands on a rung and a
// foot on a jug of the wall; the last frame standing on the ledge on both feet.
TEST(SwingClimb3d, Barswall3dPlansSwingThenClimbAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ScenePlan plan = testing::planWithSeed(kMeshes + "barswall3d/scene.json", seed);
    ASSERT_TRUE(testing::solvedAndVerified(plan));
    EXPECT_EQ(testing::segmentModes(plan.result.report),
              (std::vector<Mode>{Mode::Walk, Mode::Swing, Mode::Climb, Mode::Walk}));
    const Motion& motion = plan.result.motion;
    bool rungAndJug = false;
    for (const MotionFrame& frame : motion.frames) {
      const int left = holdOf(frame, kLeftHand), right = holdOf(frame, kRightHand);
      const bool onRung = left >= 0 && right >= 0 && motion.grasps[std::size_t(left)].n.y < -0.7 &&
                          motion.grasps[std::size_t(right)].n.y < -0.7;
      for (int foot : {kLeftFoot, kRightFoot}) {
        const int h = holdOf(frame, foot);
        rungAndJug |= onRung && h >= 0 && std::abs(motion.grasps[std::size_t(h)].p.x - (kFaceX - 0.22)) < 0.03;
      }
    }
    EXPECT_TRUE(rungAndJug);
    const MotionFrame& end = motion.frames.back();
    for (int foot : {kLeftFoot, kRightFoot}) {
      const int h = holdOf(end, foot);
      ASSERT_GE(h, 0);
      EXPECT_NEAR(motion.grasps[std::size_t(h)].p.y, kWallTop, 0.02);
      EXPECT_GT(motion.grasps[std::size_t(h)].p.x, kFaceX);
    }
  }
}

}  // namespace
}  // namespace clamber
