#include "src/character/Humanoid.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace clamber {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

enum Coordinate {
  kX, kY, kZ, kYaw, kPitch, kRoll, kLumbarFlexion, kLumbarLateral, kThoracicTwist, kNeckFlexion, kNeckRotation,
  kArms = 11,  // per arm: flexion, abduction, rotation, elbow (left at 11, right at 15)
  kLegs = 19,  // per leg: flexion, abduction, rotation, knee, dorsiflexion, inversion (left 19, right 25)
  kDof = 31
};
constexpr int kArmStride = 4, kLegStride = 6;

enum Joint {
  jPelvis, jSpine, jNeck, jHead,
  jLShoulder, jLElbow, jLHand, jRShoulder, jRElbow, jRHand,
  jLHip, jLKnee, jLAnkle, jLFoot, jLToe, jRHip, jRKnee, jRAnkle, jRFoot, jRToe, kJoints
};
enum Link {
  lLowerSpine, lUpperSpine, lHead, lLClavicle, lLUpperArm, lLForearm, lRClavicle, lRUpperArm, lRForearm,
  lLPelvis, lLThigh, lLShin, lLHeel, lLFoot, lRPelvis, lRThigh, lRShin, lRHeel, lRFoot, kLinks
};
constexpr int kArmJointStride = jRShoulder - jLShoulder, kLegJointStride = jRHip - jLHip;
constexpr int kLegLinkStride = lRPelvis - lLPelvis, kArmLinkStride = lRClavicle - lLClavicle;

struct Range {
  double lo, hi;
};
constexpr double kFree = 1e30;
// Joint ranges of a healthy adult after the AAOS normal values (docs/character.md); the
// root's pitch and roll are bounded only to keep its swing below a half turn.
constexpr Range kArmRanges[kArmStride] = {
    {-60 * kDeg, 180 * kDeg},  // shoulder flexion: 60 extension .. 180 flexion
    {-30 * kDeg, 180 * kDeg},  // abduction: 30 adduction (across the body) .. 180
    {-90 * kDeg, 70 * kDeg},   // rotation: 90 external .. 70 internal
    {0.0, 150 * kDeg},         // elbow flexion
};
constexpr Range kLegRanges[kLegStride] = {
    {-30 * kDeg, 120 * kDeg},  // hip flexion: 30 extension .. 120 flexion
    {-30 * kDeg, 45 * kDeg},   // abduction: 30 adduction .. 45
    {-45 * kDeg, 45 * kDeg},   // rotation: 45 external .. 45 internal
    {0.0, 135 * kDeg},         // knee flexion
    {-50 * kDeg, 38 * kDeg},   // ankle: 50 plantarflexion .. 38 dorsiflexion (bearing weight, knee bent)
    {-15 * kDeg, 35 * kDeg},   // 15 eversion .. 35 inversion
};
constexpr Range kTrunkRanges[kArms] = {
    {-kFree, kFree}, {-kFree, kFree}, {-kFree, kFree}, {-kFree, kFree},
    {-1.6, 2.2},               // pitch: 92 back (hanging) .. 126 forward (crawling)
    {-1.2, 1.2},               // roll
    {-25 * kDeg, 80 * kDeg},   // thoracolumbar flexion: 25 extension .. 80 flexion
    {-35 * kDeg, 35 * kDeg},   // lateral bend
    {-45 * kDeg, 45 * kDeg},   // rotation (+ turns the chest to the left)
    {-45 * kDeg, 45 * kDeg},   // neck: 45 extension .. 45 flexion (+ chin down)
    {-60 * kDeg, 60 * kDeg},   // neck rotation
};

Range rangeOf(int j) {
  if (j < kArms) return kTrunkRanges[j];
  if (j < kLegs) return kArmRanges[(j - kArms) % kArmStride];
  return kLegRanges[(j - kLegs) % kLegStride];
}

using Mat = glm::dmat3;  // column-major: m[c] is the image of axis c

