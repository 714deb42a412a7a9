// The FSM's rules for real rises (docs/locomotion.md, "Real rises") on the bundled scenes
// steps2d and rise2d with automatic grasps: a low step's edge is stepped onto, not grabbed; a
// higher rise's edge is a hand hold; a rise is no tunnel roof; a step has a length.
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/character/Planar10.h"
#include "src/locomotion/Locomotion.h"
#include "src/planner/Contacts.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace clamber {
namespace {

// One bundled scene's FSM.
struct SceneFsm {
  explicit SceneFsm(const std::string& name)
      : scene(loadScene(std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + name + "/scene.json")),
        environment(buildEnvironment(scene, true)),
        character(makePlanar10(*scene.plane, 1.0)),
        kinematics(*character, *environment),
        fsm(kinematics) {}

  // The automatic grasp nearest (x, y), within 0.05 m.
  int hold(double x, double y) const {
    int best = -1;
    double bestDistance = 0.05;
    for (std::size_t g = 0; g < environment->grasps.size(); ++g) {
      const double d = glm::length(environment->grasps[g].p - glm::dvec3(x, y, 0.0));
      if (d < bestDistance) best = int(g), bestDistance = d;
    }
    if (best < 0) ADD_FAILURE() << "no grasp near (" << x << ", " << y << ")";
    return best;
  }

  Scene scene;
  std::unique_ptr<Environment> environment;
  std::unique_ptr<CharacterModel> character;
  ContactKinematics kinematics;
  Locomotion fsm;
};

Contacts feetOn(int left, int right) {
  Contacts c;
  c.grasp = {left, right, -1, -1};
  c.since = {1, 2, 0, 0};
  return c;
}

Contacts withLeftHand(Contacts c, int g) {
  c.grasp[kLeftHand] = g;
  c.since[kLeftHand] = 3;
  return c;
}

TEST(LocomotionRises, LowStepEdgesAreSteppedOntoNotGrabbed) {
  const SceneFsm steps("steps2d");
  // Feet on the ground before the kerb (x 1.5, top 0.25) and before the block (x 4.0, top 0.5).
  const Contacts beforeKerb = feetOn(steps.hold(1.1, 0.0), steps.hold(1.3, 0.0));
  EXPECT_FALSE(steps.fsm.precondition(Mode::Walk, beforeKerb, withLeftHand(beforeKerb, steps.hold(1.5, 0.25)), Mode::Climb));
  const Contacts beforeBlock = feetOn(steps.hold(3.5, 0.0), steps.hold(3.7, 0.0));
  EXPECT_FALSE(steps.fsm.precondition(Mode::Walk, beforeBlock, withLeftHand(beforeBlock, steps.hold(4.0, 0.5)), Mode::Climb));
  // Stepping onto the block's top is a walking step.
  Contacts stepped = beforeBlock;
  stepped.grasp[kRightFoot] = steps.hold(4.3, 0.5);
  EXPECT_TRUE(steps.fsm.precondition(Mode::Walk, beforeBlock, stepped, Mode::Walk));
}

TEST(LocomotionRises, AHigherRiseIsClimbedWithTheHandsOnItsTop) {
  const SceneFsm rise("rise2d");  // 0.8 m, face at x = 2
  const Contacts standing = feetOn(rise.hold(1.3, 0.0), rise.hold(1.5, 0.0));
  EXPECT_TRUE(rise.fsm.precondition(Mode::Walk, standing, withLeftHand(standing, rise.hold(2.0, 0.8)), Mode::Climb));
  // A hand put down on the ground before the rise: its top is no tunnel roof, so no kneeling.
  EXPECT_FALSE(rise.fsm.precondition(Mode::Walk, standing, withLeftHand(standing, rise.hold(1.7, 0.0)), Mode::Crawl));
}

TEST(LocomotionRises, AWalkingStepHasALength) {
  const SceneFsm steps("steps2d");
  const Contacts standing = feetOn(steps.hold(0.3, 0.0), steps.hold(0.5, 0.0));
  Contacts stride = standing, leap = standing;
  stride.grasp[kLeftFoot] = steps.hold(1.1, 0.0);  // 0.6 m beyond the other foot
  leap.grasp[kLeftFoot] = steps.hold(1.5, 0.25);    // 1.0 m beyond it
  EXPECT_TRUE(steps.fsm.precondition(Mode::Walk, standing, stride, Mode::Walk));
  EXPECT_FALSE(steps.fsm.precondition(Mode::Walk, standing, leap, Mode::Walk));
}

// Scrambling (docs/locomotion.md, "Slopes too steep to walk"): scramble2d's 45 degree flanks
// carry friction holds; standing on the ground, a hand on one opens walk -> crawl, a hand on
// the flat ground does not; no foot walks onto one. A scene's grasp_params.friction_cone_deg
// at the slope limit (35) leaves the flanks without holds.
TEST(LocomotionRises, SteepFlanksGiveFrictionHoldsAndOpenTheCrawl) {
  SceneFsm ridge("scramble2d");
  const int flank = ridge.hold(2.5, 0.5), ground = ridge.hold(1.7, 0.0);
  const GraspPoint& hold = ridge.environment->grasps[std::size_t(flank)];
  EXPECT_EQ(hold.type, GraspType::Load);
  EXPECT_NEAR(hold.n.y, std::sqrt(0.5), 1e-6);
  EXPECT_TRUE(frictionHold(hold, ridge.fsm.params()));
  const Contacts standing = feetOn(ridge.hold(1.1, 0.0), ridge.hold(1.3, 0.0));
  EXPECT_TRUE(ridge.fsm.precondition(Mode::Walk, standing, withLeftHand(standing, flank), Mode::Crawl));
  EXPECT_FALSE(ridge.fsm.precondition(Mode::Walk, standing, withLeftHand(standing, ground), Mode::Crawl));
  EXPECT_FALSE(canUse(Mode::Walk, kLeftFoot, hold, ridge.fsm.params()));

  std::string text;
  {
    std::ifstream in(ridge.scene.path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  nlohmann::json json = nlohmann::json::parse(text);
  json["grasp_params"] = {{"friction_cone_deg", 35}};
  const Scene narrow = sceneFromJson(json.dump(), ridge.scene.path);
  EXPECT_EQ(narrow.graspParams.frictionConeDeg, 35);
  const std::unique_ptr<Environment> bare = buildEnvironment(narrow, false);
  for (const GraspPoint& g : bare->grasps) {  // the ground's end corners stay hybrid rims
    if (g.type == GraspType::Load) {
      EXPECT_GT(g.n.y, 0.81) << g.p.x << " " << g.p.y;
    }
  }
  EXPECT_LT(bare->grasps.size(), ridge.environment->grasps.size());
}

}  // namespace
}  // namespace clamber
