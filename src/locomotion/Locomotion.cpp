#include "src/locomotion/Locomotion.h"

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

bool standable(const GraspPoint& g, const LocomotionParams& p) {
  return (g.type != GraspType::Pendent || crest(g, p)) && upness(g) > p.walkableCosine && !frictionHold(g, p);
}

bool crest(const GraspPoint& g, const LocomotionParams& p) {
  return g.type == GraspType::Pendent && upness(g) >= p.standCosine;
}

bool frictionHold(const GraspPoint& g, const LocomotionParams& p) {
  return g.type == GraspType::Load && upness(g) < p.standCosine;
}

bool canUse(Mode mode, int effector, const GraspPoint& g, const LocomotionParams& p) {
  const bool hand = isHand(effector);
  switch (mode) {
    case Mode::Walk:  // feet on footholds one stands on alone
      return !hand && standable(g, p);
    case Mode::Crawl:  // hands and feet on the floor, or pressing on a slope (friction holds)
      return g.type != GraspType::Pendent &&
             (upness(g) > p.walkableCosine || (frictionHold(g, p) && upness(g) >= p.frictionCosine - GraspParams::kConeCosineTolerance));
    case Mode::Climb:  // hands on anything, feet on footholds and hybrid holds
      return hand || g.type != GraspType::Pendent || crest(g, p);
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
    headroom_.push_back(hasHeadroom(g.p));
  }
  const glm::dvec3 up = kinematics.up();
  for (std::size_t g = 0; g < env.grasps.size(); ++g) {
    bool step = false;
    for (std::size_t f = 0; f < env.grasps.size() && !step && env.grasps[g].type != GraspType::Load; ++f) {
      const GraspPoint& foot = env.grasps[f];
      if (f == g || !standable(foot, params_) || !headroom_[f]) continue;
      glm::dvec3 d = foot.p - env.grasps[g].p;
      const double rise = glm::dot(d, up);
      d -= rise * up;
      step = std::abs(rise) < 0.05 && glm::length(d) < params_.stride[0];
    }
    stepEdge_.push_back(step);
  }
}

double Locomotion::higherFoot(const Contacts& contacts) const {
  double feet = -std::numeric_limits<double>::infinity();
  for (int e = kLeftFoot; e <= kRightFoot; ++e)
    if (contacts.holds(e)) feet = std::max(feet, glm::dot(kinematics_.grasp(contacts.grasp[std::size_t(e)]).p, kinematics_.up()));
  return feet;
}

bool Locomotion::footholdNear(const glm::dvec3& p, double feet, double highest) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  for (std::size_t f = 0; f < grasps.size(); ++f) {
    const double height = glm::dot(grasps[f].p, up);
    if (!standable(grasps[f], params_) || !headroom_[f] || height < feet + 0.05 || height > highest + 0.02) continue;
    glm::dvec3 d = grasps[f].p - p;
    d -= glm::dot(d, up) * up;
    if (glm::length(d) < params_.stride[0]) return true;
  }
  return false;
}

bool Locomotion::hasHeadroom(const glm::dvec3& p) const {
  const glm::dvec3 up = kinematics_.up();
  return !kinematics_.environment().collision->segmentHits(glm::vec3(p + 0.05 * up), glm::vec3(p + params_.headroom * up));
}

glm::dvec3 Locomotion::heading(const Contacts& from, const Contacts& to) const {
  // Horizontal direction from the mean of the holds in `from` to the mean of those in `to`.
  const glm::dvec3 up = kinematics_.up();
  glm::dvec3 d = kinematics_.meanHold(to) - kinematics_.meanHold(from);
  d -= glm::dot(d, up) * up;
  return glm::length(d) > 1e-6 ? glm::normalize(d) : glm::dvec3(0.0);
}