Mat rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Mat(glm::dvec3(1, 0, 0), glm::dvec3(0, c, s), glm::dvec3(0, -s, c));
}
Mat rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Mat(glm::dvec3(c, 0, -s), glm::dvec3(0, 1, 0), glm::dvec3(s, 0, c));
}
Mat rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Mat(glm::dvec3(c, s, 0), glm::dvec3(-s, c, 0), glm::dvec3(0, 0, 1));
}
// The rotation by |v| about v (Rodrigues).
Mat expMap(const glm::dvec3& v) {
  const double angle = glm::length(v);
  const Mat k(glm::dvec3(0, v.z, -v.y), glm::dvec3(-v.z, 0, v.x), glm::dvec3(v.y, -v.x, 0));
  if (angle < 1e-12) return Mat(1.0) + k;
  return Mat(1.0) + (std::sin(angle) / angle) * k + ((1.0 - std::cos(angle)) / (angle * angle)) * (k * k);
}

glm::dvec3 perpendicular(const glm::dvec3& v, const glm::dvec3& axis) { return v - glm::dot(v, axis) * axis; }

// Side sign along the body's z (right): -1 for the left limbs, +1 for the right.
double sideSign(int side) { return side == 0 ? -1.0 : 1.0; }

// A shoulder's or hip's rotation from its coordinates (swing about a horizontal axis of the
// parent, then twist about the limb's rest axis y), mirrored for the left side.
Mat limbRotation(double flexion, double abduction, double rotation, double sign) {
  return expMap(glm::dvec3(-sign * abduction, 0.0, flexion)) * rotY(sign * rotation);
}

// The inverse of limbRotation: flexion, abduction, rotation of a rotation `r`.
glm::dvec3 limbAngles(const Mat& r, double sign) {
  const glm::dvec3 v = r[1];  // image of the rest axis y
  const glm::dvec3 axis(v.z, 0.0, -v.x);  // y x v
  const double sine = glm::length(axis), angle = std::atan2(sine, v.y);
  glm::dvec3 swing(0.0);
  if (sine > 1e-12) swing = angle * axis / sine;
  else if (v.y < 0.0) swing = glm::dvec3(0.0, 0.0, kPi);  // straight up: call it flexion
  const glm::dvec3 twisted = glm::transpose(expMap(swing)) * r[0];
  const double twist = std::atan2(-twisted.z, twisted.x);
  return {swing.z, -sign * swing.x, sign * twist};
}

// Swivel angles tried, best first [rad]: the preferred elbow/knee direction, then either side.
constexpr double kSwivels[] = {0.0, 0.26, -0.26, 0.52, -0.52, 0.79, -0.79, 1.05, -1.05, 1.31, -1.31, 1.57, -1.57};

class Humanoid final : public CharacterModel {
 public:
  explicit Humanoid(const HumanoidDimensions& d) : d_(d) { buildSkeleton(); }

  const Skeleton& skeleton() const override { return skeleton_; }
  const Landmarks& landmarks() const override { return landmarks_; }
  int dof() const override { return kDof; }
  // 31 coordinates: the single-phase core did not walk it (docs/walk3d.md).
  PlanningStrategy planningStrategy() const override { return PlanningStrategy::GuideThenContacts; }
  double lower(int j) const override { return rangeOf(j).lo; }
  double upper(int j) const override { return rangeOf(j).hi; }
  bool isRootTranslation(int j) const override { return j <= kZ; }

  std::string coordinateName(int j) const override {
    static const char* trunk[kArms] = {"x", "y", "z", "yaw", "pitch", "roll", "lumbar_flexion", "lumbar_lateral",
                                       "thoracic_twist", "neck_flexion", "neck_rotation"};
    static const char* arm[kArmStride] = {"shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow"};
    static const char* leg[kLegStride] = {"hip_flexion", "hip_abduction", "hip_rotation", "knee",
                                          "ankle_dorsiflexion", "ankle_inversion"};
    if (j < kArms) return trunk[j];
    if (j < kLegs) return std::string((j - kArms) / kArmStride == 0 ? "l_" : "r_") + arm[(j - kArms) % kArmStride];
    return std::string((j - kLegs) / kLegStride == 0 ? "l_" : "r_") + leg[(j - kLegs) % kLegStride];
  }

