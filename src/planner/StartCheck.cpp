#include "src/planner/StartCheck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

namespace clamber {

StandingRange standingPelvisRange(const CharacterModel& character, const PlaneFrame& plane) {
  // Pelvis heights in 5 mm steps up to a little past the leg's length; the ground is the
  // plane's b = 0 line, the pelvis over a = 0.
  StandingRange range;
  const double legLength = character.limbLength(kLeftFoot);
  for (double h = 0.05; h <= legLength + 0.05; h += 0.005) {
    const glm::dvec3 root = plane.toWorld({0.0, h});
    Config q = character.standingPose(root, plane.u);
    bool stands = false;
    for (double offset = -0.2; offset <= 0.2 + 1e-9 && !stands; offset += 0.05) {
      Config trial = q;
      stands = character.reach(trial, kLeftFoot, plane.toWorld({offset, 0.0}));
    }
    if (!stands) continue;
    if (range.min > range.max) range.min = h;
    range.max = h;
  }
  return range;
}

std::optional<glm::dvec3> groundBelow(const Section& section, const glm::dvec3& root) {
  const glm::dvec2 p = section.plane.toPlane(root);
  std::optional<double> best;
  for (const Polyline2& line : section.polylines) {
    const std::size_t n = line.points.size();
    const std::size_t segments = line.closed ? n : (n > 0 ? n - 1 : 0);
    for (std::size_t i = 0; i < segments; ++i) {
      const glm::dvec2 a = line.points[i], b = line.points[(i + 1) % n];
      if (a.x == b.x || p.x < std::min(a.x, b.x) || p.x > std::max(a.x, b.x)) continue;
      const double height = a.y + (p.x - a.x) / (b.x - a.x) * (b.y - a.y);
      if (height <= p.y && (!best || height > *best)) best = height;
    }
  }
  if (!best) return std::nullopt;
  return section.plane.toWorld({p.x, *best});
}

glm::dvec3 nearestSectionPoint(const Section& section, const glm::dvec3& point) {
  const glm::dvec2 p = section.plane.toPlane(point);
  glm::dvec2 best = p;
  double bestDistance = HUGE_VAL;
  for (const Polyline2& line : section.polylines) {
    const std::size_t n = line.points.size();
    const std::size_t segments = line.closed ? n : (n > 0 ? n - 1 : 0);
    for (std::size_t i = 0; i < segments; ++i) {
      const glm::dvec2 a = line.points[i], b = line.points[(i + 1) % n], d = b - a;
      const double length2 = glm::dot(d, d);
      const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, d) / length2, 0.0, 1.0) : 0.0;
      const glm::dvec2 q = a + t * d;
      const double distance = glm::length(q - p);
      if (distance < bestDistance) bestDistance = distance, best = q;
    }
  }
  return section.plane.toWorld(best);
}

std::string describeUnstandableStart(const Section& section, const CharacterModel& character,
                                     const std::string& characterName, const glm::dvec3& root,
                                     const WorldFrame& sceneFrame, int graspsNear, int footholdsNear) {
  char text[640];
  const std::optional<glm::dvec3> ground = groundBelow(section, root);
  const StandingRange range = standingPelvisRange(character, section.plane);
  char stands[160];
  if (range.min <= range.max)
    std::snprintf(stands, sizeof stands, "%s stands with its pelvis %.2f-%.2f m above it", characterName.c_str(),
                  range.min, range.max);
  else
    std::snprintf(stands, sizeof stands, "%s cannot stand here", characterName.c_str());
  if (!ground) {
    const glm::dvec3 rootInScene = sceneFrame.toFile(root);
    std::snprintf(text, sizeof text,
                  "start.root: unsupported: no ground below (%.3g, %.3g, %.3g) in the plane's section; %s",
                  rootInScene.x, rootInScene.y, rootInScene.z, stands);
    return text;
  }
  const double height = glm::dot(root - *ground, section.plane.v);
  const glm::dvec3 at = sceneFrame.toFile(*ground);
  // Standing height within the range: then it is the footing, not the height, that fails
  // (a floor whose section gives no walkable load point: a surface taken to face down).
  // With walkable holds there, it is the room: no foot reaches one without the figure touching
  // the section (a start a few millimetres from a ledge's face, h2-oa-ledge-1.1).
  char footing[240] = "";
  if (range.min <= range.max && height >= range.min && height <= range.max && graspsNear >= 0) {
    if (footholdsNear == 0) {
      std::snprintf(footing, sizeof footing, "; but no foothold lies within 1 m of the ground there (%d grasp points, %d walkable)",
                    graspsNear, footholdsNear);
    } else {
      const glm::dvec3 nearest = nearestSectionPoint(section, root);
      const glm::dvec3 nearestInFile = sceneFrame.toFile(nearest);
      std::snprintf(footing, sizeof footing,
                    "; %d of the %d grasp points within 1 m of the ground there are footholds, but no foot takes one "
                    "(out of reach or colliding): the section passes %.3f m from the pelvis, at (%.3g, %.3g, %.3g)",
                    footholdsNear, graspsNear, glm::length(nearest - root), nearestInFile.x + 0.0,
                    nearestInFile.y + 0.0, nearestInFile.z + 0.0);
    }
  }
  std::snprintf(text, sizeof text,
                "start.root: unsupported: the pelvis is %.3f m above the ground at (%.3g, %.3g, %.3g); %s%s",
                height, at.x + 0.0, at.y + 0.0, at.z + 0.0, stands, footing);
  return text;
}

}  // namespace clamber
