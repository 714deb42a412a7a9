#include "src/route/RoutePlanner.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/legs/climb/ClimbRoute.h"
#include "src/legs/climb/DownClimb.h"
#include "src/legs/climb/LowerOff.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"
#include "src/legs/climb/ScrambleRoute.h"
#include "src/legs/swing/ClimbToSwing.h"
#include "src/legs/swing/SwingPlanner.h"
#include "src/legs/swing/SwingToClimb.h"
#include "src/legs/climb/Traverse.h"
#include "src/legs/walk/StepOff.h"
#include "src/planner/FreeFall.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const int kMaxLegs = 8;              // obstacles looked for along one route, at most
const double kLegGoalTolerance = 0.1;  // a walk to the next obstacle's start ends this near it [m]

// One obstacle of the route and the leg over it.
struct Leg {
  enum class Kind { Climb, DownClimb, Swing, Traverse, LowerOff, SwingClimb, StepOff, Scramble } kind = Kind::Climb;
  FoundWall wall;     // Climb, DownClimb, SwingClimb
  MonkeyBars bars;    // Swing, SwingClimb (found from `entry`)
  FoundTraverse traverse;  // Traverse
  FoundLowerOff ledge;     // LowerOff
  FoundStepOff rim;        // StepOff
  glm::dvec3 entry{0.0};  // where the leg starts standing (the wall's foot, under the first rung)
  glm::dvec3 exit{0.0};   // where its walk on starts (the top behind the edge, the landing)
  double along = 0.0;     // how far ahead of the place it was looked for from [m]
  FoundScramble rock;      // Scramble (its way along from where it was found)

  std::string describe() const {
    char line[120];
    if (kind == Kind::Climb)
      std::snprintf(line, sizeof line, "climbing the wall %.1f m ahead, %.2f m high", along, wall.topGround - wall.startGround);
    else if (kind == Kind::DownClimb)
      std::snprintf(line, sizeof line, "climbing down the wall %.1f m ahead, %.2f m high", along, wall.topGround - wall.startGround);
    else if (kind == Kind::LowerOff)
      std::snprintf(line, sizeof line, "lowering off the ledge %.1f m ahead, %.2f m high", along,
                    ledge.wall.topGround - ledge.landingGround);
    else if (kind == Kind::StepOff)
      std::snprintf(line, sizeof line, "stepping off the rim %.1f m ahead, %.2f m high", along, stepOffFall(rim));
    else if (kind == Kind::Scramble)
      std::snprintf(line, sizeof line, "scrambling up the rock %.1f m ahead, its top %.2f m high", along, rock.top - rock.ground);
    else if (kind == Kind::Traverse)
      std::snprintf(line, sizeof line, "traversing the wall beside the gap %.1f m ahead", along);
    else if (kind == Kind::SwingClimb)
      std::snprintf(line, sizeof line, "swinging along the monkey bars %.1f m ahead (%zu rungs) onto the wall beyond, %.2f m high",
                    along, bars.rungs.size(), wall.topGround - wall.startGround);
    else if (bars.lip)
      std::snprintf(line, sizeof line, "hanging along a ledge's lip %.1f m ahead (%zu stances)", along, bars.rungs.size());
    else
      std::snprintf(line, sizeof line, "swinging along the monkey bars %.1f m ahead (%zu rungs)", along, bars.rungs.size());
    return line;
  }
};

