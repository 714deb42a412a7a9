// `clamber plan` end to end on small scenes written here: a solved walk that passes
// `clamber verify`, several seeds, the time limit, and every bad-input case of the planner.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/Meshes.h"
#include "tests/support/RunClamber.h"

namespace {

namespace fs = std::filesystem;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using clamber::testing::slurpFile;
using nlohmann::json;

using clamber::testing::boxObj;

// Flat ground x in [-1, 8] (top at y = 0), footholds every 0.2 m; optionally a sealed
// hollow box (an air pocket no wavefront from outside reaches) around (6, 1.5).
json flatScene(const fs::path& folder, bool withPocket = false) {
  std::string obj = boxObj(-1, -0.5, -1.5, 8, 0, 1.5, 0);
  if (withPocket) {
    obj += boxObj(5, 0.5, -1.5, 7, 0.7, 1.5, 8);   // floor
    obj += boxObj(5, 2.3, -1.5, 7, 2.5, 1.5, 16);  // roof
    obj += boxObj(5, 0.5, -1.5, 5.2, 2.5, 1.5, 24);
    obj += boxObj(6.8, 0.5, -1.5, 7, 2.5, 1.5, 32);
  }
  std::ofstream(folder / "ground.obj") << obj;
  json grasps = json::array();
  for (int i = 0; i < 40; ++i) grasps.push_back({{"p", {-0.6 + 0.2 * i, 0.0, 0.0}}, {"type", "load"}});
  return {{"format", "clamber.scene/1"},
          {"space", "2d"},
          {"environment", {{"mesh", "ground.obj"}, {"up", "+y"}, {"scale", 1.0}}},
          {"plane", {{"origin", {0, 0, 0}}, {"normal", {0, 0, 1}}}},
          {"character", "planar10"},
          {"start", {{"root", {0.5, 0.9, 0.0}}, {"mode", "walk"}}},
          {"goal", {{"root", {3.5, 0.9, 0.0}}, {"tolerance", 0.3}}},
          {"grasps", grasps},
          {"planner", {{"seed", 1}, {"time_limit_s", 30}, {"voxel", 0.05}}}};
}

std::string writeScene(const fs::path& folder, const json& scene) {
  const std::string path = (folder / "scene.json").string();
  std::ofstream(path) << scene.dump(2);
  return path;
}

// report.json's segments (CONTRACT.md) against the motion written with it: consecutive,
// covering every frame, each frame's mode the segment's, roots those of its end frames, and
// one segment more than there are mode changes.
void expectSegmentsMatchMotion(const json& report, const json& motion, const std::string& what) {
  const json& segments = report.at("segments");
  const json& frames = motion.at("frames");
  ASSERT_FALSE(segments.empty()) << what;
  EXPECT_EQ(segments.size(), report.at("mode_changes").get<std::size_t>() + 1) << what;
  std::size_t next = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const json& segment = segments[s];
    const std::size_t first = segment.at("first_frame"), last = segment.at("last_frame");
    ASSERT_EQ(first, next) << what << ": segment " << s << " does not start where the last ended";
    ASSERT_LE(first, last) << what;
    ASSERT_LT(last, frames.size()) << what;
    for (std::size_t f = first; f <= last; ++f)
      ASSERT_EQ(frames[f].at("mode"), segment.at("mode")) << what << ": frame " << f;
    if (s > 0) {
      EXPECT_NE(segments[s - 1].at("mode"), segment.at("mode")) << what << ": segment " << s;
    }
    EXPECT_EQ(segment.at("root_first"), frames[first].at("joints_world")[0]) << what;
    EXPECT_EQ(segment.at("root_last"), frames[last].at("joints_world")[0]) << what;
    next = last + 1;
  }
  EXPECT_EQ(next, frames.size()) << what << ": the segments do not cover every frame";
}

TEST(Plan, WalkOnFlatGroundPassesVerify) {
  const fs::path folder = scratchFolder("plan_walk");
  const std::string scene = writeScene(folder, flatScene(folder));
  const std::string out = (folder / "out").string();
  const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet");
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  for (const char* file : {"motion.json", "motion.bvh", "report.json", "preview.svg"})
    EXPECT_TRUE(fs::exists(fs::path(out) / file)) << file;
  const json report = json::parse(slurpFile(out + "/report.json"));
  EXPECT_TRUE(report["solved"].get<bool>());
  EXPECT_EQ(report["modes_used"], json::array({"walk"}));
  EXPECT_GE(report["grasp_changes"].get<int>(), 4);  // it has to step, not slide
  const json motion = json::parse(slurpFile(out + "/motion.json"));
  EXPECT_EQ(motion["format"], "clamber.motion/1");
  EXPECT_GT(motion["frames"].size(), 30u);
  expectSegmentsMatchMotion(report, motion, "flat walk");
  const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json"));
  EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
  fs::remove_all(folder);
}