  double stepBound(int j) const override {
    // One coordinate's change d turns the joints beyond it by at most d (see the header), so
    // d = stepLength / (the longest chain of links beyond that coordinate's joint).
    const double arm = d_.upperArm + d_.forearm;
    const double foot = std::max(d_.footLength, d_.ankleHeight);  // ankle to toe or sole
    const double trunkToHand = d_.lowerSpine + d_.upperSpine + std::max(d_.head, d_.clavicle + arm);
    const double trunkToFoot = d_.hipHalfWidth + d_.thigh + d_.shin + foot;
    if (j <= kZ) return d_.stepLength;
    if (j <= kLumbarLateral) return d_.stepLength / std::max(trunkToHand, trunkToFoot);
    if (j == kThoracicTwist) return d_.stepLength / (d_.upperSpine + std::max(d_.head, d_.clavicle + arm));
    if (j <= kNeckRotation) return d_.stepLength / d_.head;
    if (j < kLegs) return d_.stepLength / ((j - kArms) % kArmStride == 3 ? d_.forearm : arm);
    switch ((j - kLegs) % kLegStride) {
      case 3: return d_.stepLength / (d_.shin + foot);
      case 4: case 5: return d_.stepLength / foot;
      default: return d_.stepLength / (d_.thigh + d_.shin + foot);
    }
  }

  void forwardKinematics(const Config& q, Pose& pose) const override {
    Frames f;
    frames(q, f);
    pose.size = kJoints;
    auto& p = pose.joints;
    p[jPelvis] = glm::dvec3(q[kX], q[kY], q[kZ]);
    pose.rootUp = f.pelvis * glm::dvec3(0, 1, 0);
    pose.rootForward = f.pelvis * glm::dvec3(1, 0, 0);
    p[jSpine] = p[jPelvis] + f.lumbar * glm::dvec3(0, d_.lowerSpine, 0);
    p[jNeck] = p[jSpine] + f.chest * glm::dvec3(0, d_.upperSpine, 0);
    p[jHead] = p[jNeck] + f.head * glm::dvec3(0, d_.head, 0);
    for (int side = 0; side < 2; ++side) {
      const double sign = sideSign(side);
      const int a = side * kArmJointStride, l = side * kLegJointStride;
      p[std::size_t(jLShoulder + a)] = p[jNeck] + f.chest * glm::dvec3(0, 0, sign * d_.clavicle);
      p[std::size_t(jLElbow + a)] = p[std::size_t(jLShoulder + a)] + f.upperArm[side] * glm::dvec3(0, -d_.upperArm, 0);
      p[std::size_t(jLHand + a)] = p[std::size_t(jLElbow + a)] + f.forearm[side] * glm::dvec3(0, -d_.forearm, 0);
      p[std::size_t(jLHip + l)] = p[jPelvis] + f.pelvis * glm::dvec3(0, 0, sign * d_.hipHalfWidth);
      p[std::size_t(jLKnee + l)] = p[std::size_t(jLHip + l)] + f.thigh[side] * glm::dvec3(0, -d_.thigh, 0);
      p[std::size_t(jLAnkle + l)] = p[std::size_t(jLKnee + l)] + f.shin[side] * glm::dvec3(0, -d_.shin, 0);
      p[std::size_t(jLFoot + l)] = p[std::size_t(jLAnkle + l)] + f.foot[side] * glm::dvec3(0, -d_.ankleHeight, 0);
      p[std::size_t(jLToe + l)] = p[std::size_t(jLAnkle + l)] + f.foot[side] * glm::dvec3(d_.footLength, 0, 0);
    }
  }

  glm::dvec3 centreOfMass(const Pose& pose) const override {
    // Segment mass fractions after Winter (trunk split into abdomen+pelvis and thorax), at
    // link midpoints; clavicles, pelvis halves and heels carry none of their own.
    static constexpr double kMass[kLinks] = {0.281, 0.216, 0.081, 0.0, 0.028, 0.022, 0.0, 0.028, 0.022,
                                             0.0,   0.100, 0.0465, 0.0, 0.0145, 0.0, 0.100, 0.0465, 0.0, 0.0145};
    glm::dvec3 com(0.0);
    for (int i = 0; i < kLinks; ++i) {
      const SkeletonLink& link = skeleton_.links[std::size_t(i)];
      com += kMass[i] * 0.5 * (pose[link.from] + pose[link.to]);
    }
    return com;
  }

