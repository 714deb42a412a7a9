#include "src/locomotion/Heuristics.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace clamber {
namespace {

double square(double x) { return x * x; }
double cost(double excess, double scale) { return 1.0 + square(std::max(0.0, excess) / scale); }

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (la < 1e-12 || lb < 1e-12) return 0.0;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
}

// Horizontal distance from p to the convex hull of the points (all projected on the
// plane normal to up); 0 inside. Points on a line (2D characters) form a segment.
double horizontalDistanceToHull(const glm::dvec3& p, const std::vector<glm::dvec3>& points, const glm::dvec3& up) {
  if (points.empty()) return 0.0;
  const glm::dvec3 a = std::fabs(up.x) < 0.9 ? glm::normalize(glm::cross(up, glm::dvec3(1, 0, 0)))
                                             : glm::normalize(glm::cross(up, glm::dvec3(0, 0, 1)));
  const glm::dvec3 b = glm::cross(up, a);
  auto flat = [&](const glm::dvec3& x) { return glm::dvec2(glm::dot(x, a), glm::dot(x, b)); };
  // Scratch kept per thread: this runs for every posture the planner scores, and two fresh
  // vectors per call were 2.5 % of a course2d run (callgrind, docs/planner.md).
  thread_local std::vector<glm::dvec2> hull, chain;
  hull.clear();
  for (const glm::dvec3& x : points) hull.push_back(flat(x));
  std::sort(hull.begin(), hull.end(), [](const glm::dvec2& l, const glm::dvec2& r) {
    return l.x < r.x || (l.x == r.x && l.y < r.y);
  });
  // Andrew's monotone chain.
  auto crossZ = [](const glm::dvec2& o, const glm::dvec2& u, const glm::dvec2& v) {
    return (u.x - o.x) * (v.y - o.y) - (u.y - o.y) * (v.x - o.x);
  };
  chain.assign(2 * hull.size(), glm::dvec2(0.0));
  std::size_t k = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    while (k >= 2 && crossZ(chain[k - 2], chain[k - 1], hull[i]) <= 1e-12) --k;
    chain[k++] = hull[i];
  }
  for (std::size_t i = hull.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && crossZ(chain[k - 2], chain[k - 1], hull[i]) <= 1e-12) --k;
    chain[k++] = hull[i];
  }
  chain.resize(k > 1 ? k - 1 : k);
  const glm::dvec2 q = flat(p);
  auto segmentDistance = [](const glm::dvec2& x, const glm::dvec2& s0, const glm::dvec2& s1) {
    const glm::dvec2 d = s1 - s0;
    const double l2 = glm::dot(d, d);
    const double t = l2 > 0 ? std::clamp(glm::dot(x - s0, d) / l2, 0.0, 1.0) : 0.0;
    return glm::length(x - (s0 + t * d));
  };
  if (chain.size() == 1) return glm::length(q - chain[0]);
  bool inside = chain.size() >= 3;
  double best = 1e30;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const glm::dvec2& s0 = chain[i];
    const glm::dvec2& s1 = chain[(i + 1) % chain.size()];
    best = std::min(best, segmentDistance(q, s0, s1));
    if (crossZ(s0, s1, q) < 0) inside = false;
  }
  return inside ? 0.0 : best;
}

}  // namespace

// Balance: the centre of mass over the support region (feet, or hands and feet when
// crawling) — or, hanging, under the hands. A foot's sole gives 0.08 m of slack.
double balance(const PostureInput& in, const HeuristicWeights& w) {
  const std::vector<glm::dvec3>& region = in.supports.empty() ? in.hangs : in.supports;
  if (region.empty()) return 1.0;
  const double slack = in.supports.empty() ? 0.05 : 0.08;
  return cost(horizontalDistanceToHull(in.centreOfMass, region, in.up) - slack, w.balanceScale);
}

double uprightSpine(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const double tilt = angleBetween(p[in.landmarks->neck] - p[in.landmarks->pelvis], in.up);
  return cost(tilt, w.spineScale);
}

// More limbs on holds is safer when climbing.
double limbCounter(const PostureInput& in, const HeuristicWeights&) {
  static constexpr double kByCount[5] = {8.0, 4.0, 1.6, 1.1, 1.0};
  return kByCount[std::clamp(in.contactCount, 0, 4)];
}

