// `clamber verify` (CONTRACT.md, "What verify checks"). Every check runs over the whole
// motion and reports each violation it finds; the caller gets the worst figures as well,
// so a passing motion still says how close it came.
#include "src/motion/Verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "src/character/SceneCharacter.h"
#include "src/character/Skeleton.h"

namespace clamber {

namespace {

// The checks in CONTRACT order; failure lines are "frame F: CHECK: what".
enum Check { kStructure, kKinematics, kContacts, kCollision, kLimits, kContinuity, kSupport, kEnds, kPlane, kCheckCount };
const char* const kCheckNames[kCheckCount] = {"structure", "kinematics", "contacts", "collision", "limits",
                                              "continuity", "support", "ends", "plane"};

std::string metres(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.4f m", x);
  return buffer;
}

std::string degrees(double radians) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.2f deg", radians * 57.29577951308232);
  return buffer;
}

class Failures {
 public:
  explicit Failures(std::size_t linesPerCheck) : linesPerCheck_(linesPerCheck) {}
  void add(Check check, long frame, const std::string& what) {
    ++counts_[check];
    if (counts_[check] > linesPerCheck_) return;
    const std::string where = frame >= 0 ? "frame " + std::to_string(frame) + ": " : std::string();
    lines_[check].push_back(where + kCheckNames[check] + ": " + what);
  }
  bool any(Check check) const { return counts_[check] > 0; }
  void finish(VerifyResult& result) const {
    result.failures.clear();
    result.failedChecks.clear();
    result.failureCount = 0;
    for (int c = 0; c < kCheckCount; ++c) {
      if (counts_[c] == 0) continue;
      result.failedChecks.push_back(kCheckNames[c]);
      result.failureCount += counts_[c];
      for (const std::string& line : lines_[c]) result.failures.push_back(line);
      if (counts_[c] > lines_[c].size())
        result.failures.push_back(std::string(kCheckNames[c]) + ": " + std::to_string(counts_[c] - lines_[c].size()) +
                                  " more failures not listed");
    }
    result.passed = result.failureCount == 0;
  }

 private:
  std::size_t linesPerCheck_;
  std::size_t counts_[kCheckCount] = {};
  std::vector<std::string> lines_[kCheckCount];
};

// The motion must fit its own skeleton before anything else can be measured.
bool checkStructure(const Motion& motion, Failures& failures) {
  const Skeleton& skeleton = motion.skeleton;
  const int joints = int(skeleton.joints.size());
  bool ok = true;
  auto fail = [&](long frame, const std::string& what) {
    failures.add(kStructure, frame, what);
    ok = false;
  };
  if (joints == 0) fail(-1, "the skeleton has no joints");
  for (const SkeletonLink& link : skeleton.links)
    if (link.from < 0 || link.from >= joints || link.to < 0 || link.to >= joints)
      fail(-1, "link " + link.name + " names a joint that does not exist");
  for (const SkeletonEffector& effector : skeleton.effectors)
    if (effector.joint < 0 || effector.joint >= joints) fail(-1, "effector " + effector.name + " names no joint");
  for (const HingeLimit& limit : skeleton.limits)
    if (limit.parentLink < 0 || limit.childLink < 0 || limit.parentLink >= int(skeleton.links.size()) ||
        limit.childLink >= int(skeleton.links.size()))
      fail(-1, "limit " + limit.name + " names a link that does not exist");
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    if (int(frame.jointsWorld.size()) != joints)
      fail(long(f), std::to_string(frame.jointsWorld.size()) + " joint positions, the skeleton has " +
                        std::to_string(joints));
    for (const glm::dvec3& p : frame.jointsWorld)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        fail(long(f), "a joint position is not finite");
        break;
      }
    for (const Contact& contact : frame.contacts)
      if (contact.effector < 0 || contact.effector >= int(skeleton.effectors.size()) || contact.grasp < 0 ||
          contact.grasp >= int(motion.grasps.size()))
        fail(long(f), "a contact names an unknown effector or grasp");
  }
  return ok;
}

const glm::dvec3& effectorPosition(const Motion& motion, const MotionFrame& frame, int effector) {
  return frame.jointsWorld[std::size_t(motion.skeleton.effectors[std::size_t(effector)].joint)];
}

// Check 1: link lengths against the skeleton's.
void checkKinematics(const Motion& motion, const VerifyOptions& options, Failures& failures, VerifyResult& result) {
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    for (const SkeletonLink& link : motion.skeleton.links) {
      const double length = glm::length(frame.jointsWorld[std::size_t(link.to)] - frame.jointsWorld[std::size_t(link.from)]);
      const double error = std::fabs(length - link.length);
      result.maxLinkLengthError = std::max(result.maxLinkLengthError, error);
      if (error > options.linkLengthTolerance)
        failures.add(kKinematics, long(f), "link " + link.name + " is " + metres(length) + " long, the skeleton says " +
                                               metres(link.length));
    }
  }
}

