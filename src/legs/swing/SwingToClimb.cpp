#include "src/legs/swing/SwingToClimb.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include <glm/geometric.hpp>

#include "src/character/Skeleton.h"
#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
// A limb about to take a hold comes to it from this far above and out from the wall, so that
// it arrives from the hold's open side (a foot from below would go through the jug) [m].
const double kApproachAbove = 0.05, kApproachOut = 0.10;
const double kGripClearance = 0.05;  // a hand leaving the rung first drops this far off it [m]
// Candidates tried, nearest first: pairs of foot holds, then pairs of hand holds per pair.
const std::size_t kFootPairsTried = 6, kHandPairsTried = 12;
// A hand goes from the rung to a wall hold at most this far away (its own keyed move, with
// room to pass below the rung: farther than a climbing move's 0.7 m) [m].
const double kHandFromRung = 1.0;
// How far the hanging hips go back from the wall for a foot to reach its jug, in the order
// tried: not at all first (a rung 0.75 m from the face); more where it is nearer [m].
const double kHipsBack[] = {0.0, 0.1, 0.2, 0.3};
// The climbing trunk leans up to this far towards the wall or away from it where upright
// it is not clear (ClimbWall::trunkLean): a rung 0.6 m from the face is passed with the
// head on the wall's side of it [rad].
const double kTrunkLeanPastRung = 0.4;
// The upright climbing body stands with its pelvis 0.52 m from the face, its head 0.6 m and
// its back about 0.65 m: a last rung nearer the face than this is in its way [m].
const double kRungInTheClimbsWay = 0.7;
// Ways onto the wall (each a pair of foot holds and of hand holds) whose climb on is tried.
const int kWaysOntoWallTried = 6;

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

bool trace(const std::string& what) {
  if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "bars onto wall: %s\n", what.c_str());
  return false;
}

// The keyed postures from hanging to the climb's first stance (steps 2 and 3 of the header).
class OntoWall {
 public:
  OntoWall(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
           const ClimbWall& wall)
      : grasps_(grasps), character_(character), world_(world), wall_(wall), right_(glm::cross(-wall.outward, kUp)) {}

  std::vector<MotionFrame> frames(const MotionFrame& hanging, int alternative, std::string& failure) const {
    int found = 0;
    const ClimbKey hang = keyOfFrame(character_, hanging);
    if (hang.hold[kLeftHand] < 0 || hang.hold[kRightHand] < 0 || hang.hold[kLeftFoot] >= 0 || hang.hold[kRightFoot] >= 0) {
      failure = "the swing does not end hanging from both hands";
      return {};
    }
    const std::vector<std::array<int, 2>> footPairs = nearestFootPairs(hang);
    if (footPairs.empty()) failure = "no pair of foot holds on the wall within the hanging legs' reach";
    for (std::size_t f = 0; f < std::min(footPairs.size(), kFootPairsTried); ++f)
      for (int firstFoot : {kLeftFoot, kRightFoot}) {
        Keys keys{{hang}, {-1}};
        if (std::getenv("CLAMBER_TRACE")) {
          char line[200];
          const glm::dvec3 &l = point(footPairs[f][0]), &r = point(footPairs[f][1]);
          std::snprintf(line, sizeof line, "feet onto (%.2f %.2f %.2f) and (%.2f %.2f %.2f), pelvis (%.2f %.2f %.2f), foot %d first",
                        l.x, l.y, l.z, r.x, r.y, r.z, hang.q[0], hang.q[1], hang.q[2], firstFoot);
          trace(line);
        }
        bool placed = true;
        for (int foot : std::array<int, 2>{firstFoot, firstFoot == kLeftFoot ? int(kRightFoot) : int(kLeftFoot)})
          placed = placed && footOnto(keys, foot, footPairs[f][std::size_t(foot - kLeftFoot)]);
        std::vector<MotionFrame> out;
        if (!placed || !blend(keys, out)) {
          failure = "no clear way for the feet from hanging onto the wall's jugs";
          continue;
        }
        const ClimbKey onFeet = keys.keys.back();
        for (const ClimbStance& stance : handStances(onFeet)) {
          Keys handKeys{{onFeet}, {-1}};
          std::vector<MotionFrame> handFrames;
          if (!handsOnto(handKeys, stance) || !blend(handKeys, handFrames)) {
            failure = "no clear way for the hands from the rung onto the wall's holds";
            continue;
          }
          if (found++ < alternative) continue;
          out.insert(out.end(), handFrames.begin(), handFrames.end());
          if (std::getenv("CLAMBER_TRACE")) {
            char line[160];
            const glm::dvec3 &l = point(stance.hold[kLeftHand]), &r = point(stance.hold[kRightHand]);
            std::snprintf(line, sizeof line, "hands onto (%.2f %.2f %.2f) and (%.2f %.2f %.2f), pelvis (%.2f %.2f %.2f)", l.x, l.y,
                          l.z, r.x, r.y, r.z, stance.pelvis.x, stance.pelvis.y, stance.pelvis.z);
            trace(line);
          }
          // Modes from the contacts: swing while only the hands hold, climb once a foot does.
          for (MotionFrame& frame : out) {
            bool foot = false;
            for (const Contact& c : frame.contacts) foot |= !isHand(c.effector);
            frame.mode = foot ? Mode::Climb : Mode::Swing;
          }
          return out;
        }
        if (handStances(onFeet).empty()) failure = "no pair of hand holds on the wall within reach of the rung";
        else if (found > 0) failure = "no more ways onto the wall";
        break;  // (the other foot first only when this order cannot reach the holds)
      }
    return {};
  }

