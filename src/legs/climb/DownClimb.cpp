#include "src/legs/climb/DownClimb.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>

#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kPi = 3.14159265358979323846;
const double kTurnPerPair = kPi / 3.0;  // a pair of steps turns the body at most this  [rad]
const double kShiftPerPair = 0.25;      // and moves it at most this  [m]
const double kStepLift = 0.08;          // a stepping foot's height over the ground half-way  [m]
const double kEntryIn = 0.6;            // the turning place on the top, in from the edge  [m]
const double kUpGoalIn = 1.0;           // the climb up's walk on ends this far in  [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

Config mixConfig(const Config& a, const Config& b, double t) {
  Config q = a;
  for (int j = 0; j < a.size; ++j) q[j] = a[j] + (b[j] - a[j]) * t;
  return q;
}

// stepRound's steps leading with `first`; empty when a posture or blend is not clear.
std::vector<MotionFrame> stepsLeadingWith(std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                          const CollisionWorld& world, const ClimbKey& from, const ClimbKey& to,
                                          int first, int pairs) {
  const int second = first == kLeftFoot ? kRightFoot : kLeftFoot;
  const int steps = 2 * pairs;
  std::vector<ClimbKey> keys{from};
  ClimbKey at = from;
  for (int k = 1; k <= steps; ++k) {
    const int foot = k % 2 == 1 ? first : second;
    const double t = double(k) / steps;
    ClimbKey set{mixConfig(from.q, to.q, t), at.hold};
    // Each foot's last step is onto to's foothold; the others under the hip of the posture
    // a share of the way round.
    int target = to.hold[std::size_t(foot)];
    if (k < steps - 1) {
      Pose pose;
      character.forwardKinematics(set.q, pose);
      const glm::dvec3 hip = pose[character.limbRootJoint(foot)];
      const std::optional<double> ground = surfaceBelow(world, hip, 1.5);
      if (!ground) return {};
      GraspPoint foothold;
      foothold.p = glm::dvec3(hip.x, *ground, hip.z);
      grasps.push_back(foothold);
      target = int(grasps.size()) - 1;
    }
    // Half-way the foot is in the air above the middle of its way, the body half-way round.
    ClimbKey lift{mixConfig(from.q, to.q, t - 0.5 / steps), at.hold};
    lift.hold[std::size_t(foot)] = -1;
    const glm::dvec3 middle =
        0.5 * (grasps[std::size_t(at.hold[std::size_t(foot)])].p + grasps[std::size_t(target)].p) + kUp * kStepLift;
    const Config liftNear = lift.q;
    if (!character.reachHoldNear(lift.q, foot, Hold{middle, glm::dvec3(0.0)}, &world, liftNear) ||
        !holdKey(grasps, character, world, lift, &liftNear))
      return {};
    set.hold[std::size_t(foot)] = target;
    if (!holdKey(grasps, character, world, set, &lift.q)) return {};
    keys.push_back(lift);
    keys.push_back(set);
    at = set;
  }
  keys.push_back(to);
  return keyedChain(grasps, character, world, keys).value_or(std::vector<MotionFrame>{});
}

}  // namespace

void absorbGrasps(std::vector<GraspPoint>& grasps, Motion& part, std::size_t shared) {
  const std::size_t base = grasps.size();
  grasps.insert(grasps.end(), part.grasps.begin() + std::ptrdiff_t(shared), part.grasps.end());
  for (MotionFrame& frame : part.frames)
    for (Contact& c : frame.contacts)
      if (std::size_t(c.grasp) >= shared) c.grasp += int(base - shared);
}

bool standOnGround(std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                   const glm::dvec3& place, const glm::dvec3& facing, ClimbKey& key, double lowerBy) {
  const std::optional<double> ground = surfaceBelow(world, place, 1.0);
  if (!ground) return false;
  // The pose's pelvis above its lower sole, from the pose itself.
  Pose pose;
  const Landmarks& marks = character.landmarks();
  character.forwardKinematics(character.standingPose(glm::dvec3(0.0), facing), pose);
  const double height = -std::min(pose[marks.feet[0]].y, pose[marks.feet[1]].y);
  const std::size_t kept = grasps.size();
  if (standingKey(grasps, character, world, glm::dvec3(place.x, *ground + height - lowerBy, place.z), facing, key))
    return true;
  grasps.resize(kept);
  return false;
}

glm::dvec3 downClimbEntry(const FoundWall& found, const PlannerParams& params) {
  glm::dvec3 entry = horizontal(found.edge) - found.wall.outward * kEntryIn;
  entry.y = found.topGround + params.guide.walkPelvisHeight;
  return entry;
}

bool standingKey(std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                 const glm::dvec3& pelvis, const glm::dvec3& facing, ClimbKey& key) {
  key.q = character.standingPose(pelvis, facing);
  key.hold = {-1, -1, -1, -1};
  Pose pose;
  character.forwardKinematics(key.q, pose);
  for (int foot : {kLeftFoot, kRightFoot}) {
    const glm::dvec3 sole = pose[character.skeleton().effectors[std::size_t(foot)].joint];
    const std::optional<double> ground = surfaceBelow(world, sole + kUp * 0.3, 0.6);
    if (!ground) return false;
    GraspPoint g;
    g.p = glm::dvec3(sole.x, *ground, sole.z);
    g.n = kUp;
    g.type = GraspType::Load;
    grasps.push_back(g);
    key.hold[std::size_t(foot)] = int(grasps.size()) - 1;
  }
  return holdKey(grasps, character, world, key);
}

