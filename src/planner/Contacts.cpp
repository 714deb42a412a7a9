#include "src/planner/Contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace clamber {

// Weight of the straight-line pull of the pelvis to the goal root, next to the wavefront
// distance (which is flat within a cell and blind to the pelvis/COM offset).
constexpr double kGoalPull = 0.25;

int Contacts::count() const { return handCount() + footCount(); }
int Contacts::handCount() const { return int(holds(kLeftHand)) + int(holds(kRightHand)); }
int Contacts::footCount() const { return int(holds(kLeftFoot)) + int(holds(kRightFoot)); }

int Contacts::anchor() const {
  int best = -1;
  for (int e = 0; e < kEffectorCount; ++e)
    if (holds(e) && (best < 0 || since[std::size_t(e)] < since[std::size_t(best)])) best = e;
  return best;
}

std::vector<Contact> Contacts::list() const {
  std::vector<Contact> out;
  for (int e = 0; e < kEffectorCount; ++e)
    if (holds(e)) out.push_back({e, grasp[std::size_t(e)]});
  return out;
}

ContactKinematics::ContactKinematics(const CharacterModel& character, const Environment& environment)
    : character_(character), environment_(environment) {
  const Skeleton& s = character.skeleton();
  for (const SkeletonEffector& e : s.effectors) {
    effectorJoint_.push_back(e.joint);
    effectorLink_.push_back(e.link);
    // The limb's upper link is the one ending where the effector's link starts.
    int upper = e.link;
    for (std::size_t i = 0; i < s.links.size(); ++i)
      if (s.links[i].to == s.links[std::size_t(e.link)].from) upper = int(i);
    limbLinks_.push_back({upper, e.link});
  }
  const Landmarks& l = character.landmarks();
  for (std::size_t i = 0; i < s.links.size(); ++i)
    if (s.links[i].from == l.pelvis && s.links[i].to == l.neck) torsoLink_ = int(i);
}

bool ContactKinematics::satisfy(Config& q, const Contacts& c, Pose& pose) const {
  const int anchor = c.anchor();
  if (anchor >= 0) {
    const GraspPoint& anchored = grasp(c.grasp[std::size_t(anchor)]);
    character_.anchorAtHold(q, anchor, Hold{anchored.p, anchored.n});
    for (int e = 0; e < kEffectorCount; ++e) {
      if (e == anchor || !c.holds(e)) continue;
      const GraspPoint& held = grasp(c.grasp[std::size_t(e)]);
      if (!character_.reachHold(q, e, Hold{held.p, held.n}, environment_.collision.get())) return false;
    }
  }
  if (!character_.withinLimits(q)) return false;
  character_.forwardKinematics(q, pose);
  return true;
}

namespace {

// Effectors end their limb's last link (`to`), so only that end is ever trimmed.
Capsule capsuleOf(const SkeletonLink& link, const Pose& pose, bool trimTo) {
  return linkCapsule(link, pose[link.from], pose[link.to], false, trimTo);
}

}  // namespace

bool ContactKinematics::collisionFree(const Pose& pose, const Contacts& c, double margin) const {
  const Skeleton& s = character_.skeleton();
  std::array<Capsule, kMaxJoints> capsules;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.links.size(); ++i) {
    bool trim = false;
    for (int e = 0; e < kEffectorCount; ++e)
      trim = trim || (c.holds(e) && effectorLink_[std::size_t(e)] == int(i));
    capsules[n] = capsuleOf(s.links[i], pose, trim);
    capsules[n++].radius += float(margin);
  }
  return !environment_.collision->anyCapsuleIntersects(capsules.data(), n);
}

bool ContactKinematics::limbCollisionFree(const Pose& pose, const Contacts& c, int effector) const {
  const Skeleton& s = character_.skeleton();
  for (int link : limbLinks_[std::size_t(effector)]) {
    const bool trim = c.holds(effector) && link == effectorLink_[std::size_t(effector)];
    if (environment_.collision->capsuleIntersects(capsuleOf(s.links[std::size_t(link)], pose, trim))) return false;
  }
  return true;
}

