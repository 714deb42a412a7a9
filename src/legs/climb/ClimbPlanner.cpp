#include "src/legs/climb/ClimbPlanner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <queue>
#include <string>

#include <glm/geometric.hpp>

#include "src/character/Skeleton.h"
#include "src/motion/Motion.h"

namespace clamber {
namespace {

const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kPi = 3.14159265358979323846;

// The character's right when it faces the wall (body frame: x forward, y up, z right).
glm::dvec3 rightOf(const ClimbWall& wall) { return glm::cross(-wall.outward, kUp); }

const int kClimbMode = 2;
// Largest joint travel between frames: verify's 0.10 m (CONTRACT.md, continuity) with room.  [m]
const double kFrameStep = 0.09;
const double kMaxFrameStep = 0.0995;
const double kLeanStep = 0.1;  // ClimbWall::trunkLean's steps [rad]
const float kGrazeTolerance = 0.006f;  // CharacterModel::modePosture: 0 walk, 1 crawl, 2 climb, 3 swing


// Limb root joints (shoulders, hips) relative to the pelvis of the climbing body facing the
// wall: its torso keeps its posture, so these stay put as the pelvis moves.
std::array<glm::dvec3, kEffectorCount> limbRootOffsets(const CharacterModel& character, const ClimbWall& wall) {
  const Config q = climbingBody(character, wall, glm::dvec3(0.0));
  Pose pose;
  character.forwardKinematics(q, pose);
  const glm::dvec3 pelvis = pose[character.landmarks().pelvis];
  std::array<glm::dvec3, kEffectorCount> offsets{};
  for (int e = 0; e < kEffectorCount; ++e) offsets[std::size_t(e)] = pose[character.limbRootJoint(e)] - pelvis;
  return offsets;
}

struct StanceKey {
  std::array<int, kEffectorCount> hold;
  bool operator<(const StanceKey& other) const { return hold < other.hold; }
};

}  // namespace

// A hand hooks over a hold from above on the climber's side of it; a foot stands on a
// foothold or on a hybrid (a jug's top, the toe rule).
bool handHold(const GraspPoint& g, const ClimbWall& wall) {
  return g.type != GraspType::Load && g.n.y > 0.0 && glm::dot(g.n, wall.outward) > -0.2;
}
// (A hybrid on an edge must face the climber: the foot points at the wall, and on a jug's
// side edge its toe would be in the wall.)
bool footHold(const GraspPoint& g, const ClimbWall& wall) {
  return g.type != GraspType::Pendent && g.n.y > 0.3 && (g.type == GraspType::Load || glm::dot(g.n, wall.outward) > 0.3);
}

Config climbingBody(const CharacterModel& character, const ClimbWall& wall, const glm::dvec3& pelvis) {
  return character.modePosture(kClimbMode, character.standingPose(pelvis, -wall.outward));
}

Hold climbContact(const GraspPoint& g, int effector) {
  if (isHand(effector) || g.type == GraspType::Load) return Hold{g.p, g.n};
  return Hold{g.p, kUp};
}

int coordinateOf(const CharacterModel& character, const std::string& name) {
  for (int j = 0; j < character.dof(); ++j)
    if (character.coordinateName(j) == name) return j;
  return -1;
}

Config configOf(const CharacterModel& character, const MotionFrame& frame) {
  Config q;
  q.size = character.dof();
  for (int j = 0; j < q.size; ++j) q[j] = frame.q[std::size_t(j)];
  return q;
}

int ClimbStance::heldCount() const {
  int n = 0;
  for (int h : hold) n += h >= 0;
  return n;
}

namespace {

using LimbRoots = std::array<glm::dvec3, kEffectorCount>;

bool placeWith(const LimbRoots& offsets, const std::vector<GraspPoint>& grasps, const CharacterModel& character,
               const ClimbWall& wall, const ClimbParams& params, ClimbStance& stance) {
  glm::dvec3 mean(0.0);
  double lowest = HUGE_VAL, highest = -HUGE_VAL;
  int held = 0;
  for (int e = 0; e < kEffectorCount; ++e) {
    const int h = stance.hold[std::size_t(e)];
    if (h < 0) continue;
    const glm::dvec3& p = grasps[std::size_t(h)].p;
    mean += p;
    lowest = std::min(lowest, p.y);
    highest = std::max(highest, p.y);
    ++held;
  }
  if (held == 0) return false;
  mean /= double(held);
  const glm::dvec3 right = rightOf(wall);
  bool found = false;
  double best = HUGE_VAL;
  glm::dvec3 bestPelvis(0.0);
  // The pelvis off the holds' mean by standOff, a little to either side, at any height from
  // the lowest hold to 1.2 m above the highest: the most comfortable place that reaches all.
  for (double side : {0.0, -0.1, 0.1})
    for (double y = lowest; y <= highest + 1.2; y += 0.03) {
      glm::dvec3 pelvis = mean + wall.outward * params.standOff + right * side;
      pelvis.y = y;
      double discomfort = 0.0;
      bool reaches = true;
      for (int e = 0; e < kEffectorCount && reaches; ++e) {
        const int h = stance.hold[std::size_t(e)];
        if (h < 0) continue;
        const glm::dvec3 root = pelvis + offsets[std::size_t(e)];
        const glm::dvec3& p = grasps[std::size_t(h)].p;
        const double span = glm::length(p - root) / character.limbLength(e);
        // Feet below the hips (knees down the wall, not a frog's squat above its feet).
        reaches = span <= params.reachFraction && (isHand(e) || p.y < root.y - 0.1);
        const double comfy = isHand(e) ? params.comfyFraction : params.comfyLegFraction;
        discomfort += (span - comfy) * (span - comfy);
      }
      if (!reaches) continue;
      discomfort += 0.01 * side * side;  // centred when it can be
      if (discomfort < best) {
        best = discomfort;
        bestPelvis = pelvis;
        found = true;
      }
    }
  if (!found) return false;
  stance.pelvis = bestPelvis;
  stance.discomfort = best;
  return true;
}

}  // namespace

bool placePelvis(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const ClimbWall& wall,
                 const ClimbParams& params, ClimbStance& stance) {
  return placeWith(limbRootOffsets(character, wall), grasps, character, wall, params, stance);
}

namespace {

std::vector<Config> continuousMove(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                   const CollisionWorld& world, const ClimbStance& staying, int mover,
                                   std::vector<Config> postures);

// planHoldSequence's search, to the top (goal null) or to planHoldSequenceTo's goal.
std::vector<ClimbStance> searchStances(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                       const ClimbWall& wall, const ClimbStance& start, const ClimbParams& params,
                                       std::chrono::steady_clock::time_point deadline, const CollisionWorld* clearOf,
                                       const ClimbGoal* goal) {
  const LimbRoots offsets = limbRootOffsets(character, wall);
  auto place = [&](ClimbStance& s) { return placeWith(offsets, grasps, character, wall, params, s); };
  ClimbStance first = start;
  first.moved = -1;
  if (!place(first)) return {};
  const glm::dvec3 right = rightOf(wall);
  // Feet leave the ground for the wall's holds; they do not shuffle about on the ground
  // (a floor's lattice would multiply the stances by hundreds).
  double groundHeight = HUGE_VAL;
  for (int e : {kLeftFoot, kRightFoot})
    if (first.hold[std::size_t(e)] >= 0) groundHeight = std::min(groundHeight, grasps[std::size_t(first.hold[std::size_t(e)])].p.y);
  std::vector<int> hands, feet;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (handHold(grasps[i], wall)) hands.push_back(int(i));
    if (footHold(grasps[i], wall) && grasps[i].p.y > groundHeight + 0.1) feet.push_back(int(i));
  }
  if (goal)
    for (int h : goal->feetOn)
      if (std::find(feet.begin(), feet.end(), h) == feet.end()) feet.push_back(h);
  auto onGoalFeet = [&](const ClimbStance& s, int e) {
    const int h = s.hold[std::size_t(e)];
    if (h < 0) return false;
    return !goal || goal->feetOn.empty() || std::find(goal->feetOn.begin(), goal->feetOn.end(), h) != goal->feetOn.end();
  };
  // A hand's distance still to go: up to the top, or to within the goal's radius of its point.
  auto handToGo = [&](const ClimbStance& s, int e) {
    const int g = s.hold[std::size_t(e)];
    if (goal) {
      const glm::dvec3 p = g >= 0 ? grasps[std::size_t(g)].p : s.pelvis + 0.5 * kUp;
      return std::max(0.0, glm::length(p - goal->point) - goal->radius);
    }
    const double y = g >= 0 ? grasps[std::size_t(g)].p.y : s.pelvis.y;
    return std::max(0.0, wall.topHeight - y);
  };
  auto arrived = [&](const ClimbStance& s, int e) {
    if (s.hold[std::size_t(e)] < 0) return false;
    if (goal) return handToGo(s, e) <= 0.0;
    return grasps[std::size_t(s.hold[std::size_t(e)])].p.y >= wall.topHeight - 0.03;
  };
  auto isGoal = [&](const ClimbStance& s) {
    return arrived(s, kLeftHand) && arrived(s, kRightHand) && onGoalFeet(s, kLeftFoot) && onGoalFeet(s, kRightFoot);
  };
  // Admissible: what each hand still has to go, and a hold's travel is at least that.
  // With feet goals (a traverse), each foot's distance to the nearest of them as well.
  auto footToGo = [&](const ClimbStance& s, int e) {
    if (!goal || goal->feetOn.empty()) return 0.0;
    const int g = s.hold[std::size_t(e)];
    const glm::dvec3 p = g >= 0 ? grasps[std::size_t(g)].p : s.pelvis - 0.6 * kUp;
    double nearest = HUGE_VAL;
    for (int h : goal->feetOn) nearest = std::min(nearest, glm::length(grasps[std::size_t(h)].p - p));
    return nearest;
  };
  auto remaining = [&](const ClimbStance& s) {
    return handToGo(s, kLeftHand) + handToGo(s, kRightHand) + footToGo(s, kLeftFoot) + footToGo(s, kRightFoot);
  };
  // Left of right (no crossed limbs), apart, feet under the hands.
  auto consistent = [&](const ClimbStance& s) {
    for (auto [left, r] : {std::pair<int, int>{kLeftHand, kRightHand}, std::pair<int, int>{kLeftFoot, kRightFoot}}) {
      const int a = s.hold[std::size_t(left)], b = s.hold[std::size_t(r)];
      if (a < 0 || b < 0) continue;
      const glm::dvec3 &pa = grasps[std::size_t(a)].p, &pb = grasps[std::size_t(b)].p;
      if (glm::dot(pb - pa, right) < 0.0 || glm::length(pb - pa) < params.minLimbGap) return false;
    }
    double lowerHand = HUGE_VAL;
    for (int e : {kLeftHand, kRightHand})
      if (s.hold[std::size_t(e)] >= 0) lowerHand = std::min(lowerHand, grasps[std::size_t(s.hold[std::size_t(e)])].p.y);
    for (int e : {kLeftFoot, kRightFoot})
      if (s.hold[std::size_t(e)] >= 0 && grasps[std::size_t(s.hold[std::size_t(e)])].p.y > lowerHand - params.footBelowHand)
        return false;
    return true;
  };