bool Locomotion::ceilingAhead(const glm::dvec3& p, const glm::dvec3& ahead) const {
  // Tested from crawling height up, so rising ground ahead does not count as a ceiling.
  const glm::dvec3 up = kinematics_.up();
  // Only where the floor goes on under it (bars over a gap are no reason to kneel) and
  // leaves room to crawl (holds jutting from a wall above the floor are no tunnel).
  const CollisionWorld& world = *kinematics_.environment().collision;
  for (double d : {0.0, 0.3, 0.6, 0.9, 1.2}) {
    const glm::dvec3 base = p + d * ahead;
    // Scanned through free space at a crawler's mid height: a wall or a rise ahead ends the
    // scan (its top seen from inside it is no ceiling).
    if (d > 0.0 && world.segmentHits(glm::vec3(p + 0.3 * up), glm::vec3(base + 0.3 * up))) break;
    // The way ends at the goal: a roof beyond it is no tunnel to kneel for (h2-oa-drop-1.8: a
    // capital overhanging a notch just past the goal). The goal is reached over `base` when
    // a standing pelvis there (0.9 m up) lies within 0.3 m of it along the wavefront.
    if (kinematics_.pointPotential(base + 0.9 * up) < 0.3) break;
    if (world.segmentHits(glm::vec3(base + 0.6 * up), glm::vec3(base + params_.headroom * up)) &&
        world.segmentHits(glm::vec3(base + 0.5 * up), glm::vec3(base - 0.3 * up)) &&
        !world.segmentHits(glm::vec3(base + 0.05 * up), glm::vec3(base + 0.55 * up)) && !topOver(base))
      return true;
  }
  return false;
}

bool Locomotion::topOver(const glm::dvec3& base) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  const double under = kinematics_.pointPotential(base + 0.3 * up);
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    glm::dvec3 d = grasps[g].p - base;
    const double rise = glm::dot(d, up);
    if (rise <= 0.55 || rise > params_.slabTopRise || !standable(grasps[g], params_) || !headroom_[g]) continue;
    d -= rise * up;
    // A slab: its underside within 0.15 m of its top (a rock's undercut, solid from the
    // overhang up to the flank, is a roof to kneel under: rock-1.5).
    const glm::dvec3 below = base + (rise - 0.15) * up;
    if (glm::length(d) < 0.3 && graspPotential_[g] < under &&
        !kinematics_.environment().collision->segmentHits(glm::vec3(base + 0.55 * up), glm::vec3(below)))
      return true;
  }
  return false;
}

Contacts Locomotion::apply(const Contacts& contacts, const Move& move, long order) const {
  Contacts after = contacts;
  if (move.isRelease()) {
    for (int e = 0; e < kEffectorCount; ++e)
      if (move.releaseMask & (1u << e)) after.grasp[std::size_t(e)] = -1;
    return after;
  }
  // Topping out has no single effector (effector -1): the mantle's own search changes the
  // contacts step by step. Indexing with it wrote before the arrays (UBSan finding).
  if (move.mantle || move.lowerOff || move.scrambleDown) return after;
  after.grasp[std::size_t(move.effector)] = move.target;
  after.since[std::size_t(move.effector)] = order;
  return after;
}

