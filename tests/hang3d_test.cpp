// Hanging from a ledge's lip in 3D (issue 11, item 2; src/legs/swing/SwingPlanner.h, lips in
// docs/grasps.md): the bundled ledgehang3d's slab lip found from its automatic grasps as a
// traverse along the way, and `clamber plan` crossing the pit on it end to end (walk, swing,
// the drop, walk) with motions `clamber verify` accepts: hands only on the lip while
// swinging, no foot contact, the hands never crossing, the body facing the slab; mirrored,
// the other hand leads.
#include <cmath>
#include <filesystem>
#include <fstream>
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
using clamber::testing::jointIndex;
using clamber::testing::readJson;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using nlohmann::json;

const std::string kLedgeHang3d = std::string(CLAMBER_SOURCE_DIR) + "/meshes/ledgehang3d/";
constexpr double kLipY = 1.98, kLipZ = 0.2, kSlabX1 = 4.35;  // tools/make_scenes.py

// The ground's height under x: the platform, the pit, the landing.
double groundAt(double x) { return x < 1.0 ? 0.0 : x < 3.5 ? -1.8 : -0.4; }

// The lip's stances, in order along the way (+x): both holds on the lip, the hand ahead on
// the humanoid's left (facing the slab, +z, its left is +x), 0.2 m apart; the body faces
// the slab; from within reach of the start to over the landing.
TEST(Hang3d, LipFoundAsATraverseFromAutomaticGrasps) {
  const auto env = buildEnvironment(loadScene(kLedgeHang3d + "scene.json"), false);
  const std::optional<MonkeyBars> lip = findMonkeyBars(*env);
  ASSERT_TRUE(lip);
  EXPECT_TRUE(lip->lip);
  EXPECT_NEAR(lip->facing.z, 1.0, 1e-6);
  ASSERT_GE(lip->rungs.size(), 8u);
  double lastMiddle = -HUGE_VAL;
  for (const std::array<int, 2>& stance : lip->rungs) {
    const GraspPoint &left = env->grasps[std::size_t(stance[0])], &right = env->grasps[std::size_t(stance[1])];
    for (const GraspPoint* g : {&left, &right}) {
      EXPECT_EQ(g->type, GraspType::Pendent);
      EXPECT_NEAR(g->p.y, kLipY, 1e-6);
      EXPECT_NEAR(g->p.z, kLipZ, 1e-6);
      EXPECT_NEAR(g->n.y, -std::sqrt(0.5), 1e-3);
      EXPECT_NEAR(g->n.z, -std::sqrt(0.5), 1e-3);
    }
    EXPECT_NEAR(left.p.x - right.p.x, 0.2, 1e-6);
    const double middle = 0.5 * (left.p.x + right.p.x);
    EXPECT_GT(middle, lastMiddle + 0.3);
    lastMiddle = middle;
  }
  EXPECT_LT(env->grasps[std::size_t(lip->rungs.front()[1])].p.x, 0.35);  // in reach of the start (x 0.2)
  EXPECT_GT(lastMiddle, 3.5);                                             // over the landing
  EXPECT_LT(lastMiddle, kSlabX1);
}

