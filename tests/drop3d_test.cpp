// Falls in 3D at g and the step-off (src/planner/FreeFall.h, src/legs/Fall3d.h,
// src/legs/walk/StepOff.h): the free-fall rule worked out by hand; the falls of bars3d and
// ledgedown3d measured in their planned frames against g t^2 / 2; which rims are stepped off
// (a rule over heights); stepoff3d and lowerdown3d planned end to end over two seeds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/legs/walk/StepOff.h"
#include "src/motion/Motion.h"
#include "src/planner/FreeFall.h"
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

const std::string kMeshes = std::string(CLAMBER_SOURCE_DIR) + "/meshes/";
// A planned fall's root heights agree with g t^2 / 2 this closely (motion.json keeps every
// coordinate to about 1e-6 m; the rule is exact) [m].
constexpr double kFallTolerance = 1e-3;

// At 30 fps frame k of a fall is 0.5 * 9.81 * (k / 30)^2 = 0.00545 k^2 m down; frame k moves
// 0.00545 (2k - 1) m, at most 0.099 m up to k = 9 (0.0926 m), so 30 fps shows 0.4414 m of
// whole frames plus a last frame of 0.099 m: 0.5404 m. At 60 fps the same reasoning gives
// k <= 36 (0.0974 m): 0.5 * 9.81 * (36/60)^2 + 0.099 = 1.8648 m.
TEST(FreeFall, LongestFallAndRateByHand) {
  EXPECT_NEAR(fallenAfter(0.3), 0.441450, 1e-6);
  EXPECT_NEAR(longestFall(30.0), 0.441450 + 0.099, 1e-6);
  EXPECT_NEAR(longestFall(60.0), 1.765800 + 0.099, 1e-6);
  EXPECT_EQ(fallRate(0.44, 30.0, 30.0), 30.0);  // bars3d's, ledgedown3d's drop
  EXPECT_EQ(fallRate(0.52, 30.0, 30.0), 60.0);  // within 3 cm of 0.54 m: not at 30 fps
  EXPECT_EQ(fallRate(0.8, 30.0, 30.0), 60.0);   // stepoff3d's rim
  EXPECT_EQ(fallRate(0.8, 30.0, 90.0), 90.0);   // never below the rate already chosen
  EXPECT_EQ(fallRate(100.0, 30.0, 30.0), 0.0);  // no rate up to 240 fps shows it
}

// The first run of free frames of `motion`, as [first, last].
std::pair<std::size_t, std::size_t> freeRun(const Motion& motion) {
  std::size_t first = 0;
  while (first < motion.frames.size() && motion.frames[first].mode != Mode::Free) ++first;
  std::size_t last = first;
  while (last + 1 < motion.frames.size() && motion.frames[last + 1].mode == Mode::Free) ++last;
  return {first, last};
}

// The fall in the planned frames: the frame before the run holds on and is t = 0 at rest;
// free frame k (1, 2, ...) holds nothing and its pelvis lies fallenAfter(k / fps) below; the
// frame after the run stands on both feet; over the frames after it the pelvis goes on down
// (the knees bend, the hip-to-ankle distance shorter) by 8 cm at least before it rises again.
void expectFallAtG(const Motion& motion, const std::string& what) {
  const auto [first, last] = freeRun(motion);
  ASSERT_LT(first, motion.frames.size()) << what;
  ASSERT_GT(first, 0u) << what;
  EXPECT_GE(last - first + 1, 6u) << what;
  EXPECT_FALSE(motion.frames[first - 1].contacts.empty()) << what;
  const double y0 = motion.frames[first - 1].jointsWorld[0].y;
  for (std::size_t f = first; f <= last; ++f) {
    const double t = double(f - first + 1) / motion.fps;
    EXPECT_TRUE(motion.frames[f].contacts.empty()) << what << " frame " << f;
    EXPECT_NEAR(y0 - motion.frames[f].jointsWorld[0].y, 0.5 * 9.81 * t * t, kFallTolerance) << what << " frame " << f;
  }
  const MotionFrame& landed = motion.frames[last + 1];
  int feet = 0;
  for (const Contact& c : landed.contacts) feet += !isHand(c.effector);
  EXPECT_EQ(feet, 2) << what;
  // Lower than the fall's last frame, by less than that frame's own drop would take it (the
  // feet touched: slowing down).
  const double lastDrop = motion.frames[last - 1].jointsWorld[0].y - motion.frames[last].jointsWorld[0].y;
  EXPECT_LT(landed.jointsWorld[0].y, motion.frames[last].jointsWorld[0].y) << what;
  double lowest = landed.jointsWorld[0].y;
  std::size_t bottom = last + 1;
  for (std::size_t f = last + 1; f < std::min(motion.frames.size(), last + 40); ++f)
    if (motion.frames[f].jointsWorld[0].y < lowest) lowest = motion.frames[f].jointsWorld[0].y, bottom = f;
  EXPECT_GT(landed.jointsWorld[0].y - lowest, 0.08) << what;
  EXPECT_LT(motion.frames[last].jointsWorld[0].y - landed.jointsWorld[0].y, lastDrop + 0.099) << what;
  // The knees bent at the bottom: each hip nearer its ankle than at touchdown.
  const Skeleton& skeleton = motion.skeleton;
  for (const char* side : {"l_", "r_"}) {
    int hip = -1, ankle = -1;
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      if (skeleton.joints[j].name == std::string(side) + "hip") hip = int(j);
      if (skeleton.joints[j].name == std::string(side) + "ankle") ankle = int(j);
    }
    ASSERT_GE(hip, 0);
    ASSERT_GE(ankle, 0);
    auto span = [&](std::size_t f) {
      return glm::length(motion.frames[f].jointsWorld[std::size_t(hip)] - motion.frames[f].jointsWorld[std::size_t(ankle)]);
    };
    EXPECT_LT(span(bottom), span(last + 1) - 0.05) << what << " " << side;
  }
}

