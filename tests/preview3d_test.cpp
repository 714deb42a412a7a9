// preview.svg for 3D scenes on a hand-made walk (tests/support/Walker3d.h) through rooms3d's
// doorway: a top view and a side view, each outlined by slices of the mesh, the character
// coloured by mode, only the grasps held.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "src/character/Character.h"
#include "src/motion/Preview.h"
#include "tests/support/RunClamber.h"
#include "tests/support/Walker3d.h"

namespace clamber {
namespace {

using glm::dvec3;

std::size_t countOf(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

// The walk of rooms3d's room 1 through the doorway into room 2, frames 100-160 marked crawl
// (for the colours only), in an environment built from the bundled mesh.
struct DoorwayWalk {
  Motion motion;
  std::unique_ptr<Environment> environment;
};

// The walk of `options` in rooms3d, the scene's ends its first and last pelvis.
DoorwayWalk walkInRooms(const testing::Walk3dOptions& options) {
  DoorwayWalk walk;
  walk.motion = testing::walker3dMotion(options);
  const std::filesystem::path folder = testing::scratchFolder("preview3d");
  const dvec3 start = walk.motion.frames.front().jointsWorld[0], goal = walk.motion.frames.back().jointsWorld[0];
  const nlohmann::json scene = {
      {"format", "clamber.scene/1"},
      {"space", "3d"},
      {"environment", {{"mesh", std::string(CLAMBER_SOURCE_DIR) + "/meshes/rooms3d/rooms.obj"}}},
      {"character", "humanoid"},
      {"start", {{"root", {start.x, start.y, start.z}}}},
      {"goal", {{"root", {goal.x, goal.y, goal.z}}, {"tolerance", 0.3}}},
      {"grasps", "auto"}};
  std::ofstream(folder / "doorway.json") << scene.dump();
  walk.environment = buildEnvironment(loadScene((folder / "doorway.json").string()), false);
  std::filesystem::remove_all(folder);
  return walk;
}

DoorwayWalk doorwayWalk() {
  testing::Walk3dOptions options;
  options.start = {2.0, 0.95, 4.0};
  options.steps = 14;
  DoorwayWalk walk = walkInRooms(options);
  for (std::size_t f = 100; f <= 160; ++f) walk.motion.frames[f].mode = Mode::Crawl;
  return walk;
}

TEST(Preview3d, TopAndSideViewsWithSlicesCharacterAndGraspsHeld) {
  const DoorwayWalk walk = doorwayWalk();
  PreviewOptions options;
  options.everyNthFrame = 24;
  const std::string svg = previewSvg(*walk.environment, walk.motion, options);
  if (const char* keep = std::getenv("CLAMBER_KEEP_PREVIEW")) std::ofstream(keep) << svg;

  EXPECT_NE(svg.find("doorway - " + std::to_string(walk.motion.frames.size()) + " frames, one in 24 drawn, " +
                     std::to_string(walk.motion.grasps.size()) + " grasps held"),
            std::string::npos);
  // Top view: flat floor under the whole walk, so two cuts (knee and chest height).
  EXPECT_NE(svg.find("the mesh cut at y = 0.30, 1.20 m"), std::string::npos);
  // Side view: across the way (along x), from +z; the walk keeps to z = 4.
  EXPECT_NE(svg.find("side view from +z (x right, y up), the mesh cut at z = 4.00 m"), std::string::npos);
  EXPECT_EQ(countOf(svg, "<clipPath "), 2u);
  // Every cut meets the walls: a filled outline per slice (2 top + 1 side).
  EXPECT_EQ(countOf(svg, "fill-rule=\"evenodd\""), 3u);
  // Snapshots: frames 0, 24, ... and the last, in each of the two views.
  const std::size_t frames = walk.motion.frames.size();
  const std::size_t snapshots = (frames - 1) / 24 + 1 + ((frames - 1) % 24 != 0);
  EXPECT_EQ(countOf(svg, "<line "), 2 * snapshots * walk.motion.skeleton.links.size() + 5);
  EXPECT_GT(countOf(svg, "stroke=\"#7b3fa8\""), 2u);  // crawl frames, purple (legend + snapshots)
  // The grasps held, in both views (+ the three legend squares).
  EXPECT_EQ(countOf(svg, "width=\"6\" height=\"6\""), 2 * walk.motion.grasps.size());
}

// Holds the hands take are cut too: a hold from below (a bar's underside, 2 m up, 0.5 m beside
// the way) adds a top-view cut 5 cm above it and a side-view cut at its depth; a hold on a
// wall (normal along -x) adds only the side view's.
TEST(Preview3d, HandHoldsAddCutsWhereTheyAre) {
  DoorwayWalk walk = doorwayWalk();
  const std::size_t under = walk.motion.grasps.size();
  walk.motion.grasps.push_back({dvec3(5.0, 2.0, 4.5), dvec3(0, -1, 0), GraspType::Pendent, 1.0, -1});
  walk.motion.grasps.push_back({dvec3(6.0, 1.4, 3.2), dvec3(-1, 0, 0), GraspType::Pendent, 1.0, -1});
  walk.motion.frames[50].contacts.push_back({kLeftHand, int(under)});
  walk.motion.frames[60].contacts.push_back({kRightHand, int(under + 1)});
  const std::string svg = previewSvg(*walk.environment, walk.motion);
  EXPECT_NE(svg.find("the mesh cut at y = 0.30, 1.20, 2.05 m"), std::string::npos);
  // The hold depths' percentiles of {3.2, 4.5}: 3.20 and 4.50, both 0.1 m clear of the walk's 4.00.
  EXPECT_NE(svg.find("the mesh cut at z = 3.20, 4.00, 4.50 m"), std::string::npos);
  // A foot on a grasp adds nothing.
  DoorwayWalk feet = doorwayWalk();
  feet.motion.grasps.push_back({dvec3(5.0, 2.0, 4.5), dvec3(0, -1, 0), GraspType::Pendent, 1.0, -1});
  feet.motion.frames[50].contacts.push_back({kLeftFoot, int(feet.motion.grasps.size() - 1)});
  const std::string footSvg = previewSvg(*feet.environment, feet.motion);
  EXPECT_NE(footSvg.find("the mesh cut at y = 0.30, 1.20 m"), std::string::npos);
  EXPECT_NE(footSvg.find("the mesh cut at z = 4.00 m"), std::string::npos);
}

// A way along z (a traverse along a wall, say) is seen from its side: from -x, cut at the
// walk's x, and the pelvis drawn further right on the page as z grows.
TEST(Preview3d, SideViewLooksAcrossAWayAlongZ) {
  testing::Walk3dOptions options;
  options.start = {2.0, 0.95, 1.0};
  options.direction = {0.0, 0.0, 1.0};
  const DoorwayWalk walk = walkInRooms(options);
  const std::string svg = previewSvg(*walk.environment, walk.motion);
  EXPECT_NE(svg.find("side view from -x (z right, y up), the mesh cut at x = 2.00 m"), std::string::npos);
  // The ends in the side view: the start's circle, then the goal's; the goal (larger z) is right.
  const std::size_t ends = svg.find("<g id=\"ends\"", svg.find("<g id=\"side-view\">"));
  ASSERT_NE(ends, std::string::npos);
  auto cxAfter = [&](std::size_t from) {
    const std::size_t at = svg.find("cx=\"", from);
    return at == std::string::npos ? std::make_pair(-1.0, at) : std::make_pair(std::stod(svg.substr(at + 4)), at + 4);
  };
  const auto start = cxAfter(ends), goal = cxAfter(start.second);
  EXPECT_GT(goal.first, start.first + 100.0);  // 6 steps along z, over 100 pixels
}

// The top view's cut at knee height shows the doorway as a gap in the dividing wall: the
// wall's outline is interrupted between z = 3.55 and 4.45 (page y grows with z).
TEST(Preview3d, TopViewCutShowsTheDoorway) {
  const DoorwayWalk walk = doorwayWalk();
  const std::string svg = previewSvg(*walk.environment, walk.motion);
  const std::size_t slice = svg.find("<g id=\"top-view-slice-0\">");
  ASSERT_NE(slice, std::string::npos);
  const std::size_t end = svg.find("</g>", slice);
  const std::string path = svg.substr(slice, end - slice);
  // Two of the closed outlines are the divider's halves: the slice has several subpaths.
  EXPECT_GE(countOf(path, "M"), 4u) << path.substr(0, 400);
}

}  // namespace
}  // namespace clamber