 private:
  struct Keys {
    std::vector<ClimbKey> keys;
    std::vector<int> straight;  // per key: the free effector that goes straight to it (-1 none)
    void push(const ClimbKey& key, int mover) { keys.push_back(key), straight.push_back(mover); }
  };

  const glm::dvec3& point(int grasp) const { return grasps_[std::size_t(grasp)].p; }

  // Pairs of foot holds (left, right) on the wall, apart and left of right, each within its
  // leg's reach of its hip in the hanging posture, nearest the hanging feet first.
  std::vector<std::array<int, 2>> nearestFootPairs(const ClimbKey& hang) const {
    const ClimbParams climb;
    Pose pose;
    character_.forwardKinematics(hang.q, pose);
    std::array<std::vector<std::pair<double, int>>, 2> near;  // (distance from the hanging foot, hold) per foot
    for (int foot : {kLeftFoot, kRightFoot}) {
      const glm::dvec3 hip = pose[character_.limbRootJoint(foot)];
      const glm::dvec3 sole = hip - kUp * character_.limbLength(foot);  // (about where the hanging foot is)
      for (std::size_t i = 0; i < grasps_.size(); ++i)
        if (footHold(grasps_[i], wall_) && glm::length(grasps_[i].p - hip) <= character_.limbLength(foot))
          near[std::size_t(foot - kLeftFoot)].push_back({glm::length(grasps_[i].p - sole), int(i)});
    }
    std::vector<std::pair<double, std::array<int, 2>>> pairs;
    for (const auto& [dl, l] : near[0])
      for (const auto& [dr, r] : near[1]) {
        const glm::dvec3 across = point(r) - point(l);
        if (glm::dot(across, right_) >= climb.minLimbGap) pairs.push_back({dl + dr, {l, r}});
      }
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::array<int, 2>> out;
    for (const auto& p : pairs) out.push_back(p.second);
    return out;
  }

