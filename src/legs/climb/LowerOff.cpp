#include "src/legs/climb/LowerOff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <functional>
#include <initializer_list>
#include <optional>

#include <glm/geometric.hpp>

#include "src/legs/Fall3d.h"
#include "src/legs/LegEnvironment.h"
#include "src/character/Skeleton.h"
#include "src/legs/climb/DownClimb.h"
#include "src/planner/Contacts.h"
#include "src/planner/FreeFall.h"
#include "src/planner/Path.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kHangOut = 0.3;       // the hang's ground is looked for this far out from the rim [m]
const double kLetGoOut = 0.06;     // letting go, the body moves this far off the face (the hands
                                   // off the rim's corner by more than a forearm's radius) [m]
const double kPushOff = 0.25;      // ... and drifts this much further off it as it falls (the
                                   // arms then come down clear of the face) [m]
const double kLetGoDown = 0.05;    // ... and this far down in the first free frame [m]
const double kFootClear = 0.05;    // the hanging soles at least this far above the ground [m]
const double kMinFall = 0.12;      // the pelvis falls at least this far (below: no drop) [m]
const double kWalkOffOut = 0.6;    // the walk on below starts this far out from the rim [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

bool tracing() { return std::getenv("CLAMBER_TRACE") != nullptr; }

bool traceFailure(const char* what) {
  if (tracing()) std::fprintf(stderr, "lower-off: %s\n", what);
  return false;
}

// The standing character's shoulder height above its soles and an arm's length: a full hang's
// feet lie about their sum below the hands.
struct HangReach {
  double shoulders = 0.0, arm = 0.0;
};
HangReach hangReach(const CharacterModel& character) {
  const Config q = character.standingPose(glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0));
  Pose pose;
  character.forwardKinematics(q, pose);
  const Landmarks& marks = character.landmarks();
  const double sole = std::min(pose[marks.feet[0]].y, pose[marks.feet[1]].y);
  return HangReach{pose[marks.shoulders[0]].y - sole, character.limbLength(kLeftHand)};
}

// The rim hold nearest `target` at the edge's height with the edge's facing, within 0.35 m.
int rimHold(const std::vector<GraspPoint>& grasps, const FoundWall& found, const glm::dvec3& target, int not1) {
  int best = -1;
  double nearest = 0.35;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const GraspPoint& g = grasps[i];
    if (int(i) == not1 || g.type == GraspType::Load || std::abs(g.p.y - found.edge.y) > 0.03) continue;
    const glm::dvec3 across = horizontal(g.n);
    if (glm::length(across) < 0.3 || glm::dot(glm::normalize(across), found.wall.outward) < 0.9) continue;
    const double d = glm::length(g.p - target);
    if (d < nearest) nearest = d, best = int(i);
  }
  return best;
}

// A hand or foot hold on the face below the rim (the face is DownClimb's then).
bool faceHasHolds(const std::vector<GraspPoint>& grasps, const FoundWall& found, double ground, double lateral) {
  const glm::dvec3 right = glm::cross(-found.wall.outward, kUp);
  for (const GraspPoint& g : grasps) {
    if (g.type == GraspType::Load || g.p.y < ground + 0.1 || g.p.y > found.edge.y - 0.1) continue;
    const glm::dvec3 across = horizontal(g.n);
    if (glm::length(across) < 0.3 || glm::dot(glm::normalize(across), found.wall.outward) < 0.5) continue;
    const glm::dvec3 offset = horizontal(g.p - found.edge);
    const double out = glm::dot(offset, found.wall.outward);
    if (out > -0.05 && out < 0.3 && std::abs(glm::dot(offset, right)) <= lateral) return true;
  }
  return false;
}

glm::dvec3 handsMiddle(const Environment& env, const FoundLowerOff& found) {
  return 0.5 * (env.grasps[std::size_t(found.hands[0])].p + env.grasps[std::size_t(found.hands[1])].p);
}

// The postures of the lower-off below the rim, for one ledge.
class Hang {
 public:
  Hang(std::vector<GraspPoint>& grasps, const CharacterModel& character, const Environment& env,
       const FoundLowerOff& found, double fps)
      : grasps_(grasps), character_(character), world_(*env.collision), wall_(found.wall.wall),
        found_(found), fps_(fps), kin_(character, env) {
    hands_ = 0.5 * (grasps[std::size_t(found.hands[0])].p + grasps[std::size_t(found.hands[1])].p);
  }

