#include "src/legs/swing/SwingPlanner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/legs/climb/DownClimb.h"
#include "src/planner/Contacts.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"
#include "src/planner/Path.h"

namespace clamber {
namespace {
const double kEntryBeforeRung = 0.1;  // a swing from a walk starts standing this far before the first rung [m]
const glm::dvec3 kUp(0.0, 1.0, 0.0);

// A slab's underside edge (grasp extraction's lips): facing down and out; a bar's underside
// faces straight down.
bool isLipHold(const GraspPoint& g) {
  return g.type != GraspType::Load && g.n.y <= -0.3 && g.n.y >= -0.95 && std::hypot(g.n.x, g.n.z) >= 0.3;
}

// Along a lip, facing the slab: whether the body's left hand is the one ahead along the way.
bool leftHandAhead(const glm::dvec3& facing, const glm::dvec3& forward) {
  return glm::dot(glm::cross(kUp, facing), forward) > 0.0;
}

// A lip overhead along the way (see findMonkeyBars): its holds in a line, then stances along it.
std::optional<MonkeyBars> findLip(const Environment& environment, const glm::dvec3& startRoot,
                                  const glm::dvec3& forward, const SwingParams& params) {
  const glm::dvec3 right = glm::cross(forward, kUp);
  struct Candidate {
    double along, across;
    int index;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < environment.grasps.size(); ++i) {
    const GraspPoint& g = environment.grasps[i];
    if (!isLipHold(g)) continue;
    const double out = std::hypot(g.n.x, g.n.z);
    const double rise = g.p.y - startRoot.y;
    if (rise < params.reachAbovePelvis[0] || rise > params.reachAbovePelvis[1]) continue;
    const glm::dvec3 offset = g.p - startRoot;
    const double across = glm::dot(offset, right), along = glm::dot(offset, forward);
    // Along the way: its outward normal square to it.
    if (std::fabs(across) > params.maxRungLateral || along < -0.4 || std::fabs(glm::dot(g.n, forward)) > 0.3 * out) continue;
    candidates.push_back({along, across, int(i)});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.along < b.along || (a.along == b.along && a.index < b.index); });
  // The line from the first hold within reach ahead: each next one on it within 0.3 m.
  std::vector<Candidate> line;
  for (const Candidate& c : candidates) {
    if (line.empty()) {
      if (c.along <= 0.35) line = {c};
      continue;
    }
    const GraspPoint &g = environment.grasps[std::size_t(c.index)], &first = environment.grasps[std::size_t(line[0].index)];
    if (std::fabs(c.across - line[0].across) > 0.05 || std::fabs(g.p.y - first.p.y) > 0.05) continue;
    if (c.along - line.back().along > 0.3) break;
    if (c.along - line.back().along > 1e-6) line.push_back(c);
  }
  if (line.size() < 2) return std::nullopt;
  MonkeyBars bars;
  bars.forward = forward;
  bars.lip = true;
  const GraspPoint& first = environment.grasps[std::size_t(line[0].index)];
  bars.facing = -glm::normalize(glm::dvec3(first.n.x, 0.0, first.n.z));
  const bool leftAhead = leftHandAhead(bars.facing, forward);
  auto nearest = [&](double along) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < line.size(); ++k)
      if (std::fabs(line[k].along - along) < std::fabs(line[best].along - along)) best = k;
    return best;
  };
  const double half = 0.5 * params.lipHandGap;
  for (double middle = std::max(0.0, line.front().along + half); middle + half <= line.back().along + 0.05;
       middle += params.lipStride) {
    const std::size_t behind = nearest(middle - half), ahead = nearest(middle + half);
    if (behind == ahead) break;
    std::array<int, 2> hands{line[leftAhead ? ahead : behind].index, line[leftAhead ? behind : ahead].index};
    bars.rungs.push_back(hands);
  }
  if (bars.rungs.size() < 3) return std::nullopt;
  const auto alongOf = [&](const std::array<int, 2>& stance) {
    return 0.5 * glm::dot(environment.grasps[std::size_t(stance[0])].p + environment.grasps[std::size_t(stance[1])].p, forward);
  };
  if (alongOf(bars.rungs.back()) - alongOf(bars.rungs.front()) < 1.0) return std::nullopt;
  return bars;
}
}  // namespace

std::optional<MonkeyBars> findMonkeyBars(const Environment& environment, const SwingParams& params) {
  return findMonkeyBars(environment, environment.scene.startRoot, environment.scene.goalRoot, params);
}