double horizontalDistance(const glm::dvec3& a, const glm::dvec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

bool sameLeg(const Leg& a, const Leg& b) { return a.kind == b.kind && a.entry == b.entry && a.along == b.along; }

// The nearest obstacle ahead of `at` on the way to `goal` that has a leg, or none; a leg in
// `tried` (one that failed from here) is passed over for the next one.
std::optional<Leg> nextLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                           const glm::dvec3& at, Clock::time_point searchEnd, const std::vector<Leg>& tried) {
  const glm::dvec3& goal = env.scene.goalRoot;
  std::optional<Leg> best;
  auto untried = [&](const Leg& leg) {
    for (const Leg& failed : tried)
      if (sameLeg(failed, leg)) return false;
    return true;
  };
  const double pelvisHeight = params.guide.walkPelvisHeight;
  auto swingFrom = [&](const glm::dvec3& entry, const MonkeyBars& bars, double along) {
    if (best && best->along <= along) return;
    // Bars whose last rung hangs in front of a wall's face: one obstacle with the wall, the
    // swing going onto it (SwingToClimb.h), whatever ground there is below.
    if (const std::optional<FoundWall> wall = wallBeyondLastRung(env, bars, entry, goal)) {
      Leg leg;
      leg.kind = Leg::Kind::SwingClimb, leg.bars = bars, leg.wall = *wall, leg.entry = entry, leg.along = along;
      leg.exit = wall->edge - wall->wall.outward * 0.3;
      leg.exit.y = wall->topGround + pelvisHeight;
      if (untried(leg)) {
        best = leg;
        return;
      }
    }
    const std::optional<glm::dvec3> landing = swingLandingRoot(env, character, params, bars);
    if (!landing) return;
    Leg leg;
    leg.kind = Leg::Kind::Swing, leg.bars = bars, leg.entry = entry, leg.exit = *landing, leg.along = along;
    if (untried(leg)) best = leg;
  };
  if (const std::optional<MonkeyBars> here = findMonkeyBars(env, at, goal)) swingFrom(at, *here, 0.0);
  if (const std::optional<BarsAhead> ahead = findMonkeyBarsAhead(env, at, goal, pelvisHeight))
    swingFrom(ahead->entry, ahead->bars, ahead->along);
  // The nearest of `walls` with a standing place at its foot, as a leg of `kind`: a climb
  // from the foot to the top behind the edge, or a climb down from a turning place behind the
  // edge to the foot below.
  auto wallLeg = [&](const std::vector<FoundWall>& walls, Leg::Kind kind) {
    for (const FoundWall& wall : walls) {
      const double along = horizontalDistance(wall.edge, at);
      if (best && best->along <= along) return;
      const std::optional<glm::dvec3> foot = wallFoot(env, character, wall, params, searchEnd);
      if (!foot) continue;
      Leg leg;
      leg.kind = kind, leg.wall = wall, leg.along = along;
      if (kind == Leg::Kind::Climb) {
        leg.entry = *foot;
        leg.exit = wall.edge - wall.wall.outward * 0.3;
        leg.exit.y = wall.topGround + pelvisHeight;
      } else {
        leg.entry = downClimbEntry(wall, params);
        leg.exit = *foot;
      }
      if (!untried(leg)) continue;
      best = leg;
      return;
    }
  };
  wallLeg(findClimbWallsAhead(env, at, goal), Leg::Kind::Climb);
  // An edge ahead on the ground the way stands on, with holds down its face.
  wallLeg(findDownClimbsAhead(env, at, goal), Leg::Kind::DownClimb);
  // An edge ahead too high to step off, its face without holds: lowered off (LowerOff.h).
  for (const FoundLowerOff& ledge : findLowerOffsAhead(env, character, at, goal))
    if (!best || ledge.along < best->along) {
      Leg leg;
      leg.kind = Leg::Kind::LowerOff, leg.ledge = ledge, leg.along = ledge.along;
      leg.entry = lowerOffEntry(env, ledge, params), leg.exit = lowerOffLanding(env, ledge, params);
      if (!untried(leg)) continue;
      best = leg;
      break;
    }
  // A rim ahead too high to step down and low enough to drop from on the feet (StepOff.h).
  for (const FoundStepOff& rim : findStepOffsAhead(env, at, goal))
    if (!best || rim.along < best->along) {
      Leg leg;
      leg.kind = Leg::Kind::StepOff, leg.rim = rim, leg.along = rim.along;
      leg.entry = stepOffEntry(rim, params), leg.exit = stepOffLanding(rim, params);
      if (!untried(leg)) continue;
      best = leg;
      break;
    }
  // A gap in the ground ahead beside a wall of holds: crossed on them.
  if (const std::optional<FoundTraverse> traverse = findTraverseAhead(env, at, goal, params))
    if (!best || traverse->along < best->along) {
      Leg leg;
      leg.kind = Leg::Kind::Traverse, leg.traverse = *traverse, leg.entry = traverse->nearPlace;
      leg.exit = traverse->farPlace, leg.along = traverse->along;
      if (untried(leg)) best = leg;
    }
  // A top at chest height ahead with no holds: scrambled up on its own surface (ScrambleRoute.h).
  if (const std::optional<ScrambleAhead> rock = findScrambleAhead(env, character, at, goal, pelvisHeight))
    if (!best || rock->along < best->along) {
      Leg leg;
      leg.kind = Leg::Kind::Scramble, leg.entry = rock->entry, leg.exit = rock->exit, leg.along = rock->along;
      leg.rock = rock->found;
      if (untried(leg)) best = leg;
    }
  return best;
}