  struct Node {
    ClimbStance stance;
    double cost = 0.0;
    int parent = -1;
    Config arrived;  // the last posture of the move here (checked moves only)
  };
  std::vector<Node> nodes{{first, 0.0, -1, Config{}}};
  std::map<StanceKey, double> bestCost{{StanceKey{first.hold}, 0.0}};
  using Entry = std::pair<double, int>;  // (cost + remaining, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.push({params.greed * remaining(first), 0});
  int expansions = 0;
  while (!open.empty() && expansions < params.maxExpansions) {
    if ((expansions & 15) == 0 && std::chrono::steady_clock::now() > deadline) break;
    const int index = open.top().second;
    open.pop();
    const Node node = nodes[std::size_t(index)];
    if (node.cost > bestCost[StanceKey{node.stance.hold}] + 1e-12) continue;  // stale
    // Lazily, as the stance comes off the queue: the move that reaches it must be clear of
    // the world. When it is not, another way to the same stance may still be.
    // Each move starts from the last posture of the one before, as climbFrames makes them.
    if (clearOf && node.parent >= 0) {
      const Node& parent = nodes[std::size_t(node.parent)];
      const std::vector<Config> postures =
          climbMove(grasps, character, wall, *clearOf, parent.stance, node.stance, params.moveSteps, 0.12,
                    parent.parent >= 0 ? &parent.arrived : nullptr);
      ClimbStance staying = parent.stance;
      staying.hold[std::size_t(node.stance.moved)] = -1;
      if (postures.empty() ||
          (params.continuousMoves && continuousMove(grasps, character, *clearOf, staying, node.stance.moved, postures).empty())) {
        bestCost[StanceKey{node.stance.hold}] = HUGE_VAL;
        continue;
      }
      nodes[std::size_t(index)].arrived = postures.back();
    }
    if (isGoal(node.stance)) {
      std::vector<ClimbStance> out;
      for (int i = index; i >= 0; i = nodes[std::size_t(i)].parent) out.push_back(nodes[std::size_t(i)].stance);
      std::reverse(out.begin(), out.end());
      return out;
    }
    ++expansions;
    for (int e = 0; e < kEffectorCount; ++e) {
      // The others keep holding while this limb moves: at least two of them.
      if (node.stance.heldCount() - (node.stance.hold[std::size_t(e)] >= 0) < 2) continue;
      const int current = node.stance.hold[std::size_t(e)];
      const glm::dvec3 from = current >= 0 ? grasps[std::size_t(current)].p
                                           : node.stance.pelvis + (isHand(e) ? 0.5 : -0.6) * kUp;
      for (int h : isHand(e) ? hands : feet) {
        if (h == current) continue;
        const glm::dvec3& p = grasps[std::size_t(h)].p;
        const double travel = glm::length(p - from);
        if (travel > params.maxHoldMove) continue;
        bool taken = false;
        for (int other : node.stance.hold) taken |= other == h;
        if (taken) continue;
        ClimbStance next = node.stance;
        next.hold[std::size_t(e)] = h;
        next.moved = e;
        if (!consistent(next) || !place(next)) continue;
        const double cost = node.cost + travel + next.discomfort;
        auto [it, inserted] = bestCost.emplace(StanceKey{next.hold}, cost);
        if (!inserted) {
          if (cost >= it->second - 1e-12) continue;
          it->second = cost;
        }
        nodes.push_back({next, cost, index, Config{}});
        open.push({cost + params.greed * remaining(next), int(nodes.size()) - 1});
      }
    }
  }
  return {};
}

}  // namespace

