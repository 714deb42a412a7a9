#pragma once
// Scrambling onto a rounded top in `clamber plan` (docs/planner.md, "3D scrambling onto a
// boulder"): where walking has no route and no wall with hand holds or bars is found, an
// obstacle whose top is 0.8-1.7 m above the ground at its foot — a boulder, a rock — is
// scrambled up on its own surface. The parts, in order:
// 1. The obstacle (findScramble): the ground under the goal 0.8-1.7 m above the ground under
//    the start, and the surface along the straight way rising from the one to the other.
// 2. The walk to its foot (planAlongGuide): a standing place 0.35-0.7 m before its face, the
//    nearest the walker reaches.
// 3. The scramble: holds made from the surface itself along the way — surface points whose
//    normal is within the friction cone (60 degrees of up, the grasp extraction's
//    frictionConeDeg; the push of a hand or a foot lies inside it) — both hands onto the
//    flank or the top, then a gait of one limb at a time (hands, then feet), each limb to the
//    furthest point ahead it reaches with the body placed for its holds (upright over level
//    feet, along the surface off it, pressed up over the hands, or near where it was), each
//    move lifted off the surface; feet stay behind the hands. Where the feet find no hold in
//    reach from the ground, a press-up on the hands (the climbing top-out's): the feet let go
//    and hang, the pelvis rises above the hands, then the feet go onto the flank's holds.
//    It ends when both feet are within 25 degrees of level and 0.3 m of the top's height and
//    a walk on to the goal sets off just ahead of them.
// 4. Stand up: the hands off, the body up over the feet (straight or through a crouch),
//    each foot onto the walk on's first footholds, into the walk's first posture
//    (ClimbPlanner.h's keyed postures: holdKey, keyedFrames); then the walk on to the goal.
// Modes follow from the contacts: walk while only feet hold, climb while a hand does.
//
// Not yet: a scramble as a later leg of a route (only from the scene's start), and down.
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
};

// The obstacle a scramble from the scene's start to its goal would go up, or none.
std::optional<FoundScramble> findScramble(const Environment& environment);

// Plans start -> goal up `found` (the steps above). `why` prefixes every failure reason.
PlanResult planScrambleRoute(const Environment& environment, const CharacterModel& character,
                             const PlannerParams& params, const FoundScramble& found, unsigned long long seed,
                             std::chrono::steady_clock::time_point searchEnd,
                             std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                             const std::string& why);

}  // namespace clamber
