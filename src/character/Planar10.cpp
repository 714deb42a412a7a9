#include "src/character/Planar10.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/Error.h"

namespace clamber {
namespace {

constexpr double kPi = 3.14159265358979323846;

enum Coordinate { kX, kY, kLean, kNeck, kLShoulder, kLElbow, kRShoulder, kRElbow, kLHip, kLKnee, kRHip, kRKnee, kDof };
enum Joint { jPelvis, jNeck, jHead, jLElbow, jLHand, jRElbow, jRHand, jLKnee, jLFoot, jRKnee, jRFoot, kJoints };
enum Link { lTorso, lHead, lLUpperArm, lLForearm, lRUpperArm, lRForearm, lLThigh, lLShin, lRThigh, lRShin, kLinks };

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

constexpr double kRoughMargin = 0.02;  // [rad], far above the rounding of a bend's cosine

// Coordinate ranges of a real adult (radians); root translation unbounded.
struct Range {
  double lo, hi;
};
constexpr Range kRanges[kDof] = {
    {-1e30, 1e30}, {-1e30, 1e30},
    {-1.2, 2.0},                 // lean: 70 deg back (hanging, swinging) to 115 deg forward (crawl)
    {-0.9, 0.9},                 // neck
    {-0.9, 3.1}, {0.0, 2.6},     // left shoulder, elbow
    {-0.9, 3.1}, {0.0, 2.6},     // right shoulder, elbow
    {-0.5, 2.3}, {0.0, 2.5},     // left hip, knee
    {-0.5, 2.3}, {0.0, 2.5},     // right hip, knee
};
// cos(upper limit + kRoughMargin) of the elbows and of the knees (both sides alike).
static_assert(kRanges[kLElbow].hi == kRanges[kRElbow].hi && kRanges[kLKnee].hi == kRanges[kRKnee].hi &&
                  kRanges[kLElbow].hi + kRoughMargin < kPi && kRanges[kLKnee].hi + kRoughMargin < kPi,
              "reach's rough bend test needs one upper limit per pair, below pi by its margin");
const double kCosElbowPastLimit = std::cos(kRanges[kLElbow].hi + kRoughMargin);
const double kCosKneePastLimit = std::cos(kRanges[kLKnee].hi + kRoughMargin);

class Planar10 final : public CharacterModel {
 public:
  Planar10(const PlaneFrame& plane, double forwardSign, const Planar10Dimensions& d) : d_(d) {
    origin_ = plane.origin;
    up_ = plane.v;
    forward_ = plane.u * (forwardSign >= 0 ? 1.0 : -1.0);
    normal_ = glm::cross(forward_, up_);  // counter-clockwise in (forward, up) is about normal_
    buildSkeleton();
    for (int j = 0; j < kDof; ++j) stepBounds_[std::size_t(j)] = computeStepBound(j);
  }

  const Skeleton& skeleton() const override { return skeleton_; }
  const Landmarks& landmarks() const override { return landmarks_; }
  int dof() const override { return kDof; }
  std::string coordinateName(int j) const override {
    static const char* names[kDof] = {"x", "y", "lean", "neck", "l_shoulder", "l_elbow",
                                      "r_shoulder", "r_elbow", "l_hip", "l_knee", "r_hip", "r_knee"};
    return names[j];
  }
  double lower(int j) const override { return kRanges[j].lo; }
  double upper(int j) const override { return kRanges[j].hi; }
  bool isRootTranslation(int j) const override { return j == kX || j == kY; }

  // Read for every coordinate of every random-walk and descent step: a table made once.
  double stepBound(int j) const override { return stepBounds_[std::size_t(j)]; }

  void forwardKinematics(const Config& q, Pose& pose) const override {
    pose.size = kJoints;
    const double torsoAngle = kPi / 2 - q[kLean];  // direction angle in (forward, up)
    const glm::dvec2 pelvis(q[kX], q[kY]);
    const glm::dvec2 neck = pelvis + d_.torso * dir(torsoAngle);
    const double down = torsoAngle + kPi;  // along the torso, from neck towards pelvis
    glm::dvec2 p[kJoints];
    p[jPelvis] = pelvis;
    p[jNeck] = neck;
    p[jHead] = neck + d_.head * dir(torsoAngle + q[kNeck]);
    p[jLHand] = limbEnd(q, kLeftHand, neck, down, p[jLElbow]);
    p[jRHand] = limbEnd(q, kRightHand, neck, down, p[jRElbow]);
    p[jLFoot] = limbEnd(q, kLeftFoot, pelvis, down, p[jLKnee]);
    p[jRFoot] = limbEnd(q, kRightFoot, pelvis, down, p[jRKnee]);
    for (int i = 0; i < kJoints; ++i) pose.joints[std::size_t(i)] = toWorld(p[i]);
  }

