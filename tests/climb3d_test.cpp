// Climbing in 3D, phase 1 (src/planner/ClimbPlanner.h): the hold sequence up the bundled
// climbwall3d from its automatic grasps, checked against the humanoid's own limb IK.
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geometry/Collision.h"
#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "src/character/Character.h"
#include "src/planner/ClimbPlanner.h"

namespace clamber {
namespace {

constexpr double kFaceX = 1.0, kTop = 2.45;  // tools/make_scenes.py climbwall3d

struct ClimbWallScene {
  TriangleMesh mesh = loadMesh(std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/climbwall3d.obj");
  std::vector<GraspPoint> grasps = extractGrasps(mesh);
  std::unique_ptr<CharacterModel> humanoid = makeCharacter("humanoid", nullptr);
  ClimbWall wall{glm::dvec3(-1.0, 0.0, 0.0), kTop};
};

// The ground foothold nearest (x, 0, z).
int groundHold(const std::vector<GraspPoint>& grasps, double x, double z) {
  int best = -1;
  double bestDistance = HUGE_VAL;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const GraspPoint& g = grasps[i];
    if (g.type != GraspType::Load || std::abs(g.p.y) > 1e-6) continue;
    const double d = std::hypot(g.p.x - x, g.p.z - z);
    if (d < bestDistance) bestDistance = d, best = int(i);
  }
  return best;
}

// The wall's jugs give hand holds on their outer top edges, hybrid by the toe rule, and the
// wall's top edge gives a hold the whole way along it (the top-out's).
TEST(Climb3d, ClimbWallHasJugHoldsAndATopEdge) {
  const ClimbWallScene scene;
  int jugHolds = 0, topHolds = 0;
  for (const GraspPoint& g : scene.grasps) {
    if (g.type == GraspType::Load) continue;
    if (std::abs(g.p.x - (kFaceX - 0.12)) < 1e-6 && g.p.y < kTop - 0.1) jugHolds += g.type == GraspType::Hybrid;
    if (std::abs(g.p.x - kFaceX) < 1e-6 && std::abs(g.p.y - kTop) < 1e-6) ++topHolds;
  }
  EXPECT_GE(jugHolds, 12 + 6);  // a toe's room: at least one per route jug and per other jug
  EXPECT_EQ(topHolds, 20);          // z = -1.9 .. 1.9 every 0.2 m
}

// From both feet on the ground at the wall's foot to both hands on the top edge: one limb
// moves at a time, at least two hold throughout (three once both hands are on), the pelvis
// stays off the wall, and at every stance the humanoid's IK puts every held hand and foot on
// its hold with the limb clear of the wall.
TEST(Climb3d, HoldSequenceUpClimbWallIsReachableByTheHumanoid) {
  const ClimbWallScene scene;
  const CollisionWorld world(scene.mesh);
  ClimbStance start;
  start.hold[kLeftFoot] = groundHold(scene.grasps, 0.7, -0.1);
  start.hold[kRightFoot] = groundHold(scene.grasps, 0.7, 0.1);
  ASSERT_GE(start.hold[kLeftFoot], 0);
  ASSERT_GE(start.hold[kRightFoot], 0);
  const ClimbParams params;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  const std::vector<ClimbStance> stances =
      planHoldSequence(scene.grasps, *scene.humanoid, scene.wall, start, params, deadline);
  ASSERT_GE(stances.size(), 8u);
  EXPECT_EQ(stances.front().hold, start.hold);
  for (int e : {kLeftHand, kRightHand}) {
    const GraspPoint& g = scene.grasps[std::size_t(stances.back().hold[std::size_t(e)])];
    EXPECT_NEAR(g.p.y, kTop, 0.03);
  }
  bool bothHandsOn = false;
  for (std::size_t i = 0; i < stances.size(); ++i) {
    const ClimbStance& s = stances[i];
    if (i > 0) {
      int changed = 0;
      for (int e = 0; e < kEffectorCount; ++e) changed += s.hold[std::size_t(e)] != stances[i - 1].hold[std::size_t(e)];
      EXPECT_EQ(changed, 1) << "stance " << i;
      ASSERT_GE(s.moved, 0);
      EXPECT_NE(s.hold[std::size_t(s.moved)], stances[i - 1].hold[std::size_t(s.moved)]);
      // The limbs that stay hold while it moves.
      EXPECT_GE(stances[i - 1].heldCount() - (stances[i - 1].hold[std::size_t(s.moved)] >= 0), 2) << i;
    }
    bothHandsOn |= s.hold[kLeftHand] >= 0 && s.hold[kRightHand] >= 0;
    if (bothHandsOn) {
      EXPECT_GE(s.heldCount(), 3) << "stance " << i;
    }
    EXPECT_LE(s.pelvis.x, kFaceX - 0.25) << "stance " << i;  // the body off the wall

    Config q = scene.humanoid->standingPose(s.pelvis, glm::dvec3(1.0, 0.0, 0.0));
    for (int e = 0; e < kEffectorCount; ++e) {
      const int h = s.hold[std::size_t(e)];
      if (h < 0) continue;
      const GraspPoint& g = scene.grasps[std::size_t(h)];
      EXPECT_NE(g.type, isHand(e) ? GraspType::Load : GraspType::Pendent) << "stance " << i;
      EXPECT_TRUE(scene.humanoid->reachHold(q, e, climbContact(g, e), &world))
          << "stance " << i << " effector " << e << " hold " << g.p.x << " " << g.p.y << " " << g.p.z;
    }
  }
}

}  // namespace
}  // namespace clamber
