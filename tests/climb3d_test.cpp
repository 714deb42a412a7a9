// Climbing in 3D, phase 1 (src/legs/climb/ClimbPlanner.h): the hold sequence up the bundled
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
#include "src/character/Skeleton.h"
#include "src/motion/Motion.h"
#include "src/motion/Verify.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace clamber {
namespace {

// The hold searches stop at a wall-clock deadline; these tests check the sequence found, not
// its speed, so the deadline is far beyond a quiet run (a few seconds, more under the
// sanitizers): at 20 s two of them ran out on a loaded machine under ASan.
const auto kSearchTime = std::chrono::seconds(90);

constexpr double kFaceX = 1.0, kTop = 2.45, kJugDepth = 0.22;  // tools/make_scenes.py climbwall3d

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

// Holds of `type` (any hand hold when Load is given) on the front edge of the jug whose top
// is at `top` over z in [z0, z1].
int jugHolds(const std::vector<GraspPoint>& grasps, double top, double z0, double z1, GraspType type) {
  int n = 0;
  for (const GraspPoint& g : grasps)
    if (std::abs(g.p.x - (kFaceX - kJugDepth)) < 1e-6 && std::abs(g.p.y - top) < 1e-6 && g.p.z > z0 && g.p.z < z1)
      n += type == GraspType::Load ? g.type != GraspType::Load : g.type == type;
  return n;
}

// Every route jug (tools/make_scenes.py: rows alternate between a pair to the sides and one
// in the middle, drifting 0.06 m a row to +z) takes a toe on its front edge (hybrid), every
// other route's jug a hand, and the wall's top edge gives a hold the whole way along it (the
// top-out's).
TEST(Climb3d, ClimbWallHasJugHoldsAndATopEdge) {
  const ClimbWallScene scene;
  for (int i = 0; i < 6; ++i) {
    const double top = 0.35 * (i + 1), c = 0.06 * i;
    if (i % 2 == 0) {
      EXPECT_GE(jugHolds(scene.grasps, top, c - 0.52, c - 0.22, GraspType::Hybrid), 1) << "row " << i + 1 << " left";
      EXPECT_GE(jugHolds(scene.grasps, top, c + 0.22, c + 0.52, GraspType::Hybrid), 1) << "row " << i + 1 << " right";
    } else {
      EXPECT_GE(jugHolds(scene.grasps, top, c - 0.17, c + 0.17, GraspType::Hybrid), 1) << "row " << i + 1;
    }
  }
  const double others[6][3] = {{0.55, 0.80, 1.05}, {0.90, -1.10, -0.80}, {1.25, 0.95, 1.25},
                               {1.60, -0.95, -0.65}, {1.95, 0.85, 1.15}, {2.20, -1.30, -1.00}};
  for (const auto& o : others) EXPECT_GE(jugHolds(scene.grasps, o[0], o[1], o[2], GraspType::Load), 1) << o[0];
  int topHolds = 0;
  for (const GraspPoint& g : scene.grasps)
    topHolds += g.type != GraspType::Load && std::abs(g.p.x - kFaceX) < 1e-6 && std::abs(g.p.y - kTop) < 1e-6;
  EXPECT_EQ(topHolds, 20);  // z = -1.9 .. 1.9 every 0.2 m
}

// From both feet on the ground at the wall's foot to both hands on the top edge: one limb
// moves at a time, at least two hold throughout (three once both hands are on), the pelvis
// stays off the wall, and at every stance the humanoid's limb IK, on its climbing body at
// that pelvis, puts every held hand and foot on its hold.
TEST(Climb3d, HoldSequenceUpClimbWallIsReachableByTheHumanoid) {
  const ClimbWallScene scene;
  ClimbStance start;
  start.hold[kLeftFoot] = groundHold(scene.grasps, 0.5, -0.1);
  start.hold[kRightFoot] = groundHold(scene.grasps, 0.5, 0.1);
  ASSERT_GE(start.hold[kLeftFoot], 0);
  ASSERT_GE(start.hold[kRightFoot], 0);
  const ClimbParams params;
  const auto deadline = std::chrono::steady_clock::now() + kSearchTime;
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

    // The climbing body (ClimbPlanner.cpp: modePosture 2 facing the wall) at the pelvis.
    Config q = scene.humanoid->modePosture(2, scene.humanoid->standingPose(s.pelvis, glm::dvec3(1.0, 0.0, 0.0)));
    for (int e = 0; e < kEffectorCount; ++e) {
      const int h = s.hold[std::size_t(e)];
      if (h < 0) continue;
      const GraspPoint& g = scene.grasps[std::size_t(h)];
      EXPECT_NE(g.type, isHand(e) ? GraspType::Load : GraspType::Pendent) << "stance " << i;
      ASSERT_TRUE(scene.humanoid->reachHold(q, e, climbContact(g, e), nullptr))
          << "stance " << i << " effector " << e << " hold " << g.p.x << " " << g.p.y << " " << g.p.z;
      Pose pose;
      scene.humanoid->forwardKinematics(q, pose);
      const int joint = scene.humanoid->skeleton().effectors[std::size_t(e)].joint;
      EXPECT_LT(glm::length(pose[joint] - g.p), 1e-6) << "stance " << i << " effector " << e;
    }
  }
}