  // Pelvis and neck (the limbs' roots): one sine and cosine instead of the full pose's ten.
  void limbRoots(const Config& q, Pose& pose) const override {
    pose.size = kJoints;
    const double torsoAngle = kPi / 2 - q[kLean];
    const glm::dvec2 pelvis(q[kX], q[kY]);
    pose.joints[jPelvis] = toWorld(pelvis);
    pose.joints[jNeck] = toWorld(pelvis + d_.torso * dir(torsoAngle));
  }

  void clamp(Config& q) const override {
    for (int j = 0; j < kDof; ++j) q[j] = std::clamp(q[j], kRanges[j].lo, kRanges[j].hi);
  }
  bool withinLimits(const Config& q) const override {
    for (int j = 0; j < kDof; ++j)
      if (q[j] < kRanges[j].lo || q[j] > kRanges[j].hi) return false;
    return true;
  }

  glm::dvec3 centreOfMass(const Pose& pose) const override {
    // Segment mass fractions after Winter's anthropometric tables, at link midpoints.
    static constexpr double kMass[kLinks] = {0.497, 0.081, 0.028, 0.022, 0.028, 0.022, 0.100, 0.061, 0.100, 0.061};
    glm::dvec3 com(0.0);
    for (int i = 0; i < kLinks; ++i) {
      const SkeletonLink& link = skeleton_.links[std::size_t(i)];
      com += kMass[i] * 0.5 * (pose[link.from] + pose[link.to]);
    }
    return com;
  }

  void anchorAt(Config& q, int effector, const glm::dvec3& target) const override {
    // Only the effector's chain (forwardKinematics' arithmetic, so the same bits).
    const double torsoAngle = kPi / 2 - q[kLean];
    const glm::dvec2 pelvis(q[kX], q[kY]);
    const glm::dvec2 root = isHand(effector) ? pelvis + d_.torso * dir(torsoAngle) : pelvis;
    glm::dvec2 middle;
    const glm::dvec2 end = limbEnd(q, effector, root, torsoAngle + kPi, middle);
    const glm::dvec2 offset = toPlane(target) - toPlane(toWorld(end));
    q[kX] += offset.x;
    q[kY] += offset.y;
  }

