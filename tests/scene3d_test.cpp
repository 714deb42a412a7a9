// Bad input for 3D scenes (issue 10): a 3D scene with a plane, a 2D character in a 3D scene
// and the reverse, a start or goal inside a solid — exit 2 with one line — and a start no
// character can stand at, checked by the planner through the CharacterModel interface.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "src/character/Planar10.h"
#include "src/planner/Planner.h"
#include "src/scene/Environment.h"
#include "tests/support/RunClamber.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::runClamber;
using testing::scratchFolder;
using testing::shellQuote;

// The bundled stairs3d scene (a closed mesh), written next to a copy of its mesh.
json stairsScene(const fs::path& folder) {
  const std::string source = std::string(CLAMBER_SOURCE_DIR) + "/meshes/stairs3d/";
  fs::copy_file(source + "stairs.obj", folder / "stairs.obj", fs::copy_options::overwrite_existing);
  std::ifstream in(source + "scene.json");
  return json::parse(in);
}

struct BadScene3d {
  const char* name;
  std::function<void(json&)> edit;
  const char* message;  // a part of the one line on stderr
};

class Scene3dBadInput : public ::testing::TestWithParam<BadScene3d> {};

// Both `plan` and `verify` refuse the scene with exit 2 and one line naming the element.
TEST_P(Scene3dBadInput, PlanAndVerifyExitTwoWithOneLine) {
  const BadScene3d& bad = GetParam();
  const fs::path folder = scratchFolder(std::string("scene3d_") + bad.name);
  json scene = stairsScene(folder);
  bad.edit(scene);
  const std::string path = (folder / "scene.json").string();
  std::ofstream(path) << scene.dump(2);
  // A well-formed one-frame motion: what verify refuses is the scene.
  std::ofstream(folder / "motion.json")
      << R"({"format": "clamber.motion/1", "fps": 30, "skeleton": {"joints": [{"name": "pelvis", "parent": -1}],
            "links": [], "effectors": {}}, "grasps": [],
            "frames": [{"q": [0], "mode": "free", "joints_world": [[1, 1, 1]], "contacts": []}]})";
  const auto plan = runClamber("plan " + shellQuote(path) + " -o " + shellQuote((folder / "out").string()) + " --quiet");
  EXPECT_EQ(plan.exitCode, 2) << plan.err;
  EXPECT_EQ(std::count(plan.err.begin(), plan.err.end(), '\n'), 1) << plan.err;
  EXPECT_NE(plan.err.find(path + ": " + bad.message), std::string::npos) << plan.err;
  EXPECT_FALSE(fs::exists(folder / "out" / "motion.json"));
  const auto verify = runClamber("verify " + shellQuote(path) + " " + shellQuote((folder / "motion.json").string()));
  EXPECT_EQ(verify.exitCode, 2) << verify.err;
  EXPECT_EQ(std::count(verify.err.begin(), verify.err.end(), '\n'), 1) << verify.err;
  EXPECT_NE(verify.err.find(bad.message), std::string::npos) << verify.err;
  fs::remove_all(folder);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Scene3dBadInput,
    ::testing::Values(
        BadScene3d{"plane", [](json& s) { s["plane"] = {{"origin", {0, 0, 0}}, {"normal", {0, 0, 1}}}; },
                   "plane: a 3d scene plans in the whole mesh and takes no plane"},
        BadScene3d{"planar_character", [](json& s) { s["character"] = "planar10"; },
                   "character: a 3d scene needs \"humanoid\", got \"planar10\""},
        BadScene3d{"humanoid_in_2d",
                   [](json& s) {
                     s["space"] = "2d";
                     s["plane"] = {{"origin", {0, 0, 0.7}}, {"normal", {0, 0, 1}}};
                   },
                   "character: a 2d scene needs \"planar10\", got \"humanoid\""},
        // Inside the landing block (x 4.24-5.64, y 0-1.36, z 0-1.4) and the upper floor block.
        BadScene3d{"start_in_solid", [](json& s) { s["start"]["root"] = {5.0, 0.9, 0.7}; },
                   "start.root: inside a solid of the mesh"},
        BadScene3d{"goal_in_solid", [](json& s) { s["goal"]["root"] = {5.0, 2.0, 5.0}; },
                   "goal.root: inside a solid of the mesh"}),
    [](const ::testing::TestParamInfo<BadScene3d>& info) { return std::string(info.param.name); });

// A start no one can stand at: the pelvis 2 m above the floor. The check lives in the planner
// core and reads the character only through CharacterModel (standing pose, limb reach), so a
// stand-in character (planar10, whose plane z = 0.7 runs along the first flight) shows it until
// the humanoid exists; `clamber plan` reaches it once makeCharacter("humanoid") does.
TEST(Scene3dStart, AStartNoFootCanReachIsRefusedThroughTheCharacterInterface) {
  const fs::path folder = scratchFolder("scene3d_floating");
  json scene = stairsScene(folder);
  scene["start"]["root"] = {0.8, 2.0, 0.7};
  const std::string path = (folder / "scene.json").string();
  std::ofstream(path) << scene.dump(2);
  const std::unique_ptr<Environment> environment = buildEnvironment(loadScene(path), true);
  const std::unique_ptr<CharacterModel> standIn =
      makePlanar10(PlaneFrame::fromPointNormal(glm::dvec3(0, 0, 0.7), glm::dvec3(0, 0, 1)), 1.0);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  try {
    planMotion(*environment, *standIn, PlannerParams{}, 1, end, end, {});
    FAIL() << "a start 2 m above the floor was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start: unsupported: no hold within reach of start.root for mode walk"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(folder);
}

}  // namespace
}  // namespace clamber