bool Locomotion::precondition(Mode mode, const Contacts& before, const Contacts& after, Mode to) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  auto held = [&](const Contacts& c, int e) -> const GraspPoint& { return grasps[std::size_t(c.grasp[std::size_t(e)])]; };
  if (to == Mode::Free) return false;
  if (mode == to && to == Mode::Walk) {
    // A walking step lands within a step's length of the standing foot (the leading foot
    // does not run ahead of a trailing one left behind a kerb).
    const glm::dvec3 up = kinematics_.up();
    for (int e = kLeftFoot; e <= kRightFoot; ++e) {
      const int other = e == kLeftFoot ? kRightFoot : kLeftFoot;
      if (!after.holds(e) || after.grasp[std::size_t(e)] == before.grasp[std::size_t(e)] || !after.holds(other)) continue;
      glm::dvec3 d = held(after, e).p - held(after, other).p;
      d -= glm::dot(d, up) * up;
      const double longest = params_.stepLength + (acrossGap(held(after, other).p, held(after, e).p) ? params_.gapStride : 0.0);
      if (glm::length(d) > longest) return false;
    }
    return true;
  }
  if (mode == to) return true;
  if (mode == Mode::Walk && to == Mode::Crawl) {
    // Go down on all fours only where a ceiling stops standing: at the new hand hold or
    // within a body length beyond it (one kneels down before a tunnel, not in it); or where
    // the new hold is on a slope too steep to stand on (scrambling up or down it).
    // A low slope with footing on it (a boulder's flank below step height) is stepped onto.
    const double feet = higherFoot(before);
    for (int e = kLeftHand; e <= kRightHand; ++e) {
      if (!after.holds(e) || before.holds(e)) continue;
      const GraspPoint& hand = held(after, e);
      const bool lowRise = glm::dot(hand.p, kinematics_.up()) - feet <= params_.stepRise + 0.02 &&
                           footholdNear(hand.p, feet, feet + params_.stepRise);
      if ((frictionHold(hand, params_) && !lowRise) || ceilingAhead(hand.p, heading(before, after))) return true;
    }
    return false;
  }
  if ((mode == Mode::Crawl || mode == Mode::Climb) && to == Mode::Walk) {
    // Stand up only on walkable ground with room above both feet; from a climb only once
    // the handholds are below the shoulders (topping out, paper Figure 10).
    for (int e = kLeftFoot; e <= kRightFoot; ++e)
      if (!after.holds(e) || !standable(held(after, e), params_) || !headroom_[std::size_t(after.grasp[std::size_t(e)])])
        return false;
    // Out of a crawl only once no ceiling lies ahead either (no standing up between two roofs).
    if (mode == Mode::Crawl)
      for (int e = kLeftHand; e <= kRightHand; ++e)
        if (before.holds(e) && ceilingAhead(held(before, e).p, heading(after, before))) return false;
    if (mode == Mode::Climb) {
      // ...and with no wall right in front of the feet (not at the foot of the wall).
      const glm::dvec3 up = kinematics_.up(), ahead = heading(after, before);
      for (int e = kLeftFoot; e <= kRightFoot; ++e) {
        const glm::dvec3 knee = held(after, e).p + 0.4 * up;
        if (kinematics_.environment().collision->segmentHits(glm::vec3(knee), glm::vec3(knee + 0.8 * ahead)))
          return false;
      }
      // ...and with the hands no higher than a standing body reaches (holding a bar overhead
      // after a drop onto a landing, not letting go high up a wall).
      const double feet = std::max(glm::dot(held(after, kLeftFoot).p, up), glm::dot(held(after, kRightFoot).p, up));
      for (int e = kLeftHand; e <= kRightHand; ++e)
        if (before.holds(e) && glm::dot(held(before, e).p, up) > feet + params_.standingReach) return false;
      // ...and only with the hands behind the feet: a hand on the way ahead (the first bar
      // reached from a platform) is not let go of again.
      const double feetAhead = std::min(graspPotential_[std::size_t(after.grasp[kLeftFoot])],
                                        graspPotential_[std::size_t(after.grasp[kRightFoot])]);
      for (int e = kLeftHand; e <= kRightHand; ++e)
        if (before.holds(e) && graspPotential_[std::size_t(before.grasp[std::size_t(e)])] < feetAhead - 0.1) return false;
    }
    return true;
  }
  if (mode == Mode::Walk && to == Mode::Climb) {
    // Take a handhold on a steep face or overhead, but not the edge of a step low enough to
    // walk up (a kerb, a stair, a 0.5 m block: the walker steps onto its top instead).
    const glm::dvec3 up = kinematics_.up();
    const double feet = higherFoot(before);
    for (int e = kLeftHand; e <= kRightHand; ++e) {
      if (!after.holds(e) || before.holds(e)) continue;
      const int g = after.grasp[std::size_t(e)];
      // The foothold beside such a low hold may be a knee-up higher than a step (crestRise of
      // a leg): on a narrow rock or block the low hold is on the face under a top one steps
      // onto (h4-rock-homer-0.8), and a hand there bends the body over the knee going up.
      const double kneeUp = params_.crestRise * kinematics_.character().limbLength(kLeftFoot);
      if (glm::dot(grasps[std::size_t(g)].p, up) - feet <= params_.stepRise + 0.02 &&
          (stepEdge_[std::size_t(g)] || footholdNear(grasps[std::size_t(g)].p, feet, feet + std::max(params_.stepRise, kneeUp))))
        return false;
      return upness(held(after, e)) < params_.steepCosine;
    }
    return false;
  }
  if (mode == Mode::Climb && to == Mode::Swing) {
    // Let the feet go only when both hands hang from handholds one can hang under (bars,
    // rungs, roofs): on a wall's face the feet stay on the wall...
    double handsFront = std::numeric_limits<double>::infinity();
    for (int e = kLeftHand; e <= kRightHand; ++e) {
      if (!after.holds(e) || held(after, e).type == GraspType::Load || upness(held(after, e)) > -0.5) return false;
      handsFront = std::min(handsFront, graspPotential_[std::size_t(after.grasp[std::size_t(e)])]);
    }
    // ...and only feet left behind the leading hand: a foot that found the landing ahead
    // of the bars stays there.
    for (int e = kLeftFoot; e <= kRightFoot; ++e)
      if (before.holds(e) && graspPotential_[std::size_t(before.grasp[std::size_t(e)])] < handsFront) return false;
    return true;
  }
  if (mode == Mode::Swing && to == Mode::Climb) return true;  // a foot finds a hold
  return false;
}

