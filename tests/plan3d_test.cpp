// `clamber plan` end to end in 3D (issue 10): the humanoid walks the bundled rooms3d,
// stairs3d and spiral3d and crawls through crawl3d, the motions pass `clamber verify`, face their way and are the same for the same
// seed; and the 3D bad-input cases give their exit code and one line.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/MotionJson.h"
#include "tests/support/Meshes.h"
#include "tests/support/RunClamber.h"

namespace {

namespace fs = std::filesystem;
using clamber::testing::readJson;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using clamber::testing::slurpFile;
using nlohmann::json;

std::string bundled(const std::string& scene) { return std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + scene + "/scene.json"; }

// Plans a scene with a seed into `out`; expects exit 0 and a motion `clamber verify` accepts.
json planAndVerify(const std::string& scene, int seed, const fs::path& out) {
  const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out.string()) + " --seed " +
                               std::to_string(seed) + " --quiet");
  EXPECT_EQ(plan.exitCode, 0) << plan.err;
  const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote((out / "motion.json").string()));
  EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
  return readJson(out / "motion.json");
}

using clamber::testing::jointIndex;

// The share of moving stretches (pelvis travelling over 10 frames) in which the body faces
// within 45 degrees of where it goes: its forward is up x (left hip - right hip).
double shareFacingTheWay(const json& motion) {
  const int pelvis = jointIndex(motion, "pelvis"), leftHip = jointIndex(motion, "l_hip"),
            rightHip = jointIndex(motion, "r_hip");
  const json& frames = motion["frames"];
  int moving = 0, facing = 0;
  for (std::size_t f = 0; f + 10 < frames.size(); f += 5) {
    const json& a = frames[f]["joints_world"];
    const json& b = frames[f + 10]["joints_world"];
    const double vx = double(b[pelvis][0]) - double(a[pelvis][0]), vz = double(b[pelvis][2]) - double(a[pelvis][2]);
    const double speed = std::hypot(vx, vz);
    if (speed < 0.05) continue;
    // left = l_hip - r_hip; forward = up x left = (left.z, 0, -left.x) with +y up.
    const double lx = double(a[leftHip][0]) - double(a[rightHip][0]), lz = double(a[leftHip][2]) - double(a[rightHip][2]);
    const double fx = -lz, fz = lx, fl = std::hypot(fx, fz);
    ++moving;
    if ((fx * vx + fz * vz) / (fl * speed) > std::cos(0.785)) ++facing;
  }
  EXPECT_GT(moving, 20);
  return moving ? double(facing) / moving : 0.0;
}

TEST(Plan3d, RoomsWalkThroughTheDoorwayUpTheStairsAndOverTheGap) {
  const fs::path out = scratchFolder("plan3d_rooms") / "out";
  const json motion = planAndVerify(bundled("rooms3d"), 1, out);
  const json report = readJson(out / "report.json");
  EXPECT_EQ(report["solved"], true);
  EXPECT_EQ(report["modes_used"], json::array({"walk"}));
  EXPECT_GT(report["grasp_changes"].get<int>(), 20);
  // It ends on the mezzanine (1.8 m up), beyond the gap (x 10-10.5).
  const json& last = motion["frames"].back()["joints_world"][0];
  EXPECT_GT(double(last[0]), 10.5);
  EXPECT_GT(double(last[1]), 2.4);
  EXPECT_GT(shareFacingTheWay(motion), 0.9);  // no sideways or backwards walking
  EXPECT_GE(report["segments"].size(), 1u);
}