  void anchorAt(Config& q, int effector, const glm::dvec3& target) const override {
    Pose pose;
    forwardKinematics(q, pose);
    const glm::dvec3 offset = target - pose[effectorJoint(effector)];
    q[kX] += offset.x;
    q[kY] += offset.y;
    q[kZ] += offset.z;
  }

  void anchorAtHold(Config& q, int effector, const Hold& hold) const override {
    if (!isHand(effector) && glm::length(hold.normal) > 0.5) {
      // The anchored foot lies flat on its hold; ankle angles out of range are clamped.
      Frames f;
      frames(q, f);
      const int side = effector == kLeftFoot ? 0 : 1;
      const glm::dvec2 angles = flatAnkle(f.shin[side], glm::normalize(hold.normal), sideSign(side));
      const int base = kLegs + side * kLegStride;
      q[base + 4] = std::clamp(angles.x, kLegRanges[4].lo, kLegRanges[4].hi);
      q[base + 5] = std::clamp(angles.y, kLegRanges[5].lo, kLegRanges[5].hi);
    }
    anchorAt(q, effector, hold.point);
  }

  bool reach(Config& q, int effector, const glm::dvec3& target) const override {
    return reachHold(q, effector, Hold{target, glm::dvec3(0.0)}, nullptr);
  }

  bool reachHold(Config& q, int effector, const Hold& hold, const CollisionWorld* world) const override {
    return reachWithSwivel(q, effector, hold, world, nullptr);
  }
  bool reachHoldNear(Config& q, int effector, const Hold& hold, const CollisionWorld* world,
                     const Config& near) const override {
    return reachWithSwivel(q, effector, hold, world, &near);
  }

  // reachHold's search over swivel angles: the first valid one in preference order, or,
  // given `near`, the valid one whose elbow/knee and hand/toe lie nearest to near's.
  bool reachWithSwivel(Config& q, int effector, const Hold& hold, const CollisionWorld* world,
                       const Config* near) const {
    const bool hand = isHand(effector);
    const bool onSurface = glm::length(hold.normal) > 0.5;
    const glm::dvec3 normal = onSurface ? glm::normalize(hold.normal) : glm::dvec3(0, 1, 0);
    Config firstWithinLimits, nearest;
    bool haveFallback = false;
    double nearestDistance = 1e30;
    Pose nearPose;
    const int middleJoint = hand ? landmarks_.elbows[effector == kLeftHand ? 0 : 1]
                                 : landmarks_.knees[effector == kLeftFoot ? 0 : 1];
    const int endJoint = hand ? effectorJoint(effector) : effectorJoint(effector) + 1;  // hand, or toe
    if (near) forwardKinematics(*near, nearPose);
    for (double swivel : kSwivels) {
      Config candidate = q;
      bool solved = false;
      if (hand) {
        solved = solveLimb(candidate, effector, hold.point, swivel, normal, true);
      } else {
        // The ankle stands off the surface along its normal, so the foot rests flat on a
        // hold. In the air the foot is only levelled as far as the ankle allows: the ankle
        // target is then corrected until the sole point is on the target.
        glm::dvec3 ankleTarget = hold.point + d_.ankleHeight * normal;
        for (int iteration = 0; iteration < 8 && !solved; ++iteration) {
          candidate = q;
          if (!solveLimb(candidate, effector, ankleTarget, swivel, normal, onSurface)) break;
          Pose pose;
          forwardKinematics(candidate, pose);
          const glm::dvec3 sole = pose[effectorJoint(effector)];
          // In the air the toe capsule stays above the sole's level (a foot pointing down
          // further would scrape the floor it leaves or lands on).
          const glm::dvec3 toe = pose[std::size_t(effectorJoint(effector) + 1)];
          solved = glm::length(sole - hold.point) < 1e-8 &&
                   (onSurface || glm::dot(toe - sole, normal) >= d_.footRadius);
          ankleTarget += hold.point - sole;
        }
      }
      if (!solved) continue;
      if (!haveFallback) {
        firstWithinLimits = candidate;
        haveFallback = true;
      }
      // A hand's forearm comes to its hold from the free side of the surface.
      if (hand && onSurface) {
        Pose pose;
        forwardKinematics(candidate, pose);
        const int elbow = landmarks_.elbows[effector == kLeftHand ? 0 : 1];
        const glm::dvec3 forearm = pose[elbow] - pose[effectorJoint(effector)];
        if (glm::dot(forearm, normal) < 0.0) continue;
      }
      if (world && !limbFree(candidate, effector, *world)) continue;
      if (!near) {
        q = candidate;
        return true;
      }
      Pose pose;
      forwardKinematics(candidate, pose);
      const double distance = glm::length(pose[std::size_t(middleJoint)] - nearPose[std::size_t(middleJoint)]) +
                              glm::length(pose[std::size_t(endJoint)] - nearPose[std::size_t(endJoint)]);
      if (distance < nearestDistance) {
        nearestDistance = distance;
        nearest = candidate;
      }
    }
    if (nearestDistance < 1e29) {
      q = nearest;
      return true;
    }
    if (!haveFallback) return false;
    q = firstWithinLimits;
    return true;
  }