// Check 2: an effector in contact is at its grasp and does not skate while the contact lasts.
void checkContacts(const Environment& environment, const Motion& motion, const VerifyOptions& options,
                   Failures& failures, VerifyResult& result) {
  const Skeleton& skeleton = motion.skeleton;
  // Per effector: the grasp held in the previous frame (-1: none) and where the hold began.
  std::vector<int> heldGrasp(skeleton.effectors.size(), -1);
  std::vector<glm::dvec3> anchor(skeleton.effectors.size(), glm::dvec3(0.0));
  std::vector<long> firstUse(motion.grasps.size(), -1);
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    std::vector<int> held(skeleton.effectors.size(), -1);
    for (const Contact& contact : frame.contacts) {
      const std::string& name = skeleton.effectors[std::size_t(contact.effector)].name;
      const glm::dvec3& p = effectorPosition(motion, frame, contact.effector);
      const glm::dvec3& target = motion.grasps[std::size_t(contact.grasp)].p;
      const double distance = glm::length(p - target);
      result.maxContactDistance = std::max(result.maxContactDistance, distance);
      if (distance > options.contactTolerance)
        failures.add(kContacts, long(f), name + " is " + metres(distance) + " from grasp " + std::to_string(contact.grasp));
      const std::size_t e = std::size_t(contact.effector);
      if (heldGrasp[e] == contact.grasp) {
        const double drift = glm::length(p - anchor[e]);
        result.maxContactDrift = std::max(result.maxContactDrift, drift);
        if (drift > options.driftTolerance)
          failures.add(kContacts, long(f), name + " has slid " + metres(drift) + " on grasp " +
                                               std::to_string(contact.grasp) + " since the contact began");
      } else {
        anchor[e] = p;
      }
      held[e] = contact.grasp;
      if (firstUse[std::size_t(contact.grasp)] < 0) firstUse[std::size_t(contact.grasp)] = long(f);
    }
    heldGrasp = held;
  }
  // A hold in mid-air is no hold: every grasp used must lie on the environment's surface.
  if (!environment.collision) return;
  const float reach = float(4.0 * options.graspSurfaceTolerance);
  for (std::size_t g = 0; g < motion.grasps.size(); ++g) {
    if (firstUse[g] < 0) continue;
    const double distance = environment.collision->pointDistance(glm::vec3(motion.grasps[g].p), reach);
    if (distance > options.graspSurfaceTolerance)
      failures.add(kContacts, firstUse[g], "grasp " + std::to_string(g) + " lies " +
                                               (distance >= reach ? "more than " + metres(reach) : metres(distance)) +
                                               " from the surface");
  }
}

std::vector<bool> jointsInContact(const Motion& motion, const MotionFrame& frame) {
  std::vector<bool> inContact(motion.skeleton.joints.size(), false);
  for (const Contact& contact : frame.contacts)
    inContact[std::size_t(motion.skeleton.effectors[std::size_t(contact.effector)].joint)] = true;
  return inContact;
}

// Check 3: capsules against the surface (and inside closed solids), and joint paths.
void checkCollision(const Environment& environment, const Motion& motion, const VerifyOptions& options,
                    Failures& failures, VerifyResult& result) {
  if (!environment.collision) {
    failures.add(kCollision, -1, "the environment has no collision world");
    return;
  }
  const CollisionWorld& world = *environment.collision;
  const Skeleton& skeleton = motion.skeleton;
  std::vector<Capsule> capsules;
  std::vector<bool> previousContact;
  // Links share their ends (the neck ends four of a planar body's): each distinct point's
  // insideClosed (three rays) once per frame.
  std::vector<std::pair<glm::vec3, bool>> insideAt;
  auto insideClosed = [&](const glm::vec3& p) {
    for (const auto& [at, inside] : insideAt)
      if (at == p) return inside;
    insideAt.emplace_back(p, world.insideClosed(p));
    return insideAt.back().second;
  };
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    frameCapsules(skeleton, frame.jointsWorld, frame.contacts, capsules);
    insideAt.clear();
    for (std::size_t l = 0; l < capsules.size() && l < skeleton.links.size(); ++l) {
      const Capsule& capsule = capsules[l];
      double penetration = std::max(0.0, -double(world.capsuleClearance(capsule, 0.05f)));
      bool inside = false;
      if (environment.solidsClosed) {
        // The surface distance alone cannot see a link buried wholly inside a solid.
        for (const glm::vec3& end : {capsule.a, capsule.b})
          if (insideClosed(end)) {
            inside = true;
            penetration = std::max(penetration, double(capsule.radius) + double(world.pointDistance(end, 100.0f)));
          }
      }
      result.maxPenetration = std::max(result.maxPenetration, penetration);
      if (inside)
        failures.add(kCollision, long(f), skeleton.links[l].name + " is inside a solid (penetrates by at least " +
                                              metres(penetration) + ")");
      else if (penetration > options.penetrationTolerance)
        failures.add(kCollision, long(f), skeleton.links[l].name + " penetrates by " + metres(penetration));
    }

    // Tunnelling: a joint's straight path between frames must not cross the surface. An
    // effector holding in both frames rests on the surface; one holding in just one frame
    // touches it at that end, so that end is left out by the contact tolerance.
    const std::vector<bool> inContact = jointsInContact(motion, frame);
    if (f > 0) {
      const MotionFrame& previous = motion.frames[f - 1];
      for (std::size_t j = 0; j < frame.jointsWorld.size(); ++j) {
        if (jointPathCrosses(world, previous.jointsWorld[j], frame.jointsWorld[j], previousContact[j], inContact[j],
                             options.contactTolerance))
          failures.add(kCollision, long(f), "joint " + skeleton.joints[j].name + " passes through the surface since frame " +
                                                std::to_string(f - 1));
      }
    }
    previousContact = inContact;
  }
}