TEST(Plan3d, StairsClimbBothFlightsFacingTheWay) {
  const fs::path out = scratchFolder("plan3d_stairs") / "out";
  const json motion = planAndVerify(bundled("stairs3d"), 1, out);
  const json& last = motion["frames"].back()["joints_world"][0];
  EXPECT_GT(double(last[1]), 2.72 + 0.6);  // standing on the upper floor
  EXPECT_GT(shareFacingTheWay(motion), 0.9);
  // Feet alternate: consecutive new contacts are made by different feet.
  std::string previousFoot;
  int alternations = 0, repeats = 0;
  std::map<std::string, int> held;  // effector name -> grasp held in the previous frame
  for (const json& frame : motion["frames"]) {
    std::map<std::string, int> now;
    for (const json& c : frame["contacts"]) {
      const std::string e = c["effector"];
      const int g = c["grasp"];
      now[e] = g;
      if (held.count(e) && held[e] == g) continue;
      if (!previousFoot.empty()) (e == previousFoot ? repeats : alternations)++;
      previousFoot = e;
    }
    held = now;
  }
  EXPECT_GT(alternations, 15);
  EXPECT_LE(repeats, 2);  // the start stance and the closing step may repeat a foot
}

// spiral3d: 12 wedge treads about a newel at (4, 4). The walk keeps to the walking line
// (wedges near the newel are too shallow for a foot), faces its way round the turn and ends
// on the landing (2.16 m up, goal (1.5, 1.5)).
TEST(Plan3d, SpiralStairClimbedOnTheWalkingLine) {
  const fs::path folder = scratchFolder("plan3d_spiral");
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify(bundled("spiral3d"), seed, folder / std::to_string(seed));
    const int pelvis = jointIndex(motion, "pelvis");
    double nearestNewel = 1e9;
    for (const json& frame : motion["frames"]) {
      const json& p = frame["joints_world"][pelvis];
      if (double(p[1]) > 1.0 && double(p[1]) < 2.9)  // on the treads
        nearestNewel = std::min(nearestNewel, std::hypot(double(p[0]) - 4.0, double(p[2]) - 4.0));
    }
    EXPECT_GT(nearestNewel, 0.6);
    const json& last = motion["frames"].back()["joints_world"][pelvis];
    EXPECT_GT(double(last[1]), 2.16 + 0.6);
    EXPECT_LT(std::hypot(double(last[0]) - 1.5, double(last[2]) - 1.5), 0.3);
    EXPECT_GT(shareFacingTheWay(motion), 0.9);
  }
}

// Where the feet of a risers3d motion land: the levels (multiples of its 0.4 m riser) of the
// holds in the order they are taken, and the largest change of a foot's height from one
// hold to its next.
struct HeldLevels {
  std::vector<long> order;  // the level of each new hold
  double largestChange = 0.0;
};
HeldLevels heldLevels(const json& motion) {
  HeldLevels out;
  std::map<std::string, double> held;  // foot -> height of its current hold
  std::map<std::string, long> grasp;   // foot -> its current grasp
  for (const json& frame : motion["frames"]) {
    for (const json& c : frame["contacts"]) {
      const std::string foot = c["effector"];
      if (grasp.count(foot) && grasp[foot] == long(c["grasp"])) continue;
      const double y = double(frame["joints_world"][jointIndex(motion, foot)][1]);
      if (held.count(foot)) out.largestChange = std::max(out.largestChange, std::fabs(y - held[foot]));
      held[foot] = y;
      grasp[foot] = long(c["grasp"]);
      out.order.push_back(std::lround(y / 0.4));
    }
  }
  return out;
}

// risers3d's flight up (three 0.4 m risers with 0.5 m treads, x 2-3.5, to the landing at
// 1.2 m): the goal put on the landing. Each riser is a step-to: the lead foot goes up one
// riser, the rear foot comes up beside it, so the footholds stand on all four levels and no
// foot rises more than one riser (0.42 m) at a time.
TEST(Plan3d, RisersClimbedOneRiserAtATime) {
  const fs::path folder = scratchFolder("plan3d_risers");
  json scene = readJson(bundled("risers3d"));
  scene["environment"]["mesh"] = std::string(CLAMBER_SOURCE_DIR) + "/meshes/risers3d/risers.obj";
  scene["goal"]["root"] = {4.3, 2.1, 2.0};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify((folder / "scene.json").string(), seed, folder / std::to_string(seed));
    const json& last = motion["frames"].back()["joints_world"][jointIndex(motion, "pelvis")];
    EXPECT_GT(double(last[1]), 1.2 + 0.6);  // standing on the landing
    EXPECT_GT(shareFacingTheWay(motion), 0.9);
    const HeldLevels levels = heldLevels(motion);
    EXPECT_EQ(std::set<long>(levels.order.begin(), levels.order.end()), (std::set<long>{0, 1, 2, 3}));
    EXPECT_LT(levels.largestChange, 0.43);
  }
}

