// Swinging in 3D (src/legs/swing/SwingPlanner.h, issue 11): the monkey bars of the bundled
// bars3d, found from its automatic grasps; `clamber plan` crossing them end to end (walk,
// swing, the drop, walk) with motions `clamber verify` accepts; and the preconditions of
// hanging, swinging and dropping on variants of the scene that break one of each.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/legs/swing/SwingPlanner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/MotionJson.h"
#include "tests/support/RunClamber.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;
using clamber::testing::readJson;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using nlohmann::json;

const std::string kBars3d = std::string(CLAMBER_SOURCE_DIR) + "/meshes/bars3d/";
constexpr double kRungUnderside = 1.98, kFirstRung = 0.55, kRungSpacing = 0.375;  // tools/make_scenes.py

// bars3d's mesh with every vertex of the solids whose name starts with `prefix` moved by
// `shift` (a solid moved as a whole stays closed), or with their faces left out when `drop`.
std::string editedMesh(const std::string& prefix, double shiftY, bool drop = false) {
  std::ifstream in(kBars3d + "bars3d.obj");
  std::ostringstream out;
  std::string line, solid;
  while (std::getline(in, line)) {
    if (line.rfind("o ", 0) == 0) solid = line.substr(2);
    const bool mine = solid.rfind(prefix, 0) == 0;
    if (mine && line.rfind("v ", 0) == 0 && !drop) {
      double x, y, z;
      std::istringstream(line.substr(2)) >> x >> y >> z;
      out.precision(12);
      out << "v " << x << " " << y + shiftY << " " << z << "\n";
    } else if (!(mine && drop && line.rfind("f ", 0) == 0)) {
      out << line << "\n";
    }
  }
  return out.str();
}

// A copy of bars3d in `folder` with the given mesh text and goal root.
fs::path variant(const fs::path& folder, const std::string& mesh, double goalY = -0.4 + 0.9) {
  std::ofstream(folder / "bars.obj") << mesh;
  json scene = readJson(kBars3d + "scene.json");
  scene["environment"]["mesh"] = "bars.obj";
  scene["goal"]["root"][1] = goalY;
  std::ofstream(folder / "scene.json") << scene.dump(2);
  return folder / "scene.json";
}

std::unique_ptr<Environment> environmentOf(const fs::path& scenePath) {
  return buildEnvironment(loadScene(scenePath.string()), false);
}

// The rungs across the way, in order, each with a pendent hold on its underside for either
// hand: left of the way (z < 0, the humanoid faces +x) for the left hand.
TEST(Swing3d, MonkeyBarsFoundFromAutomaticGrasps) {
  const auto env = environmentOf(kBars3d + "scene.json");
  const std::optional<MonkeyBars> bars = findMonkeyBars(*env);
  ASSERT_TRUE(bars);
  ASSERT_EQ(bars->rungs.size(), 11u);
  EXPECT_NEAR(bars->forward.x, 1.0, 1e-9);
  for (std::size_t i = 0; i < bars->rungs.size(); ++i) {
    const GraspPoint& left = env->grasps[std::size_t(bars->rungs[i][0])];
    const GraspPoint& right = env->grasps[std::size_t(bars->rungs[i][1])];
    for (const GraspPoint* g : {&left, &right}) {
      EXPECT_EQ(g->type, GraspType::Pendent) << "rung " << i;
      EXPECT_LT(g->n.y, -0.99) << "rung " << i;  // the underside
      EXPECT_NEAR(g->p.x, kFirstRung + kRungSpacing * double(i), 1e-3) << "rung " << i;
      EXPECT_NEAR(g->p.y, kRungUnderside, 2e-3) << "rung " << i;
    }
    EXPECT_LT(left.p.z, 0.0);
    EXPECT_GT(right.p.z, 0.0);
  }
}

// Bars out of a standing reach (0.4 m higher) are no hang: walking's "no route" stands.
TEST(Swing3d, BarsOutOfReachAreNotHungFrom) {
  const fs::path folder = scratchFolder("swing3d_high");
  std::string mesh = editedMesh("rung_", 0.4);
  const fs::path scene = variant(folder, mesh);
  EXPECT_FALSE(findMonkeyBars(*environmentOf(scene)));
  const auto plan = runClamber("plan " + shellQuote(scene.string()) + " -o " + shellQuote((folder / "out").string()));
  EXPECT_EQ(plan.exitCode, 1) << plan.err;
  EXPECT_NE(plan.err.find("cannot be reached walking"), std::string::npos) << plan.err;
}

// A missing rung over the pit (0.75 m between two) ends the run of bars before the
// landing: the swing is not offered either.
TEST(Swing3d, AGapInTheBarsIsNotSwungAcross) {
  const fs::path folder = scratchFolder("swing3d_gap");
  const fs::path scene = variant(folder, editedMesh("rung_06", 0.0, true));
  const auto env = environmentOf(scene);
  const std::optional<MonkeyBars> bars = findMonkeyBars(*env);
  ASSERT_TRUE(bars);
  EXPECT_EQ(bars->rungs.size(), 5u);  // up to the gap
  const auto plan = runClamber("plan " + shellQuote(scene.string()) + " -o " + shellQuote((folder / "out").string()));
  EXPECT_EQ(plan.exitCode, 1) << plan.err;
  EXPECT_NE(plan.err.find("swinging"), std::string::npos) << plan.err;
}