  // The stances with both feet as in `onFeet` and each hand on a wall hold within a hold move
  // of its grip on the rung (left of right, apart, the feet low enough under them), placed by
  // placePelvis; least travel and discomfort first, as the climb's search counts them.
  std::vector<ClimbStance> handStances(const ClimbKey& onFeet) const {
    const ClimbParams climb;
    const double feetTop = std::max(point(onFeet.hold[kLeftFoot]).y, point(onFeet.hold[kRightFoot]).y);
    std::array<std::vector<int>, 2> candidates;
    for (int hand : {kLeftHand, kRightHand})
      for (std::size_t i = 0; i < grasps_.size(); ++i)
        if (handHold(grasps_[i], wall_) && grasps_[i].p.y >= feetTop + climb.footBelowHand &&
            glm::length(grasps_[i].p - point(onFeet.hold[std::size_t(hand)])) <= kHandFromRung)
          candidates[std::size_t(hand - kLeftHand)].push_back(int(i));
    std::vector<std::pair<double, ClimbStance>> stances;
    for (int l : candidates[0])
      for (int r : candidates[1]) {
        const glm::dvec3 across = point(r) - point(l);
        if (glm::dot(across, right_) < 0.0 || glm::length(across) < climb.minLimbGap) continue;
        ClimbStance stance;
        stance.hold = {onFeet.hold[kLeftFoot], onFeet.hold[kRightFoot], l, r};
        if (!placePelvis(grasps_, character_, wall_, climb, stance)) continue;
        const double travel = glm::length(point(l) - point(onFeet.hold[kLeftHand])) +
                              glm::length(point(r) - point(onFeet.hold[kRightHand]));
        stances.push_back({travel + stance.discomfort, stance});
      }
    std::stable_sort(stances.begin(), stances.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<ClimbStance> out;
    for (std::size_t k = 0; k < std::min(stances.size(), kHandPairsTried); ++k) out.push_back(stances[k].second);
    return out;
  }

  // `foot` from the air onto `hold`: first half-way from where it hangs (the knee's swivel
  // followed from the hanging leg's, not flipped), then above and out from the jug, then onto
  // it, the other limbs holding as they do. Where the knee, bent that far below the hips,
  // would meet the wall or the jugs above (the rung near the face), the hips go back from the
  // wall under the rung first (the arms slant), so the leg reaches forward straighter: the
  // pelvis kHipsBack metres out, level or swung about the grips as a hanging body swings.
  bool footOnto(Keys& keys, int foot, int hold) const {
    const GraspPoint& g = grasps_[std::size_t(hold)];
    const glm::dvec3 approach = g.p + kUp * kApproachAbove + wall_.outward * kApproachOut;
    const ClimbKey& before = keys.keys.back();
    Pose pose;
    character_.forwardKinematics(before.q, pose);
    const glm::dvec3 hanging = pose[character_.skeleton().effectors[std::size_t(foot)].joint];
    const glm::dvec3 grips = 0.5 * (point(before.hold[kLeftHand]) + point(before.hold[kRightHand]));
    const glm::dvec3 pelvis(before.q[0], before.q[1], before.q[2]);
    std::string failure = "half-way to its jug";
    for (double back : kHipsBack)
      for (bool swung : {false, true}) {
        if (swung && back == 0.0) continue;
        ClimbKey via = before;
        const glm::dvec3 hips = swung ? swungBack(pelvis, grips, back) : pelvis + wall_.outward * back;
        via.q[0] = hips.x, via.q[1] = hips.y, via.q[2] = hips.z;
        if (!inAir(via, foot, 0.5 * (hanging + approach)) || !settle(via)) continue;
        ClimbKey air = via;
        if (!inAir(air, foot, approach) || !settle(air)) {
          failure = "above its jug";
          continue;
        }
        ClimbKey on = air;
        on.hold[std::size_t(foot)] = hold;
        if (!settle(on)) {
          failure = "onto its jug";
          continue;
        }
        keys.push(via, foot);
        keys.push(air, foot);
        keys.push(on, -1);
        return true;
      }
    return trace("foot " + std::to_string(foot) + " " + failure), false;
  }

  // `pelvis` `back` metres further out from the wall, swung about `grips` as a body hanging
  // below them swings: as far from them as before, so the arms reach the rung as they did.
  glm::dvec3 swungBack(const glm::dvec3& pelvis, const glm::dvec3& grips, double back) const {
    const double radius = glm::length(pelvis - grips);
    glm::dvec3 out = pelvis + wall_.outward * back;
    const double across = glm::length(horizontal(out - grips));
    out.y = grips.y - std::sqrt(std::max(0.0, radius * radius - across * across));
    return out;
  }

  // Each hand in turn (the one with the shorter way first) from the rung onto its hold of
  // `stance`: off the rung below it, over to above and out from the hold while the pelvis
  // goes half-way (then all the way) to the stance's place, onto the hold. The last key is
  // the stance's climbPosture.
  bool handsOnto(Keys& keys, const ClimbStance& stance) const {
    Config last;
    if (!climbPosture(grasps_, character_, wall_, world_, stance, last)) return trace("the climb's first posture"), false;
    const ClimbKey& from = keys.keys.back();
    const glm::dvec3 fromPelvis(from.q[0], from.q[1], from.q[2]);
    auto travel = [&](int hand) {
      return glm::length(point(stance.hold[std::size_t(hand)]) - point(from.hold[std::size_t(hand)]));
    };
    const int first = travel(kLeftHand) <= travel(kRightHand) ? kLeftHand : kRightHand;
    const int second = first == kLeftHand ? kRightHand : kLeftHand;
    for (int hand : {first, second}) {
      const bool lastHand = hand == second;
      const ClimbKey& before = keys.keys.back();
      const GraspPoint& grip = grasps_[std::size_t(before.hold[std::size_t(hand)])];
      const GraspPoint& target = grasps_[std::size_t(stance.hold[std::size_t(hand)])];
      ClimbKey off = before;
      off.hold[std::size_t(hand)] = -1;
      if (!inAir(off, hand, grip.p + grip.n * kGripClearance) || !settle(off))
        return trace("hand " + std::to_string(hand) + " off the rung"), false;
      ClimbKey over = off;
      const glm::dvec3 pelvis = glm::mix(fromPelvis, stance.pelvis, lastHand ? 1.0 : 0.5);
      over.q[0] = pelvis.x, over.q[1] = pelvis.y, over.q[2] = pelvis.z;
      if (lastHand)  // (the climbing body's trunk and yaw already: the blend onto the hold only moves the hand)
        for (int c = 3; c < character_.dof(); ++c) over.q[c] = last[c];
      if (!inAir(over, hand, target.p + kUp * kApproachAbove + wall_.outward * kApproachOut) || !settle(over))
        return trace("hand " + std::to_string(hand) + " over its wall hold"), false;
      keys.push(off, -1);
      keys.push(over, hand);
      if (lastHand) {
        keys.push(ClimbKey{last, stance.hold}, -1);
      } else {
        ClimbKey on = over;
        on.hold[std::size_t(hand)] = stance.hold[std::size_t(hand)];
        if (!settle(on)) return trace("hand " + std::to_string(hand) + " onto its wall hold"), false;
        keys.push(on, -1);
      }
    }
    return true;
  }

  // The frames through the keys (the first key's frame not included).
  bool blend(const Keys& keys, std::vector<MotionFrame>& out) const {
    std::size_t k = 0;
    const std::optional<std::vector<MotionFrame>> frames = keyedChain(grasps_, character_, world_, keys.keys, keys.straight, &k);
    if (!frames) return trace("no clear blend into key " + std::to_string(k) + " of " + std::to_string(keys.keys.size())), false;
    out.insert(out.end(), frames->begin(), frames->end());
    return true;
  }

  bool inAir(ClimbKey& key, int effector, const glm::dvec3& at) const {
    const Config near = key.q;
    return character_.reachHoldNear(key.q, effector, Hold{at, glm::dvec3(0.0)}, &world_, near);
  }

  // Every held limb of `key` on its hold (swivels nearest its posture), the body clear.
  bool settle(ClimbKey& key) const { return settleKey(grasps_, character_, world_, key); }

  const std::vector<GraspPoint>& grasps_;
  const CharacterModel& character_;
  const CollisionWorld& world_;
  const ClimbWall wall_;
  const glm::dvec3 right_;
};

}  // namespace