std::vector<ClimbStance> planHoldSequence(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                          const ClimbWall& wall, const ClimbStance& start, const ClimbParams& params,
                                          std::chrono::steady_clock::time_point deadline, const CollisionWorld* clearOf) {
  return searchStances(grasps, character, wall, start, params, deadline, clearOf, nullptr);
}

std::vector<ClimbStance> planHoldSequenceTo(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                            const ClimbWall& wall, const ClimbStance& start, const ClimbParams& params,
                                            std::chrono::steady_clock::time_point deadline, const CollisionWorld* clearOf,
                                            const ClimbGoal& goal) {
  return searchStances(grasps, character, wall, start, params, deadline, clearOf, &goal);
}

namespace {

// No capsule of the body at q meets the world; the links ending at the effectors in
// `holding` are trimmed at that end, as verify trims them (Skeleton.h, kContactTrimRadii).
bool bodyClear(const CharacterModel& character, const CollisionWorld& world, const Config& q,
               const std::array<bool, kEffectorCount>& holding, float tolerance = 0.0f) {
  Pose pose;
  character.forwardKinematics(q, pose);
  const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
  std::vector<Contact> contacts;
  for (int e = 0; e < kEffectorCount; ++e)
    if (holding[std::size_t(e)]) contacts.push_back(Contact{e, 0});
  std::vector<Capsule> capsules;
  frameCapsules(character.skeleton(), joints, contacts, capsules);
  return !world.anyCapsuleIntersects(capsules.data(), capsules.size(), tolerance);
}

std::array<bool, kEffectorCount> holdingOf(const ClimbStance& s) {
  std::array<bool, kEffectorCount> out{};
  for (int e = 0; e < kEffectorCount; ++e) out[std::size_t(e)] = s.hold[std::size_t(e)] >= 0;
  return out;
}

// Puts every limb of `stance` listed in `limbs` on its hold, nearest `near`'s swivel when
// given. With handsAtPoints a hand only reaches its hold's point (no side its forearm must
// come from: between a move's postures an elbow may have to pass the hold's plane to get
// from one swivel to another; verify checks a hand's position, not its forearm's side), and
// a foot that cannot lie flat stands with its toe up.
bool holdLimbs(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
               const ClimbStance& stance, Config& q, const Config* near, bool handsAtPoints = false) {
  for (int e = 0; e < kEffectorCount; ++e) {
    const int h = stance.hold[std::size_t(e)];
    if (h < 0) continue;
    Hold contact = climbContact(grasps[std::size_t(h)], e);
    if (handsAtPoints && isHand(e)) contact.normal = glm::dvec3(0.0);
    auto reach = [&](const Hold& hold) {
      return near ? character.reachHoldNear(q, e, hold, &world, *near) : character.reachHold(q, e, hold, &world);
    };
    if (reach(contact)) continue;
    // A foot that cannot lie flat on its hold (the leg nearly level: a foot onto a ledge
    // from below) stands on it with the toe up as far as the ankle allows.
    if (!(handsAtPoints && !isHand(e) && reach(Hold{contact.point, glm::dvec3(0.0)}))) return false;
  }
  return true;
}

}  // namespace