std::vector<MotionFrame> stepRound(std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                   const CollisionWorld& world, const ClimbKey& from, const ClimbKey& to) {
  // to's yaw the short way round from from's (the same joints, less than half a turn).
  ClimbKey end = to;
  const int yaw = coordinateOf(character, "yaw");
  end.q[yaw] -= 2.0 * kPi * std::round((end.q[yaw] - from.q[yaw]) / (2.0 * kPi));
  const double turn = std::abs(end.q[yaw] - from.q[yaw]);
  const double shift = glm::length(horizontal(glm::dvec3(end.q[0] - from.q[0], 0.0, end.q[2] - from.q[2])));
  const int pairs = std::max({1, int(std::ceil(turn / kTurnPerPair)), int(std::ceil(shift / kShiftPerPair))});
  const std::size_t kept = grasps.size();
  for (int first : {kLeftFoot, kRightFoot}) {
    std::vector<MotionFrame> frames = stepsLeadingWith(grasps, character, world, from, end, first, pairs);
    if (!frames.empty()) {
      // The last frame is to's own posture (its yaw as given): the next part starts from it.
      frames.back() = climbFrame(character, to.q, to.hold);
      return frames;
    }
    grasps.resize(kept);
  }
  return {};
}

PlanResult planDownClimbLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                            const FoundWall& found, const Motion* arrived, unsigned long long seed,
                            Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                            const std::string& why) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto fail = [&](const std::string& reason) { return unsolvedLeg(seed, why + reason, started); };
  auto walk = [&](const Environment& leg, const std::string& what, std::string& failure) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, failure);
  };

  // The climb up the same face, from its foot to a place on the top, to be played backwards.
  const std::optional<glm::dvec3> foot = wallFoot(env, character, found, params, searchEnd);
  if (!foot) return fail("no standing place at the foot of the wall below with its holds in reach");
  glm::dvec3 upGoal = horizontal(found.edge) - found.wall.outward * kUpGoalIn;
  upGoal.y = found.topGround + params.guide.walkPelvisHeight;
  const std::unique_ptr<Environment> upScene = legEnvironment(env, *foot, upGoal, 0.3);
  std::size_t topOutEnd = 0;
  PlanResult up = planClimbLeg(*upScene, character, params, found, nullptr, seed, searchEnd, finishEnd, progress,
                               "the climb up it reverses: ", &topOutEnd);
  if (!up.report.solved) return fail(up.report.failureReason);

  // The walk off from the wall's foot to the goal.
  std::string failure;
  const std::unique_ptr<Environment> offScene = legEnvironment(env, *foot, scene.goalRoot, scene.goalTolerance);
  std::optional<PlanResult> walkOff = walk(*offScene, "the walk from the foot of the wall", failure);
  if (!walkOff) return fail(failure);

  // The walk on the top to the turning place, unless the route stands there already.
  PlanResult walkTo;
  if (arrived) {
    walkTo.motion.grasps = arrived->grasps;
    walkTo.motion.frames = {arrived->frames.back()};
  } else {
    const std::unique_ptr<Environment> toEdge = legEnvironment(env, scene.startRoot, downClimbEntry(found, params), 0.1);
    std::optional<PlanResult> walked = walk(*toEdge, "the walk to the edge", failure);
    if (!walked) return fail(failure);
    walkTo = std::move(*walked);
  }
  if (Clock::now() > finishEnd) return fail("no path found within the time limit (climbing down)");

  // One list of grasps: the walk there's, then the climb's and the walk off's own footholds.
  std::vector<GraspPoint> grasps = walkTo.motion.grasps;
  absorbGrasps(grasps, up.motion, env.grasps.size());
  absorbGrasps(grasps, walkOff->motion, env.grasps.size());
  const CollisionWorld& world = *env.collision;
  const std::vector<MotionFrame> turnAtTop =
      stepRound(grasps, character, world, keyOfFrame(character, walkTo.motion.frames.back()),
                keyOfFrame(character, up.motion.frames[topOutEnd]));
  if (turnAtTop.empty()) return fail("no clear steps round at the edge, the back to the drop");
  const std::vector<MotionFrame> turnAtFoot =
      stepRound(grasps, character, world, keyOfFrame(character, up.motion.frames.front()),
                keyOfFrame(character, walkOff->motion.frames.front()));
  if (turnAtFoot.empty()) return fail("no clear steps round at the foot of the wall, towards the goal");

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), std::move(grasps), {}};
  Motion& motion = result.motion;
  motion.frames = walkTo.motion.frames;
  motion.frames.insert(motion.frames.end(), turnAtTop.begin(), turnAtTop.end());
  // (turnAtTop ends in the top-out's last frame; turnAtFoot starts after the climb's first.)
  for (std::size_t i = topOutEnd; i-- > 0;) motion.frames.push_back(up.motion.frames[i]);
  motion.frames.insert(motion.frames.end(), turnAtFoot.begin(), turnAtFoot.end());
  motion.frames.insert(motion.frames.end(), walkOff->motion.frames.begin() + 1, walkOff->motion.frames.end());
  say("climb down: " + std::to_string(topOutEnd + 1) + " frames of the climb up reversed, " +
      std::to_string(turnAtTop.size() + turnAtFoot.size()) + " frames of steps round");
  finishLegReport(result, scene, seed, why + "the walk from the foot of the wall ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
