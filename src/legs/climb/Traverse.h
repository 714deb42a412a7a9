#pragma once
// Traversing in `clamber plan` (docs/climb3d.md, "3D climbing: across"): a gap in the ground
// ahead (no ground within 0.5 m below the way's, for 0.5 m or more) beside a wall whose face
// has hand holds over the gap. The humanoid crosses sideways on the wall's holds:
//   1. a walk to a standing place 0.8 m out from the face, 0.35 m before the gap (or the
//      route's last frame, standing there);
//   2. steps round to face the wall (DownClimb.h's stepRound), into the climbing body with the
//      feet on the ground 0.3 m nearer the face;
//   3. the hold sequence across (planHoldSequenceTo, moves checked against the world): its goal
//      both hands on holds within 0.6 m of a point 1.5 m up on the holds' plane in front of
//      the far side's standing place, and both feet on the ground 0.1-0.6 m beyond the gap;
//   4. the hands off the wall (the arms into the walk's), steps round into the first posture of
//      the walk from there to the goal, and that walk.
// Modes follow from the contacts: walk, climb (a hand holds), walk.
//
// Units: metres. Nothing here throws: a part that finds nothing in time gives
// report.solved = false with `why` and the part's reason.

#include <chrono>
#include <optional>
#include <string>

#include "src/legs/climb/ClimbPlanner.h"
#include "src/planner/Planner.h"

namespace clamber {

struct FoundTraverse {
  ClimbWall wall;              // its outward normal (across the way, into the free side)
  glm::dvec3 nearPlace{0.0};   // standing places (pelvis) before and after the gap
  glm::dvec3 farPlace{0.0};
  glm::dvec3 forward{0.0};     // along the way (horizontal, unit)
  double ground = 0.0;         // the ground's height on both sides
  double along = 0.0;          // where the gap starts, from the place it was looked for  [m]
};

// The first gap along the way from `from` to `to` with a wall of hand holds beside it: hand
// holds (pendent or hybrid on an edge) whose normals face across the way (within 17 degrees
// of square to it), 1.0-2.2 m above the ground, within 1.2 m of the line, one at least every
// 0.5 m across the gap; the ground beyond within 0.1 m of the near side's. None when there is
// no such gap.
std::optional<FoundTraverse> findTraverseAhead(const Environment& environment, const glm::dvec3& from,
                                               const glm::dvec3& to, const PlannerParams& params);

// One traverse leg (steps 1-4 above) from `arrived`'s last frame when given (standing at
// nearPlace; its grasps start the leg's), else from the scene's start, to the scene's goal.
PlanResult planTraverseLeg(const Environment& environment, const CharacterModel& character,
                           const PlannerParams& params, const FoundTraverse& found, const Motion* arrived,
                           unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                           std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why);

}  // namespace clamber