std::optional<MonkeyBars> findMonkeyBars(const Environment& environment, const glm::dvec3& startRoot,
                                         const glm::dvec3& goalRoot, const SwingParams& params) {
  glm::dvec3 forward = goalRoot - startRoot;
  forward.y = 0.0;
  if (glm::length(forward) < 1e-6) return std::nullopt;
  forward = glm::normalize(forward);
  const glm::dvec3 right = glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0));
  struct Candidate {
    double along, across;
    int index;
  };
  // Undersides of bars within a standing reach, near the way.
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < environment.grasps.size(); ++i) {
    const GraspPoint& g = environment.grasps[i];
    if (g.type == GraspType::Load || g.n.y > -0.7) continue;
    const double rise = g.p.y - startRoot.y;
    if (rise < params.reachAbovePelvis[0] || rise > params.reachAbovePelvis[1]) continue;
    const glm::dvec3 offset = g.p - startRoot;
    const double across = glm::dot(offset, right), along = glm::dot(offset, forward);
    if (std::fabs(across) > params.maxRungLateral || along < -0.4) continue;
    candidates.push_back({along, across, int(i)});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.along < b.along || (a.along == b.along && a.index < b.index); });
  MonkeyBars bars;
  bars.forward = forward;
  std::vector<double> alongs;
  for (std::size_t first = 0; first < candidates.size();) {
    std::size_t last = first;
    while (last + 1 < candidates.size() && candidates[last + 1].along - candidates[first].along < params.rungTolerance) ++last;
    // The hold nearest gripHalfWidth on each side of the way.
    std::array<int, 2> hands{-1, -1};
    std::array<double, 2> best{HUGE_VAL, HUGE_VAL};
    for (std::size_t k = first; k <= last; ++k) {
      const int side = candidates[k].across < 0.0 ? 0 : 1;
      if (std::fabs(candidates[k].across) < 0.05) continue;
      const double miss = std::fabs(std::fabs(candidates[k].across) - params.gripHalfWidth);
      if (miss < best[std::size_t(side)]) best[std::size_t(side)] = miss, hands[std::size_t(side)] = candidates[k].index;
    }
    const double along = candidates[first].along;
    first = last + 1;
    if (hands[0] < 0 || hands[1] < 0) continue;
    // The first rung within reach of the standing pelvis; then each within a move of the last.
    if (alongs.empty() ? along > 0.35 : along - alongs.back() > params.maxRungGap) break;
    if (!alongs.empty() && along - alongs.back() < 0.2) continue;
    alongs.push_back(along);
    bars.rungs.push_back(hands);
  }
  if (bars.rungs.size() < 3 || alongs.back() - alongs.front() < 1.0) return findLip(environment, startRoot, forward, params);
  return bars;
}

std::optional<BarsAhead> findMonkeyBarsAhead(const Environment& environment, const glm::dvec3& from,
                                             const glm::dvec3& to, double pelvisHeight, const SwingParams& params) {
  glm::dvec3 forward = to - from;
  forward.y = 0.0;
  const double reach = glm::length(forward);
  if (reach < 1e-6) return std::nullopt;
  forward /= reach;
  const glm::dvec3 right = glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0));
  // The nearest underside of a bar (or a lip) ahead near the way, within a standing reach of
  // the ground under it.
  std::optional<BarsAhead> nearest;
  for (const GraspPoint& g : environment.grasps) {
    if (g.type == GraspType::Load || (g.n.y > -0.7 && !isLipHold(g))) continue;
    const glm::dvec3 offset = g.p - from;
    const double along = glm::dot(offset, forward);
    if (std::fabs(glm::dot(offset, right)) > params.maxRungLateral || along < 0.4 || along > reach ||
        (nearest && along >= nearest->along))
      continue;
    glm::dvec3 entry = from + forward * (along - kEntryBeforeRung);
    entry.y = g.p.y - 0.1;
    const std::optional<double> ground = surfaceBelow(*environment.collision, entry, 4.0);
    if (!ground) continue;
    const double rise = g.p.y - (*ground + pelvisHeight);
    if (rise < params.reachAbovePelvis[0] || rise > params.reachAbovePelvis[1]) continue;
    entry.y = *ground + pelvisHeight;
    if (std::optional<MonkeyBars> bars = findMonkeyBars(environment, entry, to, params))
      nearest = BarsAhead{entry, along, *bars};
  }
  return nearest;
}

namespace {

using Clock = std::chrono::steady_clock;
const double kPi = 3.14159265358979323846;
const double kGravity = 9.81;
const int kSwingMode = 3;          // CharacterModel::modePosture: 0 walk, 1 crawl, 2 climb, 3 swing
const double kMaxDenseJump = 0.08; // joint travel between built postures at most [m]
const double kHandOff = 0.05;      // a free hand or foot next to a surface: a forearm's radius and 1 cm [m]
const double kMaxFallJump = 0.09;  // in the drop's frames (verify allows 0.10) [m]
// Hanging legs: knees bent so the feet clear a platform below the rungs; over a pit nearly
// straight (0.55 rad of knee: comfy limbs count a leg at more than 97 % of its length), toes down.
const double kBentHip = 0.35, kBentKnee = 1.7, kBentAnkle = 0.05;
const double kStraightHip = 0.15, kStraightKnee = 0.55, kStraightAnkle = -0.4;
// The legs straighten where the ground is this far below the pelvis, under it and 0.45 m
// ahead and behind (a straight leg is 0.93 m; the feet clear the ground by 0.25 m at least).
const double kStraightLegRoom = 1.25, kStraightLegReachAlong = 0.45;
const double kBehindGrips = 0.05;  // the hanging pelvis behind the middle of the grips [m]
const int kYawCoordinate = 3;      // the humanoid's q: x, y, z, yaw, ... (Humanoid.h)

double smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }

bool tracing() { return std::getenv("CLAMBER_TRACE") != nullptr; }

class SwingBuilder {
 public:
  SwingBuilder(const Environment& env, const CharacterModel& character, const SwingParams& params,
               const MonkeyBars& bars, std::mt19937_64& random)
      : env_(env), character_(character), p_(params), bars_(bars), kin_(character, env), grasps_(env.grasps) {
    right_ = glm::cross(bars.forward, kUp);
    std::uniform_real_distribution<double> sway(params.swayAcross[0], params.swayAcross[1]);
    sway_ = sway(random);
    lead_ = (random() & 1) ? kRightHand : kLeftHand;
    // Along a lip the hand ahead leads, and the body sways along the lip towards the holding
    // hand (on bars: across the way, towards it).
    swayRight_ = right_;
    if (bars.lip) {
      lead_ = leftHandAhead(bars.facing, bars.forward) ? kLeftHand : kRightHand;
      swayRight_ = glm::cross(bars.facing, kUp);
    }
    limbs_ = limbsCoordinates({kLeftFoot, kRightFoot, kLeftHand, kRightHand});
    Pose pose;
    character.forwardKinematics(hangingBody(glm::dvec3(0.0)), pose);
    for (int hand : {kLeftHand, kRightHand})
      shoulder_[std::size_t(hand - kLeftHand)] = pose[character.limbRootJoint(hand)] - pose[character.landmarks().pelvis];
  }

