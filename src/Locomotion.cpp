#include "src/Locomotion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace clamber {
namespace {

int modeIndex(Mode m) {
  switch (m) {
    case Mode::Walk: return 0;
    case Mode::Crawl: return 1;
    case Mode::Climb: return 2;
    case Mode::Swing: return 3;
    case Mode::Free: return 0;
  }
  return 0;
}

double upness(const GraspPoint& g) { return g.n.y; }  // internal frame: +Y up

}  // namespace

bool canUse(Mode mode, int effector, const GraspPoint& g, const LocomotionParams& p) {
  const bool hand = isHand(effector);
  switch (mode) {
    case Mode::Walk:  // feet on walkable footholds only
      return !hand && g.type != GraspType::Pendent && upness(g) > p.walkableCosine;
    case Mode::Crawl:  // hands and feet on the floor
      return g.type != GraspType::Pendent && upness(g) > p.walkableCosine;
    case Mode::Climb:  // hands on anything, feet on footholds and hybrid holds
      return hand || g.type != GraspType::Pendent;
    case Mode::Swing:  // hands on handholds
      return hand && g.type != GraspType::Load;
    case Mode::Free: return false;
  }
  return false;
}

Mode classify(const Contacts& c, const std::vector<GraspPoint>& grasps) {
  const int hands = c.handCount(), feet = c.footCount();
  if (hands == 0 && feet == 0) return Mode::Free;
  if (hands == 0) return Mode::Walk;
  if (feet == 0) return Mode::Swing;
  // Hands pressing on floor-like load points while feet stand: crawling; else climbing.
  for (int e = kLeftHand; e <= kRightHand; ++e)
    if (c.holds(e) && grasps[std::size_t(c.grasp[std::size_t(e)])].type != GraspType::Load) return Mode::Climb;
  return Mode::Crawl;
}

bool edgeExists(Mode from, Mode to) {
  if (from == to) return from != Mode::Free;
  auto pair = [&](Mode a, Mode b) { return (from == a && to == b) || (from == b && to == a); };
  return pair(Mode::Walk, Mode::Crawl) || pair(Mode::Walk, Mode::Climb) || pair(Mode::Climb, Mode::Swing);
}

Locomotion::Locomotion(const ContactKinematics& kinematics, const LocomotionParams& params)
    : kinematics_(kinematics), params_(params) {
  const Environment& env = kinematics.environment();
  for (const GraspPoint& g : env.grasps) {
    double best = std::numeric_limits<double>::infinity();
    for (double offset : {0.3, 0.4, 0.6, 0.8}) {  // outside the body clearance
      const double value = kinematics.pointPotential(g.p + offset * g.n);
      if (std::isfinite(value)) {
        best = value;
        break;
      }
    }
    graspPotential_.push_back(best);
  }
}

bool Locomotion::hasHeadroom(const glm::dvec3& p) const {
  const glm::dvec3 up = kinematics_.up();
  return !kinematics_.environment().collision->segmentHits(glm::vec3(p + 0.05 * up), glm::vec3(p + params_.headroom * up));
}

Contacts Locomotion::apply(const Contacts& contacts, const Move& move, long order) const {
  Contacts after = contacts;
  if (move.isRelease()) {
    for (int e = 0; e < kEffectorCount; ++e)
      if (move.releaseMask & (1u << e)) after.grasp[std::size_t(e)] = -1;
    return after;
  }
  after.grasp[std::size_t(move.effector)] = move.target;
  after.since[std::size_t(move.effector)] = order;
  return after;
}