namespace {

// The middle of the last rung's grips.
glm::dvec3 lastGrips(const Environment& environment, const MonkeyBars& bars) {
  const std::array<int, 2>& last = bars.rungs.back();
  return 0.5 * (environment.grasps[std::size_t(last[0])].p + environment.grasps[std::size_t(last[1])].p);
}

// How far in front of the wall's face `grips` are, along its outward normal [m].
double inFrontOf(const FoundWall& wall, const glm::dvec3& grips) {
  return glm::dot(horizontal(grips - wall.edge), wall.wall.outward);
}

}  // namespace

std::optional<FoundWall> wallBeyondLastRung(const Environment& environment, const MonkeyBars& bars,
                                            const glm::dvec3& from, const glm::dvec3& to) {
  if (bars.lip || bars.rungs.empty()) return std::nullopt;
  const glm::dvec3 grips = lastGrips(environment, bars);
  for (const FoundWall& found : findClimbWallsAhead(environment, from, to)) {
    const double beyond = inFrontOf(found, grips);
    if (beyond >= kRungToFaceMin && beyond <= kRungToFaceMax && found.edge.y >= grips.y) return found;
  }
  return std::nullopt;
}

std::vector<MotionFrame> barsOntoWallFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                            const CollisionWorld& world, const ClimbWall& wall,
                                            const MotionFrame& hanging, int alternative, std::string& failure) {
  return OntoWall(grasps, character, world, wall).frames(hanging, alternative, failure);
}