  const Path& dense() const { return dense_; }
  std::vector<GraspPoint>& grasps() { return grasps_; }
  const std::string& failure() const { return failure_; }
  const std::vector<GraspPoint>& grasps() const { return grasps_; }
  double maxSwingDiscomfort() const { return maxDiscomfort_; }

  // Phase 1: the standing start, then each hand up onto the first rung.
  bool reachUp(const MotionFrame* from) {
    Config q;
    Contacts feet;
    if (from) {
      // From a route's last frame, standing there on its own footholds (grasps_ holds them).
      q = character_.standingPose(env_.scene.startRoot, bars_.forward);
      for (int c = 0; c < character_.dof(); ++c) q[c] = from->q[std::size_t(c)];
      for (const Contact& c : from->contacts) feet.grasp[std::size_t(c.effector)] = c.grasp;
      if (!feet.holds(kLeftFoot) || !feet.holds(kRightFoot) || feet.holds(kLeftHand) || feet.holds(kRightHand))
        return fail("the route does not arrive standing on both feet under the first rung");
    } else if (!standingStart(env_.scene.startRoot, q, feet)) {
      return false;
    }
    if (!append(q, feet, Mode::Walk)) return fail("the standing start posture is not valid");
    Contacts held = feet;
    for (int hand : {lead_, other(lead_)}) {
      const GraspPoint& bar = grip(0, hand);
      // Up in front of the body to 7 cm below the grip, then straight up onto it.
      Config below = dense_.back().q;
      if (!character_.reachHoldNear(below, hand, Hold{bar.p + 0.07 * bar.n, glm::dvec3(0.0)}, env_.collision.get(),
                                    dense_.back().q))
        return fail("a hand cannot reach under the first rung");
      if (!interpolate(below, character_.limbCoordinates(hand), held, Mode::Walk)) return fail("reaching up is blocked");
      // A hand in the air stays a forearm's radius and a centimetre off the bar.
      for (int k = 1; k <= 2; ++k) {
        Config up = dense_.back().q;
        const bool last = k == 2;
        const Hold target = last ? Hold{bar.p, bar.n} : Hold{bar.p + kHandOff * bar.n, glm::dvec3(0.0)};
        if (last) held.grasp[std::size_t(hand)] = gripIndex(0, hand);
        if (!character_.reachHoldNear(up, hand, target, env_.collision.get(), dense_.back().q) ||
            !append(up, held, Mode::Walk))
          return fail("a hand cannot take the first rung");
      }
    }
    return true;
  }

  // Before phase 1 from a route's walk, when its last posture cannot reach up (it stands
  // lower than the standing pose, its feet not under its hips, facing ahead beside a lip):
  // steps (DownClimb.h's stepRound) from `from` into the standing start the bars are reached
  // from at the scene's start, over the same place — the pose's own height above the ground
  // under the pelvis, facing the way (a lip: the slab). The frames end in that posture
  // (reachUp's `from` then); empty, with the reason, when it is not clear.
  std::vector<MotionFrame> stepUnder(const MotionFrame& from) {
    const glm::dvec3 walked = from.jointsWorld[std::size_t(character_.landmarks().pelvis)];
    glm::dvec3 pelvis = 0.5 * (grip(0, kLeftHand).p + grip(0, kRightHand).p) -
                        kEntryBeforeRung * (bars_.lip ? bars_.facing : bars_.forward);
    pelvis.y = walked.y;
    const std::optional<glm::dvec3> ground = groundUnder(pelvis - glm::dvec3(0.0, 0.5, 0.0), 1.0);
    if (!ground) {
      fail("no ground under the walk's last posture to stand on under the first rung");
      return {};
    }
    Config q;
    Contacts feet;
    if (!standingStart(glm::dvec3(pelvis.x, ground->y + standingHeight(), pelvis.z), q, feet)) return {};
    ClimbKey ready{q, {}};
    for (int e = 0; e < kEffectorCount; ++e) ready.hold[std::size_t(e)] = feet.grasp[std::size_t(e)];
    std::vector<MotionFrame> steps =
        stepRound(grasps_, character_, *env_.collision, keyOfFrame(character_, from), ready);
    if (steps.empty()) fail("no clear steps from the walk's end into the standing start under the first rung");
    return steps;
  }

  // Phase 2: the pelvis under the rung (feet still down), then the feet up: hanging.
  bool hangOn() {
    rungs_ = {0, 0};
    const Config start = dense_.back().q;
    const Contacts held = dense_.back().contacts;
    const glm::dvec3 from = glm::dvec3(start[0], start[1], start[2]);
    const glm::dvec3 to = hangPelvis(rungs_);
    const int samples = std::max(2, int(std::ceil(glm::length(to - from) / p_.denseStep)));
    for (int i = 1; i <= samples; ++i) {
      Config q = dense_.back().q;
      const glm::dvec3 at = glm::mix(from, to, smoothstep(double(i) / samples));
      q[0] = at.x, q[1] = at.y, q[2] = at.z;
      if (!holdAll(q, held) || !append(q, held, Mode::Walk)) return fail("moving under the first rung is blocked");
    }
    Contacts hands = held;
    hands.grasp[kLeftFoot] = hands.grasp[kRightFoot] = -1;
    // The soles leave the ground straight up, clear of it by a foot's radius and more.
    Config off = dense_.back().q;
    for (int foot : {kLeftFoot, kRightFoot}) {
      const GraspPoint& g = grasps_[std::size_t(held.grasp[std::size_t(foot)])];
      if (!character_.reachHoldNear(off, foot, Hold{g.p + kHandOff * g.n, g.n}, env_.collision.get(), dense_.back().q))
        return fail("the feet cannot leave the ground under the first rung");
    }
    // (From nearly straight legs the knees move more than the soles: allowed as in the drop.)
    if (!append(off, hands, Mode::Swing, kMaxFallJump)) return fail("the feet cannot leave the ground under the first rung");
    // Legs and trunk into the hanging posture.
    const Config hanging = hangingBody(to, bars_.lip ? stanceTurn(rungs_) : 0.0);
    std::vector<int> body = limbsCoordinates({kLeftFoot, kRightFoot});
    for (int c = 0; c < character_.dof(); ++c)
      if (!character_.isRootTranslation(c) && std::find(limbs_.begin(), limbs_.end(), c) == limbs_.end()) body.push_back(c);
    if (!interpolate(hanging, body, hands, Mode::Swing)) return fail("lifting the feet off the ground is blocked");
    return true;
  }