bool climbPosture(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const ClimbWall& wall,
                  const CollisionWorld& world, const ClimbStance& stance, Config& q) {
  const int pitch = coordinateOf(character, "pitch");
  // Upright, then leaning 0.1, 0.2, ... rad towards the wall and away from it in turn.
  for (int step = 0; step <= 2 * int(std::floor(wall.trunkLean / kLeanStep + 1e-9)); ++step) {
    q = climbingBody(character, wall, stance.pelvis);
    q[pitch] += (step % 2 == 1 ? 1.0 : -1.0) * kLeanStep * ((step + 1) / 2);
    if (holdLimbs(grasps, character, world, stance, q, nullptr) && bodyClear(character, world, q, holdingOf(stance))) return true;
  }
  return false;
}

namespace {

// One try at a move's postures with the moving limb's arc `lift` metres out at most.
std::vector<Config> tryMove(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                            const ClimbWall& wall, const CollisionWorld& world, const ClimbStance& from,
                            const ClimbStance& to, int steps, double lift, const Config& first, const Config& last) {
  const int mover = to.moved;
  const int pitch = coordinateOf(character, "pitch");
  Config previous = first;
  std::vector<Config> out{previous};
  // Where the moving limb starts: its hold, or (free) where the first posture put it.
  Pose pose;
  character.forwardKinematics(previous, pose);
  const int effectorJoint = character.skeleton().effectors[std::size_t(mover)].joint;
  const int fromHold = from.hold[std::size_t(mover)];
  const glm::dvec3 start = fromHold >= 0 ? grasps[std::size_t(fromHold)].p : pose[effectorJoint];
  const GraspPoint& target = grasps[std::size_t(to.hold[std::size_t(mover)])];
  // The arc leaves a hold and comes onto the next from its open side: a hand along the
  // hold's normal (a jug's side edge from beside the jug, not through it), a foot straight
  // out from the wall; off the ground or free, out (and, for a hand, up) from the wall.
  const glm::dvec3 wallOff = isHand(mover) ? glm::normalize(wall.outward + 0.5 * kUp) : wall.outward;
  const glm::dvec3 leaveOff = isHand(mover) && fromHold >= 0 ? glm::normalize(grasps[std::size_t(fromHold)].n) : wallOff;
  const glm::dvec3 arriveOff = isHand(mover) ? glm::normalize(target.n) : wallOff;
  ClimbStance staying = from;
  staying.hold[std::size_t(mover)] = -1;
  for (int i = 1; i <= steps; ++i) {
    const double t = double(i) / steps;
    Config q = climbingBody(character, wall, glm::mix(from.pelvis, to.pelvis, t));
    if (wall.trunkLean > 0.0) q[pitch] = first[pitch] + (last[pitch] - first[pitch]) * t;  // (the lean between stances)
    if (!holdLimbs(grasps, character, world, staying, q, &previous)) return {};
    bool placed = false;
    if (i == steps) {
      placed = character.reachHoldNear(q, mover, climbContact(target, mover), &world, previous);
    } else {
      // An arc off the wall, out and up (a hand leaves a jug's rim and comes back onto it
      // from above; a knee stays off the wall), leaving steeply: sqrt(sin) is already 0.5 of
      // the way out at a twelfth of the move. In the air: no surface normal.
      const double away = lift * std::sqrt(std::sin(t * kPi));
      const glm::dvec3 off = glm::normalize(glm::mix(leaveOff, arriveOff, t) + wallOff);
      const glm::dvec3 point = glm::mix(start, target.p, t) + off * away;
      placed = character.reachHoldNear(q, mover, Hold{point, glm::dvec3(0.0)}, &world, previous);
    }
    if (!placed || !bodyClear(character, world, q, holdingOf(i == steps ? to : staying))) return {};
    out.push_back(q);
    previous = q;
  }
  return out;
}

}  // namespace

