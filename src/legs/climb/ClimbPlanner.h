#pragma once
// Climbing in 3D, phase 1 (docs/climb3d.md, "3D climbing"): a guide over contact
// configurations. Where the walking guide (GuidePlanner.h) searches root positions, this one
// searches *stances* — which hold each hand and foot is on — over the scene's grasp points,
// one limb moving at a time, each stance with a pelvis placed off the wall where every held
// limb reaches its hold. Phase 2 (not yet: docs/planner.md) turns the stances into postures
// with the humanoid's limb IK and the climb heuristics, and the moves between them into
// frames.
//
// Units: metres. Nothing here throws: a search that finds no sequence within its budget
// returns an empty vector.

#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Collision.h"
#include "geometry/Grasps.h"
#include "src/character/Character.h"
#include "src/motion/Motion.h"

namespace clamber {

struct ClimbParams {
  // The pelvis stands this far off the mean of its holds, along the wall's outward normal:
  // the body kept off the wall (a torso radius and a bit; jugs stand 0.12 m out).  [m] > 0
  double standOff = 0.30;
  // A held limb spans at most this share of its length (root joint to effector).  (0, 1]
  double reachFraction = 0.95;
  // Its most comfortable span (the "comfy limbs" heuristic: discomfort grows from here), for
  // arms and for legs: legs nearly straight keep the knees off the wall below.  (0, 1]
  double comfyFraction = 0.75, comfyLegFraction = 0.88;
  // A moving limb's hold moves at most this far.  [m] > 0
  double maxHoldMove = 0.70;
  // Two hands (or two feet) hold points at least this far apart.  [m] >= 0
  double minLimbGap = 0.12;
  // Feet stay at least this far below the lower held hand (body upright, head up).  [m]
  double footBelowHand = 0.50;
  // Weighted A*: the height still to climb counts this many times (greedy towards the top;
  // 1 would be optimal and slow: many stances cost nearly the same).  >= 1
  double greed = 3.0;
  // Search budget: stances expanded.
  int maxExpansions = 40000;
  // Postures per limb move (climbMove's steps) when the search checks its moves.  >= 1
  int moveSteps = 12;
  // With the collision world, each checked move must also be one climbFrames can make
  // continuous (its blends clear; slower). Off for a climb from the ground, whose sequences
  // are continuous as found; on for a climb from a stance on the wall (SwingToClimb.h).
  bool continuousMoves = false;
};

// Which grasp each effector holds (index into the grasp list, -1 free) and the pelvis that
// holds them all within reach.
struct ClimbStance {
  std::array<int, kEffectorCount> hold{-1, -1, -1, -1};
  glm::dvec3 pelvis{0.0};
  int moved = -1;            // the effector whose hold changed from the previous stance; -1 first
  double discomfort = 0.0;   // sum over held limbs of (span / length - comfy fraction)^2
  int heldCount() const;
};

// The wall being climbed: its outward normal (horizontal, unit, into the free side) and the
// height of its top edge, where both hands end (the top-out starts there).
struct ClimbWall {
  glm::dvec3 outward{-1.0, 0.0, 0.0};
  double topHeight = 0.0;
  // Where the climbing body's posture at a stance is not clear, its trunk may lean towards
  // the wall or away from it (pitch) by up to this much, in steps of 0.1 rad, nearest upright
  // first: something in front of the face at head height (the last rung of bars that end
  // there) is passed on the wall's side of it. 0: upright only, as every climb from the
  // ground.  [rad] >= 0
  double trunkLean = 0.0;
};

// The holds a climbing hand may take: pendent or hybrid, hooked from above (n.y > 0) on the
// climber's side. The holds a climbing foot may take: a load point, or a hybrid on an edge
// facing the climber (a jug's top: the toe points at the wall).
bool handHold(const GraspPoint& g, const ClimbWall& wall);
bool footHold(const GraspPoint& g, const ClimbWall& wall);

// The climbing body: the humanoid's pelvis at `pelvis`, facing the wall, in its climbing
// posture (modePosture 2: arms up, knees bent), no limb on a hold yet.
Config climbingBody(const CharacterModel& character, const ClimbWall& wall, const glm::dvec3& pelvis);

// The contact a limb makes with a hold: a hand on the hold as it is (hooked over the rim,
// along its normal); a foot on a jug's top (the toe rule: the sole level on the hold's upper
// face, not tilted to the rim's bisector normal).
Hold climbContact(const GraspPoint& g, int effector);

// Places the pelvis for the holds of `stance` (reach, comfort); false when no place holds
// them all. Sets stance.pelvis and stance.discomfort.
bool placePelvis(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const ClimbWall& wall,
                 const ClimbParams& params, ClimbStance& stance);

// A* over stances from `start` (e.g. both feet on the ground at the wall's foot, hands free)
// to one with both hands on holds at the wall's top: each step moves one limb to a new hold
// (or grabs a first one) while the other held limbs stay, every stance placeable. Cost: the
// holds' travel plus the stances' discomfort. Returns the stances, start first; empty when
// none is found within params.maxExpansions or by `deadline`. Given `clearOf`, every move of
// the sequence is one climbMove makes clear of that world (params.moveSteps postures), checked
// lazily as each stance leaves the queue; without it, reach only.
std::vector<ClimbStance> planHoldSequence(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                          const ClimbWall& wall, const ClimbStance& start, const ClimbParams& params,
                                          std::chrono::steady_clock::time_point deadline,
                                          const CollisionWorld* clearOf = nullptr);

// Another goal for a hold sequence than the top: both hands on holds within `radius` of
// `point` (and both feet held). A point to the side is a traverse.
struct ClimbGoal {
  glm::dvec3 point{0.0};
  double radius = 0.3;  // [m] > 0
  // When not empty, the feet end on two of these holds (a traverse's far ground, which the
  // search otherwise leaves for good), and they are foot holds for the search too.
  std::vector<int> feetOn;
};

// planHoldSequence to `goal` instead of the top (the heuristic: each hand's distance still to
// go). Empty when none is found within params.maxExpansions or by `deadline`.
std::vector<ClimbStance> planHoldSequenceTo(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                            const ClimbWall& wall, const ClimbStance& start, const ClimbParams& params,
                                            std::chrono::steady_clock::time_point deadline, const CollisionWorld* clearOf,
                                            const ClimbGoal& goal);

// Phase 2, first part: postures. The humanoid at a stance: the pelvis where placePelvis put
// it, facing the wall, the joint angles of its climbing posture (modePosture, mode 2: arms
// up, knees bent), every held limb on its hold by the limb IK (climbContact), a collision-free
// elbow or knee preferred; the trunk leaning up to wall.trunkLean where upright is not clear.
// False when a limb cannot reach its hold or any capsule of the body meets `world`
// (contacting ends trimmed as verify trims them).
bool climbPosture(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const ClimbWall& wall,
                  const CollisionWorld& world, const ClimbStance& stance, Config& q);

// The postures of one move, `from` to `to` (one limb's hold changed), `steps` + 1 of them,
// the first at `from`'s pelvis, the last at `to`'s: the pelvis goes straight between them
// while the limbs that stay keep their holds (IK at every posture, each limb's swivel kept
// nearest the last; the trunk's lean, if any, going from the first posture's to the
// last's); the moving limb lets go and travels on an arc at most `lift` metres off
// the wall (a hand out and up, a foot out; 1.6, 0.6 and 2.2 times as far when that is not
// clear), then grabs. Empty when no arc gives postures all clear of the world. Given
// `startAt` (the last posture of the move before, at `from`), the move starts from it
// instead of from climbPosture's, so consecutive moves join without a jump.
std::vector<Config> climbMove(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                              const ClimbWall& wall, const CollisionWorld& world, const ClimbStance& from,
                              const ClimbStance& to, int steps, double lift = 0.12, const Config* startAt = nullptr);

// Phase 2, frames: the moves of a hold sequence one after another (climbMove, `steps`
// postures each, each starting from the last posture of the one before), as motion frames
// of `character` with contacts into `grasps` (Motion::grasps = these grasps): the limbs
// that hold at each frame, the moving one on its old hold only at the move's first frame
// and on its new one at its last. Between the moves' postures, more of them (blends with the
// held limbs put back on their holds) until no joint moves more than 0.09 m a frame (verify
// allows 0.10); an elbow or knee that jumps between swivels takes its new one earlier, where
// the blends join. Mode climb wherever a hand holds, walk before (standing on the ground).
// Empty when a move is not clear or cannot be made continuous.
std::vector<MotionFrame> climbFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                     const ClimbWall& wall, const CollisionWorld& world,
                                     const std::vector<ClimbStance>& stances, int steps);