  // Phase 3: hand over hand to the last rung; along a lip, the hand ahead to the next
  // stance's hold, then the other (hands never cross).
  bool handOverHand() {
    const int last = int(bars_.rungs.size()) - 1;
    if (bars_.lip) {
      for (int stance = 1; stance <= last; ++stance)
        for (int mover : {lead_, other(lead_)}) {
          std::array<int, 2> next = rungs_;
          next[std::size_t(mover - kLeftHand)] = stance;
          if (!moveHand(mover, other(mover), next)) return false;
          rungs_ = next;
        }
      return true;
    }
    int mover = lead_;
    while (std::max(rungs_[0], rungs_[1]) < last) {
      const int holder = other(mover);
      std::array<int, 2> next = rungs_;
      next[std::size_t(mover - kLeftHand)] = std::max(rungs_[0], rungs_[1]) + 1;
      if (!moveHand(mover, holder, next)) return false;
      rungs_ = next;
      mover = holder;
    }
    // The trailing hand joins the other on the last rung: the body under it, facing ahead.
    std::array<int, 2> matched{last, last};
    if (!moveHand(mover, other(mover), matched)) return false;
    rungs_ = matched;
    return true;
  }

  // Phase 4 up to the landing: the legs straighten under the hang, both hands let go, the
  // body falls (gravity's timing) onto `landing`, the walker's first posture, with the arms
  // still up; then the arms come down to it.
  bool drop(const PathNode& landing) {
    Config hang = dense_.back().q;
    const Contacts hands = dense_.back().contacts;
    // The walker's legs and trunk, the hanging arms.
    Config touch = landing.q;
    for (int hand : {kLeftHand, kRightHand})
      for (int c : character_.limbCoordinates(hand)) touch[c] = hang[c];
    Config straight = hang;
    const std::vector<int> legs = limbsCoordinates({kLeftFoot, kRightFoot});
    for (int c : legs) straight[c] = landing.q[c];
    if (!interpolate(straight, legs, hands, Mode::Swing)) return fail("the legs cannot straighten under the last rungs");
    hang = dense_.back().q;
    const double fall = hang[1] - touch[1];
    if (fall > p_.maxDrop) {
      char line[96];
      std::snprintf(line, sizeof line, "the drop from the last rungs would be %.2f m (at most %g m)", fall, p_.maxDrop);
      return fail(line);
    }
    if (fall < kHandOff) return fail("no room below the last rung to drop");
    fallFrom_ = dense_.size();
    // The first frame lets go: everything a hand's clearance lower, the hands off the rung.
    // Then the fall from rest, y = y0 - g t^2 / 2 (more frames if a joint would move more
    // than 9 cm in one), the last frame on the landing's footholds.
    const int gravityFrames = 1 + std::max(2, int(std::ceil(std::sqrt(2.0 * fall / kGravity) * fps_)));
    for (int frames = gravityFrames; frames < gravityFrames + 8; ++frames) {
      bool ok = true;
      for (int i = 1; i <= frames && ok; ++i) {
        const double t = double(i) / frames, fallen = double(i - 1) / (frames - 1);
        Config q = hang;
        for (int c = 0; c < character_.dof(); ++c) q[c] = (1.0 - t) * hang[c] + t * touch[c];
        q[1] = hang[1] - kHandOff - (fall - kHandOff) * fallen * fallen;
        ok = append(q, i == frames ? landing.contacts : Contacts{}, i == frames ? Mode::Walk : Mode::Free, kMaxFallJump);
      }
      if (ok) break;
      dense_.resize(fallFrom_);
    }
    if (dense_.size() == fallFrom_) return fail("the drop is blocked");
    fallTo_ = dense_.size();
    if (!interpolate(landing.q, limbsCoordinates({kLeftHand, kRightHand}), landing.contacts, Mode::Walk))
      return fail("the arms cannot come down after the drop");
    return true;
  }

  // Where the walk starts after the drop: the pelvis over the landing ground straight
  // below the last hang, at the walking height.
  std::optional<glm::dvec3> landingRoot(double pelvisHeight) const {
    const glm::dvec3 above = hangPelvis({int(bars_.rungs.size()) - 1, int(bars_.rungs.size()) - 1});
    const std::optional<glm::dvec3> ground = groundUnder(above - glm::dvec3(0.0, 0.5, 0.0), p_.maxDrop + 1.5);
    if (!ground) return std::nullopt;
    return glm::dvec3(above.x, ground->y + pelvisHeight, above.z);
  }

  // The frames of the built postures: picked at `frameStep` (exact postures, so contacts
  // hold), except the drop's, which keep gravity's timing.
  Path frames(double frameStep) const {
    if (fallTo_ == 0) return evenFrames(dense_, frameStep);  // no drop: still hanging at the end
    const Path before(dense_.begin(), dense_.begin() + long(fallFrom_));
    const Path after(dense_.begin() + long(fallTo_) - 1, dense_.end());
    Path out = evenFrames(before, frameStep);
    out.insert(out.end(), dense_.begin() + long(fallFrom_), dense_.begin() + long(fallTo_) - 1);
    const Path landed = evenFrames(after, frameStep);
    out.insert(out.end(), landed.begin(), landed.end());
    return out;
  }