bool Locomotion::acrossGap(const glm::dvec3& from, const glm::dvec3& to) const {
  const glm::dvec3 up = kinematics_.up();
  const double rise = glm::dot(to - from, up);
  glm::dvec3 along = to - from - rise * up;
  if (std::abs(rise) > params_.highStep || glm::length(along) < 0.3) return false;
  const glm::dvec3 middle = 0.5 * (from + to);
  const double low = std::min(glm::dot(from, up), glm::dot(to, up)) - glm::dot(middle, up);
  return !kinematics_.environment().collision->segmentHits(glm::vec3(middle + 0.05 * up),
                                                           glm::vec3(middle + (low - 0.3) * up));
}

// How far `p` lies out from `from` towards the foot's own side, horizontally across the body;
// NaN for a planar character (one hip point: there is no across).
double Locomotion::outwardOf(const Pose& pose, int foot, const glm::dvec3& from, const glm::dvec3& p) const {
  const Landmarks& l = kinematics_.character().landmarks();
  const glm::dvec3 up = kinematics_.up();
  glm::dvec3 leftward = pose[l.hips[0]] - pose[l.hips[1]];
  leftward -= glm::dot(leftward, up) * up;
  if (glm::length(leftward) < 1e-6) return std::numeric_limits<double>::quiet_NaN();
  const double across = glm::dot(p - from, glm::normalize(leftward));
  return foot == kLeftFoot ? across : -across;
}

bool Locomotion::footOnItsSide(const Pose& pose, int foot, const glm::dvec3& p) const {
  const double outward = outwardOf(pose, foot, pose[kinematics_.character().landmarks().pelvis], p);
  return std::isnan(outward) || outward >= 0.5 * params_.minStepWidth;
}

// A walking foot lands beside the other foot on its own side (no crossed legs), 8 to 45 cm
// apart across the body; in 2D the rule is off.
bool Locomotion::withinStepWidth(const Pose& pose, const Contacts& contacts, int foot, const glm::dvec3& target) const {
  const int other = foot == kLeftFoot ? kRightFoot : kLeftFoot;
  if (!contacts.holds(other)) return footOnItsSide(pose, foot, target);
  const double outward = outwardOf(pose, foot, kinematics_.grasp(contacts.grasp[std::size_t(other)]).p, target);
  return std::isnan(outward) || (outward >= params_.minStepWidth && outward <= params_.maxStepWidth);
}

