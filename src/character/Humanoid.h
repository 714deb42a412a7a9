#pragma once
// humanoid: a spatial 1.75 m adult for 3D scenes (docs/character.md), 31 coordinates,
// every link a capsule. Internal frame: +y up; the body frame of the pelvis has x forward,
// y up, z to the character's right.
//
// q = [x, y, z,                          pelvis position [m]
//      yaw, pitch, roll,                 pelvis orientation [rad]: R = Ry(yaw) * exp((roll, 0, -pitch))
//      lumbar_flexion, lumbar_lateral, thoracic_twist, neck_flexion, neck_rotation,
//      per arm (left, then right): shoulder_flexion, shoulder_abduction, shoulder_rotation, elbow,
//      per leg (left, then right): hip_flexion, hip_abduction, hip_rotation, knee,
//                                  ankle_dorsiflexion, ankle_inversion]
// Orientation without gimbal lock: yaw is a twist about world up and unbounded (turning on
// the spot any number of times); pitch and roll are the components of a swing rotation
// vector about a horizontal body axis, bounded so that the swing stays below a half turn.
// The exponential map's derivative has norm <= 1, so changing one coordinate by d turns the
// body by at most d: stepBound is exact to bound, with no singular place inside the box.
// Shoulders and hips use the same swing (flexion, abduction) + twist (rotation) form.
//
// Limb IK (reachHold): analytic two-link (law of cosines) with the swivel angle of the elbow
// or knee on its circle chosen by preference (knees towards the pelvis' forward, elbows down
// and out), within joint limits, the forearm on the free side of a hand's hold, and, given a
// collision world, the limb's capsules free. A foot's sole point is the effector; the ankle
// stands off the surface along its normal and takes the slope, so the foot rests flat.

#include "src/character/Character.h"

namespace clamber {

struct HumanoidDimensions {
  // Joint to joint [m]; the forearm runs to the grip, the ankle stands ankleHeight above the sole.
  double lowerSpine = 0.20, upperSpine = 0.30, head = 0.23, clavicle = 0.18, upperArm = 0.30, forearm = 0.33;
  double hipHalfWidth = 0.09, thigh = 0.43, shin = 0.42, ankleHeight = 0.08, footLength = 0.17;
  // Capsule radii [m].
  double lowerSpineRadius = 0.12, upperSpineRadius = 0.13, headRadius = 0.09, clavicleRadius = 0.05,
         upperArmRadius = 0.045, forearmRadius = 0.04, pelvisRadius = 0.08, thighRadius = 0.07,
         shinRadius = 0.05, heelRadius = 0.02, footRadius = 0.03;
  double stepLength = 0.02;  // largest displacement of any joint per coordinate step [m]
};

std::unique_ptr<CharacterModel> makeHumanoid(const HumanoidDimensions& dimensions = {});

}  // namespace clamber
