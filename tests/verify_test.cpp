// verifyMotion on hand-built worlds: a one-leg figure (hip, knee, foot) steps over a floor,
// hops and lands. The valid motion passes; each corruption fails exactly its own check.
// Then `clamber verify` end to end: exit 0, 1 and 2.
#include "src/motion/Verify.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "geometry/Collision.h"
#include "src/motion/Motion.h"

namespace clamber {
namespace {

using glm::dvec3;

// ---------------------------------------------------------------- fixtures

// A closed axis-aligned box, outward-wound (12 triangles).
TriangleMesh box(const dvec3& lower, const dvec3& upper) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.push_back(glm::vec3(i & 1 ? upper.x : lower.x, i & 2 ? upper.y : lower.y, i & 4 ? upper.z : lower.z));
  const unsigned faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh.triangles.push_back({f[0], f[1], f[2]});
  return mesh;
}

// The world of a 2D scene in the plane z = 0, built by hand (no files): `mesh` as the
// collision world, closed solids.
std::unique_ptr<Environment> handBuiltEnvironment(const TriangleMesh& mesh) {
  auto environment = std::make_unique<Environment>();
  environment->scene.path = "floor.json";
  environment->scene.space = Space::Planar;
  environment->scene.plane = PlaneFrame::fromPointNormal(dvec3(0.0), dvec3(0, 0, 1));
  environment->mesh = mesh;
  environment->collision = std::make_unique<CollisionWorld>(mesh);
  environment->solidsClosed = true;
  return environment;
}

std::unique_ptr<Environment> floorEnvironment() { return handBuiltEnvironment(box({-5, -1, -1.5}, {5, 0, 1.5})); }

// Hip (root), knee, foot; two 0.5 m links; the knee bends backwards only.
Skeleton legSkeleton(double thighRadius = 0.05, double shinRadius = 0.04) {
  Skeleton s;
  s.joints = {{"hip", -1}, {"knee", 0}, {"foot", 1}};
  SkeletonLink thigh;
  thigh.name = "thigh";
  thigh.from = 0;
  thigh.to = 1;
  thigh.length = 0.5;
  thigh.radius = thighRadius;
  SkeletonLink shin = thigh;
  shin.name = "shin";
  shin.from = 1;
  shin.to = 2;
  shin.radius = shinRadius;
  s.links = {thigh, shin};
  s.effectors = {{"foot", 2, 1}};
  s.limits = {{"knee", 0, 1, dvec3(0, 0, 1), 0.0, -3.1, 0.0}};
  return s;
}

// Two-link inverse kinematics in the plane z = 0: the knee ahead (+x side) or behind.
dvec3 kneeFor(const dvec3& hip, const dvec3& foot, bool kneeForward) {
  const double d = glm::length(foot - hip);
  const dvec3 u = (foot - hip) / d;
  const dvec3 side = kneeForward ? dvec3(-u.y, u.x, 0.0) : dvec3(u.y, -u.x, 0.0);
  return 0.5 * (hip + foot) + std::sqrt(std::max(0.0, 0.25 - 0.25 * d * d)) * side;
}

struct LegMotionOptions {
  bool kneeForward = true;
  double tiltDegrees = 0.0;  // how far the leg tips forward about the foot around frame 30
};

constexpr double kDegrees = M_PI / 180.0;

// Frames 0-60: foot on grasp 0 at the origin, the hip 0.8 m from it swinging forward from
// 112 to 90 degrees above the +x axis (walk), optionally tipping further forward and back.
// Frames 61-69: the whole leg hops 0.2 m forward, at least 0.05 m up (free).
// Frames 70-90: foot on grasp 1 at x = 0.2, hip moving on at 0.01 m a frame (walk).
Motion legMotion(const LegMotionOptions& options = {}) {
  Motion motion;
  motion.fps = 30.0;
  motion.skeleton = legSkeleton();
  motion.grasps = {{dvec3(0, 0, 0), dvec3(0, 1, 0), GraspType::Load, 1.0, -1},
                   {dvec3(0.2, 0, 0), dvec3(0, 1, 0), GraspType::Load, 1.0, -1}};
  auto planted = [&](const dvec3& hip, const dvec3& foot, int grasp) {
    MotionFrame frame;
    frame.jointsWorld = {hip, kneeFor(hip, foot, options.kneeForward), foot};
    frame.q = {hip.x, hip.y};
    frame.mode = Mode::Walk;
    frame.contacts = {{0, grasp}};
    return frame;
  };
  for (int t = 0; t <= 60; ++t) {
    const double tilt = t >= 2 && t <= 58 ? std::pow(std::sin(M_PI * (t - 2) / 56.0), 2.0) : 0.0;
    const double angle = (112.0 - 22.0 * t / 60.0 - options.tiltDegrees * tilt) * kDegrees;
    const dvec3 hip = motion.grasps[0].p + 0.8 * dvec3(std::cos(angle), std::sin(angle), 0.0);
    motion.frames.push_back(planted(hip, motion.grasps[0].p, 0));
  }
  const MotionFrame takeOff = motion.frames.back();
  for (int i = 1; i <= 9; ++i) {
    MotionFrame frame = takeOff;
    const dvec3 shift(0.02 * i, 0.05 + 0.05 * std::sin(M_PI * i / 10.0), 0.0);
    for (dvec3& p : frame.jointsWorld) p += shift;
    frame.mode = Mode::Free;
    frame.contacts.clear();
    motion.frames.push_back(frame);
  }
  const dvec3 landingHip = takeOff.jointsWorld[0] + dvec3(0.2, 0.0, 0.0);
  for (int j = 0; j <= 20; ++j)
    motion.frames.push_back(planted(landingHip + dvec3(0.01 * j, 0.0, 0.0), motion.grasps[1].p, 1));
  return motion;
}

void setEnds(Environment& environment, const Motion& motion) {
  environment.scene.startRoot = motion.frames.front().jointsWorld[0];
  environment.scene.goalRoot = motion.frames.back().jointsWorld[0];
  environment.scene.goalTolerance = 0.3;
}

std::string describe(const VerifyResult& result) {
  std::string text;
  for (const std::string& line : result.failures) text += "  " + line + "\n";
  return text;
}

void expectOnly(const VerifyResult& result, const std::string& check) {
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failedChecks, std::vector<std::string>{check}) << describe(result);
  ASSERT_FALSE(result.failures.empty());
  EXPECT_NE(result.failures[0].find(check + ": "), std::string::npos) << result.failures[0];
}

