#pragma once
// Why a walking start cannot stand: the ground under start.root and the pelvis heights the
// character stands at, for the one-line error of an unsupported start (CONTRACT: exit 2).

#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "geometry/Mesh.h"
#include "geometry/Slice.h"
#include "src/character/Character.h"

namespace clamber {

// The pelvis heights above flat ground at which `character` can stand: a foot reaches a
// ground point within 0.2 m of the point under the pelvis, from its standing pose
// (lean 0). [m]; min > max when it cannot stand at all.
struct StandingRange {
  double min = 0.0, max = -1.0;
};
StandingRange standingPelvisRange(const CharacterModel& character, const PlaneFrame& plane);

// The highest point of the section straight below `root` (along -v of the plane), as a
// world point, or nothing when the vertical through root meets no surface below it.
std::optional<glm::dvec3> groundBelow(const Section& section, const glm::dvec3& root);

// The section's point nearest `point` (a world point in the plane), as a world point; `point`
// itself when the section is empty.
glm::dvec3 nearestSectionPoint(const Section& section, const glm::dvec3& point);

// "start.root: unsupported: the pelvis is 0.985 m above the ground at (0.7, 0, 0); planar10
// stands with its pelvis 0.40-0.94 m above it" (or "no ground below ..."). When the pelvis is
// within that range, the cause is the footing: "...; but no foothold lies within 1 m of the
// ground there (N grasp points, 0 walkable)", from `graspsNear` (grasp points within 1 m of
// the ground point) and `footholdsNear` (those a walking foot may hold); or, with footholds
// there, the room: "...; K of the N grasp points ... are footholds, but no foot takes one
// (out of reach or colliding): the section passes 0.007 m from the pelvis, at (...)".
// `root` is in the internal frame; `sceneFrame` writes points in the scene's own axes.
std::string describeUnstandableStart(const Section& section, const CharacterModel& character,
                                     const std::string& characterName, const glm::dvec3& root,
                                     const WorldFrame& sceneFrame, int graspsNear = -1, int footholdsNear = -1);

}  // namespace clamber