  bool reach(Config& q, int effector, const glm::dvec3& target) const override {
    const bool hand = isHand(effector);
    const int left = effector == kLeftFoot || effector == kLeftHand;
    const double l1 = hand ? d_.upperArm : d_.thigh, l2 = hand ? d_.forearm : d_.shin;
    const double torsoAngle = kPi / 2 - q[kLean];
    const glm::dvec2 pelvis(q[kX], q[kY]);
    const glm::dvec2 root = hand ? pelvis + d_.torso * dir(torsoAngle) : pelvis;
    const glm::dvec2 delta = toPlane(target) - root;
    const double distance = glm::length(delta);
    if (distance > l1 + l2 - 1e-9 || distance < std::fabs(l1 - l2) + 1e-9) return false;
    const double cosBeta = (l1 * l1 + distance * distance - l2 * l2) / (2 * l1 * distance);
    const double clampedCosBeta = std::clamp(cosBeta, -1.0, 1.0);
    const double down = torsoAngle + kPi;
    const int c1 = hand ? (left ? kLShoulder : kRShoulder) : (left ? kLHip : kRHip);
    const int c2 = c1 + 1;
    // The elbow or knee bends by the angle the law of cosines gives (in [0, pi], where cos
    // falls): a cosine below that of the upper limit plus kRoughMargin is a bend the exact
    // test below rejects too, found here without its three inverse trigonometric calls.
    const double cosBend = (distance * distance - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (cosBend < (hand ? kCosElbowPastLimit : kCosKneePastLimit)) return false;
    const double base = std::atan2(delta.y, delta.x);
    const double beta = std::acos(clampedCosBeta);
    // Knees fold the shin backwards, elbows fold the forearm forwards (see the header).
    const double upperAngle = hand ? base - beta : base + beta;
    const double first = wrap(upperAngle - down);
    // Most failed reaches fail here (a hip or shoulder past its limit): before the rest's trig.
    if (first < kRanges[c1].lo || first > kRanges[c1].hi) return false;
    const glm::dvec2 middle = root + l1 * dir(upperAngle);
    const glm::dvec2 lower = toPlane(target) - middle;
    const double lowerAngle = std::atan2(lower.y, lower.x);
    const double second = hand ? wrap(lowerAngle - upperAngle) : wrap(upperAngle - lowerAngle);
    if (second < kRanges[c2].lo || second > kRanges[c2].hi) return false;
    q[c1] = first;
    q[c2] = second;
    return true;
  }

  std::vector<int> limbCoordinates(int effector) const override {
    switch (effector) {
      case kLeftFoot: return {kLHip, kLKnee};
      case kRightFoot: return {kRHip, kRKnee};
      case kLeftHand: return {kLShoulder, kLElbow};
      default: return {kRShoulder, kRElbow};
    }
  }
  int limbRootJoint(int effector) const override { return isHand(effector) ? jNeck : jPelvis; }
  double limbLength(int effector) const override {
    return isHand(effector) ? d_.upperArm + d_.forearm : d_.thigh + d_.shin;
  }

  Config modePosture(int mode, const Config& q) const override {
    // lean, neck, shoulder, elbow, hip, knee (both sides alike).
    static constexpr double kTemplates[4][6] = {
        {0.05, 0.05, 0.1, 0.3, 0.1, 0.15},   // walk: upright, arms hanging
        {1.45, 0.7, 1.5, 0.2, 1.4, 1.6},     // crawl: torso level, arms and thighs vertical
        {-0.1, 0.2, 2.5, 0.5, 0.8, 1.0},     // climb: arms up, knees bent
        {0.0, 0.2, 3.0, 0.1, 0.2, 0.3},      // swing: hanging, arms overhead
    };
    const double* t = kTemplates[std::clamp(mode, 0, 3)];
    Config out = q;
    out[kLean] = t[0];
    out[kNeck] = t[1];
    out[kLShoulder] = out[kRShoulder] = t[2];
    out[kLElbow] = out[kRElbow] = t[3];
    out[kLHip] = out[kRHip] = t[4];
    out[kLKnee] = out[kRKnee] = t[5];
    return out;
  }

  Config standingPose(const glm::dvec3& root, const glm::dvec3&) const override {
    Config q;
    q.size = kDof;
    const glm::dvec2 r = toPlane(root);
    q[kX] = r.x;
    q[kY] = r.y;
    q[kLean] = 0.05;
    q[kNeck] = 0.05;
    q[kLShoulder] = 0.15, q[kLElbow] = 0.3;
    q[kRShoulder] = -0.1, q[kRElbow] = 0.25;
    q[kLHip] = 0.15, q[kLKnee] = 0.15;
    q[kRHip] = -0.05, q[kRKnee] = 0.1;
    return q;
  }

 private:
  double computeStepBound(int j) const {
    // The farthest any point moves when coordinate j changes by delta is delta times the
    // lever arm below: bound delta so that no point moves more than stepLength.
    const double arm = d_.upperArm + d_.forearm, leg = d_.thigh + d_.shin;
    switch (j) {
      case kX: case kY: return d_.stepLength;
      case kLean: return d_.stepLength / (d_.torso + std::max(d_.head, arm));
      case kNeck: return d_.stepLength / d_.head;
      case kLShoulder: case kRShoulder: return d_.stepLength / arm;
      case kLElbow: case kRElbow: return d_.stepLength / d_.forearm;
      case kLHip: case kRHip: return d_.stepLength / leg;
      default: return d_.stepLength / d_.shin;
    }
  }
  static glm::dvec2 dir(double angle) { return {std::cos(angle), std::sin(angle)}; }
  // A limb from its root (neck or pelvis, `down` the torso's direction towards the pelvis):
  // its end, and its middle joint (elbow or knee) in `middle`. Elbows bend one way, knees
  // the other (see the header).
  glm::dvec2 limbEnd(const Config& q, int effector, const glm::dvec2& root, double down, glm::dvec2& middle) const {
    const bool hand = isHand(effector);
    const int upper = limbCoordinate(effector), bend = upper + 1;
    const double upperAngle = down + q[upper];
    middle = root + (hand ? d_.upperArm : d_.thigh) * dir(upperAngle);
    return middle + (hand ? d_.forearm : d_.shin) * dir(hand ? upperAngle + q[bend] : upperAngle - q[bend]);
  }
  // The limb's first coordinate (shoulder or hip); the next one bends its middle joint.
  static int limbCoordinate(int effector) {
    static constexpr int first[kEffectorCount] = {kLHip, kRHip, kLShoulder, kRShoulder};
    return first[effector];
  }
  glm::dvec3 toWorld(const glm::dvec2& p) const { return origin_ + p.x * forward_ + p.y * up_; }
  glm::dvec2 toPlane(const glm::dvec3& w) const {
    const glm::dvec3 d = w - origin_;
    return {glm::dot(d, forward_), glm::dot(d, up_)};
  }

  void buildSkeleton() {
    const char* jointNames[kJoints] = {"pelvis", "neck", "head", "l_elbow", "l_hand", "r_elbow",
                                       "r_hand", "l_knee", "l_foot", "r_knee", "r_foot"};
    const int parents[kJoints] = {-1, 0, 1, 1, 3, 1, 5, 0, 7, 0, 9};
    for (int i = 0; i < kJoints; ++i) skeleton_.joints.push_back({jointNames[i], parents[i]});
    const glm::dvec3 up = up_, down = -up_;
    auto link = [&](const char* name, int from, int to, double length, double radius, glm::dvec3 rest) {
      skeleton_.links.push_back({name, from, to, length, radius, rest});
    };
    link("torso", jPelvis, jNeck, d_.torso, d_.torsoRadius, up);
    link("head", jNeck, jHead, d_.head, d_.headRadius, up);
    link("l_upper_arm", jNeck, jLElbow, d_.upperArm, d_.upperArmRadius, down);
    link("l_forearm", jLElbow, jLHand, d_.forearm, d_.forearmRadius, down);
    link("r_upper_arm", jNeck, jRElbow, d_.upperArm, d_.upperArmRadius, down);
    link("r_forearm", jRElbow, jRHand, d_.forearm, d_.forearmRadius, down);
    link("l_thigh", jPelvis, jLKnee, d_.thigh, d_.thighRadius, down);
    link("l_shin", jLKnee, jLFoot, d_.shin, d_.shinRadius, down);
    link("r_thigh", jPelvis, jRKnee, d_.thigh, d_.thighRadius, down);
    link("r_shin", jRKnee, jRFoot, d_.shin, d_.shinRadius, down);
    skeleton_.effectors = {{"l_foot", jLFoot, lLShin}, {"r_foot", jRFoot, lRShin},
                           {"l_hand", jLHand, lLForearm}, {"r_hand", jRHand, lRForearm}};
    // Hinge limits as signed angles about the normal, matching kRanges (knees negate).
    auto limit = [&](const char* name, int parent, int child, double offset, double lo, double hi) {
      skeleton_.limits.push_back({name, parent, child, normal_, offset, lo - 1e-6, hi + 1e-6});
    };
    limit("neck", lTorso, lHead, 0.0, kRanges[kNeck].lo, kRanges[kNeck].hi);
    limit("l_shoulder", lTorso, lLUpperArm, kPi, kRanges[kLShoulder].lo, kRanges[kLShoulder].hi);
    limit("l_elbow", lLUpperArm, lLForearm, 0.0, kRanges[kLElbow].lo, kRanges[kLElbow].hi);
    limit("r_shoulder", lTorso, lRUpperArm, kPi, kRanges[kRShoulder].lo, kRanges[kRShoulder].hi);
    limit("r_elbow", lRUpperArm, lRForearm, 0.0, kRanges[kRElbow].lo, kRanges[kRElbow].hi);
    limit("l_hip", lTorso, lLThigh, kPi, kRanges[kLHip].lo, kRanges[kLHip].hi);
    limit("l_knee", lLThigh, lLShin, 0.0, -kRanges[kLKnee].hi, -kRanges[kLKnee].lo);
    limit("r_hip", lTorso, lRThigh, kPi, kRanges[kRHip].lo, kRanges[kRHip].hi);
    limit("r_knee", lRThigh, lRShin, 0.0, -kRanges[kRKnee].hi, -kRanges[kRKnee].lo);
    landmarks_.pelvis = jPelvis;
    landmarks_.neck = jNeck;
    landmarks_.headTop = jHead;
    landmarks_.shoulders = {jNeck, jNeck};
    landmarks_.elbows = {jLElbow, jRElbow};
    landmarks_.hands = {jLHand, jRHand};
    landmarks_.hips = {jPelvis, jPelvis};
    landmarks_.knees = {jLKnee, jRKnee};
    landmarks_.feet = {jLFoot, jRFoot};
  }

  Planar10Dimensions d_;
  std::array<double, kDof> stepBounds_{};
  glm::dvec3 origin_, up_, forward_, normal_;
  Skeleton skeleton_;
  Landmarks landmarks_;
};

}  // namespace

std::unique_ptr<CharacterModel> makePlanar10(const PlaneFrame& plane, double forwardSign,
                                             const Planar10Dimensions& dimensions) {
  return std::make_unique<Planar10>(plane, forwardSign, dimensions);
}

}  // namespace clamber
