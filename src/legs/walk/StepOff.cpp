#include "src/legs/walk/StepOff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>

#include "src/legs/Fall3d.h"
#include "src/legs/LegEnvironment.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/legs/climb/DownClimb.h"
#include "src/planner/Contacts.h"
#include "src/planner/FreeFall.h"
#include "src/planner/Path.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kPi = 3.14159265358979323846;
const double kSample = 0.025;       // the way's ground is sampled this often [m]
const double kWalkableStep = 0.22;  // a rise or drop between samples the walker takes (GuideParams::maxStepRise) [m]
const double kLevel = 0.05;         // the landing's ground level within this [m]
const double kLandingRoom = 0.7;    // ... for this far beyond the edge [m]
const double kLeanOn = 0.2;         // stepping out, the pelvis moves this far on over the rear foot (to
                                    // the edge, from standIn) [m]
const double kLeadOut = 0.22;       // the lead foot over the drop this far out from the edge [m]
const double kFootAbove = 0.08;     // ... and this far above the rim [m]
const double kRearLift = 0.15;      // the rear foot, leaving the rim, lifts this far at most [m]
const double kFootOff = 0.05;       // a foot leaving a hold is this far off it in the first frame [m]
const double kWalkOnOut = 0.25;     // the walk on starts this far beyond the landing [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }
double smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }

// The ground's height under the way's point `at`, probed down from `top` + 0.3 m.
std::optional<double> groundAt(const CollisionWorld& world, const glm::dvec3& at, double top, double depth) {
  return surfaceBelow(world, glm::dvec3(at.x, top + 0.3, at.z), depth + 0.3);
}

Contacts contactsOf(const ClimbKey& key) {
  Contacts c;
  for (int e = 0; e < kEffectorCount; ++e) c.grasp[std::size_t(e)] = key.hold[std::size_t(e)];
  return c;
}

// keyedFrames' frames (up to 9 cm of joint travel apart) with postures put between them so that
// no joint moves more than `frameStep` a frame: the walker's playback speed at the motion's rate.
// Each added posture is the blend of its neighbours with the held limbs put back on their holds
// (holdKey); where that is not clear, the frames stay as they were.
std::vector<MotionFrame> atPlaybackSpeed(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                         const CollisionWorld& world, const ClimbKey& from,
                                         const std::vector<MotionFrame>& frames, double frameStep) {
  std::vector<MotionFrame> out;
  ClimbKey previous = from;
  Pose before;
  character.forwardKinematics(from.q, before);
  for (const MotionFrame& frame : frames) {
    const ClimbKey next = keyOfFrame(character, frame);
    Pose after;
    character.forwardKinematics(next.q, after);
    const int pieces = int(std::ceil(maxJointDisplacement(before, after) / frameStep));
    // Only the limbs held at both ends are held between (a limb taking a hold lands last).
    ClimbKey between;
    for (int e = 0; e < kEffectorCount; ++e)
      between.hold[std::size_t(e)] = previous.hold[std::size_t(e)] == next.hold[std::size_t(e)] ? next.hold[std::size_t(e)] : -1;
    std::vector<MotionFrame> added;
    for (int i = 1; i < pieces; ++i) {
      between.q = previous.q;
      const double t = double(i) / pieces;
      for (int j = 0; j < character.dof(); ++j) between.q[j] = previous.q[j] + (next.q[j] - previous.q[j]) * t;
      if (!holdKey(grasps, character, world, between, &between.q)) {
        added.clear();
        break;
      }
      added.push_back(climbFrame(character, between.q, between.hold));
    }
    out.insert(out.end(), added.begin(), added.end());
    out.push_back(frame);
    previous = next, before = after;
  }
  return out;
}

}  // namespace

std::vector<FoundStepOff> findStepOffsAhead(const Environment& env, const glm::dvec3& from, const glm::dvec3& to,
                                            const StepOffParams& stepOff) {
  const CollisionWorld& world = *env.collision;
  const glm::dvec3 way = horizontal(to - from);
  const double length = glm::length(way);
  const std::optional<double> start = surfaceBelow(world, from, 2.0);
  if (length < 0.3 || !start) return {};
  const glm::dvec3 along = way / length;
  const double deepest = stepOff.maxDepth + 0.3;
  double ground = *start;
  for (double s = kSample; s <= length; s += kSample) {
    const std::optional<double> here = groundAt(world, from + along * s, ground, deepest);
    if (here && std::abs(*here - ground) <= kWalkableStep) {
      ground = *here;
      continue;
    }
    if (here && *here > ground) return {};  // a rise first: not a rim ahead
    // The ground drops between s - kSample and s: the edge, to a millimetre.
    double inside = s - kSample, outside = s;
    while (outside - inside > 0.001) {
      const double mid = 0.5 * (inside + outside);
      const std::optional<double> g = groundAt(world, from + along * mid, ground, deepest);
      (g && std::abs(*g - ground) <= kWalkableStep ? inside : outside) = mid;
    }
    const std::optional<double> landing = groundAt(world, from + along * (inside + 0.1), ground, deepest);
    if (!landing) return {};
    for (double d = 0.15; d <= kLandingRoom; d += 0.05) {
      const std::optional<double> g = groundAt(world, from + along * (inside + d), ground, deepest);
      if (!g || std::abs(*g - *landing) > kLevel) return {};
    }
    const double depth = ground - *landing;
    // (Within a millimetre: the ground is found by bisection, to about a micrometre.)
    if (depth < stepOff.minDepth - 1e-3 || depth > stepOff.maxDepth + 1e-3) return {};
    FoundStepOff found;
    found.edge = from + along * inside;
    found.edge.y = ground;
    found.outward = along;
    found.topGround = ground, found.landingGround = *landing;
    found.along = inside;
    return {found};
  }
  return {};
}

