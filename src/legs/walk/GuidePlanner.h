#pragma once
// Two-phase planning for a spatial walker (docs/walk3d.md, "3D: two phases"), after
// hpp-rbprm (Tonneau et al., T-RO 2018): first a guide path for the root, then contacts
// placed along it, one change per step.
//
// 1. Guide: a wavefront from the goal (Dijkstra, 8-connected on a 0.1 m lattice, spread
//    as A* towards the start and stopped there) over the root configurations that are
//    valid for walking — the standing torso's capsules free and a
//    load surface within leg reach below, steps up or down of at most `maxStepRise`, gaps
//    of at most `maxGap` stepped over; and, where the standing body does not fit but the
//    crawling body does, the crawling places, at twice the cost (CrawlGait.h) — then
//    gradient descent on it from the start (the paper's 3.2 descent; this potential has no
//    local minima, so the core's random walks never trigger), then the descended lattice
//    path pulled straight where the straight line stays valid and its corners rounded.
// 2. Contacts: footsteps along the guide, alternating feet, `stepLength` along the travel
//    direction and `stepWidth` across it (no crossed legs), each foot flat on a foothold
//    placed on the load surface under it (heel supported, toe clear); the pelvis follows
//    the guide facing its direction, the posture at every instant by the humanoid's IK;
//    swing arcs raised until the swinging leg is collision-free.
//    Along a crawling stretch of the guide the walk closes its feet, kneels, crawls on
//    hands and knees and stands up again (CrawlPlanner, CrawlGait.h).
// 3. Frames at an even speed of the fastest joint, as in 2D (Smoothing.h's resampling).
//
// Units: metres, radians. Errors: InputError when the start is not a place the character
// can stand (exit 2), PlanningFailure when no walkable route joins start and goal (exit 1);
// a step that finds no valid posture in time returns report.solved = false with the reason.

#include <chrono>

#include "src/planner/Planner.h"

namespace clamber {

// Plans scene start -> goal for a character whose planningStrategy() is GuideThenContacts.
PlanResult planAlongGuide(const Environment& environment, const CharacterModel& character,
                          const PlannerParams& params, unsigned long long seed,
                          std::chrono::steady_clock::time_point searchEnd,
                          std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress);

// The same walk from another standing place than the scene's start: the pelvis at
// `startRoot` (a landing after swinging, SwingPlanner.h). Its errors name start.root.
PlanResult planAlongGuideFrom(const Environment& environment, const CharacterModel& character,
                              const PlannerParams& params, unsigned long long seed, const glm::dvec3& startRoot,
                              std::chrono::steady_clock::time_point searchEnd,
                              std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress);

}  // namespace clamber