std::vector<Config> climbMove(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                              const ClimbWall& wall, const CollisionWorld& world, const ClimbStance& from,
                              const ClimbStance& to, int steps, double lift, const Config* startAt) {
  if (to.moved < 0 || steps < 1) return {};
  Config first;
  if (startAt) first = *startAt;
  else if (!climbPosture(grasps, character, wall, world, from, first)) return {};
  // No arc helps when the stance it ends in has no clear posture (cheap, so first).
  Config last;
  if (!climbPosture(grasps, character, wall, world, to, last)) return {};
  // The arc as asked, then higher, then lower: the first whose postures are all clear.
  for (double scale : {1.0, 1.6, 0.6, 2.2}) {
    std::vector<Config> postures = tryMove(grasps, character, wall, world, from, to, steps, scale * lift, first, last);
    if (!postures.empty()) return postures;
  }
  return {};
}

namespace {

Config blend(const Config& a, const Config& b, double t) {
  Config q = a;
  for (int j = 0; j < a.size; ++j) q[j] = a[j] + (b[j] - a[j]) * t;
  return q;
}

bool sameConfig(const Config& a, const Config& b) {
  for (int j = 0; j < a.size; ++j)
    if (a[j] != b[j]) return false;
  return a.size == b.size;
}

double largestJointStep(const CharacterModel& character, const Config& a, const Config& b) {
  Pose pa, pb;
  character.forwardKinematics(a, pa);
  character.forwardKinematics(b, pb);
  double step = 0.0;
  for (int j = 0; j < pa.size; ++j) step = std::max(step, glm::length(pa[j] - pb[j]));
  return step;
}

// Postures strictly between `a` and `b` (consecutive postures of one move) until no joint
// moves more than `maxStep` from one to the next, appended to `out` in order: each the blend
// of its neighbours' coordinates, the limbs of `staying` put back on their holds (IK, swivel
// nearest the blend: an elbow that jumped between swivels goes round in small steps), the
// moving limb's effector (if any: mover >= 0) half-way between its neighbours' (in the air),
// any other free limb as blended. False when a blend
// is not clear of the world or more than 2^depth postures would be needed.
bool fillBetween(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                 const ClimbStance& staying, int mover, const Config& a, const Config& b, double maxStep, int depth,
                 std::vector<Config>& out, float tolerance = 0.0f) {
  if (largestJointStep(character, a, b) <= maxStep) return true;
  // Out of depth, verify's own limit is the bar (kFrameStep leaves room for rounding).
  if (depth == 0 && largestJointStep(character, a, b) <= kMaxFrameStep) return true;
  if (depth == 0) return false;
  Config middle = blend(a, b, 0.5);
  const Config near = middle;
  if (!holdLimbs(grasps, character, world, staying, middle, &near, true)) return false;
  if (mover >= 0) {
    Pose pa, pb;
    character.forwardKinematics(a, pa);
    character.forwardKinematics(b, pb);
    const int joint = character.skeleton().effectors[std::size_t(mover)].joint;
    const glm::dvec3 point = 0.5 * (pa[joint] + pb[joint]);
    // (Where the straight line's midpoint is out of reach, or reached only by a limb far from
    // the blend (another swivel), the limb keeps the blend: it is free, and the body check
    // below still holds.)
    Config straight = middle;
    if (character.reachHoldNear(straight, mover, Hold{point, glm::dvec3(0.0)}, &world, near) &&
        largestJointStep(character, straight, near) <= maxStep)
      middle = straight;
  }
  if (!bodyClear(character, world, middle, holdingOf(staying), tolerance)) return false;
  return fillBetween(grasps, character, world, staying, mover, a, middle, maxStep, depth - 1, out, tolerance) &&
         (out.push_back(middle), true) &&
         fillBetween(grasps, character, world, staying, mover, middle, b, maxStep, depth - 1, out, tolerance);
}

// A move's postures (climbMove's, first and last kept) made continuous: between each two,
// fillBetween's postures. Where a staying limb's elbow or knee jumps between swivels that no
// blend joins at that place (the ones between are blocked there), the limb takes the later
// swivel earlier: the postures before the jump re-solved nearest the one after them, back to
// the first place from which the blends join. Empty when no such place is found.
std::vector<Config> continuousMove(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                   const CollisionWorld& world, const ClimbStance& staying, int mover,
                                   std::vector<Config> postures) {
  const int depth = 4;
  auto fill = [&](const Config& a, const Config& b, std::vector<Config>& out) {
    return fillBetween(grasps, character, world, staying, mover, a, b, kFrameStep, depth, out);
  };
  std::vector<Config> out{postures.front()};
  for (std::size_t k = 1; k < postures.size(); ++k) {
    std::vector<Config> between;
    if (!fill(postures[k - 1], postures[k], between)) {
      // Re-solve k-1, k-2, ... nearest their successor until the original before them joins.
      std::vector<Config> revised = postures;
      bool joined = false;
      std::size_t j = k - 1;
      for (; j >= 1 && !joined; --j) {
        Config q = postures[j];
        Pose pose;
        character.forwardKinematics(q, pose);
        const Hold air{pose[character.skeleton().effectors[std::size_t(mover)].joint], glm::dvec3(0.0)};
        if (!holdLimbs(grasps, character, world, staying, q, &revised[j + 1], true) ||
            !character.reachHoldNear(q, mover, air, &world, revised[j + 1]) ||
            !bodyClear(character, world, q, holdingOf(staying)))
          break;
        revised[j] = q;
        std::vector<Config> chain;
        joined = fill(postures[j - 1], revised[j], chain);
        for (std::size_t m = j + 1; joined && m <= k; ++m) {
          chain.push_back(revised[m - 1]);
          joined = fill(revised[m - 1], revised[m], chain);
        }
        if (joined) {
          // out holds postures[0..k-1] with their fills: cut back to postures[j-1].
          while (out.size() > 1 && !sameConfig(out.back(), postures[j - 1])) out.pop_back();
          out.insert(out.end(), chain.begin(), chain.end());
          postures = revised;
          break;
        }
      }
      if (!joined) return {};
    } else {
      out.insert(out.end(), between.begin(), between.end());
    }
    out.push_back(postures[k]);
  }
  return out;
}

}  // namespace

