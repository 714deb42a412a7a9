// From monkey bars straight onto a climbing wall (src/legs/swing/SwingToClimb.h, issue 11
// item 2): on the bundled barswall3d the wall is found beyond the last rung (and on bars3d,
// whose bars end over a landing, none is); the route takes the bars and the wall as one
// obstacle; from hanging on the last rung the feet go onto the wall's jugs and then the hands
// onto its holds, every frame exact, clear and continuous; and barswall3d planned end to end
// over two seeds (walk, swing, climb, walk), verified. With the last rung 0.45 and 0.6 m from
// the face (tests/barswall_scenes.py) the wall is found and the feet and hands get onto it;
// at 0.6 m planned end to end over two seeds too, the climb passing the rung on the wall's side.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <utility>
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
#include "tests/support/RunClamber.h"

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

// barswall3d with its last rung `rungToFace` metres from the wall's face instead of 0.75 m
// (tests/barswall_scenes.py, from tools/make_scenes.py's barswall3d): its scene.json.
std::string nearerScene(double rungToFace) {
  char name[32];
  std::snprintf(name, sizeof name, "barswall3d-%03d", int(std::lround(100.0 * rungToFace)));
  const auto folder = testing::scratchFolder(name);
  char distance[16];
  std::snprintf(distance, sizeof distance, "%.2f", rungToFace);
  const std::string make = "python3 -B " + testing::shellQuote(std::string(CLAMBER_SOURCE_DIR) + "/tests/barswall_scenes.py") +
                           " " + testing::shellQuote(folder.string()) + " " + distance;
  EXPECT_EQ(std::system(make.c_str()), 0) << make;
  return (folder / name / "scene.json").string();
}

Loaded loadNearer(double rungToFace) {
  Loaded out{loadScene(nearerScene(rungToFace)), nullptr};
  out.env = buildEnvironment(out.scene, false);
  return out;
}

