#include "src/planner/Planner.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/route/RoutePlanner.h"
#include "src/planner/Draws.h"
#include "src/planner/FreeFall.h"
#include "src/planner/Path.h"
#include "src/planner/PostureMoves.h"
#include "src/planner/StartCheck.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Largest joint motion between two postures that stay consecutive frames (a grasp change):
// below the 0.10 m continuity check of `verify`.
constexpr double kMaxFrameMotion = 0.09;
// Room kept between the body and the world in the postures the search moves to (descent,
// random walks, synthesised postures): from a posture that touches, every move touches.
constexpr double kRoom = 0.01;
// The crab lying back: its pelvis this far above the mean of its feet on the slope [m]
// (docs/locomotion.md, scrambling down: the grid of session 10).
constexpr double kLyingBackPelvis = 0.4;
// The crab goes down a slope in legs, one search move each (Move::scrambleDown): a leg ends at
// the slope's foot or, seated, after this many moves of the gait (one of each limb), and the
// next leg starts from there. One depth-first search to the foot of a 4 m slope (some 50 limb
// moves) ran out of its posture shifts halfway down and threw the whole way away.
constexpr int kCrabLegMoves = 4;
// Posture shifts one leg may use, failed branches included, and as many again for the entry
// into the crab (a leg's moves not seated): a failing entry gives the round back to the other
// moves. The one search before had 80 for both, and a failing entry could spend them all.
constexpr int kCrabLegShifts = 40;

// The search state and its three motion sources (paper 3.1).
class Search {
 public:
  Search(const Environment& env, const CharacterModel& character, const PlannerParams& params,
         unsigned long long seed, Clock::time_point end, const ProgressSink& progress)
      : env_(env), character_(character), params_(params), kin_(character, env),
        fsm_(kin_, params.locomotion), random_(seed), end_(end), progress_(progress),
        moves_(kin_, {params.transferStep, params.connectViaSamples, params.connectTreeIterations, kRoom}, random_, end) {}

  enum class Outcome { Solved, OutOfTime, BacktracksSpent };
  void initialise();
  // Searches until the goal is reached, the time is up, or a backtrack beyond `backtrackBudget`
  // would be needed.
  Outcome run(std::size_t backtrackBudget);
  double bestPotential() const { return bestPotential_; }

  Path& path() { return path_; }
  PlanReport& report() { return report_; }
  // The motion's frame rate: the scene's, or a multiple of it once a fall needed it (lowerOff).
  double frameRate() const { return frameRate_; }
  const ContactKinematics& kinematics() const { return kin_; }
  MersenneTwister64& random() { return random_; }

 private:
  struct State {
    Config q;
    Pose pose;
    Contacts contacts;
    Mode mode = Mode::Walk;
  };

  bool outOfTime() const { return Clock::now() >= end_; }
  bool goalReached() const {
    return glm::length(state_.pose[0] - env_.scene.goalRoot) < 0.7 * env_.scene.goalTolerance;
  }
  void record(bool fromRandomWalk) {
    path_.push_back(PathNode{state_.q, state_.pose, state_.contacts, state_.mode, fromRandomWalk});
  }

  // A random delta-q within the step bounds, scaled; root translation only when free.
  // Each coordinate moves with probability 1/2: with several limbs held by IK, changing
  // fewer coordinates at once keeps more candidates feasible.
  void perturb(Config& q, const Contacts& c, double scale) {
    const bool held = c.count() > 0;
    for (int j = 0; j < character_.dof(); ++j) {
      if (held && character_.isRootTranslation(j)) continue;
      if (!bernoulliDraw(random_, 0.5)) continue;
      q[j] += scale * character_.stepBound(j) * uniformDraw(random_, -1.0, 1.0);
    }
    character_.clamp(q);
  }

  // Stochastic descent (paper 3.2 and the posture correction of 3.4): sample delta-q,
  // keep the best valid candidate if it lowers `objective`. Returns false at a minimum.
  template <class Objective>
  bool descentStep(State& s, const Objective& objective, double& value, int samples, double minDecrease,
                   int aimEffector = -1, const glm::dvec3& aimTarget = {});
  // With `freeOf` (the contacts once the limb has let go), points where the limb would hit
  // the world are passed over while a clear one exists (a shin beside a riser).
  glm::dvec3 offHold(int effector, const glm::dvec3& on, const glm::dvec3& normal, const Config& from,
                     const Pose& fromPose, const Contacts* freeOf = nullptr) const;
  // Points a free limb at a target: exactly on it when in reach, else stretched towards it.
  void aim(Config& q, Pose& pose, int effector, const glm::dvec3& target) const;

  int gradientDescent();
  bool correctPosture(State& s, Mode mode, const Contacts& evaluateWith, int steps, double targetDiscomfort,
                      double potentialCeiling, int reachEffector, const glm::dvec3& reachTarget, bool recordSteps);
  bool tryMove(const Move& move);
  // A walking step onto a hold more than LocomotionParams::highStep above or below a foot's hold,
  // or a stride over a gap (Locomotion::acrossGap).
  bool highStep(const Contacts& contacts, const Move& move) const;
  bool transfer(State& s, int effector, int target, const Contacts& during, const Contacts& after);
  // `spread`: how far from the hint the pelvis of a task-space sample may be [m].
  bool shiftPosture(State& s, int effector, int target, Mode to, const Contacts& during, const Contacts& after,
                    const glm::dvec3* rootHint = nullptr, int samples = 0, double spread = 0.8);
  struct MantleSearch {
    int edge = -1;                 // the hold on the edge
    std::vector<int> top;          // the edge, then the top's holds nearest first
    std::vector<int> nearEdge;     // other holds within a hand's breadth of the edge
    glm::dvec3 over{0.0};          // horizontal, from the wall over the top
    std::vector<std::array<int, kEffectorCount>> tried;  // contact sets already reached or failed
    int budget = 60;               // posture shifts left
  };
  // The posture after `from` in which the limbs that `during` lets go of have lifted just off
  // their holds (offHold); false when a limb cannot reach its lift-off point.
  bool liftOff(const PathNode& from, const Contacts& during, PathNode& lifted) const;
  // Whether `lifted` is a valid next frame after `from` (IK, collision, no tunnelling, step).
  bool validLift(const PathNode& from, PathNode& lifted) const;
  // The rear foot under a riser (issue 9): when its lift is blocked, the body moves with every
  // hold kept to a posture nearby from which it lifts cleanly. Appends that way to `nodes`,
  // sets `lifted`; false when no such posture was found.
  bool makeLiftRoom(const PathNode& from, const Contacts& during, std::vector<PathNode>& nodes, PathNode& lifted);
  bool mantle(State& s, const Move& move);
  bool mantleStep(State& s, MantleSearch& m, int depth);
  bool lowerOff(State& s, const Move& move);
  struct ScrambleDownSearch {
    std::vector<int> slope, hands;  // the slope's holds for the feet; the brink's, then the slope's, for the hands
    std::vector<std::array<int, kEffectorCount>> tried;  // contact sets already reached or failed
    int entryBudget = kCrabLegShifts, gaitBudget = kCrabLegShifts;  // posture shifts left, not seated and seated
  };
  // Scrambling down (Move::scrambleDown): from standing at the brink into a crab lying back on
  // the slope and down it to the ground at its foot, one limb at a time (a short depth-first
  // search, as the mantle's).
  bool scrambleDown(State& s, const Move& move);
  // `gait`: the crab's moves made so far on this branch of the search, seated.
  bool scrambleDownStep(State& s, ScrambleDownSearch& d, int depth, int gait);
  // The free fall from the last of `nodes` (the `low` foot hanging above hold `landing`, the
  // `rear` foot on the rim, lifted over the points `overRim` in turn): appends a frame per
  // 1/fps until the low foot lands; false when a frame is invalid.
  bool dropFrom(std::vector<PathNode>& nodes, int rear, int low, int landing, const std::vector<glm::dvec3>& overRim,
                double fps);
  // The frame rate at which a fall of `height` from rest keeps the continuity bound: the
  // motion's rate, or the least multiple of the scene's (up to 240 fps) that does; 0 when a
  // fall sampled at the present rate is in the path already (its frames would play too fast).
  double fallRate(double height) const;
  // Moves the body from `from` to `to` holding `during`, the free feet carried on straight
  // up off their holds (with `rise` false: straight from their holds), through `via` (over a rim) and on;
  // appends the postures to `nodes`, false at the first invalid one.
  bool carryFeet(const PathNode& from, const Config& to, const Contacts& during, const glm::dvec3& via,
                 std::vector<PathNode>& nodes, bool rise = true);
  void randomWalk();
  void backtrack();
  void startPosture();

  const Environment& env_;
  const CharacterModel& character_;
  const PlannerParams& params_;
  ContactKinematics kin_;
  Locomotion fsm_;
  MersenneTwister64 random_;
  Clock::time_point end_;
  const ProgressSink& progress_;
  PostureMoves moves_;  // posture synthesis and connections (shares random_)

  // Why moves fail (progress lines): out of reach, transfer blocked, bad final posture.
  struct MoveStats {
    long tried = 0, unreachable = 0, blocked = 0, uncomfortable = 0, done = 0;
    long ikFail = 0, hit = 0, tunnel = 0, jump = 0;
  } moveStats_;
  struct DescentStats {
    long infeasible = 0, worse = 0, colliding = 0;
  } descentStats_;

  State state_;
  Path path_;
  PlanReport report_;
  long order_ = 0;
  // Contact sets before the last few moves, as the holds of the feet and of the hands
  // (which foot holds what does not matter): an FSM move does not return to one.
  using Signature = std::array<int, kEffectorCount>;
  static Signature signature(const Contacts& c) {
    Signature s = c.grasp;
    if (s[kLeftFoot] > s[kRightFoot]) std::swap(s[kLeftFoot], s[kRightFoot]);
    if (s[kLeftHand] > s[kRightHand]) std::swap(s[kLeftHand], s[kRightHand]);
    return s;
  }
  bool recentlyHeld(const Contacts& c) const {
    return std::find(recentContacts_.begin(), recentContacts_.end(), signature(c)) != recentContacts_.end();
  }
  std::vector<Signature> recentContacts_;
  double frameRate_ = params_.fps;
  double bestPotential_ = kInfinity;
  double bestAtLastBacktrack_ = kInfinity;
  int backtrackWindow_ = 1;       // mode segments backtracking may go back into
  int fruitlessBacktracks_ = 0;   // backtracks in a row without a new best
};