  // Standing at `pelvis` facing `facing`, each sole on a foothold (appended to the grasps) on
  // the ground under it, the hands free.
  bool standing(const glm::dvec3& pelvis, const glm::dvec3& facing, ClimbKey& key) const {
    return standingKey(grasps_, character_, world_, pelvis, facing, key);
  }

  // Hangs the top-out may start from (`count` at most, the likeliest first): both hands on
  // the rim, the climbing body below them off the face, the feet hanging free below the hips
  // and out from the face.
  std::vector<ClimbKey> topOutHangs(std::size_t count, const std::vector<double>& downs = {0.90, 0.80, 1.00}) const {
    std::vector<ClimbKey> hangs;
    ClimbKey key;
    key.hold = {-1, -1, found_.hands[0], found_.hands[1]};
    for (double out : {0.40, 0.30, 0.50})
      for (double down : downs) {
        if (hangs.size() >= count) return hangs;
        key.q = climbingBody(character_, wall_, hands_ - kUp * down + wall_.outward * out);
        bool placed = false;
        for (double feetOut : {0.3, 0.15, 0.45})
          for (double feetDown : {0.8, 0.7})
            if (!placed) placed = feetFree(key, feetDown, feetOut) && settle(key);
        if (placed) hangs.push_back(key);
      }
    return hangs;
  }

  // The full hang: the pelvis as low below the hands as the arms reach and the ground allows
  // (the soles kFootClear above it, the pelvis kMinFall above `landingPelvis`, the landing's:
  // a shorter fall would put the straight legs into the ground before the knees bend), off
  // the face, the legs straight down.
  bool fullHang(double landingPelvis, ClimbKey& key) const {
    key.hold = {-1, -1, found_.hands[0], found_.hands[1]};
    const double lowest = found_.landingGround + kFootClear;
    for (double down = 1.2; down > 0.55; down -= 0.025)
      for (double out : {0.22, 0.26, 0.30, 0.18}) {
        key.q = climbingBody(character_, wall_, hands_ - kUp * down + wall_.outward * out);
        if (key.q[1] < landingPelvis + kMinFall || !feetFree(key, 0.9, 0.02) || !settle(key)) continue;
        Pose pose;
        character_.forwardKinematics(key.q, pose);
        if (std::min(kin_.effectorPosition(pose, kLeftFoot).y, kin_.effectorPosition(pose, kRightFoot).y) < lowest)
          continue;
        return true;
      }
    return traceFailure("no full hang below the rim");
  }

  // The fall from `hang` (hands on the rim) onto `touch` (feet on the ground, no hand), at g
  // (Fall3d.h): the hands let go off the rim's corner and out, the body falls from rest at the
  // motion's rate, drifting off the face, and lands on touch's footholds, the knees absorbing
  // it down to `crouch`, the last frame. Empty when the fall is longer than `maxDrop`, needs
  // a higher rate than the motion's, or a frame is not clear.
  std::vector<MotionFrame> drop(const ClimbKey& hang, const ClimbKey& touch, double maxDrop, ClimbKey& crouch,
                                std::string& failure) const {
    const double fall = hang.q[1] - touch.q[1];
    char line[128];
    if (fall > maxDrop) {
      std::snprintf(line, sizeof line, "the drop from the hang would be %.2f m (at most %g m)", fall, maxDrop);
      return failure = line, std::vector<MotionFrame>{};
    }
    if (fall < kLetGoDown) return failure = "no room below the hang to drop", std::vector<MotionFrame>{};
    if (fallRate(fall, fps_, fps_) != fps_) {
      std::snprintf(line, sizeof line, "the drop of %.2f m from the hang needs more than %g fps to fall at g", fall, fps_);
      return failure = line, std::vector<MotionFrame>{};
    }
    FallEnds ends;
    ends.release = hang.q, ends.touch = touch.q;
    for (int f = 0; f < 2; ++f) {
      const GraspPoint& g = grasps_[std::size_t(touch.hold[std::size_t(kLeftFoot + f)])];
      ends.feet[std::size_t(f)] = Hold{g.p, g.n};
    }
    for (int h = 0; h < 2; ++h) {
      ends.handHolds[std::size_t(h)] = grasps_[std::size_t(hang.hold[std::size_t(kLeftHand + h)])].p;
      ends.handsOff[std::size_t(h)] = wall_.outward * kLetGoOut - kUp * kLetGoDown;
    }
    crouch.hold = touch.hold;
    std::vector<MotionFrame> out =
        fallFrames(character_, kin_, world_, ends, fps_, contactsOf(hang), touch.hold, crouch.q, "lower-off");
    if (out.empty()) failure = "the drop from the hang is blocked";
    return out;
  }