// The whole of risers3d: up the three 0.4 m risers, over the landing and down the three on
// its far side (x 5-6.5) to the goal on the floor at x 8. Down each riser the stance leg
// squats with the pelvis behind the stance foot while the lead foot reaches down, then the
// rear foot steps to beside it: the holds visit the levels up and then down in order
// (never skipping one), and no foot drops more than one riser at a time.
TEST(Plan3d, RisersUpAndDownOneRiserAtATime) {
  const fs::path folder = scratchFolder("plan3d_risers_down");
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify(bundled("risers3d"), seed, folder / std::to_string(seed));
    const json& last = motion["frames"].back()["joints_world"][jointIndex(motion, "pelvis")];
    EXPECT_LT(std::hypot(double(last[0]) - 8.0, double(last[2]) - 2.0), 0.3);
    EXPECT_LT(double(last[1]), 1.0);  // back on the floor
    EXPECT_GT(shareFacingTheWay(motion), 0.9);
    const HeldLevels levels = heldLevels(motion);
    EXPECT_LT(levels.largestChange, 0.43);
    // The levels of the holds in the order taken, repeats dropped: 0, 1, 2, 3 going up,
    // then 2, 1, 0 going down (a foot that went back a level would show here).
    std::vector<long> reached;
    for (long level : levels.order)
      if (reached.empty() || level != reached.back()) reached.push_back(level);
    EXPECT_EQ(reached, (std::vector<long>{0, 1, 2, 3, 2, 1, 0}));
  }
}

// crawl3d: a table (underside 0.78 m, x 2.5-4.0) and a tunnel (roof 0.9 m, x 6-9) across a
// corridor. The humanoid kneels before each, crawls on hands and knees under it and stands up
// after it: segments walk, crawl, walk, crawl, walk, every frame under the table or in the
// tunnel a crawling one, held by the hands alone, the hands taking turns.
TEST(Plan3d, CrawlsUnderTheTableAndThroughTheTunnel) {
  const fs::path folder = scratchFolder("plan3d_crawl");
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = folder / std::to_string(seed);
    const json motion = planAndVerify(bundled("crawl3d"), seed, out);
    const json report = readJson(out / "report.json");
    EXPECT_EQ(report["modes_used"], json::array({"walk", "crawl"}));
    std::vector<std::string> modes;
    for (const json& segment : report["segments"]) modes.push_back(segment["mode"]);
    EXPECT_EQ(modes, (std::vector<std::string>{"walk", "crawl", "walk", "crawl", "walk"}));
    EXPECT_EQ(report["mode_changes"], 4);
    const int pelvis = jointIndex(motion, "pelvis");
    int under = 0, handChanges = 0, sameHandAgain = 0;
    std::string lastHand;
    json previousContacts = json::array();
    for (const json& frame : motion["frames"]) {
      const double x = frame["joints_world"][pelvis][0];
      if ((x > 2.6 && x < 3.9) || (x > 6.1 && x < 8.9)) {
        ++under;
        EXPECT_EQ(frame["mode"], "crawl") << "x " << x;
        for (const json& c : frame["contacts"]) EXPECT_NE(std::string(c["effector"]).find("hand"), std::string::npos);
        EXPECT_LT(double(frame["joints_world"][pelvis][1]), 0.6);
      }
      // A hand put down alone (both go down together when kneeling): the other hand's turn next.
      std::vector<std::string> newHands;
      for (const json& c : frame["contacts"])
        if (std::string(c["effector"]).find("hand") != std::string::npos &&
            std::find(previousContacts.begin(), previousContacts.end(), c) == previousContacts.end())
          newHands.push_back(c["effector"]);
      if (newHands.size() == 1) {
        (newHands[0] == lastHand ? sameHandAgain : handChanges)++;
        lastHand = newHands[0];
      } else if (newHands.size() == 2) {
        lastHand.clear();
      }
      previousContacts = frame["contacts"];
    }
    EXPECT_GT(under, 300);
    EXPECT_GT(handChanges, 20);
    EXPECT_LE(sameHandAgain, 2);
    EXPECT_GT(shareFacingTheWay(motion), 0.9);
  }
}

