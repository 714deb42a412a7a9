// PlaneFrame (geometry/Slice.h): a plane with in-plane axes u (forward) and v (up). Kept
// apart from the CGAL slicer so that scene reading (and its fuzz target) builds without CGAL.
#include <cmath>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "geometry/Slice.h"

namespace clamber {

namespace {

bool isFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string formatVector(const glm::dvec3& v) {
  std::ostringstream out;
  out << "(" << v.x + 0.0 << "," << v.y + 0.0 << "," << v.z + 0.0 << ")";  // + 0.0: no "-0"
  return out.str();
}

constexpr double kHorizontalTolerance = 1e-6;  // |up projected onto the plane|

}  // namespace

PlaneFrame PlaneFrame::fromPointNormal(const glm::dvec3& origin, const glm::dvec3& normal) {
  if (!isFinite(origin))
    throw InputError("plane origin " + formatVector(origin) + " is not finite");
  const double length = glm::length(normal);
  if (!isFinite(normal) || !(length > 0.0) || !std::isfinite(length))
    throw InputError("plane normal " + formatVector(normal) + " is zero or not finite");
  PlaneFrame frame;
  frame.origin = origin;
  frame.normal = normal / length;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const glm::dvec3 upInPlane = up - glm::dot(up, frame.normal) * frame.normal;
  // Below ~0.06 degrees from up the in-plane "up" is mostly rounding noise: treat the
  // plane as horizontal.
  if (glm::length(upInPlane) < kHorizontalTolerance) {
    // Horizontal: a plan view. u is world +X; v = normal x u, so from above (normal +Y)
    // v is -Z and (a, b) reads like a map with +X to the right; u x v = normal as for
    // any other plane.
    frame.normal = frame.normal.y > 0.0 ? up : -up;
    frame.u = glm::dvec3(1.0, 0.0, 0.0);
    frame.v = glm::cross(frame.normal, frame.u);
    return frame;
  }
  frame.v = glm::normalize(upInPlane);
  frame.u = glm::cross(frame.v, frame.normal);
  return frame;
}

bool PlaneFrame::horizontal() const {
  const glm::dvec3 up(0.0, 1.0, 0.0);
  return glm::length(up - glm::dot(up, normal) * normal) < kHorizontalTolerance;
}

glm::dvec2 PlaneFrame::toPlane(const glm::dvec3& world) const {
  const glm::dvec3 d = world - origin;
  return {glm::dot(d, u), glm::dot(d, v)};
}

glm::dvec3 PlaneFrame::toWorld(const glm::dvec2& plane) const {
  return origin + plane.x * u + plane.y * v;
}

double PlaneFrame::signedDistance(const glm::dvec3& world) const {
  return glm::dot(world - origin, normal);
}

}  // namespace clamber
