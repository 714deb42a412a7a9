// The outputs where users look at them: motion.glb through the Khronos glTF-Validator,
// three.js's GLTFLoader and Blender's glTF importer; viewer.html in headless Chromium from
// file://; FIELD.vdb in Blender; `clamber field --png` slices. Each check runs the real tool,
// installed by tools/setup (node packages in viewer/node_modules, Debian chromium and blender).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/Png.h"
#include "src/character/Character.h"
#include "src/motion/Gltf.h"
#include "src/motion/Motion.h"
#include "src/scene/Scene.h"
#include "tests/support/HumanoidMotion.h"
#include "tests/support/RunClamber.h"

namespace {

using namespace clamber::testing;
using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSource = CLAMBER_SOURCE_DIR;
const std::string kViewerPackages = kSource + "/viewer";
const std::string kHillScene = kSource + "/meshes/hill2d/scene.json";
// The 3D case: the humanoid walking rooms3d (seed 1, the scene's own), planned once by the one
// test that runs every check on it, so the suite plans it once.
const std::string kRoomsScene = kSource + "/meshes/rooms3d/scene.json";

struct Shell {
  int exitCode = -1;
  std::string out, err;
};

// Runs a shell command with stdout and stderr captured to files in `folder`.
Shell runShell(const std::string& command, const fs::path& folder) {
  const std::string outPath = (folder / "shell.out").string(), errPath = (folder / "shell.err").string();
  const int status = std::system((command + " >" + shellQuote(outPath) + " 2>" + shellQuote(errPath) + " </dev/null").c_str());
  Shell result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurpFile(outPath);
  result.err = slurpFile(errPath);
  return result;
}

// A bundled scene planned into a fresh scratch folder (with its viewer.html).
fs::path planBundled(const std::string& scenePath, const std::string& name) {
  const fs::path out = scratchFolder(name);
  const CliResult plan = runClamber("plan " + shellQuote(scenePath) + " -o " + shellQuote(out.string()) + " --quiet");
  if (plan.exitCode != 0) throw std::runtime_error("clamber plan " + scenePath + " failed: " + plan.err);
  return out;
}

// hill2d planned once per test process (each test runs in its own process under CTest).
const fs::path& plannedHill() {
  static const fs::path folder = planBundled(kHillScene, "hill_plan");
  return folder;
}

// motion.json's joints_world, converted to glTF's frame (the internal frame: metres, +Y up).
std::vector<std::vector<glm::dvec3>> jointsInGltfFrame(const fs::path& folder, const std::string& scenePath) {
  const clamber::Scene scene = clamber::loadScene(scenePath);
  const json motion = json::parse(slurpFile((folder / "motion.json").string()));
  std::vector<std::vector<glm::dvec3>> frames;
  for (const json& frame : motion["frames"]) {
    frames.emplace_back();
    for (const json& p : frame["joints_world"])
      frames.back().push_back(scene.sceneFrame.toInternal({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}));
  }
  return frames;
}

std::vector<std::string> jointNames(const fs::path& folder) {
  const json motion = json::parse(slurpFile((folder / "motion.json").string()));
  std::vector<std::string> names;
  for (const json& joint : motion["skeleton"]["joints"]) names.push_back(joint["name"]);
  return names;
}

std::vector<std::size_t> sampledFrames(std::size_t frameCount) { return {0, frameCount / 2, frameCount - 1}; }

std::string frameArguments(const std::vector<std::size_t>& frames) {
  std::string text;
  for (std::size_t f : frames) text += " " + std::to_string(f);
  return text;
}

double distance(const json& p, const glm::dvec3& q) {
  return std::hypot(p[0].get<double>() - q.x, p[1].get<double>() - q.y, p[2].get<double>() - q.z);
}

json gltfCheck(const fs::path& glb, const std::vector<std::size_t>& frames) {
  const fs::path folder = scratchFolder("gltf_check");
  const Shell node = runShell("timeout 120 node " + shellQuote(kSource + "/tests/gltf_check.mjs") + " " +
                                  shellQuote(glb.string()) + " " + shellQuote(kViewerPackages) + frameArguments(frames),
                              folder);
  if (node.exitCode != 0) throw std::runtime_error("gltf_check.mjs failed (run tools/setup): " + node.err);
  return json::parse(node.out);
}

void expectNoValidatorIssues(const json& result) {
  EXPECT_EQ(result["validator"]["errors"], 0) << result["validator"]["messages"].dump(1);
  EXPECT_EQ(result["validator"]["warnings"], 0) << result["validator"]["messages"].dump(1);
}

// three.js's GLTFLoader on a planned folder's motion.glb: joint names, key count, duration,
// modes, the named nodes, and every joint within 1 mm of motion.json at frames 0, N/2, N-1.
// Returns the check's report (it holds the validator's counts too).
json expectThreeJsSeesThePlan(const fs::path& folder, const std::string& scenePath) {
  const auto joints = jointsInGltfFrame(folder, scenePath);
  const json motion = json::parse(slurpFile((folder / "motion.json").string()));
  const double fps = motion["fps"];
  const std::vector<std::size_t> frames = sampledFrames(joints.size());
  const json result = gltfCheck(folder / "motion.glb", frames);

  EXPECT_EQ(result["names"].get<std::vector<std::string>>(), jointNames(folder));
  EXPECT_EQ(result["frames"].get<std::size_t>(), joints.size());
  EXPECT_NEAR(result["duration"].get<double>(), double(joints.size() - 1) / fps, 1e-4);
  EXPECT_EQ(result["extras"]["modes"].get<std::size_t>(), joints.size());
  const bool spatial = clamber::loadScene(scenePath).space == clamber::Space::Spatial;
  EXPECT_EQ(result["extras"]["space"], spatial ? "3d" : "2d");  // the viewer frames the scene by it
  for (const char* node : {"environment", "grasps", "grasps_load", "goal", "centre_of_mass_path"})
    EXPECT_NE(std::find(result["nodes"].begin(), result["nodes"].end(), node), result["nodes"].end()) << node;
  for (std::size_t f : frames) {
    const json& positions = result["positions"][std::to_string(f)];
    EXPECT_EQ(positions.size(), joints[f].size()) << "frame " << f;
    for (std::size_t j = 0; j < std::min(positions.size(), joints[f].size()); ++j)
      EXPECT_LT(distance(positions[j], joints[f][j]), 1e-3) << "frame " << f << " joint " << j;
  }
  return result;
}

TEST(Gltf, KhronosValidatorReportsNoErrorsAndNoWarnings) { expectNoValidatorIssues(gltfCheck(plannedHill() / "motion.glb", {})); }

TEST(Gltf, ThreeJsLoaderSeesTheSkeletonAnimationAndJointPositions) { expectThreeJsSeesThePlan(plannedHill(), kHillScene); }

// Blender: `blender -b --factory-startup --python tests/blender_check.py -- ARGS`.
json blenderCheck(const std::string& arguments) {
  const fs::path folder = scratchFolder("blender_check");
  const Shell blender = runShell("timeout 300 blender -b --factory-startup --python-exit-code 3 --python " +
                                     shellQuote(kSource + "/tests/blender_check.py") + " -- " + arguments,
                                 folder);
  const std::size_t at = blender.out.rfind("CLAMBER_JSON: ");
  if (blender.exitCode != 0 || at == std::string::npos)
    throw std::runtime_error("blender failed (run tools/setup): exit " + std::to_string(blender.exitCode) + "\n" +
                             blender.out.substr(blender.out.size() > 3000 ? blender.out.size() - 3000 : 0) + blender.err);
  return json::parse(blender.out.substr(at + 14, blender.out.find('\n', at) - at - 14));
}

// hill2d rewritten on +Z-up axes (file (x, y, z) = internal (x, -z, y)): motion.glb must still
// be +Y up, with the pelvis standing 0.9 m above the ground along glTF's +Y.
fs::path zUpHillScene() {
  const fs::path folder = scratchFolder("hill_z_up");
  std::ifstream obj(kSource + "/meshes/hill2d/hill.obj");
  std::ofstream rotated(folder / "hill.obj");
  for (std::string line; std::getline(obj, line);) {
    double x, y, z;
    if (line.rfind("v ", 0) == 0 && std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3)
      rotated << "v " << x << " " << -z << " " << y << "\n";
    else
      rotated << line << "\n";
  }
  json scene = json::parse(slurpFile(kHillScene));
  const auto toFile = [](const json& p) { return json::array({p[0], -p[2].get<double>(), p[1]}); };
  scene["environment"]["up"] = "+z";
  scene["plane"]["normal"] = toFile(scene["plane"]["normal"]);
  scene["start"]["root"] = toFile(scene["start"]["root"]);
  scene["goal"]["root"] = toFile(scene["goal"]["root"]);
  for (json& grasp : scene["grasps"]) {
    grasp["p"] = toFile(grasp["p"]);
    grasp["n"] = toFile(grasp["n"]);
  }
  std::ofstream(folder / "scene.json") << scene.dump(1);
  return folder / "scene.json";
}

TEST(Gltf, AZUpSceneStillGivesAYUpFile) {
  const fs::path scene = zUpHillScene();
  const fs::path out = scene.parent_path() / "out";
  const CliResult plan = runClamber("plan " + shellQuote(scene.string()) + " -o " + shellQuote(out.string()) + " --quiet --no-viewer");
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  const auto joints = jointsInGltfFrame(out, scene.string());
  const json result = gltfCheck(out / "motion.glb", {0, joints.size() - 1});
  EXPECT_EQ(result["validator"]["errors"], 0);
  const json& pelvis = result["positions"]["0"][0];
  EXPECT_NEAR(pelvis[0].get<double>(), 0.5, 1e-3);
  EXPECT_NEAR(pelvis[1].get<double>(), 0.9, 1e-3);  // up is +Y
  EXPECT_NEAR(pelvis[2].get<double>(), 0.0, 1e-3);
  for (const std::string& frame : {std::string("0"), std::to_string(joints.size() - 1)})
    for (std::size_t j = 0; j < joints[0].size(); ++j)
      EXPECT_LT(distance(result["positions"][frame][j], joints[std::stoul(frame)][j]), 1e-3) << frame << " " << j;
}

// A branching 3D skeleton (not planar10): links swing round all three axes, one past a half
// turn, so the per-joint rotations are exercised off the plane.
clamber::Motion spatialMotion() {
  clamber::Motion motion;
  motion.fps = 24;
  const std::vector<std::pair<std::string, int>> joints = {
      {"root", -1}, {"spine", 0}, {"neck", 1}, {"l_arm", 1}, {"l_hand", 3}, {"r_arm", 1}, {"r_hand", 5}, {"leg", 0}};
  for (const auto& [name, parent] : joints) motion.skeleton.joints.push_back({name, parent});
  for (std::size_t j = 1; j < joints.size(); ++j) {
    clamber::SkeletonLink link;
    link.name = "link_" + joints[j].first;
    link.from = joints[j].second;
    link.to = int(j);
    link.radius = 0.05;
    motion.skeleton.links.push_back(link);
  }
  for (int f = 0; f < 60; ++f) {
    const double t = f / 59.0;
    clamber::MotionFrame frame;
    std::vector<glm::dvec3> offsets = {
        {1.0 + 2.0 * t, 0.9, -0.5 * t},                                  // root, world
        {0.1 * std::sin(3 * t), 0.5, 0.1 * std::cos(2 * t)},              // spine
        {0.0, 0.25, 0.0},                                                 // neck
        {0.3 * std::cos(4 * t), 0.3 * std::sin(4 * t), 0.1},              // l_arm: a full turn
        {0.0, -0.25 * std::cos(2 * t), 0.25 * std::sin(2 * t)},           // l_hand
        {-0.3, 0.0, 0.3 * std::sin(5 * t)},                               // r_arm
        {-0.2 * std::sin(7 * t), -0.2 * std::cos(7 * t), 0.05},           // r_hand
        {0.05 * t, -0.9, 0.2 * std::sin(6 * t)}};                         // leg
    for (std::size_t j = 0; j < joints.size(); ++j)
      frame.jointsWorld.push_back(joints[j].second < 0 ? offsets[j] : frame.jointsWorld[std::size_t(joints[j].second)] + offsets[j]);
    frame.mode = f < 30 ? clamber::Mode::Walk : clamber::Mode::Climb;
    motion.frames.push_back(frame);
  }
  return motion;
}

TEST(Gltf, AnySpatialSkeletonValidatesAndReproducesEveryJointInThreeJs) {
  const clamber::Motion motion = spatialMotion();
  clamber::TriangleMesh ground;
  ground.vertices = {{-1, 0, -1}, {5, 0, -1}, {5, 0, 1}, {-1, 0, 1}};
  ground.triangles = {{0, 2, 1}, {0, 3, 2}};
  const fs::path folder = scratchFolder("spatial_glb");
  const fs::path glb = folder / "motion.glb";
  std::ofstream(glb, std::ios::binary) << clamber::motionToGlb(motion, ground);
  std::vector<std::size_t> frames;
  for (std::size_t f = 0; f < motion.frames.size(); f += 7) frames.push_back(f);
  const json result = gltfCheck(glb, frames);
  EXPECT_EQ(result["validator"]["errors"], 0) << result["validator"]["messages"].dump(1);
  EXPECT_EQ(result["validator"]["warnings"], 0) << result["validator"]["messages"].dump(1);
  EXPECT_EQ(result["joints"].get<std::size_t>(), motion.skeleton.joints.size());
  EXPECT_NEAR(result["duration"].get<double>(), 59.0 / 24.0, 1e-4);
  for (std::size_t f : frames)
    for (std::size_t j = 0; j < motion.skeleton.joints.size(); ++j)
      EXPECT_LT(distance(result["positions"][std::to_string(f)][j], motion.frames[f].jointsWorld[j]), 1e-3)
          << "frame " << f << " joint " << j;
}

// Blender's glTF importer on a planned folder's motion.glb: bone count and names, the frame
// range, and every bone's head within 1 mm of motion.json at frames 0, N/2, N-1.
void expectBlenderSeesThePlan(const fs::path& folder, const std::string& scenePath) {
  const auto joints = jointsInGltfFrame(folder, scenePath);
  const json motion = json::parse(slurpFile((folder / "motion.json").string()));
  const std::vector<std::size_t> frames = sampledFrames(joints.size());
  const json result = blenderCheck("glb " + shellQuote((folder / "motion.glb").string()) + " " +
                                   std::to_string(motion["fps"].get<int>()) + frameArguments(frames));

  const std::vector<std::string> names = jointNames(folder);
  EXPECT_EQ(result["bones"].get<std::size_t>(), names.size());
  EXPECT_NEAR(result["frame_end"].get<double>() - result["frame_start"].get<double>(), double(joints.size() - 1), 1e-3);
  for (std::size_t f : frames) {
    const json& heads = result["positions"][std::to_string(f)];
    for (std::size_t j = 0; j < names.size(); ++j) {
      ASSERT_TRUE(heads.contains(names[j])) << names[j];
      EXPECT_LT(distance(heads[names[j]], joints[f][j]), 1e-3) << "frame " << f << " joint " << names[j];
    }
  }
}

TEST(Gltf, BlenderImporterSeesTheSkeletonAnimationAndJointPositions) { expectBlenderSeesThePlan(plannedHill(), kHillScene); }

// A 3D motion.bvh (the humanoid turning its pelvis, tilting it and twisting its spine, made
// from forward kinematics) through Blender's BVH importer: every frame there, and every
// bone's head where the motion has the link's `from` joint.
TEST(Bvh, BlenderImportsA3dMotionWithItsFramesAndJointPositions) {
  const std::unique_ptr<clamber::CharacterModel> humanoid = clamber::makeCharacter("humanoid", nullptr);
  HumanoidMotionOptions options;
  options.movePelvis = true;
  const clamber::Motion motion = humanoidMotion(*humanoid, options);
  const fs::path folder = scratchFolder("bvh3d_blender");
  const std::string bvh = (folder / "motion.bvh").string();
  std::ofstream(bvh) << clamber::motionToBvh(motion, humanoid.get());
  const std::vector<std::size_t> frames = {0, 13, 29, 45, 67, 89};
  const json result = blenderCheck("bvh " + shellQuote(bvh) + frameArguments(frames));

  const clamber::Skeleton& skeleton = motion.skeleton;
  EXPECT_EQ(result["bones"].get<std::size_t>(), 1 + skeleton.links.size());
  EXPECT_NEAR(result["frame_end"].get<double>() - result["frame_start"].get<double>(),
              double(motion.frames.size() - 1), 1e-3);
  for (std::size_t f : frames) {
    const json& heads = result["positions"][std::to_string(f)];
    const std::vector<glm::dvec3>& joints = motion.frames[f].jointsWorld;
    ASSERT_TRUE(heads.contains("pelvis"));
    EXPECT_LT(distance(heads["pelvis"], joints[0]), 1e-4) << "frame " << f;
    for (const clamber::SkeletonLink& link : skeleton.links) {
      ASSERT_TRUE(heads.contains(link.name)) << link.name;
      EXPECT_LT(distance(heads[link.name], joints[std::size_t(link.from)]), 1e-4) << "frame " << f << " " << link.name;
    }
  }
  fs::remove_all(folder);
}

TEST(Vdb, BlenderImportsTheFieldAsAVolumeWithItsThreeGrids) {
  const fs::path folder = scratchFolder("vdb_blender");
  const std::string vdb = (folder / "field.vdb").string();
  const CliResult field = runClamber("field " + shellQuote(kSource + "/meshes/hill2d/hill.obj") +
                                     " --voxel 0.1 --goal 7.5,0.2,0 -o " + shellQuote(vdb) + " --quiet");
  ASSERT_EQ(field.exitCode, 0) << field.err;
  const json result = blenderCheck("vdb " + shellQuote(vdb));
  EXPECT_EQ(result["type"], "VOLUME");
  EXPECT_TRUE(result["loaded"].get<bool>());
  EXPECT_EQ(result["grids"]["occupancy"], "BOOLEAN");
  EXPECT_EQ(result["grids"]["distance"], "FLOAT");
  EXPECT_EQ(result["grids"]["sdf"], "FLOAT");
}

// Headless Chromium, WebGL through SwiftShader, the page opened from file:// with no flag
// that loosens file access, driven by tests/viewer_check.mjs: one browser for all the frames.
struct BrowserRun {
  json result;                                // viewer_check.mjs's report
  std::vector<clamber::RgbImage> screenshots;  // one per frame asked for
};

BrowserRun openInChromium(const fs::path& page, const std::vector<std::size_t>& frames) {
  const fs::path folder = scratchFolder("chromium");
  const Shell node = runShell("timeout 200 node " + shellQuote(kSource + "/tests/viewer_check.mjs") + " " +
                                  shellQuote(page.string()) + " " + shellQuote(folder.string()) + frameArguments(frames),
                              folder);
  if (node.exitCode != 0) throw std::runtime_error("viewer_check.mjs failed (run tools/setup): " + node.err);
  BrowserRun run;
  run.result = json::parse(node.out);
  for (const json& shot : run.result["screenshots"])
    run.screenshots.push_back(clamber::decodePng(slurpFile(shot.get<std::string>()), shot.get<std::string>()));
  return run;
}

// The body's material is orange (Gltf.cpp): its lit and shaded pixels keep r > g > b.
bool isBodyPixel(const std::uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  return r > 90 && g > 0.3 * r && g < 0.8 * r && b < 0.35 * r;
}

struct PixelStats {
  std::size_t body = 0, distinctColours = 0;
  double bodyX = 0, bodyY = 0;  // centroid of the body's pixels
};

PixelStats pixelStats(const clamber::RgbImage& image) {
  PixelStats stats;
  std::map<int, int> colours;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      colours[(p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3)]++;
      if (!isBodyPixel(p)) continue;
      ++stats.body;
      stats.bodyX += x;
      stats.bodyY += y;
    }
  if (stats.body) {
    stats.bodyX /= double(stats.body);
    stats.bodyY /= double(stats.body);
  }
  stats.distinctColours = colours.size();
  return stats;
}