// ---------------------------------------------------------------- verifyMotion

TEST(Verify, ValidMotionPasses) {
  auto environment = floorEnvironment();
  const Motion motion = legMotion();
  setEnds(*environment, motion);
  const VerifyResult result = verifyMotion(*environment, motion);
  EXPECT_TRUE(result.passed) << describe(result);
  EXPECT_TRUE(result.failures.empty());
  EXPECT_EQ(result.failureCount, 0u);
  EXPECT_EQ(result.maxPenetration, 0.0);
  EXPECT_LT(result.maxContactDrift, 1e-12);
  EXPECT_LT(result.maxContactDistance, 1e-12);
  EXPECT_LT(result.maxLinkLengthError, 1e-12);
  EXPECT_GT(result.maxJointStep, 0.05);  // the take-off frame
  EXPECT_LT(result.maxJointStep, 0.1);
}

TEST(Verify, StretchedLinkFailsKinematics) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  std::vector<dvec3>& joints = motion.frames[10].jointsWorld;
  joints[1] += 0.01 * glm::normalize(joints[1] - joints[0]);  // thigh 0.51 m
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "kinematics");
  EXPECT_EQ(result.failures[0].rfind("frame 10: kinematics: link thigh is 0.5100 m long", 0), 0u) << result.failures[0];
  EXPECT_NEAR(result.maxLinkLengthError, 0.01, 1e-9);
}

TEST(Verify, ContactDriftOfFiveMillimetresFailsContacts) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  for (std::size_t f = 80; f < motion.frames.size(); ++f)  // the standing leg slides 5 mm
    for (dvec3& p : motion.frames[f].jointsWorld) p.x += 0.005;
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "contacts");
  EXPECT_NEAR(result.maxContactDrift, 0.005, 1e-9);
  EXPECT_NE(result.failures[0].find("frame 80: contacts: foot has slid 0.0050 m on grasp 1"), std::string::npos)
      << result.failures[0];
}