// The index of the character's coordinate `name` ("yaw", "pitch", ...), -1 when none.
int coordinateOf(const CharacterModel& character, const std::string& name);
// A motion frame's configuration as a Config of `character`.
Config configOf(const CharacterModel& character, const MotionFrame& frame);

// A frame of the humanoid at q holding the grasps of `hold` (-1 free): mode climb when a hand
// holds, walk otherwise.
MotionFrame climbFrame(const CharacterModel& character, const Config& q, const std::array<int, kEffectorCount>& hold);

// Keyed stretches of a climb (the top-out): a posture and the grasp each effector holds in it.
struct ClimbKey {
  Config q;
  std::array<int, kEffectorCount> hold{-1, -1, -1, -1};
};

// The key of a motion frame: its configuration and the grasp each effector holds.
ClimbKey keyOfFrame(const CharacterModel& character, const MotionFrame& frame);

// Puts every held limb of `key` on its grasp (climbContact, limb IK: swivel nearest `near`'s
// when given, a collision-free one; a hand at the point whatever its forearm's side, a foot
// that cannot lie flat with its toe up) and checks the whole body clear of `world` (holding ends
// trimmed as verify trims them). False when a limb cannot reach or the body is not clear.
bool holdKey(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
             ClimbKey& key, const Config* near = nullptr);

