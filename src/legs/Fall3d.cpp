#include "src/legs/Fall3d.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/planner/FreeFall.h"
#include "src/planner/Path.h"

namespace clamber {
namespace {

const int kPelvisY = 1;  // root translation: x 0, y 1, z 2
// A fall that has not stopped this many frames after its touchdown is given up (a guard: the
// crouch takes a few frames) [frames].
const int kMaxLandingFrames = 60;
const double kTouchEarly = 0.02;  // the soles touch when the pelvis is this far above touch's [m]
const double kHipsBack = 0.75;  // landing, the hips go back this much of what the pelvis sinks [1]

}  // namespace

double fallHeight(const FallEnds& ends) { return ends.release[kPelvisY] - ends.touch[kPelvisY]; }

double landingAbsorbDepth(double height) { return std::clamp(0.5 * height, 0.08, 0.25); }

bool buildFall(const CharacterModel& character, const CollisionWorld* world, const FallEnds& ends, double fps,
               const FallSink& accept, Config* crouch) {
  static const bool tracing = std::getenv("CLAMBER_TRACE") != nullptr;
  const auto noReach = [&](const char* what, int k) {
    if (tracing) std::fprintf(stderr, "fall: frame %d, %s cannot reach\n", k, what);
    return false;
  };
  const double height = fallHeight(ends);
  if (!(height > kTouchEarly) || !(fps > 0.0)) return false;
  const double absorb = ends.absorbDepth > 0.0 ? ends.absorbDepth : landingAbsorbDepth(height);
  // The feet touch a little before the pelvis is as low as touch's: a frame just above the
  // ground would have the heels' capsules in it with nothing held.
  const double touchTime = std::sqrt(2.0 * (height - kTouchEarly) / kGravity);
  const double speed = kGravity * touchTime;                             // at touchdown [m/s]
  const double slowing = speed * speed / (2.0 * absorb);       // the knees' deceleration [m/s^2]
  const double stopTime = speed / slowing;                               // after touchdown [s]
  std::vector<int> arms[2];
  Config letGo, previous = ends.release;
  Pose touchPose;
  character.forwardKinematics(ends.touch, touchPose);
  for (int k = 1;; ++k) {
    const double t = k / fps;
    Config q = ends.touch;
    const bool landed = fallenAfter(t) >= height - kTouchEarly;
    if (!landed) {
      // (The joints blend at an even pace: a body that turns as it falls turns at a steady rate.)
      const double timeShare = t / touchTime;
      for (int j = 0; j < character.dof(); ++j)
        q[j] = ends.release[j] + (ends.touch[j] - ends.release[j]) * timeShare;
      q[kPelvisY] = ends.release[kPelvisY] - fallenAfter(t);
      // (A foot that left a rim: levelled as far as the ankle allows, its knee the one nearest
      // the frame before's.)
      if (ends.rearFoot >= 0 && ends.rearFootAt) {
        const Hold aim{ends.rearFootAt(timeShare, glm::dvec3(q[0], q[1], q[2])), glm::dvec3(0.0)};
        if (!character.reachHoldNear(q, ends.rearFoot, aim, nullptr, previous)) return noReach("the rear foot", k);
      }
    } else {
      // The knees bend: the pelvis sinks, the hips going back as in a squat (straight down, the
      // shins would tilt past the ankle's 38 degrees). (The trunk is not leant on: with the
      // arms still overhead a lean swings the hands more than 0.10 m a frame.)
      const double after = std::min(t - touchTime, stopTime);
      const double sunk = speed * after - 0.5 * slowing * after * after;
      q[kPelvisY] = ends.touch[kPelvisY] + kTouchEarly - sunk;
      // (It grows with the square of the share bent: most of it comes as the pelvis slows.)
      const double bent = std::clamp((sunk - kTouchEarly) / absorb, 0.0, 1.0);
      glm::dvec3 forward = touchPose.rootForward;
      forward.y = 0.0;
      if (glm::length(forward) > 1e-6) {
        forward = glm::normalize(forward);
        q[0] -= forward.x * kHipsBack * absorb * bent * bent, q[2] -= forward.z * kHipsBack * absorb * bent * bent;
      }
    }
    // The hands let go in the first free frame; the arms stay as they were then.
    for (int h = 0; h < 2; ++h) {
      const int hand = kLeftHand + h;
      if (!ends.handsOff[std::size_t(h)]) continue;
      if (k == 1) {
        // (The elbow's swivel nearest release's: the arm only bends a little.)
        const Hold off{ends.handHolds[std::size_t(h)] + *ends.handsOff[std::size_t(h)], glm::dvec3(0.0)};
        if (!character.reachHoldNear(q, hand, off, nullptr, ends.release)) return noReach("a hand letting go", k);
        arms[h] = character.limbCoordinates(hand);
        letGo = q;
      } else {
        for (int c : arms[h]) q[c] = letGo[c];
      }
    }
    if (landed)
      for (int f = 0; f < 2; ++f)
        if (!character.reachHoldNear(q, kLeftFoot + f, ends.feet[std::size_t(f)], world, previous))
          return noReach("a landing foot", k);
    if (!accept(q, landed)) return false;
    previous = q;
    if (landed && t - touchTime >= stopTime) {
      if (crouch) *crouch = q;
      return true;
    }
    if (k > kMaxLandingFrames + int(std::ceil(touchTime * fps))) return false;
  }
}

std::vector<MotionFrame> fallFrames(const CharacterModel& character, const ContactKinematics& kin,
                                    const CollisionWorld& world, const FallEnds& ends, double fps,
                                    const Contacts& releaseContacts, const std::array<int, kEffectorCount>& landedHold,
                                    Config& crouch, const char* tracePrefix) {
  static const bool tracing = std::getenv("CLAMBER_TRACE") != nullptr;
  std::vector<MotionFrame> out;
  Pose last;
  character.forwardKinematics(ends.release, last);
  Contacts lastContacts = releaseContacts, landedContacts;
  for (int e = 0; e < kEffectorCount; ++e) landedContacts.grasp[std::size_t(e)] = landedHold[std::size_t(e)];
  const auto accept = [&](const Config& q, bool landed) {
    const Contacts contacts = landed ? landedContacts : Contacts{};
    Pose pose;
    character.forwardKinematics(q, pose);
    const char* refusal = !character.withinLimits(q)                             ? "limits"
                          : !kin.collisionFree(pose, contacts)                    ? "collision"
                          : maxJointDisplacement(last, pose) > kMaxFallFrameMotion ? "jump"
                          : !kin.pathClear(last, lastContacts, pose, contacts)    ? "tunnel"
                                                                                  : nullptr;
    if (refusal && tracing) {
      std::fprintf(stderr, "%s: falling frame %zu refused (%s), %.3f m moved\n", tracePrefix, out.size() + 1, refusal,
                   maxJointDisplacement(last, pose));
      const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
      for (int j = 0; j < pose.size; ++j)
        if (glm::length(pose[j] - last[j]) > 0.05)
          std::fprintf(stderr, "%s:   joint %s moves %.3f m\n", tracePrefix, character.skeleton().joints[std::size_t(j)].name.c_str(),
                       glm::length(pose[j] - last[j]));
      std::vector<Capsule> capsules;
      frameCapsules(character.skeleton(), joints, contacts.list(), capsules);
      for (std::size_t l = 0; l < capsules.size(); ++l)
        if (world.capsuleIntersects(capsules[l]))
          std::fprintf(stderr, "%s:   link %s collides\n", tracePrefix, character.skeleton().links[l].name.c_str());
    }
    if (refusal) return false;
    MotionFrame frame = climbFrame(character, q, landed ? landedHold : std::array<int, kEffectorCount>{-1, -1, -1, -1});
    if (!landed) frame.mode = Mode::Free;
    out.push_back(std::move(frame));
    last = pose, lastContacts = contacts;
    return true;
  };
  if (!buildFall(character, &world, ends, fps, accept, &crouch)) {
    if (tracing) std::fprintf(stderr, "%s: the fall stops after %zu frames\n", tracePrefix, out.size());
    return {};
  }
  return out;
}

}  // namespace clamber