  void setFps(double fps) { fps_ = fps; }

 private:
  // The coordinates of the listed limbs.
  std::vector<int> limbsCoordinates(std::initializer_list<int> effectors) const {
    std::vector<int> out;
    for (int e : effectors)
      for (int c : character_.limbCoordinates(e)) out.push_back(c);
    return out;
  }

  static int other(int hand) { return hand == kLeftHand ? kRightHand : kLeftHand; }
  int gripIndex(int rung, int hand) const { return bars_.rungs[std::size_t(rung)][std::size_t(hand - kLeftHand)]; }
  const GraspPoint& grip(int rung, int hand) const { return grasps_[std::size_t(gripIndex(rung, hand))]; }

  bool fail(const std::string& why) {
    if (failure_.empty()) failure_ = why;
    return false;
  }

  // The standing pose at `root` facing the way (a lip: the slab), each sole on a load point
  // put on the ground under it (appended to grasps_).
  bool standingStart(const glm::dvec3& root, Config& q, Contacts& feet) {
    q = character_.standingPose(root, bars_.lip ? bars_.facing : bars_.forward);
    for (int foot : {kLeftFoot, kRightFoot}) {
      Pose pose;
      character_.forwardKinematics(q, pose);
      const std::optional<glm::dvec3> ground = groundUnder(kin_.effectorPosition(pose, foot));
      if (!ground) return fail("no ground under the standing feet at the start");
      GraspPoint g;
      g.p = *ground;
      g.n = kUp;
      g.type = GraspType::Load;
      feet.grasp[std::size_t(foot)] = int(grasps_.size());
      grasps_.push_back(g);
      if (!character_.reachHold(q, foot, Hold{g.p, g.n}, env_.collision.get()))
        return fail("the start's feet cannot stand on the ground");
    }
    return true;
  }

  // The standing pose's pelvis above its soles [m].
  double standingHeight() const {
    Pose pose;
    character_.forwardKinematics(character_.standingPose(glm::dvec3(0.0), bars_.forward), pose);
    return -0.5 * (kin_.effectorPosition(pose, kLeftFoot).y + kin_.effectorPosition(pose, kRightFoot).y);
  }

