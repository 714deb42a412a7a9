// motion.bvh in 3D: a humanoid motion made from forward kinematics (tests/support/
// HumanoidMotion.h) that turns its pelvis, tilts it and twists its spine. The file's own
// forward kinematics reproduces every joint; the ROOT's rotation is the pelvis' body frame;
// the upper spine carries the thoracic twist; without the character the file still
// reproduces the joints, with a root that does not turn; three.js's BVHLoader reads it too.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "tests/support/BvhFile.h"
#include "tests/support/HumanoidMotion.h"

namespace clamber {
namespace {

using glm::dvec3;
using testing::BvhFile;
using testing::bvhPositions;
using testing::coordinateIndex;
using testing::parseBvh;

int nodeIndex(const BvhFile& file, const std::string& name) {
  for (std::size_t n = 0; n < file.nodes.size(); ++n)
    if (file.nodes[n].name == name) return int(n);
  ADD_FAILURE() << "no BVH node " << name;
  return 0;
}

// The worst distance between the file's joints and the motion's, over every frame.
double worstJointError(const BvhFile& file, const Motion& motion) {
  std::map<std::string, const SkeletonLink*> linkByName;
  for (const SkeletonLink& link : motion.skeleton.links) linkByName[link.name] = &link;
  std::vector<dvec3> positions, ends;
  double worst = 0.0;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    bvhPositions(file, f, positions, ends);
    const std::vector<dvec3>& joints = motion.frames[f].jointsWorld;
    worst = std::max(worst, glm::length(positions[0] - joints[0]));
    for (std::size_t n = 1; n < file.nodes.size(); ++n) {
      const SkeletonLink& link = *linkByName.at(file.nodes[n].name);
      worst = std::max(worst, glm::length(positions[n] - joints[std::size_t(link.from)]));
      if (file.nodes[n].hasEndSite) worst = std::max(worst, glm::length(ends[n] - joints[std::size_t(link.to)]));
    }
  }
  return worst;
}

class Bvh3d : public ::testing::Test {
 protected:
  void SetUp() override {
    character_ = makeCharacter("humanoid", nullptr);
    testing::HumanoidMotionOptions options;
    options.movePelvis = true;
    motion_ = testing::humanoidMotion(*character_, options);
  }
  Pose poseAt(std::size_t f) const {
    Config q;
    q.size = character_->dof();
    for (int j = 0; j < q.size; ++j) q[j] = motion_.frames[f].q[std::size_t(j)];
    Pose pose;
    character_->forwardKinematics(q, pose);
    return pose;
  }
  std::unique_ptr<CharacterModel> character_;
  Motion motion_;
};

TEST_F(Bvh3d, ReproducesEveryJointOfATurningTwistingHumanoid) {
  const BvhFile file = parseBvh(motionToBvh(motion_, character_.get()));
  ASSERT_EQ(file.frameCount, motion_.frames.size());
  ASSERT_EQ(file.nodes.size(), 1 + motion_.skeleton.links.size());
  EXPECT_LT(worstJointError(file, motion_), 1e-5);
}

TEST_F(Bvh3d, TheRootTurnsWithThePelvisFrame) {
  const BvhFile file = parseBvh(motionToBvh(motion_, character_.get()));
  std::vector<dvec3> positions, ends;
  std::vector<glm::dmat3> worlds;
  double largestYaw = 0.0;
  for (std::size_t f = 0; f < motion_.frames.size(); f += 7) {
    bvhPositions(file, f, positions, ends, &worlds);
    const Pose pose = poseAt(f);
    EXPECT_LT(glm::length(worlds[0] * dvec3(1, 0, 0) - pose.rootForward), 1e-5) << "frame " << f;
    EXPECT_LT(glm::length(worlds[0] * dvec3(0, 1, 0) - pose.rootUp), 1e-5) << "frame " << f;
    largestYaw = std::max(largestYaw, std::fabs(file.frames[f][5]));  // the ROOT's Yrotation channel
  }
  EXPECT_GT(largestYaw, 60.0);  // the yaw reaches 1.5 rad: the root is not left unturned
}

TEST_F(Bvh3d, TheUpperSpineCarriesTheThoracicTwist) {
  const BvhFile file = parseBvh(motionToBvh(motion_, character_.get()));
  const int lower = nodeIndex(file, "lower_spine"), upper = nodeIndex(file, "upper_spine");
  const int twist = coordinateIndex(*character_, "thoracic_twist");
  std::vector<dvec3> positions, ends;
  std::vector<glm::dmat3> worlds;
  double largestTwist = 0.0;
  for (std::size_t f = 0; f < motion_.frames.size(); f += 5) {
    bvhPositions(file, f, positions, ends, &worlds);
    const Pose pose = poseAt(f);
    // The chest's right is where the right clavicle goes: the BVH joint's z axis is there.
    const std::vector<dvec3>& joints = motion_.frames[f].jointsWorld;
    const dvec3 right = glm::normalize(joints[7] - joints[2]);  // r_shoulder - neck
    EXPECT_LT(glm::length(worlds[std::size_t(upper)] * dvec3(0, 0, 1) - right), 1e-6) << "frame " << f;
    // Relative to the lower spine, the upper spine turns about the spine's axis by the
    // thoracic twist (the lumbar bend's own small twist aside).
    const glm::dmat3 local = glm::transpose(worlds[std::size_t(lower)]) * worlds[std::size_t(upper)];
    const dvec3 z = local * dvec3(0, 0, 1);
    const double angle = std::atan2(z.x, z.z);  // about +y, from +z towards +x
    EXPECT_NEAR(angle, motion_.frames[f].q[std::size_t(twist)], 0.03) << "frame " << f;
    largestTwist = std::max(largestTwist, std::fabs(angle));
    (void)pose;
  }
  EXPECT_GT(largestTwist, 0.3);
}

TEST_F(Bvh3d, WithoutTheCharacterTheRootStaysUnturnedAndJointsStillMatch) {
  const BvhFile file = parseBvh(motionToBvh(motion_));
  EXPECT_LT(worstJointError(file, motion_), 1e-5);
  for (const std::vector<double>& values : file.frames)
    for (int c = 3; c < 6; ++c) EXPECT_EQ(values[std::size_t(c)], 0.0);
}

// three.js's BVHLoader (tests/bvh_check.mjs) reads the 3D file with every frame and every
// bone where the motion has its joint.
TEST_F(Bvh3d, ThreeJsLoaderReadsEveryFrameAndJoint) {
  ASSERT_EQ(std::system("node --version > /dev/null 2>&1"), 0) << "node is not installed: run tools/setup";
  const std::string three = testing::findThree();
  ASSERT_FALSE(three.empty()) << "the npm package three is not installed in viewer/node_modules: run tools/setup";
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("clamber-bvh3d-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string bvhPath = (folder / "motion.bvh").string(), outPath = (folder / "out.json").string();
  std::ofstream(bvhPath) << motionToBvh(motion_, character_.get());
  const std::string command = "node '" + std::string(CLAMBER_SOURCE_DIR) + "/tests/bvh_check.mjs' '" + bvhPath +
                              "' '" + three + "' 0 22 45 67 89 > '" + outPath + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(outPath);
  const nlohmann::json result = nlohmann::json::parse(in);
  std::filesystem::remove_all(folder);

  EXPECT_EQ(result["frames"].get<std::size_t>(), motion_.frames.size());
  std::map<std::string, const SkeletonLink*> linkByName;
  for (const SkeletonLink& link : motion_.skeleton.links) linkByName[link.name] = &link;
  for (const char* frameKey : {"0", "22", "45", "67", "89"}) {
    const std::vector<dvec3>& joints = motion_.frames[std::size_t(std::stoi(frameKey))].jointsWorld;
    const nlohmann::json& positions = result["positions"][frameKey];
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

}  // namespace
}  // namespace clamber