TEST(Plan, BundledHillScenePassesVerify) {
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/hill2d/scene.json";
  const fs::path folder = scratchFolder("plan_hill");
  const std::string out = (folder / "out").string();
  for (int seed : {1, 2}) {
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --seed " +
                                 std::to_string(seed));
    ASSERT_EQ(plan.exitCode, 0) << plan.err;
    const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json"));
    EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
    const json motion = json::parse(slurpFile(out + "/motion.json"));
    // Over the hill the feet stand on the slopes: some frame's lowest foot is 0.3 m up.
    double highestFoot = -1.0;
    for (const json& frame : motion["frames"])
      highestFoot = std::max(highestFoot, std::min(frame["joints_world"][8][1].get<double>(),
                                                   frame["joints_world"][10][1].get<double>()));
    EXPECT_GT(highestFoot, 0.3);
  }
  fs::remove_all(folder);
}

TEST(Plan, SameSeedSameMotion) {
  const fs::path folder = scratchFolder("plan_seed");
  const std::string scene = writeScene(folder, flatScene(folder));
  std::string motions[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = (folder / ("out" + std::to_string(run))).string();
    ASSERT_EQ(runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --seed 7").exitCode, 0);
    motions[run] = slurpFile(out + "/motion.json");
  }
  EXPECT_EQ(motions[0], motions[1]);
  fs::remove_all(folder);
}

TEST(Plan, SameSeedSameMotionThroughATopOut) {
  // The wall's mantle draws many postures and may grow random trees: still one stream.
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/wall2d/scene.json";
  const fs::path folder = scratchFolder("plan_seed_wall");
  std::string motions[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = (folder / ("out" + std::to_string(run))).string();
    ASSERT_EQ(runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --seed 11").exitCode, 0);
    motions[run] = slurpFile(out + "/motion.json");
  }
  EXPECT_EQ(motions[0], motions[1]);
  fs::remove_all(folder);
}

TEST(Plan, SeveralSeedsSolveTheWalk) {
  const fs::path folder = scratchFolder("plan_seeds");
  const std::string scene = writeScene(folder, flatScene(folder));
  int solved = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string out = (folder / ("out" + std::to_string(seed))).string();
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --time-limit 20 --seed " +
                                 std::to_string(seed));
    if (plan.exitCode != 0) continue;
    solved += runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json")).exitCode == 0;
  }
  EXPECT_GE(solved, seeds - 1);  // statistical: allow one miss
  fs::remove_all(folder);
}

TEST(Plan, HonoursItsTimeLimit) {
  // A 2 m block with smooth sides and no holds on it, the goal on top: the wavefront reaches
  // the goal through the air, no locomotion does, so the search runs until its limit.
  const fs::path folder = scratchFolder("plan_limit");
  json scene = flatScene(folder);
  std::ofstream(folder / "ground.obj") << boxObj(-1, -0.5, -1.5, 8, 0, 1.5, 0) + boxObj(2.5, 0, -1.5, 4.5, 2.0, 1.5, 8);
  json grasps = json::array();
  for (int i = 0; i < 15; ++i) grasps.push_back({{"p", {-0.6 + 0.2 * i, 0.0, 0.0}}, {"type", "load"}});
  scene["grasps"] = grasps;
  scene["goal"]["root"] = {3.5, 2.9, 0.0};
  const std::string path = writeScene(folder, scene);
  const auto started = std::chrono::steady_clock::now();
  const auto plan = runClamber("plan " + shellQuote(path) + " -o " + shellQuote((folder / "out").string()) +
                               " --quiet --time-limit 2");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(plan.exitCode, 1) << plan.err;
  EXPECT_LE(seconds, 2.0 * 1.1 + 0.3);  // 10 % over the limit, plus process start-up
  EXPECT_GE(seconds, 1.5);              // it did search
  EXPECT_NE(plan.err.find("no path"), std::string::npos) << plan.err;
  EXPECT_FALSE(fs::exists(folder / "out" / "motion.json"));  // no output for a failure
  const json report = json::parse(slurpFile((folder / "out" / "report.json").string()));
  EXPECT_FALSE(report["solved"].get<bool>());
  fs::remove_all(folder);
}