// Check 4: hinge limits, from the two links' directions.
void checkLimits(const Motion& motion, Failures& failures) {
  constexpr double kAngleSlack = 1e-6;  // radians: rounding in the written joint positions
  const Skeleton& skeleton = motion.skeleton;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    for (const HingeLimit& limit : skeleton.limits) {
      const SkeletonLink& parent = skeleton.links[std::size_t(limit.parentLink)];
      const SkeletonLink& child = skeleton.links[std::size_t(limit.childLink)];
      const glm::dvec3 a = frame.jointsWorld[std::size_t(parent.to)] - frame.jointsWorld[std::size_t(parent.from)];
      const glm::dvec3 b = frame.jointsWorld[std::size_t(child.to)] - frame.jointsWorld[std::size_t(child.from)];
      const double angle = hingeAngle(limit, a, b);
      if (angle < limit.min - kAngleSlack || angle > limit.max + kAngleSlack)
        failures.add(kLimits, long(f), limit.name + " is at " + degrees(angle) + ", outside [" + degrees(limit.min) +
                                           ", " + degrees(limit.max) + "]");
    }
  }
}

// Checks 1 and 4 through q, for a motion of the scene's own character: forward kinematics of
// frames[].q must reproduce joints_world, and q must lie within the character's coordinate
// ranges (the table its planner and IK obey: for the humanoid's 3-DOF shoulders, hips,
// spine and neck these are limits no hinge angle between link directions can express).
void checkConfiguration(const CharacterModel& character, const Motion& motion, const VerifyOptions& options,
                        Failures& failures, VerifyResult& result) {
  constexpr double kAngleSlack = 1e-6;  // radians: q is written rounded to 1e-9
  const int dof = character.dof();
  const Skeleton& skeleton = motion.skeleton;
  Pose pose;
  Config q;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    if (int(frame.q.size()) != dof) {
      failures.add(kStructure, long(f), "q has " + std::to_string(frame.q.size()) + " values, the character has " +
                                            std::to_string(dof) + " coordinates");
      return;  // q has one length in every frame (motion.json reading checks it)
    }
    q.size = dof;
    for (int j = 0; j < dof; ++j) q[j] = frame.q[std::size_t(j)];
    character.forwardKinematics(q, pose);
    for (std::size_t j = 0; j < frame.jointsWorld.size() && int(j) < pose.size; ++j) {
      const double error = glm::length(pose[int(j)] - frame.jointsWorld[j]);
      result.maxConfigurationError = std::max(result.maxConfigurationError, error);
      if (error > options.configurationTolerance)
        failures.add(kKinematics, long(f), "q places joint " + skeleton.joints[j].name + " " + metres(error) +
                                               " from joints_world");
    }
    for (int j = 0; j < dof; ++j) {
      if (q[j] >= character.lower(j) - kAngleSlack && q[j] <= character.upper(j) + kAngleSlack) continue;
      failures.add(kLimits, long(f), character.coordinateName(j) + " is at " + degrees(q[j]) + ", outside [" +
                                         degrees(character.lower(j)) + ", " + degrees(character.upper(j)) + "]");
    }
  }
}

