#pragma once
// planar10: the paper's 10-link, 9-joint figure (Figure 2) moving in a plane, with the
// proportions of a 1.75 m adult (docs/character.md).
//
// q = [x, y, lean, neck, l_shoulder, l_elbow, r_shoulder, r_elbow, l_hip, l_knee, r_hip, r_knee]
//   x, y   pelvis in plane coordinates along `forward` and up [m]
//   lean   torso angle from vertical, positive leaning forward [rad]
//   others hinge angles [rad]: flexion positive for neck (head back), shoulders and hips
//          (limb swung forward), elbows; knees flex positive with the shin folding back.
// Joints: 0 pelvis, 1 neck (shoulders attach here), 2 head top, 3 l_elbow, 4 l_hand,
// 5 r_elbow, 6 r_hand, 7 l_knee, 8 l_foot, 9 r_knee, 10 r_foot.

#include "geometry/Slice.h"
#include "src/character/Character.h"

namespace clamber {

struct Planar10Dimensions {
  double torso = 0.52, head = 0.24, upperArm = 0.30, forearm = 0.33, thigh = 0.45, shin = 0.49;  // [m], shin to the sole
  double torsoRadius = 0.11, headRadius = 0.09, upperArmRadius = 0.045, forearmRadius = 0.04,
         thighRadius = 0.07, shinRadius = 0.05;  // [m]
  double stepLength = 0.02;  // largest displacement of any body point per step [m]
};

// `forwardSign` +1 faces +u of the plane, -1 faces -u (towards the goal).
std::unique_ptr<CharacterModel> makePlanar10(const PlaneFrame& plane, double forwardSign,
                                             const Planar10Dimensions& dimensions = {});

}  // namespace clamber
