#pragma once
// Small shared pieces of the humanoid's route legs (RoutePlanner.h, ClimbRoute.h,
// SwingPlanner.h): a copy of the environment with other ends for one leg, the ground under a
// point, joining one leg's motion onto the route's, and the result of a leg that failed.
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

// An unsolved result: `reason` as its failure reason, plan_seconds counted from `started`.
PlanResult unsolvedLeg(unsigned long long seed, const std::string& reason,
                       std::chrono::steady_clock::time_point started);

}  // namespace clamber