TEST(Plan3d, SameSeedSameMotion) {
  const fs::path folder = scratchFolder("plan3d_seed");
  planAndVerify(bundled("stairs3d"), 4, folder / "a");
  planAndVerify(bundled("stairs3d"), 4, folder / "b");
  planAndVerify(bundled("stairs3d"), 5, folder / "c");
  const std::string a = slurpFile((folder / "a" / "motion.json").string());
  EXPECT_EQ(a, slurpFile((folder / "b" / "motion.json").string()));
  EXPECT_NE(a, slurpFile((folder / "c" / "motion.json").string()));  // the seed varies the steps
}

// A floor (top y = 0, x -1..8, z -2..2) and a 1.5 m block on it (x 4..6): a small 3D scene.
json blockScene(const fs::path& folder) {
  std::ofstream(folder / "block.obj") << clamber::testing::boxObj(-1, -0.2, -2, 8, 0, 2, 0) + clamber::testing::boxObj(4, 0, -2, 6, 1.5, 2, 8);
  return {{"format", "clamber.scene/1"},
          {"space", "3d"},
          {"environment", {{"mesh", "block.obj"}, {"up", "+y"}, {"scale", 1.0}}},
          {"character", "humanoid"},
          {"start", {{"root", {0.5, 0.9, 0.0}}, {"mode", "walk"}}},
          {"goal", {{"root", {3.0, 0.9, 0.5}}, {"tolerance", 0.3}}},
          {"grasps", "auto"},
          {"planner", {{"seed", 1}, {"time_limit_s", 30}, {"voxel", 0.1}}}};
}

TEST(Plan3d, SmallSceneWalksToItsGoal) {
  const fs::path folder = scratchFolder("plan3d_block");
  std::ofstream(folder / "scene.json") << blockScene(folder).dump(2);
  planAndVerify((folder / "scene.json").string(), 1, folder / "out");
}