// A landing 1.3 m below the platform: the drop from the last rungs would be more than 1 m.
TEST(Swing3d, NoDropOfMoreThanAMetre) {
  const fs::path folder = scratchFolder("swing3d_deep");
  std::string mesh;
  {
    // The landing's top from -0.4 to -1.3 m: only its top vertices move.
    std::istringstream in(editedMesh("none", 0.0));
    std::ostringstream out;
    std::string line, solid;
    while (std::getline(in, line)) {
      if (line.rfind("o ", 0) == 0) solid = line.substr(2);
      if (solid == "landing" && line.rfind("v ", 0) == 0 && line.find(" -0.4 ") != std::string::npos)
        line.replace(line.find(" -0.4 "), 6, " -1.3 ");
      out << line << "\n";
    }
    mesh = out.str();
  }
  const fs::path scene = variant(folder, mesh, -1.3 + 0.9);
  ASSERT_TRUE(findMonkeyBars(*environmentOf(scene)));
  const auto plan = runClamber("plan " + shellQuote(scene.string()) + " -o " + shellQuote((folder / "out").string()));
  EXPECT_EQ(plan.exitCode, 1) << plan.err;
  EXPECT_NE(plan.err.find("the drop from the last rungs"), std::string::npos) << plan.err;
}

// The ground's height under x: the platform, the pit, the landing (tools/make_scenes.py).
double groundAt(double x) { return x < 1.0 ? 0.0 : x < 3.5 ? -1.8 : -0.4; }

using testing::jointIndex;

// bars3d end to end, two seeds: segments walk (reach up), swing, free (the drop), walk; while
// swinging only hands hold, pendent holds on the rungs, at least one at every frame and never
// both changing at once, the hands above the head and the toes clear of the ground below; the
// drop is at most 1 m and lands on both feet on the landing; the goal is reached.
TEST(Swing3d, MonkeyBarsCrossedHandOverHandThenDropAndWalk) {
  const fs::path folder = scratchFolder("swing3d_plan");
  const std::string scene = kBars3d + "scene.json";
  for (const int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = folder / std::to_string(seed);
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out.string()) + " --seed " +
                                 std::to_string(seed) + " --quiet");
    ASSERT_EQ(plan.exitCode, 0) << plan.err;
    const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote((out / "motion.json").string()));
    EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
    const json report = readJson(out / "report.json");
    std::vector<std::string> modes;
    for (const json& s : report["segments"]) modes.push_back(s["mode"]);
    EXPECT_EQ(modes, (std::vector<std::string>{"walk", "swing", "free", "walk"}));
    EXPECT_EQ(report["mode_changes"], 3);

    const json motion = readJson(out / "motion.json");
    const json& grasps = motion["grasps"];
    const json& frames = motion["frames"];
    const int pelvis = jointIndex(motion, "pelvis"), head = jointIndex(motion, "head");
    const int leftHand = jointIndex(motion, "l_hand"), rightHand = jointIndex(motion, "r_hand");
    const int leftToe = jointIndex(motion, "l_toe"), rightToe = jointIndex(motion, "r_toe");
    std::map<std::string, int> previous;
    std::set<int> rungsHeld;
    long swingFrames = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const json& frame = frames[f];
      std::map<std::string, int> held;
      for (const json& c : frame["contacts"]) held[c["effector"]] = c["grasp"];
      if (frame["mode"] == "swing") {
        ++swingFrames;
        EXPECT_FALSE(held.count("l_foot") || held.count("r_foot")) << "frame " << f;
        EXPECT_TRUE(held.count("l_hand") || held.count("r_hand")) << "frame " << f;
        for (const auto& [effector, g] : held) {
          EXPECT_EQ(grasps[std::size_t(g)]["type"], "pendent") << "frame " << f;
          rungsHeld.insert(int(std::lround((double(grasps[std::size_t(g)]["p"][0]) - kFirstRung) / kRungSpacing)));
        }
        const json& joints = frame["joints_world"];
        const double headY = double(joints[std::size_t(head)][1]);
        EXPECT_GT(double(joints[std::size_t(leftHand)][1]), headY) << "frame " << f;
        EXPECT_GT(double(joints[std::size_t(rightHand)][1]), headY) << "frame " << f;
        EXPECT_LT(headY, kRungUnderside - 0.05) << "frame " << f;
        for (int toe : {leftToe, rightToe}) {
          const double x = double(joints[std::size_t(toe)][0]);
          EXPECT_GT(double(joints[std::size_t(toe)][1]), groundAt(x) + 0.03) << "frame " << f;
        }
        // One hand changes its hold at a time.
        int changed = 0;
        for (const char* hand : {"l_hand", "r_hand"})
          changed += held.count(hand) && previous.count(hand) && held[hand] != previous[hand];
        EXPECT_LE(changed, 1) << "frame " << f;
      }
      previous = held;
    }
    EXPECT_GT(swingFrames, 100);
    EXPECT_EQ(rungsHeld.size(), 11u);  // every rung, first to last
    // The drop: from the last swing frame to the first walking one after it.
    const json& free = report["segments"][2];
    const double fallFrom = double(frames[std::size_t(free["first_frame"]) - 1]["joints_world"][std::size_t(pelvis)][1]);
    const double fallTo = double(frames[std::size_t(free["last_frame"]) + 1]["joints_world"][std::size_t(pelvis)][1]);
    EXPECT_GT(fallFrom - fallTo, 0.1);
    EXPECT_LE(fallFrom - fallTo, 1.0);
    const json& landed = frames[std::size_t(free["last_frame"]) + 1];
    EXPECT_EQ(landed["contacts"].size(), 2u);
    for (const json& c : landed["contacts"]) {
      EXPECT_EQ(grasps[std::size_t(c["grasp"])]["type"], "load");
      EXPECT_NEAR(double(grasps[std::size_t(c["grasp"])]["p"][1]), -0.4, 1e-3);
    }
  }
}

}  // namespace
}  // namespace clamber