// Check 5: no joint jumps.
void checkContinuity(const Motion& motion, const VerifyOptions& options, Failures& failures, VerifyResult& result) {
  for (std::size_t f = 1; f < motion.frames.size(); ++f) {
    const MotionFrame& previous = motion.frames[f - 1];
    const MotionFrame& frame = motion.frames[f];
    for (std::size_t j = 0; j < frame.jointsWorld.size(); ++j) {
      const double step = glm::length(frame.jointsWorld[j] - previous.jointsWorld[j]);
      result.maxJointStep = std::max(result.maxJointStep, step);
      if (step > options.maxJointStep)
        failures.add(kContinuity, long(f), "joint " + motion.skeleton.joints[j].name + " moves " + metres(step) +
                                               " since frame " + std::to_string(f - 1));
    }
  }
}

// Check 6: contact modes are supported; "free" is for contact-free motion only.
void checkSupport(const Motion& motion, Failures& failures) {
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    if (frame.mode != Mode::Free && frame.contacts.empty())
      failures.add(kSupport, long(f), std::string("mode ") + modeName(frame.mode) + " with no contact");
    if (frame.mode == Mode::Free && !frame.contacts.empty())
      failures.add(kSupport, long(f), "mode free with " + std::to_string(frame.contacts.size()) + " contacts");
  }
}

// Check 7: starts at the start, ends within the goal tolerance.
void checkEnds(const Scene& scene, const Motion& motion, const VerifyOptions& options, Failures& failures) {
  if (motion.frames.empty()) {
    failures.add(kEnds, -1, "the motion has no frames");
    return;
  }
  const glm::dvec3& first = motion.frames.front().jointsWorld[0];
  const double fromStart = glm::length(first - scene.startRoot);
  if (fromStart > options.startTolerance)
    failures.add(kEnds, 0, "the root is " + metres(fromStart) + " from the scene's start");
  const glm::dvec3& last = motion.frames.back().jointsWorld[0];
  const double fromGoal = glm::length(last - scene.goalRoot);
  if (fromGoal > scene.goalTolerance)
    failures.add(kEnds, long(motion.frames.size() - 1),
                 "the root is " + metres(fromGoal) + " from the goal (tolerance " + metres(scene.goalTolerance) + ")");
}

// Check 8: a 2D motion stays in its plane.
void checkPlane(const Scene& scene, const Motion& motion, const VerifyOptions& options, Failures& failures) {
  if (scene.space != Space::Planar || !scene.plane) return;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    for (std::size_t j = 0; j < frame.jointsWorld.size(); ++j) {
      const double distance = std::fabs(scene.plane->signedDistance(frame.jointsWorld[j]));
      if (distance > options.planeTolerance)
        failures.add(kPlane, long(f), "joint " + motion.skeleton.joints[j].name + " is " + metres(distance) +
                                          " off the plane");
    }
  }
}

}  // namespace

VerifyResult verifyMotion(const Environment& environment, const Motion& motion, const VerifyOptions& options) {
  VerifyResult result;
  Failures failures(options.linesPerCheck);
  std::unique_ptr<CharacterModel> character;
  try {
    character = makeSceneCharacter(environment.scene);
  } catch (const InputError&) {
    // loadScene has refused such a scene already; a hand-built environment may name none.
  }
  if (character && sameJoints(character->skeleton(), motion.skeleton)) {
    const std::string difference = linkDifference(character->skeleton(), motion.skeleton);
    if (!difference.empty()) failures.add(kStructure, -1, difference);
  }
  if (checkStructure(motion, failures) && !failures.any(kStructure)) {
    // q describes joints_world only for the scene's own character; a motion in a skeleton of
    // its own (a hand-made rig) is checked from its joint positions alone.
    result.configurationChecked = character && sameJoints(character->skeleton(), motion.skeleton);
    if (result.configurationChecked) checkConfiguration(*character, motion, options, failures, result);
    checkKinematics(motion, options, failures, result);
    checkContacts(environment, motion, options, failures, result);
    checkCollision(environment, motion, options, failures, result);
    checkLimits(motion, failures);
    checkContinuity(motion, options, failures, result);
    checkSupport(motion, failures);
    checkEnds(environment.scene, motion, options, failures);
    checkPlane(environment.scene, motion, options, failures);
  }
  failures.finish(result);
  return result;
}

std::string verifyResultToJson(const VerifyResult& result, std::size_t frameCount) {
  nlohmann::ordered_json out;
  out["passed"] = result.passed;
  out["frames"] = frameCount;
  out["failed_checks"] = result.failedChecks;
  out["failure_count"] = result.failureCount;
  out["failures"] = result.failures;
  out["max_penetration_m"] = result.maxPenetration;
  out["max_contact_drift_m"] = result.maxContactDrift;
  out["max_contact_distance_m"] = result.maxContactDistance;
  out["max_joint_step_m"] = result.maxJointStep;
  out["max_link_length_error_m"] = result.maxLinkLengthError;
  out["q_checked"] = result.configurationChecked;
  out["max_q_error_m"] = result.maxConfigurationError;
  return out.dump(2);
}

}  // namespace clamber
