#pragma once
// Climbing down a wall in `clamber plan` (docs/climb3d.md, "3D climbing: down"): a way that goes
// over an edge too high to step or drop off, with holds below on its face (ClimbRoute.h's
// findDownClimbsAhead). The rule: a climb that holds still at every posture is as good played
// backwards, so the way down is the climb up the same face played in reverse —
//   1. a walk on the top to a turning place 0.6 m in from the edge (or the route's last frame,
//      standing there), and steps round on the spot until the back is to the drop, standing
//      where the top-out of a climb up would end (0.3 m in from the edge);
//   2. the climb up from the wall's foot (ClimbRoute.h's planClimbLeg from wallFoot, its walk
//      on to a place 1 m in on the top), from the top-out's last frame back to its first: the
//      crouch, the hands onto the edge, each foot in turn back over the edge and down the face,
//      the pelvis lowered below the hands, the feet onto jugs, then the hold sequence down
//      (feet first onto lower holds, the hands following), both feet onto the ground at the
//      wall's foot, the arms down;
//   3. steps round again, away from the wall, into the first posture of a walk from the wall's
//      foot to the goal, and that walk.
// Every frame is a frame of a plan verify passes forwards (contacts, continuity and collision
// read the same backwards); the ends join as a route's legs join (appendLeg).
//
// Units: metres. Nothing here throws: a part that finds nothing in time gives
// report.solved = false with `why` and the part's reason.

#include <chrono>
#include <string>
#include <vector>

#include "src/legs/climb/ClimbPlanner.h"
#include "src/legs/climb/ClimbRoute.h"
#include "src/planner/Planner.h"

namespace clamber {

// Where a climb down `found` starts standing on the top (a route's walk there ends within
// 0.1 m of it): 0.6 m in from the top edge's hold, at the walking pelvis height.
glm::dvec3 downClimbEntry(const FoundWall& found, const PlannerParams& params);

// The frames that take a standing humanoid from `from` to `to` (both feet on the ground in
// each, no hand holding): steps of one foot at a time, alternating, the body turning and
// moving a share of the way with each (at most 60 degrees and 0.25 m a pair of steps), each
// foot set down under its hip on a foothold appended to `grasps`, its last step onto to's;
// to's posture last, from's not included. Tried leading with either foot; empty when neither
// is clear of `world`.
std::vector<MotionFrame> stepRound(std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                   const CollisionWorld& world, const ClimbKey& from, const ClimbKey& to);

// A standing key: standingPose at `pelvis` facing `facing`, each sole on a foothold (appended
// to `grasps`) on the ground under it, the hands free. False when a sole has no ground within
// 0.3 m of it or the posture is not clear of `world`.
bool standingKey(std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                 const glm::dvec3& pelvis, const glm::dvec3& facing, ClimbKey& key);
// standingKey over the ground below (place.x, place.z): the pelvis the pose's own height above
// its soles, less `lowerBy` [m] (the knees bent that much). False (grasps as they were) where
// there is no ground within 1 m below `place` or the posture is not clear.
bool standOnGround(std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                   const glm::dvec3& place, const glm::dvec3& facing, ClimbKey& key, double lowerBy = 0.0);

// Appends `part`'s own grasps (those after the environment's first `shared`: a walk's
// footholds) to `grasps`, its frames' contacts renumbered to match.
void absorbGrasps(std::vector<GraspPoint>& grasps, Motion& part, std::size_t shared);

// One leg down `found` (steps 1-3 above) from `arrived`'s last frame when given (a route's
// motion so far, standing at downClimbEntry; its grasps start the leg's), else from the scene's
// start on the top, to the scene's goal. The leg's motion begins with that frame.
PlanResult planDownClimbLeg(const Environment& environment, const CharacterModel& character,
                            const PlannerParams& params, const FoundWall& found, const Motion* arrived,
                            unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                            std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                            const std::string& why);

}  // namespace clamber