// The paper's Figure 1 course: every seed solved with all four modes, passing verify. The
// 20-seed run is bench/plan_seeds.sh; three seeds here.
TEST(Plan, FigureOneCourseUsesAllFourModes) {
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/course2d/scene.json";
  const fs::path folder = scratchFolder("plan_course");
  for (int seed : {1, 2, 3}) {
    const std::string out = (folder / ("out" + std::to_string(seed))).string();
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --time-limit 60 --seed " +
                                 std::to_string(seed));
    ASSERT_EQ(plan.exitCode, 0) << "seed " << seed << ": " << plan.err;
    const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json"));
    EXPECT_EQ(verify.exitCode, 0) << "seed " << seed << ": " << verify.out << verify.err;
    const json report = json::parse(slurpFile(out + "/report.json"));
    for (const char* mode : {"walk", "crawl", "climb", "swing"}) {
      const json& used = report["modes_used"];
      EXPECT_NE(std::find(used.begin(), used.end(), mode), used.end()) << "seed " << seed << " never used " << mode;
    }
    // It ends standing on the landing: walking, both feet on its top (y = 2.8).
    const json motion = json::parse(slurpFile(out + "/motion.json"));
    expectSegmentsMatchMotion(report, motion, "course2d seed " + std::to_string(seed));
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk");
    EXPECT_NEAR(last["joints_world"][8][1].get<double>(), 2.8, 0.02);
    EXPECT_NEAR(last["joints_world"][10][1].get<double>(), 2.8, 0.02);
  }
  fs::remove_all(folder);
}

// Issue 4's demos: automatic grasps on a slice. The course with "grasps": "auto" instead of
// its hand-placed list, and a climbing wall whose holds are modelled as geometry.
TEST(Plan, AutomaticGraspsPlanTheCourseAndTheClimbingWall) {
  const fs::path folder = scratchFolder("plan_auto");
  for (const char* name : {"course2d/scene-auto.json", "climbwall2d/scene.json"}) {
    const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + name;
    const std::string out = (folder / "out").string();
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --time-limit 60");
    ASSERT_EQ(plan.exitCode, 0) << name << ": " << plan.err;
    EXPECT_EQ(runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json")).exitCode, 0) << name;
    const json report = json::parse(slurpFile(out + "/report.json"));
    const json& used = report["modes_used"];
    EXPECT_NE(std::find(used.begin(), used.end(), "climb"), used.end()) << name;
    expectSegmentsMatchMotion(report, json::parse(slurpFile(out + "/motion.json")), name);
  }
  fs::remove_all(folder);
}

// The paper's Figure 10: climbing the wall, then the climb -> walk transition onto its top.
TEST(Plan, ClimbingWallTopsOut) {
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/wall2d/scene.json";
  const fs::path folder = scratchFolder("plan_wall");
  for (int seed : {1, 2}) {
    const std::string out = (folder / ("out" + std::to_string(seed))).string();
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) + " --quiet --time-limit 30 --seed " +
                                 std::to_string(seed));
    ASSERT_EQ(plan.exitCode, 0) << "seed " << seed << ": " << plan.err;
    EXPECT_EQ(runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json")).exitCode, 0);
    const json motion = json::parse(slurpFile(out + "/motion.json"));
    // Some frame climbs, a later one walks with both feet on the top (y = 3.5).
    std::size_t lastClimb = 0, firstTopWalk = 0;
    for (std::size_t i = 0; i < motion["frames"].size(); ++i) {
      const json& f = motion["frames"][i];
      if (f["mode"] == "climb") lastClimb = i;
      const bool onTop = std::abs(f["joints_world"][8][1].get<double>() - 3.5) < 0.02 &&
                         std::abs(f["joints_world"][10][1].get<double>() - 3.5) < 0.02;
      if (f["mode"] == "walk" && onTop && firstTopWalk == 0) firstTopWalk = i;
    }
    EXPECT_GT(lastClimb, 0u) << "seed " << seed;
    EXPECT_GT(firstTopWalk, lastClimb) << "seed " << seed << ": no walking on the top after the climb";
  }
  fs::remove_all(folder);
}

struct BadScene {
  const char* name;
  void (*edit)(json&);
  int exitCode;
  const char* message;
};

class PlanBadInput : public ::testing::TestWithParam<BadScene> {};