double ContactKinematics::limbClearance(const Pose& pose, const Contacts& c, int effector, double cap) const {
  const Skeleton& s = character_.skeleton();
  double clearance = cap;
  for (int link : limbLinks_[std::size_t(effector)]) {
    const bool trim = c.holds(effector) && link == effectorLink_[std::size_t(effector)];
    clearance = std::min(clearance, double(environment_.collision->capsuleClearance(
                                        capsuleOf(s.links[std::size_t(link)], pose, trim), float(cap))));
  }
  return clearance;
}

bool ContactKinematics::pathClear(const Pose& from, const Contacts& fromContacts, const Pose& to,
                                  const Contacts& toContacts) const {
  constexpr double kTouch = 0.01;  // VerifyOptions::contactTolerance
  for (int j = 0; j < from.size; ++j) {
    bool heldBefore = false, heldAfter = false;
    for (int e = 0; e < kEffectorCount; ++e) {
      if (effectorJoint_[std::size_t(e)] != j) continue;
      heldBefore = fromContacts.holds(e);
      heldAfter = toContacts.holds(e);
    }
    if (jointPathCrosses(*environment_.collision, from[j], to[j], heldBefore, heldAfter, kTouch)) return false;
  }
  return true;
}

double ContactKinematics::potential(const Pose& pose) const {
  return (*environment_.potential)(character_.centreOfMass(pose)) + kGoalPull * glm::length(pose[0] - environment_.scene.goalRoot);
}

double ContactKinematics::pointPotential(const glm::dvec3& p) const {
  return (*environment_.potential)(p) + kGoalPull * glm::length(p - environment_.scene.goalRoot);
}

glm::dvec3 ContactKinematics::travelDirection(const glm::dvec3& p) const {
  constexpr double h = 0.25;
  const glm::dvec3 ex(h, 0.0, 0.0), ez(0.0, 0.0, h);  // horizontal axes of the internal frame (+y up)
  const glm::dvec3 downhill(pointPotential(p - ex) - pointPotential(p + ex), 0.0,
                            pointPotential(p - ez) - pointPotential(p + ez));
  const double length = glm::length(downhill);
  if (!std::isfinite(length) || length < 1e-9) return glm::dvec3(0.0);
  return downhill / length;
}

double ContactKinematics::discomfort(Mode mode, const Pose& pose, const Contacts& c, double ceiling) const {
  PostureInput in;
  in.pose = &pose;
  in.centreOfMass = character_.centreOfMass(pose);
  in.landmarks = &character_.landmarks();
  in.up = up();
  in.contactCount = c.count();
  const bool crawling = mode == Mode::Crawl;
  in.supports.reserve(std::size_t(c.count()));  // one allocation, not one per support
  for (int e = 0; e < kEffectorCount; ++e) {
    in.inContact[std::size_t(e)] = c.holds(e);
    if (!c.holds(e)) continue;
    const glm::dvec3 p = grasp(c.grasp[std::size_t(e)]).p;
    if (!isHand(e) || crawling) in.supports.push_back(p);
    else in.hangs.push_back(p);
  }
  if (mode == Mode::Climb) {
    // With the torso clear (wall term exactly 1) the product is the other factors' own.
    in.torsoClearance = std::numeric_limits<double>::infinity();
    const double partial = clamber::discomfort(mode, in);
    if (partial > ceiling) return partial;
    const SkeletonLink& torso = character_.skeleton().links[std::size_t(torsoLink_)];
    // The wall term is exactly 1 at any clearance from climbClearance on, so the query looks
    // no farther than just past it (nearer faces give the same distance; it was 0.5 m).
    const float lookOut = float(HeuristicWeights{}.climbClearance + 0.01);
    in.torsoClearance = environment_.collision->capsuleClearance(capsuleOf(torso, pose, false), lookOut);
  }
  // The facing needs the way ahead; a planar character has no root axes to face it with.
  if (mode == Mode::Walk && glm::length(pose.rootUp) > 0.5) in.travel = travelDirection(pose[0]);
  if (crawling && (c.handCount() == 2 || c.footCount() == 2)) markSeatedLegs(pose, c, in);
  return clamber::discomfort(mode, in);
}

