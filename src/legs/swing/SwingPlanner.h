#pragma once
// Swinging in 3D (docs/swing3d.md, "3D swinging"): monkey bars for the humanoid. Where the
// walking guide finds no route (a pit), a run of rungs overhead — pendent holds on their
// undersides, across the way from start to goal, each within a hand-over-hand move of the
// last — may span the gap; or a ledge's lip along the way (pendent holds on a slab's
// underside edge, grasp extraction's lips), traversed hanging: the body faces the lip, the
// hand ahead moves on along it, then the other follows (hands never cross). The motion is
// built move by move, no search:
//   1. standing under the first rung (walk), each hand reaches up onto it in turn; after a
//      route's walk whose last posture cannot (it stands lower than the standing pose, past
//      the rung, or facing ahead beside a lip), the body first steps (DownClimb.h's
//      stepRound) into the standing start 0.1 m before the first grips, facing the way (a
//      lip: the slab), and reaches up from there; or, after a climb that stopped on a wall
//      under the bars (ClimbToSwing.h), from the wall's holds (mode climb) onto the first rung
//      facing the wall (the near hand on its grip, the other beside it), the feet off their
//      jugs, a quarter turn hanging from that rung, the outer hand out to its grip (then on
//      from step 3);
//   2. the pelvis goes under the rung, the feet leave the ground, knees bent (swing);
//   3. hand over hand: one hand at a time travels below the bars from its rung to the one
//      beyond the other hand's, the body hanging below and swinging under the holding hand
//      (a small sway towards it), legs hanging (knees bent over a platform, nearly straight
//      over a pit);
//   4. from the last two rungs, over ground the walker can start from, both hands let go: a
//      drop of the pelvis of at most `maxDrop` (free frames, timed by gravity, no joint more
//      than 9 cm a frame), the feet land on the walker's first footholds, the arms come down;
//   5. the walking planner (GuidePlanner.h) from there to the goal.
// Every posture is exact (contacts by the limb IK), collision-free with contacting ends
// trimmed as verify trims them, within limits, and no joint's path tunnels; consecutive
// postures are at most 8 cm of joint travel apart. Modes follow from contacts: walk while a
// foot is down, swing while only hands hold, free in the drop.
//
// Units: metres, radians. Nothing here throws for a scene without bars: findMonkeyBars
// returns nothing, planSwing a report with solved = false and the reason.

#include <chrono>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "src/planner/Planner.h"

namespace clamber {

struct SwingParams {
  double rungTolerance = 0.06;   // pendent points this close along the way are one rung [m] > 0
  double maxRungGap = 0.5;       // consecutive rungs at most this far apart along the way [m] > 0
  double maxRungLateral = 0.38;  // hand holds at most this far across from the way [m] > 0
  double gripHalfWidth = 0.22;   // hands hold the points nearest this far to either side [m] > 0
  double reachAbovePelvis[2] = {0.85, 1.15};  // rung underside above the standing pelvis [m]
  double hangArmFraction = 0.92; // a hanging arm spans this share of its length at most (0, 1]
  double swayAcross[2] = {0.03, 0.08};  // the body sways this far towards the holding hand
                                        // (the seed picks within the range) [m] >= 0
  double handDip = 0.14;         // a moving hand passes this far below the bars [m] > 0
  double maxDrop = 1.0;          // the pelvis falls at most this far when letting go [m] > 0
  double denseStep = 0.02;       // joint travel between built postures, about [m] > 0
  // A lip traverse: the hands this far apart along the lip when both hold, and the stances
  // (the middle between the hands) this far apart [m] > 0.
  double lipHandGap = 0.2;
  double lipStride = 0.4;
};

// A run of rungs from the start towards the goal: for each rung, the hold each hand takes
// (indices into the environment's grasps: left, right hand). For a lip, each "rung" is a
// stance along it: the hand ahead's hold and the one behind's, lipHandGap apart.
struct MonkeyBars {
  std::vector<std::array<int, 2>> rungs;
  glm::dvec3 forward{1.0, 0.0, 0.0};  // horizontal unit, start to goal
  bool lip = false;                   // a ledge's lip along the way (else rungs across it)
  glm::dvec3 facing{1.0, 0.0, 0.0};   // a lip: horizontal unit, the hanging body faces the slab
};

// The rungs overhead from the scene's start (the first within arm's reach of the standing
// pelvis) towards its goal, while each is within maxRungGap of the last; nothing when fewer
// than three rungs, or when the last is not beyond the first by at least a metre. Without
// such rungs, a lip overhead along the way: pendent holds facing down and out (a slab's
// underside edge) in a line from within reach of the start, each within 0.3 m of the last,
// a metre and three stances at least.
std::optional<MonkeyBars> findMonkeyBars(const Environment& environment, const SwingParams& params = {});

// The same from another standing place towards another goal than the scene's.
std::optional<MonkeyBars> findMonkeyBars(const Environment& environment, const glm::dvec3& startRoot,
                                         const glm::dvec3& goalRoot, const SwingParams& params = {});

// Monkey bars a route from `from` towards `to` meets: the nearest rung ahead (0.4 m or more,
// near the way) within a standing reach of the ground under it, and `entry`, the standing
// place 0.1 m before it (the pelvis `pelvisHeight` above that ground) from which
// findMonkeyBars finds a run of them. `along` is the rung's distance ahead of `from`.
struct BarsAhead {
  glm::dvec3 entry{0.0};
  double along = 0.0;
  MonkeyBars bars;
};
std::optional<BarsAhead> findMonkeyBarsAhead(const Environment& environment, const glm::dvec3& from,
                                             const glm::dvec3& to, double pelvisHeight,
                                             const SwingParams& params = {});

// Where the walk after the bars' drop starts: the pelvis at the walking height over the
// ground below the last hang; none when there is no ground within reach of a drop.
std::optional<glm::dvec3> swingLandingRoot(const Environment& environment, const CharacterModel& character,
                                           const PlannerParams& params, const MonkeyBars& bars,
                                           const SwingParams& swing = {});

// One swinging leg: the steps above from `arrived`'s last frame when given (a route's motion
// so far, standing under the first rung on both feet; its grasps are the start of the leg's,
// and the leg's motion begins with that frame), else from the scene's start; then the walk
// to the scene's goal.
PlanResult planSwingLeg(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                        const MonkeyBars& bars, const Motion* arrived, unsigned long long seed,
                        std::chrono::steady_clock::time_point searchEnd,
                        std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                        const SwingParams& swing = {});

// Steps 1-3 only, from `arrived`'s last frame when given (as planSwingLeg), else from the
// scene's start: the motion ends hanging with both hands on the last rung, no drop, no walk
// (a swing onto a wall goes on from there: SwingToClimb.h). report.solved when it is built;
// the scene's goal is not its end.
PlanResult planSwingToLastRung(const Environment& environment, const CharacterModel& character,
                               const PlannerParams& params, const MonkeyBars& bars, const Motion* arrived,
                               unsigned long long seed, std::chrono::steady_clock::time_point finishEnd,
                               const ProgressSink& progress, const SwingParams& swing = {});

// Plans start -> goal over the bars and then walking (the humanoid). searchEnd bounds the
// walk after the landing as it bounds planAlongGuide.
PlanResult planSwing(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                     const MonkeyBars& bars, unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                     std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                     const SwingParams& swing = {});

}  // namespace clamber
