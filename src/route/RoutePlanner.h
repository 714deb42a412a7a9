#pragma once
// The humanoid's route (docs/route3d.md, "3D: the route, leg by leg"): start -> goal as a
// chain of legs, each starting exactly where the one before ended.
//   1. Walking (the walking guide, crawling where it marks crawling places) straight to the
//      goal when it has a route: the whole plan, as planAlongGuide makes it.
//   2. Else the obstacles along the way, found one after another from the start: at each
//      place the nearest ahead of a wall with holds to climb (ClimbRoute.h: findClimbWallsAhead,
//      the first whose foot has a hold sequence in reach) and monkey bars overhead
//      (SwingPlanner.h: findMonkeyBars here, findMonkeyBarsAhead further on), and an edge of
//      the ground it stands on with holds down its face (ClimbRoute.h: findDownClimbsAhead);
//      the next place is where that obstacle's leg ends (the top behind the wall's edge, the
//      landing below the last rung, the foot of the wall climbed down). With none, bars out
//      of a standing reach over a wall's face (ClimbToSwing.h): up the wall straight onto
//      them, no walk between. A leg that fails makes the route try the next way on from
//      where that leg started (the legs after it found again), before the search's end.
//   3. The legs in order: a climb (walk to the wall's foot, climb, top-out), a climb down
//      (DownClimb.h: walk to 0.6 m from the edge, step round, climb down, step round) or a
//      swing (walk to under the first rung, hand over hand, drop), each followed by a walk to
//      the next obstacle's start — the wall's foot, the place behind the edge or under the
//      first rung, within 0.1 m — or to the goal. A leg starts from the last frame of the motion so far (the same configuration
//      and contacts: no jump across the seams); a single leg from the start is planned by its
//      own planner on the scene itself, exactly as before the chain.
// The time limit (searchEnd, finishEnd) and the seed are the whole route's: every leg gets
// them. Modes follow from the contacts as in each leg (walk, crawl, climb, swing, free).
//
// Errors: PlanningFailure (exit 1) with the walking guide's reason when walking has no route
// and no obstacle along the way has a leg; a leg that fails, with no other way on that
// succeeds, gives report.solved = false and "leg k of n (what it was): why", each other way
// tried appended ("; then …").

#include <chrono>

#include "src/planner/Planner.h"

namespace clamber {

PlanResult planRoute(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                     unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                     std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress);

}  // namespace clamber
