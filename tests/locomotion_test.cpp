// The locomotion FSM's geometric preconditions (paper 3.4) on the bundled Figure 1 course:
// where kneeling, hanging, standing up and topping out are allowed, and where not.
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "src/character/Character.h"
#include "src/planner/Contacts.h"
#include "src/scene/Environment.h"
#include "src/locomotion/Locomotion.h"
#include "src/character/Planar10.h"
#include "src/scene/Scene.h"

namespace clamber {
namespace {

class CourseFsm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(std::string(CLAMBER_SOURCE_DIR) + "/meshes/course2d/scene.json"));
    environment_ = buildEnvironment(*scene_, true).release();
    character_ = makePlanar10(*scene_->plane, 1.0).release();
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

  // The grasp of the course's hand-placed list nearest (x, y), within 0.15 m (a hold on the
  // wall's face sits on a jug's outer corner).
  static int hold(double x, double y) {
    int best = -1;
    double bestDistance = 0.15;
    for (std::size_t g = 0; g < environment_->grasps.size(); ++g) {
      const double d = glm::length(environment_->grasps[g].p - glm::dvec3(x, y, 0.0));
      if (d < bestDistance) best = int(g), bestDistance = d;
    }
    if (best < 0) ADD_FAILURE() << "no grasp near (" << x << ", " << y << ")";
    return best;
  }
  static Contacts holding(int leftFoot, int rightFoot, int leftHand, int rightHand) {
    Contacts c;
    c.grasp = {leftFoot, rightFoot, leftHand, rightHand};
    c.since = {1, 2, 3, 4};
    return c;
  }
  // A pose with only the pelvis set, where the FSM reads the body's side of a wall.
  static Pose pelvisAt(double x, double y) {
    Pose pose;
    pose.size = 1;
    pose.joints[0] = glm::dvec3(x, y, 0.0);
    return pose;
  }

  static Scene* scene_;
  static Environment* environment_;
  static CharacterModel* character_;
  static ContactKinematics* kinematics_;
  static Locomotion* fsm_;
};

Scene* CourseFsm::scene_ = nullptr;
Environment* CourseFsm::environment_ = nullptr;
CharacterModel* CourseFsm::character_ = nullptr;
ContactKinematics* CourseFsm::kinematics_ = nullptr;
Locomotion* CourseFsm::fsm_ = nullptr;

TEST_F(CourseFsm, KneelsBeforeTheTunnelNotOnOpenGround) {
  // Feet at 5.6/5.8, a hand put down at 6.2: the roof (x 6.5 .. 9.5) lies within a body
  // length ahead of the hand.
  const Contacts standing = holding(hold(5.6, 0.0), hold(5.8, 0.0), -1, -1);
  Contacts kneeling = standing;
  kneeling.grasp[kLeftHand] = hold(6.2, 0.0);
  EXPECT_TRUE(fsm_->precondition(Mode::Walk, standing, kneeling, Mode::Crawl));
  // The same step on the open ground before the hill: no reason to go down on all fours.
  const Contacts early = holding(hold(1.0, 0.0), hold(1.2, 0.0), -1, -1);
  Contacts earlyKneel = early;
  earlyKneel.grasp[kLeftHand] = hold(1.6, 0.0);
  EXPECT_FALSE(fsm_->precondition(Mode::Walk, early, earlyKneel, Mode::Crawl));
}

TEST_F(CourseFsm, BarsOverAGapAreNoCeiling) {
  // At the end of the wall's platform the bars hang 1.6 m up, but beyond them there is no
  // floor to crawl on: no kneeling there.
  const Contacts standing = holding(hold(13.5, 3.0), hold(13.7, 3.0), -1, -1);
  Contacts kneeling = standing;
  kneeling.grasp[kLeftHand] = hold(13.9, 3.0);
  EXPECT_FALSE(fsm_->precondition(Mode::Walk, standing, kneeling, Mode::Crawl));
}

TEST_F(CourseFsm, FeetLetGoUnderBarsNotOnAWall) {
  const Contacts onBars = holding(hold(13.9, 3.0), -1, hold(14.3, 4.57), hold(14.9, 4.57));
  Contacts hanging = onBars;
  hanging.grasp[kLeftFoot] = -1;
  EXPECT_TRUE(fsm_->precondition(Mode::Climb, onBars, hanging, Mode::Swing));
  // Hands on the wall's face holds: the feet stay on the wall.
  const Contacts onWall = holding(hold(12.0, 0.35), hold(12.0, 0.7), hold(12.0, 1.75), hold(12.0, 2.1));
  Contacts dangling = onWall;
  dangling.grasp[kLeftFoot] = dangling.grasp[kRightFoot] = -1;
  EXPECT_FALSE(fsm_->precondition(Mode::Climb, onWall, dangling, Mode::Swing));
}

TEST_F(CourseFsm, StandsUpOnTheLandingButKeepsTheFirstBar) {
  // Dropped onto the landing from the last bars: the hands are behind the feet, let go.
  const Contacts dropped = holding(hold(18.9, 2.8), hold(19.1, 2.8), hold(17.9, 4.57), hold(18.5, 4.57));
  Contacts standing = dropped;
  standing.grasp[kLeftHand] = standing.grasp[kRightHand] = -1;
  EXPECT_TRUE(fsm_->precondition(Mode::Climb, dropped, standing, Mode::Walk));
  // On the platform, a hand just put on the first bar ahead is not let go of again.
  const Contacts reaching = holding(hold(13.7, 3.0), hold(13.9, 3.0), hold(14.3, 4.57), -1);
  Contacts back = reaching;
  back.grasp[kLeftHand] = -1;
  EXPECT_FALSE(fsm_->precondition(Mode::Climb, reaching, back, Mode::Walk));
}

TEST_F(CourseFsm, TopsOutOnlyFromTheTopEdge) {
  // A hand on the wall's top corner: the platform's holds beyond the edge, nearest first.
  const Contacts atTop = holding(hold(12.0, 2.1), hold(12.0, 2.45), hold(12.0, 3.0), hold(12.0, 2.8));
  const std::vector<int> top = fsm_->topFootholds(pelvisAt(11.6, 2.6), atTop);
  ASSERT_GE(top.size(), 3u);
  EXPECT_EQ(top[0], hold(12.3, 3.0));
  EXPECT_EQ(top[1], hold(12.5, 3.0));
  for (int g : top) EXPECT_DOUBLE_EQ(environment_->grasps[std::size_t(g)].p.y, 3.0);
  // Halfway up the wall there is no top to mantle onto.
  const Contacts midWall = holding(hold(12.0, 0.35), hold(12.0, 0.7), hold(12.0, 1.75), hold(12.0, 2.1));
  EXPECT_TRUE(fsm_->topFootholds(pelvisAt(11.6, 1.2), midWall).empty());
}

TEST_F(CourseFsm, AFreeHandOnTheBarsMayRetakeTheBarBeside) {
  // Feet on the platform, one hand on the second bar, the other free: taking the first bar
  // again (level with the held one) is a candidate, as on the paper's monkey bars.
  Config q = character_->standingPose(glm::dvec3(14.3, 3.7, 0.0), {});
  Pose pose;
  character_->forwardKinematics(q, pose);
  const Contacts c = holding(hold(13.7, 3.0), hold(13.9, 3.0), hold(14.9, 4.57), -1);
  bool found = false;
  for (const Move& m : fsm_->candidates(pose, c, Mode::Climb))
    found = found || (m.effector == kRightHand && m.target == hold(14.3, 4.57));
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace clamber