template <class Objective>
bool Search::descentStep(State& s, const Objective& objective, double& value, int samples, double minDecrease,
                         int aimEffector, const glm::dvec3& aimTarget) {
  struct Candidate {
    double value;
    Config q;
    Pose pose;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(std::size_t(samples));
  Candidate trial{0.0, s.q, {}};  // reused: satisfy writes its pose anew (no 800-byte zeroing per sample)
  for (int k = 0; k < samples; ++k) {
    trial.q = s.q;
    perturb(trial.q, s.contacts, 1.0);
    if (!kin_.satisfy(trial.q, s.contacts, trial.pose)) {
      ++descentStats_.infeasible;
      continue;
    }
    if (aimEffector >= 0 && !s.contacts.holds(aimEffector)) aim(trial.q, trial.pose, aimEffector, aimTarget);
    trial.value = objective(trial.q, trial.pose, value - minDecrease);
    if (trial.value < value - minDecrease) candidates.push_back(trial);
    else ++descentStats_.worse;
  }
  // Collision checks are the dearest part: test the best candidates first, lazily. Sorted
  // by index (the same order: std::sort moves by comparisons alone), not 1.2 kB records.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return candidates[a].value < candidates[b].value; });
  for (std::size_t i : order) {
    const Candidate& c = candidates[i];
    if (!kin_.collisionFree(c.pose, s.contacts, kRoom)) {
      ++descentStats_.colliding;
      continue;
    }
    s.q = c.q;
    s.pose = c.pose;
    value = c.value;
    return true;
  }
  return false;
}

void Search::aim(Config& q, Pose& pose, int effector, const glm::dvec3& target) const {
  const glm::dvec3 root = pose[character_.limbRootJoint(effector)];
  const double length = character_.limbLength(effector), distance = glm::length(target - root);
  if (distance < 1e-9) return;
  const glm::dvec3 point = distance < 0.95 * length ? target : root + (target - root) * (0.95 * length / distance);
  if (character_.reach(q, effector, point)) character_.forwardKinematics(q, pose);
}

// Gradient descent on P (paper 3.2) with the current contacts held, not letting posture
// degrade past the cap (the paper's "contortionist leaning against the wind").
int Search::gradientDescent() {
  const double modeCap = state_.mode == Mode::Walk ? params_.descentDiscomfortCap : params_.descentDiscomfortCapOnHolds;
  const double cap = std::max(modeCap, kin_.discomfort(state_.mode, state_.pose, state_.contacts));
  double value = kin_.potential(state_.pose);
  auto objective = [&](const Config&, const Pose& pose, double) {
    if (kin_.discomfort(state_.mode, pose, state_.contacts, cap) > cap) return kInfinity;
    return kin_.potential(pose);
  };
  int steps = 0, misses = 0;
  while (steps < params_.descentStepsPerRound && !outOfTime() && !goalReached()) {
    if (!descentStep(state_, objective, value, params_.descentSamples, params_.descentMinDecrease)) {
      if (++misses >= params_.descentPatience) break;  // a local minimum (as far as sampling tells)
      continue;
    }
    misses = 0;
    record(false);
    ++steps;
  }
  return steps;
}

// Posture correction (paper 3.4): stochastic descent on the discomfort of `mode`, evaluated
// with the contact set `evaluateWith` (the set after the coming release, for a weight
// shift) while s.contacts are held; optionally also bringing a limb root within reach.
bool Search::correctPosture(State& s, Mode mode, const Contacts& evaluateWith, int steps, double targetDiscomfort,
                            double potentialCeiling, int reachEffector, const glm::dvec3& reachTarget,
                            bool recordSteps) {
  const double reach = reachEffector >= 0 ? 0.9 * character_.limbLength(reachEffector) : 0.0;
  Contacts placed = evaluateWith;  // the limb on its target, for the room-to-place term
  if (reachEffector >= 0) placed.grasp[std::size_t(reachEffector)] = 0;
  // `rejectFrom`: the caller drops values at or above it; the factors below are all at
  // least 1, so a value known to reach it is returned as it stands (the same verdict).
  auto objective = [&](const Config& q, const Pose& pose, double rejectFrom) {
    if (kin_.potential(pose) > potentialCeiling) return kInfinity;
    double value = kin_.discomfort(mode, pose, evaluateWith, std::nextafter(rejectFrom, -kInfinity));
    if (reachEffector >= 0 && value < rejectFrom) {
      // Bring the limb's root within reach of the target, with room to place the limb there.
      const double d = glm::length(pose[character_.limbRootJoint(reachEffector)] - reachTarget);
      value *= 1.0 + std::pow(std::max(0.0, d - reach) / 0.05, 2.0);
      if (value >= rejectFrom) return value;
      Config atTarget = q;
      if (character_.reach(atTarget, reachEffector, reachTarget)) {
        Pose placedPose;
        character_.forwardKinematics(atTarget, placedPose);
        const double room = kin_.limbClearance(placedPose, placed, reachEffector, 0.1);
        value *= 1.0 + std::pow(std::max(0.0, 0.03 - room) / 0.03, 2.0);
      } else {
        value *= 2.0;
      }
    }
    return value;
  };
  double value = objective(s.q, s.pose, kInfinity);
  int misses = 0;
  for (int i = 0; i < steps && value > targetDiscomfort && !outOfTime(); ++i) {
    if (!descentStep(s, objective, value, params_.postureSamples, 1e-4, reachEffector, reachTarget)) {
      if (++misses >= params_.descentPatience) break;
      continue;
    }
    misses = 0;
    if (recordSteps) path_.push_back(PathNode{s.q, s.pose, s.contacts, s.mode, false});
  }
  return value <= params_.postureAcceptable;
}

// Leaving and touching a hold are one frame each (no contact-free frame may lie within a
// radius of the surface): of the points just off the surface, the one the limb reaches from
// `from` with the least joint motion — lifting a straight leg straight up would swing the knee
// by 10 cm, lifting the heel back a little moves it hardly at all.
glm::dvec3 Search::offHold(int effector, const glm::dvec3& on, const glm::dvec3& normal, const Config& from,
                           const Pose& fromPose, const Contacts* freeOf) const {
  const int link = character_.skeleton().effectors[std::size_t(effector)].link;
  const double clearance = character_.skeleton().links[std::size_t(link)].radius + 0.012;
  glm::dvec3 side = fromPose[character_.limbRootJoint(effector)] - on;
  side -= glm::dot(side, normal) * normal;
  side = glm::length(side) > 1e-9 ? glm::normalize(side) : glm::dvec3(0.0);
  glm::dvec3 best = on + clearance * normal;
  double bestMotion = kInfinity;
  bool bestClear = false;
  for (double angle : {0.0, 0.4, -0.4, 0.8, -0.8, 1.1, -1.1}) {
    const glm::dvec3 point = on + (clearance / std::cos(angle)) * (std::cos(angle) * normal + std::sin(angle) * side);
    Config q = from;
    if (!character_.reach(q, effector, point)) continue;
    Pose pose;
    character_.forwardKinematics(q, pose);
    const double motion = maxJointDisplacement(fromPose, pose);
    const bool clear = freeOf && kin_.limbCollisionFree(pose, *freeOf, effector);
    if ((clear && !bestClear) || (clear == bestClear && motion < bestMotion))
      bestMotion = motion, best = point, bestClear = clear;
  }
  return best;
}

// Moves one effector along a lifted arc to grasp `target` with the body still: lift off the
// old hold, travel, come down onto the new one (Figure 7c), leaving and arriving by offHold.
bool Search::transfer(State& s, int effector, int target, const Contacts& during, const Contacts& after) {
  const GraspPoint& goal = kin_.grasp(target);
  const glm::dvec3 start = kin_.effectorPosition(s.pose, effector);
  const bool wasHeld = s.contacts.holds(effector);
  const glm::dvec3 startNormal = wasHeld ? kin_.grasp(s.contacts.grasp[std::size_t(effector)]).n : kin_.up();
  const glm::dvec3 liftOff = wasHeld ? offHold(effector, start, startNormal, s.q, s.pose, &during) : start;
  Config atGoal = s.q;
  Pose atGoalPose = s.pose;
  if (character_.reach(atGoal, effector, goal.p)) character_.forwardKinematics(atGoal, atGoalPose);
  const glm::dvec3 approach = offHold(effector, goal.p, goal.n, atGoal, atGoalPose);
  glm::dvec3 bump = startNormal + goal.n;
  bump = glm::length(bump) > 1e-6 ? glm::normalize(bump) : kin_.up();

  for (double lift : {0.05, 0.15, 0.3, 0.5}) {
    std::vector<glm::dvec3> waypoints;
    if (wasHeld) waypoints.push_back(liftOff);
    const double span = glm::length(approach - liftOff) + 2 * lift;
    const int n = std::max(1, int(std::ceil(span / params_.transferStep)));
    for (int i = 1; i <= n; ++i) {
      const double t = double(i) / n;
      waypoints.push_back(glm::mix(liftOff, approach, t) + lift * std::sin(3.14159265358979 * t) * bump);
    }
    waypoints.push_back(goal.p);
    State trial = s;  // starts holding what s holds: the first waypoint lifts off
    std::vector<PathNode> nodes;
    bool ok = true;
    for (std::size_t i = 0; i < waypoints.size() && ok; ++i) {
      const bool last = i + 1 == waypoints.size();
      Config q = trial.q;
      if (!character_.reach(q, effector, waypoints[i])) {
        ++moveStats_.ikFail;
        ok = false;
        break;
      }
      Pose pose;
      character_.forwardKinematics(q, pose);
      const Contacts& held = last ? after : during;
      if (!kin_.limbCollisionFree(pose, held, effector)) {
        ++moveStats_.hit;
        ok = false;
        break;
      }
      if (!kin_.pathClear(trial.pose, trial.contacts, pose, held)) {
        ++moveStats_.tunnel;
        ok = false;
        break;
      }
      if (maxJointDisplacement(trial.pose, pose) > kMaxFrameMotion) {  // CONTRACT check 5
        ++moveStats_.jump;
        ok = false;
        break;
      }
      trial.q = q;
      trial.pose = pose;
      trial.contacts = held;
      nodes.push_back(PathNode{q, pose, held, s.mode, false});
    }
    if (!ok) continue;
    path_.insert(path_.end(), nodes.begin(), nodes.end());
    s.q = trial.q;
    s.pose = trial.pose;
    s.contacts = after;
    return true;
  }
  return false;
}

bool Search::liftOff(const PathNode& from, const Contacts& during, PathNode& lifted) const {
  lifted = from;
  lifted.contacts = during;
  lifted.fromRandomWalk = false;
  for (int e = 0; e < kEffectorCount; ++e) {
    if (!from.contacts.holds(e) || during.holds(e)) continue;
    const GraspPoint& held = kin_.grasp(from.contacts.grasp[std::size_t(e)]);
    if (!character_.reach(lifted.q, e, offHold(e, held.p, held.n, lifted.q, from.pose, &during))) return false;
  }
  character_.forwardKinematics(lifted.q, lifted.pose);
  return true;
}

bool Search::validLift(const PathNode& from, PathNode& lifted) const {
  return kin_.satisfy(lifted.q, lifted.contacts, lifted.pose) && kin_.collisionFree(lifted.pose, lifted.contacts) &&
         kin_.pathClear(from.pose, from.contacts, lifted.pose, lifted.contacts) &&
         maxJointDisplacement(from.pose, lifted.pose) <= kMaxFrameMotion;
}

bool Search::makeLiftRoom(const PathNode& from, const Contacts& during, std::vector<PathNode>& nodes,
                          PathNode& lifted) {
  constexpr int kTries = 24;
  // Back towards the lifting feet, horizontally: away from the face the leg is against.
  const glm::dvec3 up = kin_.up();
  glm::dvec3 back(0.0);
  for (int e = 0; e < kEffectorCount; ++e)
    if (from.contacts.holds(e) && !during.holds(e)) back += kin_.grasp(from.contacts.grasp[std::size_t(e)]).p - from.pose[0];
  back -= glm::dot(back, up) * up;
  back = glm::length(back) > 1e-9 ? glm::normalize(back) : glm::dvec3(0.0);
  const std::size_t mark = nodes.size();
  for (int i = 0; i < kTries && !outOfTime(); ++i) {
    const glm::dvec3 hint = from.pose[0] + (0.1 + 0.2 * double(i % 3)) * back;
    PathNode room = from;
    if (!moves_.sample(from.q, from.contacts, hint, 0.15, 0.3, room.q, room.pose)) continue;
    PathNode candidate;
    if (!liftOff(room, during, candidate) || !validLift(room, candidate)) continue;
    if (!moves_.connect(from, room.q, from.contacts, nodes)) {
      nodes.resize(mark);
      continue;
    }
    if (nodes.size() == mark) nodes.push_back(room);
    if (!validLift(nodes.back(), candidate)) {
      nodes.resize(mark);
      continue;
    }
    lifted = candidate;
    return true;
  }
  return false;
}

// A large change of posture into a new mode (kneeling down to crawl, reaching up onto a
// wall or a bar, standing up, pressing up over a wall's top): sample postures that hold the
// new contact set — half around the mode templates by joint noise, half in task space around
// `rootHint` (by default the pelvis moved as much as the holds move) — keep the most
// comfortable valid ones, and move there (connect) with the `during` holds kept and the
// moving limb free, touching down last. For a release (target -1) `during` is already the
// contact set after it.
bool Search::shiftPosture(State& s, int effector, int target, Mode to, const Contacts& during, const Contacts& after,
                          const glm::dvec3* rootHint, int samples, double spread) {
  if (samples <= 0) samples = params_.postureSynthesisSamples;
  static constexpr int kModeIndex[] = {0, 1, 2, 3, 0};
  Config bases[4];
  for (int m = 0; m < 4; ++m) bases[m] = character_.modePosture(m, s.q);
  glm::dvec3 hint = s.pose[0];
  if (rootHint) {
    hint = *rootHint;
  } else {
    if (after.count() > 0 && s.contacts.count() > 0) hint += kin_.meanHold(after) - kin_.meanHold(s.contacts);
  }
  std::uniform_int_distribution<int> anyTemplate(0, 3);
  NormalDraws noise(0.0, 0.5);
  struct Option {
    double discomfort;
    Config q;
  };
  std::vector<Option> options;
  // Enough valid postures to choose from end the sampling early (most shifts are easy).
  for (int i = 0; i < samples && options.size() < 64; ++i) {
    // Bases: the new mode's template, the posture now (its limbs already fit these holds),
    // any template.
    const Config& base = i % 4 < 2 ? bases[kModeIndex[int(to)]] : i % 4 == 2 ? s.q : bases[anyTemplate(random_)];
    Config q = base;
    Pose pose;
    if (i % 2 == 0) {
      for (int j = 0; j < character_.dof(); ++j)
        if (!character_.isRootTranslation(j)) q[j] += noise(random_);
      character_.clamp(q);
      if (!kin_.satisfy(q, after, pose) || !std::isfinite(kin_.potential(pose))) continue;
      if (!kin_.collisionFree(pose, after, kRoom)) continue;
    } else if (!moves_.sample(base, after, hint, spread, 0.5, q, pose)) {
      continue;
    }
    options.push_back({kin_.discomfort(to, pose, after), q});
  }
  std::sort(options.begin(), options.end(), [](const Option& a, const Option& b) { return a.discomfort < b.discomfort; });
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  if (trace)
    std::fprintf(stderr, "  shift e%d -> g%d: %zu postures, best discomfort %.2f (samples: %ld %ld %ld %ld)\n", effector,
                 target, options.size(), options.empty() ? 0.0 : options.front().discomfort, moves_.stats().unplaced,
                 moves_.stats().unreachable, moves_.stats().infeasible, moves_.stats().colliding);
  for (std::size_t o = 0; o < options.size() && o < 4 && !outOfTime(); ++o) {
    // A first posture of a new mode may be cramped (hands down in front of a squat before
    // kneeling): the mode's own regrasps and corrections straighten it out.
    if (options[o].discomfort > (to != s.mode ? params_.transitionAcceptable : params_.postureAcceptable)) break;
    // Hover just off the new hold, then touch down (a release has no hold to touch).
    Config hover = options[o].q;
    if (target >= 0) {
      const GraspPoint& hold = kin_.grasp(target);
      Pose landedPose;
      character_.forwardKinematics(options[o].q, landedPose);
      if (!character_.reach(hover, effector, offHold(effector, hold.p, hold.n, options[o].q, landedPose))) {
        if (trace) std::fprintf(stderr, "    option %zu: no hover\n", o);
        continue;
      }
    }
    std::vector<PathNode> nodes;
    PathNode previous{s.q, s.pose, s.contacts, s.mode, false};
    PathNode lifted;
    if (!liftOff(previous, during, lifted)) {
      if (trace) std::fprintf(stderr, "    option %zu: no lift-off\n", o);
      continue;
    }
    if (lifted.contacts != previous.contacts) {
      bool liftValid = validLift(previous, lifted);
      // A foot that cannot lift (the knee against the riser it stands below, the pelvis over
      // the edge) first backs the body away with every hold kept.
      if (!liftValid && target >= 0 && !isHand(effector) && makeLiftRoom(previous, during, nodes, lifted)) {
        previous = nodes.back();
        liftValid = true;
      }
      if (liftValid) {
        nodes.push_back(lifted);
        previous = lifted;
      } else if (target < 0 || isHand(effector)) {
        if (trace) std::fprintf(stderr, "    option %zu: lifted posture invalid\n", o);
        continue;
      }
      // A foot whose lift-off along its hold's normal is blocked (a shin beside a riser) leaves
      // by the connection itself: the whole body moves as the foot comes off.
    }
    if (!moves_.connect(previous, hover, during, nodes)) {
      if (trace) std::fprintf(stderr, "    option %zu: no connection\n", o);
      continue;
    }
    if (!nodes.empty()) previous = nodes.back();
    PathNode landed{options[o].q, {}, after, s.mode, false};
    if (!kin_.satisfy(landed.q, after, landed.pose) || !kin_.pathClear(previous.pose, during, landed.pose, after) ||
        maxJointDisplacement(previous.pose, landed.pose) > kMaxFrameMotion) {
      if (trace) std::fprintf(stderr, "    option %zu: no touchdown\n", o);
      continue;
    }
    nodes.push_back(landed);
    path_.insert(path_.end(), nodes.begin(), nodes.end());
    s.q = landed.q;
    s.pose = landed.pose;
    s.contacts = after;
    return true;
  }
  return false;
}

// Topping out (the climb -> walk edge's action, paper Figure 10): a short depth-first search
// over contact sets on the edge and the top. The feet let go of the wall (a press-up on the
// hands), a foot goes onto the top (a leg flung over it: a planar knee folds forwards only,
// so there is no high step with the knee against the wall), the hands move forward over the
// top as the body rolls over, the other foot follows, and once both feet stand on the top
// the hands let go. Every step is a posture shift; contact sets already tried are not tried
// again, and the search stops after a budget of steps.
bool Search::mantle(State& s, const Move& move) {
  const glm::dvec3 up = kin_.up();
  MantleSearch m;
  m.edge = fsm_.topEdge(s.contacts);
  if (m.edge < 0) return false;
  m.top = {m.edge};
  for (std::size_t i = 0; i < move.footholds.size() && i < 10; ++i) m.top.push_back(move.footholds[i]);
  for (std::size_t g = 0; g < env_.grasps.size(); ++g)  // where a free hand hangs next to the edge
    if (int(g) != m.edge && glm::length(env_.grasps[g].p - kin_.grasp(m.edge).p) < 0.45 &&
        std::find(m.top.begin(), m.top.end(), int(g)) == m.top.end())
      m.nearEdge.push_back(int(g));
  m.over = kin_.grasp(m.edge).p - s.pose[0];
  m.over -= glm::dot(m.over, up) * up;
  m.over = glm::normalize(m.over);
  return mantleStep(s, m, 0);
}

bool Search::mantleStep(State& s, MantleSearch& m, int depth) {
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  const glm::dvec3 up = kin_.up();
  auto onTop = [&](int g) { return g >= 0 && std::find(m.top.begin() + 1, m.top.end(), g) != m.top.end(); };
  auto beyond = [&](int g) { return glm::dot(kin_.grasp(g).p - kin_.grasp(m.edge).p, m.over); };
  // An edge that is a foothold of the top (a load point one stands on: a roof's first hold, a
  // rock's shoulder), not a rim: once the hand has left it, a foot may go where it pressed.
  const bool edgeFoothold = kin_.grasp(m.edge).type == GraspType::Load && standable(kin_.grasp(m.edge), params_.locomotion);
  auto onTopOrEdge = [&](int g) { return onTop(g) || (edgeFoothold && g == m.edge); };
  // Both feet on the top (one of them may be on such an edge): stand up.
  if (onTopOrEdge(s.contacts.grasp[kLeftFoot]) && onTopOrEdge(s.contacts.grasp[kRightFoot]) &&
      (onTop(s.contacts.grasp[kLeftFoot]) || onTop(s.contacts.grasp[kRightFoot]))) {
    Contacts feet = s.contacts;
    feet.grasp[kLeftHand] = feet.grasp[kRightHand] = -1;
    const glm::dvec3 hint = kin_.meanHold(feet) + 0.9 * up;
    State t = s;
    const std::size_t mark = path_.size();
    if (shiftPosture(t, -1, -1, Mode::Walk, feet, feet, &hint, 2 * params_.postureSynthesisSamples)) {
      s = t;
      return true;
    }
    path_.resize(mark);
    if (trace) std::fprintf(stderr, "  mantle: feet on the top, cannot stand up yet\n");
  }
  if (depth >= 10 || m.budget <= 0 || outOfTime()) return false;
  struct Step {
    int effector, target;  // target -1: the feet let go of the wall
  };
  std::vector<Step> steps;
  const bool feetOnWall = (s.contacts.holds(kLeftFoot) && !onTopOrEdge(s.contacts.grasp[kLeftFoot])) ||
                          (s.contacts.holds(kRightFoot) && !onTopOrEdge(s.contacts.grasp[kRightFoot]));
  // A hand onto the top: the two holds nearest the edge that are free.
  auto ontoTop = [&](int e) {
    for (std::size_t i = 1; i < m.top.size() && i <= 2; ++i)
      if (!s.contacts.holdsGrasp(m.top[i])) steps.push_back({e, m.top[i]});
  };
  if (feetOnWall) {
    // Both hands onto the edge or the top, then the feet let go.
    int low = -1;
    for (int e = kLeftHand; e <= kRightHand; ++e)
      if (s.contacts.grasp[std::size_t(e)] != m.edge && !onTop(s.contacts.grasp[std::size_t(e)])) low = e;
    if (low >= 0) {
      ontoTop(low);
      if (!s.contacts.holds(low))
        for (int g : m.nearEdge)
          if (!s.contacts.holdsGrasp(g)) steps.push_back({low, g});
    }
    // Hang, then reach over (from one hand on the edge for a moment when the other has
    // nowhere to go: the feet took the holds beside the edge).
    if (s.contacts.handCount() == 2 || s.contacts.grasp[kLeftHand] == m.edge || s.contacts.grasp[kRightHand] == m.edge)
      steps.push_back({-1, -1});
  } else {
    // A free foot onto the top behind the hands (nearest the edge first).
    double handsFrom = kInfinity;
    for (int e = kLeftHand; e <= kRightHand; ++e)
      if (s.contacts.holds(e)) handsFrom = std::min(handsFrom, beyond(s.contacts.grasp[std::size_t(e)]));
    for (int e = kLeftFoot; e <= kRightFoot; ++e) {
      if (s.contacts.holds(e)) continue;
      int placed = 0;
      for (std::size_t i = 1; i < m.top.size() && placed < 3; ++i)
        if (!s.contacts.holdsGrasp(m.top[i]) && beyond(m.top[i]) < handsFrom - 0.15) steps.push_back({e, m.top[i]}), ++placed;
      if (edgeFoothold && !s.contacts.holdsGrasp(m.edge) && handsFrom > 0.15) steps.push_back({e, m.edge}), ++placed;
    }
    for (int e = kLeftHand; e <= kRightHand; ++e) {
      const int held = s.contacts.grasp[std::size_t(e)];
      const int other = s.contacts.grasp[std::size_t(e == kLeftHand ? kRightHand : kLeftHand)];
      if (held < 0 && other >= 0) {  // hanging from one hand: the other onto the top
        ontoTop(e);
        continue;
      }
      if (held < 0 || other < 0) continue;
      // A hand still on the wall, or the hand behind, moves forward over the top.
      if (held != m.edge && !onTop(held)) {
        ontoTop(e);
        continue;
      }
      if (beyond(held) > beyond(other)) continue;
      int placed = 0;
      for (std::size_t i = 1; i < m.top.size() && placed < 2; ++i)
        if (!s.contacts.holdsGrasp(m.top[i]) && beyond(m.top[i]) > beyond(held) + 0.05) steps.push_back({e, m.top[i]}), ++placed;
    }
    // Last, over a sharp edge (a rim: a hybrid or pendent hold, not a load point), a foot on
    // the top steps on towards the hands while the other is still off it: it frees its hold
    // for the trailing foot, whose planar leg cannot reach past the leading one onto a top
    // whose holds lie in a row (a peaked roof's first holds from the eave). Not from a rounded
    // top's flank, where the extra tries let rocktop2d press up on one hand.
    const bool sharpEdge = kin_.grasp(m.edge).type != GraspType::Load;
    for (int e = kLeftFoot; e <= kRightFoot && sharpEdge; ++e) {
      const int held = s.contacts.grasp[std::size_t(e)];
      if (!onTop(held) || s.contacts.holds(e == kLeftFoot ? kRightFoot : kLeftFoot)) continue;
      int placed = 0;
      for (std::size_t i = 1; i < m.top.size() && placed < 2; ++i)
        if (!s.contacts.holdsGrasp(m.top[i]) && beyond(m.top[i]) > beyond(held) + 0.05 && beyond(m.top[i]) < handsFrom - 0.15)
          steps.push_back({e, m.top[i]}), ++placed;
    }
  }
  for (const Step& step : steps) {
    Contacts after = s.contacts, during = s.contacts;
    glm::dvec3 hint;
    if (step.effector < 0) {
      after.grasp[kLeftFoot] = after.grasp[kRightFoot] = -1;
      during = after;
      hint = kin_.grasp(m.edge).p - 0.3 * m.over + 0.15 * up;
    } else {
      after.grasp[std::size_t(step.effector)] = step.target;
      after.since[std::size_t(step.effector)] = ++order_;
      during.grasp[std::size_t(step.effector)] = -1;
      if (during.count() == 0) continue;  // never let go of the only hold
      // The body moves little while a limb changes hold: around where it is, hands shifting
      // it as they move, feet lifting it.
      hint = s.pose[0] + (isHand(step.effector) ? 0.5 * (kin_.meanHold(after) - kin_.meanHold(s.contacts)) : 0.15 * up);
    }
    if (std::find(m.tried.begin(), m.tried.end(), after.grasp) != m.tried.end()) continue;
    m.tried.push_back(after.grasp);
    if (--m.budget < 0) return false;
    State t = s;
    const std::size_t mark = path_.size();
    const bool shifted = shiftPosture(t, step.effector, step.target, Mode::Climb, during, after, &hint,
                                      2 * params_.postureSynthesisSamples);
    if (trace)
      std::fprintf(stderr, "  mantle depth %d: e%d -> g%d %s\n", depth, step.effector, step.target,
                   shifted ? "ok" : "failed");
    if (shifted && mantleStep(t, m, depth + 1)) {
      s = t;
      return true;
    }
    path_.resize(mark);
  }
  return false;
}

// Stepping off a drop (walk -> walk, docs/locomotion.md): a person standing on the rim crouches
// on that leg and reaches down beyond the face with the other foot until it hangs a short fall
// above the ground, then lets go: both feet leave (the rear foot lifted over the rim), the body
// falls under gravity at the frame rate, and the low foot lands on its hold.
bool Search::lowerOff(State& s, const Move& move) {
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  const glm::dvec3 up = kin_.up();
  auto horizontal = [&](glm::dvec3 d) { return d - glm::dot(d, up) * up; };
  const glm::dvec3 rim = kin_.grasp(move.target).p;
  const glm::dvec3 over = glm::normalize(horizontal(kin_.grasp(move.footholds.front()).p - rim));
  const int stance = s.contacts.grasp[kLeftFoot] == move.target ? kLeftFoot : kRightFoot;
  const int swing = stance == kLeftFoot ? kRightFoot : kLeftFoot;
  Contacts onRim = s.contacts;
  onRim.grasp[std::size_t(swing)] = -1;
  int failures[4] = {};  // why tries failed (trace)
  const PostureMoves::Stats before = moves_.stats();
  for (std::size_t i = 0; i < move.footholds.size() && i < 3; ++i) {
    const GraspPoint& landing = kin_.grasp(move.footholds[i]);
    // The shortest fall first: the swing foot as low as the crouch on the rim lets it go, up to
    // longestDrop; a fall longer than the frame rate keeps within the continuity bound raises
    // the motion's frame rate (fallRate).
    for (int tenths = 1; tenths <= int(std::lround(10 * params_.locomotion.longestDrop)); ++tenths) {
      const double fps = fallRate(0.1 * tenths);
      if (fps <= 0) break;
      // Falls beyond the old 0.4 m land on a frame (the foot a frame before touching would be
      // closer to the ground than its link's radius).
      double fall = 0.1 * tenths;
      if (tenths > 4) fall = 0.5 * kGravity * std::pow(std::floor(std::sqrt(2.0 * fall / kGravity) * fps) / fps, 2.0);
      const glm::dvec3 hang = landing.p + fall * up;
      auto reachDown = [&](Config& q) { return character_.reach(q, swing, hang); };
      // Where the pelvis can be: a deep crouch's hip-to-foot distance from the rim (the knee's
      // fold limits it to about a third of the leg) and within the other leg's reach of the
      // hanging foot: the upper crossing of those two circles in the plane of the drop.
      const double leg = character_.limbLength(swing), crouch = 0.36 * leg, stretch = 0.93 * leg;
      const glm::dvec2 toHang(glm::dot(hang - rim, over), glm::dot(hang - rim, up));
      const double apart = glm::length(toHang);
      if (apart > crouch + stretch || apart < stretch - crouch) continue;
      const double along = (crouch * crouch - stretch * stretch + apart * apart) / (2 * apart);
      const double aside = std::sqrt(std::max(0.0, crouch * crouch - along * along));
      const glm::dvec2 axis = toHang / apart, normal(-axis.y, axis.x);
      glm::dvec2 seat = along * axis + aside * normal;
      if ((along * axis - aside * normal).y > seat.y) seat = along * axis - aside * normal;
      const glm::dvec3 hint = rim + seat.x * over + seat.y * up;
      for (int k = 0; k < 40 && !outOfTime(); ++k) {
        PathNode low{s.q, s.pose, onRim, Mode::Walk, false};
        if (!moves_.sample(s.q, onRim, hint, 0.25, 0.6, low.q, low.pose, reachDown)) {
          ++failures[0];
          continue;
        }
        PathNode previous{s.q, s.pose, s.contacts, s.mode, false}, lifted;
        if (!liftOff(previous, onRim, lifted) || !validLift(previous, lifted)) {
          ++failures[1];
          continue;
        }
        std::vector<PathNode> nodes{lifted};
        // Over a rounded lip (the fall line farther out) the foot goes straight over it: the lip
        // curves down away from the feet, and a crouch on its sloping rim cannot lift a foot
        // a hand's breadth straight up.
        // A rear foot lower than the rim (behind a crest) still lifts straight up first: going
        // straight for the lip, it would scrape up the slope between.
        const bool rearBelow = glm::dot(rim - kin_.grasp(s.contacts.grasp[std::size_t(swing)]).p, up) > 0.05;
        if (!carryFeet(lifted, low.q, onRim, rim + (0.15 + (move.fallLine - 0.1)) * over + 0.1 * up, nodes,
                       move.fallLine <= 0.1 || rearBelow)) {
          ++failures[2];
          continue;
        }
        // The rear foot comes up off the rim and over its edge; over a rounded lip it then goes
        // on down along it, 8 cm off it, out to the fall line.
        std::vector<glm::dvec3> overRim{rim + 0.12 * over + 0.08 * up};
        for (const glm::dvec2& met : move.lip) overRim.push_back(rim + (met.x + 0.05) * over + (0.08 - met.y) * up);
        if (!dropFrom(nodes, stance, swing, move.footholds[i], overRim, fps)) {
          ++failures[3];
          continue;
        }
        if (trace) std::fprintf(stderr, "  lower-off: dropped %.2f m onto g%d\n", fall, move.footholds[i]);
        path_.insert(path_.end(), nodes.begin(), nodes.end());
        if (fps != frameRate_ && trace) std::fprintf(stderr, "  lower-off: motion at %.0f fps for the fall\n", fps);
        frameRate_ = fps;
        s.q = nodes.back().q;
        s.pose = nodes.back().pose;
        s.contacts = nodes.back().contacts;
        s.mode = Mode::Walk;
        return true;
      }
    }
  }
  if (trace)
    std::fprintf(stderr, "  lower-off: no way down (no crouch %d [unplaced %ld, unreachable %ld, colliding %ld], no lift-off %d, "
                 "foot not carried %d, fall %d)\n", failures[0], moves_.stats().unplaced - before.unplaced,
                 moves_.stats().unreachable - before.unreachable, moves_.stats().colliding - before.colliding, failures[1],
                 failures[2], failures[3]);
  return false;
}

// Scrambling down (docs/locomotion.md, "Down a slope too steep to walk"): at the brink of a
// slab too steep to walk down, the feet go down onto the slope first in a crouch, the hands go
// behind onto the brink, overhead, the body lying back over the feet, and the crab goes on down
// limb by limb, feet first, until both feet stand on the ground below. Each step moves one limb
// by posture synthesis (the body shifts as the limb goes); contact sets tried are not tried again.
bool Search::scrambleDown(State& s, const Move& move) {
  ScrambleDownSearch d;
  d.slope = move.footholds;
  d.hands = move.handholds;
  d.hands.insert(d.hands.end(), move.footholds.begin(), move.footholds.end());
  return scrambleDownStep(s, d, 0, 0);
}

bool Search::scrambleDownStep(State& s, ScrambleDownSearch& d, int depth, int gait) {
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  const glm::dvec3 up = kin_.up();
  auto on = [&](const std::vector<int>& holds, int g) { return std::find(holds.begin(), holds.end(), g) != holds.end(); };
  auto height = [&](int g) { return glm::dot(kin_.grasp(g).p, up); };
  auto held = [&](int e) { return s.contacts.grasp[std::size_t(e)]; };
  const LocomotionParams& lp = params_.locomotion;
  // Down: both feet on standable ground at the slope's foot (the crawl's stand-up follows).
  if (s.contacts.handCount() == 2 && s.contacts.footCount() == 2 && standable(kin_.grasp(held(kLeftFoot)), lp) &&
      standable(kin_.grasp(held(kRightFoot)), lp) && !on(d.hands, held(kLeftFoot)) && !on(d.hands, held(kRightFoot)))
    return true;
  const bool seated = s.contacts.handCount() == 2 && s.contacts.footCount() == 2 &&
                      std::min(height(held(kLeftHand)), height(held(kRightHand))) >
                          std::max(height(held(kLeftFoot)), height(held(kRightFoot))) + 0.1;
  // A leg's end: seated after a cycle of the gait (the crab shown able to go on from here).
  if (seated && gait >= kCrabLegMoves) return true;
  if (depth >= 30 || (seated ? d.gaitBudget : d.entryBudget) <= 0 || outOfTime()) return false;
  struct Step {
    int effector, target;
  };
  std::vector<Step> steps;
  // Both feet on the slope's holds: the hands go behind, lying back (below).
  const bool feetDown = s.contacts.footCount() == 2 && on(d.slope, held(kLeftFoot)) && on(d.slope, held(kRightFoot));
  if (!seated) {
    // Into the crab lying back (the grid of docs/locomotion.md, session 10): the feet first,
    // hands free, down onto the slope (the front foot, nearer the goal, then the rear one past
    // it), then the hands behind, overhead, onto the brink's holds or those the feet left.
    // Sitting up with the hands behind first (the arms reaching back and down) leads into
    // postures the crab's gait cannot leave: its shoulders at their extension limit, and with
    // a hand held no way over to the lying-back ones (the shoulder would pass behind the back).
    auto onto = [&](int e, const std::vector<int>& holds, int count) {
      int placed = 0;
      for (std::size_t i = 0; i < holds.size() && placed < count; ++i)
        if (!s.contacts.holdsGrasp(holds[i]) && holds[i] != held(e)) steps.push_back({e, holds[i]}), ++placed;
    };
    const bool leftFront = s.contacts.holds(kLeftFoot) && s.contacts.holds(kRightFoot) &&
                           fsm_.graspPotential(held(kLeftFoot)) < fsm_.graspPotential(held(kRightFoot));
    const int front = leftFront ? kLeftFoot : kRightFoot, rear = leftFront ? kRightFoot : kLeftFoot;
    if (!feetDown) {
      if (!on(d.slope, held(front))) onto(front, d.slope, 3);
      if (on(d.slope, held(front))) {
        // The rear foot past the front one (further down), or beside it.
        std::vector<int> below;
        for (int g : d.slope)
          if (height(g) < height(held(front)) + 0.05) below.push_back(g);
        onto(rear, below, 3);
      }
    } else {
      // With both hands free only one goes first: a planar figure's arms are alike and in one
      // plane, so the other's tries would be the same tries.
      for (int e = kLeftHand; e <= kRightHand; ++e)
        if (!s.contacts.holds(e) && (e == kLeftHand || s.contacts.holds(kLeftHand))) onto(e, d.hands, 3);
      if (s.contacts.handCount() == 0) {
        // Not yet far enough down to lie back: the higher foot on past the lower one.
        const int higher = height(held(kLeftFoot)) > height(held(kRightFoot)) ? kLeftFoot : kRightFoot;
        const int lower = higher == kLeftFoot ? kRightFoot : kLeftFoot;
        std::vector<int> below;
        for (int g : d.slope)
          if (height(g) < height(held(lower)) - 0.05) below.push_back(g);
        onto(higher, below, 2);
      }
    }
  } else {
    // The crab's gait, limbs leapfrogging down the slope: the rear (higher) foot onto a hold
    // below and ahead of the front one, the rear hand onto one below the other hand and still
    // above the feet; nearest first, two of each.
    const int rearFoot = height(held(kLeftFoot)) > height(held(kRightFoot)) ? kLeftFoot : kRightFoot;
    const int frontFoot = rearFoot == kLeftFoot ? kRightFoot : kLeftFoot;
    const int rearHand = height(held(kLeftHand)) > height(held(kRightHand)) ? kLeftHand : kRightHand;
    const int frontHand = rearHand == kLeftHand ? kRightHand : kLeftHand;
    const double feetTop = height(held(rearFoot));
    // The way the crab goes: from its hands to its feet, horizontally.
    glm::dvec3 heading = 0.5 * (kin_.grasp(held(kLeftFoot)).p + kin_.grasp(held(kRightFoot)).p) -
                         0.5 * (kin_.grasp(held(kLeftHand)).p + kin_.grasp(held(kRightHand)).p);
    heading -= glm::dot(heading, up) * up;
    const double headingLength = glm::length(heading);
    std::vector<std::pair<double, int>> feet, hands;
    for (std::size_t g = 0; g < env_.grasps.size(); ++g) {
      const GraspPoint& hold = env_.grasps[g];
      if (s.contacts.holdsGrasp(int(g)) || !canUse(Mode::Crawl, kLeftFoot, hold, lp)) continue;
      const glm::dvec3 fromFront = hold.p - kin_.grasp(held(frontFoot)).p;
      const double below = -glm::dot(fromFront, up);
      const double potential = fsm_.graspPotential(int(g));
      // Down the slope, or at its foot onto the level ground beside the front foot (the
      // last step off it); nearest the front foot first. On down means nearer the goal, or
      // on ahead the way the crab goes: at a slope's foot the holds' potentials (read off the
      // body's field a little out from each hold) can rise where the slope meets the ground,
      // and the gait stopped a step short of it.
      const bool ground = standable(hold, lp) && below > -0.05;
      const bool onward = potential < fsm_.graspPotential(held(frontFoot)) ||
                          (headingLength > 0.05 && glm::dot(fromFront, heading) > 0.0);
      if ((below > 0.05 || ground) && below < 0.8 && onward)
        feet.push_back({glm::length(fromFront), int(g)});
      const double handBelow = height(held(frontHand)) - glm::dot(hold.p, up);
      if (handBelow > 0.05 && glm::dot(hold.p, up) > feetTop + 0.1 && potential < fsm_.graspPotential(held(frontHand)))
        hands.push_back({handBelow, int(g)});
    }
    std::sort(feet.begin(), feet.end());
    std::sort(hands.begin(), hands.end());
    for (std::size_t i = 0; i < feet.size() && i < 2; ++i) steps.push_back({rearFoot, feet[i].second});
    // Both hands may share a hold: a section's point stands for the whole edge across the
    // body, the hands side by side on it (the crab's postures are three times as many so).
    if (held(rearHand) != held(frontHand)) steps.push_back({rearHand, held(frontHand)});
    for (std::size_t i = 0; i < hands.size() && i < 2; ++i) steps.push_back({rearHand, hands[i].second});
  }
  for (const Step& step : steps) {
    Contacts after = s.contacts, during = s.contacts;
    after.grasp[std::size_t(step.effector)] = step.target;
    after.since[std::size_t(step.effector)] = ++order_;
    during.grasp[std::size_t(step.effector)] = -1;
    if (during.count() == 0) continue;  // never let go of the only hold
    if (std::find(d.tried.begin(), d.tried.end(), after.grasp) != d.tried.end()) continue;
    d.tried.push_back(after.grasp);
    if (--(seated ? d.gaitBudget : d.entryBudget) < 0) return false;
    // The body moves about half as far as the holds' mean, as the limb goes, and stays near:
    // the crab's postures lie in a narrow band over the slope.
    const glm::dvec3 hint = s.pose[0] + 0.5 * (kin_.meanHold(after) - kin_.meanHold(s.contacts));
    // Feet alone on the slope's holds: a crouch on the way into the crab, judged as one.
    const Mode to = after.handCount() == 0 ? Mode::Crawl : classify(after, env_.grasps);
    State t = s;
    const std::size_t mark = path_.size();
    // Any limb that cannot lift off first gets room: the body moves, every hold kept, until it
    // can (makeLiftRoom, as for a foot under a riser). A crab's hand behind is often at full
    // stretch; a foot of the crouch at the brink has the knee folded to its limit (the descent
    // lowers the pelvis towards the slope); the seated crab's rear foot has the body come down
    // over it after the hands (steepdown2d seed 1: "no lift-off" for every posture found). The
    // entry's hands are free: nothing to lift.
    {
      PathNode from{t.q, t.pose, t.contacts, t.mode, false}, lifted;
      std::vector<PathNode> room;
      if ((!liftOff(from, during, lifted) || !validLift(from, lifted)) && makeLiftRoom(from, during, room, lifted)) {
        path_.insert(path_.end(), room.begin(), room.end());
        t.q = room.back().q;
        t.pose = room.back().pose;
      }
    }
    const glm::dvec3 near = t.pose[0] + 0.5 * (kin_.meanHold(after) - kin_.meanHold(s.contacts));
    // A hand going behind from the crouch: lying back, the pelvis over the feet (a little above
    // their mean, the grid's lying-back crab), not sat back behind them.
    glm::dvec3 overFeet(0.0);
    for (int e = kLeftFoot; e <= kRightFoot; ++e) overFeet += 0.5 * kin_.grasp(held(e)).p;
    overFeet += kLyingBackPelvis * up;
    const bool lyingBack = !seated && feetDown && isHand(step.effector);
    const bool shifted =
        shiftPosture(t, step.effector, step.target, to, during, after, seated ? &near : lyingBack ? &overFeet : &hint,
                     2 * params_.postureSynthesisSamples, seated || lyingBack ? 0.2 : 0.8);
    if (trace)
      std::fprintf(stderr, "  scramble-down depth %d: e%d -> g%d %s (holds %d %d %d %d, pelvis %.2f %.2f)\n", depth,
                   step.effector, step.target, shifted ? "ok" : "failed", s.contacts.grasp[0], s.contacts.grasp[1],
                   s.contacts.grasp[2], s.contacts.grasp[3], s.pose[0].x, s.pose[0].y);
    t.mode = to;
    if (shifted && scrambleDownStep(t, d, depth + 1, seated ? gait + 1 : 0)) {
      s = t;
      return true;
    }
    path_.resize(mark);
  }
  return false;
}

double Search::fallRate(double height) const {
  const double fps = clamber::fallRate(height, params_.fps, frameRate_);
  if (fps == frameRate_ || fps == 0.0) return fps;
  // A fall already in the path was framed at the old rate: no second rate.
  for (const PathNode& node : path_)
    if (node.mode == Mode::Free) return 0.0;
  return fps;
}

bool Search::dropFrom(std::vector<PathNode>& nodes, int rear, int low, int landing,
                      const std::vector<glm::dvec3>& overRim, double fps) {
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  const glm::dvec3 up = kin_.up();
  const GraspPoint& land = kin_.grasp(landing);
  const PathNode release = nodes.back();
  const glm::dvec3 lowStart = kin_.effectorPosition(release.pose, low);
  const double height = glm::dot(lowStart - land.p, up);
  // The free fall, sampled at `fps` (these frames are kept as they are: the fall's timing is
  // physical, and a fall of up to longestFall(fps) keeps every joint within 0.10 m a frame).
  const double dt = 1.0 / fps;
  const glm::dvec3 rearStart = kin_.effectorPosition(release.pose, rear);
  glm::dvec3 overDir = overRim.back() - rearStart;
  overDir -= glm::dot(overDir, up) * up;
  overDir = glm::length(overDir) > 1e-9 ? glm::normalize(overDir) : glm::dvec3(0.0);
  PathNode previous = release;
  std::size_t overPoint = 0;  // the next of overRim; overRim.size() once over the rim
  const Contacts none;
  for (int k = 1; k < 200; ++k) {
    const double fallen = fallenAfter(k * dt);
    PathNode node = previous;
    node.q = release.q;
    const bool touch = fallen >= height - 1e-6;  // a fall aligned to land on a frame lands on it
    const glm::dvec3 lowNow = touch ? land.p : lowStart - fallen * up;
    character_.anchorAt(node.q, low, lowNow);
    // The rear foot comes up off the rim and over its edge, then hangs beside the low foot; it
    // moves towards each aim by at most 9 cm a frame at the scene's rate (2.7 m/s at 30 fps; 9 cm
    // in the first frame, off the rim).
    const glm::dvec3 rearNow = kin_.effectorPosition(previous.pose, rear);
    if (overPoint < overRim.size() && glm::length(rearNow - overRim[overPoint]) < 0.02) ++overPoint;
    const glm::dvec3 aim = overPoint == overRim.size() ? lowNow + 0.15 * up - 0.1 * overDir : overRim[overPoint];
    glm::dvec3 towards = aim - rearNow;
    const double rearStep = k == 1 ? 0.09 : 0.09 * params_.fps / fps;
    if (glm::length(towards) > rearStep) towards *= rearStep / glm::length(towards);
    if (!character_.reach(node.q, rear, rearNow + towards))
      for (int c : character_.limbCoordinates(rear)) node.q[c] = previous.q[c];  // the leg as it was
    node.contacts = none;
    if (touch) node.contacts.grasp[std::size_t(low)] = landing;
    node.mode = touch ? Mode::Walk : Mode::Free;
    node.fromRandomWalk = false;
    character_.forwardKinematics(node.q, node.pose);
    const char* why = !character_.withinLimits(node.q)                                           ? "limits"
                      : !kin_.collisionFree(node.pose, node.contacts)                              ? "hit"
                      : !kin_.pathClear(previous.pose, previous.contacts, node.pose, node.contacts) ? "tunnel"
                      : maxJointDisplacement(previous.pose, node.pose) > kMaxFallFrameMotion       ? "jump"
                                                                                                   : nullptr;
    if (why) {
      if (trace)
        std::fprintf(stderr, "    drop: frame %d of a %.2f m fall invalid (%s), pelvis (%.2f,%.2f) rear (%.2f,%.2f) low (%.2f,%.2f)\n", k,
                     height, why, node.pose[0].x, node.pose[0].y, kin_.effectorPosition(node.pose, rear).x,
                     kin_.effectorPosition(node.pose, rear).y, lowNow.x, lowNow.y);
      return false;
    }
    nodes.push_back(node);
    previous = node;
    if (touch) return true;
  }
  return false;
}

bool Search::carryFeet(const PathNode& from, const Config& to, const Contacts& during, const glm::dvec3& via,
                       std::vector<PathNode>& nodes, bool rise) {
  Pose toPose;
  character_.forwardKinematics(to, toPose);
  // Each free foot's way: straight up off its hold (by a hand's breadth, clear of the top),
  // to `via`, to where `to` puts it; walked at an even pace along its length.
  constexpr double kRise = 0.15;
  std::vector<glm::dvec3> way[kEffectorCount];
  double length[kEffectorCount] = {};
  double travel = maxJointDisplacement(from.pose, toPose);
  const glm::dvec3 up = kin_.up();
  for (int e = kLeftFoot; e <= kRightFoot; ++e) {
    const glm::dvec3 start = kin_.effectorPosition(from.pose, e);
    way[e] = {start, start + kRise * up, via, kin_.effectorPosition(toPose, e)};
    if (!rise) way[e].erase(way[e].begin() + 1);
    for (std::size_t i = 1; i < way[e].size(); ++i) length[e] += glm::length(way[e][i] - way[e][i - 1]);
    travel = std::max(travel, length[e]);
  }
  auto along = [&](int e, double t) {
    double d = t * length[e];
    for (std::size_t i = 1; i < way[e].size(); ++i) {
      const double piece = glm::length(way[e][i] - way[e][i - 1]);
      if (d <= piece || i + 1 == way[e].size()) return glm::mix(way[e][i - 1], way[e][i], piece > 0 ? std::min(1.0, d / piece) : 1.0);
      d -= piece;
    }
    return way[e].back();
  };
  const int steps = std::max(1, int(std::ceil(travel / params_.transferStep)));
  PathNode previous = from;
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  for (int k = 1; k <= steps; ++k) {
    const double t = double(k) / steps;
    PathNode node = previous;
    // The body follows late (t squared): the feet are over the edge before it moves far.
    for (int j = 0; j < character_.dof(); ++j) {
      const double w = character_.isRootTranslation(j) ? t * t : t;
      node.q[j] = (1 - w) * from.q[j] + w * to[j];
    }
    node.contacts = during;
    node.fromRandomWalk = false;
    // The held limbs first (satisfy places the body on its anchor hold), then the free feet.
    bool ok = kin_.satisfy(node.q, during, node.pose);
    // A foot out of reach of its way keeps the interpolated leg (the checks below judge it).
    for (int e = kLeftFoot; e <= kRightFoot && ok; ++e)
      if (!during.holds(e)) character_.reach(node.q, e, along(e, t));
    character_.forwardKinematics(node.q, node.pose);
    const char* why = !ok || !character_.withinLimits(node.q)                                 ? "ik"
                      : !kin_.collisionFree(node.pose, during)                               ? "hit"
                      : !kin_.pathClear(previous.pose, previous.contacts, node.pose, during) ? "tunnel"
                      : maxJointDisplacement(previous.pose, node.pose) > kMaxFrameMotion     ? "jump"
                                                                                             : nullptr;
    if (why) {
      if (trace)
        std::fprintf(stderr, "      carry: %s at step %d/%d, pelvis (%.2f,%.2f) feet (%.2f,%.2f) (%.2f,%.2f)\n", why, k,
                     steps, node.pose[0].x, node.pose[0].y, kin_.effectorPosition(node.pose, 0).x,
                     kin_.effectorPosition(node.pose, 0).y, kin_.effectorPosition(node.pose, 1).x,
                     kin_.effectorPosition(node.pose, 1).y);
      return false;
    }
    nodes.push_back(node);
    previous = node;
  }
  return true;
}

bool Search::highStep(const Contacts& contacts, const Move& move) const {
  const double limit = params_.locomotion.highStep;
  if (move.target < 0 || isHand(move.effector)) return false;
  const glm::dvec3 up = kin_.up();
  for (int e = kLeftFoot; e <= kRightFoot; ++e) {  // from the stance foot or from the swinging foot's old hold
    if (!contacts.holds(e)) continue;
    const glm::dvec3 held = kin_.grasp(contacts.grasp[std::size_t(e)]).p;
    if (std::abs(glm::dot(kin_.grasp(move.target).p - held, up)) > limit) return true;
    // A stride over a gap is made the same way (the body moves over the stance foot).
    if (e != move.effector && fsm_.acrossGap(held, kin_.grasp(move.target).p)) return true;
  }
  return false;
}

// One FSM edge: release and/or acquire, with the posture corrections around it.
bool Search::tryMove(const Move& move) {
  const std::size_t rollback = path_.size();
  State s = state_;
  const Contacts after = fsm_.apply(s.contacts, move, ++order_);
  const Mode to = move.resultMode;
  const double ceiling = kin_.potential(s.pose) + params_.posturePotentialSlack;
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  auto fail = [&]() {
    if (trace) {
      const glm::dvec3 t = move.target >= 0 ? kin_.grasp(move.target).p : glm::dvec3(0.0);
      std::fprintf(stderr, "move %s e%d/%x -> g%d (%.2f,%.2f) score %.2f FAILED [%ld %ld %ld] pelvis (%.2f,%.2f)\n",
                   modeName(state_.mode), move.effector, move.releaseMask, move.target, t.x, t.y, move.score, moveStats_.unreachable,
                   moveStats_.blocked, moveStats_.uncomfortable, s.pose[0].x, s.pose[0].y);
    }
    path_.resize(rollback);
    return false;
  };

  // Success: the corrections recorded nodes with the contacts they held; label the new mode.
  auto commit = [&](State& done) {
    for (std::size_t i = rollback; i < path_.size(); ++i)
      if (path_[i].contacts == done.contacts) path_[i].mode = to;
    if (state_.mode != to) ++report_.modeChanges;
    ++report_.graspChanges;
    ++moveStats_.done;
    if (trace)
      std::fprintf(stderr, "move %s e%d -> g%d score %.2f OK -> %s pelvis (%.2f,%.2f)\n", modeName(state_.mode),
                   move.effector, move.target, move.score, modeName(to), done.pose[0].x, done.pose[0].y);
    recentContacts_.push_back(signature(state_.contacts));
    if (recentContacts_.size() > 6) recentContacts_.erase(recentContacts_.begin());
    state_ = done;
    state_.mode = to;
    return true;
  };

  ++moveStats_.tried;
  if (move.mantle) {
    if (!mantle(s, move)) return fail();
    return commit(s);
  }
  if (move.lowerOff) {
    if (!lowerOff(s, move)) return fail();
    for (std::size_t i = rollback; i < path_.size(); ++i) path_[i].mode = classify(path_[i].contacts, env_.grasps);
    return commit(s);
  }
  if (move.scrambleDown) {
    if (!scrambleDown(s, move)) return fail();
    for (std::size_t i = rollback; i < path_.size(); ++i) path_[i].mode = classify(path_[i].contacts, env_.grasps);
    return commit(s);
  }
  if (move.isRelease()) {
    // Release into a new mode (standing up): straight into a posture of the new mode...
    if (shiftPosture(s, -1, -1, to, after, after)) {
      s.mode = to;
      correctPosture(s, to, s.contacts, params_.postureSteps, 1.05, ceiling + params_.transitionPotentialSlack, -1, {},
                     true);
      return commit(s);
    }
    // ...or shift weight first (discomfort judged on the contacts that remain), let go,
    // then settle into the new mode's posture.
    correctPosture(s, to, after, params_.prepareSteps, 1.2, ceiling, -1, {}, true);
    s.contacts = after;
    s.mode = to;
    if (!kin_.satisfy(s.q, s.contacts, s.pose) || !kin_.collisionFree(s.pose, s.contacts)) return fail();
    if (!correctPosture(s, to, s.contacts, params_.postureSteps, 1.05, ceiling, -1, {}, true)) {
      ++moveStats_.uncomfortable;
      return fail();
    }
  } else {
    Contacts during = s.contacts;
    during.grasp[std::size_t(move.effector)] = -1;
    if (during.count() == 0) return fail();  // never let go of the only hold
    // Prepare: weight onto the remaining holds and the limb root within reach.
    const glm::dvec3 target = kin_.grasp(move.target).p;
    // On holds (crawling, climbing, hanging) the body often has to move as a whole before a limb can
    // reach: when the local adjustment fails, look for a posture of the whole new contact set.
    // So does a walker's high step (a kerb, a stair, a block up to stepRise): the body rises
    // or lowers over the stance foot while the leg swings up or down.
    auto climbingFallback = [&]() {
      if (to == Mode::Walk && !highStep(s.contacts, move)) return false;
      path_.resize(rollback);
      s = state_;
      if (!shiftPosture(s, move.effector, move.target, to, during, after)) return false;
      s.mode = to;
      correctPosture(s, to, s.contacts, params_.postureSteps, 1.05, ceiling + params_.regraspPotentialSlack, -1, {},
                     true);
      return true;
    };
    // Before a change of mode the body already takes the new mode's posture, judged as if
    // leaning on the new hold (kneeling down to crawl); within a mode the weight moves onto
    // the holds that stay.
    const bool changing = to != s.mode;
    const double slack = changing ? params_.transitionPotentialSlack : params_.regraspPotentialSlack;
    if (changing && shiftPosture(s, move.effector, move.target, to, during, after)) {
      s.mode = to;
      if (!correctPosture(s, to, s.contacts, params_.postureSteps, 1.05, ceiling + slack, -1, {}, true)) {
        ++moveStats_.uncomfortable;
        return fail();
      }
      return commit(s);
    }
    correctPosture(s, to, changing ? after : during, changing ? params_.transitionPrepareSteps : params_.prepareSteps,
                   1.1, ceiling + slack, move.effector, target, true);
    const double reach = params_.locomotion.reachFraction * character_.limbLength(move.effector);
    if (glm::length(s.pose[character_.limbRootJoint(move.effector)] - target) > reach) {
      if (trace)
        std::fprintf(stderr, "  unreachable: limb root %.3f m from the target, reach %.3f m, discomfort %.2f\n",
                     glm::length(s.pose[character_.limbRootJoint(move.effector)] - target), reach,
                     kin_.discomfort(to, s.pose, after));
      ++moveStats_.unreachable;
      return climbingFallback() ? commit(s) : fail();
    }
    if (!transfer(s, move.effector, move.target, during, after)) {
      ++moveStats_.blocked;
      return climbingFallback() ? commit(s) : fail();
    }
    s.mode = to;
    if (!kin_.satisfy(s.q, s.contacts, s.pose)) return fail();
    if (!correctPosture(s, to, s.contacts, params_.postureSteps, 1.05, ceiling + slack, -1, {}, true)) {
      ++moveStats_.uncomfortable;
      return fail();
    }
  }
  return commit(s);
}

// Brownian motion (paper 3.3): each coordinate up, down or unchanged with probability 1/3,
// by up to its step bound; invalid steps are drawn again.
void Search::randomWalk() {
  ++report_.randomWalks;
  std::uniform_int_distribution<int> direction(-1, 1);
  std::uniform_real_distribution<double> magnitude(0.0, 1.0);
  for (int step = 0; step < params_.randomWalkSteps && !outOfTime(); ++step) {
    for (int attempt = 0; attempt < params_.randomWalkRetries; ++attempt) {
      Config q = state_.q;
      for (int j = 0; j < character_.dof(); ++j) {
        if (state_.contacts.count() > 0 && character_.isRootTranslation(j)) continue;
        q[j] += direction(random_) * magnitude(random_) * character_.stepBound(j);
      }
      character_.clamp(q);
      Pose pose;
      if (!kin_.satisfy(q, state_.contacts, pose)) continue;
      if (!std::isfinite(kin_.potential(pose))) continue;
      if (kin_.discomfort(state_.mode, pose, state_.contacts) > 2 * params_.postureAcceptable) continue;
      if (!kin_.collisionFree(pose, state_.contacts, kRoom)) continue;
      state_.q = q;
      state_.pose = pose;
      record(true);
      break;
    }
  }
}

// Backtracking (paper 3.3): restart from a uniformly chosen random-walk posture of the
// solution so far, then walk again. "So far" starts at the last change of mode: a mode
// change is a commitment of the FSM (kneeling before the tunnel, the top of the wall
// reached) that backtracking within the mode should not throw away. When backtracks in a
// row make no new best, the window opens one mode segment further back each time.
void Search::backtrack() {
  ++report_.backtracks;
  std::vector<std::size_t> segmentStarts{0};
  for (std::size_t i = 1; i < path_.size(); ++i)
    if (path_[i].mode != path_[i - 1].mode) segmentStarts.push_back(i);
  const std::size_t back = std::min<std::size_t>(std::size_t(backtrackWindow_), segmentStarts.size());
  const std::size_t floor = segmentStarts[segmentStarts.size() - back];
  std::vector<std::size_t> walked;
  for (std::size_t i = floor; i < path_.size(); ++i)
    if (path_[i].fromRandomWalk) walked.push_back(i);
  std::size_t restart = 0;
  if (walked.empty()) {
    restart = std::uniform_int_distribution<std::size_t>(floor, path_.size() - 1)(random_);
  } else {
    restart = walked[std::uniform_int_distribution<std::size_t>(0, walked.size() - 1)(random_)];
  }
  path_.resize(restart + 1);
  const PathNode& node = path_.back();
  state_ = State{node.q, node.pose, node.contacts, node.mode};
  recentContacts_.clear();  // no move to undo yet
  randomWalk();
}

// The start posture: pelvis at start.root, the start mode's limbs on the nearest usable
// holds (lowest discomfort), checked for collision.
void Search::startPosture() {
  const Scene& scene = env_.scene;
  state_.mode = scene.startMode;
  state_.q = character_.standingPose(scene.startRoot, scene.goalRoot - scene.startRoot);  // facing the goal
  character_.forwardKinematics(state_.q, state_.pose);
  std::vector<int> limbs;
  switch (scene.startMode) {
    case Mode::Walk: limbs = {kLeftFoot, kRightFoot}; break;
    case Mode::Swing: limbs = {kLeftHand, kRightHand}; break;
    default: limbs = {kLeftFoot, kRightFoot, kLeftHand, kRightHand}; break;
  }
  for (int e : limbs) {
    double best = kInfinity;
    Config bestQ = state_.q;
    int bestGrasp = -1;
    for (std::size_t g = 0; g < env_.grasps.size(); ++g) {
      if (state_.contacts.holdsGrasp(int(g)) || !canUse(scene.startMode, e, env_.grasps[g], params_.locomotion)) continue;
      if (!isHand(e) && !fsm_.footOnItsSide(state_.pose, e, env_.grasps[g].p)) continue;  // no crossed legs (3D)
      Config q = state_.q;
      if (!character_.reach(q, e, env_.grasps[g].p)) continue;
      Contacts c = state_.contacts;
      c.grasp[std::size_t(e)] = int(g);
      Pose pose;
      character_.forwardKinematics(q, pose);
      if (!kin_.limbCollisionFree(pose, c, e)) continue;  // the other limbs are placed next
      const double value = kin_.discomfort(scene.startMode, pose, c);
      if (value < best) {
        best = value;
        bestQ = q;
        bestGrasp = int(g);
      }
    }
    if (bestGrasp < 0) continue;
    state_.q = bestQ;
    state_.contacts.grasp[std::size_t(e)] = bestGrasp;
    state_.contacts.since[std::size_t(e)] = ++order_;
  }
  character_.forwardKinematics(state_.q, state_.pose);
  const bool supported = scene.startMode == Mode::Walk ? state_.contacts.footCount() > 0
                         : scene.startMode == Mode::Swing ? state_.contacts.handCount() > 0
                                                          : state_.contacts.count() >= 2;
  if (!supported && scene.startMode == Mode::Walk && env_.section) {
    int near = 0, footholds = 0;  // grasp points within 1 m of the ground under the root
    if (const std::optional<glm::dvec3> ground = groundBelow(*env_.section, scene.startRoot))
      for (const GraspPoint& g : env_.grasps)
        if (glm::length(g.p - *ground) <= 1.0) {
          ++near;
          footholds += canUse(Mode::Walk, kLeftFoot, g, params_.locomotion) ? 1 : 0;
        }
    throw InputError(scene.path, describeUnstandableStart(*env_.section, character_, scene.character,
                                                          scene.startRoot, scene.sceneFrame, near, footholds));
  }
  if (!supported)
    throw InputError(scene.path, std::string("start: unsupported: no hold within reach of start.root for mode ") +
                                     modeName(scene.startMode));
  if (!kin_.collisionFree(state_.pose, state_.contacts))
    throw InputError(scene.path, "start.root: the character collides with the environment at the start");
  if (classify(state_.contacts, env_.grasps) != scene.startMode && scene.startMode != Mode::Free)
    state_.mode = classify(state_.contacts, env_.grasps);
}

void Search::initialise() {
  if (std::getenv("CLAMBER_TRACE_GRASPS"))
    for (std::size_t g = 0; g < env_.grasps.size(); ++g)
      std::fprintf(stderr, "grasp g%zu %d (%.3f,%.3f,%.3f) n (%.2f,%.2f,%.2f)\n", g, int(env_.grasps[g].type), env_.grasps[g].p.x,
                   env_.grasps[g].p.y, env_.grasps[g].p.z, env_.grasps[g].n.x, env_.grasps[g].n.y, env_.grasps[g].n.z);
  startPosture();
  if (!std::isfinite(kin_.potential(state_.pose)))
    throw PlanningFailure("the goal cannot be reached from the start through free space (wavefront)");
  record(false);
  bestPotential_ = kin_.potential(state_.pose);
}

Search::Outcome Search::run(std::size_t backtrackBudget) {
  int stalls = 0;
  double localBest = bestPotential_;
  auto lastReport = Clock::now();
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  while (!outOfTime()) {
    const int descended = gradientDescent();
    if (trace)
      std::fprintf(stderr, "descent %d steps: P %.3f discomfort %.2f mode %s holds [%d %d %d %d] pelvis (%.2f,%.2f)\n",
                   descended, kin_.potential(state_.pose), kin_.discomfort(state_.mode, state_.pose, state_.contacts),
                   modeName(state_.mode), state_.contacts.grasp[0], state_.contacts.grasp[1], state_.contacts.grasp[2],
                   state_.contacts.grasp[3], state_.pose[0].x, state_.pose[0].y);
    if (goalReached()) break;
    bool moved = false;
    const std::vector<Move> moves = fsm_.candidates(state_.pose, state_.contacts, state_.mode);
    if (trace) {
      std::fprintf(stderr, "candidates:");
      for (const Move& m : moves) std::fprintf(stderr, " e%d>g%d(%.2f)", m.effector, m.target, m.score);
      std::fprintf(stderr, "\n");
    }
    int tried = 0;
    for (const Move& m : moves) {
      // No move back to a contact set of the last few moves (a foot put on a hold and let go
      // of again, round and round, now with one foot, now with the other).
      if (!m.mantle && !m.lowerOff && !m.scrambleDown && recentlyHeld(fsm_.apply(state_.contacts, m, 0))) continue;
      if (tried++ >= params_.movesPerRound || outOfTime()) break;
      if (tryMove(m)) {
        moved = true;
        break;
      }
    }
    if (!moved) randomWalk();
    const double p = kin_.potential(state_.pose);
    if (p < localBest - params_.progressEpsilon) {
      localBest = p;
      stalls = 0;
    } else if (++stalls >= params_.stallRoundsBeforeBacktrack) {
      if (report_.backtracks >= backtrackBudget) return Outcome::BacktracksSpent;
      // The window of backtracking widens while backtracks bring no new best.
      if (bestPotential_ < bestAtLastBacktrack_ - params_.progressEpsilon) {
        backtrackWindow_ = 1;
        fruitlessBacktracks_ = 0;
      } else if (++fruitlessBacktracks_ >= params_.backtracksBeforeWidening) {
        ++backtrackWindow_;
        fruitlessBacktracks_ = 0;
      }
      bestAtLastBacktrack_ = std::min(bestAtLastBacktrack_, bestPotential_);
      backtrack();
      stalls = 0;
      localBest = kin_.potential(state_.pose);
    }
    bestPotential_ = std::min(bestPotential_, p);
    if (progress_ && Clock::now() - lastReport > std::chrono::seconds(1)) {
      lastReport = Clock::now();
      std::ostringstream line;
      line.precision(3);
      line << "search: " << path_.size() << " postures, distance to goal " << p << " m (best " << bestPotential_
           << "), mode " << modeName(state_.mode) << ", " << report_.graspChanges << " grasp changes, "
           << report_.backtracks << " backtracks; moves " << moveStats_.done << "/" << moveStats_.tried
           << " (unreachable " << moveStats_.unreachable << ", blocked " << moveStats_.blocked << ", uncomfortable "
           << moveStats_.uncomfortable << "; transfer: ik " << moveStats_.ikFail << ", hit " << moveStats_.hit
           << ", tunnel " << moveStats_.tunnel << ", jump " << moveStats_.jump << "); descent samples: infeasible " << descentStats_.infeasible
           << ", worse " << descentStats_.worse << ", colliding " << descentStats_.colliding;
      progress_(line.str());
    }
  }
  if (!goalReached()) return Outcome::OutOfTime;
  // Settle into a final posture of the arrival mode.
  correctPosture(state_, state_.mode, state_.contacts, params_.postureSteps, 1.05,
                 kin_.potential(state_.pose) + 0.05, -1, {}, true);
  return Outcome::Solved;
}

// The random stream of attempt `attempt` (0: the user's seed itself, so a search that needs no
// restart is the one it always was): SplitMix64's finaliser over the seed and the attempt.
unsigned long long attemptSeed(unsigned long long seed, int attempt) {
  if (attempt == 0) return seed;
  unsigned long long z = seed + 0x9E3779B97F4A7C15ull * static_cast<unsigned long long>(attempt);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void buildMotion(const Path& frames, const ContactKinematics& kin, double fps, Motion& motion) {
  const CharacterModel& character = kin.character();
  motion.fps = fps;
  motion.skeleton = character.skeleton();
  motion.grasps = kin.environment().grasps;
  motion.frames.clear();
  for (const PathNode& node : frames) motion.frames.push_back(motionFrameOf(node, character.dof()));
}

}  // namespace

PlanResult planMotion(const Environment& environment, const CharacterModel& character, const PlannerParams& params,
                      unsigned long long seed, Clock::time_point searchEnd, Clock::time_point finishEnd,
                      const ProgressSink& progress) {
  // The humanoid: walking, or legs of walking, climbing and swinging chained (RoutePlanner.h).
  if (character.planningStrategy() == PlanningStrategy::GuideThenContacts)
    return planRoute(environment, character, params, seed, searchEnd, finishEnd, progress);
  const auto started = Clock::now();
  PlanResult result;
  // Restarts. How long a randomized search takes has a heavy tail: on a scene where most seeds
  // solve within a few backtracks, the odd seed wanders into a corner (a stance it cannot leave,
  // a mode it should not have entered) and spends the whole limit backtracking there. An
  // attempt that has used its backtracks starts afresh from the start posture on a new random
  // stream, and each attempt gets twice the backtracks of the one before, so a scene that needs
  // a long search still gets one (docs/planner.md).
  std::unique_ptr<Search> search, bestFailed;
  std::size_t backtracks = 0, randomWalks = 0, restarts = 0;
  std::size_t budget = std::size_t(std::max(1, params.restartAfterBacktracks));
  Search::Outcome outcome = Search::Outcome::OutOfTime;
  for (int attempt = 0;; ++attempt) {
    search = std::make_unique<Search>(environment, character, params, attemptSeed(seed, attempt), searchEnd, progress);
    search->initialise();
    outcome = search->run(budget);
    backtracks += search->report().backtracks;
    randomWalks += search->report().randomWalks;
    if (outcome != Search::Outcome::BacktracksSpent) break;
    if (!bestFailed || search->bestPotential() < bestFailed->bestPotential()) bestFailed = std::move(search);
    if (Clock::now() >= searchEnd) break;
    ++restarts;
    if (progress)
      progress("search: restart " + std::to_string(restarts) + " after " + std::to_string(budget) +
               " backtracks without reaching the goal, on a new random stream");
    budget = std::min<std::size_t>(budget * 2, std::size_t(1) << 40);
  }
  const bool solved = outcome == Search::Outcome::Solved;
  if (!solved && bestFailed && (!search || bestFailed->bestPotential() <= search->bestPotential()))
    search = std::move(bestFailed);  // --partial draws the attempt that came nearest
  PlanReport& report = search->report();
  report.seed = seed;
  report.solved = solved;
  report.backtracks = backtracks;
  report.randomWalks = randomWalks;
  report.restarts = restarts;
  if (!solved) {
    report.failureReason = "no path found within the time limit";
    buildMotion(search->path(), search->kinematics(), search->frameRate(), result.motion);  // the nearest attempt, raw
    report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
    result.report = report;
    return result;
  }
  if (progress) progress("smoothing " + std::to_string(search->path().size()) + " postures");
  smoothPath(search->path(), search->kinematics(), params.smoothing, search->random(),
             [&] { return Clock::now() >= finishEnd; });
  const Path frames = resampleEvenly(search->path(), search->kinematics(), params.playbackSpeed / search->frameRate());
  buildMotion(frames, search->kinematics(), search->frameRate(), result.motion);
  summariseMotion(result.motion, report);  // backtracks and random walks stay the search's
  report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  result.report = report;
  return result;
}

}  // namespace clamber