MotionFrame climbFrame(const CharacterModel& character, const Config& q, const std::array<int, kEffectorCount>& hold) {
  MotionFrame frame;
  frame.q.assign(q.values.begin(), q.values.begin() + character.dof());
  Pose pose;
  character.forwardKinematics(q, pose);
  frame.jointsWorld.assign(pose.joints.begin(), pose.joints.begin() + pose.size);
  bool handHolds = false;
  for (int e = 0; e < kEffectorCount; ++e) {
    const int h = hold[std::size_t(e)];
    if (h < 0) continue;
    frame.contacts.push_back(Contact{e, h});
    handHolds |= isHand(e);
  }
  frame.mode = handHolds ? Mode::Climb : Mode::Walk;
  return frame;
}

ClimbKey keyOfFrame(const CharacterModel& character, const MotionFrame& frame) {
  ClimbKey key{configOf(character, frame), {-1, -1, -1, -1}};
  for (const Contact& c : frame.contacts) key.hold[std::size_t(c.effector)] = c.grasp;
  return key;
}

bool holdKey(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
             ClimbKey& key, const Config* near) {
  ClimbStance stance;
  stance.hold = key.hold;
  if (!holdLimbs(grasps, character, world, stance, key.q, near, true)) return false;
  return bodyClear(character, world, key.q, holdingOf(stance));
}

