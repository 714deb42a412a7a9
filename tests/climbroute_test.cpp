// Climbing in `clamber plan` (src/legs/climb/ClimbRoute.h): the wall found between start and
// goal, the plan up climbwall3d end to end (walk, climb, walk; verified), and what a climb
// needs of its scene (a wall, holds in reach, a start at the wall's foot).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "src/motion/Motion.h"
#include "src/legs/climb/ClimbRoute.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/Meshes.h"
#include "tests/support/RunClamber.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::CliResult;
using testing::runClamber;
using testing::scratchFolder;
using testing::shellQuote;

const std::string kClimbWall = std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/scene.json";
constexpr double kFaceX = 1.0, kTop = 2.45;  // tools/make_scenes.py climbwall3d

bool holdsWithHand(const MotionFrame& frame) {
  for (const Contact& c : frame.contacts)
    if (isHand(c.effector)) return true;
  return false;
}

// The wall of climbwall3d: its face looks to -x (towards the start), its top is the ledge the
// goal stands on.
TEST(ClimbRoute, FindsTheWallBetweenStartAndGoal) {
  const std::unique_ptr<Environment> environment = buildEnvironment(loadScene(kClimbWall), false);
  const std::optional<FoundWall> found = findClimbWall(*environment);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->wall.outward.x, -1.0, 1e-6);
  EXPECT_NEAR(found->wall.topHeight, kTop, 1e-6);
  EXPECT_NEAR(found->edge.x, kFaceX, 1e-6);
  EXPECT_NEAR(found->startGround, 0.0, 1e-3);
  EXPECT_NEAR(found->topGround, kTop, 1e-3);
}

// climbwall3d over two seeds, as `clamber plan` makes it: solved and verified; the motion
// walks (standing, stepping up to the wall, the first hand reaching), climbs (a hand holds
// from the first grab to the top-out's hands-off), walks on from the top to the goal: three
// segments, the climb's frames all with a hand on a hold, the last walk on the top.
TEST(ClimbRoute, ClimbWall3dPlansWalkClimbWalkAndVerifies) {
  for (unsigned long long seed : {1ull, 2ull}) {
    Scene scene = loadScene(kClimbWall);
    scene.planner.seed = seed;
    const ScenePlan plan = planScene(scene, std::chrono::steady_clock::now(), nullptr);
    const PlanReport& report = plan.result.report;
    ASSERT_TRUE(report.solved) << "seed " << seed << ": " << report.failureReason;
    EXPECT_TRUE(plan.check.passed) << "seed " << seed << ": " << (plan.check.failures.empty() ? "" : plan.check.failures[0]);
    EXPECT_EQ(report.modesUsed, (std::vector<std::string>{"walk", "climb"})) << seed;
    EXPECT_EQ(report.modeChanges, 2u) << seed;
    ASSERT_EQ(report.segments.size(), 3u) << seed;
    EXPECT_EQ(report.segments[0].mode, Mode::Walk);
    EXPECT_EQ(report.segments[1].mode, Mode::Climb);
    EXPECT_EQ(report.segments[2].mode, Mode::Walk);
    const Motion& motion = plan.result.motion;
    for (std::size_t f = report.segments[1].firstFrame; f <= report.segments[1].lastFrame; ++f)
      ASSERT_TRUE(holdsWithHand(motion.frames[f])) << "seed " << seed << " frame " << f;
    // The last walk starts as the hands let go, both feet on the top, the pelvis pressed up
    // above it; it ends at the goal on the top.
    const MotionFrame& handsOff = motion.frames[report.segments[2].firstFrame];
    EXPECT_GT(handsOff.jointsWorld[0].y, kTop + 0.3) << seed;
    ASSERT_EQ(handsOff.contacts.size(), 2u) << seed;
    for (const Contact& c : handsOff.contacts) {
      EXPECT_FALSE(isHand(c.effector)) << seed;
      EXPECT_NEAR(motion.grasps[std::size_t(c.grasp)].p.y, kTop, 1e-3) << seed;
      EXPECT_GT(motion.grasps[std::size_t(c.grasp)].p.x, kFaceX) << seed;
    }
    EXPECT_GE(report.graspChanges, 14u) << seed;  // every stance's new hold, the feet on the top, the walk's steps
    EXPECT_LT(glm::length(motion.frames.back().jointsWorld[0] - scene.goalRoot), scene.goalTolerance) << seed;
  }
}

