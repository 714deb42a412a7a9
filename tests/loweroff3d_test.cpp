// Lowering off a smooth ledge in `clamber plan` (src/legs/climb/LowerOff.h): which edges qualify
// (a small case: one ledge of several heights), and ledgedown3d planned end to end over two
// seeds (walk, climb over the rim to a hang, free fall, walk; verified).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/character/Character.h"
#include "src/legs/climb/LowerOff.h"
#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/Meshes.h"
#include "tests/support/PlannedScene.h"
#include "tests/support/RunClamber.h"

namespace clamber {
using clamber::testing::planWithSeed;
using clamber::testing::segmentModes;
using clamber::testing::solvedAndVerified;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kLedgeDown = std::string(CLAMBER_SOURCE_DIR) + "/meshes/ledgedown3d/scene.json";
const std::string kDownClimb = std::string(CLAMBER_SOURCE_DIR) + "/meshes/downclimb3d/scene.json";
const std::string kLedgeCw = std::string(CLAMBER_SOURCE_DIR) + "/meshes/ledgecw3d/scene.json";
constexpr double kFaceX = 2.0, kTop = 2.4;  // tools/make_scenes.py ledgedown3d

// ledgedown3d's two boxes with the ledge `height` high: a smooth face at x = 2, the start on
// the top, the goal on the ground 2 m out.
fs::path ledgeScene(const std::string& name, double height) {
  const fs::path folder = testing::scratchFolder(name);
  std::ofstream(folder / "ledge.obj") << testing::boxObj(-1, -0.5, -2, 7, 0, 2, 0) +
                                             testing::boxObj(-1, 0, -2, kFaceX, height, 2, 8);
  const json scene = {{"format", "clamber.scene/1"},
                      {"space", "3d"},
                      {"environment", {{"mesh", "ledge.obj"}, {"up", "+y"}, {"scale", 1.0}}},
                      {"character", "humanoid"},
                      {"start", {{"root", {0.6, height + 0.9, 0.0}}, {"mode", "walk"}}},
                      {"goal", {{"root", {4.0, 0.9, 0.0}}, {"tolerance", 0.3}}},
                      {"grasps", "auto"},
                      {"planner", {{"seed", 1}, {"time_limit_s", 20}, {"voxel", 0.1}}}};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  return folder / "scene.json";
}

std::vector<FoundLowerOff> lowerOffsIn(const std::string& path) {
  const Scene scene = loadScene(path);
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  const std::unique_ptr<CharacterModel> humanoid = makeCharacter("humanoid", nullptr);
  return findLowerOffsAhead(*environment, *humanoid, scene.startRoot, scene.goalRoot);
}

// The 2.4 m ledge is lowered off: its rim faces +x (along the way), two rim holds for the hands
// on the edge (the body facing the wall, -x, has its left hand on the +z side), the ground
// below at 0. At 1.2 m (a standing person's hands would not be above its head on the rim) it
// is lowered to stand, not hung from. Too shallow (0.3 m, 1.0 m: stepped off, StepOff.h) or too
// deep (3.5 m: the fall from a full hang would be more than 1 m) it is not; nor is a face with
// holds (downclimb3d: climbed down).
TEST(LowerOff, WhichEdgesQualify) {
  const std::vector<FoundLowerOff> found = lowerOffsIn(ledgeScene("loweroff_2_4", 2.4).string());
  ASSERT_EQ(found.size(), 1u);
  const FoundLowerOff& ledge = found[0];
  EXPECT_NEAR(ledge.wall.wall.outward.x, 1.0, 1e-6);
  EXPECT_NEAR(ledge.wall.edge.x, kFaceX, 1e-6);
  EXPECT_NEAR(ledge.wall.topGround, 2.4, 1e-3);
  EXPECT_NEAR(ledge.landingGround, 0.0, 1e-3);
  EXPECT_NEAR(ledge.along, 1.4, 0.15);
  const Scene scene = loadScene(ledgeScene("loweroff_2_4b", 2.4).string());
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  const glm::dvec3 left = environment->grasps[std::size_t(ledge.hands[0])].p;
  const glm::dvec3 right = environment->grasps[std::size_t(ledge.hands[1])].p;
  for (const glm::dvec3& hand : {left, right}) {
    EXPECT_NEAR(hand.x, kFaceX, 0.01);
    EXPECT_NEAR(hand.y, 2.4, 0.01);
  }
  EXPECT_GT(left.z - right.z, 0.12);  // facing -x, the left hand is on the +z side
  EXPECT_LT(left.z - right.z, 0.6);

  EXPECT_EQ(lowerOffsIn(ledgeScene("loweroff_1_8", 1.8).string()).size(), 1u);  // a hang on bent arms
  EXPECT_FALSE(lowerOffsIn(ledgeScene("loweroff_1_8b", 1.8).string())[0].lowersToStand);
  // 1.2 m: below the hang's rule, lowered to stand on the ground (no fall).
  const std::vector<FoundLowerOff> low = lowerOffsIn(ledgeScene("loweroff_1_2", 1.2).string());
  ASSERT_EQ(low.size(), 1u);
  EXPECT_TRUE(low[0].lowersToStand);
  EXPECT_FALSE(found[0].lowersToStand);
  for (double height : {0.3, 1.0, 3.5})
    EXPECT_TRUE(lowerOffsIn(ledgeScene("loweroff_" + std::to_string(int(height * 10)), height).string()).empty()) << height;
  EXPECT_TRUE(lowerOffsIn(kDownClimb).empty());
}

bool holdsWith(const MotionFrame& frame, bool hand) {
  return std::any_of(frame.contacts.begin(), frame.contacts.end(), [&](const Contact& c) { return isHand(c.effector) == hand; });
}

// ledgedown3d over two seeds: solved and verified; walk (to the edge, steps round), climb (the
// top-out reversed, the hang), free (the fall), walk (steps round, on to the goal). Some frame
// hangs on both hands on the rim with no foot on anything, its pelvis off the face and below
// the rim; the free frames hold nothing and fall from rest (each lower than the last, at
// most 1 m in all); the last frame stands on both feet on the ground at the goal.
TEST(LowerOff, Ledgedown3dLowersOffHangsDropsAndWalksOn) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const ScenePlan plan = planWithSeed(kLedgeDown, seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << "seed " << seed;
    const PlanReport& report = plan.result.report;
    EXPECT_EQ(report.modesUsed, (std::vector<std::string>{"walk", "climb", "free"})) << seed;
    ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Free, Mode::Walk})) << seed;
    const Motion& motion = plan.result.motion;
    for (std::size_t f = 0; f < report.segments[1].firstFrame; ++f)
      ASSERT_GT(motion.frames[f].jointsWorld[0].y, kTop) << seed << " " << f;

    int hanging = 0;
    for (std::size_t f = report.segments[1].firstFrame; f <= report.segments[1].lastFrame; ++f) {
      const MotionFrame& frame = motion.frames[f];
      if (holdsWith(frame, false) || frame.contacts.size() != 2) continue;
      for (const Contact& c : frame.contacts) EXPECT_NEAR(motion.grasps[std::size_t(c.grasp)].p.y, kTop, 0.01) << seed;
      if (frame.jointsWorld[0].y < kTop - 0.8) {
        ++hanging;
        EXPECT_GT(frame.jointsWorld[0].x, kFaceX + 0.12) << seed << " " << f;
      }
    }
    EXPECT_GT(hanging, 0) << seed;

    const MotionSegment& fall = report.segments[2];
    EXPECT_GE(fall.lastFrame - fall.firstFrame + 1, 3u) << seed;
    double last = motion.frames[fall.firstFrame - 1].jointsWorld[0].y;
    const double top = last;
    for (std::size_t f = fall.firstFrame; f <= fall.lastFrame; ++f) {
      EXPECT_TRUE(motion.frames[f].contacts.empty()) << seed << " " << f;
      EXPECT_LT(motion.frames[f].jointsWorld[0].y, last) << seed << " " << f;
      last = motion.frames[f].jointsWorld[0].y;
    }
    const MotionFrame& landed = motion.frames[fall.lastFrame + 1];
    EXPECT_LE(top - landed.jointsWorld[0].y, 1.0 + 1e-9) << seed;
    EXPECT_GT(top - landed.jointsWorld[0].y, 0.05) << seed;

    const MotionFrame& end = motion.frames.back();
    EXPECT_FALSE(holdsWith(end, true)) << seed;
    int feetOnGround = 0;
    for (const Contact& c : end.contacts) feetOnGround += !isHand(c.effector) && std::abs(motion.grasps[std::size_t(c.grasp)].p.y) < 0.01;
    EXPECT_EQ(feetOnGround, 2) << seed;
    EXPECT_LT(glm::length(end.jointsWorld[0] - plan.environment->scene.goalRoot), plan.environment->scene.goalTolerance) << seed;
  }
}