TEST(Verify, DriftJustInsideTheToleranceStillPasses) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  for (std::size_t f = 80; f < motion.frames.size(); ++f)
    for (dvec3& p : motion.frames[f].jointsWorld) p.x += 0.0015;
  const VerifyResult result = verifyMotion(*environment, motion);
  EXPECT_TRUE(result.passed) << describe(result);
  EXPECT_NEAR(result.maxContactDrift, 0.0015, 1e-9);
}

TEST(Verify, LinkThroughTheFloorFailsCollision) {
  auto environment = floorEnvironment();
  // The leg tips forward until, at frame 30, the knee is 0.0186 m above the floor: the
  // thigh (radius 0.05) is 0.031 m deep, the trimmed shin (radius 0.04) 0.04 - trim*sin(2.13 deg).
  const Motion motion = legMotion({true, 62.0});
  setEnds(*environment, motion);
  VerifyOptions options;
  options.linesPerCheck = 100;
  const VerifyResult result = verifyMotion(*environment, motion, options);
  expectOnly(result, "collision");
  const double trim = kContactTrimRadii * 0.04;
  EXPECT_NEAR(result.maxPenetration, 0.04 - trim * std::sin(2.13 * kDegrees), 1e-3);
  EXPECT_NE(describe(result).find("frame 30: collision: thigh penetrates by 0.031"), std::string::npos) << describe(result);
  EXPECT_NE(describe(result).find("frame 30: collision: shin penetrates by 0.03"), std::string::npos) << describe(result);
  // Tipped less (the shin 16 degrees above the floor) the trimmed shin dips at most
  // 0.04 - trim*sin(16 deg) into the floor: measured, and within the 0.01 m allowed.
  const VerifyResult gentle = verifyMotion(*environment, legMotion({true, 48.0}));
  EXPECT_TRUE(gentle.passed) << describe(gentle);
  EXPECT_NEAR(gentle.maxPenetration, std::max(0.0, 0.04 - trim * std::sin((53.0 - 36.87) * kDegrees)), 1e-3);
}

TEST(Verify, JumpOfTwentyCentimetresFailsContinuity) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  for (dvec3& p : motion.frames[65].jointsWorld) p.y += 0.2;  // mid-hop, no contacts
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "continuity");
  EXPECT_EQ(result.failureCount, 6u);  // 3 joints, into and out of frame 65
  EXPECT_NEAR(result.maxJointStep, std::hypot(0.02, 0.2 + 0.05 * (std::sin(M_PI * 0.5) - std::sin(M_PI * 0.4))), 1e-9);
}

TEST(Verify, WalkingWithoutContactFailsSupport) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  motion.frames[65].mode = Mode::Walk;  // in the air
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "support");
  EXPECT_EQ(result.failures[0], "frame 65: support: mode walk with no contact");
}

TEST(Verify, FreeModeWithAContactFailsSupport) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  motion.frames[5].mode = Mode::Free;
  expectOnly(verifyMotion(*environment, motion), "support");
}

TEST(Verify, WrongStartFailsEnds) {
  auto environment = floorEnvironment();
  const Motion motion = legMotion();
  setEnds(*environment, motion);
  environment->scene.startRoot.x -= 0.05;
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "ends");
  EXPECT_EQ(result.failures[0], "frame 0: ends: the root is 0.0500 m from the scene's start");
}

TEST(Verify, MissingTheGoalFailsEnds) {
  auto environment = floorEnvironment();
  const Motion motion = legMotion();
  setEnds(*environment, motion);
  environment->scene.goalRoot.x += 0.31;
  expectOnly(verifyMotion(*environment, motion), "ends");
  environment->scene.goalRoot.x -= 0.02;  // 0.29 m away: inside the tolerance
  EXPECT_TRUE(verifyMotion(*environment, motion).passed);
}

TEST(Verify, JointOutOfThePlaneFailsPlane) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  motion.frames[10].jointsWorld[1].z += 0.005;  // lengths change by 2.5e-5 m only
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "plane");
  EXPECT_EQ(result.failures[0], "frame 10: plane: joint knee is 0.0050 m off the plane");
  // A 3D scene has no plane to keep to.
  environment->scene.space = Space::Spatial;
  EXPECT_TRUE(verifyMotion(*environment, motion).passed);
}

