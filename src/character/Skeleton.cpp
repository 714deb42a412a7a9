#include "src/character/Skeleton.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "src/motion/Motion.h"

namespace clamber {

int Skeleton::effectorIndex(const std::string& name) const {
  for (std::size_t i = 0; i < effectors.size(); ++i)
    if (effectors[i].name == name) return static_cast<int>(i);
  return -1;
}

double signedAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& axis) {
  const double axisLength = glm::length(axis);
  if (!(axisLength > 0.0)) return 0.0;
  const glm::dvec3 n = axis / axisLength;
  // Projection onto the plane normal to the axis; the angle is then atan2(sin, cos).
  const glm::dvec3 pa = a - glm::dot(a, n) * n;
  const glm::dvec3 pb = b - glm::dot(b, n) * n;
  return std::atan2(glm::dot(glm::cross(pa, pb), n), glm::dot(pa, pb));
}

double hingeAngle(const HingeLimit& limit, const glm::dvec3& parentDirection, const glm::dvec3& childDirection) {
  constexpr double kPi = 3.14159265358979323846;
  double angle = signedAngle(parentDirection, childDirection, limit.axis) - limit.offset;
  // Wrap to (-pi, pi]: an offset of pi must not push a hanging arm out to +-2 pi.
  angle = std::remainder(angle, 2.0 * kPi);
  if (angle <= -kPi) angle += 2.0 * kPi;
  return angle;
}

void frameCapsules(const Skeleton& skeleton, const std::vector<glm::dvec3>& jointsWorld,
                   const std::vector<Contact>& contacts, std::vector<Capsule>& out) {
  out.clear();
  out.reserve(skeleton.links.size());
  const int jointCount = static_cast<int>(jointsWorld.size());
  // A joint is "in contact" when an effector at that joint holds a grasp.
  auto inContact = [&](int joint) {
    for (const Contact& contact : contacts) {
      if (contact.effector < 0 || contact.effector >= static_cast<int>(skeleton.effectors.size()))
        continue;
      if (skeleton.effectors[std::size_t(contact.effector)].joint == joint) return true;
    }
    return false;
  };
  for (const SkeletonLink& link : skeleton.links) {
    if (link.from < 0 || link.from >= jointCount || link.to < 0 || link.to >= jointCount) continue;
    out.push_back(linkCapsule(link, jointsWorld[std::size_t(link.from)], jointsWorld[std::size_t(link.to)],
                              inContact(link.from), inContact(link.to)));
  }
}

Capsule linkCapsule(const SkeletonLink& link, const glm::dvec3& from, const glm::dvec3& to, bool holdsAtFrom,
                    bool holdsAtTo) {
  glm::dvec3 a = from, b = to;
  const glm::dvec3 axis = b - a;
  const double length = glm::length(axis);
  if (length > 0.0) {
    const double trim = std::min(kContactTrimRadii * link.radius, 0.5 * length);
    const glm::dvec3 direction = axis / length;
    if (holdsAtTo) b -= trim * direction;
    if (holdsAtFrom) a += trim * direction;
  }
  Capsule capsule;
  capsule.a = glm::vec3(a);
  capsule.b = glm::vec3(b);
  capsule.radius = static_cast<float>(link.radius);
  return capsule;
}

bool jointPathCrosses(const CollisionWorld& world, glm::dvec3 a, glm::dvec3 b, bool heldAtA, bool heldAtB,
                      double touch) {
  if (heldAtA && heldAtB) return false;
  const double trimA = heldAtA ? touch : 0.0, trimB = heldAtB ? touch : 0.0;
  if (trimA + trimB > 0.0) {
    const double length = glm::length(b - a);
    if (length <= trimA + trimB) return false;
    const glm::dvec3 direction = (b - a) / length;
    a += trimA * direction;
    b -= trimB * direction;
  }
  return world.segmentHits(glm::vec3(a), glm::vec3(b));
}

}  // namespace clamber
