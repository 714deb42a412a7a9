#include "src/legs/climb/Traverse.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "src/legs/climb/ClimbRoute.h"
#include "src/legs/climb/DownClimb.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kSample = 0.1;        // the way is sampled for ground this often  [m]
const double kGapDrop = 0.5;       // no ground within this below the way's is a gap  [m]
const double kMinGap = 0.5;        // a gap this long at least  [m]
const double kBeforeGap = 0.35;    // standing places this far before and after it  [m]
const double kOffFace = 0.58;      // and this far out from the holds (0.8 m from the face)  [m]
const double kHoldSpacing = 0.5;   // a hand hold at least this often across the gap  [m]
const double kHoldLateral = 1.2;   // hand holds at most this far from the way  [m]
const double kGoalHandHeight = 1.5, kGoalRadius = 0.6;  // the hands' goal above the far place  [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

// A foothold on the ground under `p` (appended to `grasps`), or -1 when there is none within 1.5 m.
int footholdUnder(std::vector<GraspPoint>& grasps, const CollisionWorld& world, const glm::dvec3& p) {
  const std::optional<double> ground = surfaceBelow(world, p + kUp * 0.5, 1.5);
  if (!ground) return -1;
  GraspPoint g;
  g.p = glm::dvec3(p.x, *ground, p.z);
  grasps.push_back(g);
  return int(grasps.size()) - 1;
}

}  // namespace

std::optional<FoundTraverse> findTraverseAhead(const Environment& env, const glm::dvec3& from, const glm::dvec3& to,
                                               const PlannerParams& params) {
  const CollisionWorld& world = *env.collision;
  glm::dvec3 forward = horizontal(to - from);
  const double reach = glm::length(forward);
  if (reach < 1e-6) return std::nullopt;
  forward /= reach;
  const std::optional<double> ground = surfaceBelow(world, from, 3.0);
  if (!ground) return std::nullopt;
  // The gap: the first run of samples along the way with no ground near the way's height.
  auto groundAt = [&](double along) {
    const glm::dvec3 p = horizontal(from) + forward * along + kUp * (*ground + 0.5);
    const std::optional<double> below = surfaceBelow(world, p, 0.5 + kGapDrop);
    return below && std::abs(*below - *ground) <= 0.1;
  };
  double gapStart = -1.0, gapEnd = -1.0;
  for (double along = kSample; along < reach; along += kSample) {
    const bool solid = groundAt(along);
    if (gapStart < 0.0 && !solid) gapStart = along;
    if (gapStart >= 0.0 && solid) {
      gapEnd = along;
      break;
    }
  }
  if (gapStart < 0.0 || gapEnd < 0.0 || gapEnd - gapStart < kMinGap) return std::nullopt;
  // The wall beside it: hand holds over the gap facing across the way, within reach of it.
  std::vector<const GraspPoint*> holds;
  glm::dvec3 outward(0.0);
  for (const GraspPoint& g : env.grasps) {
    const glm::dvec3 across = horizontal(g.n);
    if (g.type == GraspType::Load || g.n.y <= 0.0 || glm::length(across) < 0.3) continue;
    const glm::dvec3 facing = glm::normalize(across);
    const glm::dvec3 offset = horizontal(g.p - from);
    const double along = glm::dot(offset, forward), lateral = glm::length(offset - along * forward);
    if (std::abs(glm::dot(facing, forward)) > 0.3 || lateral > kHoldLateral || along < gapStart - kBeforeGap ||
        along > gapEnd + kBeforeGap || g.p.y < *ground + 1.0 || g.p.y > *ground + 2.2)
      continue;
    if (!holds.empty() && glm::dot(facing, outward) < 0.8) continue;  // one wall: the first one's side
    if (holds.empty()) outward = facing;
    holds.push_back(&g);
  }
  // One at least every kHoldSpacing across the gap.
  for (double along = gapStart; along <= gapEnd; along += kHoldSpacing) {
    bool near = false;
    for (const GraspPoint* g : holds) near |= std::abs(glm::dot(horizontal(g->p - from), forward) - along) <= kHoldSpacing;
    if (!near) return std::nullopt;
  }
  double out = 0.0;  // the holds' distance along outward from `from`
  for (const GraspPoint* g : holds) out += glm::dot(horizontal(g->p - from), outward);
  out /= double(holds.size());
  auto place = [&](double along) {
    glm::dvec3 p = horizontal(from) + forward * along + outward * (out + kOffFace - glm::dot(forward * along, outward));
    p.y = *ground + params.guide.walkPelvisHeight;
    return p;
  };
  FoundTraverse found;
  found.wall.outward = outward;
  found.wall.topHeight = *ground + 2.2;
  found.nearPlace = place(gapStart - kBeforeGap);
  found.farPlace = place(gapEnd + kBeforeGap);
  found.forward = forward;
  found.ground = *ground;
  found.along = gapStart;
  return found;
}