  std::vector<int> limbCoordinates(int effector) const override {
    std::vector<int> out;
    const int side = (effector == kLeftFoot || effector == kLeftHand) ? 0 : 1;
    const int base = isHand(effector) ? kArms + side * kArmStride : kLegs + side * kLegStride;
    for (int k = 0; k < (isHand(effector) ? kArmStride : kLegStride); ++k) out.push_back(base + k);
    return out;
  }
  int limbRootJoint(int effector) const override {
    switch (effector) {
      case kLeftFoot: return jLHip;
      case kRightFoot: return jRHip;
      case kLeftHand: return jLShoulder;
      default: return jRShoulder;
    }
  }
  double limbLength(int effector) const override {
    return isHand(effector) ? d_.upperArm + d_.forearm : d_.thigh + d_.shin + d_.ankleHeight;
  }

  Config modePosture(int mode, const Config& q) const override {
    // pitch, lumbar flexion, neck flexion, shoulder flexion, abduction, elbow, hip flexion, knee.
    static constexpr double kTemplates[4][8] = {
        {0.0, 0.05, 0.0, 0.1, 0.1, 0.3, 0.1, 0.15},   // walk: upright, arms hanging
        {1.3, 0.2, -0.6, 1.5, 0.15, 0.2, 1.3, 1.6},   // crawl: back level, arms and thighs vertical
        {-0.1, 0.0, -0.2, 2.5, 0.3, 0.5, 0.8, 1.0},   // climb: arms up, knees bent
        {0.0, 0.0, -0.2, 2.9, 0.2, 0.1, 0.2, 0.3},    // swing: hanging, arms overhead
    };
    const double* t = kTemplates[std::clamp(mode, 0, 3)];
    Config out = q;
    out[kPitch] = t[0];
    out[kRoll] = 0.0;
    out[kLumbarFlexion] = t[1];
    out[kLumbarLateral] = out[kThoracicTwist] = out[kNeckRotation] = 0.0;
    out[kNeckFlexion] = t[2];
    for (int side = 0; side < 2; ++side) {
      const int arm = kArms + side * kArmStride, leg = kLegs + side * kLegStride;
      out[arm] = t[3], out[arm + 1] = t[4], out[arm + 2] = 0.0, out[arm + 3] = t[5];
      out[leg] = t[6], out[leg + 1] = 0.05, out[leg + 2] = 0.0, out[leg + 3] = t[7];
      // The ankle keeps the sole level with the ground: it undoes the shin's tilt.
      out[leg + 4] = std::clamp(t[0] - t[6] + t[7], kLegRanges[4].lo, kLegRanges[4].hi);
      out[leg + 5] = 0.0;
    }
    return out;
  }