// A planned folder's viewer.html in headless Chromium: drawn, no console errors, the canvas
// not blank and the character's pixels moving between frames 0, N/2 and N-1. Returns the run.
BrowserRun expectChromiumPlaysThePlan(const fs::path& folder, const std::string& scenePath) {
  const fs::path page = folder / "viewer.html";
  if (!fs::exists(page)) {
    ADD_FAILURE() << "clamber plan wrote no viewer.html (run tools/setup, then rebuild)";
    return {};
  }
  const std::vector<std::size_t> frames = sampledFrames(jointsInGltfFrame(folder, scenePath).size());
  const BrowserRun run = openInChromium(page, frames);
  if (!run.result["ready"].is_string()) {
    ADD_FAILURE() << "the page never drew a frame: " << run.result.dump(1);
    return run;
  }
  EXPECT_EQ(run.result["errors"], json::array()) << run.result.dump(1);
  EXPECT_EQ(run.screenshots.size(), frames.size());
  if (run.screenshots.size() != frames.size()) return run;
  std::vector<PixelStats> stats;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    stats.push_back(pixelStats(run.screenshots[i]));
    EXPECT_GT(stats.back().distinctColours, 20u) << "frame " << frames[i] << ": the canvas looks blank";
    EXPECT_GT(stats.back().body, 50u) << "frame " << frames[i] << ": no character pixels";
  }
  for (std::size_t i = 1; i < stats.size(); ++i)
    EXPECT_GT(std::hypot(stats[i].bodyX - stats[i - 1].bodyX, stats[i].bodyY - stats[i - 1].bodyY), 5.0)
        << "the character did not move between frames " << frames[i - 1] << " and " << frames[i];
  return run;
}

