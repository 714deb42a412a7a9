// `verify` in 3D: every check of CONTRACT.md against the mesh itself, on a hand-made walk
// (tests/support/Walker3d.h). The walk passes on a floor and through rooms3d's doorway;
// each defect — a link through a wall, a joint path through a wall, a floating contact,
// skating, a link changing length, a knee bent backwards — fails with its one-line reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/Collision.h"
#include "src/motion/Verify.h"
#include "tests/support/RunClamber.h"
#include "tests/support/Walker3d.h"
#include "tests/support/VerifyLines.h"

namespace clamber {
namespace {

using glm::dvec3;
using testing::Walk3dOptions;
using testing::walker3dMotion;

// A closed axis-aligned box, outward-wound (12 triangles), appended to `mesh`.
void addBox(TriangleMesh& mesh, const dvec3& lower, const dvec3& upper) {
  const unsigned base = unsigned(mesh.vertices.size());
  for (int i = 0; i < 8; ++i)
    mesh.vertices.push_back(glm::vec3(i & 1 ? upper.x : lower.x, i & 2 ? upper.y : lower.y, i & 4 ? upper.z : lower.z));
  const unsigned faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh.triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

// A 3D world of closed boxes: a floor x [-1, 6], top at y = 0, plus `extra`.
std::unique_ptr<Environment> floorWorld(const std::vector<std::pair<dvec3, dvec3>>& extra = {}) {
  auto environment = std::make_unique<Environment>();
  environment->scene.path = "world3d.json";
  environment->scene.space = Space::Spatial;
  addBox(environment->mesh, {-1, -0.2, -2}, {6, 0, 2});
  for (const auto& [lower, upper] : extra) addBox(environment->mesh, lower, upper);
  environment->collision = std::make_unique<CollisionWorld>(environment->mesh);
  environment->solidsClosed = analyseMesh(environment->mesh).closed();
  return environment;
}

using testing::describe;
using testing::hasLine;
using testing::verifyWithEnds;

TEST(Verify3d, HandMadeWalkPasses) {
  auto world = floorWorld();
  ASSERT_TRUE(world->solidsClosed);
  const Motion motion = walker3dMotion();
  ASSERT_GT(motion.frames.size(), 100u);
  const VerifyResult result = verifyWithEnds(*world, motion);
  EXPECT_TRUE(result.passed) << describe(result);
  EXPECT_LT(result.maxPenetration, 0.01);
  EXPECT_EQ(result.maxContactDrift, 0.0);
}

TEST(Verify3d, WalkAlongAnotherDirectionPasses) {
  auto world = floorWorld();
  Walk3dOptions options;
  options.start = {0.5, 0.95, -1.0};
  options.direction = {1.0, 0.0, 0.8};
  options.steps = 5;
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion(options));
  EXPECT_TRUE(result.passed) << describe(result);
}

// A thin bar at chest height across the path: the spine and upper arms pass through it while
// every joint stays above or below it (no joint path crosses it).
TEST(Verify3d, LinkThroughAWallFailsCollision) {
  auto world = floorWorld({{{1.0, 1.19, -2}, {1.04, 1.21, 2}}});
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion());
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"collision"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "collision: spine penetrates by")) << describe(result);
  EXPECT_FALSE(hasLine(result, "passes through the surface")) << describe(result);
}

// A pane of glass 5 mm thick across the path: every joint's path crosses it between frames.
TEST(Verify3d, JointPathThroughAWallFailsCollision) {
  auto world = floorWorld({{{1.0, 0.0, -2}, {1.005, 2.5, 2}}});
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion());
  EXPECT_FALSE(result.passed);
  EXPECT_TRUE(hasLine(result, "collision: joint pelvis passes through the surface since frame")) << describe(result);
  EXPECT_TRUE(hasLine(result, "collision: joint head passes through the surface since frame")) << describe(result);
}

// A solid block the walk ends inside: its last capsules are buried, out of reach of the
// surface distance, and only the inside test of a closed mesh sees them.
TEST(Verify3d, LinkBuriedInAClosedSolidFailsCollision) {
  auto world = floorWorld({{{1.0, 0.0, -2}, {5.0, 2.5, 2}}});
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion());
  EXPECT_FALSE(result.passed);
  EXPECT_TRUE(hasLine(result, "is inside a solid")) << describe(result);
}

// The whole walk 5 cm above the floor: feet "hold" grasps in mid-air.
TEST(Verify3d, FloatingContactFailsContacts) {
  auto world = floorWorld();
  Walk3dOptions options;
  options.start.y += 0.05;
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion(options));
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"contacts"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 0: contacts: grasp 0 lies 0.0500 m from the surface")) << describe(result);
}

TEST(Verify3d, SkatingFailsContacts) {
  auto world = floorWorld();
  Walk3dOptions options;
  options.skatePerFrame = 0.001;
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion(options));
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"contacts"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 3: contacts: l_foot has slid 0.0030 m on grasp 0 since the contact began"))
      << describe(result);
}

TEST(Verify3d, LinkLengthChangeFailsKinematics) {
  auto world = floorWorld();
  Motion motion = walker3dMotion();
  motion.frames[40].jointsWorld[2].y += 0.004;  // the head stretches by 4 mm for one frame
  const VerifyResult result = verifyWithEnds(*world, motion);
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"kinematics"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 40: kinematics: link head is 0.2540 m long, the skeleton says 0.2500 m"))
      << describe(result);
}

