// Motion writers and readers: motion.json round trip and its error messages, report.json,
// the contact trimming of frameCapsules, the BVH export checked by re-running its forward
// kinematics (our own parser, and three.js's BVHLoader when node and three are installed),
// and the preview SVG.
#include "src/motion/Motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "src/scene/Environment.h"
#include "src/motion/Preview.h"
#include "src/character/Skeleton.h"
#include "tests/support/BvhFile.h"

namespace clamber {
namespace {

using glm::dvec3;
using Json = nlohmann::ordered_json;
using testing::BvhFile;
using testing::BvhNode;
using testing::bvhPositions;
using testing::parseBvh;
using testing::findThree;

// ---------------------------------------------------------------- fixtures

// An 11-joint figure with branches at the pelvis and at the chest (the BVH layout's hard
// part): pelvis 0; l_knee 1, l_foot 2; r_knee 3, r_foot 4; chest 5, head 6;
// l_elbow 7, l_hand 8; r_elbow 9, r_hand 10.
Skeleton branchingSkeleton() {
  Skeleton s;
  const char* names[] = {"pelvis", "l_knee", "l_foot", "r_knee", "r_foot", "chest",
                         "head",   "l_elbow", "l_hand", "r_elbow", "r_hand"};
  const int parents[] = {-1, 0, 1, 0, 3, 0, 5, 5, 7, 5, 9};
  for (int j = 0; j < 11; ++j) s.joints.push_back({names[j], parents[j]});
  auto link = [&](const char* name, int from, int to, double length, double radius, dvec3 rest) {
    SkeletonLink l;
    l.name = name;
    l.from = from;
    l.to = to;
    l.length = length;
    l.radius = radius;
    l.restDirection = glm::normalize(rest);
    s.links.push_back(l);
  };
  link("l_thigh", 0, 1, 0.45, 0.07, {0.1, -1, 0});
  link("l_shin", 1, 2, 0.43, 0.05, {0, -1, 0});
  link("r_thigh", 0, 3, 0.45, 0.07, {-0.1, -1, 0});
  link("r_shin", 3, 4, 0.43, 0.05, {0, -1, 0});
  link("spine", 0, 5, 0.5, 0.12, {0, 1, 0});
  link("neck_head", 5, 6, 0.3, 0.1, {0, 1, 0.05});
  link("l_upper_arm", 5, 7, 0.3, 0.05, {1, 0, 0});
  link("l_forearm", 7, 8, 0.28, 0.04, {1, 0, 0});
  link("r_upper_arm", 5, 9, 0.3, 0.05, {-1, 0, 0});
  link("r_forearm", 9, 10, 0.28, 0.04, {-1, 0, 0});
  s.effectors = {{"l_foot", 2, 1}, {"r_foot", 4, 3}, {"l_hand", 8, 7}, {"r_hand", 10, 9}};
  s.limits.push_back({"l_knee", 0, 1, glm::normalize(dvec3(0.0, 0.0, 1.0)), 0.0, -2.5, 0.1});
  s.limits.push_back({"l_shoulder", 4, 6, dvec3(0.0, 0.0, 1.0), M_PI, -1.0, 3.0});
  return s;
}

// Joint positions from a root and one world direction per link (links are in tree order).
std::vector<dvec3> placeJoints(const Skeleton& s, const dvec3& root, const std::vector<dvec3>& directions) {
  std::vector<dvec3> joints(s.joints.size(), root);
  for (std::size_t l = 0; l < s.links.size(); ++l) {
    const SkeletonLink& link = s.links[l];
    joints[std::size_t(link.to)] = joints[std::size_t(link.from)] + link.length * glm::normalize(directions[l]);
  }
  return joints;
}

// Random directions, plus the awkward ones: along the rest direction, against it (the
// shortest rotation is a half turn about an arbitrary axis) and a local 90-degree X turn
// (ZXY gimbal lock).
Motion branchingMotion(int frameCount, unsigned seed) {
  Motion m;
  m.fps = 24.0;
  m.skeleton = branchingSkeleton();
  m.grasps.push_back({dvec3(1.0, 0.0, 0.25), dvec3(0, 1, 0), GraspType::Load, 0.9, 3});
  m.grasps.push_back({dvec3(1.5, 2.0, -0.5), dvec3(0, -1, 0), GraspType::Pendent, 0.5, 7});
  m.grasps.push_back({dvec3(-2.0, 1.25, 3.0), dvec3(1, 0, 0), GraspType::Hybrid, 0.7, -1});
  std::mt19937 random(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::size_t linkCount = m.skeleton.links.size();
  for (int f = 0; f < frameCount; ++f) {
    std::vector<dvec3> directions(linkCount);
    for (std::size_t l = 0; l < linkCount; ++l) {
      dvec3 d(gauss(random), gauss(random), gauss(random));
      if (glm::length(d) < 1e-3) d = dvec3(0, -1, 0);
      directions[l] = d;
    }
    if (f == 1)
      for (std::size_t l = 0; l < linkCount; ++l) directions[l] = m.skeleton.links[l].restDirection;
    if (f == 2)
      for (std::size_t l = 0; l < linkCount; ++l) directions[l] = -m.skeleton.links[l].restDirection;
    if (f == 3) {
      for (std::size_t l = 0; l < linkCount; ++l) directions[l] = m.skeleton.links[l].restDirection;
      // The thighs stay at rest, so each shin's local turn is exactly 90 degrees about X.
      directions[1] = dvec3(0, 0, 1);
      directions[3] = dvec3(0, 0, -1);
    }
    MotionFrame frame;
    const dvec3 root(0.1 * f, 0.9 + 0.01 * f, -0.05 * f);
    frame.jointsWorld = placeJoints(m.skeleton, root, directions);
    frame.q = {root.x, root.y, root.z, 0.25 * f, -1.0 / 3.0};
    frame.mode = f % 2 ? Mode::Climb : Mode::Walk;
    frame.contacts.push_back({0, 0});
    if (f % 3 == 0) frame.contacts.push_back({3, 1});
    m.frames.push_back(frame);
  }
  return m;
}

// ---------------------------------------------------------------- Skeleton.cpp

TEST(Skeleton, EffectorIndexFindsNamesAndReportsMissingOnes) {
  const Skeleton s = branchingSkeleton();
  EXPECT_EQ(s.effectorIndex("l_foot"), 0);
  EXPECT_EQ(s.effectorIndex("r_hand"), 3);
  EXPECT_EQ(s.effectorIndex("tail"), -1);
}

TEST(Skeleton, SignedAngleIsRightHandedAndIgnoresTheAxisComponent) {
  const dvec3 z(0, 0, 1);
  EXPECT_NEAR(signedAngle({1, 0, 0}, {0, 1, 0}, z), M_PI / 2, 1e-12);
  EXPECT_NEAR(signedAngle({1, 0, 0}, {0, 1, 0}, -z), -M_PI / 2, 1e-12);
  EXPECT_NEAR(signedAngle({1, 0, 5}, {1, 1, -3}, 2.0 * z), M_PI / 4, 1e-12);  // projected first
  EXPECT_NEAR(std::fabs(signedAngle({1, 0, 0}, {-1, 0, 0}, z)), M_PI, 1e-12);
  EXPECT_NEAR(signedAngle({0, -1, 0}, {1, 0, 0}, z), M_PI / 2, 1e-12);
}

TEST(Skeleton, HingeAngleSubtractsTheOffsetAndWraps) {
  HingeLimit shoulder{"shoulder", 0, 1, dvec3(0, 0, 1), M_PI, -1.0, 3.0};
  // Spine up, arm hanging down: signed angle pi, minus the offset pi: zero.
  EXPECT_NEAR(hingeAngle(shoulder, {0, 1, 0}, {0, -1, 0}), 0.0, 1e-12);
  // Arm forward (+x) from up is -pi/2 about +z; minus pi wraps to +pi/2.
  EXPECT_NEAR(hingeAngle(shoulder, {0, 1, 0}, {1, 0, 0}), M_PI / 2, 1e-12);
  EXPECT_NEAR(hingeAngle(shoulder, {0, 1, 0}, {-1, 0, 0}), -M_PI / 2, 1e-12);
  HingeLimit knee{"knee", 0, 1, dvec3(0, 0, 1), 0.0, -2.0, 0.0};
  EXPECT_NEAR(hingeAngle(knee, {0, -1, 0}, {-1, -1, 0}), -M_PI / 4, 1e-12);
  HingeLimit wrapped{"w", 0, 1, dvec3(0, 0, 1), -M_PI / 2, -4.0, 4.0};
  const double angle = hingeAngle(wrapped, {1, 0, 0}, {-1, 1e-9, 0});  // pi + pi/2 wraps
  EXPECT_NEAR(angle, -M_PI / 2, 1e-8);
  EXPECT_GT(angle, -M_PI);
  EXPECT_LE(angle, M_PI);
}

// One link from (0,1,0) down to the foot at the origin, radius 0.05.
struct LegFixture {
  Skeleton skeleton;
  std::vector<dvec3> joints;
  LegFixture(double length, double radius) {
    skeleton.joints = {{"hip", -1}, {"foot", 0}};
    SkeletonLink link;
    link.name = "leg";
    link.from = 0;
    link.to = 1;
    link.length = length;
    link.radius = radius;
    skeleton.links.push_back(link);
    skeleton.effectors = {{"foot", 1, 0}};
    joints = {dvec3(0, length, 0), dvec3(0, 0, 0)};
  }
};

TEST(Skeleton, FrameCapsulesTrimTheContactingEndByThreeRadii) {
  LegFixture leg(1.0, 0.05);
  std::vector<Capsule> capsules;
  frameCapsules(leg.skeleton, leg.joints, {}, capsules);
  ASSERT_EQ(capsules.size(), 1u);
  EXPECT_FLOAT_EQ(capsules[0].radius, 0.05f);
  EXPECT_NEAR(capsules[0].a.y, 1.0f, 1e-7);
  EXPECT_NEAR(capsules[0].b.y, 0.0f, 1e-7);

  frameCapsules(leg.skeleton, leg.joints, {Contact{0, 0}}, capsules);
  ASSERT_EQ(capsules.size(), 1u);
  EXPECT_NEAR(capsules[0].a.y, 1.0f, 1e-7);  // the free end stays
  EXPECT_NEAR(capsules[0].b.y, float(kContactTrimRadii * 0.05), 1e-6);
  EXPECT_NEAR(capsules[0].b.x, 0.0f, 1e-7);
}

TEST(Skeleton, FrameCapsulesNeverTrimPastTheMidpoint) {
  LegFixture leg(0.2, 0.05);  // 3 radii = 0.15 > half the length
  std::vector<Capsule> capsules;
  frameCapsules(leg.skeleton, leg.joints, {Contact{0, 0}}, capsules);
  ASSERT_EQ(capsules.size(), 1u);
  EXPECT_NEAR(capsules[0].b.y, 0.1f, 1e-6);
  EXPECT_NEAR(capsules[0].a.y, 0.2f, 1e-6);
}

TEST(Skeleton, FrameCapsulesTrimTheFromEndWhenItIsTheEffector) {
  LegFixture leg(1.0, 0.05);
  leg.skeleton.effectors = {{"head", 0, 0}};  // the effector is the link's `from` joint
  std::vector<Capsule> capsules;
  frameCapsules(leg.skeleton, leg.joints, {Contact{0, 2}}, capsules);
  ASSERT_EQ(capsules.size(), 1u);
  EXPECT_NEAR(capsules[0].a.y, 1.0f - float(kContactTrimRadii * 0.05), 1e-6);
  EXPECT_NEAR(capsules[0].b.y, 0.0f, 1e-7);
}

TEST(Skeleton, FrameCapsulesTrimOnlyLinksAtTheContactingEffector) {
  const Motion m = branchingMotion(1, 5);
  std::vector<Capsule> capsules;
  frameCapsules(m.skeleton, m.frames[0].jointsWorld, {Contact{1, 0}}, capsules);  // r_foot
  ASSERT_EQ(capsules.size(), m.skeleton.links.size());
  for (std::size_t l = 0; l < capsules.size(); ++l) {
    const SkeletonLink& link = m.skeleton.links[l];
    const dvec3 a = m.frames[0].jointsWorld[std::size_t(link.from)], b = m.frames[0].jointsWorld[std::size_t(link.to)];
    const double expectedLength = link.name == std::string("r_shin") ? link.length - kContactTrimRadii * link.radius : link.length;
    EXPECT_NEAR(glm::length(dvec3(capsules[l].b) - dvec3(capsules[l].a)), expectedLength, 1e-5) << link.name;
    EXPECT_NEAR(glm::length(dvec3(capsules[l].a) - a), 0.0, 1e-5) << link.name;
    if (link.name != std::string("r_shin")) {
      EXPECT_NEAR(glm::length(dvec3(capsules[l].b) - b), 0.0, 1e-5);
    }
  }
}

// ---------------------------------------------------------------- motion.json

void expectSameMotion(const Motion& a, const Motion& b, double tolerance) {
  EXPECT_DOUBLE_EQ(a.fps, b.fps);
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
    EXPECT_EQ(a.skeleton.joints[j].name, b.skeleton.joints[j].name);
    EXPECT_EQ(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent);
  }
  ASSERT_EQ(a.skeleton.links.size(), b.skeleton.links.size());
  for (std::size_t l = 0; l < a.skeleton.links.size(); ++l) {
    const SkeletonLink &x = a.skeleton.links[l], &y = b.skeleton.links[l];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_NEAR(x.length, y.length, 1e-9);
    EXPECT_NEAR(x.radius, y.radius, 1e-9);
    EXPECT_NEAR(glm::length(x.restDirection - y.restDirection), 0.0, 1e-8);
  }
  ASSERT_EQ(a.skeleton.effectors.size(), b.skeleton.effectors.size());
  for (std::size_t e = 0; e < a.skeleton.effectors.size(); ++e) {
    EXPECT_EQ(a.skeleton.effectors[e].name, b.skeleton.effectors[e].name);
    EXPECT_EQ(a.skeleton.effectors[e].joint, b.skeleton.effectors[e].joint);
    EXPECT_EQ(a.skeleton.effectors[e].link, b.skeleton.effectors[e].link);
  }
  ASSERT_EQ(a.skeleton.limits.size(), b.skeleton.limits.size());
  for (std::size_t i = 0; i < a.skeleton.limits.size(); ++i) {
    EXPECT_EQ(a.skeleton.limits[i].name, b.skeleton.limits[i].name);
    EXPECT_EQ(a.skeleton.limits[i].parentLink, b.skeleton.limits[i].parentLink);
    EXPECT_EQ(a.skeleton.limits[i].childLink, b.skeleton.limits[i].childLink);
    EXPECT_NEAR(glm::length(a.skeleton.limits[i].axis - b.skeleton.limits[i].axis), 0.0, 1e-8);
    EXPECT_NEAR(a.skeleton.limits[i].offset, b.skeleton.limits[i].offset, 1e-9);
    EXPECT_NEAR(a.skeleton.limits[i].min, b.skeleton.limits[i].min, 1e-9);
    EXPECT_NEAR(a.skeleton.limits[i].max, b.skeleton.limits[i].max, 1e-9);
  }
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t g = 0; g < a.grasps.size(); ++g) {
    EXPECT_NEAR(glm::length(a.grasps[g].p - b.grasps[g].p), 0.0, tolerance);
    EXPECT_NEAR(glm::length(a.grasps[g].n - b.grasps[g].n), 0.0, 1e-8);
    EXPECT_EQ(a.grasps[g].type, b.grasps[g].type);
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    const MotionFrame &x = a.frames[f], &y = b.frames[f];
    ASSERT_EQ(x.q.size(), y.q.size());
    for (std::size_t i = 0; i < x.q.size(); ++i) EXPECT_NEAR(x.q[i], y.q[i], 1e-9);
    EXPECT_EQ(x.mode, y.mode);
    ASSERT_EQ(x.jointsWorld.size(), y.jointsWorld.size());
    for (std::size_t j = 0; j < x.jointsWorld.size(); ++j)
      EXPECT_NEAR(glm::length(x.jointsWorld[j] - y.jointsWorld[j]), 0.0, tolerance) << "frame " << f << " joint " << j;
    ASSERT_EQ(x.contacts.size(), y.contacts.size());
    for (std::size_t c = 0; c < x.contacts.size(); ++c) {
      EXPECT_EQ(x.contacts[c].effector, y.contacts[c].effector);
      EXPECT_EQ(x.contacts[c].grasp, y.contacts[c].grasp);
    }
  }
}

TEST(MotionJson, RoundTripKeepsEverythingInBothSceneFrames) {
  const Motion motion = branchingMotion(12, 1);
  for (UpAxis up : {UpAxis::PlusY, UpAxis::PlusZ}) {
    const WorldFrame frame{1.0, up};
    const std::string text = motionToJson(motion, frame);
    const Motion back = motionFromJson(text, "motion.json", frame);
    expectSameMotion(motion, back, 2e-9);
    // Link lengths measured from the written points survive to 1e-6 (verify needs 1e-4).
    for (const MotionFrame& f : back.frames)
      for (const SkeletonLink& link : back.skeleton.links)
        EXPECT_NEAR(glm::length(f.jointsWorld[std::size_t(link.to)] - f.jointsWorld[std::size_t(link.from)]), link.length,
                    1e-6);
  }
}

// The frames are written as text, not as a document: the file must still be byte for byte
// what nlohmann's dump() writes for its own content (numbers, separators, member order).
TEST(MotionJson, TextIsTheDumpOfItsOwnDocument) {
  Motion motion = branchingMotion(4, 2);
  motion.frames[0].q[0] = 1.0;        // "1.0", not "1"
  motion.frames[0].q[1] = -0.5;
  motion.frames[1].q[0] = 1e-9;       // exponent form
  motion.frames[1].q[1] = 12345.678901234;
  motion.frames[2].q[0] = std::nan("");  // null
  motion.frames[2].contacts.push_back({99, 1});  // an effector the skeleton lacks: its number
  motion.frames[3].contacts.clear();
  const std::string text = motionToJson(motion, WorldFrame{1.0, UpAxis::PlusZ});
  EXPECT_EQ(Json::parse(text).dump() + "\n", text);
  EXPECT_NE(text.find("\"q\":[1.0,-0.5,"), std::string::npos);
  EXPECT_NE(text.find("\"q\":[1e-09,12345.678901234,"), std::string::npos);
  EXPECT_NE(text.find("\"q\":[null,"), std::string::npos);
  EXPECT_NE(text.find("{\"effector\":\"99\",\"grasp\":1}"), std::string::npos);
  EXPECT_NE(text.find("\"contacts\":[]}]}"), std::string::npos);
}

TEST(MotionJson, FileFollowsTheContractLayout) {
  const Motion motion = branchingMotion(3, 2);
  const Json root = Json::parse(motionToJson(motion, WorldFrame{1.0, UpAxis::PlusZ}));
  EXPECT_EQ(root["format"], "clamber.motion/1");
  EXPECT_EQ(root["fps"].get<double>(), 24.0);
  const Json& skeleton = root["skeleton"];
  ASSERT_EQ(skeleton["joints"].size(), 11u);
  EXPECT_EQ(skeleton["joints"][0]["name"], "pelvis");
  EXPECT_EQ(skeleton["joints"][0]["parent"], -1);
  EXPECT_EQ(skeleton["joints"][4]["parent"], 3);
  ASSERT_EQ(skeleton["links"].size(), 10u);
  const Json& thigh = skeleton["links"][0];
  EXPECT_EQ(thigh["name"], "l_thigh");
  EXPECT_EQ(thigh["from"], 0);
  EXPECT_EQ(thigh["to"], 1);
  EXPECT_DOUBLE_EQ(thigh["length"].get<double>(), 0.45);
  EXPECT_DOUBLE_EQ(thigh["radius"].get<double>(), 0.07);
  ASSERT_TRUE(skeleton["effectors"].is_object());
  EXPECT_EQ(skeleton["effectors"]["l_foot"], 2);
  EXPECT_EQ(skeleton["effectors"]["r_hand"], 10);
  EXPECT_EQ(skeleton["effectors"].begin().key(), "l_foot");  // file order = effector ids
  ASSERT_EQ(root["grasps"].size(), 3u);
  EXPECT_EQ(root["grasps"][1]["id"], 1);
  EXPECT_EQ(root["grasps"][1]["type"], "pendent");
  // +Z-up scene: internal (1.5, 2, -0.5) is (1.5, 0.5, 2) in the file.
  EXPECT_EQ(root["grasps"][1]["p"], Json::parse("[1.5, 0.5, 2.0]"));
  EXPECT_EQ(root["grasps"][1]["n"], Json::parse("[0.0, 0.0, -1.0]"));
  const Json& frame = root["frames"][0];
  EXPECT_EQ(frame["mode"], "walk");
  ASSERT_EQ(frame["joints_world"].size(), 11u);
  EXPECT_EQ(frame["joints_world"][0], Json::parse("[0.0, 0.0, 0.9]"));
  ASSERT_EQ(frame["contacts"].size(), 2u);
  EXPECT_EQ(frame["contacts"][1]["effector"], "r_hand");
  EXPECT_EQ(frame["contacts"][1]["grasp"], 1);
  EXPECT_EQ(frame["q"].size(), 5u);
  EXPECT_EQ(root["frames"][1]["mode"], "climb");
}

// Each case breaks one element of a valid file and names the message expected.
struct Breakage {
  std::function<void(Json&)> apply;
  std::string message;
};

TEST(MotionJson, MalformedFilesNameTheElement) {
  const Motion motion = branchingMotion(3, 3);
  const std::string good = motionToJson(motion, WorldFrame{});
  const std::vector<Breakage> cases = {
      {[](Json& j) { j["format"] = "clamber.motion/2"; }, "motion.json: format: expected \"clamber.motion/1\", got \"clamber.motion/2\""},
      {[](Json& j) { j.erase("fps"); }, "motion.json: fps: missing"},
      {[](Json& j) { j["fps"] = -5; }, "motion.json: fps: must be positive (and at most 10000)"},
      {[](Json& j) { j["frames"][1]["joints_world"].erase(3); }, "motion.json: frames[1].joints_world: expected 11 points"},
      {[](Json& j) { j["frames"][2]["joints_world"][4] = Json::parse("[1, \"x\", 3]"); },
       "motion.json: frames[2].joints_world[4][1]: expected a number"},
      {[](Json& j) { j["frames"][0]["mode"] = "fly"; },
       "motion.json: frames[0].mode: unknown mode \"fly\" (walk, crawl, climb, swing or free)"},
      {[](Json& j) { j["frames"][0]["contacts"][0]["effector"] = "tail"; },
       "motion.json: frames[0].contacts[0].effector: unknown effector \"tail\""},
      {[](Json& j) { j["frames"][0]["contacts"][0]["grasp"] = 3; },
       "motion.json: frames[0].contacts[0].grasp: expected an integer in [0, 2], got 3"},
      {[](Json& j) { j["frames"][0]["contacts"][0]["grasp"] = 1.5; },
       "motion.json: frames[0].contacts[0].grasp: expected an integer"},
      {[](Json& j) { j["frames"][1].erase("q"); }, "motion.json: frames[1].q: missing"},
      {[](Json& j) { j["frames"] = Json::array(); }, "motion.json: frames: expected at least one frame"},
      {[](Json& j) { j["skeleton"]["links"][2]["length"] = 0; }, "motion.json: skeleton.links[2].length: must be positive"},
      {[](Json& j) { j["skeleton"]["links"][1]["to"] = 11; },
       "motion.json: skeleton.links[1].to: expected an integer in [0, 10], got 11"},
      {[](Json& j) { j["skeleton"]["joints"][0]["parent"] = 2; },
       "motion.json: skeleton.joints[0].parent: joint 0 is the root: expected -1"},
      {[](Json& j) { j["skeleton"]["effectors"]["l_foot"] = 0; }, "motion.json: skeleton.effectors.l_foot: no link ends at joint 0"},
      {[](Json& j) { j["skeleton"]["effectors"] = Json::array(); },
       "motion.json: skeleton.effectors: expected an object {name: joint index}"},
      {[](Json& j) { j["grasps"][1]["id"] = 0; }, "motion.json: grasps[1].id: expected 1 (ids are list positions)"},
      {[](Json& j) { j["grasps"][0]["type"] = "sticky"; },
       "motion.json: grasps[0].type: unknown grasp type \"sticky\" (load, pendent or hybrid)"},
      {[](Json& j) { j["grasps"][0]["n"] = Json::parse("[0, 0, 0]"); }, "motion.json: grasps[0].n: expected a non-zero direction"},
      {[](Json& j) { j["skeleton"]["limits"][0]["min"] = 1.0; }, "motion.json: skeleton.limits[0]: min is greater than max"},
      {[](Json& j) { j = Json::array(); }, "motion.json: (top level): expected a JSON object"},
  };
  for (const Breakage& breakage : cases) {
    Json root = Json::parse(good);
    breakage.apply(root);
    try {
      motionFromJson(root.dump(), "motion.json", WorldFrame{});
      ADD_FAILURE() << "accepted; expected: " << breakage.message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), breakage.message);
    }
  }
}