double stepOffFall(const FoundStepOff& found) { return found.topGround - found.landingGround; }

glm::dvec3 stepOffEntry(const FoundStepOff& found, const PlannerParams& params, const StepOffParams& stepOff) {
  glm::dvec3 entry = horizontal(found.edge) - found.outward * stepOff.entryIn;
  entry.y = found.topGround + params.guide.walkPelvisHeight;
  return entry;
}

glm::dvec3 stepOffLanding(const FoundStepOff& found, const PlannerParams& params, const StepOffParams& stepOff) {
  glm::dvec3 landing = horizontal(found.edge) + found.outward * (stepOff.landOut + kWalkOnOut);
  landing.y = found.landingGround + params.guide.walkPelvisHeight;
  return landing;
}

PlanResult planStepOffLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                          const FoundStepOff& found, const Motion* arrived, unsigned long long seed,
                          Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                          const std::string& why, const StepOffParams& stepOff) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  auto fail = [&](const std::string& reason) { return unsolvedLeg(seed, why + reason, started); };
  auto walk = [&](const Environment& leg, const std::string& what, std::string& failure) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, failure);
  };
  const double fall = stepOffFall(found);
  if (fallRate(fall, params.fps, params.fps) != params.fps) {
    char line[120];
    std::snprintf(line, sizeof line, "the fall of %.2f m off the rim needs more than %g fps to fall at g", fall, params.fps);
    return fail(line);
  }
  const double frameStep = params.playbackSpeed / params.fps;
  const glm::dvec3 out = found.outward, right = glm::cross(out, kUp);

  // The walk on the top to the turning place, unless the route stands there already.
  std::string failure;
  PlanResult walkTo;
  if (arrived) {
    walkTo.motion.grasps = arrived->grasps;
    walkTo.motion.frames = {arrived->frames.back()};
  } else {
    const std::unique_ptr<Environment> toEdge = legEnvironment(env, scene.startRoot, stepOffEntry(found, params, stepOff), 0.1);
    std::optional<PlanResult> walked = walk(*toEdge, "the walk to the edge", failure);
    if (!walked) return fail(failure);
    walkTo = std::move(*walked);
  }
  std::vector<GraspPoint> grasps = walkTo.motion.grasps;
  const CollisionWorld& world = *env.collision;
  const ContactKinematics kin(character, env);

  // The landing below, facing over the edge, and the walk on from a step beyond it.
  glm::dvec3 landRoot = horizontal(found.edge) + out * stepOff.landOut;
  landRoot.y = found.landingGround + params.guide.walkPelvisHeight;
  ClimbKey touch;
  if (!standingKey(grasps, character, world, landRoot, out, touch)) return fail("no standing place below the rim");
  const std::unique_ptr<Environment> offScene =
      legEnvironment(env, stepOffLanding(found, params, stepOff), scene.goalRoot, scene.goalTolerance);
  std::optional<PlanResult> walkOff = walk(*offScene, "the walk from below the rim", failure);
  if (!walkOff) return fail(failure);
  absorbGrasps(grasps, walkOff->motion, env.grasps.size());
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (stepping off)");

  // At the edge: standing facing over it, the toes near the edge.
  glm::dvec3 standRoot = horizontal(found.edge) - out * stepOff.standIn;
  standRoot.y = found.topGround + params.guide.walkPelvisHeight;
  ClimbKey stand;
  if (!standingKey(grasps, character, world, standRoot, out, stand)) return fail("no standing place at the edge");
  const std::vector<MotionFrame> toEdge =
      stepRound(grasps, character, world, keyOfFrame(character, walkTo.motion.frames.back()), stand);
  if (toEdge.empty()) return fail("no clear steps into a stand at the edge");

  // The lead foot up and out over the drop, the pelvis leaning on over the rear foot.
  const int lead = seed % 2 == 1 ? kLeftFoot : kRightFoot, rear = lead == kLeftFoot ? kRightFoot : kLeftFoot;
  const glm::dvec3 leadHold = grasps[std::size_t(stand.hold[std::size_t(lead)])].p;
  const glm::dvec3 rearHold = grasps[std::size_t(stand.hold[std::size_t(rear)])].p;
  ClimbKey lift = stand;
  lift.hold[std::size_t(lead)] = -1;
  if (!character.reachHoldNear(lift.q, lead, Hold{leadHold + kUp * 0.1 + out * 0.1, kUp}, &world, stand.q) ||
      !holdKey(grasps, character, world, lift, &stand.q))
    return fail("the lead foot cannot lift at the edge");
  ClimbKey over = lift;
  for (int j : {0, 2}) over.q[j] += out[j] * kLeanOn;
  const glm::dvec3 leadOver = found.edge + out * kLeadOut + right * glm::dot(leadHold - found.edge, right) + kUp * kFootAbove;
  if (!character.reachHoldNear(over.q, lead, Hold{leadOver, kUp}, &world, lift.q) ||
      !holdKey(grasps, character, world, over, &lift.q))
    return fail("the lead foot cannot reach out over the edge");
  std::vector<MotionFrame> stepOut = keyedFrames(grasps, character, world, stand, lift);
  const std::vector<MotionFrame> reachOut = keyedFrames(grasps, character, world, lift, over);
  if (stepOut.empty() || reachOut.empty()) return fail("no clear step out over the edge");
  stepOut.insert(stepOut.end(), reachOut.begin(), reachOut.end());

  // The fall (Fall3d.h): the rear foot up over the edge, then carried down under its hip as
  // the body falls onto the landing's footholds.
  FallEnds ends;
  ends.release = over.q, ends.touch = touch.q;
  for (int f = 0; f < 2; ++f) {
    const GraspPoint& g = grasps[std::size_t(touch.hold[std::size_t(kLeftFoot + f)])];
    ends.feet[std::size_t(f)] = Hold{g.p, g.n};
  }
  // (Carried with the pelvis: from behind it on the rim to under it on the landing, lifted by
  // the knee's bend on the way, at once by a foot's radius and a centimetre, as the 2D
  // step-off's rear foot, then up to kRearLift half-way, clear of the edge.)
  const glm::dvec3 releasePelvis(over.q[0], over.q[1], over.q[2]), touchPelvis(touch.q[0], touch.q[1], touch.q[2]);
  const glm::dvec3 fromPelvis = rearHold - releasePelvis;
  const glm::dvec3 toPelvis = ends.feet[std::size_t(rear - kLeftFoot)].point - touchPelvis;
  ends.rearFoot = rear;
  ends.rearFootAt = [&](double share, const glm::dvec3& pelvis) {
    const double bend = kRearLift * std::sin(kPi * share);
    const double lift = share < 0.5 ? std::max(kFootOff, bend) : bend;
    return pelvis + glm::mix(fromPelvis, toPelvis, smoothstep(share)) + kUp * lift;
  };
  ClimbKey crouch;
  crouch.hold = touch.hold;
  const std::vector<MotionFrame> falling =
      fallFrames(character, kin, world, ends, params.fps, contactsOf(over), touch.hold, crouch.q, "step-off");
  if (falling.empty()) return fail("the fall off the rim is blocked");
  const std::vector<MotionFrame> standUp = keyedFrames(grasps, character, world, crouch, touch);
  if (standUp.empty()) return fail("standing up after the landing is blocked");
  const std::vector<MotionFrame> turnBelow =
      stepRound(grasps, character, world, touch, keyOfFrame(character, walkOff->motion.frames.front()));
  if (turnBelow.empty()) return fail("no clear steps below the rim towards the goal");
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (stepping off)");

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), grasps, {}};
  Motion& motion = result.motion;
  motion.frames = walkTo.motion.frames;
  // The keyed parts at the walker's speed; the fall's frames as they are (gravity's timing).
  const ClimbKey walked = keyOfFrame(character, walkTo.motion.frames.back());
  for (const auto& [from, part] : {std::pair<const ClimbKey*, const std::vector<MotionFrame>*>{&walked, &toEdge},
                                   {&stand, &stepOut}}) {
    const std::vector<MotionFrame> even = atPlaybackSpeed(grasps, character, world, *from, *part, frameStep);
    motion.frames.insert(motion.frames.end(), even.begin(), even.end());
  }
  motion.frames.insert(motion.frames.end(), falling.begin(), falling.end());
  for (const auto& [from, part] : {std::pair<const ClimbKey*, const std::vector<MotionFrame>*>{&crouch, &standUp},
                                   {&touch, &turnBelow}}) {
    const std::vector<MotionFrame> even = atPlaybackSpeed(grasps, character, world, *from, *part, frameStep);
    motion.frames.insert(motion.frames.end(), even.begin(), even.end());
  }
  motion.frames.insert(motion.frames.end(), walkOff->motion.frames.begin() + 1, walkOff->motion.frames.end());
  if (progress) {
    char line[160];
    std::snprintf(line, sizeof line, "step off: a rim of %.2f m, %zu frames falling at %g fps, the %s foot leading",
                  fall, falling.size(), params.fps, lead == kLeftFoot ? "left" : "right");
    progress(line);
  }
  finishLegReport(result, scene, seed, why + "the walk from below the rim ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
