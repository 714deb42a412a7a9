// The humanoid's route (src/route/RoutePlanner.h): course3d's obstacles found in order
// along the way, and course3d planned as one chain of legs — walk, crawl through the tunnel,
// climb the wall and top out, swing along the monkey bars, drop, walk — verified end to end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/legs/climb/ClimbRoute.h"
#include "src/planner/PlanScene.h"
#include "src/legs/swing/SwingPlanner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/RunClamber.h"

namespace clamber {
namespace {

using testing::CliResult;
using testing::runClamber;
using testing::scratchFolder;
using testing::shellQuote;

const std::string kCourse = std::string(CLAMBER_SOURCE_DIR) + "/meshes/course3d/scene.json";
// tools/make_scenes.py course3d: the climbing wall's face, its top (the ledge), the first
// rung of the monkey bars over the ledge, the tunnel's entrance.
constexpr double kFaceX = 12.0, kLedgeTop = 2.45, kFirstRungX = 14.05, kTunnelX = 6.5;
constexpr double kWalkPelvis = 0.88;  // PlannerParams::guide.walkPelvisHeight

// From the start the walls ahead are the tunnel block's front (no holds on it: no foot from
// which a hold sequence is in reach) and the climbing wall; from the ledge, monkey bars
// start 1.75 m on, entered standing 0.1 m before their first rung.
TEST(Route, Course3dObstaclesAreFoundInOrder) {
  const Scene scene = loadScene(kCourse);
  const std::unique_ptr<Environment> env = buildEnvironment(scene, false);
  const std::unique_ptr<CharacterModel> character = makeCharacter("humanoid", nullptr);
  const PlannerParams params;
  const std::vector<FoundWall> walls = findClimbWallsAhead(*env, scene.startRoot, scene.goalRoot);
  ASSERT_GE(walls.size(), 2u);
  EXPECT_NEAR(walls[0].edge.x, kTunnelX, 1e-6);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  EXPECT_FALSE(wallFoot(*env, *character, walls[0], params, end).has_value());
  const FoundWall* climbing = nullptr;
  for (const FoundWall& wall : walls)
    if (std::abs(wall.edge.x - kFaceX) < 1e-6) climbing = &wall;
  ASSERT_NE(climbing, nullptr);
  EXPECT_NEAR(climbing->wall.outward.x, -1.0, 1e-6);
  EXPECT_NEAR(climbing->topGround, kLedgeTop, 1e-3);
  EXPECT_NEAR(climbing->startGround, 0.0, 1e-3);
  const std::optional<glm::dvec3> foot = wallFoot(*env, *character, *climbing, params, end);
  ASSERT_TRUE(foot.has_value());
  EXPECT_NEAR(foot->x, kFaceX - 0.8, 1e-6);

  const glm::dvec3 onTop(kFaceX + 0.3, kLedgeTop + kWalkPelvis, 0.0);
  const std::optional<BarsAhead> bars = findMonkeyBarsAhead(*env, onTop, scene.goalRoot, kWalkPelvis);
  ASSERT_TRUE(bars.has_value());
  EXPECT_NEAR(bars->entry.x, kFirstRungX - 0.1, 0.03);
  EXPECT_NEAR(bars->entry.y, kLedgeTop + kWalkPelvis, 1e-3);
  EXPECT_EQ(bars->bars.rungs.size(), 11u);
  // There are no bars overhead standing at the start.
  EXPECT_FALSE(findMonkeyBars(*env).has_value());
}

std::vector<Mode> segmentModes(const PlanReport& report) {
  std::vector<Mode> modes;
  for (const MotionSegment& s : report.segments) modes.push_back(s.mode);
  return modes;
}

// course3d over one seed as `clamber plan` makes it: solved and verified (which checks the
// 0.10 m continuity across every seam between legs), all four modes, in the course's order.
TEST(Route, Course3dPlansWalkCrawlClimbSwingAndVerifies) {
  Scene scene = loadScene(kCourse);
  scene.planner.seed = 1;
  const auto started = std::chrono::steady_clock::now();
  const ScenePlan plan = planScene(scene, started, nullptr);
  const PlanReport& report = plan.result.report;
  ASSERT_TRUE(report.solved) << report.failureReason;
  EXPECT_TRUE(plan.check.passed) << (plan.check.failures.empty() ? "" : plan.check.failures[0]);
  const std::vector<Mode> expected{Mode::Walk, Mode::Crawl, Mode::Walk,  Mode::Climb,
                                   Mode::Walk, Mode::Swing, Mode::Free, Mode::Walk};
  EXPECT_EQ(segmentModes(report), expected);
  for (const char* mode : {"walk", "crawl", "climb", "swing"})
    EXPECT_NE(std::find(report.modesUsed.begin(), report.modesUsed.end(), mode), report.modesUsed.end()) << mode;
  // The crawl is in the tunnel, the climb at the wall, the swing beyond its top.
  const MotionSegment& crawl = report.segments[1];
  EXPECT_GT(crawl.rootLast.x, kTunnelX);
  EXPECT_LT(crawl.rootFirst.x, kFaceX);
  EXPECT_NEAR(report.segments[3].rootFirst.x, kFaceX - 0.6, 0.4);
  EXPECT_GT(report.segments[5].rootFirst.x, kFaceX);
  const Motion& motion = plan.result.motion;
  EXPECT_LE(glm::length(motion.frames.back().jointsWorld[0] - scene.goalRoot), scene.goalTolerance);
}

// A swing, then a climb (tests/route_scenes.py: bars3d's monkey bars over a pit, then
// climbwall3d's wall): the climb starts from the last frame of the walk after the drop, at
// the wall's foot; solved and verified.
TEST(Route, BarsThenWallPlansSwingThenClimbAndVerifies) {
  const auto folder = scratchFolder("route_barsthenwall");
  const std::string make = "python3 -B " + shellQuote(std::string(CLAMBER_SOURCE_DIR) + "/tests/route_scenes.py") + " " +
                           shellQuote(folder.string());
  ASSERT_EQ(std::system(make.c_str()), 0) << make;
  Scene scene = loadScene((folder / "barsthenwall" / "scene.json").string());
  const ScenePlan plan = planScene(scene, std::chrono::steady_clock::now(), nullptr);
  const PlanReport& report = plan.result.report;
  ASSERT_TRUE(report.solved) << report.failureReason;
  EXPECT_TRUE(plan.check.passed) << (plan.check.failures.empty() ? "" : plan.check.failures[0]);
  const std::vector<Mode> expected{Mode::Walk, Mode::Swing, Mode::Free, Mode::Walk, Mode::Climb, Mode::Walk};
  EXPECT_EQ(segmentModes(report), expected);
  EXPECT_LE(glm::length(plan.result.motion.frames.back().jointsWorld[0] - scene.goalRoot), scene.goalTolerance);
}

// A time limit too short for the whole chain: no path (exit 1), within the limit, and the
// reason names the leg that ran out.
TEST(Route, Course3dHonoursAShortTimeLimitAndNamesTheLeg) {
  const auto out = scratchFolder("route_short") / "out";
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult run = runClamber("plan " + shellQuote(kCourse) + " -o " + shellQuote(out.string()) +
                                   " --time-limit 2 --quiet");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(run.exitCode, 1) << run.err;
  // Which leg runs out depends on the machine's speed (quiet: the climb, leg 1; on a loaded
  // machine the walking guide takes longer first): the reason names one of the two.
  EXPECT_TRUE(std::regex_search(run.err, std::regex("leg [12] of 2 \\((climbing the wall|swinging)"))) << run.err;
  EXPECT_LT(seconds, 2.0 + 1.5) << run.err;  // the limit, and loading the scene and exiting
}

}  // namespace
}  // namespace clamber