// The hold sequence up climbwall3d from the ground at its foot.
std::vector<ClimbStance> climbWallSequence(const ClimbWallScene& scene, const CollisionWorld* world = nullptr) {
  ClimbStance start;
  start.hold[kLeftFoot] = groundHold(scene.grasps, 0.5, -0.1);
  start.hold[kRightFoot] = groundHold(scene.grasps, 0.5, 0.1);
  return planHoldSequence(scene.grasps, *scene.humanoid, scene.wall, start, ClimbParams{},
                          std::chrono::steady_clock::now() + kSearchTime, world);
}

// Phase 2's postures, the whole way up: standing on the ground, the hands take their first
// holds one at a time, then the feet step onto the lowest jugs and the limbs go on up one at a
// time to both hands on the top edge. With the world given, the search keeps only moves
// climbMove makes clear, so every one of them is 12 postures in which no capsule of the body
// meets the wall or a jug (contacting ends trimmed as verify trims them), the limbs that stay
// do not slide on their holds, and the moving one ends on its hold.
TEST(Climb3d, EveryMoveUpClimbWallIsClearAndTheHoldsStay) {
  const ClimbWallScene scene;
  const CollisionWorld world(scene.mesh);
  const std::vector<ClimbStance> stances = climbWallSequence(scene, &world);
  ASSERT_GE(stances.size(), 8u);
  for (int e : {kLeftHand, kRightHand}) {
    EXPECT_NEAR(scene.grasps[std::size_t(stances.back().hold[std::size_t(e)])].p.y, kTop, 0.03);
  }
  const Skeleton& skeleton = scene.humanoid->skeleton();
  int handMoves = 0, footMoves = 0;
  for (std::size_t i = 1; i < stances.size(); ++i) {
    const ClimbStance &from = stances[i - 1], &to = stances[i];
    ASSERT_GE(to.moved, 0) << "move " << i;
    ++(isHand(to.moved) ? handMoves : footMoves);
    if (i <= 2) {
      EXPECT_TRUE(isHand(to.moved)) << "the hands grab first, standing: move " << i;
    }
    const std::vector<Config> postures = climbMove(scene.grasps, *scene.humanoid, scene.wall, world, from, to, 12);
    ASSERT_GE(postures.size(), 13u) << "move " << i;
    std::vector<glm::dvec3> firstJoints;
    for (std::size_t k = 0; k < postures.size(); ++k) {
      Pose pose;
      scene.humanoid->forwardKinematics(postures[k], pose);
      const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
      if (k == 0) firstJoints = joints;
      std::vector<Contact> contacts;
      const ClimbStance& held = k + 1 == postures.size() ? to : from;
      for (int e = 0; e < kEffectorCount; ++e)
        if (held.hold[std::size_t(e)] >= 0 && (e != to.moved || k == 0 || k + 1 == postures.size()))
          contacts.push_back(Contact{e, held.hold[std::size_t(e)]});
      std::vector<Capsule> capsules;
      frameCapsules(skeleton, joints, contacts, capsules);
      for (std::size_t c = 0; c < capsules.size(); ++c)
        EXPECT_FALSE(world.capsuleIntersects(capsules[c])) << "move " << i << " posture " << k << " link " << skeleton.links[c].name;
      for (int e = 0; e < kEffectorCount; ++e) {
        const int joint = skeleton.effectors[std::size_t(e)].joint;
        if (e != to.moved && from.hold[std::size_t(e)] >= 0) {
          EXPECT_LT(glm::length(joints[std::size_t(joint)] - firstJoints[std::size_t(joint)]), 1e-6) << "move " << i << " effector " << e;
        }
        if (e == to.moved && k + 1 == postures.size()) {
          EXPECT_LT(glm::length(joints[std::size_t(joint)] - scene.grasps[std::size_t(to.hold[std::size_t(e)])].p), 1e-6);
        }
      }
    }
  }
  EXPECT_GE(footMoves, 1);  // the walk -> climb transition: a foot leaves the ground
  EXPECT_GE(handMoves, 2);
}

