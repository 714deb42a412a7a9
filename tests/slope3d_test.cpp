// meshes/slope3d: a 25 degree ramp walked up with the trailing heel lifted (docs/planner.md,
// "Up a steep slope"). Both feet flat on it need about 46 degrees of ankle dorsiflexion where
// the humanoid has 38, so without the rolled trailing foot the walk stops at the ramp's foot.
// The goal is on the ramp's level top: the walk goes on over the crest onto level ground.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/Meshes.h"
#include "tests/support/MotionJson.h"
#include "tests/support/RunClamber.h"

namespace {

namespace fs = std::filesystem;
using clamber::testing::boxObj;
using clamber::testing::jointIndex;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using nlohmann::json;

// The ramp of tools/make_scenes.py's slope3d: its surface rises at 25 degrees along +x from
// (2.0, 0) (+y up) to its crest at x = 5.0, 1.4 m up, then its level top to x = 6.6.
constexpr double kFootX = 2.0, kCrestX = 5.0, kTop = 1.4;
const double kSlope = 25.0 * 3.14159265358979 / 180.0;

// Distance of a point above the ramp's plane (along its normal); over the ramp only.
double aboveRamp(const json& p) {
  return (double(p[1]) - (double(p[0]) - kFootX) * std::tan(kSlope)) * std::cos(kSlope);
}

// Plans `scene` with `seed` into `out` and verifies it: the motion, or null (with the failure
// recorded) when the plan did not exit 0.
json planAndVerify(const std::string& scene, int seed, const fs::path& out) {
  const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out.string()) + " --seed " +
                               std::to_string(seed) + " --quiet --no-viewer");
  EXPECT_EQ(plan.exitCode, 0) << plan.err;
  if (plan.exitCode != 0) return json();
  const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote((out / "motion.json").string()));
  EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
  std::ifstream in(out / "motion.json");
  return json::parse(in);
}

struct Rolled {
  int frames = 0;          // frames with a foot out of contact, its toe within 2 cm of the ramp
  double highestHeel = 0;  // [m] that foot's sole point above the ramp, the most in those frames
};

// Frames where the trailing foot is rolled onto its toe: out of contact while the other foot
// holds, the toe capsule (radius 0.03 m) within 2 cm of the ramp, the heel behind the toe.
Rolled rolledFrames(const json& motion) {
  Rolled out;
  for (const json& frame : motion["frames"]) {
    bool held[2] = {false, false};
    for (const json& c : frame["contacts"]) {
      if (c["effector"] == "l_foot") held[0] = true;
      if (c["effector"] == "r_foot") held[1] = true;
    }
    for (int side = 0; side < 2; ++side) {
      if (held[side] || !held[1 - side]) continue;
      const std::string prefix = side == 0 ? "l_" : "r_";
      const json& toe = frame["joints_world"][jointIndex(motion, prefix + "toe")];
      const json& sole = frame["joints_world"][jointIndex(motion, prefix + "foot")];
      const json& other = frame["joints_world"][jointIndex(motion, (side == 0 ? "r_" : "l_") + std::string("foot"))];
      const bool onRamp = double(toe[0]) > kFootX + 0.2 && double(toe[0]) < kCrestX - 0.2;
      const bool trailing = double(sole[0]) < double(other[0]);
      if (!onRamp || !trailing || aboveRamp(toe) - 0.03 > 0.02) continue;
      EXPECT_LT(double(sole[0]), double(toe[0]));  // the heel behind its toe, up the slope
      ++out.frames;
      out.highestHeel = std::max(out.highestHeel, aboveRamp(sole));
    }
  }
  return out;
}

TEST(Slope3d, WalkedUpWithTheTrailingHeelLifted) {
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/slope3d/scene.json";
  for (int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify(scene, seed, scratchFolder("slope3d_" + std::to_string(seed)) / "out");
    ASSERT_FALSE(motion.is_null());
    // The walk ends on the level top, past the crest: the pelvis over it, both soles on it.
    const json& last = motion["frames"].back()["joints_world"];
    EXPECT_GT(double(last[0][0]), kCrestX + 0.3);
    EXPECT_GT(double(last[0][1]), kTop + 0.7);
    for (const char* sole : {"l_foot", "r_foot"}) {
      SCOPED_TRACE(sole);
      EXPECT_GT(double(last[jointIndex(motion, sole)][0]), kCrestX);
      EXPECT_NEAR(double(last[jointIndex(motion, sole)][1]), kTop, 0.01);
    }
    const Rolled rolled = rolledFrames(motion);
    EXPECT_GE(rolled.frames, 6);  // about 3 frames per rolled step (seed 1: 11)
    // The heel is up: its sole point well clear of the ramp (flat, it would lie on it).
    EXPECT_GT(rolled.highestHeel, 0.05);
  }
}

// The same 25 degree slope 1.0 m high (its crest at x = 2.0 + 1.0 / tan 25 = 4.145), then
// 3 m level, on a floor: over this crest main's binary before the step's continuity rule
// (docs/walk3d.md, "Over the crest onto level ground") stopped on seeds 3, 8, 9 and 10, a
// stance knee's swivel flipping 3 cm below the crest.
TEST(Slope3d, OverALowerRampsCrestOntoItsTop) {
  const double top = 1.0, crest = kFootX + top / std::tan(kSlope), end = crest + 3.0, embed = 0.02;
  const fs::path folder = scratchFolder("slope3d_crest");
  {
    // The ramp: a prism over its profile (x, y), from z = 0 to 2, outward-wound.
    const double profile[4][2] = {{kFootX - embed / std::tan(kSlope), -embed}, {end, -embed}, {end, top}, {crest, top}};
    std::ofstream obj(folder / "ramp.obj");
    obj << boxObj(0.0, -0.2, 0.0, end, 0.0, 2.0, 0);
    for (double z : {0.0, 2.0})
      for (const auto& p : profile) obj << "v " << p[0] << " " << p[1] << " " << z << "\n";
    obj << "f 13 14 15\nf 13 15 16\nf 9 11 10\nf 9 12 11\n";  // the caps at z = 2 and z = 0
    for (int k = 0; k < 4; ++k) {
      const int a = 9 + k, b = 9 + (k + 1) % 4;
      obj << "f " << a << " " << b << " " << b + 4 << "\nf " << a << " " << b + 4 << " " << a + 4 << "\n";
    }
    std::ofstream scene(folder / "scene.json");
    scene << json{{"format", "clamber.scene/1"}, {"space", "3d"},
                  {"environment", {{"mesh", "ramp.obj"}, {"up", "+y"}, {"scale", 1.0}}}, {"character", "humanoid"},
                  {"start", {{"root", {0.8, 0.9, 1.0}}, {"mode", "walk"}}},
                  {"goal", {{"root", {crest + 1.0, top + 0.9, 1.0}}, {"tolerance", 0.3}}}, {"grasps", "auto"},
                  {"planner", {{"seed", 1}, {"time_limit_s", 60}, {"voxel", 0.05}}}}
                     .dump();
  }
  const std::string scene = (folder / "scene.json").string();
  for (int seed : {3, 8}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json motion = planAndVerify(scene, seed, folder / ("out" + std::to_string(seed)));
    ASSERT_FALSE(motion.is_null());
    const json& last = motion["frames"].back()["joints_world"];
    for (const char* sole : {"l_foot", "r_foot"}) {
      SCOPED_TRACE(sole);
      EXPECT_GT(double(last[jointIndex(motion, sole)][0]), crest);
      EXPECT_NEAR(double(last[jointIndex(motion, sole)][1]), top, 0.01);
    }
  }
}

}  // namespace
