#pragma once
// Posture heuristics (paper 3.4, Table 1). Each returns a value in [1, inf): 1 is optimal,
// larger is worse. A mode's discomfort is the product of its heuristics (Table 1, with the
// choices documented in docs/heuristics.md). They read joint positions only, so they serve
// planar and spatial characters alike.

#include <vector>

#include <glm/vec3.hpp>

#include "src/character/Character.h"
#include "src/scene/Scene.h"

namespace clamber {

struct PostureInput {
  const Pose* pose = nullptr;
  glm::dvec3 centreOfMass{0.0};
  const Landmarks* landmarks = nullptr;
  glm::dvec3 up{0.0, 1.0, 0.0};
  std::vector<glm::dvec3> supports;      // contact points bearing load (feet, and hands when crawling)
  std::vector<glm::dvec3> hangs;         // hand contacts the body hangs from (swing)
  int contactCount = 0;
  std::array<bool, kEffectorCount> inContact{};
  double torsoClearance = 1.0;           // torso capsule to the surface [m] (climbing only)
  glm::dvec3 travel{0.0};                // horizontal unit direction of travel at the pelvis (zero: unknown)
  // Per leg (left, right): a seated leg of a crawler going feet first, both hands behind the
  // pelvis and this foot ahead of it along the way (scrambling down: docs/locomotion.md). Its
  // knee may be above the hip.
  std::array<bool, 2> seatedLeg{};
};

struct HeuristicWeights {
  double balanceScale = 0.08;      // COM distance outside the support region giving value 2 [m]
  double spineScale = 0.35;        // torso tilt from vertical giving value 2 [rad]
  double headFreeAngle = 1.1;      // head tilt from up that costs nothing [rad]
  double headScale = 0.4;          // tilt beyond that giving value 2 [rad]
  double handDrop = 0.35;          // free hands should hang this far below the shoulders [m]
  double handScale = 0.3;          // [m]
  double kneeDrop = 0.10;          // knees below hips when crawling [m]
  double kneeScale = 0.12;         // [m]
  double comfyFlexMin = 0.25, comfyFlexMax = 1.9;  // knee/elbow flexion free of cost [rad]
  double comfyScale = 0.6;         // [rad]
  double reachComfort = 0.97;      // limb extension (root-effector / length) free of cost
  double climbClearance = 0.22;    // torso kept this far off the face when climbing [m]
  double climbClearanceScale = 0.08;  // [m]
  double pelvisTiltFree = 0.15;    // pelvis tilt from up that costs nothing (walking) [rad]
  double pelvisTiltScale = 0.15;   // tilt beyond that giving value 2 [rad]
  double facingFree = 0.25;        // pelvis yaw off the travel direction that costs nothing [rad]
  double facingScale = 0.25;       // yaw beyond that giving value 2 [rad]
  double armSwingFree = 0.15;      // a free hand this far ahead of or behind its shoulder costs nothing [m]
  double armSwingScale = 0.25;     // [m]
};

double balance(const PostureInput& in, const HeuristicWeights& w);
double uprightSpine(const PostureInput& in, const HeuristicWeights& w);
double limbCounter(const PostureInput& in, const HeuristicWeights& w);
double comfyLimbs(const PostureInput& in, const HeuristicWeights& w);
double headUp(const PostureInput& in, const HeuristicWeights& w);
double handDown(const PostureInput& in, const HeuristicWeights& w);
double kneesDown(const PostureInput& in, const HeuristicWeights& w);
// Not in Table 1: a climber's torso held off the face leaves the limbs room to move (a 2D
// figure's knees fold towards the wall). Used for climbing only; docs/heuristics.md.
double wallClearance(const PostureInput& in, const HeuristicWeights& w);

// Not in Table 1: a walker's pelvis upright and facing the way it travels (a 3D body's spine
// may stay upright while the pelvis under it leans and turns). 1 for a planar character
// (Pose::rootUp zero) and, for the facing, where the travel direction is unknown.
double walkingPelvis(const PostureInput& in, const HeuristicWeights& w);

// Not in Table 1: a walker's free arms hang beside the body, not held out in front (hand down
// alone allows an arm 45 degrees forward). docs/heuristics.md.
double armsHanging(const PostureInput& in, const HeuristicWeights& w);

// The product of the heuristics Table 1 assigns to `mode`.
double discomfort(Mode mode, const PostureInput& in, const HeuristicWeights& w = {});

}  // namespace clamber