std::vector<Move> Locomotion::candidates(const Pose& pose, const Contacts& contacts, Mode mode) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const CharacterModel& character = kinematics_.character();
  std::vector<Move> moves;
  for (int e = 0; e < kEffectorCount; ++e) {
    const glm::dvec3 limbRoot = pose[character.limbRootJoint(e)];
    const double reach = params_.reachFraction * character.limbLength(e);
    // How far from the goal the limb is now: at its grasp. A free limb of a walker counts
    // from the leading foot, so a hand goes down beyond it; on holds (a hand let go on the
    // bars, a foot swinging free) it counts from the rearmost hold, so it may take a hold
    // level with the others again.
    double from = kinematics_.potential(pose);
    if (contacts.holds(e)) {
      from = graspPotential_[std::size_t(contacts.grasp[std::size_t(e)])];
    } else if (contacts.count() > 0) {
      const bool walking = mode == Mode::Walk;
      from = walking ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
      for (int o = 0; o < kEffectorCount; ++o) {
        if (!contacts.holds(o)) continue;
        const double held = graspPotential_[std::size_t(contacts.grasp[std::size_t(o)])];
        from = walking ? std::min(from, held) : std::max(from, held);
      }
    }
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      if (int(g) == contacts.grasp[std::size_t(e)]) continue;
      if (contacts.holdsGrasp(int(g)) || !std::isfinite(graspPotential_[g])) continue;
      const double distance = glm::length(grasps[g].p - limbRoot);
      if (distance > reach + params_.transitionReachSlack) continue;  // hopeless even after adjusting
      Move move;
      move.effector = e;
      move.target = int(g);
      const Contacts after = apply(contacts, move, 0);
      move.resultMode = classify(after, grasps);
      // A change of mode may need a large change of posture first (kneeling down to crawl).
      // So may the next bar: a hanging body swings forward before it reaches.
      // So may a walker's high step down (or up): the body crouches over the stance foot before
      // the leg reaches a foothold half a metre lower (a walker standing tall cannot).
      bool highStep = false;
      for (int f = kLeftFoot; f <= kRightFoot && mode == Mode::Walk && !isHand(e); ++f)
        highStep = highStep || (contacts.holds(f) && std::abs(glm::dot(grasps[g].p - grasps[std::size_t(contacts.grasp[std::size_t(f)])].p,
                                                                        kinematics_.up())) > params_.highStep);
      // So may a stride over a gap: the body moves over the stance foot first.
      for (int f = kLeftFoot; f <= kRightFoot && mode == Mode::Walk && !isHand(e); ++f)
        highStep = highStep || (f != e && contacts.holds(f) &&
                                acrossGap(grasps[std::size_t(contacts.grasp[std::size_t(f)])].p, grasps[g].p));
      const bool bigChange = move.resultMode != mode || mode == Mode::Swing || highStep;
      if (distance > reach + (bigChange ? params_.transitionReachSlack : params_.reachSlack)) continue;
      if (!canUse(move.resultMode, e, grasps[g], params_)) continue;
      // A crest gives the foot no tread to push up from: a walker steps onto one at most
      // crestRise above the other foot (a knee at hip height), no higher.
      if (move.resultMode == Mode::Walk && !isHand(e) && crest(grasps[g], params_)) {
        const int other = e == kLeftFoot ? kRightFoot : kLeftFoot;
        if (contacts.holds(other) &&
            glm::dot(grasps[g].p - grasps[std::size_t(contacts.grasp[std::size_t(other)])].p, kinematics_.up()) >
                params_.crestRise * character.limbLength(e))
          continue;
      }
      if (move.resultMode == Mode::Walk && !headroom_[g]) continue;  // no walking where one cannot stand
      if (move.resultMode == Mode::Walk && !isHand(e) && !withinStepWidth(pose, contacts, e, grasps[g].p)) continue;
      if (!edgeExists(mode, move.resultMode) || !precondition(mode, contacts, after, move.resultMode)) continue;
      const double progress = from - graspPotential_[g];
      if (progress < params_.minProgress) continue;
      // Kneeling down, the hands go a crawling body's length ahead of the leading foot.
      const double stride = mode == Mode::Walk && move.resultMode == Mode::Crawl ? params_.kneelReach
                                                                                 : params_.stride[modeIndex(move.resultMode)];
      // A change of mode whose precondition holds is taken early, before the current mode
      // runs into what motivates it (kneeling before the tunnel, not under its roof).
      const double modeTerm = move.resultMode == mode ? -params_.modePenalty[modeIndex(mode)] : params_.transitionBonus;
      move.score = std::min(progress, stride) - 0.5 * std::max(0.0, progress - stride) + modeTerm -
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
  // Topping out (climb -> walk through a mantle): a hand at a top edge, the top within reach.
  // So does a scrambler whose hands reached the top of its slope with a foot still on the
  // slope's friction holds (crawl -> walk): the same press-up onto the top.
  // And so does a crawler whose hands reached a top higher than a step above its feet (a
  // rounded top gives load points only, so the hands there make a crawl, not a climb).
  bool scrambling = false, topAhead = true;
  double highestFoot = -std::numeric_limits<double>::infinity();
  const int top = topEdge(contacts);
  for (int e = kLeftFoot; e <= kRightFoot; ++e) {
    if (!contacts.holds(e)) continue;
    const GraspPoint& foot = grasps[std::size_t(contacts.grasp[std::size_t(e)])];
    // Up onto a top ahead only: a crab going down feet first has its hands on the top behind it.
    topAhead = topAhead && top >= 0 &&
               graspPotential_[std::size_t(top)] < graspPotential_[std::size_t(contacts.grasp[std::size_t(e)])];
    scrambling |= mode == Mode::Crawl && frictionHold(foot, params_);
    highestFoot = std::max(highestFoot, glm::dot(foot.p, kinematics_.up()));
  }
  const bool handsOnTop = mode == Mode::Crawl && top >= 0 && topAhead &&
                          glm::dot(grasps[std::size_t(top)].p, kinematics_.up()) - highestFoot > params_.stepRise;
  if (mode == Mode::Climb || (scrambling && topAhead) || handsOnTop) {
    Move mantle;
    mantle.mantle = true;
    mantle.resultMode = Mode::Walk;
    mantle.footholds = topFootholds(pose, contacts);
    mantle.score = 10.0;
    if (mantle.footholds.size() >= 2) moves.push_back(mantle);
  }
  // Stepping off a drop too deep to step down (walk -> walk through a short fall).
  const bool standing = mode == Mode::Walk && contacts.footCount() == 2 && contacts.handCount() == 0;
  if (standing) {
    Move lower = lowerOffMove(pose, contacts);
    if (!lower.footholds.empty()) moves.push_back(lower);
  }
  // Scrambling down a slope: from standing at its brink, or on down it from a seated crab.
  if (standing || (mode == Mode::Crawl && contacts.footCount() == 2 && contacts.handCount() == 2)) {
    Move down = scrambleDownMove(contacts);
    if (!down.footholds.empty()) moves.push_back(down);
  }
  std::stable_sort(moves.begin(), moves.end(), [](const Move& a, const Move& b) { return a.score > b.score; });
  return moves;
}