std::optional<std::vector<MotionFrame>> keyedChain(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                                   const CollisionWorld& world, const std::vector<ClimbKey>& keys,
                                                   const std::vector<int>& straight, std::size_t* unreached) {
  std::vector<MotionFrame> frames;
  for (std::size_t k = 1; k < keys.size(); ++k) {
    const std::vector<MotionFrame> part =
        keyedFrames(grasps, character, world, keys[k - 1], keys[k], k < straight.size() ? straight[k] : -1);
    if (part.empty()) {
      if (unreached) *unreached = k;
      return std::nullopt;
    }
    frames.insert(frames.end(), part.begin(), part.end());
  }
  return frames;
}

std::vector<MotionFrame> keyedFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                     const CollisionWorld& world, const ClimbKey& from, const ClimbKey& to,
                                     int straight) {
  ClimbStance staying;
  int changes = 0, mover = -1;
  for (int e = 0; e < kEffectorCount; ++e) {
    if (from.hold[std::size_t(e)] == to.hold[std::size_t(e)]) staying.hold[std::size_t(e)] = from.hold[std::size_t(e)];
    else ++changes, mover = e;
  }
  // One limb taking or leaving a hold goes there in a straight line (IK), not as a blend.
  if (changes != 1) mover = straight;
  std::vector<Config> between;
  // A foot setting down on a ledge from above grazes it in the last centimetres: allowed as
  // far as verify allows (0.01 m), less a margin.
  if (!fillBetween(grasps, character, world, staying, mover, from.q, to.q, kFrameStep, 6, between, kGrazeTolerance)) return {};
  std::vector<MotionFrame> frames;
  for (const Config& q : between) frames.push_back(climbFrame(character, q, staying.hold));
  frames.push_back(climbFrame(character, to.q, to.hold));
  return frames;
}

