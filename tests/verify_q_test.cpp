// `verify` and frames[].q: for a motion of the scene's own character, forward kinematics of q
// must reproduce joints_world, and q must stay within the character's coordinate ranges (the
// humanoid's 3-DOF shoulders, hips, spine and neck included). Hand-made humanoid motions
// (tests/support/HumanoidMotion.h) that break each fail with one line naming frame and joint
// or coordinate; a planar10 motion in a 2D scene is checked the same way; a motion in a
// skeleton of its own is checked from its positions alone and says so.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/Collision.h"
#include "src/character/Character.h"
#include "src/character/Planar10.h"
#include "src/motion/Verify.h"
#include "tests/support/HumanoidMotion.h"
#include "tests/support/Meshes.h"
#include "tests/support/RunClamber.h"
#include "tests/support/VerifyLines.h"

namespace clamber {
namespace {

using glm::dvec3;
using testing::coordinateIndex;
using testing::humanoidMotion;
using testing::HumanoidMotionOptions;
using testing::setConfiguration;

// A 3D world: a closed floor slab whose top is at `top`, for the scene's `character`.
std::unique_ptr<Environment> floorWorld(double top, const std::string& character) {
  auto environment = std::make_unique<Environment>();
  environment->scene.path = "world3d.json";
  environment->scene.space = Space::Spatial;
  environment->scene.character = character;
  environment->mesh = testing::makeBox({-3, float(top) - 0.2f, -3}, {3, float(top), 3});
  environment->collision = std::make_unique<CollisionWorld>(environment->mesh);
  environment->solidsClosed = true;
  return environment;
}

using testing::describe;
using testing::hasLine;
using testing::verifyWithEnds;

class VerifyHumanoid : public ::testing::Test {
 protected:
  void SetUp() override {
    character_ = makeCharacter("humanoid", nullptr);
    motion_ = humanoidMotion(*character_, HumanoidMotionOptions{}, &sole_);
    world_ = floorWorld(sole_, "humanoid");
  }
  // Frame f with coordinate `name` changed by `delta`; joints_world follows when `consistent`.
  void bend(std::size_t f, const std::string& name, double delta, bool consistent) {
    MotionFrame& frame = motion_.frames[f];
    Config q;
    q.size = int(frame.q.size());
    for (int j = 0; j < q.size; ++j) q[j] = frame.q[std::size_t(j)];
    const int j = coordinateIndex(*character_, name);
    ASSERT_GE(j, 0) << name;
    q[j] += delta;
    if (consistent) {
      setConfiguration(*character_, q, frame);
    } else {
      frame.q[std::size_t(j)] = q[j];
    }
  }
  double coordinate(std::size_t f, const std::string& name) const {
    return motion_.frames[f].q[std::size_t(coordinateIndex(*character_, name))];
  }

