#include "src/legs/swing/ClimbToSwing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const double kFaceReach = 0.9;       // the first rung at most this far out from the wall's holds [m]
const double kHoldsBelowRung[2] = {0.2, 1.0};  // the wall's top holds this far below it [m]
const double kArmBelowGrip = 0.55;   // the climb stops with the hands about this far below the rung [m]
const double kLookAhead = 3.0;       // first rungs looked for this far from `from` at most [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

// The wall's top hand hold under `rung` (the middle of the first rung's grips), or none.
std::optional<FoundWall> wallUnder(const Environment& env, const glm::dvec3& rung, double startGround) {
  std::optional<FoundWall> best;
  for (const GraspPoint& g : env.grasps) {
    const glm::dvec3 across = horizontal(g.n);
    const double below = rung.y - g.p.y;
    if (g.type == GraspType::Load || g.n.y <= 0.0 || glm::length(across) < 0.3 || below < kHoldsBelowRung[0] ||
        below > kHoldsBelowRung[1])
      continue;
    const glm::dvec3 outward = glm::normalize(across);
    const double out = glm::dot(horizontal(rung - g.p), outward);
    if (out <= 0.0 || out > kFaceReach || glm::length(horizontal(rung - g.p) - out * outward) > kFaceReach) continue;
    if (best && best->edge.y >= g.p.y) continue;
    best = FoundWall{ClimbWall{outward, g.p.y}, g.p, startGround, g.p.y};
  }
  return best;
}

}  // namespace

std::optional<WallUnderBars> findWallUnderBars(const Environment& env, const glm::dvec3& from, const glm::dvec3& to,
                                               double pelvisHeight) {
  glm::dvec3 forward = horizontal(to - from);
  if (glm::length(forward) < 1e-6) return std::nullopt;
  forward = glm::normalize(forward);
  const SwingParams swing;
  // Undersides facing down above a standing reach, nearest first along the way, grouped into
  // rungs as findMonkeyBars groups them; each rung tried from under its middle (the way
  // from there to `to` is then the bars' own line).
  std::vector<std::pair<double, glm::dvec3>> high;  // (along the way, point)
  for (const GraspPoint& g : env.grasps) {
    const double along = glm::dot(horizontal(g.p - from), forward);
    if (g.type == GraspType::Load || g.n.y > -0.5 || g.p.y - from.y <= swing.reachAbovePelvis[1] || along < 0.0 ||
        along > kLookAhead)
      continue;
    high.emplace_back(along, g.p);
  }
  std::sort(high.begin(), high.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t first = 0; first < high.size();) {
    // The rung's middle: halfway between its two outermost points across the way.
    const glm::dvec3 right = glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0));
    std::size_t last = first, leftmost = first, rightmost = first;
    for (; last < high.size() && high[last].first - high[first].first <= swing.rungTolerance; ++last) {
      if (glm::dot(high[last].second, right) < glm::dot(high[leftmost].second, right)) leftmost = last;
      if (glm::dot(high[last].second, right) > glm::dot(high[rightmost].second, right)) rightmost = last;
    }
    const glm::dvec3 middle = 0.5 * (high[leftmost].second + high[rightmost].second);
    first = last;
    // Findable as from standing under it: a place 0.1 m before the rung, a reach below it.
    glm::dvec3 under = middle - forward * 0.1;
    under.y = middle.y - 0.5 * (swing.reachAbovePelvis[0] + swing.reachAbovePelvis[1]);
    const std::optional<MonkeyBars> bars = findMonkeyBars(env, under, to);
    if (!bars) continue;
    const glm::dvec3 rung = 0.5 * (env.grasps[std::size_t(bars->rungs[0][0])].p + env.grasps[std::size_t(bars->rungs[0][1])].p);
    const std::optional<double> ground = surfaceBelow(*env.collision, from, pelvisHeight + 0.5);
    if (!ground) return std::nullopt;
    const std::optional<FoundWall> wall = wallUnder(env, rung, *ground);
    if (!wall) continue;
    WallUnderBars found{*bars, *wall, ClimbGoal{}};
    // The goal on the face below the rung's middle (the hands' plane: the top hold's).
    found.goal.point = rung - wall->wall.outward * glm::dot(horizontal(rung - wall->edge), wall->wall.outward);
    found.goal.point.y = std::max(rung.y - kArmBelowGrip, wall->edge.y);  // as high as the holds go
    return found;
  }
  return std::nullopt;
}

PlanResult planClimbToSwing(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                            const WallUnderBars& found, unsigned long long seed, Clock::time_point searchEnd,
                            Clock::time_point finishEnd, const ProgressSink& progress, const std::string& why) {
  const auto started = Clock::now();
  if (progress) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "climb to the bars: %zu rungs, the wall's top hold at (%.2f, %.2f, %.2f) facing (%.2f, %.2f), "
                  "the hands to within %.2f m of (%.2f, %.2f, %.2f)",
                  found.bars.rungs.size(), found.wall.edge.x, found.wall.edge.y, found.wall.edge.z,
                  found.wall.wall.outward.x, found.wall.wall.outward.z, found.goal.radius, found.goal.point.x,
                  found.goal.point.y, found.goal.point.z);
    progress(line);
  }
  PlanResult climbed = planClimbLeg(env, character, params, found.wall, nullptr, seed, searchEnd, finishEnd, progress,
                                    why + "climbing the wall under the bars: ", nullptr, &found.goal);
  if (!climbed.report.solved) return climbed;
  const Scene& scene = env.scene;
  const std::unique_ptr<Environment> hanging =
      legEnvironment(env, climbed.motion.frames.back().jointsWorld[0], scene.goalRoot, scene.goalTolerance);
  const PlanResult swung = planSwingLeg(*hanging, character, params, found.bars, &climbed.motion, seed, searchEnd,
                                        finishEnd, progress);
  if (!swung.report.solved) return unsolvedLeg(seed, why + "from the wall onto the bars: " + swung.report.failureReason, started);
  PlanResult result;
  result.motion = std::move(climbed.motion);
  if (!appendLeg(result.motion, swung.motion))
    return unsolvedLeg(seed, why + "the swing does not start where the climb ended (a broken seam)", started);
  summariseMotion(result.motion, result.report);
  result.report.seed = seed;
  result.report.solved = glm::length(result.motion.frames.back().jointsWorld[0] - scene.goalRoot) <= scene.goalTolerance;
  if (!result.report.solved) result.report.failureReason = why + "the walk after the bars ended outside the goal tolerance";
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace clamber