  Config standingPose(const glm::dvec3& root, const glm::dvec3& forward) const override {
    Config q;
    q.size = kDof;
    q[kX] = root.x, q[kY] = root.y, q[kZ] = root.z;
    // Yaw turns the body's x onto the horizontal part of `forward` (Ry(yaw) x = (cos, 0, -sin)).
    q[kYaw] = std::hypot(forward.x, forward.z) > 1e-9 ? std::atan2(-forward.z, forward.x) : 0.0;
    q[kLumbarFlexion] = 0.05;
    for (int side = 0; side < 2; ++side) {
      const int arm = kArms + side * kArmStride, leg = kLegs + side * kLegStride;
      q[arm] = side == 0 ? 0.15 : -0.1;  // arms a little out of step, as in planar10
      q[arm + 1] = 0.1;
      q[arm + 3] = 0.3;
      q[leg] = 0.1, q[leg + 3] = 0.15, q[leg + 4] = 0.05;  // a soft knee, the sole level
    }
    return q;
  }

 private:
  // World rotations of every body part for a configuration.
  struct Frames {
    Mat pelvis, lumbar, chest, head;
    std::array<Mat, 2> upperArm, forearm, thigh, shin, foot;
  };

  void frames(const Config& q, Frames& f) const {
    f.pelvis = rotY(q[kYaw]) * expMap(glm::dvec3(q[kRoll], 0.0, -q[kPitch]));
    f.lumbar = f.pelvis * rotZ(-q[kLumbarFlexion]) * rotX(q[kLumbarLateral]);
    f.chest = f.lumbar * rotY(q[kThoracicTwist]);
    f.head = f.chest * rotY(q[kNeckRotation]) * rotZ(-q[kNeckFlexion]);
    for (int side = 0; side < 2; ++side) {
      const double sign = sideSign(side);
      const int arm = kArms + side * kArmStride, leg = kLegs + side * kLegStride;
      const std::size_t s = std::size_t(side);
      f.upperArm[s] = f.chest * limbRotation(q[arm], q[arm + 1], q[arm + 2], sign);
      f.forearm[s] = f.upperArm[s] * rotZ(q[arm + 3]);
      f.thigh[s] = f.pelvis * limbRotation(q[leg], q[leg + 1], q[leg + 2], sign);
      f.shin[s] = f.thigh[s] * rotZ(-q[leg + 3]);
      f.foot[s] = f.shin[s] * rotZ(q[leg + 4]) * rotX(sign * q[leg + 5]);
    }
  }