  // The first surface straight below p (within `depth`), by bisection of a vertical probe
  // from 0.2 m above it.
  std::optional<glm::dvec3> groundUnder(const glm::dvec3& p, double depth = 0.5) const {
    const glm::dvec3 top = p + 0.2 * kUp, bottom = p - depth * kUp;
    auto hits = [&](double t) { return env_.collision->segmentHits(glm::vec3(top), glm::vec3(glm::mix(top, bottom, t))); };
    if (!hits(1.0)) return std::nullopt;
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 40; ++k) {
      const double middle = 0.5 * (lo + hi);
      (hits(middle) ? hi : lo) = middle;
    }
    return glm::mix(top, bottom, hi);
  }

  // The hanging body at `pelvis`, facing along the bars: the swing template, legs hanging.
  // `turn` [rad] turns it about up (positive: the right shoulder forward).
  // `straight` in [0, 1] blends the legs from bent to straight.
  Config hangingBody(const glm::dvec3& pelvis, double turn = 0.0, double straight = 0.0) const {
    Config q = character_.modePosture(kSwingMode, character_.standingPose(pelvis, bars_.forward));
    q[kYawCoordinate] += turn;
    setHangingLegs(q, straight);
    return q;
  }
  // 1 where straight hanging legs have room below `pelvis`, else 0.
  double legRoom(const glm::dvec3& pelvis) const {
    for (double along : {-kStraightLegReachAlong, 0.0, kStraightLegReachAlong}) {
      const glm::dvec3 at = pelvis + along * bars_.forward;
      const std::optional<glm::dvec3> ground = groundUnder(at, kStraightLegRoom);
      if (ground) return 0.0;
    }
    return 1.0;
  }
  // The body faces square to the line between its hands (both arms overhead in its frontal
  // plane: a hand behind the chest's plane would need a shoulder flexed past its 180
  // degrees), the way round nearest the way ahead; the turn [rad] from facing ahead.
  // Along a lip: facing the slab.
  double stanceTurn(const std::array<int, 2>& rungs) const {
    if (bars_.lip) return std::atan2(-glm::dot(bars_.facing, right_), glm::dot(bars_.facing, bars_.forward));
    glm::dvec3 between = grip(rungs[1], kRightHand).p - grip(rungs[0], kLeftHand).p;
    between.y = 0.0;
    glm::dvec3 facing = glm::cross(between, kUp);
    if (glm::dot(facing, bars_.forward) < 0.0) facing = -facing;
    return std::atan2(-glm::dot(facing, right_), glm::dot(facing, bars_.forward));
  }
  // The body's facing after `turn`.
  glm::dvec3 facingAfter(double turn) const { return std::cos(turn) * bars_.forward - std::sin(turn) * right_; }

  void setHangingLegs(Config& q, double straight = 0.0) const {
    auto blend = [&](double bent, double straightened) { return (1.0 - straight) * bent + straight * straightened; };
    for (int foot : {kLeftFoot, kRightFoot}) {
      const std::vector<int> leg = character_.limbCoordinates(foot);  // hip flexion, abduction, rotation, knee, ankle, inversion
      q[leg[0]] = blend(kBentHip, kStraightHip), q[leg[1]] = 0.05, q[leg[2]] = 0.0;
      q[leg[3]] = blend(kBentKnee, kStraightKnee), q[leg[4]] = blend(kBentAnkle, kStraightAnkle), q[leg[5]] = 0.0;
    }
  }

  // The pelvis below the hands on `rungs` (left, right): under the middle of the grips, as
  // high as lets each arm span hangArmFraction of its length.
  glm::dvec3 hangPelvis(const std::array<int, 2>& rungs) const {
    // A little behind the grips, so that both hands are in front of the chest.
    glm::dvec3 pelvis = 0.5 * (grip(rungs[0], kLeftHand).p + grip(rungs[1], kRightHand).p) -
                        kBehindGrips * facingAfter(stanceTurn(rungs));
    double height = HUGE_VAL;
    for (int hand : {kLeftHand, kRightHand}) {
      const glm::dvec3& g = grip(rungs[std::size_t(hand - kLeftHand)], hand).p;
      const glm::dvec3 offset = turned(shoulder_[std::size_t(hand - kLeftHand)], stanceTurn(rungs));
      const double reach = p_.hangArmFraction * character_.limbLength(hand);
      const glm::dvec3 shoulder = pelvis + offset;
      const double horizontal = std::hypot(g.x - shoulder.x, g.z - shoulder.z);
      height = std::min(height, g.y - offset.y - std::sqrt(std::max(0.0, reach * reach - horizontal * horizontal)));
    }
    pelvis.y = height;
    return pelvis;
  }

  // v turned by `angle` about up (as a yaw turns the body).
  static glm::dvec3 turned(const glm::dvec3& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return glm::dvec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
  }

  // Every held limb of `contacts` back on its hold with the body as q has it.
  bool holdAll(Config& q, const Contacts& contacts) const {
    const Config near = dense_.back().q;
    for (int e = 0; e < kEffectorCount; ++e) {
      if (!contacts.holds(e)) continue;
      const GraspPoint& g = grasps_[std::size_t(contacts.grasp[std::size_t(e)])];
      if (!character_.reachHoldNear(q, e, Hold{g.p, g.n}, env_.collision.get(), near)) return false;
    }
    return true;
  }

  // From the last posture to `target` in the coordinates listed (the rest kept), in joint
  // space, the held limbs kept on their holds; more samples when a joint jumps.
  bool interpolate(const Config& target, const std::vector<int>& coordinates, const Contacts& contacts, Mode mode) {
    const PathNode from = dense_.back();
    const std::size_t before = dense_.size();
    Pose end;
    character_.forwardKinematics(target, end);
    int samples = std::max(2, int(std::ceil(maxJointDisplacement(from.pose, end) / p_.denseStep)));
    for (int attempt = 0; attempt < 3; ++attempt, samples *= 2) {
      bool ok = true;
      for (int i = 1; i <= samples && ok; ++i) {
        const double t = smoothstep(double(i) / samples);
        Config q = dense_.back().q;
        for (int c : coordinates) q[c] = (1.0 - t) * from.q[c] + t * target[c];
        ok = holdAll(q, contacts) && append(q, contacts, mode);
      }
      if (ok) return true;
      dense_.resize(before);
    }
    return false;
  }

  // One hand-over-hand move: `mover` lets go, travels below the bars to its rung in `next`
  // and takes it, while the body swings under `holder`'s hand.
  bool moveHand(int mover, int holder, const std::array<int, 2>& next) {
    const glm::dvec3 fromPelvis(dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
    const glm::dvec3 toPelvis = hangPelvis(next);
    // The legs straighten (or bend) during the move when both ends agree; they are kept as
    // they are when that is blocked.
    const double legsWanted = std::min(legRoom(fromPelvis), legRoom(toPelvis));
    if (tryMoveHand(mover, holder, next, fromPelvis, toPelvis, legsWanted) ||
        (legsWanted != legs_ && tryMoveHand(mover, holder, next, fromPelvis, toPelvis, legs_)))
      return true;
    return fail("a hand-over-hand move to rung " + std::to_string(next[std::size_t(mover - kLeftHand)] + 1) +
                " is blocked");
  }

  // moveHand with the legs going from legs_ to `legsTo`; more postures when a joint jumps.
  bool tryMoveHand(int mover, int holder, const std::array<int, 2>& next, const glm::dvec3& fromPelvis,
                   const glm::dvec3& toPelvis, double legsTo) {
    const GraspPoint& leave = grip(rungs_[std::size_t(mover - kLeftHand)], mover);
    const GraspPoint& take = grip(next[std::size_t(mover - kLeftHand)], mover);
    const GraspPoint& hold = grip(rungs_[std::size_t(holder - kLeftHand)], holder);
    Contacts one;
    one.grasp[std::size_t(holder)] = gripIndex(rungs_[std::size_t(holder - kLeftHand)], holder);
    Contacts both = one;
    both.grasp[std::size_t(mover)] = gripIndex(next[std::size_t(mover - kLeftHand)], mover);
    const double across = holder == kRightHand ? 1.0 : -1.0;
    const double handPath = glm::length(take.p - leave.p) + 2.0 * p_.handDip;
    const std::size_t before = dense_.size();
    for (int samples = std::max(8, int(std::ceil(handPath / p_.denseStep))), attempt = 0; attempt < 3; ++attempt, samples *= 2) {
      bool ok = true;
      for (int i = 1; i <= samples && ok; ++i) {
        const double t = double(i) / samples, s = smoothstep(t);
        // The body swings under the holding hand, towards its side a little.
        const glm::dvec3 pelvis = glm::mix(fromPelvis, toPelvis, s) + swayRight_ * (across * sway_ * std::sin(kPi * t));
        Config q = hangingBody(pelvis, (1.0 - s) * stanceTurn(rungs_) + s * stanceTurn(next), (1.0 - s) * legs_ + s * legsTo);
        const Config& near = dense_.back().q;
        ok = character_.reachHoldNear(q, holder, Hold{hold.p, hold.n}, env_.collision.get(), near);
        if (ok && i == samples) {
          ok = character_.reachHoldNear(q, mover, Hold{take.p, take.n}, env_.collision.get(), near);
        } else if (ok) {
          // Down off the rung, forward below the others, up onto the next; in the air the
          // hand is at least a forearm's radius and a centimetre off the bars.
          const double depth = kHandOff + (p_.handDip - kHandOff) * std::sin(kPi * t);
          const glm::dvec3 point = glm::mix(leave.p, take.p, s) - kUp * depth;
          ok = character_.reachHoldNear(q, mover, Hold{point, glm::dvec3(0.0)}, env_.collision.get(), near);
        }
        if (!ok && tracing()) {
          Pose pose;
          character_.forwardKinematics(q, pose);
          const glm::dvec3 shoulder = pose[character_.limbRootJoint(mover)];
          std::fprintf(stderr, "swing: hand IK fails at t %.3f of the move to rung %d (grip %.3f m from the shoulder)\n", t,
                       next[std::size_t(mover - kLeftHand)] + 1, glm::length(take.p - shoulder));
        }
        ok = ok && append(q, i == samples ? both : one, Mode::Swing);
      }
      if (ok) {
        legs_ = legsTo;
        return true;
      }
      dense_.resize(before);
    }
    return false;
  }

  // Appends a posture when it is valid: within limits, collision-free (contacting ends
  // trimmed), no more than maxJump of joint travel from the last and not tunnelling.
  bool append(const Config& q, const Contacts& contacts, Mode mode, double maxJump = kMaxDenseJump) {
    PathNode node;
    node.q = q;
    node.contacts = contacts;
    node.mode = mode;
    character_.forwardKinematics(q, node.pose);
    const char* refusal = nullptr;
    if (!character_.withinLimits(q)) refusal = "limits";
    else if (!kin_.collisionFree(node.pose, contacts)) refusal = "collision";
    else if (!dense_.empty() && maxJointDisplacement(dense_.back().pose, node.pose) > maxJump) refusal = "jump";
    else if (!dense_.empty() && !kin_.pathClear(dense_.back().pose, dense_.back().contacts, node.pose, contacts))
      refusal = "tunnel";
    if (refusal) {
      if (tracing() && !dense_.empty())
        for (int j = 0; j < node.pose.size; ++j)
          if (glm::length(node.pose[j] - dense_.back().pose[j]) > 0.03)
            std::fprintf(stderr, "swing:   joint %s moves %.3f m\n", character_.skeleton().joints[std::size_t(j)].name.c_str(),
                         glm::length(node.pose[j] - dense_.back().pose[j]));
      if (tracing() && refusal[0] == 'c') {
        const std::vector<glm::dvec3> joints(node.pose.joints.begin(), node.pose.joints.begin() + node.pose.size);
        std::vector<Capsule> capsules;
        frameCapsules(character_.skeleton(), joints, contacts.list(), capsules);
        for (std::size_t l = 0; l < capsules.size(); ++l)
          if (env_.collision->capsuleIntersects(capsules[l]))
            std::fprintf(stderr, "swing:   link %s collides\n", character_.skeleton().links[l].name.c_str());
      }
      if (tracing())
        std::fprintf(stderr, "swing: posture refused (%s) at pelvis (%.3f %.3f %.3f), %d built\n", refusal, q[0], q[1],
                     q[2], int(dense_.size()));
      return false;
    }
    if (mode == Mode::Swing) {
      Contacts hands;
      for (int hand : {kLeftHand, kRightHand}) hands.grasp[std::size_t(hand)] = contacts.grasp[std::size_t(hand)];
      if (hands.count() > 0) maxDiscomfort_ = std::max(maxDiscomfort_, kin_.discomfort(Mode::Swing, node.pose, hands));
    }
    dense_.push_back(node);
    return true;
  }

  const Environment& env_;
  const CharacterModel& character_;
  const SwingParams& p_;
  const MonkeyBars& bars_;
  ContactKinematics kin_;
  std::vector<GraspPoint> grasps_;
  glm::dvec3 right_{0.0};
  glm::dvec3 swayRight_{0.0};  // the sway's direction towards the right hand
  std::array<glm::dvec3, 2> shoulder_{};
  double sway_ = 0.0, fps_ = 30.0, maxDiscomfort_ = 0.0;
  double legs_ = 0.0;  // how straight the hanging legs are now, 0 bent .. 1 straight
  int lead_ = kLeftHand;
  std::array<int, 2> rungs_{0, 0};
  std::vector<int> limbs_;  // every limb's coordinates
  Path dense_;
  std::size_t fallFrom_ = 0, fallTo_ = 0;
  std::string failure_;
};

}  // namespace

