#pragma once
// From monkey bars straight onto a climbing wall (docs/swing3d.md, "3D: from the bars onto a
// wall"): a run of bars whose last rung hangs in front of a wall's face, so that the swing
// does not drop and walk on but goes onto the wall and climbs it. The parts, in order:
// 1. the swing up to the last rung, both hands on it (SwingPlanner.h, planSwingToLastRung);
// 2. each foot in turn from hanging onto a jug of the wall ahead, the hands staying on the
//    rung: the nearest pair of foot holds (ClimbPlanner.h, footHold) both legs reach with the
//    hips bent, each foot first in the air above and out from its jug, then onto it (the
//    hanging hips first going back from the wall where a bent knee would meet it: a rung
//    nearer the face);
// 3. each hand in turn from the rung onto a hold of the wall (handHold: hooked from above),
//    the other three limbs kept on their holds by IK: the pair whose stance placePelvis puts
//    the body at most comfortably that climbPosture makes clear; the last posture is that
//    stance's climbPosture, the climb's start;
// 4. from that stance the climb up the wall, the top-out and the walk on, as planClimbLeg
//    makes them (ClimbRoute.h: a leg that arrives on the wall climbs on from its holds); where
//    the last rung is in the upright climbing body's way (nearer the face than 0.7 m) its
//    trunk may lean to pass it on the wall's side (ClimbWall::trunkLean). Solved with the rung
//    0.6 m out; 0.45 m not yet (docs/planner.md).
// Modes follow from the contacts: swing while only the hands hold, climb once a foot is on
// the wall; report.json's segments read walk (reaching up), swing, climb, walk.
//
// Units: metres. Nothing here throws: the finder returns nothing when the bars end elsewhere,
// the leg a report with solved = false and the reason.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "src/legs/climb/ClimbRoute.h"
#include "src/legs/swing/SwingPlanner.h"
#include "src/planner/Planner.h"

namespace clamber {

// The face of a wall ahead is this far beyond the middle of the last rung's grips, along the
// way, for the swing to go onto it: near enough for the feet to reach its jugs from hanging,
// far enough that the hanging body is clear of them.  [m]
constexpr double kRungToFaceMin = 0.2, kRungToFaceMax = 0.9;

// The wall a run of `bars` ends in front of, on the way from `from` to `to`: the nearest of
// findClimbWallsAhead (a top edge of hand holds facing back along the way, a top behind it)
// whose face lies kRungToFaceMin..kRungToFaceMax beyond the middle of the last rung's grips
// and whose top edge is not below them (the wall stands in the bars' way); none otherwise.
std::optional<FoundWall> wallBeyondLastRung(const Environment& environment, const MonkeyBars& bars,
                                            const glm::dvec3& from, const glm::dvec3& to);

// Steps 2 and 3: the frames after `hanging` (both hands on the last rung, the feet free) up
// to all four limbs on the wall's holds, in the climb's first posture (its last frame), with
// contacts into `grasps`; empty with `failure` set when no pair of foot holds or hand holds
// gives clear postures and moves. `alternative` k > 0 gives the (k+1)-th such way onto the
// wall in the order tried (the leg tries the next when the climb from one has no way up).
std::vector<MotionFrame> barsOntoWallFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                            const CollisionWorld& world, const ClimbWall& wall,
                                            const MotionFrame& hanging, int alternative, std::string& failure);

// One leg over the bars and up the wall (steps 1-4) to the scene's goal, from `arrived`'s
// last frame when given (a route's motion so far, standing under the first rung), else from
// the scene's start. `why` prefixes every failure reason.
PlanResult planSwingClimbLeg(const Environment& environment, const CharacterModel& character,
                             const PlannerParams& params, const MonkeyBars& bars, const FoundWall& wall,
                             const Motion* arrived, unsigned long long seed,
                             std::chrono::steady_clock::time_point searchEnd,
                             std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                             const std::string& why);

}  // namespace clamber