  // One two-link solution: the limb's end (hand, or ankle) at `end` with the elbow or knee at
  // `swivel` on its circle. A foot's sole normal turns onto `footUp`: exactly when `flat`
  // (false if the ankle cannot), else clamped into the ankle's range. False when out of
  // reach or beyond a limit; q's limb coordinates are set otherwise.
  bool solveLimb(Config& q, int effector, const glm::dvec3& end, double swivel, const glm::dvec3& footUp,
                 bool flat) const {
    const bool hand = isHand(effector);
    const int side = (effector == kLeftFoot || effector == kLeftHand) ? 0 : 1;
    const double sign = sideSign(side);
    Frames f;
    frames(q, f);
    const Mat& parent = hand ? f.chest : f.pelvis;
    const glm::dvec3 pelvis(q[kX], q[kY], q[kZ]);
    const glm::dvec3 root = hand ? pelvis + f.lumbar * glm::dvec3(0, d_.lowerSpine, 0) +
                                       f.chest * glm::dvec3(0, d_.upperSpine, sign * d_.clavicle)
                                 : pelvis + f.pelvis * glm::dvec3(0, 0, sign * d_.hipHalfWidth);
    const double l1 = hand ? d_.upperArm : d_.thigh, l2 = hand ? d_.forearm : d_.shin;
    const glm::dvec3 delta = end - root;
    const double distance = glm::length(delta);
    if (distance > l1 + l2 - 1e-9 || distance < std::fabs(l1 - l2) + 0.1) return false;
    const glm::dvec3 axis = delta / distance;
    const double cosBeta = std::clamp((l1 * l1 + distance * distance - l2 * l2) / (2 * l1 * distance), -1.0, 1.0);
    const double sinBeta = std::sqrt(1.0 - cosBeta * cosBeta);
    // The circle's reference direction is where the knee or elbow prefers to point: knees
    // forward, elbows down, back and out.
    const glm::dvec3 preferred = hand ? parent * glm::normalize(glm::dvec3(-0.3, -1.0, sign * 0.6)) : parent[0];
    glm::dvec3 e1 = perpendicular(preferred, axis);
    if (glm::length(e1) < 0.2) e1 = perpendicular(hand ? parent * glm::dvec3(0, 0, sign) : parent[1], axis);
    if (glm::length(e1) < 1e-6) return false;
    e1 = glm::normalize(e1);
    const glm::dvec3 circle = std::cos(swivel) * e1 + std::sin(swivel) * glm::cross(axis, e1);
    const glm::dvec3 middle = root + l1 * (cosBeta * axis + sinBeta * circle);
    const glm::dvec3 upperDirection = (middle - root) / l1;
    const glm::dvec3 lowerDirection = (end - middle) / l2;
    // The limb's frame: y against the upper link; x where the knee points (the elbow points
    // along -x: the forearm folds forwards, the shin backwards).
    glm::dvec3 x = perpendicular(circle, upperDirection);
    if (glm::length(x) < 1e-9) return false;
    x = (hand ? -1.0 : 1.0) * glm::normalize(x);
    const glm::dvec3 y = -upperDirection;
    const Mat limbFrame(x, y, glm::cross(x, y));
    const glm::dvec3 angles = limbAngles(glm::transpose(parent) * limbFrame, sign);
    const int base = hand ? kArms + side * kArmStride : kLegs + side * kLegStride;
    Config candidate = q;
    candidate[base] = angles.x;
    candidate[base + 1] = angles.y;
    candidate[base + 2] = angles.z;
    candidate[base + 3] = std::acos(std::clamp(glm::dot(upperDirection, lowerDirection), -1.0, 1.0));
    if (!hand) {
      const glm::dvec2 ankle = flatAnkle(limbFrame * rotZ(-candidate[base + 3]), footUp, sign);
      candidate[base + 4] = flat ? ankle.x : std::clamp(ankle.x, kLegRanges[4].lo, kLegRanges[4].hi);
      candidate[base + 5] = flat ? ankle.y : std::clamp(ankle.y, kLegRanges[5].lo, kLegRanges[5].hi);
    }
    for (int k = 0; k < (hand ? kArmStride : kLegStride); ++k) {
      const Range r = rangeOf(base + k);
      if (candidate[base + k] < r.lo || candidate[base + k] > r.hi) return false;
    }
    q = candidate;
    return true;
  }

  // Dorsiflexion and inversion that turn the sole's normal (the foot's y) onto `normal`,
  // from the shin's frame: Rz(d) Rx(sign i) y = (-sin d cos b, cos d cos b, sin b), b = sign i.
  static glm::dvec2 flatAnkle(const Mat& shin, const glm::dvec3& normal, double sign) {
    const glm::dvec3 u = glm::transpose(shin) * normal;
    const double b = std::asin(std::clamp(u.z, -1.0, 1.0));
    return {std::atan2(-u.x, u.y), sign * b};
  }

  // The limb's capsules with the contacting end trimmed (its effector is on the hold).
  bool limbFree(const Config& q, int effector, const CollisionWorld& world) const {
    Pose pose;
    forwardKinematics(q, pose);
    for (int link : limbLinks(effector)) {
      const SkeletonLink& l = skeleton_.links[std::size_t(link)];
      const bool holds = l.to == effectorJoint(effector);
      if (world.capsuleIntersects(linkCapsule(l, pose[l.from], pose[l.to], false, holds))) return false;
    }
    return true;
  }

  std::vector<int> limbLinks(int effector) const {
    const int side = (effector == kLeftFoot || effector == kLeftHand) ? 0 : 1;
    if (isHand(effector)) return {lLUpperArm + side * kArmLinkStride, lLForearm + side * kArmLinkStride};
    const int o = side * kLegLinkStride;
    return {lLThigh + o, lLShin + o, lLHeel + o, lLFoot + o};
  }