  std::unique_ptr<CharacterModel> character_;
  Motion motion_;
  double sole_ = 0.0;
  std::unique_ptr<Environment> world_;
};

TEST_F(VerifyHumanoid, MotionFromForwardKinematicsPasses) {
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  EXPECT_TRUE(result.passed) << describe(result);
  EXPECT_TRUE(result.configurationChecked);
  EXPECT_LT(result.maxConfigurationError, 1e-12);
}

TEST_F(VerifyHumanoid, QThatDisagreesWithJointsWorldFails) {
  // The left elbow bent 0.3 rad further in q only: the hand is where q puts it no longer.
  bend(40, "l_elbow", 0.3, false);
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  EXPECT_FALSE(result.passed);
  ASSERT_EQ(result.failedChecks, std::vector<std::string>{"kinematics"}) << describe(result);
  ASSERT_EQ(result.failures.size(), 1u) << describe(result);
  EXPECT_EQ(result.failures[0].rfind("frame 40: kinematics: q places joint l_hand 0.", 0), 0u) << describe(result);
  EXPECT_GT(result.maxConfigurationError, 0.05);
}

TEST_F(VerifyHumanoid, TwistOnlyQShowsInTheChildJoints) {
  // Thoracic twist turns the shoulders about the spine: a q twisted 0.2 rad more than the
  // positions fails at the shoulders and everything they carry.
  bend(10, "thoracic_twist", 0.2, false);
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  EXPECT_TRUE(hasLine(result, "frame 10: kinematics: q places joint l_shoulder ")) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 10: kinematics: q places joint r_hand ")) << describe(result);
  EXPECT_FALSE(hasLine(result, "joint pelvis ")) << describe(result);
  EXPECT_FALSE(hasLine(result, "joint l_knee ")) << describe(result);
}

TEST_F(VerifyHumanoid, EachThreeDofJointOutsideItsRangeFails) {
  // Past the upper end of its range by 0.1 rad in q and in joints_world alike: positions agree
  // with q, link lengths hold, so only the range check can see it.
  struct Case {
    const char* coordinate;
    const char* range;  // as the failure line prints it
  };
  const Case cases[] = {{"l_shoulder_rotation", "[-90.00 deg, 70.00 deg]"},
                        {"r_shoulder_abduction", "[-30.00 deg, 180.00 deg]"},
                        {"lumbar_lateral", "[-35.00 deg, 35.00 deg]"},
                        {"thoracic_twist", "[-45.00 deg, 45.00 deg]"},
                        {"neck_rotation", "[-60.00 deg, 60.00 deg]"},
                        {"r_hip_rotation", "[-45.00 deg, 45.00 deg]"}};
  for (const Case& c : cases) {
    SetUp();
    const std::size_t f = 30;
    const int j = coordinateIndex(*character_, c.coordinate);
    bend(f, c.coordinate, character_->upper(j) + 0.1 - coordinate(f, c.coordinate), true);
    const VerifyResult result = verifyWithEnds(*world_, motion_);
    EXPECT_FALSE(result.passed) << c.coordinate;
    EXPECT_TRUE(hasLine(result, std::string("frame 30: limits: ") + c.coordinate + " is at ")) << describe(result);
    EXPECT_TRUE(hasLine(result, std::string(", outside ") + c.range)) << c.coordinate << ":\n" << describe(result);
    EXPECT_FALSE(hasLine(result, "kinematics")) << describe(result);
  }
}

TEST_F(VerifyHumanoid, ShoulderRotationBeyondItsRangeFailsAloneWithItsRange) {
  // The whole motion's left arm turned 1.25 rad outwards (q and positions alike): it swings
  // past the 90 degree external rotation limit in the frames around the swing's low point.
  for (std::size_t f = 0; f < motion_.frames.size(); ++f) bend(f, "l_shoulder_rotation", -1.25, true);
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  ASSERT_EQ(result.failedChecks, std::vector<std::string>{"limits"}) << describe(result);
  const std::size_t lowest = 3 * motion_.frames.size() / 4;  // sin = -1 there
  bool listed = false;
  for (const std::string& line : result.failures) {
    EXPECT_NE(line.find(": limits: l_shoulder_rotation is at -"), std::string::npos) << line;
    EXPECT_NE(line.find(" deg, outside [-90.00 deg, 70.00 deg]"), std::string::npos) << line;
    listed = listed || line.rfind("frame " + std::to_string(lowest) + ": ", 0) == 0;
  }
  EXPECT_TRUE(listed) << describe(result);
  EXPECT_GT(result.failureCount, 5u);
  EXPECT_LT(result.failureCount, motion_.frames.size() / 2);
}

TEST_F(VerifyHumanoid, TheCharactersJointsWithOtherLinksAreAStructureFailure) {
  // A thinner thigh would dodge collisions: the humanoid's skeleton must be the humanoid's.
  motion_.skeleton.links[10].radius *= 0.5;
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  ASSERT_EQ(result.failedChecks, std::vector<std::string>{"structure"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "link l_thigh differs from the character's in length or radius")) << describe(result);
}

TEST_F(VerifyHumanoid, QOfTheWrongLengthIsAStructureFailure) {
  for (MotionFrame& frame : motion_.frames) frame.q.resize(12);
  const VerifyResult result = verifyWithEnds(*world_, motion_);
  ASSERT_EQ(result.failedChecks, std::vector<std::string>{"structure"}) << describe(result);
  EXPECT_TRUE(hasLine(result, "frame 0: structure: q has 12 values, the character has 31 coordinates")) << describe(result);
}

// planar10 in a 2D scene: the character is built facing the goal, as `clamber plan` does.
TEST(VerifyPlanar10, QIsCheckedInTheScenesPlane) {
  const PlaneFrame plane = PlaneFrame::fromPointNormal(dvec3(0.0), dvec3(0, 0, 1));
  for (double facing : {1.0, -1.0}) {
    const std::unique_ptr<CharacterModel> character = makePlanar10(plane, facing);
    const dvec3 root(0.0, 1.0, 0.0);
    const Config standing = character->standingPose(root, dvec3(facing, 0, 0));
    Pose pose;
    character->forwardKinematics(standing, pose);
    Motion motion;
    motion.skeleton = character->skeleton();
    const double sole = std::min(pose[motion.skeleton.effectors[0].joint].y, pose[motion.skeleton.effectors[1].joint].y);
    for (int effector : {kLeftFoot, kRightFoot}) {
      GraspPoint grasp;
      grasp.p = pose[motion.skeleton.effectors[std::size_t(effector)].joint];
      motion.grasps.push_back(grasp);
    }
    for (int f = 0; f < 20; ++f) {
      MotionFrame frame;
      Config q = standing;
      q[3] += 0.01 * f;  // the neck nods
      setConfiguration(*character, q, frame);
      frame.contacts = {{kLeftFoot, 0}, {kRightFoot, 1}};
      motion.frames.push_back(frame);
    }
    auto world = floorWorld(sole, "planar10");
    world->scene.space = Space::Planar;
    world->scene.plane = plane;
    // The goal ahead of the character: start and goal say which way planar10 faces.
    motion.frames.back().jointsWorld[0] = root;
    world->scene.startRoot = root;
    world->scene.goalRoot = root + dvec3(0.1 * facing, 0, 0);
    world->scene.goalTolerance = 0.3;
    VerifyResult result = verifyMotion(*world, motion);
    EXPECT_TRUE(result.passed) << facing << "\n" << describe(result);
    EXPECT_TRUE(result.configurationChecked);
    motion.frames[7].q[5] += 0.4;  // l_elbow in q only
    result = verifyMotion(*world, motion);
    ASSERT_EQ(result.failures.size(), 1u) << describe(result);
    EXPECT_EQ(result.failures[0].rfind("frame 7: kinematics: q places joint l_hand ", 0), 0u) << describe(result);
  }
}

TEST(VerifyQCommand, TheOkLineSaysWhetherQWasChecked) {
  const std::filesystem::path folder = testing::scratchFolder("verify_q");
  const std::unique_ptr<CharacterModel> character = makeCharacter("humanoid", nullptr);
  double sole = 0.0;
  const Motion motion = humanoidMotion(*character, HumanoidMotionOptions{}, &sole);
  saveObj(testing::makeBox({-3, float(sole) - 0.2f, -3}, {3, float(sole), 3}), (folder / "floor.obj").string());
  const dvec3 start = motion.frames.front().jointsWorld[0];
  const nlohmann::json scene = {{"format", "clamber.scene/1"},
                                {"space", "3d"},
                                {"environment", {{"mesh", "floor.obj"}, {"up", "+y"}}},
                                {"character", "humanoid"},
                                {"start", {{"root", {start.x, start.y, start.z}}, {"mode", "walk"}}},
                                {"goal", {{"root", {start.x, start.y, start.z}}, {"tolerance", 0.3}}},
                                {"grasps", "auto"}};
  std::ofstream(folder / "scene.json") << scene.dump(2);
  std::ofstream(folder / "motion.json") << motionToJson(motion, WorldFrame{});
  const std::string arguments = testing::shellQuote((folder / "scene.json").string()) + " " +
                                testing::shellQuote((folder / "motion.json").string());
  testing::CliResult r = testing::runClamber("verify " + arguments);
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(", q matches joints_world\n"), std::string::npos) << r.out;

  nlohmann::json broken = nlohmann::json::parse(motionToJson(motion, WorldFrame{}));
  broken["frames"][12]["q"][coordinateIndex(*character, "r_knee")] = 0.9;
  std::ofstream(folder / "motion.json") << broken.dump();
  r = testing::runClamber("verify " + arguments);
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("verify: frame 12: kinematics: q places joint r_ankle "), std::string::npos) << r.out;
  r = testing::runClamber("verify --json " + arguments);
  EXPECT_EQ(nlohmann::json::parse(r.out)["q_checked"], true) << r.out;
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace clamber