PlanResult planSwingClimbLeg(const Environment& environment, const CharacterModel& character,
                             const PlannerParams& params, const MonkeyBars& bars, const FoundWall& wall,
                             const Motion* arrived, unsigned long long seed, Clock::time_point searchEnd,
                             Clock::time_point finishEnd, const ProgressSink& progress, const std::string& why) {
  const auto started = Clock::now();
  PlanResult hung = planSwingToLastRung(environment, character, params, bars, arrived, seed, finishEnd, progress);
  if (!hung.report.solved) return unsolvedLeg(seed, why + hung.report.failureReason, started);
  // A rung in the upright climbing body's way is passed on the wall's side of it, the trunk
  // leaning in where upright it would meet the rung.
  FoundWall leaning = wall;
  if (inFrontOf(wall, lastGrips(environment, bars)) < kRungInTheClimbsWay) leaning.wall.trunkLean = kTrunkLeanPastRung;
  // The ways onto the wall in turn, until one has a climb on from its stance.
  PlanResult climbed;
  Motion onWall;
  for (int alternative = 0; alternative < kWaysOntoWallTried; ++alternative) {
    std::string failure;
    const std::vector<MotionFrame> onto = barsOntoWallFrames(hung.motion.grasps, character, *environment.collision,
                                                             leaning.wall, hung.motion.frames.back(), alternative, failure);
    if (onto.empty()) {
      if (alternative == 0) return unsolvedLeg(seed, why + "from the last rung onto the wall: " + failure, started);
      break;
    }
    if (Clock::now() > finishEnd) return unsolvedLeg(seed, why + "no path found within the time limit (onto the wall)", started);
    if (progress) progress("onto the wall from the last rung: " + std::to_string(onto.size()) + " frames");
    onWall = hung.motion;
    onWall.frames.insert(onWall.frames.end(), onto.begin(), onto.end());
    climbed = planClimbLeg(environment, character, params, leaning, &onWall, seed, searchEnd, finishEnd, progress,
                           why + "climbing on from the bars: ");
    if (climbed.report.solved || Clock::now() > searchEnd) break;
  }
  if (!climbed.report.solved) return climbed;
  PlanResult result;
  result.motion = std::move(onWall);
  if (!appendLeg(result.motion, climbed.motion))
    return unsolvedLeg(seed, why + "the climb does not start where the swing onto the wall ended", started);
  finishLegReport(result, environment.scene, seed, "the walk on from the top ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