TEST(Verify3d, KneeBentBackwardsFailsLimits) {
  auto world = floorWorld();
  Walk3dOptions options;
  options.kneeBackward = true;
  const VerifyResult result = verifyWithEnds(*world, walker3dMotion(options));
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"limits"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "limits: l_knee is at")) << describe(result);
}

TEST(Verify3d, EndsAreCheckedAgainstTheScene) {
  auto world = floorWorld();
  const Motion motion = walker3dMotion();
  world->scene.startRoot = motion.frames.front().jointsWorld[0] + dvec3(0, 0, 0.05);
  world->scene.goalRoot = motion.frames.back().jointsWorld[0] + dvec3(1.0, 0, 0);
  world->scene.goalTolerance = 0.3;
  VerifyOptions options;
  options.linesPerCheck = 100;
  const VerifyResult result = verifyMotion(*world, motion, options);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{"ends"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 0: ends: the root is 0.0500 m from the scene's start")) << describe(result);
  EXPECT_TRUE(hasLine(result, "ends: the root is 1.0000 m from the goal (tolerance 0.3000 m)")) << describe(result);
}

// ---------------------------------------------------------------- clamber verify on rooms3d

// A scene over a bundled mesh whose start and goal are the walk's ends.
std::string sceneOver(const std::filesystem::path& folder, const Motion& motion, const std::string& mesh) {
  const dvec3 start = motion.frames.front().jointsWorld[0], goal = motion.frames.back().jointsWorld[0];
  const nlohmann::json scene = {
      {"format", "clamber.scene/1"},
      {"space", "3d"},
      {"environment", {{"mesh", std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + mesh}, {"up", "+y"}}},
      {"character", "humanoid"},
      {"start", {{"root", {start.x, start.y, start.z}}, {"mode", "walk"}}},
      {"goal", {{"root", {goal.x, goal.y, goal.z}}, {"tolerance", 0.3}}},
      {"grasps", "auto"}};
  const std::string path = (folder / "scene.json").string();
  std::ofstream(path) << scene.dump(2);
  return path;
}

std::string roomsScene(const std::filesystem::path& folder, const Motion& motion) {
  return sceneOver(folder, motion, "rooms3d/rooms.obj");
}

TEST(Verify3dCommand, WalkThroughTheDoorwayOfRooms3dPasses) {
  using namespace clamber::testing;
  const std::filesystem::path folder = scratchFolder("verify3d_doorway");
  Walk3dOptions options;
  options.start = {3.0, 0.95, 4.0};  // room 1; the doorway is x 5.0-5.2, z 3.55-4.45
  options.steps = 12;
  const Motion motion = walker3dMotion(options);
  ASSERT_GT(motion.frames.back().jointsWorld[0].x, 6.0);
  const std::string scene = roomsScene(folder, motion);
  std::ofstream(folder / "motion.json") << motionToJson(motion, WorldFrame{});
  const CliResult r = runClamber("verify " + shellQuote(scene) + " " + shellQuote((folder / "motion.json").string()));
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("verify: ok: " + std::to_string(motion.frames.size()) + " frames", 0), 0u) << r.out;
  std::filesystem::remove_all(folder);
}

TEST(Verify3dCommand, WalkThroughTheDividingWallOfRooms3dFails) {
  using namespace clamber::testing;
  const std::filesystem::path folder = scratchFolder("verify3d_wall");
  Walk3dOptions options;
  options.start = {3.0, 0.95, 2.0};  // beside the doorway: straight into the divider
  options.steps = 12;
  const Motion motion = walker3dMotion(options);
  const std::string scene = roomsScene(folder, motion);
  std::ofstream(folder / "motion.json") << motionToJson(motion, WorldFrame{});
  const CliResult r = runClamber("verify " + shellQuote(scene) + " " + shellQuote((folder / "motion.json").string()));
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("collision: l_thigh penetrates by"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("collision: l_thigh is inside a solid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames (collision)\n"), std::string::npos) << r.out;
  std::filesystem::remove_all(folder);
}

// crawl3d: walking up to the table passes; walking on into it (its top at 0.78-0.82 m, a
// walker's thighs at that height) does not.
TEST(Verify3dCommand, WalkingIntoCrawl3dsTableFails) {
  using namespace clamber::testing;
  const std::filesystem::path folder = scratchFolder("verify3d_table");
  for (int steps : {4, 9}) {
    Walk3dOptions options;
    options.start = {0.8, 0.95, 2.0};  // crawl3d's start; the table spans x 2.5-4.0
    options.steps = steps;
    const Motion motion = walker3dMotion(options);
    const std::string scene = sceneOver(folder, motion, "crawl3d/crawl.obj");
    std::ofstream(folder / "motion.json") << motionToJson(motion, WorldFrame{});
    const CliResult r = runClamber("verify " + shellQuote(scene) + " " + shellQuote((folder / "motion.json").string()));
    if (steps == 4) {
      EXPECT_EQ(r.exitCode, 0) << "ends at x " << motion.frames.back().jointsWorld[0].x << ": " << r.out << r.err;
    } else {
      EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
      EXPECT_NE(r.out.find("collision: r_thigh penetrates by"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("frames (collision)\n"), std::string::npos) << r.out;
    }
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace clamber