// ledgecw3d: ledgedown3d wound clockwise, every normal into its solid, as Quake III levels
// store their faces. Oriented solid by solid (geometry/Orientation.h), its rim has the hybrid
// holds the lower-off needs, found as on ledgedown3d; seed 1 is planned and verified, walk,
// climb, free, walk, with a frame hanging from both hands on the rim and nothing else. (Before,
// only the down-facing tops were flipped, each by itself: no hold on the rim, no path.)
TEST(LowerOff, LedgeWoundClockwiseIsLoweredOffAsTheOneWoundRight) {
  const std::vector<FoundLowerOff> found = lowerOffsIn(kLedgeCw);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].wall.wall.outward.x, 1.0, 1e-6);
  EXPECT_NEAR(found[0].wall.edge.x, kFaceX, 1e-6);
  const ScenePlan plan = planWithSeed(kLedgeCw, 1);
  ASSERT_TRUE(solvedAndVerified(plan));
  const PlanReport& report = plan.result.report;
  ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Free, Mode::Walk}));
  const Motion& motion = plan.result.motion;
  int hanging = 0;
  for (std::size_t f = report.segments[1].firstFrame; f <= report.segments[1].lastFrame; ++f) {
    const MotionFrame& frame = motion.frames[f];
    if (holdsWith(frame, false) || frame.contacts.size() != 2) continue;
    for (const Contact& c : frame.contacts) EXPECT_NEAR(motion.grasps[std::size_t(c.grasp)].p.y, kTop, 0.01) << f;
    hanging += frame.jointsWorld[0].y < kTop - 0.8;
  }
  EXPECT_GT(hanging, 0);
}

// A 1.8 m ledge: too low for a full hang, the hands on the rim above the head, so the hang is
// on bent arms with the soles a little above the ground, and the fall short (at least 0.12 m
// of the pelvis, kMinFall: less would put the straight legs into the ground) — planned and
// verified, walk, climb, free, walk.
TEST(LowerOff, LowLedgeHangsOnBentArmsAndDropsAShortWay) {
  const ScenePlan plan = planWithSeed(ledgeScene("loweroff_low", 1.8).string(), 1);
  ASSERT_TRUE(solvedAndVerified(plan));
  const PlanReport& report = plan.result.report;
  ASSERT_EQ(segmentModes(report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Free, Mode::Walk}));
  const Motion& motion = plan.result.motion;
  const MotionFrame& hang = motion.frames[report.segments[2].firstFrame - 1];
  const MotionFrame& landed = motion.frames[report.segments[2].lastFrame + 1];
  EXPECT_GE(hang.jointsWorld[0].y - landed.jointsWorld[0].y, 0.12 - 1e-6);
  EXPECT_LT(hang.jointsWorld[0].y - landed.jointsWorld[0].y, 0.3);
}

}  // namespace
}  // namespace clamber
