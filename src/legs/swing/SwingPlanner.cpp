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
#include "src/legs/Fall3d.h"
#include "src/legs/LegEnvironment.h"
#include "src/planner/FreeFall.h"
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
const int kSwingMode = 3;          // CharacterModel::modePosture: 0 walk, 1 crawl, 2 climb, 3 swing
const double kMaxDenseJump = 0.08; // joint travel between built postures at most [m]
const double kHandOff = 0.05;      // a free hand or foot next to a surface: a forearm's radius and 1 cm [m]
const double kSlideDip = 0.06;     // a hand moving along its rung, or where handDip is blocked, passes this far below [m]
const double kMaxFallJump = 0.09;  // where the feet leave the ground (verify allows 0.10) [m]
// Hanging legs: knees bent so the feet clear a platform below the rungs; over a pit nearly
// straight (0.55 rad of knee: comfy limbs count a leg at more than 97 % of its length), toes down.
const double kBentHip = 0.35, kBentKnee = 1.7, kBentAnkle = 0.05;
const double kStraightHip = 0.15, kStraightKnee = 0.55, kStraightAnkle = -0.4;
// The legs straighten where the ground is this far below the pelvis, under it and 0.45 m
// ahead and behind (a straight leg is 0.93 m; the feet clear the ground by 0.25 m at least).
const double kStraightLegRoom = 1.25, kStraightLegReachAlong = 0.45;
const double kBehindGrips = 0.05;  // the hanging pelvis behind the middle of the grips [m]
const double kFeetOffWall = 0.3;  // feet leaving a wall's jugs go up to this far out from the face too [m]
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
    for (int hand : {lead_, other(lead_)})
      if (!handOntoFirstRung(hand, held)) return false;
    return true;
  }

  // Phases 1 and 2 from a wall under the bars instead (ClimbToSwing.h): from a climbing frame
  // (both hands on wall holds, both feet on jugs) the legs straighten; the rung is taken
  // facing the wall, where both of its grips for a body facing along the bars cannot be (the
  // far one is behind the chest's plane): the hand whose grip is nearer onto that grip, the
  // other onto the rung's hold nearest it at least minLimbGap towards its own (the body
  // leaning under the rung first when it is out of reach); the limbs not moving keep their
  // holds (mode climb). Then the feet leave their jugs, the body hangs facing the wall, turns
  // a quarter turn under that one rung to face along the bars, and the outer hand moves out
  // to its own grip: hanging from the first rung as hangOn leaves it.
  bool reachFromWall(const MotionFrame& from) {
    Config q = character_.standingPose(env_.scene.startRoot, bars_.forward);
    for (int c = 0; c < character_.dof(); ++c) q[c] = from.q[std::size_t(c)];
    Contacts held;
    for (const Contact& c : from.contacts) held.grasp[std::size_t(c.effector)] = c.grasp;
    if (held.count() != kEffectorCount) return fail("the climb does not arrive holding on with all four limbs");
    footMode_ = Mode::Climb;
    if (!append(q, held, Mode::Climb)) return fail("the last climbing posture is not valid");
    auto gripSpan = [&](const Config& at, int hand, int grasp) {
      Pose pose;
      character_.forwardKinematics(at, pose);
      return glm::length(grasps_[std::size_t(grasp)].p - pose[character_.limbRootJoint(hand)]) / character_.limbLength(hand);
    };
    const int yaw = kYawCoordinate;
    double wallTurn = from.q[std::size_t(yaw)] - hangingBody(glm::dvec3(0.0))[yaw];
    wallTurn -= 2.0 * kPi * std::round(wallTurn / (2.0 * kPi));
    // The hand whose grip is further ahead of the body facing the wall (nearer the face) goes first.
    const glm::dvec3 towardsWall = facingAfter(wallTurn);
    // The rung's grips as found: the ones taken facing the wall are chosen from them; beside
    // the wall's holds the hands then hang one hold further from the face (gripsOffTheWall).
    const std::array<int, 2> found = bars_.rungs[0];
    gripsOffTheWall(towardsWall);
    const int first =
        glm::dot(grasps_[std::size_t(found[0])].p, towardsWall) >= glm::dot(grasps_[std::size_t(found[1])].p, towardsWall)
            ? kLeftHand
            : kRightHand;
    const int outer = other(first);
    std::array<int, 2> facingWall{};  // the grips facing the wall (left, right hand)
    facingWall[std::size_t(first - kLeftHand)] = found[std::size_t(first - kLeftHand)];
    const std::optional<int> inner =
        holdTowards(found[std::size_t(first - kLeftHand)], found[std::size_t(outer - kLeftHand)], ClimbParams{}.minLimbGap);
    if (!inner) return fail("the first rung has no hold for a second hand beside the first, facing the wall");
    facingWall[std::size_t(outer - kLeftHand)] = *inner;
    const glm::dvec3 wallHang = hangPelvisAt(facingWall, wallTurn);
    // The legs straighten first (all four limbs held), the pelvis rising by up to 0.4 m until
    // the first grip is within hangArmFraction of its arm's length.
    auto inReach = [&](const Config& at, int hand) {
      return gripSpan(at, hand, facingWall[std::size_t(hand - kLeftHand)]) <= p_.hangArmFraction;
    };
    for (int step = 0; step < 20 && !inReach(dense_.back().q, first); ++step) {
      Config up = dense_.back().q;
      up[1] += p_.denseStep;
      if (!holdAll(up, held) || !append(up, held, Mode::Climb)) break;
    }
    if (tracing())
      for (int hand : {kLeftHand, kRightHand}) {
        const glm::dvec3& g = grasps_[std::size_t(facingWall[std::size_t(hand - kLeftHand)])].p;
        std::fprintf(stderr, "swing: from the wall, pelvis (%.3f %.3f %.3f), hand %d's grip (%.3f %.3f %.3f) at %.2f of its arm\n",
                     dense_.back().q[0], dense_.back().q[1], dense_.back().q[2], hand, g.x, g.y, g.z,
                     gripSpan(dense_.back().q, hand, facingWall[std::size_t(hand - kLeftHand)]));
      }
    for (int hand : {first, outer}) {
      // Out of reach: the pelvis towards its hanging place, facing the wall still.
      bool leant = inReach(dense_.back().q, hand);
      for (double move : {0.5, 1.0})
        leant = leant || leanTowards(held, [&](const Config& at) { return inReach(at, hand); }, wallHang, move);
      if (!leant) return fail("the body cannot lean under the first rung from the wall");
      const GraspPoint& hold = grasps_[std::size_t(held.grasp[std::size_t(hand)])];
      held.grasp[std::size_t(hand)] = -1;
      // In one posture (a free hand just off the jug would be in it): along the hold's
      // normal, else straight up, a hand's clearance and more.
      bool off = false;
      for (const glm::dvec3& away : {kHandOff * hold.n, 1.5 * kHandOff * kUp, 2.0 * kHandOff * glm::normalize(hold.n + kUp)})
        if (!off) {
          Config q = dense_.back().q;
          off = character_.reachHoldNear(q, hand, Hold{hold.p + away, glm::dvec3(0.0)}, env_.collision.get(), dense_.back().q) &&
                holdAll(q, held) && append(q, held, Mode::Climb);
        }
      if (!off) return fail("a hand cannot let go of its wall hold");
      if (!handOntoRung(hand, facingWall[std::size_t(hand - kLeftHand)], held)) return false;
    }
    if (tracing())
      std::fprintf(stderr, "swing: both hands on the first rung facing the wall (turn %.3f rad), pelvis (%.3f %.3f %.3f)\n",
                   wallTurn, dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
    // Hanging facing the wall, then the quarter turn under the rung, then the outer hand out.
    // (Where the hands took the rung: lower, as hangPelvisAt would put it, an arm fails its hold.)
    const glm::dvec3 tookRung(dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
    if (!hangBelow(tookRung, wallTurn, true, -kFeetOffWall * towardsWall)) return false;
    const std::array<int, 2> alongBars{gripIndex(0, kLeftHand), gripIndex(0, kRightHand)};
    std::array<int, 2> outerOut = facingWall;  // the outer hand out to its grip, the first's kept
    outerOut[std::size_t(outer - kLeftHand)] = gripIndex(0, outer);
    const double facingTurn = stanceTurnAt(facingWall);
    // The turn ends between the hang under these grips and the one from both grips along the
    // bars (under these the hips can meet the wall's holds, under those an arm can fail its
    // grip), the first share of the way that lets the outer hand move out after it.
    const std::size_t hanging = dense_.size();
    const double legs = legs_;
    for (double share : {0.5, 0.25, 0.75, 1.0, 0.0}) {
      dense_.resize(hanging), legs_ = legs, rungs_ = {0, 0};
      const glm::dvec3 place = glm::mix(hangPelvisAt(facingWall, facingTurn), hangPelvis(rungs_), share);
      if (!turnHanging(facingWall, wallTurn, facingTurn, place)) continue;
      const glm::dvec3 turned(dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
      if (!tryMoveHand(outer, first, facingWall, outerOut, facingTurn, stanceTurn(rungs_), turned, hangPelvis(rungs_), legs_))
        continue;
      // Beside the wall the first hand then moves in along the rung too (gripsOffTheWall),
      // just below it (with the usual dip its elbow swings round through the jug below).
      if (outerOut != alongBars) {
        const glm::dvec3 out(dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
        if (!tryMoveHand(first, outer, outerOut, alongBars, stanceTurn(rungs_), stanceTurn(rungs_), out, hangPelvis(rungs_),
                         legs_, kSlideDip))
          continue;
      }
      // The outer hand leads on: the first hand's arm keeps the elbow it took the rung with,
      // which a free hand's reach from the hanging template does not (a swivel flip).
      lead_ = outer;
      return true;
    }
    return fail("the body cannot turn under the first rung and the outer hand move out along it");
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
    return hangBelow(hangPelvis(rungs_), bars_.lip ? stanceTurn(rungs_) : 0.0, false);
  }

  // The pelvis to `to` with every limb kept on its hold, the feet off their holds, then legs
  // and trunk into the hanging posture turned by `turn`. With `partly`, a pelvis blocked on
  // its way stops there and goes on to `to` hanging, and the feet leave by `feetAway` more
  // (off a wall's jugs: away from the face, or the hanging legs sweep through the jugs).
  bool hangBelow(const glm::dvec3& to, double turn, bool partly, const glm::dvec3& feetAway = glm::dvec3(0.0)) {
    if (partly) {
      // The trunk into the hanging posture with the pelvis, all four limbs held, if it can.
      std::vector<int> trunk;
      for (int c = 0; c < character_.dof(); ++c)
        if (std::find(limbs_.begin(), limbs_.end(), c) == limbs_.end()) trunk.push_back(c);
      const bool moved = interpolate(hangingBody(to, turn), trunk, dense_.back().contacts, footMode_);
      if (tracing()) std::fprintf(stderr, "swing: the trunk into hanging with the feet held: %s\n", moved ? "yes" : "blocked");
    }
    const Config start = dense_.back().q;
    const Contacts held = dense_.back().contacts;
    const glm::dvec3 from = glm::dvec3(start[0], start[1], start[2]);
    const int samples = std::max(2, int(std::ceil(glm::length(to - from) / p_.denseStep)));
    bool blocked = false;
    for (int i = 1; i <= samples && !blocked; ++i) {
      Config q = dense_.back().q;
      const glm::dvec3 at = glm::mix(from, to, smoothstep(double(i) / samples));
      q[0] = at.x, q[1] = at.y, q[2] = at.z;
      blocked = !holdAll(q, held) || !append(q, held, footMode_);
    }
    if (blocked && !partly) return fail("moving under the first rung is blocked");
    Contacts hands = held;
    hands.grasp[kLeftFoot] = hands.grasp[kRightFoot] = -1;
    // The soles leave the ground straight up, clear of it by a foot's radius and more; then
    // each out by feetAway, 3 cm a posture, as far as it goes.
    const int outSteps = partly ? int(std::ceil(glm::length(feetAway) / 0.03)) : 0;
    std::array<int, 2> out{0, 0};     // each foot's steps out so far
    std::array<int, 2> lifts{0, 0};   // and the way it left its hold
    for (int step = 0; step <= outSteps; ++step) {
      Config off = dense_.back().q;
      bool moved = false;
      for (int foot : {kLeftFoot, kRightFoot}) {
        int& done = out[std::size_t(foot - kLeftFoot)];
        if (done < step - 1) continue;  // stopped
        const Hold on = climbContact(grasps_[std::size_t(held.grasp[std::size_t(foot)])], foot);
        // Off the hold: up, else (off a wall) up and out or straight out.
        std::vector<glm::dvec3> offs{kHandOff * on.normal};
        if (partly) {
          const glm::dvec3 away = glm::normalize(feetAway);
          offs.push_back(kHandOff * glm::normalize(on.normal + away));
          offs.push_back(kHandOff * away);
        }
        if (step == 0) lifts[std::size_t(foot - kLeftFoot)] = -1;
        bool reached = false;
        for (std::size_t k = 0; k < offs.size() && !reached; ++k) {
          if (step > 0 && int(k) != lifts[std::size_t(foot - kLeftFoot)]) continue;
          const glm::dvec3 clear = on.point + offs[k] + feetAway * (outSteps > 0 ? double(step) / outSteps : 0.0);
          Config tried = off;
          // (Out from the face each foot on its own, the other already off its jug: checked alone.)
          reached = character_.reachHoldNear(tried, foot, Hold{clear, on.normal}, env_.collision.get(), dense_.back().q) &&
                    (step == 0 || clearOf(tried, hands));
          if (reached) off = tried, done = step, moved = true, lifts[std::size_t(foot - kLeftFoot)] = int(k);
        }
        if (!reached && step == 0) {
          if (tracing()) std::fprintf(stderr, "swing: foot %d cannot leave its hold (%.3f %.3f %.3f)\n", foot, on.point.x, on.point.y, on.point.z);
          return fail("the feet cannot leave the ground under the first rung");
        }
      }
      if (!moved) break;
      // (From nearly straight legs the knees move more than the soles: allowed as in the drop.)
      if (!append(off, hands, Mode::Swing, kMaxFallJump)) {
        if (step == 0) return fail("the feet cannot leave the ground under the first rung");
        break;
      }
    }
    if (tracing() && partly) std::fprintf(stderr, "swing: the feet out from the wall %d and %d of %d steps\n", out[0], out[1], outSteps);
    // Legs and trunk into the hanging posture (and the pelvis the rest of its way).
    const Config hanging = hangingBody(to, turn);
    std::vector<int> body = limbsCoordinates({kLeftFoot, kRightFoot});
    for (int c = 0; c < character_.dof(); ++c)
      if ((blocked || !character_.isRootTranslation(c)) && std::find(limbs_.begin(), limbs_.end(), c) == limbs_.end())
        body.push_back(c);
    if (!interpolate(hanging, body, hands, Mode::Swing)) return fail("lifting the feet off the ground is blocked");
    return true;
  }

  // Hanging from `grips` (left, right hand), the body turning from `fromTurn` to `toTurn`
  // under them, the pelvis on its way to `place` (horizontally; as high as hangHeight lets it
  // there); more postures when a joint jumps.
  bool turnHanging(const std::array<int, 2>& grips, double fromTurn, double toTurn, const glm::dvec3& place) {
    Contacts hands;
    for (int hand : {kLeftHand, kRightHand}) hands.grasp[std::size_t(hand)] = grips[std::size_t(hand - kLeftHand)];
    const std::size_t before = dense_.size();
    const glm::dvec3 fromPelvis(dense_.back().q[0], dense_.back().q[1], dense_.back().q[2]);
    const glm::dvec3 toPelvis(place.x, hangHeight(place, grips, toTurn), place.z);
    const int least = int(std::ceil(std::max(0.3 * std::abs(toTurn - fromTurn), glm::length(toPelvis - fromPelvis)) / p_.denseStep));
    for (int samples = std::max(8, least), attempt = 0; attempt < 3; ++attempt, samples *= 2) {
      bool ok = true;
      for (int i = 1; i <= samples && ok; ++i) {
        const double s = smoothstep(double(i) / samples), turn = fromTurn + (toTurn - fromTurn) * s;
        Config q = hangingBody(glm::mix(fromPelvis, toPelvis, s), turn, legs_);
        ok = holdAll(q, hands) && append(q, hands, Mode::Swing);
      }
      if (ok) return true;
      dense_.resize(before);
    }
    return false;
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
  // body falls at g (Fall3d.h) onto `landing`'s footholds with the arms still up, the knees
  // absorb the landing; then it stands up into `landing`, the walker's first posture, the
  // arms coming down.
  bool drop(const PathNode& landing) {
    Config hang = dense_.back().q;
    const Contacts hands = dense_.back().contacts;
    // Off a lip the body faces the slab, across the way: it lands so, on footholds of its own
    // under the walker's first place, and steps round on the ground after (a turn in the air
    // swings the raised hands more than 0.10 m a frame). Off bars it lands on the walker's.
    PathNode ground = landing;
    if (bars_.lip) {
      const std::optional<glm::dvec3> under = groundUnder(glm::dvec3(landing.q[0], landing.q[1] - 0.5, landing.q[2]), 1.0);
      if (!under) return fail("no ground under the landing");
      ground.contacts = Contacts{};
      // (At the walker's pelvis height: knees a little bent, as a landing wants them.)
      if (!standingStart(glm::dvec3(landing.q[0], landing.q[1], landing.q[2]), ground.q, ground.contacts))
        return false;
    }
    if (!dropOnto(hang, hands, ground)) return false;
    if (bars_.lip) {
      ClimbKey stood{ground.q, {}};
      for (int e = 0; e < kEffectorCount; ++e) stood.hold[std::size_t(e)] = ground.contacts.grasp[std::size_t(e)];
      MotionFrame walkerFirst = motionFrameOf(landing, character_.dof());
      turnAfterLanding_ = stepRound(grasps_, character_, *env_.collision, stood, keyOfFrame(character_, walkerFirst));
      if (turnAfterLanding_.empty()) return fail("no clear steps round from the landing towards the way on");
    }
    return true;
  }

  // The frames after the builder's when it landed off a lip: the steps round from the landing
  // into the walker's first posture (its last frame); empty otherwise.
  const std::vector<MotionFrame>& turnAfterLanding() const { return turnAfterLanding_; }

 private:
  // The drop from `hang` (held by `hands`) onto `landing`'s footholds, landing's posture last.
  bool dropOnto(Config hang, const Contacts& hands, const PathNode& landing) {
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
    if (fallRate(fall, fps_, fps_) != fps_) {
      char line[120];
      std::snprintf(line, sizeof line, "the drop of %.2f m needs more than %g fps to fall at g (the route's legs share one rate)",
                    fall, fps_);
      return fail(line);
    }
    fallFrom_ = dense_.size();
    // The fall at g (Fall3d.h): the hands let go a hand's clearance below their grips, the
    // body falls from rest onto the landing's footholds, the knees absorb the landing.
    FallEnds ends;
    ends.release = hang, ends.touch = touch;
    for (int f = 0; f < 2; ++f) {
      const GraspPoint& g = grasps_[std::size_t(landing.contacts.grasp[std::size_t(kLeftFoot + f)])];
      ends.feet[std::size_t(f)] = Hold{g.p, g.n};
    }
    for (int h = 0; h < 2; ++h)
      if (hands.holds(kLeftHand + h)) {
        ends.handHolds[std::size_t(h)] = grasps_[std::size_t(hands.grasp[std::size_t(kLeftHand + h)])].p;
        ends.handsOff[std::size_t(h)] = glm::dvec3(0.0, -kHandOff, 0.0);
      }
    const bool fell = buildFall(character_, env_.collision.get(), ends, fps_, [&](const Config& q, bool landed) {
      return append(q, landed ? landing.contacts : Contacts{}, landed ? Mode::Walk : Mode::Free, kMaxFallFrameMotion);
    });
    if (!fell) {
      dense_.resize(fallFrom_);
      return fail("the drop is blocked");
    }
    fallTo_ = dense_.size();
    // Standing up from the landing's crouch, the arms coming down.
    std::vector<int> all(std::size_t(character_.dof()));
    for (int c = 0; c < character_.dof(); ++c) all[std::size_t(c)] = c;
    if (!interpolate(landing.q, all, landing.contacts, Mode::Walk)) {
      // Beside a wall the arms come down in front instead (the hanging arms are raised mostly
      // sideways, abduction 2.5 rad on wallbars3d, and their sweep down meets the wall): first
      // raised forwards as high (flexion), the landing's abduction and rotation, then down as
      // the body stands up.
      const std::vector<int> arms = limbsCoordinates({kLeftHand, kRightHand});
      Config inFront = dense_.back().q;
      for (int hand : {kLeftHand, kRightHand}) {
        const std::vector<int> arm = character_.limbCoordinates(hand);  // flexion, abduction, rotation, elbow
        inFront[arm[0]] = std::max(inFront[arm[0]], inFront[arm[1]]);
        inFront[arm[1]] = landing.q[arm[1]], inFront[arm[2]] = landing.q[arm[2]];
      }
      if (!interpolate(inFront, arms, landing.contacts, Mode::Walk) || !interpolate(landing.q, all, landing.contacts, Mode::Walk))
        return fail("standing up after the drop, the arms coming down, is blocked");
    }
    return true;
  }

 public:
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

  // From the wall: the pelvis a share `move` of the way towards `target` (its hanging place),
  // the held limbs kept on their holds, until `done` (at most the whole way); false when
  // blocked before.
  template <typename Done>
  bool leanTowards(const Contacts& held, Done done, const glm::dvec3& target, double move) {
    const Config from = dense_.back().q;
    const glm::dvec3 start(from[0], from[1], from[2]), end = glm::mix(start, target, move);
    const std::size_t before = dense_.size();
    int samples = std::max(2, int(std::ceil(glm::length(end - start) / p_.denseStep)));
    for (int attempt = 0; attempt < 3; ++attempt, samples *= 2) {
      bool ok = true;
      for (int i = 1; i <= samples && ok && !done(dense_.back().q); ++i) {
        Config q = dense_.back().q;
        const glm::dvec3 at = glm::mix(start, end, double(i) / samples);
        q[0] = at.x, q[1] = at.y, q[2] = at.z;
        ok = holdAll(q, held) && append(q, held, Mode::Climb);
      }
      if (ok && done(dense_.back().q)) return true;
      dense_.resize(before);
    }
    return false;
  }

  // Hanging beside a wall (from reachFromWall): on each rung whose grip nearer the face
  // (`towardsWall`) is within an arm's length of a wall's hand hold, that hand takes the
  // rung's next hold away from the face (holdTowards the other grip, minLimbGap at least).
  // Measured on wallbars3d: from the grip 0.30 m out from the face the hanging arm's elbow
  // meets the top jugs under the first rungs, whichever swivel the arm takes.
  void gripsOffTheWall(const glm::dvec3& towardsWall) {
    for (std::array<int, 2>& rung : bars_.rungs) {
      const int nearSide = glm::dot(grasps_[std::size_t(rung[0])].p, towardsWall) >=
                                   glm::dot(grasps_[std::size_t(rung[1])].p, towardsWall)
                               ? 0
                               : 1;
      const glm::dvec3& near = grasps_[std::size_t(rung[std::size_t(nearSide)])].p;
      bool besideHolds = false;
      for (const GraspPoint& g : env_.grasps) {
        const glm::dvec3 across(g.n.x, 0.0, g.n.z);
        if (g.type != GraspType::Load && g.n.y > 0.0 && glm::length(across) >= 0.3 &&
            glm::length(g.p - near) <= character_.limbLength(kLeftHand))
          besideHolds = true;
      }
      if (!besideHolds) continue;
      if (const std::optional<int> inner =
              holdTowards(rung[std::size_t(nearSide)], rung[std::size_t(1 - nearSide)], ClimbParams{}.minLimbGap)) {
        if (tracing()) std::fprintf(stderr, "swing: beside the wall, grip %d -> %d\n", rung[std::size_t(nearSide)], *inner);
        rung[std::size_t(nearSide)] = *inner;
      }
    }
  }

  // The rung's hold nearest `from` (another hold of the same rung: as high, as far along the
  // way) towards `towards`, at least `gap` from it; none when there is none.
  std::optional<int> holdTowards(int from, int towards, double gap) const {
    const GraspPoint& a = grasps_[std::size_t(from)];
    const glm::dvec3 direction = glm::normalize(grasps_[std::size_t(towards)].p - a.p);
    std::optional<int> best;
    double bestAway = HUGE_VAL;
    for (std::size_t k = 0; k < env_.grasps.size(); ++k) {
      const GraspPoint& g = env_.grasps[k];
      const double away = glm::dot(g.p - a.p, direction);
      if (g.type == GraspType::Load || g.n.y > -0.7 || std::fabs(g.p.y - a.p.y) > 0.03 ||
          std::fabs(glm::dot(g.p - a.p, bars_.forward)) > p_.rungTolerance || away < gap || away >= bestAway)
        continue;
      best = int(k), bestAway = away;
    }
    return best;
  }

  // A free hand up in front of the body to 7 cm below its grip on the first rung, then
  // straight up onto it; `held` (the limbs kept on their holds) takes the grip. The mode is
  // the feet's: walk standing, climb on a wall's jugs.
  bool handOntoFirstRung(int hand, Contacts& held) { return handOntoRung(hand, gripIndex(0, hand), held); }
  // The same onto the rung's hold `grasp`.
  bool handOntoRung(int hand, int grasp, Contacts& held) {
    const GraspPoint& bar = grasps_[std::size_t(grasp)];
    Config below = dense_.back().q;
    if (!character_.reachHoldNear(below, hand, Hold{bar.p + 0.07 * bar.n, glm::dvec3(0.0)}, env_.collision.get(),
                                  dense_.back().q))
      return fail("a hand cannot reach under the first rung");
    if (!interpolate(below, character_.limbCoordinates(hand), held, footMode_)) return fail("reaching up is blocked");
    // A hand in the air stays a forearm's radius and a centimetre off the bar.
    for (int k = 1; k <= 2; ++k) {
      Config up = dense_.back().q;
      const bool last = k == 2;
      const Hold target = last ? Hold{bar.p, bar.n} : Hold{bar.p + kHandOff * bar.n, glm::dvec3(0.0)};
      if (last) held.grasp[std::size_t(hand)] = grasp;
      if (!character_.reachHoldNear(up, hand, target, env_.collision.get(), dense_.back().q) ||
          !append(up, held, footMode_))
        return fail("a hand cannot take the first rung");
    }
    return true;
  }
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
    return stanceTurnAt(gripsOf(rungs));
  }
  // The same for the hands on the holds `grips` (left, right hand), facing square to them.
  double stanceTurnAt(const std::array<int, 2>& grips) const {
    glm::dvec3 between = grasps_[std::size_t(grips[1])].p - grasps_[std::size_t(grips[0])].p;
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
    pelvis.y = hangHeight(pelvis, gripsOf(rungs), stanceTurn(rungs));
    return pelvis;
  }
  // The same for the hands on the holds `grips` (left, right hand) with the body turned by
  // `turn`: across the facing under their middle, and a little behind the one further back
  // (a grip behind the chest's plane is out of an arm's reach).
  glm::dvec3 hangPelvisAt(const std::array<int, 2>& grips, double turn) const {
    const glm::dvec3 &left = grasps_[std::size_t(grips[0])].p, &right = grasps_[std::size_t(grips[1])].p;
    const glm::dvec3 facing = facingAfter(turn), middle = 0.5 * (left + right);
    const double behindMiddle = glm::dot(middle, facing) - std::min(glm::dot(left, facing), glm::dot(right, facing));
    glm::dvec3 pelvis = middle - (kBehindGrips + behindMiddle) * facing;
    pelvis.y = hangHeight(pelvis, grips, turn);
    return pelvis;
  }
  std::array<int, 2> gripsOf(const std::array<int, 2>& rungs) const {
    return {gripIndex(rungs[0], kLeftHand), gripIndex(rungs[1], kRightHand)};
  }
  // The pelvis's height below `grips` (left, right hand) that lets each arm span
  // hangArmFraction of its length, the body at `pelvis` (its height aside) turned by `turn`.
  double hangHeight(const glm::dvec3& pelvis, const std::array<int, 2>& grips, double turn) const {
    double height = HUGE_VAL;
    for (int hand : {kLeftHand, kRightHand}) {
      const glm::dvec3& g = grasps_[std::size_t(grips[std::size_t(hand - kLeftHand)])].p;
      const glm::dvec3 offset = turned(shoulder_[std::size_t(hand - kLeftHand)], turn);
      const double reach = p_.hangArmFraction * character_.limbLength(hand);
      const glm::dvec3 shoulder = pelvis + offset;
      const double horizontal = std::hypot(g.x - shoulder.x, g.z - shoulder.z);
      height = std::min(height, g.y - offset.y - std::sqrt(std::max(0.0, reach * reach - horizontal * horizontal)));
    }
    return height;
  }

  // v turned by `angle` about up (as a yaw turns the body).
  static glm::dvec3 turned(const glm::dvec3& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return glm::dvec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
  }

  // Whether q is collision-free with `contacts` held (their ends trimmed).
  bool clearOf(const Config& q, const Contacts& contacts) const {
    Pose pose;
    character_.forwardKinematics(q, pose);
    return kin_.collisionFree(pose, contacts);
  }

  // Every held limb of `contacts` back on its hold with the body as q has it.
  bool holdAll(Config& q, const Contacts& contacts) const {
    const Config near = dense_.back().q;
    for (int e = 0; e < kEffectorCount; ++e) {
      if (!contacts.holds(e)) continue;
      // (climbContact: a foot on a jug stands level on it; elsewhere the hold as it is.)
      const Hold hold = climbContact(grasps_[std::size_t(contacts.grasp[std::size_t(e)])], e);
      if (!character_.reachHoldNear(q, e, hold, env_.collision.get(), near)) {
        if (tracing()) std::fprintf(stderr, "swing:   effector %d cannot keep its hold\n", e);
        return false;
      }
    }
    return true;
  }

  // From the last posture to `target` in the coordinates listed (the rest kept), in joint
  // space, the held limbs kept on their holds; more samples when a joint jumps.
  // `contacts` is a copy: callers pass dense_.back().contacts, which the appends below move.
  bool interpolate(const Config& target, const std::vector<int>& coordinates, const Contacts contacts, Mode mode) {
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
    const std::array<int, 2> fromGrips = gripsOf(rungs_), toGrips = gripsOf(next);
    const double fromTurn = stanceTurn(rungs_), toTurn = stanceTurn(next);
    if (tryMoveHand(mover, holder, fromGrips, toGrips, fromTurn, toTurn, fromPelvis, toPelvis, legsWanted) ||
        (legsWanted != legs_ && tryMoveHand(mover, holder, fromGrips, toGrips, fromTurn, toTurn, fromPelvis, toPelvis, legs_)))
      return true;
    // Blocked (beside a wall: the elbow of a hand passing low meets its holds): the hand
    // passes just below the bars instead.
    if (tryMoveHand(mover, holder, fromGrips, toGrips, fromTurn, toTurn, fromPelvis, toPelvis, legsWanted, kSlideDip))
      return true;
    return fail("a hand-over-hand move to rung " + std::to_string(next[std::size_t(mover - kLeftHand)] + 1) +
                " is blocked");
  }

  // moveHand with the legs going from legs_ to `legsTo`, the hands from the holds `fromGrips`
  // to `toGrips` (left, right hand; the holder's the same) and the body's turn from `fromTurn`
  // to `toTurn`, the free hand passing `dip` below the bars (default handDip); more postures
  // when a joint jumps.
  bool tryMoveHand(int mover, int holder, const std::array<int, 2>& fromGrips, const std::array<int, 2>& toGrips,
                   double fromTurn, double toTurn, const glm::dvec3& fromPelvis, const glm::dvec3& toPelvis,
                   double legsTo, double dip = -1.0) {
    if (dip < 0.0) dip = p_.handDip;  // (the default: SwingParams's)
    const GraspPoint& leave = grasps_[std::size_t(fromGrips[std::size_t(mover - kLeftHand)])];
    const GraspPoint& take = grasps_[std::size_t(toGrips[std::size_t(mover - kLeftHand)])];
    const GraspPoint& hold = grasps_[std::size_t(fromGrips[std::size_t(holder - kLeftHand)])];
    Contacts one;
    one.grasp[std::size_t(holder)] = fromGrips[std::size_t(holder - kLeftHand)];
    Contacts both = one;
    both.grasp[std::size_t(mover)] = toGrips[std::size_t(mover - kLeftHand)];
    const double across = holder == kRightHand ? 1.0 : -1.0;
    const double handPath = glm::length(take.p - leave.p) + 2.0 * dip;
    const std::size_t before = dense_.size();
    for (int samples = std::max(8, int(std::ceil(handPath / p_.denseStep))), attempt = 0; attempt < 3; ++attempt, samples *= 2) {
      bool ok = true;
      for (int i = 1; i <= samples && ok; ++i) {
        const double t = double(i) / samples, s = smoothstep(t);
        // The body swings under the holding hand, towards its side a little.
        const glm::dvec3 pelvis = glm::mix(fromPelvis, toPelvis, s) + swayRight_ * (across * sway_ * std::sin(kPi * t));
        Config q = hangingBody(pelvis, (1.0 - s) * fromTurn + s * toTurn, (1.0 - s) * legs_ + s * legsTo);
        const Config& near = dense_.back().q;
        ok = character_.reachHoldNear(q, holder, Hold{hold.p, hold.n}, env_.collision.get(), near);
        if (ok && i == samples) {
          ok = character_.reachHoldNear(q, mover, Hold{take.p, take.n}, env_.collision.get(), near);
        } else if (ok) {
          // Down off the rung, forward below the others, up onto the next; in the air the
          // hand is at least a forearm's radius and a centimetre off the bars.
          const double depth = kHandOff + (dip - kHandOff) * std::sin(kPi * t);
          const glm::dvec3 point = glm::mix(leave.p, take.p, s) - kUp * depth;
          ok = character_.reachHoldNear(q, mover, Hold{point, glm::dvec3(0.0)}, env_.collision.get(), near);
        }
        if (!ok && tracing()) {
          Pose pose;
          character_.forwardKinematics(q, pose);
          const glm::dvec3 shoulder = pose[character_.limbRootJoint(mover)];
          std::fprintf(stderr, "swing: hand IK fails at t %.3f of the move to hold %d (grip %.3f m from the shoulder)\n", t,
                       toGrips[std::size_t(mover - kLeftHand)], glm::length(take.p - shoulder));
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
            std::fprintf(stderr, "swing:   joint %s moves %.3f m (%.3f %.3f %.3f) -> (%.3f %.3f %.3f)\n",
                         character_.skeleton().joints[std::size_t(j)].name.c_str(),
                         glm::length(node.pose[j] - dense_.back().pose[j]), dense_.back().pose[j].x,
                         dense_.back().pose[j].y, dense_.back().pose[j].z, node.pose[j].x, node.pose[j].y, node.pose[j].z);
      if (tracing() && refusal[0] == 'c') {
        const std::vector<glm::dvec3> joints(node.pose.joints.begin(), node.pose.joints.begin() + node.pose.size);
        std::vector<Capsule> capsules;
        frameCapsules(character_.skeleton(), joints, contacts.list(), capsules);
        for (std::size_t l = 0; l < capsules.size(); ++l)
          if (env_.collision->capsuleIntersects(capsules[l]))
            std::fprintf(stderr, "swing:   link %s collides (%.3f %.3f %.3f)-(%.3f %.3f %.3f)\n", character_.skeleton().links[l].name.c_str(),
                         capsules[l].a.x, capsules[l].a.y, capsules[l].a.z, capsules[l].b.x, capsules[l].b.y, capsules[l].b.z);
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
  MonkeyBars bars_;  // its own copy: from a wall, the grips near the face move (gripsOffTheWall)
  ContactKinematics kin_;
  std::vector<GraspPoint> grasps_;
  glm::dvec3 right_{0.0};
  glm::dvec3 swayRight_{0.0};  // the sway's direction towards the right hand
  std::array<glm::dvec3, 2> shoulder_{};
  double sway_ = 0.0, fps_ = 30.0, maxDiscomfort_ = 0.0;
  double legs_ = 0.0;  // how straight the hanging legs are now, 0 bent .. 1 straight
  int lead_ = kLeftHand;
  Mode footMode_ = Mode::Walk;  // while the feet hold before hanging: walk on the ground, climb on a wall
  std::array<int, 2> rungs_{0, 0};
  std::vector<int> limbs_;  // every limb's coordinates
  Path dense_;
  std::size_t fallFrom_ = 0, fallTo_ = 0;
  std::string failure_;
  std::vector<MotionFrame> turnAfterLanding_;  // a lip's landing: the steps round after it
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
  // A route that arrives climbing (hands on a wall's holds under the bars) reaches from there.
  const bool fromWall = arrived && std::any_of(arrived->frames.back().contacts.begin(), arrived->frames.back().contacts.end(),
                                               [](const Contact& c) { return c.effector == kLeftHand || c.effector == kRightHand; });
  auto build = [&](SwingBuilder& b, const MotionFrame* from) {
    if (fromWall) return b.reachFromWall(*from) && b.handOverHand() && b.drop(landed);
    return b.reachUp(from) && b.hangOn() && b.handOverHand() && b.drop(landed);
  };
  std::unique_ptr<SwingBuilder> used;
  std::vector<MotionFrame> stepped;  // from a route's walk: the steps into the standing start
  if (!build(builder, arrived ? &arrived->frames.back() : nullptr)) {
    if (!arrived || fromWall) return unsolved(builder.failure());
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
  // Off a lip, the steps round from the landing; they end in the walker's first posture.
  motion.frames.insert(motion.frames.end(), built.turnAfterLanding().begin(), built.turnAfterLanding().end());
  // The walker's first frame is the landing posture the arms came down to (or stepped into).
  motion.frames.insert(motion.frames.end(), walk.motion.frames.begin() + 1, walk.motion.frames.end());
  summariseMotion(motion, result.report);
  result.report.solved = true;
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace clamber