TEST(Viewer, ChromiumPlaysThePageFromFileAndTheCharacterMoves) { expectChromiumPlaysThePlan(plannedHill(), kHillScene); }

// The 3D case, every check on one plan of rooms3d (the humanoid's 20 joints walking up a
// flight of stairs to the upper storey): the validator, three.js, Blender and Chromium, as for hill2d.
TEST(Outputs3d, Rooms3dPlanPassesTheValidatorThreeJsBlenderAndChromium) {
  const fs::path folder = planBundled(kRoomsScene, "rooms_plan");
  {
    SCOPED_TRACE("three.js and the validator");
    expectNoValidatorIssues(expectThreeJsSeesThePlan(folder, kRoomsScene));
  }
  {
    SCOPED_TRACE("Blender");
    expectBlenderSeesThePlan(folder, kRoomsScene);
  }
  {
    SCOPED_TRACE("Chromium");
    expectChromiumPlaysThePlan(folder, kRoomsScene);
  }
}

TEST(Viewer, NoViewerFlagSkipsThePage) {
  const fs::path out = scratchFolder("no_viewer");
  const CliResult plan = runClamber("plan " + shellQuote(kHillScene) + " -o " + shellQuote(out.string()) + " --quiet --no-viewer");
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  EXPECT_TRUE(fs::exists(out / "motion.glb"));
  EXPECT_FALSE(fs::exists(out / "viewer.html"));
}

