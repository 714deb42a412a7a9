// The locomotion FSM's 3D walking rules on the bundled rooms3d scene with the humanoid:
// feet stay on their own side of the body (no crossed legs), within a step's width.
#include <cmath>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/character/Character.h"
#include "src/locomotion/Locomotion.h"
#include "src/planner/Contacts.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace clamber {
namespace {

class RoomsFsm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(std::string(CLAMBER_SOURCE_DIR) + "/meshes/rooms3d/scene.json"));
    environment_ = buildEnvironment(*scene_, true).release();
    character_ = makeCharacter("humanoid", nullptr).release();
    kinematics_ = new ContactKinematics(*character_, *environment_);
    fsm_ = new Locomotion(*kinematics_);
  }
  static void TearDownTestSuite() {
    delete fsm_;
    delete kinematics_;
    delete character_;
    delete environment_;
    delete scene_;
  }
  // The walkable floor grasp nearest p.
  static int floorGrasp(const glm::dvec3& p) {
    int best = -1;
    double bestDistance = 1e30;
    for (std::size_t g = 0; g < environment_->grasps.size(); ++g) {
      const GraspPoint& grasp = environment_->grasps[g];
      if (grasp.n.y < 0.9) continue;
      const double d = glm::length(grasp.p - p);
      if (d < bestDistance) best = int(g), bestDistance = d;
    }
    return best;
  }
  static Scene* scene_;
  static Environment* environment_;
  static CharacterModel* character_;
  static ContactKinematics* kinematics_;
  static Locomotion* fsm_;
};
Scene* RoomsFsm::scene_ = nullptr;
Environment* RoomsFsm::environment_ = nullptr;
CharacterModel* RoomsFsm::character_ = nullptr;
ContactKinematics* RoomsFsm::kinematics_ = nullptr;
Locomotion* RoomsFsm::fsm_ = nullptr;

// Facing +x at the start, +z is the character's right.
TEST_F(RoomsFsm, AFootholdOnTheOtherSideOfThePelvisIsRefused) {
  Pose pose;
  character_->forwardKinematics(character_->standingPose(scene_->startRoot, {1, 0, 0}), pose);
  const glm::dvec3 pelvisOnFloor(scene_->startRoot.x, 0.0, scene_->startRoot.z);
  const glm::dvec3 left = pelvisOnFloor + glm::dvec3(0, 0, -0.2), right = pelvisOnFloor + glm::dvec3(0, 0, 0.2);
  EXPECT_TRUE(fsm_->footOnItsSide(pose, kLeftFoot, left));
  EXPECT_FALSE(fsm_->footOnItsSide(pose, kRightFoot, left));
  EXPECT_TRUE(fsm_->footOnItsSide(pose, kRightFoot, right));
  EXPECT_FALSE(fsm_->footOnItsSide(pose, kLeftFoot, right));
}

TEST_F(RoomsFsm, WalkingFootMovesLandBesideTheOtherFootOnTheirOwnSide) {
  Config q = character_->standingPose(scene_->startRoot, {1, 0, 0});
  Contacts contacts;
  contacts.grasp[kLeftFoot] = floorGrasp(scene_->startRoot + glm::dvec3(0.0, -0.9, -0.1));
  contacts.grasp[kRightFoot] = floorGrasp(scene_->startRoot + glm::dvec3(0.0, -0.9, 0.1));
  ASSERT_GE(contacts.grasp[kLeftFoot], 0);
  ASSERT_NE(contacts.grasp[kLeftFoot], contacts.grasp[kRightFoot]);
  contacts.since = {1, 2, 0, 0};
  Pose pose;
  ASSERT_TRUE(kinematics_->satisfy(q, contacts, pose));
  int footMoves = 0;
  for (const Move& move : fsm_->candidates(pose, contacts, Mode::Walk)) {
    if (move.isRelease() || move.mantle || isHand(move.effector) || move.resultMode != Mode::Walk) continue;
    ++footMoves;
    const int other = move.effector == kLeftFoot ? kRightFoot : kLeftFoot;
    const glm::dvec3 target = environment_->grasps[std::size_t(move.target)].p;
    const glm::dvec3 stance = environment_->grasps[std::size_t(contacts.grasp[std::size_t(other)])].p;
    const double across = move.effector == kLeftFoot ? stance.z - target.z : target.z - stance.z;  // +z is right
    EXPECT_GE(across, 0.08 - 1e-6) << "effector " << move.effector;
    EXPECT_LE(across, 0.45 + 1e-6) << "effector " << move.effector;
  }
  EXPECT_GT(footMoves, 0);
  // Without the rule some candidate crosses the legs or straddles wide: the test can fail.
  LocomotionParams loose;
  loose.minStepWidth = -10.0, loose.maxStepWidth = 10.0;
  int outside = 0;
  for (const Move& move : Locomotion(*kinematics_, loose).candidates(pose, contacts, Mode::Walk)) {
    if (move.isRelease() || move.mantle || isHand(move.effector) || move.resultMode != Mode::Walk) continue;
    const int other = move.effector == kLeftFoot ? kRightFoot : kLeftFoot;
    const double targetZ = environment_->grasps[std::size_t(move.target)].p.z;
    const double stanceZ = environment_->grasps[std::size_t(contacts.grasp[std::size_t(other)])].p.z;
    const double across = move.effector == kLeftFoot ? stanceZ - targetZ : targetZ - stanceZ;
    outside += across < 0.08 - 1e-6 || across > 0.45 + 1e-6;
  }
  EXPECT_GT(outside, 0);
}

}  // namespace
}  // namespace clamber