PlanResult planTraverseLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                           const FoundTraverse& found, const Motion* arrived, unsigned long long seed,
                           Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  const CollisionWorld& world = *env.collision;
  const ClimbWall& wall = found.wall;
  const ClimbParams climb;
  const glm::dvec3 right = glm::cross(-wall.outward, kUp);
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto fail = [&](const std::string& reason) { return unsolvedLeg(seed, why + "traversing: " + reason, started); };
  std::string failure;
  auto walk = [&](const Environment& leg, const std::string& what) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, failure);
  };

  // 1. To the standing place before the gap.
  PlanResult walkTo;
  if (arrived) {
    walkTo.motion.grasps = arrived->grasps;
    walkTo.motion.frames = {arrived->frames.back()};
  } else {
    const std::unique_ptr<Environment> toWall = legEnvironment(env, scene.startRoot, found.nearPlace, 0.1);
    std::optional<PlanResult> walked = walk(*toWall, "the walk to the wall");
    if (!walked) return fail(failure);
    walkTo = std::move(*walked);
  }
  // 2. and 3. The stances across: from the feet on the ground nearer the face before the gap to
  // the hands over the far side and the feet on the ground there.
  std::vector<GraspPoint> grasps = walkTo.motion.grasps;
  auto feetAt = [&](const glm::dvec3& place, int& left, int& rightFoot) {
    const glm::dvec3 feet = place - wall.outward * climb.standOff;
    left = footholdUnder(grasps, world, feet - right * 0.1);
    rightFoot = footholdUnder(grasps, world, feet + right * 0.1);
    return left >= 0 && rightFoot >= 0;
  };
  ClimbStance start;
  const glm::dvec3 stood = walkTo.motion.frames.back().jointsWorld[0];
  if (!feetAt(stood, start.hold[kLeftFoot], start.hold[kRightFoot]))
    return fail("no ground to stand on at the wall before the gap");
  // The far side's footholds: a row along the wall from 0.1 to 0.6 m beyond the gap, so that
  // a foot coming off the last jug finds one within a move.
  ClimbGoal goal;
  for (double d = -0.25; d <= 0.26; d += 0.1) {
    const int h = footholdUnder(grasps, world, found.farPlace - wall.outward * climb.standOff + found.forward * d);
    if (h >= 0) goal.feetOn.push_back(h);
  }
  if (goal.feetOn.size() < 2) return fail("no ground to stand on at the wall after the gap");
  goal.point = found.farPlace - wall.outward * kOffFace;  // on the holds
  goal.point.y = found.ground + kGoalHandHeight;
  goal.radius = kGoalRadius;
  const std::vector<ClimbStance> stances =
      planHoldSequenceTo(grasps, character, wall, start, climb, searchEnd, &world, goal);
  if (stances.empty()) return fail("no hold sequence across the wall within the time limit");
  std::vector<MotionFrame> across = climbFrames(grasps, character, wall, world, stances, climb.moveSteps);
  if (across.empty()) return fail("the hold sequence's moves could not be made continuous");
  say("traverse: " + std::to_string(stances.size()) + " stances, " + std::to_string(across.size()) + " frames");
  if (Clock::now() > finishEnd) return fail("no path found within the time limit");

  // 4. The walk on from the far side (planned first: the climb ends in its first posture).
  const std::unique_ptr<Environment> onScene = legEnvironment(env, found.farPlace, scene.goalRoot, scene.goalTolerance);
  std::optional<PlanResult> walkOn = walk(*onScene, "the walk on from the far side");
  if (!walkOn) return fail(failure);
  absorbGrasps(grasps, walkOn->motion, env.grasps.size());
  // Standing at `place` facing the wall in `like`'s posture (its arms), the feet on the ground
  // under the hips; false when not clear.
  const int yaw = coordinateOf(character, "yaw");
  auto facingWall = [&](const ClimbKey& like, const glm::dvec3& place, ClimbKey& facing) {
    facing = ClimbKey{like.q, {-1, -1, -1, -1}};
    facing.q[yaw] = climbingBody(character, wall, place)[yaw];
    Pose pose;
    character.forwardKinematics(facing.q, pose);
    for (int foot : {kLeftFoot, kRightFoot})
      facing.hold[std::size_t(foot)] = footholdUnder(grasps, world, pose[character.limbRootJoint(foot)]);
    return facing.hold[kLeftFoot] >= 0 && facing.hold[kRightFoot] >= 0 && holdKey(grasps, character, world, facing, &like.q);
  };
  // Into the climb: steps round from the walk's last posture to face the wall where it
  // stands, then the climb's lead-in (ClimbRoute.h: the arms up, the feet nearer the wall).
  const ClimbKey walked = keyOfFrame(character, walkTo.motion.frames.back());
  ClimbKey facing;
  if (!facingWall(walked, stood, facing)) return fail("no place to stand facing the wall before the gap");
  std::vector<MotionFrame> leadIn = stepRound(grasps, character, world, walked, facing);
  if (leadIn.empty()) return fail("no clear steps round to face the wall");
  const std::vector<MotionFrame> ontoWall = leadInFrames(grasps, character, world, wall, facing, true, stood,
                                                         stances.front(), configOf(character, across.front()), failure);
  if (ontoWall.empty()) return fail(failure);
  leadIn.insert(leadIn.end(), ontoWall.begin(), ontoWall.end());

  // Off the wall: the way onto it at the far side, played backwards — the hands let go (the
  // grabs of a climb from the far ground, reversed), the lead-in there reversed (the feet
  // back, the arms down out to the sides); then steps round into the walk on's first posture.
  ClimbStance feetOnly = stances.back();
  feetOnly.hold[kLeftHand] = feetOnly.hold[kRightHand] = -1;
  feetOnly.moved = -1;
  Config feetOnlyPosture;
  if (!placePelvis(grasps, character, wall, climb, feetOnly) ||
      !climbPosture(grasps, character, wall, world, feetOnly, feetOnlyPosture))
    return fail("no stance on the far side's ground");
  // Each hand in turn off its hold, out from it towards the climber and a little up (straight
  // from the hold), then the body into the climbing posture on the feet alone.
  std::vector<MotionFrame> letGo;
  for (int firstHand : {kRightHand, kLeftHand}) {
    if (!letGo.empty()) break;
    std::vector<ClimbKey> keys{keyOfFrame(character, across.back())};
    for (int hand : {firstHand, firstHand == kRightHand ? int(kLeftHand) : int(kRightHand)}) {
      ClimbKey off = keys.back();
      const GraspPoint& g = grasps[std::size_t(off.hold[std::size_t(hand)])];
      off.hold[std::size_t(hand)] = -1;
      const Config near = off.q;
      bool placed = false;
      for (double away : {0.12, 0.08, 0.16})
        for (const glm::dvec3& side : {glm::normalize(g.n), glm::normalize(wall.outward + kUp)})
          if (!placed) {
            off.q = near;
            placed = character.reachHoldNear(off.q, hand, Hold{g.p + side * away, glm::dvec3(0.0)}, &world, near) &&
                     holdKey(grasps, character, world, off, &near);
          }
      if (!placed) break;
      keys.push_back(off);
      // Then out from the wall, clear of the jugs, before the arms go up.
      ClimbKey away = off;
      const Config before = away.q;
      if (!character.reachHoldNear(away.q, hand, Hold{g.p + wall.outward * 0.35 + kUp * 0.1, glm::dvec3(0.0)}, &world, before) ||
          !holdKey(grasps, character, world, away, &before))
        break;
      keys.push_back(away);
    }
    if (keys.size() < 5) continue;
    keys.push_back(ClimbKey{feetOnlyPosture, feetOnly.hold});
    letGo = keyedChain(grasps, character, world, keys).value_or(std::vector<MotionFrame>{});
  }
  if (letGo.empty()) return fail("no clear way to take the hands off the wall");
  const ClimbKey walkOnFirst = keyOfFrame(character, walkOn->motion.frames.front());
  const glm::dvec3 farStood = walkOn->motion.frames.front().jointsWorld[0];
  ClimbKey farFacing;
  if (!facingWall(walkOnFirst, farStood, farFacing)) return fail("no place to stand facing the wall after the gap");
  const std::vector<MotionFrame> offWall = leadInFrames(grasps, character, world, wall, farFacing, true, farStood,
                                                        feetOnly, feetOnlyPosture, failure);
  if (offWall.empty()) return fail(failure);
  for (std::size_t i = offWall.size() - 1; i-- > 0;) letGo.push_back(offWall[i]);
  letGo.push_back(climbFrame(character, farFacing.q, farFacing.hold));
  const std::vector<MotionFrame> stepOff = stepRound(grasps, character, world, farFacing, walkOnFirst);
  if (stepOff.empty()) return fail("no clear steps round from the wall to the walk on");

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), std::move(grasps), {}};
  Motion& motion = result.motion;
  motion.frames = walkTo.motion.frames;
  motion.frames.insert(motion.frames.end(), leadIn.begin(), leadIn.end());
  motion.frames.insert(motion.frames.end(), across.begin() + 1, across.end());
  motion.frames.insert(motion.frames.end(), letGo.begin(), letGo.end());
  motion.frames.insert(motion.frames.end(), stepOff.begin(), stepOff.end());
  motion.frames.insert(motion.frames.end(), walkOn->motion.frames.begin() + 1, walkOn->motion.frames.end());
  finishLegReport(result, scene, seed, why + "traversing: the walk on ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