int Locomotion::topEdge(const Contacts& contacts) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  int edge = -1;
  for (int e = kLeftHand; e <= kRightHand; ++e)
    if (contacts.holds(e) && (edge < 0 || glm::dot(grasps[std::size_t(contacts.grasp[std::size_t(e)])].p, up) >
                                              glm::dot(grasps[std::size_t(edge)].p, up)))
      edge = contacts.grasp[std::size_t(e)];
  return edge;
}

std::vector<int> Locomotion::topFootholds(const Pose& pose, const Contacts& contacts) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  const int edge = topEdge(contacts);
  if (edge < 0) return {};
  const glm::dvec3 grip = grasps[std::size_t(edge)].p;
  // Over the edge: horizontally away from the body, towards the hands.
  glm::dvec3 over = grip - pose[0];
  over -= glm::dot(over, up) * up;
  if (glm::length(over) < 1e-6) return {};
  over = glm::normalize(over);
  // Level with the edge (or the top itself), up to a body length beyond it (where the hands
  // go when the body has rolled over onto all fours).
  std::vector<std::pair<double, int>> found, rising;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const GraspPoint& hold = grasps[g];
    if (!standable(hold, params_) || !headroom_[g]) continue;
    if (!std::isfinite(graspPotential_[g])) continue;
    const glm::dvec3 d = hold.p - grip;
    const double beyond = glm::dot(d, over);
    if (beyond < 0.05 || beyond > 1.6) continue;
    rising.push_back({beyond, int(g)});
    if (std::abs(glm::dot(d, up)) > 0.15) continue;
    if (contacts.holdsGrasp(int(g))) continue;
    found.push_back({beyond, int(g)});
  }
  // With fewer than two, a top that goes on rising beyond the edge at a slope one stands on
  // (a rounded rock's flank, the hands on it): the holds in a row from the edge, each at most
  // 0.3 m beyond the one before (the section's neighbours, not a hold on another block or a
  // wall's next jug straight above) and rising at most tan(35 deg) of that, plus 3 cm.
  const double slope = std::sqrt(1.0 - params_.standCosine * params_.standCosine) / params_.standCosine;
  std::sort(rising.begin(), rising.end());
  auto row = [&](const glm::dvec3& from, double farthest) {
    std::vector<std::pair<double, int>> holds;
    glm::dvec3 last = from;
    for (const auto& r : rising) {
      if (r.first > farthest + 1e-9) break;
      const glm::dvec3 d = grasps[std::size_t(r.second)].p - last;
      const double ahead = glm::dot(d, over), rise = glm::dot(d, up);
      if (ahead > 0.3) break;
      if (ahead < 0.05 || std::abs(rise) > slope * ahead + 0.03) continue;  // beside the last one, or not its neighbour
      last = grasps[std::size_t(r.second)].p;
      if (!contacts.holdsGrasp(r.second)) holds.push_back(r);
    }
    return holds;
  };
  const bool levelTop = found.size() >= 2;
  if (!levelTop && standable(grasps[std::size_t(edge)], params_)) found = row(grip, 1.6);
  std::sort(found.begin(), found.end());
  std::vector<int> out;
  for (const auto& f : found) out.push_back(f.second);
  // A top that rises to a crest between its near and far level holds beyond a rim (a peaked
  // roof from its eave): the row of neighbours from the nearest level hold over the crest
  // comes after the level holds, so the second foot has a hold behind the hands once they are
  // over the crest. Last, so the holds the hands take first and the feet try first are the
  // level ones as before; and not from a load point (a rounded top's flank), where the extra
  // tries let rocktop2d press up on one hand (docs/locomotion.md).
  if (levelTop && grasps[std::size_t(edge)].type != GraspType::Load) {
    for (const auto& r : row(grasps[std::size_t(found.front().second)].p, found.back().first))
      if (std::find(out.begin(), out.end(), r.second) == out.end()) out.push_back(r.second);
  }
  return out;
}

