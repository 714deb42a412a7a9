#pragma once
// Scrambling onto a rounded top in `clamber plan` (docs/climb3d.md, "3D scrambling onto a
// boulder"): where walking has no route and no wall with hand holds or bars is found, an
// obstacle whose top is 0.45-1.7 m above the ground at its foot — a boulder, a rock, a rise
// too high for the walker's high step (0.42 m) — is scrambled up on its own surface. The parts:
// 1. The obstacle (findScramble): the ground under the goal 0.45-1.7 m above the ground under
//    the start, and the surface along the straight way rising from the one to the other.
// 2. The walk to its foot (planAlongGuide) and steps (DownClimb.h's stepRound) into a standing
//    start: the standing pose facing the way, its pelvis back from the top's near rim by a
//    standing hand's reach across at the top's height — the same first posture however and
//    wherever the walk arrives (a walk's last stride, its arms' swing, made the gait fail).
// 3. The scramble: holds made from the surface itself along the way — surface points whose
//    normal is within the friction cone (60 degrees of up, the grasp extraction's
//    frictionConeDeg; the push of a hand or a foot lies inside it) — both hands onto the
//    flank or the top, then a gait of one limb at a time (hands, then feet), each limb to the
//    furthest point ahead it reaches with the body placed for its holds (upright over level
//    feet, along the surface off it, pressed up over the hands, or near where it was), each
//    move lifted off the surface; feet stay behind the hands. On a top lower than 1.0 m the hands
//    go at most 0.45 m past its near rim (docs/climb3d.md, "Rises of 0.45-1.0 m"); the
//    standing start is tried up to 0.35 m further back (a rim slanting across the way), and
//    with its knees bent 4-8 cm where the straight legs miss the ground. Where the feet find no hold in
//    reach from the ground, a press-up on the hands (the climbing top-out's): the feet let go
//    and hang, the pelvis rises above the hands, then the feet go onto the flank's holds.
//    It ends when both feet are within 25 degrees of level and 0.3 m of the top's height and
//    a walk on to the goal sets off just ahead of them.
// 4. Stand up: the hands off, the body up over the feet (straight or through a crouch),
//    each foot onto the walk on's first footholds, into the walk's first posture
//    (ClimbPlanner.h's keyed postures: holdKey, keyedFrames); then the walk on to the goal.
// Modes follow from the contacts: walk while only feet hold, climb while a hand does.
//
// As a leg of a route (RoutePlanner.h): findScrambleAhead finds the obstacle from any place
// on the way, planScrambleLeg starts from the route's last frame near its foot.
//
// Not yet: down the far side.
//
// Units: metres. Errors as planMotion's: report.solved = false (with the reason) when a part
// finds nothing in time.

#include <chrono>
#include <optional>
#include <string>

#include "src/planner/Planner.h"

namespace clamber {

struct FoundScramble {
  glm::dvec3 forward{1.0, 0.0, 0.0};  // horizontal, unit: start -> goal
  double ground = 0.0;                // ground under the start
  double top = 0.0;                   // ground under the goal (the top)
  double face = 0.0;                  // how far along the way the surface first rises 0.3 m [m]
  glm::dvec3 from{0.0};               // where the way was looked along from (`face` is measured
                                      // from it; the scene's start for findScramble)
};

// The obstacle a scramble from the scene's start to its goal would go up, or none.
std::optional<FoundScramble> findScramble(const Environment& environment);

// An obstacle a route from `from` towards `to` meets: the first place along the straight way
// where the surface stands 0.3 m above the ground under `from` (the face), its top the
// highest surface within 1.5 m beyond, 0.45-1.7 m above that ground; none when the first rise
// is lower or higher (a hill, a wall) or the top gives no standing place. `entry` is where
// the route's walk to it ends (a step short of the scramble's standing start, `pelvisHeight`
// above the ground), `exit` a place on the top 0.3 m on from where it first comes within
// 0.1 m of its height (where a route looks for its next obstacle), `along` the face's
// distance from `from` [m].
struct ScrambleAhead {
  FoundScramble found;
  glm::dvec3 entry{0.0}, exit{0.0};
  double along = 0.0;
};
std::optional<ScrambleAhead> findScrambleAhead(const Environment& environment, const CharacterModel& character,
                                               const glm::dvec3& from, const glm::dvec3& to, double pelvisHeight);

// Plans start -> goal up `found` (the steps above). `why` prefixes every failure reason.
PlanResult planScrambleRoute(const Environment& environment, const CharacterModel& character,
                             const PlannerParams& params, const FoundScramble& found, unsigned long long seed,
                             std::chrono::steady_clock::time_point searchEnd,
                             std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                             const std::string& why);

// The same from `arrived`'s last frame when given (a route's motion so far, standing near the
// obstacle's foot; its grasps start the leg's, and the leg's motion begins with that frame):
// no walk to the foot, the steps into the standing start from there.
PlanResult planScrambleLeg(const Environment& environment, const CharacterModel& character,
                           const PlannerParams& params, const FoundScramble& found, const Motion* arrived,
                           unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                           std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why);

}  // namespace clamber