  int effectorJoint(int effector) const { return skeleton_.effectors[std::size_t(effector)].joint; }

  void buildSkeleton() {
    const char* names[kJoints] = {"pelvis", "spine", "neck", "head", "l_shoulder", "l_elbow", "l_hand",
                                  "r_shoulder", "r_elbow", "r_hand", "l_hip", "l_knee", "l_ankle", "l_foot",
                                  "l_toe", "r_hip", "r_knee", "r_ankle", "r_foot", "r_toe"};
    const int parents[kJoints] = {-1, 0, 1, 2, 2, 4, 5, 2, 7, 8, 0, 10, 11, 12, 12, 0, 15, 16, 17, 17};
    for (int i = 0; i < kJoints; ++i) skeleton_.joints.push_back({names[i], parents[i]});
    const glm::dvec3 up(0, 1, 0), down(0, -1, 0), forward(1, 0, 0);
    auto link = [&](const char* name, int from, int to, double length, double radius, glm::dvec3 rest) {
      skeleton_.links.push_back({name, from, to, length, radius, rest});
    };
    link("lower_spine", jPelvis, jSpine, d_.lowerSpine, d_.lowerSpineRadius, up);
    link("upper_spine", jSpine, jNeck, d_.upperSpine, d_.upperSpineRadius, up);
    link("head", jNeck, jHead, d_.head, d_.headRadius, up);
    for (int side = 0; side < 2; ++side) {
      const std::string p = side == 0 ? "l_" : "r_";
      const glm::dvec3 out(0, 0, sideSign(side));
      const int a = side * kArmJointStride;
      link((p + "clavicle").c_str(), jNeck, jLShoulder + a, d_.clavicle, d_.clavicleRadius, out);
      link((p + "upper_arm").c_str(), jLShoulder + a, jLElbow + a, d_.upperArm, d_.upperArmRadius, down);
      link((p + "forearm").c_str(), jLElbow + a, jLHand + a, d_.forearm, d_.forearmRadius, down);
    }
    for (int side = 0; side < 2; ++side) {
      const std::string p = side == 0 ? "l_" : "r_";
      const glm::dvec3 out(0, 0, sideSign(side));
      const int l = side * kLegJointStride;
      link((p + "pelvis").c_str(), jPelvis, jLHip + l, d_.hipHalfWidth, d_.pelvisRadius, out);
      link((p + "thigh").c_str(), jLHip + l, jLKnee + l, d_.thigh, d_.thighRadius, down);
      link((p + "shin").c_str(), jLKnee + l, jLAnkle + l, d_.shin, d_.shinRadius, down);
      link((p + "heel").c_str(), jLAnkle + l, jLFoot + l, d_.ankleHeight, d_.heelRadius, down);
      link((p + "foot").c_str(), jLAnkle + l, jLToe + l, d_.footLength, d_.footRadius, forward);
    }
    skeleton_.effectors = {{"l_foot", jLFoot, lLHeel}, {"r_foot", jRFoot, lRHeel},
                           {"l_hand", jLHand, lLForearm}, {"r_hand", jRHand, lRForearm}};
    // No hinge limits in the skeleton: a spatial joint's limits are not signed angles about
    // one fixed axis (Skeleton.h); the planner keeps q within the ranges above.
    landmarks_.pelvis = jPelvis;
    landmarks_.neck = jNeck;
    landmarks_.headTop = jHead;
    landmarks_.shoulders = {jLShoulder, jRShoulder};
    landmarks_.elbows = {jLElbow, jRElbow};
    landmarks_.hands = {jLHand, jRHand};
    landmarks_.hips = {jLHip, jRHip};
    landmarks_.knees = {jLKnee, jRKnee};
    landmarks_.feet = {jLFoot, jRFoot};
  }

  HumanoidDimensions d_;
  Skeleton skeleton_;
  Landmarks landmarks_;
};

}  // namespace

std::unique_ptr<CharacterModel> makeHumanoid(const HumanoidDimensions& dimensions) {
  return std::make_unique<Humanoid>(dimensions);
}

}  // namespace clamber