TEST(MotionJson, BrokenJsonTextGivesTheLine) {
  std::string text = motionToJson(branchingMotion(2, 4), WorldFrame{});
  text = "{\n  \"format\": \"clamber.motion/1\",\n  \"fps\": 30,\n  \"skeleton\": {,\n}";
  try {
    motionFromJson(text, "out/motion.json", WorldFrame{});
    FAIL() << "accepted broken JSON";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "out/motion.json: line 4: malformed JSON");
  }
  EXPECT_THROW(motionFromJson("", "m.json", WorldFrame{}), InputError);
  EXPECT_THROW(motionFromJson("{\"format\": \"clamber.motion/1\"", "m.json", WorldFrame{}), InputError);
}

// ---------------------------------------------------------------- report.json

TEST(ReportJson, HasTheContractKeysInOrderAndAFailureReasonWhenUnsolved) {
  PlanReport report;
  report.solved = true;
  report.seed = 7;
  report.planSeconds = 0.8;
  report.frames = 1400;
  report.modesUsed = {"walk", "crawl"};
  report.modeChanges = 6;
  report.graspChanges = 120;
  report.backtracks = 3;
  report.randomWalks = 40;
  report.restarts = 2;
  report.pathLengthMetres = 14.2;
  report.maxPenetrationMetres = 0.004;
  report.maxContactDriftMetres = 0.001;
  report.fieldVoxels = 12345;
  report.fieldBuildSeconds = 0.25;
  const Json solved = Json::parse(reportToJson(report));
  std::vector<std::string> keys;
  for (auto it = solved.begin(); it != solved.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> expected = {"solved", "seed", "plan_seconds", "frames", "modes_used", "mode_changes",
                                             "grasp_changes", "backtracks", "random_walks",
                                             "restarts",  // ours, beside the search's other counts
                                             "path_length_m",
                                             "max_penetration_m", "max_contact_drift_m", "field", "segments"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(solved["seed"], 7);
  EXPECT_EQ(solved["frames"], 1400);
  EXPECT_EQ(solved["restarts"], 2);
  EXPECT_EQ(solved["modes_used"], Json::parse("[\"walk\", \"crawl\"]"));
  EXPECT_EQ(solved["field"]["voxels"], 12345);
  EXPECT_DOUBLE_EQ(solved["field"]["build_seconds"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(solved["path_length_m"].get<double>(), 14.2);

  report.solved = false;
  report.failureReason = "time limit reached";
  const Json unsolved = Json::parse(reportToJson(report));
  EXPECT_EQ(unsolved["solved"], false);
  EXPECT_EQ(unsolved["failure_reason"], "time limit reached");
}

// Segments cut where the mode changes; their roots are written in the scene's axes.
TEST(ReportJson, SegmentsCutWhereTheModeChangesWithRootsInSceneAxes) {
  Motion motion;
  const Mode modes[] = {Mode::Walk, Mode::Walk, Mode::Crawl, Mode::Crawl, Mode::Crawl, Mode::Walk};
  for (int f = 0; f < 6; ++f) {
    MotionFrame frame;
    frame.mode = modes[f];
    frame.jointsWorld = {dvec3(0.5 * f, 0.9, -1.0), dvec3(0.5 * f, 0.5, -1.0)};  // internal: +Y up
    motion.frames.push_back(frame);
  }
  PlanReport report;
  report.solved = true;
  report.segments = motionSegments(motion);
  ASSERT_EQ(report.segments.size(), 3u);
  EXPECT_EQ(report.segments[1].mode, Mode::Crawl);
  EXPECT_EQ(report.segments[1].firstFrame, 2u);
  EXPECT_EQ(report.segments[1].lastFrame, 4u);

  const Json json = Json::parse(reportToJson(report, WorldFrame{1.0, UpAxis::PlusZ}));
  const Json expected = Json::parse(R"([
    {"mode": "walk", "first_frame": 0, "last_frame": 1, "root_first": [0.0, 1.0, 0.9], "root_last": [0.5, 1.0, 0.9]},
    {"mode": "crawl", "first_frame": 2, "last_frame": 4, "root_first": [1.0, 1.0, 0.9], "root_last": [2.0, 1.0, 0.9]},
    {"mode": "walk", "first_frame": 5, "last_frame": 5, "root_first": [2.5, 1.0, 0.9], "root_last": [2.5, 1.0, 0.9]}])");
  EXPECT_EQ(json["segments"], expected);
  EXPECT_TRUE(motionSegments(Motion{}).empty());
}

// ---------------------------------------------------------------- BVH

TEST(Bvh, HierarchyHasTheContractLayout) {
  const Motion motion = branchingMotion(5, 8);
  const BvhFile file = parseBvh(motionToBvh(motion));
  ASSERT_EQ(file.nodes.size(), 1 + motion.skeleton.links.size());
  EXPECT_EQ(file.nodes[0].name, "pelvis");
  EXPECT_EQ(file.nodes[0].channels,
            (std::vector<std::string>{"Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"}));
  std::map<std::string, const BvhNode*> byName;
  for (const BvhNode& node : file.nodes) byName[node.name] = &node;
  for (const SkeletonLink& link : motion.skeleton.links) {
    ASSERT_TRUE(byName.count(link.name)) << link.name;
    const BvhNode& node = *byName[link.name];
    EXPECT_EQ(node.channels, (std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"}));
    // Offsets: at the pelvis for links from the root, else the parent link's rest vector.
    const std::string& parentName = file.nodes[std::size_t(node.parent)].name;
    if (link.from == 0) {
      EXPECT_EQ(parentName, "pelvis");
      EXPECT_NEAR(glm::length(node.offset), 0.0, 1e-9);
    } else {
      const SkeletonLink* parent = nullptr;
      for (const SkeletonLink& other : motion.skeleton.links)
        if (other.to == link.from) parent = &other;
      ASSERT_NE(parent, nullptr);
      EXPECT_EQ(parentName, parent->name);
      EXPECT_NEAR(glm::length(node.offset - parent->restDirection * parent->length), 0.0, 2e-6);
    }
    bool leaf = true;
    for (const SkeletonLink& other : motion.skeleton.links) leaf = leaf && other.from != link.to;
    EXPECT_EQ(node.hasEndSite, leaf) << link.name;
    if (leaf) {
      EXPECT_NEAR(glm::length(node.endOffset - link.restDirection * link.length), 0.0, 2e-6);
    }
  }
  EXPECT_EQ(file.frameCount, 5u);
  EXPECT_NEAR(file.frameTime, 1.0 / 24.0, 1e-8);
}

TEST(Bvh, ChannelsReproduceEveryJointPosition) {
  const Motion motion = branchingMotion(40, 9);
  const BvhFile file = parseBvh(motionToBvh(motion));
  ASSERT_EQ(file.frames.size(), motion.frames.size());
  std::map<std::string, int> linkOf;
  for (std::size_t l = 0; l < motion.skeleton.links.size(); ++l) linkOf[motion.skeleton.links[l].name] = int(l);
  std::vector<dvec3> positions, ends;
  double worst = 0.0;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    bvhPositions(file, f, positions, ends);
    const std::vector<dvec3>& joints = motion.frames[f].jointsWorld;
    worst = std::max(worst, glm::length(positions[0] - joints[0]));
    for (std::size_t n = 1; n < file.nodes.size(); ++n) {
      const SkeletonLink& link = motion.skeleton.links[std::size_t(linkOf.at(file.nodes[n].name))];
      const double atFrom = glm::length(positions[n] - joints[std::size_t(link.from)]);
      EXPECT_LT(atFrom, 1e-4) << "frame " << f << " " << link.name;
      worst = std::max(worst, atFrom);
      if (file.nodes[n].hasEndSite) {
        const double atTo = glm::length(ends[n] - joints[std::size_t(link.to)]);
        EXPECT_LT(atTo, 1e-4) << "frame " << f << " " << link.name << " end";
        worst = std::max(worst, atTo);
      }
    }
  }
  EXPECT_LT(worst, 1e-4);
  // Frame 1 is the rest pose: every rotation is zero.
  for (std::size_t c = 3; c < file.frames[1].size(); ++c) EXPECT_NEAR(file.frames[1][c], 0.0, 1e-6);
}

TEST(Bvh, AnglesStayContinuousThroughAHalfTurn) {
  // One arm hanging down at rest, swung in the x-y plane through straight up: the
  // rotation from rest passes +-180 degrees about Z, where the Euler angle would wrap.
  Motion motion;
  motion.skeleton.joints = {{"shoulder", -1}, {"hand", 0}};
  SkeletonLink arm;
  arm.name = "arm";
  arm.from = 0;
  arm.to = 1;
  arm.length = 0.6;
  arm.radius = 0.04;
  motion.skeleton.links = {arm};
  for (int f = 0; f <= 40; ++f) {
    const double swing = (150.0 + 1.5 * f) * M_PI / 180.0;  // 150 to 210 degrees from rest
    MotionFrame frame;
    const dvec3 direction(std::sin(swing), -std::cos(swing), 0.0);
    frame.jointsWorld = {dvec3(0.0, 1.5, 0.0), dvec3(0.0, 1.5, 0.0) + 0.6 * direction};
    motion.frames.push_back(frame);
  }
  const BvhFile file = parseBvh(motionToBvh(motion));
  ASSERT_EQ(file.frames.size(), 41u);
  std::vector<dvec3> positions, ends;
  for (std::size_t f = 0; f < file.frames.size(); ++f) {
    if (f > 0) {
      EXPECT_LT(std::fabs(file.frames[f][6] - file.frames[f - 1][6]), 2.0) << "frame " << f;  // Z channel
    }
    bvhPositions(file, f, positions, ends);
    EXPECT_LT(glm::length(ends[1] - motion.frames[f].jointsWorld[1]), 1e-5) << "frame " << f;
  }
}

TEST(Bvh, RejectsASkeletonThatIsNotOneTree) {
  Motion motion = branchingMotion(2, 10);
  motion.skeleton.links[1].from = 3;  // l_shin now starts at r_knee: still a tree
  EXPECT_NO_THROW(motionToBvh(motion));
  motion.skeleton.links[2].to = 2;    // r_thigh ends at l_foot; r_shin starts at r_knee, unreachable
  motion.skeleton.links[1].from = 1;
  EXPECT_THROW(motionToBvh(motion), InputError);
}

TEST(Bvh, ThreeJsLoaderReadsTheSameSkeletonAndPositions) {
  ASSERT_EQ(std::system("node --version > /dev/null 2>&1"), 0) << "node is not installed: run tools/setup";
  const std::string three = findThree();
  ASSERT_FALSE(three.empty()) << "the npm package three is not installed in viewer/node_modules: run tools/setup";
  const Motion motion = branchingMotion(10, 11);
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("clamber-bvh-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string bvhPath = (folder / "motion.bvh").string(), outPath = (folder / "out.json").string();
  {
    std::ofstream out(bvhPath);
    out << motionToBvh(motion);
  }
  const std::string command = "node '" + std::string(CLAMBER_SOURCE_DIR) + "/tests/bvh_check.mjs' '" + bvhPath + "' '" +
                              three + "' 0 2 3 7 9 > '" + outPath + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(outPath);
  const Json result = Json::parse(in);
  std::filesystem::remove_all(folder);

  std::size_t leaves = 0;
  for (const SkeletonLink& link : motion.skeleton.links) {
    bool leaf = true;
    for (const SkeletonLink& other : motion.skeleton.links) leaf = leaf && other.from != link.to;
    leaves += leaf;
  }
  EXPECT_EQ(result["bones"].get<std::size_t>(), 1 + motion.skeleton.links.size() + leaves);
  EXPECT_EQ(result["end_sites"].get<std::size_t>(), leaves);
  EXPECT_EQ(result["frames"].get<std::size_t>(), motion.frames.size());

  std::map<std::string, const SkeletonLink*> linkByName;
  for (const SkeletonLink& link : motion.skeleton.links) linkByName[link.name] = &link;
  for (const std::string frameKey : {"0", "2", "3", "7", "9"}) {
    const std::vector<dvec3>& joints = motion.frames[std::size_t(std::stoi(frameKey))].jointsWorld;
    const Json& positions = result["positions"][frameKey];
    ASSERT_EQ(positions.size(), result["names"].size());
    for (std::size_t b = 0; b < positions.size(); ++b) {
      const std::string name = result["names"][b];
      int joint = 0;
      if (name == "ENDSITE") joint = linkByName.at(result["parents"][b].get<std::string>())->to;
      else if (name != "pelvis") joint = linkByName.at(name)->from;
      const dvec3 p(positions[b][0].get<double>(), positions[b][1].get<double>(), positions[b][2].get<double>());
      EXPECT_LT(glm::length(p - joints[std::size_t(joint)]), 1e-4) << "frame " << frameKey << " bone " << name;
    }
  }
}

// ---------------------------------------------------------------- preview.svg

std::size_t countOf(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST(Preview, DrawsSectionGraspsCharacterAndLegend) {
  Environment environment;
  environment.scene.path = "meshes/course2d/scene.json";
  environment.scene.plane = PlaneFrame::fromPointNormal(dvec3(0.0), dvec3(0, 0, 1));
  environment.scene.startRoot = dvec3(0.0, 0.9, 0.0);
  environment.scene.goalRoot = dvec3(3.0, 0.9, 0.0);
  Section section;
  section.plane = *environment.scene.plane;
  section.polylines.push_back({true, {{-1, -0.5}, {5, -0.5}, {5, 0}, {-1, 0}}});
  section.polylines.push_back({false, {{1, 2}, {2, 2.5}, {3, 2}}});
  environment.section = section;

  Motion motion = branchingMotion(100, 12);
  for (MotionFrame& frame : motion.frames)
    for (dvec3& p : frame.jointsWorld) p.z = 0.0;  // a planar figure (lengths do not matter here)
  motion.frames[99].mode = Mode::Swing;
  PreviewOptions options;
  options.everyNthFrame = 10;
  const std::string svg = previewSvg(environment, motion, options);

  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>\n"), std::string::npos);
  EXPECT_NE(svg.find("course2d - 100 frames"), std::string::npos);
  for (const char* word : {">load<", ">pendent<", ">hybrid<", ">walk<", ">crawl<", ">climb<", ">swing<", ">free<",
                           ">start<", ">goal<"})
    EXPECT_EQ(countOf(svg, word), 1u) << word;
  // Frames 0, 10, ..., 90 and the last: 11 snapshots; 2 opaque (first, last).
  EXPECT_EQ(countOf(svg, "<line "), 11 * motion.skeleton.links.size() + 5);  // + 5 legend lines
  EXPECT_EQ(countOf(svg, "opacity=\"1\""), 2u);
  EXPECT_EQ(countOf(svg, "opacity=\"0.3\""), 9u);
  EXPECT_EQ(countOf(svg, "<rect x="), 3u + motion.grasps.size());  // legend + grasps
  EXPECT_EQ(countOf(svg, "fill-rule=\"evenodd\""), 1u);             // the closed polygon
  EXPECT_NE(svg.find("stroke=\"#138c8c\""), std::string::npos);     // the swing frame is teal
  // y up: the ground's top (b = 0) is drawn above its bottom (b = -0.5), 60 px per metre.
  const std::size_t path = svg.find("<path d=\"M");
  ASSERT_NE(path, std::string::npos);
  double x0, y0, x1, y1;
  ASSERT_EQ(std::sscanf(svg.c_str() + path, "<path d=\"M%lf,%lfL%lf,%lf", &x0, &y0, &x1, &y1), 4);
  EXPECT_NEAR(x1 - x0, 6.0 * 60.0, 1e-6);
  const std::size_t third = svg.find('L', svg.find('L', path) + 1);
  double x2, y2;
  ASSERT_EQ(std::sscanf(svg.c_str() + third, "L%lf,%lf", &x2, &y2), 2);
  EXPECT_NEAR(y0 - y2, 0.5 * 60.0, 1e-6);
}

TEST(Preview, ThreeDimensionalScenesGetATopAndASideView) {
  Environment environment;
  environment.scene.path = "rooms.json";
  environment.scene.space = Space::Spatial;
  Motion motion = branchingMotion(3, 13);
  const std::string svg = previewSvg(environment, motion);
  EXPECT_NE(svg.find("rooms - 3 frames"), std::string::npos);
  EXPECT_NE(svg.find("<g id=\"top-view\">"), std::string::npos);
  EXPECT_NE(svg.find("<g id=\"side-view\">"), std::string::npos);
  EXPECT_EQ(countOf(svg, "evenodd"), 0u);  // no mesh, no outline
  EXPECT_EQ(countOf(svg, "<line "), 2 * 3 * motion.skeleton.links.size() + 5);
}

}  // namespace
}  // namespace clamber