// ledgehang3d end to end, two seeds: segments walk (reach up), swing, free (the drop), walk;
// while swinging only the hands hold, on the lip's pendent holds, at least one at every frame,
// one changing at a time; the hand ahead never behind the other; the body faces the slab
// (the pelvis in front of the lip, the hands above the head, the toes clear of the ground).
TEST(Hang3d, LipTraversedHangingThenDropAndWalk) {
  const fs::path folder = scratchFolder("hang3d_plan");
  const std::string scene = kLedgeHang3d + "scene.json";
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

    const json motion = readJson(out / "motion.json");
    const json& grasps = motion["grasps"];
    const json& frames = motion["frames"];
    const int pelvis = jointIndex(motion, "pelvis"), head = jointIndex(motion, "head");
    const int leftHand = jointIndex(motion, "l_hand"), rightHand = jointIndex(motion, "r_hand");
    const int leftToe = jointIndex(motion, "l_toe"), rightToe = jointIndex(motion, "r_toe");
    std::map<std::string, int> previous;
    std::set<int> lipHeld;
    long swingFrames = 0;
    double furthest = -HUGE_VAL;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const json& frame = frames[f];
      std::map<std::string, int> held;
      for (const json& c : frame["contacts"]) held[c["effector"]] = c["grasp"];
      if (frame["mode"] == "swing") {
        ++swingFrames;
        EXPECT_FALSE(held.count("l_foot") || held.count("r_foot")) << "frame " << f;
        EXPECT_TRUE(held.count("l_hand") || held.count("r_hand")) << "frame " << f;
        for (const auto& [effector, g] : held) {
          const json& grasp = grasps[std::size_t(g)];
          EXPECT_EQ(grasp["type"], "pendent") << "frame " << f;
          EXPECT_NEAR(double(grasp["p"][1]), kLipY, 1e-6) << "frame " << f;
          EXPECT_NEAR(double(grasp["p"][2]), kLipZ, 1e-6) << "frame " << f;
          lipHeld.insert(g);
          furthest = std::max(furthest, double(grasp["p"][0]));
        }
        const json& joints = frame["joints_world"];
        const double headY = double(joints[std::size_t(head)][1]);
        EXPECT_GT(double(joints[std::size_t(leftHand)][1]), headY) << "frame " << f;
        EXPECT_GT(double(joints[std::size_t(rightHand)][1]), headY) << "frame " << f;
        // The hand ahead (left, facing the slab) never behind the other.
        EXPECT_GT(double(joints[std::size_t(leftHand)][0]), double(joints[std::size_t(rightHand)][0])) << "frame " << f;
        EXPECT_LT(double(joints[std::size_t(pelvis)][2]), kLipZ) << "frame " << f;
        for (int toe : {leftToe, rightToe}) {
          const double x = double(joints[std::size_t(toe)][0]);
          EXPECT_GT(double(joints[std::size_t(toe)][1]), groundAt(x) + 0.03) << "frame " << f;
        }
        int changed = 0;
        for (const char* hand : {"l_hand", "r_hand"})
          changed += held.count(hand) && previous.count(hand) && held[hand] != previous[hand];
        EXPECT_LE(changed, 1) << "frame " << f;
      }
      previous = held;
    }
    EXPECT_GT(swingFrames, 100);
    EXPECT_GE(lipHeld.size(), 10u);
    EXPECT_GT(furthest, 3.5);  // the lip held out over the landing
    // The drop onto the landing, both feet on its load points.
    const json& free = report["segments"][2];
    const json& landed = frames[std::size_t(free["last_frame"]) + 1];
    EXPECT_EQ(landed["contacts"].size(), 2u);
    for (const json& c : landed["contacts"]) {
      EXPECT_EQ(grasps[std::size_t(c["grasp"])]["type"], "load");
      EXPECT_NEAR(double(grasps[std::size_t(c["grasp"])]["p"][1]), -0.4, 1e-3);
    }
  }
}

// The same scene mirrored across the way (z -> -z, the slab on the other side, faces wound
// back): the body faces -z, so its right hand is the one ahead and leads; planned and
// verified, the right hand never behind the left while hanging.
TEST(Hang3d, MirroredLipIsLedByTheOtherHand) {
  const fs::path folder = scratchFolder("hang3d_mirror");
  {
    std::ifstream in(kLedgeHang3d + "ledgehang3d.obj");
    std::ofstream out(folder / "mirror.obj");
    out.precision(12);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream fields(line.substr(std::min<std::size_t>(2, line.size())));
      if (line.rfind("v ", 0) == 0) {
        double x, y, z;
        fields >> x >> y >> z;
        out << "v " << x << " " << y << " " << -z << "\n";
      } else if (line.rfind("f ", 0) == 0) {
        std::string a, b, c;
        fields >> a >> b >> c;
        out << "f " << a << " " << c << " " << b << "\n";
      } else {
        out << line << "\n";
      }
    }
  }
  json scene = readJson(kLedgeHang3d + "scene.json");
  scene["environment"]["mesh"] = "mirror.obj";
  std::ofstream(folder / "scene.json") << scene.dump(2);
  const std::string scenePath = (folder / "scene.json").string();

  const auto env = buildEnvironment(loadScene(scenePath), false);
  const std::optional<MonkeyBars> lip = findMonkeyBars(*env);
  ASSERT_TRUE(lip && lip->lip);
  EXPECT_NEAR(lip->facing.z, -1.0, 1e-6);

  const fs::path out = folder / "out";
  const auto plan = runClamber("plan " + shellQuote(scenePath) + " -o " + shellQuote(out.string()) + " --seed 1 --quiet");
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  const auto verify = runClamber("verify " + shellQuote(scenePath) + " " + shellQuote((out / "motion.json").string()));
  EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
  const json motion = readJson(out / "motion.json");
  const int leftHand = jointIndex(motion, "l_hand"), rightHand = jointIndex(motion, "r_hand");
  long swingFrames = 0;
  for (const json& frame : motion["frames"]) {
    if (frame["mode"] != "swing") continue;
    ++swingFrames;
    const json& joints = frame["joints_world"];
    EXPECT_GT(double(joints[std::size_t(rightHand)][0]), double(joints[std::size_t(leftHand)][0]));
  }
  EXPECT_GT(swingFrames, 100);
}

}  // namespace
}  // namespace clamber