void ContactKinematics::markSeatedLegs(const Pose& pose, const Contacts& c, PostureInput& in) const {
  // Along the way at the pelvis (which way the potential falls, horizontally): both hands
  // behind the pelvis, a held foot ahead of it. Only where both hands hold above every held
  // foot (on a slope): a crawl on the level pays no potential look-ups here.
  const glm::dvec3 pelvis = pose[0], up = this->up();
  for (int h = kLeftHand; h <= kRightHand; ++h)
    for (int f = kLeftFoot; f <= kRightFoot; ++f)
      if (c.holds(h) && c.holds(f) && glm::dot(grasp(c.grasp[std::size_t(h)]).p - grasp(c.grasp[std::size_t(f)]).p, up) < 0.1) return;
  // In 2D along the plane's horizontal axis only (off the plane the potential means nothing);
  // a little above a low pelvis, where the field is finite (it keeps a body's clearance).
  const std::optional<PlaneFrame>& plane = environment_.scene.plane;
  const glm::dvec3 axes[2] = {plane ? plane->u : glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(0.0, 0.0, 1.0)};
  glm::dvec3 way(0.0);
  for (int a = 0; a < (plane ? 1 : 2); ++a)
    for (double lift : {0.0, 0.3, 0.6, 0.9}) {
      const glm::dvec3 at = pelvis + lift * up;
      const double fall = pointPotential(at - 0.25 * axes[a]) - pointPotential(at + 0.25 * axes[a]);
      if (!std::isfinite(fall)) continue;
      way += fall * axes[a];
      break;
    }
  way -= glm::dot(way, up) * up;
  if (glm::length(way) < 1e-9) return;
  way = glm::normalize(way);
  for (int e = kLeftHand; e <= kRightHand; ++e)
    if (c.holds(e) && glm::dot(grasp(c.grasp[std::size_t(e)]).p - pelvis, way) >= 0.0) return;
  std::array<bool, 2> ahead{};
  for (int e = kLeftFoot; e <= kRightFoot; ++e)
    ahead[std::size_t(e - kLeftFoot)] = c.holds(e) && glm::dot(grasp(c.grasp[std::size_t(e)]).p - pelvis, way) > 0.0;
  // With a hand free or none held (the crab's entry: a crouch on the slope, then one hand
  // behind) only when both feet are ahead: a crawler going up on one hand is not sat,
  if (c.handCount() < 2) {
    if (!(ahead[0] && ahead[1])) return;
    // ... on a slope too steep to stand on (both feet's holds steeper than the grasps' limit),
    const double standCosine = std::cos(glm::radians(environment_.scene.graspParams.slopeLimitDeg));
    for (int f = kLeftFoot; f <= kRightFoot; ++f)
      if (glm::dot(grasp(c.grasp[std::size_t(f)]).n, up) >= standCosine) return;
    // ... and feet first: both feet nearer the goal than the held hand (by the field just off
    // their holds), not a crawler going up with the way bending back at its pelvis.
    auto potentialAt = [&](int e) {
      const GraspPoint& g = grasp(c.grasp[std::size_t(e)]);
      return pointPotential(g.p + 0.3 * g.n);
    };
    for (int h = kLeftHand; h <= kRightHand; ++h)
      if (c.holds(h) && !(std::max(potentialAt(kLeftFoot), potentialAt(kRightFoot)) < potentialAt(h))) return;
  }
  in.seatedLeg = ahead;
}

glm::dvec3 ContactKinematics::meanHold(const Contacts& c) const {
  glm::dvec3 sum(0.0);
  for (int e = 0; e < kEffectorCount; ++e)
    if (c.holds(e)) sum += grasp(c.grasp[std::size_t(e)]).p;
  return sum / double(std::max(1, c.count()));
}

glm::dvec3 ContactKinematics::effectorPosition(const Pose& pose, int effector) const {
  return pose[effectorJoint_[std::size_t(effector)]];
}

}  // namespace clamber