// bars3d's drop off the last rung and ledgedown3d's off a full hang, seeds 1 and 2: planned,
// verified, at 30 fps, falling at g frame by frame, landing on bent knees.
TEST(Fall3d, Bars3dAndLedgedown3dFallAtGAndLandOnBentKnees) {
  for (const std::string name : {"bars3d", "ledgedown3d"})
    for (unsigned long long seed : {1ull, 2ull}) {
      const std::string what = name + " seed " + std::to_string(seed);
      const ScenePlan plan = planWithSeed(kMeshes + name + "/scene.json", seed);
      ASSERT_TRUE(solvedAndVerified(plan)) << what;
      EXPECT_EQ(plan.result.motion.fps, 30.0) << what;
      expectFallAtG(plan.result.motion, what);
    }
}

// stepoff3d's two boxes with the ledge `height` high: a smooth face at x = 2, the start on the
// top, the goal on the ground 2 m out.
fs::path rimScene(const std::string& name, double height) {
  const fs::path folder = testing::scratchFolder(name);
  std::ofstream(folder / "rim.obj") << testing::boxObj(-1, -0.5, -2, 7, 0, 2, 0) +
                                           testing::boxObj(-1, 0, -2, 2.0, height, 2, 8);
  const json scene = {{"format", "clamber.scene/1"},
                      {"space", "3d"},
                      {"environment", {{"mesh", "rim.obj"}, {"up", "+y"}, {"scale", 1.0}}},
                      {"character", "humanoid"},
                      {"start", {{"root", {0.4, height + 0.9, 0.0}}, {"mode", "walk"}}},
                      {"goal", {{"root", {4.0, 0.9, 0.0}}, {"tolerance", 0.3}}},
                      {"grasps", "auto"},
                      {"planner", {{"seed", 1}, {"time_limit_s", 20}, {"voxel", 0.1}}}};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  return folder / "scene.json";
}

std::vector<FoundStepOff> stepOffsIn(const std::string& path) {
  const Scene scene = loadScene(path);
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  return findStepOffsAhead(*environment, scene.startRoot, scene.goalRoot);
}

// The rule over heights: rims of 0.6, 0.8 and 1.0 m are stepped off (the edge at x = 2 to a
// millimetre, facing +x, the grounds at the rim's height and 0); 0.3 m is the walker's step
// down, 1.2 m and 2.4 m are too high (a lower-down, a lower-off).
TEST(StepOff, WhichRimsQualify) {
  for (double height : {0.6, 0.8, 1.0}) {
    const std::vector<FoundStepOff> found = stepOffsIn(rimScene("stepoff_" + std::to_string(int(height * 10)), height).string());
    ASSERT_EQ(found.size(), 1u) << height;
    EXPECT_NEAR(found[0].edge.x, 2.0, 0.002) << height;
    EXPECT_NEAR(found[0].outward.x, 1.0, 1e-9) << height;
    EXPECT_NEAR(found[0].topGround, height, 1e-3) << height;
    EXPECT_NEAR(found[0].landingGround, 0.0, 1e-3) << height;
    EXPECT_NEAR(found[0].along, 1.6, 0.002) << height;
    EXPECT_NEAR(stepOffFall(found[0]), height, 1e-3) << height;
  }
  for (double height : {0.3, 1.2, 2.4})
    EXPECT_TRUE(stepOffsIn(rimScene("stepoff_" + std::to_string(int(height * 10)), height).string()).empty()) << height;
}