// A floor (top y = 0) and a block (x 2..5) `height` high with the goal on it: a bare wall
// with no holds but its top edge.
fs::path blockScene(const std::string& name, double height, double startX) {
  const fs::path folder = scratchFolder(name);
  std::ofstream(folder / "block.obj") << testing::boxObj(-3, -0.2, -2, 8, 0, 2, 0) + testing::boxObj(2, 0, -2, 5, height, 2, 8);
  const json scene = {{"format", "clamber.scene/1"},
                      {"space", "3d"},
                      {"environment", {{"mesh", "block.obj"}, {"up", "+y"}, {"scale", 1.0}}},
                      {"character", "humanoid"},
                      {"start", {{"root", {startX, 0.9, 0.0}}, {"mode", "walk"}}},
                      {"goal", {{"root", {3.5, height + 0.9, 0.2}}, {"tolerance", 0.3}}},
                      {"grasps", "auto"},
                      {"planner", {{"seed", 1}, {"time_limit_s", 20}, {"voxel", 0.1}}}};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  return folder / "scene.json";
}

// A climb needs holds between the ground and the top: a bare 1.8 m block has only its top
// edge, out of reach from the ground, so the plan finds no hold sequence (no path, exit 1),
// quickly.
TEST(ClimbRoute, BareWallWithoutHoldsHasNoClimb) {
  const fs::path scene = blockScene("climbroute_bare", 1.8, 1.2);
  const auto started = std::chrono::steady_clock::now();
  const CliResult run = runClamber("plan " + shellQuote(scene.string()) + " -o " +
                                   shellQuote((scene.parent_path() / "out").string()) + " --quiet");
  EXPECT_EQ(run.exitCode, 1) << run.err;
  EXPECT_NE(run.err.find("no hold sequence up the wall"), std::string::npos) << run.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 20.0);
}

// climbwall3d with the start 2.5 m out from the face and off to the side: the walking planner
// takes the humanoid to the wall's foot first, then it climbs, tops out and walks on; one
// motion, verified, still walk, climb, walk (the first walk now 1.5 m and more long).
TEST(ClimbRoute, StartFarFromTheWallWalksToItsFootFirst) {
  const fs::path folder = scratchFolder("climbroute_far");
  fs::copy_file(std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/climbwall3d.obj", folder / "climbwall3d.obj");
  json scene = json::parse(testing::slurpFile(kClimbWall));
  scene["start"]["root"] = {-1.5, 0.9, -0.6};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  const ScenePlan plan = planScene(loadScene((folder / "scene.json").string()), std::chrono::steady_clock::now(), nullptr);
  const PlanReport& report = plan.result.report;
  ASSERT_TRUE(report.solved) << report.failureReason;
  EXPECT_TRUE(plan.check.passed) << (plan.check.failures.empty() ? "" : plan.check.failures[0]);
  ASSERT_EQ(report.segments.size(), 3u);
  EXPECT_EQ(report.segments[0].mode, Mode::Walk);
  EXPECT_EQ(report.segments[1].mode, Mode::Climb);
  EXPECT_EQ(report.segments[2].mode, Mode::Walk);
  EXPECT_GT(glm::length(report.segments[0].rootLast - report.segments[0].rootFirst), 1.5);
}

// A start nearer the face than a standing place at its foot is refused (no path, the walking
// guide's reason kept).
TEST(ClimbRoute, StartAgainstTheWallIsTooNear) {
  const fs::path scene = blockScene("climbroute_near", 1.8, 1.65);
  const CliResult run = runClamber("plan " + shellQuote(scene.string()) + " -o " +
                                   shellQuote((scene.parent_path() / "out").string()) + " --quiet");
  EXPECT_EQ(run.exitCode, 1) << run.err;
  EXPECT_NE(run.err.find("no walkable route"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("too near to stand at its foot"), std::string::npos) << run.err;
}

// Where the goal's ground is not 1 m above the start's there is no wall to climb: the block
// scene with the goal beside the block keeps the walking planner's own answer.
TEST(ClimbRoute, NoWallWhereTheGoalIsOnTheSameGround) {
  const fs::path scene = blockScene("climbroute_flat", 1.8, 1.2);
  Scene loaded = loadScene(scene.string());
  loaded.goalRoot = glm::dvec3(1.2, 0.9, 1.5);
  const std::unique_ptr<Environment> environment = buildEnvironment(loaded, false);
  EXPECT_FALSE(findClimbWall(*environment).has_value());
}

}  // namespace
}  // namespace clamber