TEST(Plan, AnOutputFolderThatCannotBeWrittenIsExit2WithNoPartialGlbOrHtml) {
  // /proc exists and is a folder that no one, not even root, can create files in.
  const CliResult plan = runClamber("plan " + shellQuote(kHillScene) + " -o /proc --quiet");
  EXPECT_EQ(plan.exitCode, 2);
  EXPECT_EQ(std::count(plan.err.begin(), plan.err.end(), '\n'), 1) << plan.err;
  EXPECT_NE(plan.err.find("/proc"), std::string::npos) << plan.err;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find("motion"), std::string::npos) << name;
    EXPECT_EQ(name.find("viewer"), std::string::npos) << name;
  }
}

TEST(FieldPng, SliceShowsObstaclesAndDistanceGrowingFromTheGoal) {
  const fs::path folder = scratchFolder("field_png");
  const std::string png = (folder / "slice.png").string(), vdb = (folder / "field.vdb").string();
  const CliResult field = runClamber("field " + shellQuote(kSource + "/meshes/hill2d/hill.obj") +
                                     " --voxel 0.1 --goal 7.5,0.2,0 -o " + shellQuote(vdb) + " --png " + shellQuote(png) +
                                     " --at z=0 --quiet");
  ASSERT_EQ(field.exitCode, 0) << field.err;
  const clamber::RgbImage image = clamber::decodePng(slurpFile(png), png);
  std::size_t obstacle = 0, goal = 0, nearBlue = 0, farRed = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      obstacle += p[0] == 28 && p[1] == 28 && p[2] == 32;
      goal += p[0] == 255 && p[1] == 255 && p[2] == 255;
      // The goal (x = 7.5 m) is near the right end: blue there, red at the far left.
      if (x > image.width * 3 / 4) nearBlue += p[2] > 100 && p[0] < 100;
      if (x < image.width / 8) farRed += p[0] > 180 && p[2] < 80;
    }
  EXPECT_GT(obstacle, 0u) << "no obstacle cells drawn";
  EXPECT_GT(goal, 0u) << "no goal cell drawn";
  EXPECT_GT(nearBlue, 0u) << "cells near the goal are not drawn near the ramp's start";
  EXPECT_GT(farRed, 0u) << "cells far from the goal are not drawn near the ramp's end";
}

TEST(FieldPng, SliceOutsideTheFieldIsExit2AndWritesNothing) {
  const fs::path folder = scratchFolder("field_png_bad");
  const std::string png = (folder / "slice.png").string(), vdb = (folder / "field.vdb").string();
  for (const std::string at : {"z=50", "w=1", "y=abc"}) {
    const CliResult field = runClamber("field " + shellQuote(kSource + "/meshes/hill2d/hill.obj") +
                                       " --voxel 0.1 --goal 7.5,0.2,0 -o " + shellQuote(vdb) + " --png " +
                                       shellQuote(png) + " --at " + at + " --quiet");
    EXPECT_EQ(field.exitCode, 2) << at;
    EXPECT_EQ(std::count(field.err.begin(), field.err.end(), '\n'), 1) << field.err;
    EXPECT_NE(field.err.find("--at"), std::string::npos) << field.err;
    EXPECT_FALSE(fs::exists(png)) << at;
    EXPECT_FALSE(fs::exists(vdb)) << at;
  }
}

}  // namespace