// stepoff3d over two seeds: solved and verified at 60 fps (a 0.8 m fall needs it); walk, free,
// walk; the last frame before the fall stands on the rear foot alone on the top (the lead foot
// out over the drop), the fall at g with both feet landing on the ground at once, the feet's
// fall at most 1 m; the lead foot the seed's (1: left, 2: right); the goal reached.
TEST(StepOff, Stepoff3dStepsOffFallsAtGAndWalksOn) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const std::string what = "stepoff3d seed " + std::to_string(seed);
    const ScenePlan plan = planWithSeed(kMeshes + "stepoff3d/scene.json", seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << what;
    const Motion& motion = plan.result.motion;
    EXPECT_EQ(motion.fps, 60.0) << what;
    EXPECT_EQ(segmentModes(plan.result.report), (std::vector<Mode>{Mode::Walk, Mode::Free, Mode::Walk})) << what;
    expectFallAtG(motion, what);
    const auto [first, last] = freeRun(motion);
    const MotionFrame& release = motion.frames[first - 1];
    ASSERT_EQ(release.contacts.size(), 1u) << what;
    const int rear = release.contacts[0].effector;
    EXPECT_EQ(rear, seed == 1 ? int(kRightFoot) : int(kLeftFoot)) << what;
    EXPECT_NEAR(motion.grasps[std::size_t(release.contacts[0].grasp)].p.y, 0.8, 0.01) << what;
    const int leadJoint = motion.skeleton.effectors[std::size_t(rear == kLeftFoot ? kRightFoot : kLeftFoot)].joint;
    EXPECT_GT(release.jointsWorld[std::size_t(leadJoint)].x, 2.0) << what;  // over the drop
    for (const Contact& c : motion.frames[last + 1].contacts)
      EXPECT_NEAR(motion.grasps[std::size_t(c.grasp)].p.y, 0.0, 0.01) << what;
    for (int foot : {kLeftFoot, kRightFoot}) {
      const int joint = motion.skeleton.effectors[std::size_t(foot)].joint;
      EXPECT_LE(release.jointsWorld[std::size_t(joint)].y - motion.frames[last + 1].jointsWorld[std::size_t(joint)].y, 1.0)
          << what;
    }
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - plan.environment->scene.goalRoot),
              plan.environment->scene.goalTolerance) << what;
  }
}

// lowerdown3d (a 1.3 m rim: lowered to stand) over two seeds: solved and verified at 30 fps;
// walk, climb, walk, with no free frame (no fall); some frame holds the rim with both hands
// (at its height) and stands on the ground with both feet; the goal reached.
TEST(LowerOff, Lowerdown3dLowersToStandWithoutAFall) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const std::string what = "lowerdown3d seed " + std::to_string(seed);
    const ScenePlan plan = planWithSeed(kMeshes + "lowerdown3d/scene.json", seed);
    ASSERT_TRUE(solvedAndVerified(plan)) << what;
    const Motion& motion = plan.result.motion;
    EXPECT_EQ(motion.fps, 30.0) << what;
    EXPECT_EQ(segmentModes(plan.result.report), (std::vector<Mode>{Mode::Walk, Mode::Climb, Mode::Walk})) << what;
    int standingOnRim = 0;
    for (const MotionFrame& frame : motion.frames) {
      EXPECT_NE(frame.mode, Mode::Free) << what;
      int handsOnRim = 0, feetOnGround = 0;
      for (const Contact& c : frame.contacts) {
        const double y = motion.grasps[std::size_t(c.grasp)].p.y;
        if (isHand(c.effector)) handsOnRim += std::abs(y - 1.3) < 0.01;
        else feetOnGround += std::abs(y) < 0.01;
      }
      standingOnRim += handsOnRim == 2 && feetOnGround == 2;
    }
    EXPECT_GT(standingOnRim, 0) << what;
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - plan.environment->scene.goalRoot),
              plan.environment->scene.goalTolerance) << what;
  }
}

}  // namespace
}  // namespace clamber