// Knees and elbows neither locked straight nor folded tight, limbs not at full stretch.
double comfyLimbs(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const Landmarks& l = *in.landmarks;
  double value = 1.0;
  for (int side = 0; side < 2; ++side) {
    const int roots[2] = {l.hips[std::size_t(side)], l.shoulders[std::size_t(side)]};
    const int middles[2] = {l.knees[std::size_t(side)], l.elbows[std::size_t(side)]};
    const int ends[2] = {l.feet[std::size_t(side)], l.hands[std::size_t(side)]};
    for (int limb = 0; limb < 2; ++limb) {
      const glm::dvec3 upper = p[middles[limb]] - p[roots[limb]], lower = p[ends[limb]] - p[middles[limb]];
      const double flex = angleBetween(upper, lower);
      value *= cost(w.comfyFlexMin - flex, w.comfyScale) * cost(flex - w.comfyFlexMax, w.comfyScale);
      const double extension = glm::length(p[ends[limb]] - p[roots[limb]]) / (glm::length(upper) + glm::length(lower));
      value *= cost(extension - w.reachComfort, 0.02);
    }
  }
  return value;
}

double headUp(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const double tilt = angleBetween(p[in.landmarks->headTop] - p[in.landmarks->neck], in.up);
  return cost(tilt - w.headFreeAngle, w.headScale);
}

// Free hands hang below the shoulders (walking, crawling between hand placements).
double handDown(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const Landmarks& l = *in.landmarks;
  double value = 1.0;
  for (int side = 0; side < 2; ++side) {
    if (in.inContact[std::size_t(kLeftHand + side)]) continue;
    const double height = glm::dot(p[l.hands[std::size_t(side)]] - p[l.shoulders[std::size_t(side)]], in.up);
    value *= cost(height + w.handDrop, w.handScale);
  }
  return value;
}

double kneesDown(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const Landmarks& l = *in.landmarks;
  double value = 1.0;
  for (int side = 0; side < 2; ++side) {
    if (in.seatedLeg[std::size_t(side)]) continue;
    const double height = glm::dot(p[l.knees[std::size_t(side)]] - p[l.hips[std::size_t(side)]], in.up);
    value *= cost(height + w.kneeDrop, w.kneeScale);
  }
  return value;
}

double wallClearance(const PostureInput& in, const HeuristicWeights& w) {
  return cost(w.climbClearance - in.torsoClearance, w.climbClearanceScale);
}

double walkingPelvis(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  if (glm::length(p.rootUp) < 0.5) return 1.0;
  double value = cost(angleBetween(p.rootUp, in.up) - w.pelvisTiltFree, w.pelvisTiltScale);
  glm::dvec3 forward = p.rootForward - glm::dot(p.rootForward, in.up) * in.up;
  if (glm::length(in.travel) > 0.5 && glm::length(forward) > 1e-6)
    value *= cost(angleBetween(forward, in.travel) - w.facingFree, w.facingScale);
  return value;
}

double armsHanging(const PostureInput& in, const HeuristicWeights& w) {
  const Pose& p = *in.pose;
  const Landmarks& l = *in.landmarks;
  double value = 1.0;
  for (int side = 0; side < 2; ++side) {
    if (in.inContact[std::size_t(kLeftHand + side)]) continue;
    glm::dvec3 offset = p[l.hands[std::size_t(side)]] - p[l.shoulders[std::size_t(side)]];
    offset -= glm::dot(offset, in.up) * in.up;
    value *= cost(glm::length(offset) - w.armSwingFree, w.armSwingScale);
  }
  return value;
}

double discomfort(Mode mode, const PostureInput& in, const HeuristicWeights& w) {
  switch (mode) {
    case Mode::Walk:
      return balance(in, w) * uprightSpine(in, w) * headUp(in, w) * handDown(in, w) * walkingPelvis(in, w) *
             armsHanging(in, w);
    case Mode::Crawl:
      // Seated, feet first (scrambling down): the limbs not at full stretch either, or no hand
      // could lift off its hold behind the body to move on.
      return balance(in, w) * headUp(in, w) * handDown(in, w) * kneesDown(in, w) *
             (in.seatedLeg[0] || in.seatedLeg[1] ? comfyLimbs(in, w) : 1.0);
    case Mode::Climb:
      return limbCounter(in, w) * comfyLimbs(in, w) * headUp(in, w) * wallClearance(in, w);
    case Mode::Swing:
      return comfyLimbs(in, w) * headUp(in, w) * balance(in, w);
    case Mode::Free:
      return headUp(in, w);
  }
  return 1.0;
}

}  // namespace clamber