TEST(Verify, KneeBentTheWrongWayFailsLimits) {
  auto environment = floorEnvironment();
  const Motion motion = legMotion({false, 0.0});
  setEnds(*environment, motion);
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "limits");
  EXPECT_EQ(result.failureCount, motion.frames.size());  // every frame
  EXPECT_EQ(result.failures.size(), 5u + 1u);             // 5 lines kept, then the count
  EXPECT_EQ(result.failures.back(), "limits: " + std::to_string(motion.frames.size() - 5) + " more failures not listed");
}

TEST(Verify, FootAwayFromItsGraspFailsContacts) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  motion.grasps[0].p.x -= 0.015;  // the foot now stands 15 mm from the hold it claims
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "contacts");
  EXPECT_NEAR(result.maxContactDistance, 0.015, 1e-9);
}

TEST(Verify, GraspInMidAirFailsContacts) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  for (MotionFrame& frame : motion.frames)
    for (dvec3& p : frame.jointsWorld) p.y += 0.3;  // everything, holds included, 0.3 m up
  for (GraspPoint& g : motion.grasps) g.p.y += 0.3;
  setEnds(*environment, motion);
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "contacts");
  EXPECT_EQ(result.failureCount, 2u);
  EXPECT_NE(result.failures[0].find("grasp 0 lies more than 0.0800 m from the surface"), std::string::npos) << result.failures[0];
}

TEST(Verify, LinkBuriedInsideAClosedSolidFailsCollision) {
  auto environment = floorEnvironment();
  Motion motion;
  motion.skeleton = legSkeleton();
  MotionFrame frame;
  frame.mode = Mode::Free;
  frame.jointsWorld = {dvec3(-0.5, -0.5, 0), dvec3(0, -0.5, 0), dvec3(0.5, -0.5, 0)};  // 0.5 m deep in the floor
  motion.frames = {frame};
  setEnds(*environment, motion);
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "collision");
  EXPECT_NE(result.failures[0].find("thigh is inside a solid"), std::string::npos) << result.failures[0];
  EXPECT_GT(result.maxPenetration, 0.5);
  // Without closed solids only the surface distance counts, and it sees nothing here.
  environment->solidsClosed = false;
  EXPECT_TRUE(verifyMotion(*environment, motion).passed);
}

TEST(Verify, JointPassingThroughAThinWallFailsCollision) {
  auto environment = handBuiltEnvironment(box({-0.001, 0.0, -1.0}, {0.001, 2.0, 1.0}));
  Motion motion;
  motion.skeleton = legSkeleton(0.001, 0.001);
  for (double x : {-0.04, 0.04}) {
    MotionFrame frame;
    frame.mode = Mode::Free;
    frame.jointsWorld = {dvec3(x, 1.1, 0), dvec3(x, 0.6, 0), dvec3(x, 0.1, 0)};
    motion.frames.push_back(frame);
  }
  setEnds(*environment, motion);
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "collision");
  EXPECT_EQ(result.failureCount, 3u);
  EXPECT_EQ(result.failures[0], "frame 1: collision: joint hip passes through the surface since frame 0");
  EXPECT_EQ(result.maxPenetration, 0.0);  // the capsules themselves are clear
}

TEST(Verify, MotionThatDoesNotFitItsSkeletonFailsStructureWithoutCrashing) {
  auto environment = floorEnvironment();
  Motion motion = legMotion();
  setEnds(*environment, motion);
  motion.frames[3].jointsWorld.pop_back();
  motion.frames[4].contacts.push_back({5, 0});
  const VerifyResult result = verifyMotion(*environment, motion);
  expectOnly(result, "structure");
  EXPECT_EQ(result.failureCount, 2u);
}

// ---------------------------------------------------------------- clamber verify