Move Locomotion::lowerOffMove(const Pose& pose, const Contacts& contacts) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const CollisionWorld& world = *kinematics_.environment().collision;
  const glm::dvec3 up = kinematics_.up();
  auto horizontal = [&](glm::dvec3 d) { return d - glm::dot(d, up) * up; };
  Move lower;
  lower.lowerOff = true;
  lower.resultMode = Mode::Walk;
  lower.score = 10.0;
  const double feet = higherFoot(contacts);
  double feetPotential = std::numeric_limits<double>::infinity();
  for (int e = kLeftFoot; e <= kRightFoot; ++e)
    feetPotential = std::min(feetPotential, graspPotential_[std::size_t(contacts.grasp[std::size_t(e)])]);
  // A walking step reaches down about a leg's length; deeper drops are stepped off. Past a
  // lip that bulges out below the rim (an undercut boulder's far side) the swinging leg meets
  // the bulge, so there drops deeper than a step up (stepRise) are stepped off too.
  const double shallowest = kinematics_.character().limbLength(kLeftFoot);
  const double shallowestPastALip = params_.stepRise;
  // Per landing (a standable hold with headroom that deep below, nearer the goal): the rim is
  // the hold level with a foot farthest out towards it, within a stride of the front foot,
  // and nothing lies just beyond the rim down to the landing's level. Level with either foot:
  // on a rounded top the front foot stands lower than the rear one, nearer the lip.
  auto levelWithAFoot = [&](const glm::dvec3& p) {
    for (int e = kLeftFoot; e <= kRightFoot; ++e)
      if (std::abs(glm::dot(p - grasps[std::size_t(contacts.grasp[std::size_t(e)])].p, up)) <= 0.05) return true;
    return false;
  };
  std::vector<std::pair<double, int>> landings;
  for (std::size_t l = 0; l < grasps.size(); ++l) {
    const double drop = feet - glm::dot(grasps[l].p, up);
    if (drop <= shallowestPastALip || drop > params_.lowerDepth || !standable(grasps[l], params_) || !headroom_[l])
      continue;
    if (!(graspPotential_[l] < feetPotential - params_.minProgress)) continue;
    const glm::dvec3 toLanding = horizontal(grasps[l].p - pose[0]);
    if (glm::length(toLanding) < 1e-6) continue;
    const glm::dvec3 over = glm::normalize(toLanding);
    double front = -std::numeric_limits<double>::infinity();
    for (int e = kLeftFoot; e <= kRightFoot; ++e)
      front = std::max(front, glm::dot(grasps[std::size_t(contacts.grasp[std::size_t(e)])].p - pose[0], over));
    int rim = -1;
    double rimOut = -std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      if ((grasps[g].type == GraspType::Pendent && !crest(grasps[g], params_)) || !levelWithAFoot(grasps[g].p)) continue;
      const double out = glm::dot(grasps[g].p - pose[0], over);
      if (out > rimOut && out < front + params_.stride[0] && glm::length(horizontal(grasps[g].p - pose[0])) < 1.2)
        rimOut = out, rim = int(g);
    }
    if (rim < 0 || !contacts.holdsGrasp(rim)) continue;  // the walker stands on the rim
    const double rimDrop = glm::dot(grasps[std::size_t(rim)].p - grasps[l].p, up);
    if (rimDrop <= shallowestPastALip || rimDrop > params_.lowerDepth) continue;
    const double beyond = glm::dot(grasps[l].p - grasps[std::size_t(rim)].p, over);
    if (beyond < 0.1 || beyond > 1.2) continue;
    // A free fall line beyond the rim down to the landing's level: a drop, not a wall. Just
    // beyond the rim (0.1 m) at a sharp ledge. Beyond a rounded rim whose lip curves down and
    // bulges out below it (a boulder's overhanging side), the first clear vertical, 5 cm apart,
    // no farther out than the landing, reached from the rim over the lip without meeting it.
    // The verticals before it follow the lip down: each meets it at most highStep below where
    // the one before did (the first: below the rim); a deeper meeting is a tread or a lower
    // ledge, a step down, not the lip.
    const glm::dvec3 rimAt = grasps[std::size_t(rim)].p;
    double fall = -1.0, lipDepth = 0.0;
    std::vector<glm::dvec2> lip;
    for (int k = 0; 0.1 + 0.05 * k <= beyond + 1e-9; ++k) {
      const double out = 0.1 + 0.05 * k;
      const glm::dvec3 edge = rimAt + out * over;
      if (k > 0 && world.segmentHits(glm::vec3(rimAt + 0.05 * up), glm::vec3(edge + 0.05 * up))) break;
      auto hitsDownTo = [&](double depth) {
        return world.segmentHits(glm::vec3(edge + 0.05 * up), glm::vec3(edge - depth * up));
      };
      if (!hitsDownTo(rimDrop - 0.1)) {
        fall = out;
        break;
      }
      if (!hitsDownTo(lipDepth + params_.highStep)) break;
      double clear = -0.05, hit = lipDepth + params_.highStep;  // where the lip is met, to 1 cm
      while (hit - clear > 0.01) {
        const double mid = 0.5 * (clear + hit);
        (hitsDownTo(mid) ? hit : clear) = mid;
      }
      lipDepth = std::max(lipDepth, hit);
      lip.push_back({out, lipDepth});
    }
    const bool shallowerThanALeg = drop <= shallowest || rimDrop <= shallowest;
    if (fall < 0 || (lip.empty() && shallowerThanALeg)) continue;
    // Past a lip, a drop shallower than a leg is stepped off only where the lip's face gives no
    // foothold or friction hold between the rim and the fall line: a face that does is a slope
    // to walk or scramble down (without this, every point of a 35-60 degree slope is a rim with
    // a lip, and the step-offs offered there, each failing, used the rounds of fr-etr-39-down).
    auto faceHasAHold = [&] {
      for (std::size_t g = 0; g < grasps.size(); ++g) {
        const glm::dvec3 d = grasps[g].p - rimAt;
        const double out = glm::dot(d, over), depth = -glm::dot(d, up);
        if (int(g) != rim && out > 0.02 && out <= fall + 0.05 && depth > 0.05 && depth < rimDrop - 0.05 &&
            (standable(grasps[g], params_) || frictionHold(grasps[g], params_)))
          return true;
      }
      return false;
    };
    if (shallowerThanALeg && faceHasAHold()) continue;
    if (lower.target >= 0 && lower.target != rim) continue;  // one rim per move
    lower.target = rim;
    if (fall > lower.fallLine) lower.fallLine = fall, lower.lip = lip;
    landings.push_back({beyond, int(l)});
  }
  std::sort(landings.begin(), landings.end());
  for (const auto& l : landings) lower.footholds.push_back(l.second);
  return lower;
}

}  // namespace clamber