bool Locomotion::precondition(Mode mode, const Contacts& before, const Contacts& after, Mode to) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  auto held = [&](const Contacts& c, int e) -> const GraspPoint& { return grasps[std::size_t(c.grasp[std::size_t(e)])]; };
  if (to == Mode::Free) return false;
  if (mode == to) return true;
  if (mode == Mode::Walk && to == Mode::Crawl) {
    // Go down on all fours only where a ceiling stops standing.
    for (int e = kLeftHand; e <= kRightHand; ++e)
      if (after.holds(e) && !hasHeadroom(held(after, e).p)) return true;
    return false;
  }
  if ((mode == Mode::Crawl || mode == Mode::Climb) && to == Mode::Walk) {
    // Stand up only on walkable ground with room above both feet; from a climb only once
    // the handholds are below the shoulders (topping out, paper Figure 10).
    for (int e = kLeftFoot; e <= kRightFoot; ++e)
      if (!after.holds(e) || upness(held(after, e)) <= params_.walkableCosine || !hasHeadroom(held(after, e).p))
        return false;
    if (mode == Mode::Climb) {
      const glm::dvec3 up = kinematics_.up();
      const double feet = std::max(glm::dot(held(after, kLeftFoot).p, up), glm::dot(held(after, kRightFoot).p, up));
      for (int e = kLeftHand; e <= kRightHand; ++e)
        if (before.holds(e) && glm::dot(held(before, e).p, up) > feet + 1.0) return false;
    }
    return true;
  }
  if (mode == Mode::Walk && to == Mode::Climb) {
    // Take a handhold on a steep face or overhead.
    for (int e = kLeftHand; e <= kRightHand; ++e)
      if (after.holds(e) && !before.holds(e)) return upness(held(after, e)) < params_.steepCosine;
    return false;
  }
  if (mode == Mode::Climb && to == Mode::Swing) {
    // Let the feet go only when both hands hang from handholds.
    for (int e = kLeftHand; e <= kRightHand; ++e)
      if (!after.holds(e) || held(after, e).type == GraspType::Load) return false;
    return true;
  }
  if (mode == Mode::Swing && to == Mode::Climb) return true;  // a foot finds a hold
  return false;
}

std::vector<Move> Locomotion::candidates(const Config&, const Pose& pose, const Contacts& contacts, Mode mode) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const CharacterModel& character = kinematics_.character();
  std::vector<Move> moves;
  for (int e = 0; e < kEffectorCount; ++e) {
    const glm::dvec3 limbRoot = pose[character.limbRootJoint(e)];
    const double reach = params_.reachFraction * character.limbLength(e);
    // How far from the goal the limb is now: at its grasp, or (free) where it hangs.
    double from = contacts.holds(e) ? graspPotential_[std::size_t(contacts.grasp[std::size_t(e)])]
                                    : kinematics_.pointPotential(kinematics_.effectorPosition(pose, e));
    if (!std::isfinite(from)) from = kinematics_.potential(pose);
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      if (int(g) == contacts.grasp[std::size_t(e)]) continue;
      bool taken = false;
      for (int o = 0; o < kEffectorCount; ++o) taken = taken || contacts.grasp[std::size_t(o)] == int(g);
      if (taken || !std::isfinite(graspPotential_[g])) continue;
      if (glm::length(grasps[g].p - limbRoot) > reach + 0.25) continue;  // hopeless even after adjusting
      Move move;
      move.effector = e;
      move.target = int(g);
      const Contacts after = apply(contacts, move, 0);
      move.resultMode = classify(after, grasps);
      if (!canUse(move.resultMode, e, grasps[g], params_)) continue;
      if (!edgeExists(mode, move.resultMode) || !precondition(mode, contacts, after, move.resultMode)) continue;
      const double progress = from - graspPotential_[g];
      if (progress < params_.minProgress) continue;
      const double stride = params_.stride[modeIndex(move.resultMode)];
      move.score = std::min(progress, stride) - 0.5 * std::max(0.0, progress - stride) -
                   params_.modePenalty[modeIndex(move.resultMode)] -
                   0.5 * std::max(0.0, glm::length(grasps[g].p - limbRoot) - reach);
      moves.push_back(move);
    }
  }
  // Releases of a whole group (all hands: stand up; all feet: hang) that change the mode.
  for (unsigned mask : {(1u << kLeftHand) | (1u << kRightHand), (1u << kLeftFoot) | (1u << kRightFoot)}) {
    Move release;
    release.releaseMask = mask;
    const Contacts after = apply(contacts, release, 0);
    if (after == contacts) continue;
    release.resultMode = classify(after, grasps);
    if (release.resultMode == mode || !edgeExists(mode, release.resultMode) ||
        !precondition(mode, contacts, after, release.resultMode))
      continue;
    // Into a preferred mode first (standing up); otherwise after every regrasp (hanging).
    const bool better = params_.modePenalty[modeIndex(release.resultMode)] < params_.modePenalty[modeIndex(mode)];
    release.score = better ? 10.0 : -1.0;
    moves.push_back(release);
  }
  std::stable_sort(moves.begin(), moves.end(), [](const Move& a, const Move& b) { return a.score > b.score; });
  return moves;
}

}  // namespace clamber