struct CommandResult {
  int exitCode = -1;
  std::string out, err;
};

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class VerifyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() / ("clamber-verify-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    saveObj(box({-5, -1, -1.5}, {5, 0, 1.5}), (folder_ / "floor.obj").string());
    const Motion motion = legMotion();
    const dvec3 start = motion.frames.front().jointsWorld[0], goal = motion.frames.back().jointsWorld[0];
    nlohmann::json scene = {
        {"format", "clamber.scene/1"},
        {"space", "2d"},
        {"environment", {{"mesh", "floor.obj"}, {"up", "+y"}, {"scale", 1.0}}},
        {"plane", {{"origin", {0, 0, 0}}, {"normal", {0, 0, 1}}}},
        {"character", "planar10"},
        {"start", {{"root", {start.x, start.y, start.z}}, {"mode", "walk"}}},
        {"goal", {{"root", {goal.x, goal.y, goal.z}}, {"tolerance", 0.3}}},
        {"grasps", {{{"p", {0, 0, 0}}, {"type", "load"}}, {{"p", {0.2, 0, 0}}, {"type", "load"}}}}};
    std::ofstream(folder_ / "scene.json") << scene.dump(2);
    write("good.json", motionToJson(motion, WorldFrame{}));
    write("knee.json", motionToJson(legMotion({false, 0.0}), WorldFrame{}));
    nlohmann::json broken = nlohmann::json::parse(motionToJson(motion, WorldFrame{}));
    broken["frames"][1]["joints_world"].erase(1);
    write("broken.json", broken.dump());
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  void write(const std::string& name, const std::string& text) { std::ofstream(folder_ / name) << text; }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  CommandResult run(const std::string& arguments) const {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string command = std::string("'") + CLAMBER_BINARY + "' verify " + arguments + " > '" + out + "' 2> '" + err + "'";
    const int status = std::system(command.c_str());
    CommandResult result;
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = readText(out);
    result.err = readText(err);
    return result;
  }

  std::filesystem::path folder_;
};

TEST_F(VerifyCommand, ValidMotionExitsZero) {
  const CommandResult r = run(path("scene.json") + " " + path("good.json"));
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("verify: ok: 91 frames, max penetration 0.0000 m, max drift 0.0000 m", 0), 0u) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(VerifyCommand, FailingMotionExitsOneAndSaysWhy) {
  const CommandResult r = run(path("scene.json") + " " + path("knee.json"));
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("verify: frame 0: limits: knee is at"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verify: FAILED: 91 failures in 91 frames (limits)"), std::string::npos) << r.out;
}

TEST_F(VerifyCommand, JsonAndQuietOutputs) {
  const CommandResult json = run(path("scene.json") + " " + path("knee.json") + " --json");
  EXPECT_EQ(json.exitCode, 1);
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  EXPECT_EQ(parsed["passed"], false);
  EXPECT_EQ(parsed["frames"], 91);
  EXPECT_EQ(parsed["failed_checks"], nlohmann::json::parse("[\"limits\"]"));
  EXPECT_EQ(parsed["failure_count"], 91);
  const CommandResult quiet = run(path("scene.json") + " " + path("good.json") + " --quiet");
  EXPECT_EQ(quiet.exitCode, 0);
  EXPECT_EQ(quiet.out, "");
}

TEST_F(VerifyCommand, MalformedOrMissingFilesExitTwoWithOneLine) {
  const CommandResult broken = run(path("scene.json") + " " + path("broken.json"));
  EXPECT_EQ(broken.exitCode, 2);
  EXPECT_EQ(broken.err, "clamber: " + path("broken.json") + ": frames[1].joints_world: expected 3 points\n");
  EXPECT_EQ(broken.out, "");

  write("text.json", "{\"format\": \"clamber.motion/1\",\n \"fps\": 30,,\n}");
  const CommandResult text = run(path("scene.json") + " " + path("text.json"));
  EXPECT_EQ(text.exitCode, 2);
  EXPECT_EQ(text.err, "clamber: " + path("text.json") + ": line 2: malformed JSON\n");

  const CommandResult missing = run(path("scene.json") + " " + path("nothing.json"));
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.err.find(path("nothing.json")), std::string::npos) << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1);

  const CommandResult noScene = run(path("none.json") + " " + path("good.json"));
  EXPECT_EQ(noScene.exitCode, 2);
  EXPECT_EQ(std::count(noScene.err.begin(), noScene.err.end(), '\n'), 1) << noScene.err;

  const CommandResult noArguments = run("");
  EXPECT_EQ(noArguments.exitCode, 2);
}

}  // namespace
}  // namespace clamber