TEST_P(PlanBadInput, GivesItsExitCodeAndOneLine) {
  const BadScene& bad = GetParam();
  const fs::path folder = scratchFolder(std::string("plan_bad_") + bad.name);
  json scene = flatScene(folder, true);
  bad.edit(scene);
  const std::string path = writeScene(folder, scene);
  const auto plan = runClamber("plan " + shellQuote(path) + " -o " + shellQuote((folder / "out").string()) + " --quiet");
  EXPECT_EQ(plan.exitCode, bad.exitCode) << plan.err;
  EXPECT_EQ(std::count(plan.err.begin(), plan.err.end(), '\n'), 1) << plan.err;
  EXPECT_NE(plan.err.find(bad.message), std::string::npos) << plan.err;
  EXPECT_FALSE(fs::exists(folder / "out" / "motion.json"));
  fs::remove_all(folder);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlanBadInput,
    ::testing::Values(
        BadScene{"zero_time", [](json& s) { s["planner"]["time_limit_s"] = 0; }, 2, "planner.time_limit_s"},
        BadScene{"unknown_mode", [](json& s) { s["start"]["mode"] = "fly"; }, 2, "unknown mode \"fly\""},
        BadScene{"start_in_ground", [](json& s) { s["start"]["root"] = {0.5, 0.1, 0.0}; }, 2, "start"},
        BadScene{"unsupported_start", [](json& s) { s["start"]["root"] = {0.5, 1.8, 0.0}; }, 2,
                 "start.root: unsupported: the pelvis is 1.800 m above the ground at (0.5, 0, 0); planar10 stands "
                 "with its pelvis "},
        // 0.01 m from the sealed box's side (x = 5, from 0.5 m up): footholds under it, but
        // no foot takes one; the line says how near the section is (h2-oa-ledge-1.1).
        BadScene{"start_against_a_wall", [](json& s) { s["start"]["root"] = {4.99, 0.9, 0.0}; }, 2,
                 "are footholds, but no foot takes one (out of reach or colliding): the section passes 0.010 m "
                 "from the pelvis, at (5, 0.9, 0)"},
        BadScene{"start_over_nothing", [](json& s) { s["start"]["root"] = {9.5, 0.9, 0.0}; }, 2,
                 "start.root: unsupported: no ground below (9.5, 0.9, 0)"},
        BadScene{"horizontal_plane", [](json& s) { s["plane"]["normal"] = {0, 1, 0}; }, 2,
                 "plane.normal: is parallel to up: a 2d scene is planned in a vertical plane"},
        BadScene{"goal_in_wall", [](json& s) { s["goal"]["root"] = {3.0, -0.25, 0.0}; }, 2, "goal.root"},
        BadScene{"goal_unreachable", [](json& s) { s["goal"]["root"] = {6.0, 1.5, 0.0}; }, 1, "cannot be reached"},
        BadScene{"grasp_in_wall", [](json& s) { s["grasps"][3]["p"] = {6.0, 0.6, 0.0}; }, 2, "grasps[3]"},
        BadScene{"grasp_in_air", [](json& s) { s["grasps"][3]["p"] = {2.0, 1.0, 0.0}; }, 2, "not on a surface"},
        BadScene{"bad_format", [](json& s) { s["format"] = "clamber.scene/9"; }, 2, "format"},
        BadScene{"rim_width_zero", [](json& s) { s["grasp_params"]["rim_width"] = 0; }, 2,
                 "grasp_params.rim_width: must be in (0, 0.5] m, got 0"},
        BadScene{"rim_width_wide", [](json& s) { s["grasp_params"]["rim_width"] = 0.6; }, 2,
                 "grasp_params.rim_width: must be in (0, 0.5] m, got 0.6"},
        BadScene{"friction_cone_low", [](json& s) { s["grasp_params"]["friction_cone_deg"] = 20; }, 2,
                 "grasp_params.friction_cone_deg: must be in [35, 90) deg, got 20"},
        BadScene{"friction_cone_90", [](json& s) { s["grasp_params"]["friction_cone_deg"] = 90; }, 2,
                 "grasp_params.friction_cone_deg: must be in [35, 90) deg, got 90"},
        BadScene{"grasp_param_unknown", [](json& s) { s["grasp_params"]["spacing"] = 0.1; }, 2,
                 "grasp_params.spacing: unknown parameter (rim_width, friction_cone_deg)"}),
    [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

}  // namespace
