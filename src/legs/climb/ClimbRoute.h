#pragma once
// Climbing in `clamber plan` (docs/climb3d.md, "3D climbing"): where the walking guide finds
// no route, a wall between start and goal is climbed. The parts, in order:
// 1. The wall (findClimbWall): the top edge is where the goal's ground ends towards the
//    start — hand holds (pendent or hybrid grasps) on an edge at the height of the ground
//    under the goal, their normals' horizontal part towards the start (the wall's outward
//    normal); the one nearest the straight line from start to goal.
// 2. The climb: from the start standing at the wall's foot — or, when it stands further out
//    than 1.2 m, from where the walking planner (planAlongGuide) takes it first: a standing
//    place 0.8 m out whose hold sequence exists by reach — the arms up (out to the sides and
//    overhead after a walk), a step of each foot up to the wall, the hold sequence up the wall
//    (planHoldSequence, moves checked against the world) and its frames (climbFrames).
// 3. The top-out (a 3D mantle): from both hands on the top edge, the feet off their holds,
//    a press-up (the pelvis 0.3-0.5 m above the hands, off the wall, the torso bent over the
//    top at the waist, the feet hanging), each foot in turn up in front of the face and over
//    the edge onto the top beside the hands, the hands off, the pelvis forward over the feet
//    (a crouch), stand: keyed postures joined by keyedFrames, tried with either foot first.
// 4. The walk on from the top to the goal (planAlongGuide from a standing place on the top,
//    0.3 m in from the edge, nearer when its first foothold would be more than 0.315 m in:
//    a foot comes up over the edge no further); the top-out ends in that walk's first
//    posture, on its footholds.
// In a route of several legs (RoutePlanner.h) the wall is one found ahead (findClimbWallsAhead,
// wallFoot) and the climb a leg (planClimbLeg): from the route's last frame at the wall's
// foot, its walk on to the next leg's start.
// Modes follow from the contacts: walk while only the feet hold, climb while a hand does;
// report.json's segments read walk, climb, walk.
//
// Down-climbing is this climb played backwards (DownClimb.h); traversing a wall over a gap
// is Traverse.h. Not yet: a start nearer the face than 0.4 m is refused.
//
// Units: metres. Errors as planMotion's: PlanningFailure when there is no wall to climb
// (with the walking guide's reason), report.solved = false when a part finds nothing in time.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "src/legs/climb/ClimbPlanner.h"
#include "src/planner/Planner.h"

namespace clamber {

struct FoundWall {
  ClimbWall wall;
  glm::dvec3 edge{0.0};         // the top edge's hold nearest the line from start to goal
  double startGround = 0.0;     // ground height under the start and under the goal (the top)
  double topGround = 0.0;
};

// The wall a climb from scene start to goal would go up, or none: the ground under the goal
// at least 1 m above the ground under the start, and a top edge as above.
std::optional<FoundWall> findClimbWall(const Environment& environment);

// The walls a route from `from` towards `to` meets, nearest first along the way: top edges
// (hand holds on an edge facing back along the way, within 1 m of the straight line) with a
// top to stand on behind them and ground 1 m or more lower 0.8 m out in front (the foot's
// ground, startGround); one per wall, its edge hold the nearest the line.
std::vector<FoundWall> findClimbWallsAhead(const Environment& environment, const glm::dvec3& from,
                                           const glm::dvec3& to);

// The walls a route from `from` towards `to` climbs down, nearest first: as above, but top
// edges facing along the way whose top is the ground under `from` (within 0.05 m), with ground
// 1 m or more lower 0.8 m out in front (startGround: the foot of the wall, where the climb
// down ends).
std::vector<FoundWall> findDownClimbsAhead(const Environment& environment, const glm::dvec3& from,
                                           const glm::dvec3& to);

// Where a climb of `found` starts standing: the pelvis at the walking height 0.8 m out from
// the face, in front of the top edge's hold or up to 0.6 m beside it, the first from which a
// hold sequence up the wall exists by reach alone (planHoldSequence within its expansions,
// about a tenth of a second each on the bundled walls); none when no such place has one or
// `searchEnd` passes first.
std::optional<glm::dvec3> wallFoot(const Environment& environment, const CharacterModel& character,
                                   const FoundWall& found, const PlannerParams& params,
                                   std::chrono::steady_clock::time_point searchEnd);

// `key` with both arms out to the sides (the shoulder coordinates of the humanoid; a character
// without them unchanged): `high`, nearly overhead, else about level with the shoulders. The
// lead-in raises the arms this way, a lower-off (LowerOff.h) lowers them: in front, they would
// sweep the face.
ClimbKey armsAside(const CharacterModel& character, const ClimbKey& key, bool high);

// The lead-in to a climb (step 2 above): from `standing` (both feet on the ground, hands free,
// the pelvis at `standPelvis`, facing the wall) — the arms first raised out to the sides and
// overhead into the climbing body's when `raiseArms` (after a walk) — a step of each foot onto
// `first`'s footholds nearer the wall, then into `firstPosture` (the climb's first, at
// `first`). The frames after standing's, or empty with `failure` set.
std::vector<MotionFrame> leadInFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                      const CollisionWorld& world, const ClimbWall& wall, const ClimbKey& standing,
                                      bool raiseArms, const glm::dvec3& standPelvis, const ClimbStance& first,
                                      const Config& firstPosture, std::string& failure);

// The top-out (step 3 above): the frames after `hang` (both hands on the top edge; the feet on
// holds, or holding nothing and hanging below a smooth face) up to `stand` (standing on the top
// on its footholds; its posture last), tried with either foot first and three leans of the
// crouch, then (none clear) with the feet hung near the wall in more and more of the keys
// rising to the press-up (legs kept on the wall's side of a rung in front of it); empty when
// none is clear or once `deadline` has passed.
std::vector<MotionFrame> topOutFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                      const CollisionWorld& world, const ClimbWall& wall, const ClimbKey& hang,
                                      const ClimbKey& stand, std::chrono::steady_clock::time_point deadline);

// One climbing leg up `found` and on from its top to the scene's goal (steps 2-4 above),
// starting from `arrived`'s last frame when given — a route's motion so far, standing at the
// wall's foot (wallFoot); its grasps are the start of the leg's — else from the scene's start.
// The leg's motion begins with that frame. `why` prefixes every failure reason. Given
// `walkOnStart`, a solved leg sets it to the index of the walk on's first frame (the
// top-out's last: standing on the top; DownClimb.h climbs down by the frames before it). Given
// `stopOnWall`, the climb ends on the wall with both hands at that goal (planHoldSequenceTo):
// no top-out, no walk on (a climb onto bars over the face, ClimbToSwing.h).
PlanResult planClimbLeg(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                        const FoundWall& found, const Motion* arrived, unsigned long long seed,
                        std::chrono::steady_clock::time_point searchEnd,
                        std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                        const std::string& why, std::size_t* walkOnStart = nullptr,
                        const ClimbGoal* stopOnWall = nullptr);

// Plans start -> goal over a wall for the humanoid (the steps above). `walkingFailure` is
// the walking guide's reason, thrown again (PlanningFailure) when there is no wall.
PlanResult planClimbRoute(const Environment& environment, const CharacterModel& character,
                          const PlannerParams& params, unsigned long long seed,
                          std::chrono::steady_clock::time_point searchEnd,
                          std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                          const std::string& walkingFailure);

}  // namespace clamber