// The route as a chain of legs found one after another from the start, `tried[k]` the legs
// passed over at the k-th place (they failed there). Sets `failedLeg` to the index of a leg
// that failed (else -1); `retrying` (some leg was passed over): only another leg or the
// climb onto bars over a wall, not the climbing route's own answer.
PlanResult planChain(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                     unsigned long long seed, Clock::time_point searchEnd, Clock::time_point finishEnd,
                     const ProgressSink& progress, Clock::time_point started, const std::string& walkingFailure,
                     const std::vector<std::vector<Leg>>& tried, std::vector<Leg>& legs, int& failedLeg,
                     bool& noWay, const PlanResult* stuckWalk) {
  const bool retrying = !tried.empty();
  failedLeg = -1, noWay = false;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  const Scene& scene = env.scene;
  legs.clear();
  static const std::vector<Leg> none;
  for (glm::dvec3 at = scene.startRoot; int(legs.size()) < kMaxLegs;) {
    const std::vector<Leg>& passedOver = legs.size() < tried.size() ? tried[legs.size()] : none;
    const std::optional<Leg> leg = nextLeg(env, character, params, at, searchEnd, passedOver);
    if (!leg) break;
    legs.push_back(*leg);
    at = leg->exit;
  }
  // A walk the guide found and the steps could not make, with no obstacle leg on the way: the
  // walk's own answer, as before the route looked further.
  if (legs.empty() && stuckWalk) {
    noWay = true;
    return *stuckWalk;
  }
  // No wall with hand holds and no bars, but a top at chest height: scrambled up on its own
  // surface (ScrambleRoute.h), as before the scramble was a leg when it is the route's only one.
  if ((legs.empty() || (legs.size() == 1 && legs[0].kind == Leg::Kind::Scramble)) && !findClimbWall(env))
    if (const std::optional<FoundScramble> rock = findScramble(env))
      return planScrambleRoute(env, character, params, *rock, seed, searchEnd, finishEnd, progress,
                               walkingFailure + "; scrambling up: ");
  // No obstacle with a leg: the climbing route's own answer (the walking guide's reason, or why
  // the wall there is not climbed from this start). A single climb from the start is the
  // climbing route itself (its wall found from the goal's ground, as before the chain).
  // Bars out of a standing reach over a wall's face: up the wall straight onto them.
  if (legs.empty())
    if (const std::optional<WallUnderBars> wallBars = findWallUnderBars(env, scene.startRoot, scene.goalRoot, params.guide.walkPelvisHeight))
      return planClimbToSwing(env, character, params, *wallBars, seed, searchEnd, finishEnd, progress, walkingFailure + "; ");
  if (retrying && legs.empty()) {
    noWay = true;
    return {};
  }
  if (legs.empty() || (legs.size() == 1 && legs[0].kind == Leg::Kind::Climb))
    return planClimbRoute(env, character, params, seed, searchEnd, finishEnd, progress, walkingFailure);
  const int count = int(legs.size());
  {
    std::string line = "route: " + std::to_string(count) + " leg(s)";
    for (const Leg& leg : legs) {
      char ends[96];
      std::snprintf(ends, sizeof ends, " from (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f)", leg.entry.x, leg.entry.y,
                    leg.entry.z, leg.exit.x, leg.exit.y, leg.exit.z);
      line += "; " + leg.describe() + ends;
    }
    say(line);
  }

  // One frame rate for the whole route: the scene's, or the least multiple of it that shows
  // each step-off's fall at g (FreeFall.h; the walking legs' frames follow it, resampled at
  // the same playback speed).
  PlannerParams routeParams = params;
  for (const Leg& leg : legs)
    if (leg.kind == Leg::Kind::StepOff)
      if (const double fps = fallRate(stepOffFall(leg.rim), params.fps, routeParams.fps); fps > routeParams.fps) {
        routeParams.fps = fps;
        say("route: the motion at " + std::to_string(int(fps)) + " fps, for the fall off a rim");
      }

  Motion route;
  auto failLeg = [&](int k, const std::string& why) {
    failedLeg = k;
    PlanResult out = unsolvedLeg(seed,
                                 walkingFailure + "; leg " + std::to_string(k + 1) + " of " + std::to_string(count) +
                                     " (" + legs[std::size_t(k)].describe() + "): " + why,
                                 started);
    out.motion = route;  // the legs that were planned
    out.motion.fps = routeParams.fps;
    out.motion.skeleton = character.skeleton();
    return out;
  };
  for (int k = 0; k < count; ++k) {
    const Leg& leg = legs[std::size_t(k)];
    const bool last = k + 1 == count;
    const glm::dvec3 from = route.frames.empty() ? scene.startRoot : route.frames.back().jointsWorld[0];
    // The leg's scene: from where the route stands to the next leg's start, or to the goal.
    std::unique_ptr<Environment> own;
    const Environment* legEnv = &env;
    if (k > 0 || !last) {
      own = legEnvironment(env, from, last ? scene.goalRoot : legs[std::size_t(k) + 1].entry,
                           last ? scene.goalTolerance : kLegGoalTolerance);
      legEnv = own.get();
    }
    const Motion* arrived = route.frames.empty() ? nullptr : &route;
    PlanResult planned;
    if (leg.kind == Leg::Kind::Climb) {
      planned = planClimbLeg(*legEnv, character, routeParams, leg.wall, arrived, seed, searchEnd, finishEnd, progress, "");
    } else if (leg.kind == Leg::Kind::DownClimb) {
      planned = planDownClimbLeg(*legEnv, character, routeParams, leg.wall, arrived, seed, searchEnd, finishEnd, progress, "");
    } else if (leg.kind == Leg::Kind::LowerOff) {
      planned = planLowerOffLeg(*legEnv, character, routeParams, leg.ledge, arrived, seed, searchEnd, finishEnd, progress, "");
    } else if (leg.kind == Leg::Kind::StepOff) {
      planned = planStepOffLeg(*legEnv, character, routeParams, leg.rim, arrived, seed, searchEnd, finishEnd, progress, "");
    } else if (leg.kind == Leg::Kind::Scramble) {
      planned = planScrambleLeg(*legEnv, character, routeParams, leg.rock, arrived, seed, searchEnd, finishEnd, progress, "");
    } else if (leg.kind == Leg::Kind::Traverse) {
      planned = planTraverseLeg(*legEnv, character, routeParams, leg.traverse, arrived, seed, searchEnd, finishEnd, progress, "");
    } else {
      std::optional<MonkeyBars> bars = findMonkeyBars(*legEnv);
      if (!bars && !arrived) {
        // The bars start further on: a walk to under the first rung first.
        const std::unique_ptr<Environment> toBars = legEnvironment(env, from, leg.entry, kLegGoalTolerance);
        try {
          PlanResult walked = planAlongGuide(*toBars, character, routeParams, seed, searchEnd, finishEnd, progress);
          if (!walked.report.solved || walked.motion.frames.empty())
            return failLeg(k, "the walk to under the first rung: " + walked.report.failureReason);
          route = std::move(walked.motion);
        } catch (const std::exception& e) {
          return failLeg(k, std::string("the walk to under the first rung: ") + e.what());
        }
        const glm::dvec3 under = route.frames.back().jointsWorld[0];
        char line[96];
        std::snprintf(line, sizeof line, "walk to the bars: %zu frames, ends at (%.3f, %.3f, %.3f)", route.frames.size(),
                      under.x, under.y, under.z);
        say(line);
        own = legEnvironment(env, under, own ? own->scene.goalRoot : scene.goalRoot,
                             own ? own->scene.goalTolerance : scene.goalTolerance);
        legEnv = own.get();
        arrived = &route;
        bars = findMonkeyBars(*legEnv);
      }
      if (!bars) return failLeg(k, "no run of rungs within reach from where the walk to them ended");
      planned = leg.kind == Leg::Kind::SwingClimb
                    ? planSwingClimbLeg(*legEnv, character, routeParams, *bars, leg.wall, arrived, seed, searchEnd, finishEnd,
                                        progress, "")
                    : planSwingLeg(*legEnv, character, routeParams, *bars, arrived, seed, searchEnd, finishEnd, progress);
    }
    if (!planned.report.solved) return failLeg(k, planned.report.failureReason);
    if (route.frames.empty()) route = std::move(planned.motion);
    else if (!appendLeg(route, planned.motion))
      return failLeg(k, "its first frame is not the last of the leg before (a broken seam)");
    route.fps = routeParams.fps;
    route.skeleton = character.skeleton();
    say("route: leg " + std::to_string(k + 1) + " of " + std::to_string(count) + " planned, " +
        std::to_string(route.frames.size()) + " frames so far");
    if (Clock::now() > finishEnd && !last) return failLeg(k + 1, "no path found within the time limit");
  }
  PlanResult result;
  result.motion = std::move(route);
  summariseMotion(result.motion, result.report);
  result.report.seed = seed;
  result.report.solved =
      glm::length(result.motion.frames.back().jointsWorld[0] - scene.goalRoot) <= scene.goalTolerance;
  if (!result.report.solved) result.report.failureReason = walkingFailure + "; the route's last leg ended outside the goal tolerance";
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace

PlanResult planRoute(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                     unsigned long long seed, Clock::time_point searchEnd, Clock::time_point finishEnd,
                     const ProgressSink& progress) {
  const auto started = Clock::now();
  std::string walkingFailure;
  // A walking route whose steps fail (the guide's walkable cells are a standing check, the
  // steps a gait: a stair turned across the way, a ledge's side) is no route either: the
  // obstacles along the way are looked for as when the guide finds none. Out of time, or with
  // no obstacle leg, the walk's answer stands.
  std::optional<PlanResult> stuckWalk;
  try {
    PlanResult walked = planAlongGuide(env, character, params, seed, searchEnd, finishEnd, progress);
    if (walked.report.solved || Clock::now() >= searchEnd) return walked;
    walkingFailure = "the walk: " + walked.report.failureReason;
    if (progress) progress("route: " + walkingFailure + "; looking for obstacles on the way");
    stuckWalk = std::move(walked);
  } catch (const PlanningFailure& walking) {
    walkingFailure = walking.what();
  }
  const PlanResult* stuck = stuckWalk ? &*stuckWalk : nullptr;
  // A leg that fails makes the route try the next obstacle from the place that leg started
  // from (a person who cannot lower off into the pit looks for another way on), the legs
  // after it found again; the first chain's failure is kept for the report.
  std::vector<std::vector<Leg>> tried;
  std::vector<Leg> legs;
  int failedLeg = -1;
  bool noWay = false;
  PlanResult first = planChain(env, character, params, seed, searchEnd, finishEnd, progress, started, walkingFailure, tried,
                               legs, failedLeg, noWay, stuck);
  while (!first.report.solved && failedLeg >= 0 && Clock::now() < searchEnd) {
    tried.resize(std::size_t(failedLeg) + 1);  // the places after it change with the leg
    tried.back().push_back(legs[std::size_t(failedLeg)]);
    if (progress) progress("route: leg " + std::to_string(failedLeg + 1) + " failed; the next way on from its start");
    PlanResult next = planChain(env, character, params, seed, searchEnd, finishEnd, progress, started, walkingFailure, tried,
                                legs, failedLeg, noWay, stuck);
    if (noWay) break;
    if (next.report.solved) return next;
    // The walking guide's reason once: each chain's reason starts with it.
    const std::string& why = next.report.failureReason;
    const std::size_t own = why.rfind(walkingFailure + "; ", 0) == 0 ? walkingFailure.size() + 2 : 0;
    first.report.failureReason += "; then " + why.substr(own);
  }
  return first;
}

}  // namespace clamber