// The way from hanging on the last rung onto the wall whose face is at x = faceX (planned as
// the leg plans it, seed 1), checked: a frame with both hands still on the rung and a foot on
// a jug of the wall; at the end all four limbs on the wall's holds; swing while only the hands
// hold, climb once a foot does; every held effector on its hold and no joint more than
// verify's 0.10 m from one frame to the next. Returns the hanging frame and the frames after.
std::pair<MotionFrame, std::vector<MotionFrame>> expectOntoWall(const Loaded& scene, double faceX) {
  const std::unique_ptr<CharacterModel> character = makeCharacter("humanoid", nullptr);
  const std::optional<MonkeyBars> bars = findMonkeyBars(*scene.env);
  if (!bars) return ADD_FAILURE() << "no monkey bars", std::pair<MotionFrame, std::vector<MotionFrame>>{};
  const std::optional<FoundWall> wall = wallBeyondLastRung(*scene.env, *bars, scene.scene.startRoot, scene.scene.goalRoot);
  if (!wall) return ADD_FAILURE() << "no wall beyond the last rung", std::pair<MotionFrame, std::vector<MotionFrame>>{};
  EXPECT_NEAR(wall->edge.x, faceX, 0.01);
  const PlannerParams params;
  const PlanResult hung = planSwingToLastRung(*scene.env, *character, params, *bars, nullptr, 1,
                                              std::chrono::steady_clock::now() + std::chrono::seconds(30), nullptr);
  if (!hung.report.solved) return ADD_FAILURE() << hung.report.failureReason, std::pair<MotionFrame, std::vector<MotionFrame>>{};
  const MotionFrame& hanging = hung.motion.frames.back();
  const std::array<int, 2>& last = bars->rungs.back();
  EXPECT_EQ(holdOf(hanging, kLeftHand), last[0]);
  EXPECT_EQ(holdOf(hanging, kRightHand), last[1]);
  EXPECT_EQ(holdOf(hanging, kLeftFoot), -1);
  EXPECT_EQ(holdOf(hanging, kRightFoot), -1);

  std::string failure;
  const std::vector<GraspPoint>& grasps = hung.motion.grasps;
  const std::vector<MotionFrame> onto =
      barsOntoWallFrames(grasps, *character, *scene.env->collision, wall->wall, hanging, 0, failure);
  if (onto.empty()) return ADD_FAILURE() << failure, std::pair<MotionFrame, std::vector<MotionFrame>>{};
  bool rungAndJug = false;
  const MotionFrame* before = &hanging;
  for (const MotionFrame& frame : onto) {
    const bool onRung = holdOf(frame, kLeftHand) == last[0] && holdOf(frame, kRightHand) == last[1];
    bool footOnWall = false;
    for (int foot : {kLeftFoot, kRightFoot}) {
      const int h = holdOf(frame, foot);
      footOnWall |= h >= 0 && footHold(grasps[std::size_t(h)], wall->wall) && grasps[std::size_t(h)].p.x > faceX - 0.3;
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
    EXPECT_TRUE(h >= 0 && handHold(grasps[std::size_t(h)], wall->wall)) << "hand " << hand;
  }
  for (int foot : {kLeftFoot, kRightFoot}) {
    const int h = holdOf(end, foot);
    EXPECT_TRUE(h >= 0 && footHold(grasps[std::size_t(h)], wall->wall)) << "foot " << foot;
  }
  return {hanging, onto};
}

TEST(SwingClimb3d, FeetThenHandsGoFromTheLastRungOntoTheWall) { expectOntoWall(load("barswall3d"), kFaceX); }

// The last rung 0.45 m from the face: hanging straight below it, a knee bent to put the foot
// on the first row's jug meets the wall, so the hips swing back (the pelvis at least 5 cm
// further from the face, both hands still on the rung) before the first foot reaches over.
// 0.6 m: the same way onto the wall.
TEST(SwingClimb3d, FeetThenHandsGoOntoTheWallFromARungNearerTheFace) {
  for (double rungToFace : {0.45, 0.6}) {
    SCOPED_TRACE("rung " + std::to_string(rungToFace) + " m from the face");
    const auto [hanging, onto] = expectOntoWall(loadNearer(rungToFace), kLastRungX + rungToFace);
    if (rungToFace > 0.5 || onto.empty()) continue;
    double furthestBack = 0.0;
    for (const MotionFrame& frame : onto)
      if (holdOf(frame, kLeftFoot) < 0 && holdOf(frame, kRightFoot) < 0)
        furthestBack = std::max(furthestBack, hanging.jointsWorld[0].x - frame.jointsWorld[0].x);
    EXPECT_GE(furthestBack, 0.05);
  }
}

// Seeds 1 and 2: solved and verified; segments walk (reaching up), swing, climb, walk (no
// free fall, no walk between the bars and the wall); a frame with both hands on a rung and a
// foot on a jug of the wall; the last frame standing on the ledge on both feet.
void expectSwingThenClimbVerified(const std::string& scenePath, double faceX) {
  for (unsigned long long seed : {1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ScenePlan plan = testing::planWithSeed(scenePath, seed);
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
        rungAndJug |= onRung && h >= 0 && std::abs(motion.grasps[std::size_t(h)].p.x - (faceX - 0.22)) < 0.03;
      }
    }
    EXPECT_TRUE(rungAndJug);
    const MotionFrame& end = motion.frames.back();
    for (int foot : {kLeftFoot, kRightFoot}) {
      const int h = holdOf(end, foot);
      ASSERT_GE(h, 0);
      EXPECT_NEAR(motion.grasps[std::size_t(h)].p.y, kWallTop, 0.02);
      EXPECT_GT(motion.grasps[std::size_t(h)].p.x, faceX);
    }
  }
}

TEST(SwingClimb3d, Barswall3dPlansSwingThenClimbAndVerifies) {
  expectSwingThenClimbVerified(kMeshes + "barswall3d/scene.json", kFaceX);
}

// The last rung 0.6 m from the face: upright, the climbing head and shoulders rise into it;
// the trunk leans in past it (ClimbWall::trunkLean) and in the top-out the feet hang on the
// wall's side of it. (0.45 m: not yet, docs/planner.md.)
TEST(SwingClimb3d, RungNearerTheFacePlansSwingThenClimbAndVerifies) {
  expectSwingThenClimbVerified(nearerScene(0.6), kLastRungX + 0.6);
}

}  // namespace
}  // namespace clamber