std::vector<MotionFrame> climbFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                     const ClimbWall& wall, const CollisionWorld& world,
                                     const std::vector<ClimbStance>& stances, int steps) {
  std::vector<MotionFrame> frames;
  auto addFrame = [&](const Config& q, const ClimbStance& held) { frames.push_back(climbFrame(character, q, held.hold)); };
  Config last;
  for (std::size_t i = 1; i < stances.size(); ++i) {
    const ClimbStance &from = stances[i - 1], &to = stances[i];
    const std::vector<Config> postures =
        climbMove(grasps, character, wall, world, from, to, steps, 0.12, i > 1 ? &last : nullptr);
    if (postures.empty()) return {};
    // The move's first posture is the last of the one before (all of it held); in the air
    // between, the moving limb holds nothing; at the last it holds its new hold.
    ClimbStance staying = from;
    staying.hold[std::size_t(to.moved)] = -1;
    const std::vector<Config> dense = continuousMove(grasps, character, world, staying, to.moved, postures);
    if (dense.empty()) return {};
    if (i == 1) addFrame(dense.front(), from);
    for (std::size_t k = 1; k < dense.size(); ++k) addFrame(dense[k], k + 1 == dense.size() ? to : staying);
    last = postures.back();
  }
  return frames;
}

void traceNotClear(const CharacterModel& character, const CollisionWorld& world, const ClimbKey& key) {
  Pose pose;
  character.forwardKinematics(key.q, pose);
  const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
  std::vector<Contact> contacts;
  for (int e = 0; e < kEffectorCount; ++e)
    if (key.hold[std::size_t(e)] >= 0) contacts.push_back(Contact{e, 0});
  std::vector<Capsule> capsules;
  frameCapsules(character.skeleton(), joints, contacts, capsules);
  std::string line = "  not clear:";
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    if (!world.capsuleIntersects(capsules[i])) continue;
    const Capsule& c = capsules[i];
    char link[160];
    std::snprintf(link, sizeof link, " %s (%.2f %.2f %.2f)-(%.2f %.2f %.2f)", character.skeleton().links[i].name.c_str(),
                  c.a.x, c.a.y, c.a.z, c.b.x, c.b.y, c.b.z);
    line += link;
  }
  std::fprintf(stderr, "%s\n", line == "  not clear:" ? "  not clear: a limb out of reach" : line.c_str());
}

bool settleKey(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
               ClimbKey& key) {
  const Config near = key.q;
  if (holdKey(grasps, character, world, key, &near)) return true;
  if (std::getenv("CLAMBER_TRACE")) traceNotClear(character, world, key);
  return false;
}

}  // namespace clamber