// (A trace for CLAMBER_TRACE.) Writes to stderr the links of `key`'s posture that meet
// `world`, as verify's capsules (holding ends trimmed); none listed: a limb out of reach.
void traceNotClear(const CharacterModel& character, const CollisionWorld& world, const ClimbKey& key);

// holdKey with each limb's swivel nearest `key`'s own posture: the key settled where it is.
// Under CLAMBER_TRACE a key that does not settle is traced (traceNotClear).
bool settleKey(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
               ClimbKey& key);

// The frames from `from` to `to`, to's posture last (from's not included): every limb that
// holds the same grasp in both keeps it (IK at every posture), a single limb that takes or
// leaves a hold goes straight between its two places (IK), as does effector `straight` (free
// in both) when no limb changes its hold; the rest of the body blends
// coordinate by coordinate, postures added until no joint moves more than 0.09 m a frame,
// each clear of the world. Contacts: the kept holds between, to's at the last frame. Empty
// when a blend is not clear (or more than 64 postures a step would be needed).
std::vector<MotionFrame> keyedFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                     const CollisionWorld& world, const ClimbKey& from, const ClimbKey& to,
                                     int straight = -1);

// The frames through `keys` in order, each pair joined by keyedFrames (the first key's frame
// not included; `straight[k]`, where given, the effector that goes straight into key k).
// Nothing when a blend is not clear; then `*unreached`, if given, is the key it could not reach.
std::optional<std::vector<MotionFrame>> keyedChain(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                                   const CollisionWorld& world, const std::vector<ClimbKey>& keys,
                                                   const std::vector<int>& straight = {}, std::size_t* unreached = nullptr);

}  // namespace clamber