std::optional<glm::dvec3> swingLandingRoot(const Environment& environment, const CharacterModel& character,
                                           const PlannerParams& params, const MonkeyBars& bars,
                                           const SwingParams& swing) {
  std::mt19937_64 random(0);  // (the sway and the lead hand do not move the landing)
  const SwingBuilder builder(environment, character, swing, bars, random);
  return builder.landingRoot(params.guide.walkPelvisHeight);
}

PlanResult planSwing(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                     const MonkeyBars& bars, unsigned long long seed, Clock::time_point searchEnd,
                     Clock::time_point finishEnd, const ProgressSink& progress, const SwingParams& swing) {
  return planSwingLeg(environment, character, params, bars, nullptr, seed, searchEnd, finishEnd, progress, swing);
}

PlanResult planSwingToLastRung(const Environment& environment, const CharacterModel& character,
                               const PlannerParams& params, const MonkeyBars& bars, const Motion* arrived,
                               unsigned long long seed, Clock::time_point finishEnd, const ProgressSink& progress,
                               const SwingParams& swing) {
  const auto started = Clock::now();
  PlanResult result;
  result.report.seed = seed;
  std::mt19937_64 random(seed);
  SwingBuilder builder(environment, character, swing, bars, random);
  builder.setFps(params.fps);
  if (arrived) builder.grasps() = arrived->grasps;
  const bool built = builder.reachUp(arrived ? &arrived->frames.back() : nullptr) && builder.hangOn() && builder.handOverHand();
  if (!built || Clock::now() > finishEnd) {
    result.report.failureReason = "swinging: " + (built ? std::string("no path found within the time limit") : builder.failure());
    result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  }
  if (progress)
    progress("swing: " + std::to_string(bars.rungs.size()) + " rungs to the last, " + std::to_string(builder.dense().size()) +
             " postures, largest swing discomfort " + std::to_string(builder.maxSwingDiscomfort()));
  result.motion = Motion{params.fps, character.skeleton(), builder.grasps(), {}};
  Motion& motion = result.motion;
  for (const PathNode& node : builder.frames(params.playbackSpeed / params.fps))
    motion.frames.push_back(motionFrameOf(node, character.dof()));
  summariseMotion(motion, result.report);
  result.report.solved = true;
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

PlanResult planSwingLeg(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                        const MonkeyBars& bars, const Motion* arrived, unsigned long long seed,
                        Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                        const SwingParams& swing) {
  const auto started = Clock::now();
  PlanResult result;
  result.report.seed = seed;
  std::mt19937_64 random(seed);
  SwingBuilder builder(environment, character, swing, bars, random);
  builder.setFps(params.fps);
  auto unsolved = [&](const std::string& why) {
    result.report.failureReason = "swinging: " + why;
    result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  };
  // The walk after the landing first: its first posture is where the drop must end.
  const std::optional<glm::dvec3> landing = builder.landingRoot(params.guide.walkPelvisHeight);
  if (!landing) return unsolved("no ground below the last rungs to drop onto");
  PlanResult walk;
  try {
    walk = planAlongGuideFrom(environment, character, params, seed, *landing, searchEnd, finishEnd, progress);
  } catch (const InputError& e) {
    return unsolved(std::string("no standing place to land on below the last rungs (") + e.what() + ")");
  } catch (const PlanningFailure& e) {
    return unsolved(std::string("no walk from the landing to the goal (") + e.what() + ")");
  }
  if (!walk.report.solved || walk.motion.frames.empty())
    return unsolved("no walk from the landing to the goal (" + walk.report.failureReason + ")");
  // The walker's grasps start with the environment's: its footholds and the bars' indices
  // stay. After a route's motion so far, the walker's own footholds follow the route's.
  if (arrived) {
    const std::size_t own = environment.grasps.size(), base = arrived->grasps.size();
    builder.grasps() = arrived->grasps;
    builder.grasps().insert(builder.grasps().end(), walk.motion.grasps.begin() + std::ptrdiff_t(own), walk.motion.grasps.end());
    for (MotionFrame& frame : walk.motion.frames)
      for (Contact& c : frame.contacts)
        if (std::size_t(c.grasp) >= own) c.grasp += int(base - own);
  } else {
    builder.grasps() = walk.motion.grasps;
  }
  PathNode landed;
  {
    const MotionFrame& first = walk.motion.frames.front();
    landed.q.size = character.dof();
    for (int c = 0; c < character.dof(); ++c) landed.q[c] = first.q[std::size_t(c)];
    character.forwardKinematics(landed.q, landed.pose);
    for (const Contact& c : first.contacts) landed.contacts.grasp[std::size_t(c.effector)] = c.grasp;
    landed.mode = Mode::Walk;
  }
  auto build = [&](SwingBuilder& b, const MotionFrame* from) {
    return b.reachUp(from) && b.hangOn() && b.handOverHand() && b.drop(landed);
  };
  std::unique_ptr<SwingBuilder> used;
  std::vector<MotionFrame> stepped;  // from a route's walk: the steps into the standing start
  if (!build(builder, arrived ? &arrived->frames.back() : nullptr)) {
    if (!arrived) return unsolved(builder.failure());
    // The walk's last posture cannot reach up: the builder starts over (the same seed's
    // choices) from the standing start, stepped into first.
    random.seed(seed);
    used = std::make_unique<SwingBuilder>(environment, character, swing, bars, random);
    used->setFps(params.fps);
    used->grasps() = builder.grasps();
    stepped = used->stepUnder(arrived->frames.back());
    if (stepped.empty() || !build(*used, &stepped.back()))
      return unsolved(builder.failure() + "; from the standing start stepped into: " + used->failure());
  }
  const SwingBuilder& built = used ? *used : builder;
  // The construction is short (a tenth of a second on bars3d) and bounded; the limit still holds.
  if (Clock::now() > finishEnd) return unsolved("no path found within the time limit");
  if (progress)
    progress("swing: " + std::to_string(bars.rungs.size()) + " rungs, " + std::to_string(built.dense().size()) +
             " postures" + (stepped.empty() ? "" : " after " + std::to_string(stepped.size()) + " frames of steps into the standing start") +
             ", largest swing discomfort " + std::to_string(built.maxSwingDiscomfort()));

  result.motion = Motion{params.fps, character.skeleton(), built.grasps(), {}};
  Motion& motion = result.motion;
  if (!stepped.empty()) {
    // The walk's last frame, then the steps; their last posture is the builder's first.
    motion.frames.push_back(arrived->frames.back());
    motion.frames.insert(motion.frames.end(), stepped.begin(), stepped.end() - 1);
  }
  for (const PathNode& node : built.frames(params.playbackSpeed / params.fps))
    motion.frames.push_back(motionFrameOf(node, character.dof()));
  // The walker's first frame is the landing posture the arms came down to.
  motion.frames.insert(motion.frames.end(), walk.motion.frames.begin() + 1, walk.motion.frames.end());
  summariseMotion(motion, result.report);
  result.report.solved = true;
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace clamber