 private:
  Contacts contactsOf(const ClimbKey& key) const {
    Contacts c;
    for (int e = 0; e < kEffectorCount; ++e) c.grasp[std::size_t(e)] = key.hold[std::size_t(e)];
    return c;
  }

  // Free feet in the air `down` below their hips and `out` from the face.
  bool feetFree(ClimbKey& key, double down, double out) const {
    Pose pose;
    character_.forwardKinematics(key.q, pose);
    for (int foot : {kLeftFoot, kRightFoot}) {
      const glm::dvec3 hip = pose[character_.limbRootJoint(foot)];
      const Config near = key.q;
      if (!character_.reachHoldNear(key.q, foot, Hold{hip - kUp * down + wall_.outward * out, glm::dvec3(0.0)},
                                    &world_, near))
        return false;
    }
    return true;
  }

  bool settle(ClimbKey& key) const { return settleKey(grasps_, character_, world_, key); }

  std::vector<GraspPoint>& grasps_;
  const CharacterModel& character_;
  const CollisionWorld& world_;
  const ClimbWall wall_;
  const FoundLowerOff& found_;
  const double fps_;
  const ContactKinematics kin_;
  glm::dvec3 hands_{0.0};
};

}  // namespace

std::vector<FoundLowerOff> findLowerOffsAhead(const Environment& env, const CharacterModel& character,
                                              const glm::dvec3& from, const glm::dvec3& to,
                                              const LowerOffParams& lower) {
  const HangReach reach = hangReach(character);
  std::vector<FoundLowerOff> out;
  for (const FoundWall& wall : findDownClimbsAhead(env, from, to)) {
    const std::optional<double> ground =
        surfaceBelow(*env.collision, wall.edge + wall.wall.outward * kHangOut - kUp * 0.05, 6.0);
    if (!ground) continue;
    const double depth = wall.topGround - *ground;
    // Shallower than minDepth (and at it, within a millimetre): a step-off (StepOff.h); deeper:
    // the fall from a full hang would be longer than maxDrop.
    if (depth <= lower.minDepth + 1e-3 || depth > reach.shoulders + reach.arm + lower.maxDrop) continue;
    if (faceHasHolds(env.grasps, wall, *ground, lower.faceHoldLateral)) continue;
    const glm::dvec3 right = glm::cross(-wall.wall.outward, kUp);
    FoundLowerOff found;
    found.wall = wall;
    found.hands[0] = rimHold(env.grasps, wall, wall.edge - right * (0.5 * lower.handGap), -1);
    found.hands[1] = rimHold(env.grasps, wall, wall.edge + right * (0.5 * lower.handGap), found.hands[0]);
    if (found.hands[0] < 0 || found.hands[1] < 0) continue;
    const glm::dvec3 gap = env.grasps[std::size_t(found.hands[1])].p - env.grasps[std::size_t(found.hands[0])].p;
    if (glm::dot(gap, right) < 0.12) continue;  // the left hand left of the right, apart
    found.landingGround = *ground;
    found.lowersToStand = depth < reach.shoulders + 0.25;
    found.along = std::hypot(wall.edge.x - from.x, wall.edge.z - from.z);
    out.push_back(found);
  }
  return out;
}

glm::dvec3 lowerOffEntry(const Environment& env, const FoundLowerOff& found, const PlannerParams& params,
                         const LowerOffParams& lower) {
  glm::dvec3 entry = horizontal(handsMiddle(env, found)) - found.wall.wall.outward * lower.entryIn;
  entry.y = found.wall.topGround + params.guide.walkPelvisHeight;
  return entry;
}

glm::dvec3 lowerOffLanding(const Environment& env, const FoundLowerOff& found, const PlannerParams& params) {
  glm::dvec3 landing = horizontal(handsMiddle(env, found)) + found.wall.wall.outward * kWalkOffOut;
  landing.y = found.landingGround + params.guide.walkPelvisHeight;
  return landing;
}

