// Scrambling down a slope too steep to walk (issue 9; docs/locomotion.md, "Down a slope too
// steep to walk"): where the move starts and which holds it uses. Facing down a steep slab, a
// person goes down on hands and feet, feet first, the hands behind (a crab). The
// planar figure cannot turn round to face the slope, and facing down it on all fours its knees
// (which fold the shin backwards) would point into the slope: the crab is its way down.

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "src/locomotion/Locomotion.h"

namespace clamber {
namespace {

// The slope's holds the feet go to: this far below the front foot and ahead of it [m]
constexpr double kSlopeDrop[2] = {0.05, 1.0};
constexpr double kSlopeAhead[2] = {0.1, 1.0};
// The hands' holds: level with the brink (within this height) and up to this far behind it, or
// a little beyond it (the rim's corner); the arms are shorter than the torso, so seated over the
// slope's first metre the hands reach the top only near the brink [m]
constexpr double kBrinkLevel = 0.2;
constexpr double kHandsBehind = 0.5, kHandsBeyond = 0.15;

}  // namespace

Move Locomotion::scrambleDownMove(const Contacts& contacts) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  auto horizontal = [&](glm::dvec3 d) { return d - glm::dot(d, up) * up; };
  Move down;
  down.scrambleDown = true;
  down.resultMode = Mode::Crawl;
  down.score = 10.0;
  if (contacts.footCount() == 2 && contacts.handCount() == 2) return crabOnMove(contacts, down);
  if (contacts.footCount() != 2 || contacts.handCount() != 0) return down;
  const int left = contacts.grasp[kLeftFoot], right = contacts.grasp[kRightFoot];
  const int front = graspPotential_[std::size_t(right)] < graspPotential_[std::size_t(left)] ? right : left;
  const glm::dvec3 brink = grasps[std::size_t(front)].p;
  const double frontPotential = graspPotential_[std::size_t(front)];
  const double leg = kinematics_.character().limbLength(kLeftFoot);
  const double feet = higherFoot(contacts);
  // A walking step on (a foothold nearer the goal within a step of the front foot, no deeper
  // than a leg reaches down): walk to the brink first, or walk on.
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    if (!standable(grasps[g], params_) || !headroom_[g] || contacts.holdsGrasp(int(g))) continue;
    if (!(graspPotential_[g] < frontPotential - params_.minProgress)) continue;
    const double height = glm::dot(grasps[g].p, up);
    if (height < feet - leg || height > feet + params_.stepRise) continue;
    if (glm::length(horizontal(grasps[g].p - brink)) <= params_.stepLength) return down;
  }
  // The slope below: friction holds a crawler's feet take, nearer the goal, nearest first.
  std::vector<std::pair<double, int>> slope;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const GraspPoint& hold = grasps[g];
    if (!frictionHold(hold, params_) || !canUse(Mode::Crawl, kLeftFoot, hold, params_)) continue;
    if (!(graspPotential_[g] < frontPotential - params_.minProgress)) continue;
    const double drop = glm::dot(brink - hold.p, up), ahead = glm::length(horizontal(hold.p - brink));
    if (drop < kSlopeDrop[0] || drop > kSlopeDrop[1] || ahead < kSlopeAhead[0] || ahead > kSlopeAhead[1]) continue;
    slope.push_back({ahead, int(g)});
  }
  if (slope.size() < 2) return down;
  std::sort(slope.begin(), slope.end());
  const glm::dvec3 over = glm::normalize(horizontal(grasps[std::size_t(slope.front().second)].p - brink));
  // The hands' holds near the brink, nearest it first (the feet's holds too: they are free once
  // the feet are on the slope).
  std::vector<std::pair<double, int>> hands;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const GraspPoint& hold = grasps[g];
    if (!canUse(Mode::Crawl, kLeftHand, hold, params_) || frictionHold(hold, params_)) continue;
    if (std::abs(glm::dot(hold.p - brink, up)) > kBrinkLevel) continue;
    const double behind = -glm::dot(hold.p - brink, over);
    if (behind < -kHandsBeyond || behind > kHandsBehind) continue;
    hands.push_back({std::abs(behind), int(g)});
  }
  if (hands.size() < 2) return down;
  std::sort(hands.begin(), hands.end());
  for (const auto& h : hands) down.handholds.push_back(h.second);
  for (const auto& s : slope) down.footholds.push_back(s.second);
  return down;
}

// The crab seated on the slope (both hands held above both feet and no nearer the goal, a
// foot still on a friction hold) goes on down it, a leg at a time (Planner.cpp: a leg is a
// cycle of the gait): the feet's holds in `footholds`, the hands' in `handholds`.
Move Locomotion::crabOnMove(const Contacts& contacts, Move down) const {
  const std::vector<GraspPoint>& grasps = kinematics_.environment().grasps;
  const glm::dvec3 up = kinematics_.up();
  auto hold = [&](int e) { return contacts.grasp[std::size_t(e)]; };
  auto height = [&](int e) { return glm::dot(grasps[std::size_t(hold(e))].p, up); };
  const double feetTop = std::max(height(kLeftFoot), height(kRightFoot));
  const double feetNearest = std::min(graspPotential_[std::size_t(hold(kLeftFoot))], graspPotential_[std::size_t(hold(kRightFoot))]);
  for (int h = kLeftHand; h <= kRightHand; ++h)
    if (!(height(h) > feetTop + 0.1) || graspPotential_[std::size_t(hold(h))] < feetNearest) return down;
  if (!frictionHold(grasps[std::size_t(hold(kLeftFoot))], params_) && !frictionHold(grasps[std::size_t(hold(kRightFoot))], params_))
    return down;
  for (int f = kLeftFoot; f <= kRightFoot; ++f) down.footholds.push_back(hold(f));
  for (int h = kLeftHand; h <= kRightHand; ++h) down.handholds.push_back(hold(h));
  return down;
}

}  // namespace clamber