// A pocket open behind the start (walls on both sides, a wall ahead), the goal straight ahead
// beyond it; round the pocket's end an outer corridor 0.8 m wide leads back. The way is a
// hairpin: out of the pocket, round the wall's end, back past the start. The walker faces its
// way throughout (it starts facing out of the pocket, not the goal) and turns right round in
// the 0.8 m gap.
TEST(Plan3d, HairpinOutOfAPocketFacingTheWay) {
  const fs::path folder = scratchFolder("plan3d_hairpin");
  using clamber::testing::boxObj;
  std::ofstream(folder / "pocket.obj") << boxObj(-4, -0.2, -4, 6, 0, 4, 0) + boxObj(1.0, 0, -0.9, 1.2, 2.2, 0.9, 8) +
                                              boxObj(-2.5, 0, 0.7, 1.2, 2.2, 0.9, 16) +
                                              boxObj(-2.5, 0, -0.9, 1.2, 2.2, -0.7, 24) +
                                              boxObj(-3.5, 0, -0.9, -3.3, 2.2, 1.9, 32) +
                                              boxObj(-3.5, 0, 1.7, 1.2, 2.2, 1.9, 40);
  const json scene = {{"format", "clamber.scene/1"},
                      {"space", "3d"},
                      {"environment", {{"mesh", "pocket.obj"}, {"up", "+y"}, {"scale", 1.0}}},
                      {"character", "humanoid"},
                      {"start", {{"root", {0.0, 0.9, 0.0}}, {"mode", "walk"}}},
                      {"goal", {{"root", {3.0, 0.9, 0.0}}, {"tolerance", 0.3}}},
                      {"grasps", "auto"},
                      {"planner", {{"seed", 1}, {"time_limit_s", 30}, {"voxel", 0.05}}}};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify((folder / "scene.json").string(), seed, folder / std::to_string(seed));
    EXPECT_GT(shareFacingTheWay(motion), 0.9);
    // The heading (forward = up x (l_hip - r_hip)) unwrapped over the frames turns by more than
    // 170 degrees in all: out of the pocket facing -x, back along the corridor facing +x.
    const int leftHip = jointIndex(motion, "l_hip"), rightHip = jointIndex(motion, "r_hip");
    double turned = 0.0, previous = 0.0;
    bool first = true;
    for (const json& frame : motion["frames"]) {
      const json& j = frame["joints_world"];
      const double lx = double(j[leftHip][0]) - double(j[rightHip][0]), lz = double(j[leftHip][2]) - double(j[rightHip][2]);
      const double heading = std::atan2(lx, -lz);
      if (!first) turned += std::remainder(heading - previous, 2.0 * M_PI);
      previous = heading, first = false;
    }
    EXPECT_GT(std::abs(turned), 170.0 * M_PI / 180.0);
    const json& last = motion["frames"].back()["joints_world"][0];
    EXPECT_LT(std::hypot(double(last[0]) - 3.0, double(last[2])), 0.3);
  }
}

struct BadScene3d {
  const char* name;
  std::function<void(json&)> change;
  int exitCode;
  const char* message;
};
class Plan3dBadInput : public ::testing::TestWithParam<BadScene3d> {};

TEST_P(Plan3dBadInput, GivesItsExitCodeAndOneLine) {
  const BadScene3d& bad = GetParam();
  const fs::path folder = scratchFolder(std::string("plan3d_bad_") + bad.name);
  json scene = blockScene(folder);
  bad.change(scene);
  std::ofstream(folder / "scene.json") << scene.dump(2);
  const fs::path out = folder / "out";
  const auto result =
      runClamber("plan " + shellQuote((folder / "scene.json").string()) + " -o " + shellQuote(out.string()) + " --quiet");
  EXPECT_EQ(result.exitCode, bad.exitCode) << result.err;
  EXPECT_NE(result.err.find(bad.message), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  if (bad.exitCode == 2) {
    EXPECT_FALSE(fs::exists(out / "motion.json"));
  }
}

// The character/space mismatches and a root inside a solid are scene3d_test's
// (Scene3dBadInput); these are the walker's own.
INSTANTIATE_TEST_SUITE_P(
    Cases, Plan3dBadInput,
    ::testing::Values(
        BadScene3d{"start_too_high", [](json& s) { s["start"]["root"] = {0.5, 1.6, 0.0}; }, 2,
                   "start.root: unsupported: the pelvis is 1.6 m above the ground"},
        BadScene3d{"start_over_nothing", [](json& s) { s["start"]["root"] = {9.5, 0.9, 0.0}; }, 2,
                   "start.root: unsupported: no ground"},
        BadScene3d{"goal_on_the_block", [](json& s) { s["goal"]["root"] = {5.0, 2.4, 0.0}; }, 1,
                   "cannot be reached walking"},
        // The walker builds no field: its goal checks are made against the mesh (checkGoalRoom).
        BadScene3d{"goal_against_the_block", [](json& s) { s["goal"]["root"] = {3.85, 0.9, 0.0}; }, 2,
                   "goal.root: closer than 0.22"},
        BadScene3d{"goal_beyond_the_grid", [](json& s) { s["goal"]["root"] = {12.0, 0.9, 0.0}; }, 2,
                   "goal.root: outside the environment's grid"}),
    [](const ::testing::TestParamInfo<BadScene3d>& info) { return std::string(info.param.name); });

}  // namespace