namespace {

// A lower-off's frames in order: the walk to the edge, the steps round at the top (they end in
// the stand, the top-out's last frame), the top-out played backwards down to the hang (its
// first frame, given as `hang`), the parts below the rim, then the walk on without its first
// frame (the last part's).
std::vector<MotionFrame> overTheRim(const Motion& walkTo, const std::vector<MotionFrame>& turnAtTop,
                                    const std::vector<MotionFrame>& topOut, const MotionFrame& hang,
                                    std::initializer_list<std::reference_wrapper<const std::vector<MotionFrame>>> below,
                                    const Motion& walkOff) {
  std::vector<MotionFrame> frames = walkTo.frames;
  frames.insert(frames.end(), turnAtTop.begin(), turnAtTop.end());
  for (std::size_t i = topOut.size() - 1; i-- > 0;) frames.push_back(topOut[i]);
  frames.push_back(hang);
  for (const std::vector<MotionFrame>& part : below) frames.insert(frames.end(), part.begin(), part.end());
  frames.insert(frames.end(), walkOff.frames.begin() + 1, walkOff.frames.end());
  return frames;
}

// A rim of 1.0-1.67 m (FoundLowerOff::lowersToStand): the top-out played backwards from a low
// hang (the hands on the rim, the feet free just above the ground below), then the feet down
// onto the ground under the hips, the hands off the rim and the arms down out to the sides, the
// steps round and the walk on. No fall. `walkTo` ends standing at the turning place on the top;
// `grasps` is the one `hang` appends to.
PlanResult lowerToStand(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                        const FoundLowerOff& found, const LowerOffParams& lower, PlanResult walkTo,
                        std::vector<GraspPoint>& grasps, const Hang& hang, unsigned long long seed,
                        Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                        const std::string& why, Clock::time_point started) {
  const Scene& scene = env.scene;
  const ClimbWall& wall = found.wall.wall;
  const CollisionWorld& world = *env.collision;
  auto fail = [&](const std::string& reason) { return unsolvedLeg(seed, why + reason, started); };
  const glm::dvec3 hands = handsMiddle(env, found);
  std::string failure;
  glm::dvec3 walkOffRoot = horizontal(hands) + wall.outward * kWalkOffOut;
  walkOffRoot.y = found.landingGround + params.guide.walkPelvisHeight;
  const std::unique_ptr<Environment> offScene = legEnvironment(env, walkOffRoot, scene.goalRoot, scene.goalTolerance);
  std::optional<PlanResult> walkOff =
      walkStretch(*offScene, character, params, seed, searchEnd, finishEnd, progress, "the walk from the foot of the ledge", failure);
  if (!walkOff) return fail(failure);
  absorbGrasps(grasps, walkOff->motion, env.grasps.size());

  glm::dvec3 standRoot = horizontal(hands) - wall.outward * lower.standIn;
  standRoot.y = found.wall.topGround + params.guide.walkPelvisHeight;
  ClimbKey stand;
  if (!standingKey(grasps, character, world, standRoot, -wall.outward, stand))
    return fail("no standing place on the top with the back to the drop");
  const std::vector<MotionFrame> turnAtTop =
      stepRound(grasps, character, world, keyOfFrame(character, walkTo.motion.frames.back()), stand);
  if (turnAtTop.empty()) return fail("no clear steps round at the edge, the back to the drop");
  // The low hangs: the pelvis as far below the hands as leaves the hanging feet (0.7-0.8 m
  // below the hips) just above the ground.
  const double rim = found.wall.topGround - found.landingGround;
  std::vector<double> downs;
  for (double down = rim - 0.95; down <= rim - 0.7 + 1e-9; down += 0.05) downs.push_back(down);
  ClimbKey low;
  std::vector<MotionFrame> topOut;
  for (const ClimbKey& tried : hang.topOutHangs(9, downs)) {
    topOut = topOutFrames(grasps, character, world, wall, tried, stand, searchEnd);
    low = tried;
    if (!topOut.empty()) break;
  }
  if (topOut.empty()) return fail("no clear way from the top over the rim to a low hang (the top-out reversed)");
  // The feet onto the ground under the hips, the hands still on the rim; then the hands off.
  ClimbKey below;
  if (!standingKey(grasps, character, world, glm::dvec3(low.q[0], walkOffRoot.y, low.q[2]), -wall.outward, below))
    return fail("no standing place below the rim");
  ClimbKey belowHolding = below;
  belowHolding.hold[kLeftHand] = found.hands[0], belowHolding.hold[kRightHand] = found.hands[1];
  if (!holdKey(grasps, character, world, belowHolding, &low.q)) return fail("standing below, the hands do not reach the rim");
  // (One foot at a time: each goes straight down onto its foothold.)
  ClimbKey oneFoot = belowHolding;
  oneFoot.hold[kRightFoot] = -1;
  {
    Pose lowPose;
    character.forwardKinematics(low.q, lowPose);
    const glm::dvec3 hanging = lowPose[character.skeleton().effectors[std::size_t(kRightFoot)].joint];
    if (!character.reachHoldNear(oneFoot.q, kRightFoot, Hold{hanging, glm::dvec3(0.0)}, &world, low.q) ||
        !holdKey(grasps, character, world, oneFoot, &oneFoot.q))
      return fail("from the low hang a foot does not reach the ground");
  }
  // The hands off the rim out from the face first (a hand's clearance), then down.
  ClimbKey handsOff = belowHolding;
  handsOff.hold[kLeftHand] = handsOff.hold[kRightHand] = -1;
  for (int h = 0; h < 2; ++h) {
    const glm::dvec3 rimHold = grasps[std::size_t(found.hands[std::size_t(h)])].p;
    if (!character.reachHoldNear(handsOff.q, kLeftHand + h, Hold{rimHold + wall.outward * 0.1 + kUp * 0.05, glm::dvec3(0.0)},
                                 &world, belowHolding.q))
      return fail("standing below, the hands cannot leave the rim");
  }
  // (Down in front the hands would sweep the face: out to the sides, as the lower-off's arms.)
  const ClimbKey armsHigh = armsAside(character, below, true), armsOut = armsAside(character, below, false);
  std::size_t unreached = 0;
  const std::optional<std::vector<MotionFrame>> lowered =
      keyedChain(grasps, character, world, {low, oneFoot, belowHolding, handsOff, armsHigh, armsOut, below}, {}, &unreached);
  if (!lowered)
    return fail(unreached <= 2   ? "no clear way from the low hang onto the feet"
                : unreached == 3 ? "the hands cannot leave the rim below it"
                                 : "the arms cannot come down after lowering");
  const std::vector<MotionFrame>& down = *lowered;
  const std::vector<MotionFrame> turnBelow =
      stepRound(grasps, character, world, below, keyOfFrame(character, walkOff->motion.frames.front()));
  if (turnBelow.empty()) return fail("no clear steps round below the ledge, towards the goal");
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (lowering off)");

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), std::move(grasps), {}};
  Motion& motion = result.motion;
  motion.frames = overTheRim(walkTo.motion, turnAtTop, topOut, climbFrame(character, low.q, low.hold),
                             {std::cref(down), std::cref(turnBelow)}, walkOff->motion);
  if (progress) {
    char line[160];
    std::snprintf(line, sizeof line, "lower to stand: a rim of %.2f m, %zu frames over it (the top-out reversed), %zu onto the feet",
                  rim, topOut.size(), down.size());
    progress(line);
  }
  finishLegReport(result, scene, seed, why + "the walk from the foot of the ledge ended outside the goal tolerance", started);
  return result;
}

}  // namespace

