#pragma once
// A fall of the humanoid's legs (docs/route3d.md, "3D falls at g"): the drop off the last
// rung (SwingPlanner.h), off a full hang (LowerOff.h) and off a rim (StepOff.h) all fall the
// same way, by the rule of src/planner/FreeFall.h that the 2D step-off follows too:
//   - from `release` (the last posture that holds on, at rest: t = 0) the pelvis falls
//     fallenAfter(k / fps) in free frame k, and moves across at a constant speed from
//     release's place to touch's (a push off is a horizontal speed; nothing else changes it);
//   - the rest of the body blends from release's posture to touch's at an even pace over the
//     fall's time (the legs reach for the ground, a turn turns steadily); hands that held are
//     let go in the first free frame (each moved to its hold plus `handsOff`, the arm then kept
//     as it is), a foot that stood on a rim follows `rearFoot` when given;
//   - the first frame at which the fall would pass touch's pelvis is the touchdown: the soles
//     on their landing holds, the pelvis then slowing at a constant rate over `absorbDepth`
//     (the knees bend: the feet held by IK), down to the deepest crouch, the last frame given.
// Standing up again, and the arms coming down, are the caller's (its own keyed frames).
//
// Units: metres, seconds. Nothing here throws; a refused frame ends the fall (false).

#include <array>
#include <functional>
#include <optional>

#include <glm/vec3.hpp>

#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/planner/Contacts.h"

namespace clamber {

class CollisionWorld;

struct FallEnds {
  Config release;  // the last posture holding on (not a frame of the fall)
  Config touch;    // touching down: the soles on `feet`, the pelvis where the fall ends
  std::array<Hold, 2> feet;  // the landing holds of the left and the right foot
  // Hands that held in `release`: where each goes in the first free frame, relative to its hold.
  std::array<std::optional<glm::dvec3>, 2> handsOff;
  std::array<glm::dvec3, 2> handHolds{glm::dvec3(0.0), glm::dvec3(0.0)};
  double absorbDepth = 0.0;  // the pelvis sinks this far below touch's after touchdown [m] > 0;
                             // 0: landingAbsorbDepth of the fall's height
  // Optional: the place of a foot that left a rim, given the share of the fall's time and
  // where the pelvis is then.
  int rearFoot = -1;
  std::function<glm::dvec3(double timeShare, const glm::dvec3& pelvis)> rearFootAt;
};

// One posture of the fall: `landed` from touchdown on (the feet on their holds).
using FallSink = std::function<bool(const Config& q, bool landed)>;

// The drop's height: release's pelvis above touch's [m].
double fallHeight(const FallEnds& ends);

// How far the knees let the pelvis sink after a fall of `height`: what stops it at 2 g, half
// the height, kept within 0.08-0.25 m (a crouch the legs hold; a deeper fall stops harder) [m].
double landingAbsorbDepth(double height);

// Builds the fall from `ends` at `fps` (module comment), handing each posture to `accept` in
// order; false at the first posture IK cannot make or `accept` refuses. The last posture
// accepted is the deepest crouch, in `crouch` when given.
bool buildFall(const CharacterModel& character, const CollisionWorld* world, const FallEnds& ends, double fps,
               const FallSink& accept, Config* crouch = nullptr);

// buildFall as motion frames, each checked as verify checks it (within limits, clear of
// `world` with holding ends trimmed, at most kMaxFallFrameMotion of any joint from the frame
// before, no joint's path through a surface; the first against `release` holding
// `releaseContacts`): free frames hold nothing (mode free), from touchdown the effectors hold
// `landedHold` (mode walk). The deepest crouch in `crouch`. Empty when a frame is refused
// (CLAMBER_TRACE prints which and why, after `tracePrefix`).
std::vector<MotionFrame> fallFrames(const CharacterModel& character, const ContactKinematics& kinematics,
                                    const CollisionWorld& world, const FallEnds& ends, double fps,
                                    const Contacts& releaseContacts, const std::array<int, kEffectorCount>& landedHold,
                                    Config& crouch, const char* tracePrefix);

}  // namespace clamber