// Phase 2's frames: the whole climb from standing at the wall's foot to both hands on the top
// edge, as a motion of the humanoid checked by `clamber verify`'s checks against climbwall3d,
// its ends taken as the climb's own: the contacts within 0.01 m and not skating, no
// penetration or tunnelling, joint limits and q, no joint moving more than 0.10 m a frame, a
// contact in every frame: every check passes. Walk while only the feet stand, then climb.
TEST(Climb3d, ClimbFramesUpClimbWallPassVerify) {
  const ClimbWallScene scene;
  std::unique_ptr<Environment> environment =
      buildEnvironment(loadScene(std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/scene.json"), false);
  ASSERT_EQ(environment->grasps.size(), scene.grasps.size());
  const std::vector<ClimbStance> stances = climbWallSequence(scene, environment->collision.get());
  ASSERT_GE(stances.size(), 8u);
  Motion motion;
  motion.skeleton = scene.humanoid->skeleton();
  motion.grasps = environment->grasps;
  motion.frames = climbFrames(environment->grasps, *scene.humanoid, scene.wall, *environment->collision, stances, ClimbParams{}.moveSteps);
  ASSERT_GE(motion.frames.size(), std::size_t(ClimbParams{}.moveSteps) * (stances.size() - 1) + 1);
  environment->scene.startRoot = motion.frames.front().jointsWorld[0];
  environment->scene.goalRoot = motion.frames.back().jointsWorld[0];
  const VerifyResult result = verifyMotion(*environment, motion);
  EXPECT_TRUE(result.passed);
  for (const std::string& line : result.failures) ADD_FAILURE() << line;
  EXPECT_LE(result.maxJointStep, 0.10);
  EXPECT_EQ(result.maxPenetration, 0.0);
  EXPECT_LT(result.maxContactDistance, 1e-6);
  EXPECT_LT(result.maxContactDrift, 1e-6);
  EXPECT_TRUE(result.configurationChecked);
  EXPECT_EQ(motion.frames.front().mode, Mode::Walk);
  EXPECT_EQ(motion.frames.back().mode, Mode::Climb);
  const std::vector<MotionSegment> segments = motionSegments(motion);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[1].mode, Mode::Climb);
}

// Traversing: the same search to a goal off to the side instead of the top (planHoldSequenceTo):
// from the ground at the wall's foot to both hands on other_jug_3 (top 1.25 m, z 0.95..1.25,
// a metre to the side), every move checked against the world, and its frames pass verify.
TEST(Climb3d, TraverseToJugsAsideIsClearAndPassesVerify) {
  const ClimbWallScene scene;
  std::unique_ptr<Environment> environment =
      buildEnvironment(loadScene(std::string(CLAMBER_SOURCE_DIR) + "/meshes/climbwall3d/scene.json"), false);
  ClimbStance start;
  start.hold[kLeftFoot] = groundHold(scene.grasps, 0.5, -0.1);
  start.hold[kRightFoot] = groundHold(scene.grasps, 0.5, 0.1);
  const ClimbGoal goal{glm::dvec3(kFaceX - kJugDepth, 1.25, 1.1), 0.3, {}};
  const std::vector<ClimbStance> stances =
      planHoldSequenceTo(scene.grasps, *scene.humanoid, scene.wall, start, ClimbParams{},
                         std::chrono::steady_clock::now() + kSearchTime, environment->collision.get(), goal);
  ASSERT_GE(stances.size(), 3u);
  for (int e : {kLeftHand, kRightHand}) {
    const GraspPoint& g = scene.grasps[std::size_t(stances.back().hold[std::size_t(e)])];
    EXPECT_LE(glm::length(g.p - goal.point), goal.radius + 1e-9) << e;
  }
  Motion motion;
  motion.skeleton = scene.humanoid->skeleton();
  motion.grasps = environment->grasps;
  motion.frames = climbFrames(environment->grasps, *scene.humanoid, scene.wall, *environment->collision, stances, ClimbParams{}.moveSteps);
  ASSERT_FALSE(motion.frames.empty());
  environment->scene.startRoot = motion.frames.front().jointsWorld[0];
  environment->scene.goalRoot = motion.frames.back().jointsWorld[0];
  const VerifyResult result = verifyMotion(*environment, motion);
  EXPECT_TRUE(result.passed);
  for (const std::string& line : result.failures) ADD_FAILURE() << line;
  // Sideways as much as up: the pelvis ends over a metre to +z of where it started.
  EXPECT_GT(motion.frames.back().jointsWorld[0].z - motion.frames.front().jointsWorld[0].z, 0.8);
}

}  // namespace
}  // namespace clamber