PlanResult planLowerOffLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                           const FoundLowerOff& found, const Motion* arrived, unsigned long long seed,
                           Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why, const LowerOffParams& lower) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  const ClimbWall& wall = found.wall.wall;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto fail = [&](const std::string& reason) { return unsolvedLeg(seed, why + reason, started); };
  auto walk = [&](const Environment& leg, const std::string& what, std::string& failure) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, failure);
  };

  // The walk on the top to the turning place, unless the route stands there already.
  std::string failure;
  PlanResult walkTo;
  if (arrived) {
    walkTo.motion.grasps = arrived->grasps;
    walkTo.motion.frames = {arrived->frames.back()};
  } else {
    const std::unique_ptr<Environment> toEdge = legEnvironment(env, scene.startRoot, lowerOffEntry(env, found, params, lower), 0.1);
    std::optional<PlanResult> walked = walk(*toEdge, "the walk to the edge", failure);
    if (!walked) return fail(failure);
    walkTo = std::move(*walked);
  }
  std::vector<GraspPoint> grasps = walkTo.motion.grasps;
  Hang hang(grasps, character, env, found, params.fps);
  const glm::dvec3 hands = handsMiddle(env, found);

  if (found.lowersToStand)
    return lowerToStand(env, character, params, found, lower, std::move(walkTo), grasps, hang, seed, searchEnd,
                        finishEnd, progress, why, started);
  // Below the rim: the full hang and the landing facing the wall.
  ClimbKey fullHang;
  if (!hang.fullHang(found.landingGround + params.guide.walkPelvisHeight, fullHang)) return fail("no full hang below the rim clear of the face");
  glm::dvec3 landRoot(fullHang.q[0], found.landingGround + params.guide.walkPelvisHeight, fullHang.q[2]);
  landRoot += wall.outward * (kLetGoOut + kPushOff);
  ClimbKey landing, touch;
  if (!hang.standing(landRoot, -wall.outward, landing)) return fail("no standing place on the ground below the hang");
  // Touching down the body is as it hung (the arms still up), the feet on the landing's
  // footholds: the fall moves it rigidly, and the arms come down after.
  touch.q = fullHang.q, touch.hold = landing.hold;
  touch.q[0] = landing.q[0], touch.q[1] = landing.q[1], touch.q[2] = landing.q[2];
  if (!holdKey(grasps, character, *env.collision, touch, &touch.q)) return fail("no landing on both feet below the hang");

  // The walk off from the landing to the goal, planned before the frames that end in its first.
  // (It starts a step further out: the walker wants room round a standing body.)
  glm::dvec3 walkOffRoot = horizontal(hands) + wall.outward * kWalkOffOut;
  walkOffRoot.y = landRoot.y;
  const std::unique_ptr<Environment> offScene = legEnvironment(env, walkOffRoot, scene.goalRoot, scene.goalTolerance);
  std::optional<PlanResult> walkOff = walk(*offScene, "the walk from the foot of the ledge", failure);
  if (!walkOff) return fail(failure);
  absorbGrasps(grasps, walkOff->motion, env.grasps.size());
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (lowering off)");

  // On the top: the back to the drop, standing where a top-out ends.
  glm::dvec3 standRoot = horizontal(hands) - wall.outward * lower.standIn;
  standRoot.y = found.wall.topGround + params.guide.walkPelvisHeight;
  ClimbKey stand;
  if (!hang.standing(standRoot, -wall.outward, stand)) return fail("no standing place on the top with the back to the drop");
  const CollisionWorld& world = *env.collision;
  const std::vector<MotionFrame> turnAtTop =
      stepRound(grasps, character, world, keyOfFrame(character, walkTo.motion.frames.back()), stand);
  if (turnAtTop.empty()) return fail("no clear steps round at the edge, the back to the drop");
  // The top-out from the first hang below the rim that has one.
  const std::vector<ClimbKey> hangs = hang.topOutHangs(6);
  if (hangs.empty()) return fail("no hang below the rim with both hands on it");
  ClimbKey topOutHang;
  std::vector<MotionFrame> topOut;
  for (const ClimbKey& tried : hangs) {
    topOutHang = tried;
    topOut = topOutFrames(grasps, character, world, wall, tried, stand, searchEnd);
    if (!topOut.empty()) break;
  }
  if (topOut.empty()) return fail("no clear way from the top over the rim to a hang (the top-out reversed)");
  const std::vector<MotionFrame> lowering = keyedFrames(grasps, character, world, topOutHang, fullHang);
  if (lowering.empty()) return fail("no clear way down the hands into a full hang");
  ClimbKey crouch;
  const std::vector<MotionFrame> falling = hang.drop(fullHang, touch, lower.maxDrop, crouch, failure);
  if (falling.empty()) return fail(failure);
  // Up from the landing's crouch, then the arms down out to the sides (in front they would
  // sweep the face), as a climb's lead-in raises them.
  const ClimbKey armsHigh = armsAside(character, touch, true), armsOut = armsAside(character, touch, false);
  const std::optional<std::vector<MotionFrame>> armsDown =
      keyedChain(grasps, character, world, {crouch, touch, armsHigh, armsOut, landing});
  if (!armsDown) return fail("the arms cannot come down after the drop");
  const std::vector<MotionFrame> turnBelow =
      stepRound(grasps, character, world, landing, keyOfFrame(character, walkOff->motion.frames.front()));
  if (turnBelow.empty()) return fail("no clear steps round below the ledge, towards the goal");
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (lowering off)");

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), std::move(grasps), {}};
  Motion& motion = result.motion;
  motion.frames = overTheRim(walkTo.motion, turnAtTop, topOut, climbFrame(character, topOutHang.q, topOutHang.hold),
                             {std::cref(lowering), std::cref(falling), std::cref(*armsDown), std::cref(turnBelow)},
                             walkOff->motion);
  char line[160];
  std::snprintf(line, sizeof line, "lower off: %zu frames over the rim (the top-out reversed), %zu lowering, %zu falling %.2f m",
                topOut.size(), lowering.size(), falling.size(), fullHang.q[1] - touch.q[1]);
  say(line);
  finishLegReport(result, scene, seed, why + "the walk from the foot of the ledge ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
