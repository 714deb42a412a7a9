#pragma once
// Climb -> swing with no walk between (docs/route3d.md, "3D: the route, leg by leg"): monkey
// bars whose first rung is out of a standing reach but over a climbing wall's face — within
// 0.9 m out from it, above its top hand holds. The climb (ClimbRoute.h, planClimbLeg) stops on
// the wall with both hands about an arm's length below the first rung (no top-out); from that
// frame both hands go onto the first rung facing the wall, the feet leave their jugs, the body
// turns a quarter turn hanging and the outer hand moves out to its grip; then the swing goes
// on as from standing (SwingPlanner.h: hand over hand, the drop, the walk to the goal); on
// rungs within an arm of the wall's holds the near hand hangs one hold further from the face.
// report.json's segments read walk, climb (…), swing, free, walk (wallbars3d: 10 of 10
// seeds, docs/route3d.md "Climb → swing, solved").
//
// Not yet: such an obstacle after another (only a route's first obstacle is looked for this
// way: RoutePlanner.cpp).
//
// Units: metres. Nothing here throws: a scene without such bars gets no WallUnderBars, a leg
// that fails a report with solved = false and the reason.

#include <chrono>
#include <optional>
#include <string>

#include "src/legs/climb/ClimbRoute.h"
#include "src/legs/swing/SwingPlanner.h"

namespace clamber {

struct WallUnderBars {
  MonkeyBars bars;   // found from under the first rung (findMonkeyBars)
  FoundWall wall;    // its edge the top hand hold under the first rung
  ClimbGoal goal;    // where the climb stops: both hands this near a point below the rung
};

// Bars ahead of `from` on the way to `to` whose first rung is above a standing reach of the
// ground under `from` (pelvis `pelvisHeight` above it) and over a wall's face of hand holds as
// above; the nearest first rung wins. None when there is no such pair.
std::optional<WallUnderBars> findWallUnderBars(const Environment& environment, const glm::dvec3& from,
                                               const glm::dvec3& to, double pelvisHeight);

// The climb from the scene's start up to under the bars, then the swing and the walk on to
// the scene's goal. `why` prefixes every failure reason.
PlanResult planClimbToSwing(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                            const WallUnderBars& found, unsigned long long seed,
                            std::chrono::steady_clock::time_point searchEnd,
                            std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                            const std::string& why);

}  // namespace clamber
