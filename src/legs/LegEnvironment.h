#pragma once
// Small shared pieces of the humanoid's route legs (RoutePlanner.h, ClimbRoute.h,
// SwingPlanner.h): a copy of the environment with other ends for one leg, the ground under a
// point, a walking stretch of a leg, joining one leg's motion onto the route's, a finished
// leg's report, and the result of a leg that failed.
//
// Units: metres. Nothing here throws except Environment's own construction errors.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "src/motion/Motion.h"
#include "src/planner/Planner.h"
#include "src/scene/Environment.h"

namespace clamber {

// The height of the first surface straight below `p`, within `depth` (bisection of segment
// hits, to about a micrometre), or none.
std::optional<double> surfaceBelow(const CollisionWorld& world, const glm::dvec3& p, double depth);

// A copy of `environment` (its mesh, a collision world of its own, its grasps; no field)
// whose scene starts at `start` and ends at `goal` within `tolerance`.
std::unique_ptr<Environment> legEnvironment(const Environment& environment, const glm::dvec3& start,
                                            const glm::dvec3& goal, double tolerance);

// Appends `leg` to `route`: a leg planned from route's last frame, whose grasps begin with
// all of route's (its own appended after them) and whose first frame is route's last (the
// seam: the same configuration and contacts). Returns false, route unchanged, when not.
bool appendLeg(Motion& route, const Motion& leg);

// One walking stretch of a leg: planAlongGuide (GuidePlanner.h) on `leg`, its time ends and
// seed the route's. When it finds no solved motion (or throws), the result is empty and
// `failure` says "`what`: why".
std::optional<PlanResult> walkStretch(const Environment& leg, const CharacterModel& character,
                                      const PlannerParams& params, unsigned long long seed,
                                      std::chrono::steady_clock::time_point searchEnd,
                                      std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                                      const std::string& what, std::string& failure);

// Fills result.report from result.motion once a leg's frames are all in: the summary
// (summariseMotion), the seed, solved when the last frame's root lies within the scene's goal
// tolerance (else `unreached` is the failure reason), plan_seconds counted from `started`.
void finishLegReport(PlanResult& result, const Scene& scene, unsigned long long seed, const std::string& unreached,
                     std::chrono::steady_clock::time_point started);

// An unsolved result: `reason` as its failure reason, plan_seconds counted from `started`.
PlanResult unsolvedLeg(unsigned long long seed, const std::string& reason,
                       std::chrono::steady_clock::time_point started);

}  // namespace clamber
