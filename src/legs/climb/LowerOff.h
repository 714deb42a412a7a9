#pragma once
// Lowering off a smooth ledge in `clamber plan` (docs/climb3d.md, "3D lowering off a ledge";
// issues 9 and 11): a way that goes over an edge too high to step down, whose face has no holds
// to climb down (a face with holds is DownClimb.h's), and whose ground below is within a drop of
// a full hang from the rim. As a person does it:
//   1. a walk on the top to a turning place 0.6 m in from the edge, and steps round on the spot
//      (DownClimb.h's stepRound) until the back is to the drop, standing 0.28 m in from the edge;
//   2. the top-out of a climb (ClimbRoute.h's topOutFrames) played backwards: the crouch, both
//      hands onto the rim, each foot in turn back over the edge and down in front of the face,
//      the pelvis lowered from the press-up to a hang below the hands, the feet hanging free;
//   3. lowering on the hands to a full hang facing the wall, the arms straight, the legs hanging
//      straight, the body off the face (the knees and toes clear of it); below a rim of about
//      2.1 m the hang is on bent arms, the pelvis 0.12 m above the landing's at least (a
//      shorter fall would put the straight legs into the ground);
//   4. the drop: both hands let go, the body falls from rest at g (Fall3d.h: frame k at
//      g (k/fps)^2 / 2 below the hang, a fall the motion's rate can show), at most `maxDrop`
//      (1 m) of the pelvis, drifting off the face, landing on both feet facing the wall, the
//      knees absorbing it; up from the crouch, the arms down by the sides;
//   5. steps round towards the way on, and the walk from there to the goal (or the next leg).
// A rim of 1.0-1.67 m (lowersToStand: too high to step off, too low to hang from) is lowered
// to stand instead of 3-4: the top-out backwards ends in a low hang whose free feet are just
// above the ground; each foot goes down onto it, the hands leave the rim and the arms come down
// out to the sides, standing; no fall (docs/locomotion.md, "Rims in 3D: a rule over heights").
// Every frame is a posture within joint limits and clear of the world (contacting ends trimmed
// as verify trims them); modes follow from contacts: walk, climb while a hand holds, free in
// the fall, walk.
//
// Units: metres. Nothing here throws: a part that finds nothing gives report.solved = false
// with `why` and the part's reason.

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "src/legs/climb/ClimbRoute.h"
#include "src/planner/Planner.h"

namespace clamber {

struct LowerOffParams {
  double maxDrop = 1.0;        // the pelvis falls at most this far after letting go [m] > 0
  double handGap = 0.36;       // the hands this far apart on the rim, about (shoulder width) [m] > 0
  double entryIn = 0.6;        // the turning place on the top, in from the edge [m] > 0
  double standIn = 0.28;       // where the back-to-the-drop stand is, in from the edge (<= 0.315:
                               // a foot comes over an edge no further) [m] > 0
  double faceHoldLateral = 1.0;  // a hold this near the way on the face below makes it a climb down [m]
  double minDepth = 1.0;       // shallower: a step-off (StepOff.h's maxDepth) [m]
};

// A rim to lower off: the edge (as a down-climb's: FoundWall, its outward normal along the way,
// topGround the ground the way stands on), the rim holds the hands take, and the ground under
// the hang.
struct FoundLowerOff {
  FoundWall wall;
  std::array<int, 2> hands{-1, -1};  // the environment's grasps for the left and the right hand
  double landingGround = 0.0;        // the ground's height below the hang [m]
  // A rim lower than the standing shoulders plus a quarter metre (1.0-1.67 m): no hang, the
  // feet come down the face onto the ground with the hands on the rim (lowered to stand).
  bool lowersToStand = false;
  double along = 0.0;                // the edge's distance ahead of where it was looked for from [m]
};

// The rims a route from `from` towards `to` lowers off, nearest first: the down-climb's edges
// (ClimbRoute.h's findDownClimbsAhead: hand holds on an edge facing along the way, the top the
// ground under `from`, ground 1 m or more lower in front) whose
//   - ground straight below the hang (0.3 m out) lies more than `minDepth` (1 m) lower (less:
//     a step-off) and no lower than a full hang's feet plus `maxDrop` (deeper: no lower-off);
//     above the standing shoulders plus a quarter metre (a standing person's hands not above
//     its head on the rim) it is lowered to stand (`lowersToStand`), not hung from;
//   - face carries no hand or foot hold (pendent or hybrid, facing out) between 0.1 m above
//     that ground and 0.1 m below the rim, within `faceHoldLateral` of the edge hold;
//   - rim has two holds for the hands about handGap apart, each within 0.35 m of the edge hold.
// The full hang's depths come from `character`'s standing posture (shoulder height, arm length).
std::vector<FoundLowerOff> findLowerOffsAhead(const Environment& environment, const CharacterModel& character,
                                              const glm::dvec3& from, const glm::dvec3& to,
                                              const LowerOffParams& lower = {});

// Where a lower-off starts standing on the top (a route's walk there ends within 0.1 m of it):
// entryIn in from the edge between the hands, at the walking pelvis height.
glm::dvec3 lowerOffEntry(const Environment& environment, const FoundLowerOff& found, const PlannerParams& params,
                         const LowerOffParams& lower = {});

// Where the walk on starts after the landing: the pelvis at the walking height over the ground
// below the hang (the hands' middle 0.3 m out from the rim).
glm::dvec3 lowerOffLanding(const Environment& environment, const FoundLowerOff& found, const PlannerParams& params);

// One leg off `found` (steps 1-5 above) from `arrived`'s last frame when given (a route's motion
// so far, standing at lowerOffEntry; its grasps start the leg's), else from the scene's start
// on the top, to the scene's goal. The leg's motion begins with that frame.
PlanResult planLowerOffLeg(const Environment& environment, const CharacterModel& character,
                           const PlannerParams& params, const FoundLowerOff& found, const Motion* arrived,
                           unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                           std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why, const LowerOffParams& lower = {});

}  // namespace clamber
