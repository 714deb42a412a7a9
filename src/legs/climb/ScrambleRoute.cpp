#include "src/legs/climb/ScrambleRoute.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "src/character/Skeleton.h"
#include "src/legs/climb/ClimbPlanner.h"
#include "src/legs/climb/DownClimb.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kPi = 3.14159265358979323846;
const double kFrictionCosine = 0.5;    // a hand or foot presses within 60 degrees of the normal (frictionConeDeg)
const double kStandCosine = 0.906;     // the scramble ends with both feet within 25 degrees of level
                                       // (the walker's steepest slope)
const double kUprightCosine = 0.94;    // the body is placed upright over feet within 20 degrees (a
                                       // crouch's shin over a foot flat on steeper ground needs more
                                       // than the ankle's 38 degrees of dorsiflexion)
const double kSpacing = 0.05;          // candidate holds along the way, this far apart [m]
const double kHandSide = 0.22;         // hands this far to either side of the way [m]
const double kFootSide = 0.11;         // feet too [m]
const double kLimbMove = 0.45;         // a limb's hold moves at most this far along the way [m]
const double kFeetBehindHands = 0.25;  // a foot stays at least this far behind the nearer hand [m]
const int kMaxMoves = 40;
const int kPressTries = 6;  // pressed postures tried before the gait gives up [count]
// The standing start's pelvis this far nearer than the hands' reach across to the top's near
// rim (standingPlaces; the rim less the reach, or the face less kFaceClear where that is
// nearer): the first the gait goes up from is taken [m].
// The last three for a rim slanting across the way (oa3d-ledge-0.8's, 30-45 degrees): nearer
// on one side than on the way, the arm hanging on that side meets it from the first six.
const double kStandBack[] = {0.0, 0.05, 0.10, -0.05, 0.15, 0.20, 0.25, 0.30, 0.35};
const double kFaceClear = 0.15;  // and at least this far before the face (the toes, the knees) [m]
// The walk to the foot stops this far short of the standing start and steps up to it: a
// walker's stride there has a foot ahead whose knee meets a bulging rock as it steps [m].
const double kStepUp = 0.25;
const double kTopLow = 0.45, kTopHigh = 1.7;  // a top between a high step and a climb: this far above the ground at the foot [m]
// A top lower than this above the ground at its foot is a low top, about the standing hips'
// height or less (docs/climb3d.md, "Rises of 0.45-1.0 m"): the hands go onto it just past its
// near rim, not as far as they reach (bent over a low top, the far hand's forearm meets the top,
// and the feet, kept behind the hands, find no hold) [m].
const double kChestHigh = 1.0;
const double kLowHandsPastRim = 0.45;  // the hands on a low top at most this far past its rim [m]
const double kTopSearch = 1.5;  // a route looks for the top this far beyond the face [m]
const double kOnTop = 0.3;      // and for its next leg this far on from the top's rim [m]

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

bool trace() { return std::getenv("CLAMBER_TRACE") != nullptr; }

double along(const FoundScramble& found, const glm::dvec3& p) {
  return glm::dot(horizontal(p) - horizontal(found.from), found.forward);
}

// The surface straight below (at.x, at.z), looked for down from height `above`, as a hold:
// its normal from the heights 1.5 cm around. None where there is no surface or where the
// heights around bend sharply (an edge, an undercut's lip: no even surface to press on).
std::optional<GraspPoint> surfacePoint(const CollisionWorld& world, const glm::dvec3& at, double above, double depth) {
  const double e = 0.015;
  auto height = [&](double dx, double dz) { return surfaceBelow(world, glm::dvec3(at.x + dx, above, at.z + dz), depth); };
  const std::optional<double> h = height(0, 0), x0 = height(-e, 0), x1 = height(e, 0), z0 = height(0, -e), z1 = height(0, e);
  if (!h || !x0 || !x1 || !z0 || !z1) return std::nullopt;
  if (std::abs((*x1 - *h) - (*h - *x0)) > 0.5 * e || std::abs((*z1 - *h) - (*h - *z0)) > 0.5 * e) return std::nullopt;
  GraspPoint g;
  g.p = glm::dvec3(at.x, *h, at.z);
  g.n = glm::normalize(glm::dvec3(-(*x1 - *x0) / (2 * e), 1.0, -(*z1 - *z0) / (2 * e)));
  g.type = GraspType::Load;
  g.score = 0.5;
  return g;
}

// The scramble up one obstacle: the gait of keyed stances and the stand-up at its top.
class Scramble {
 public:
  using Frames = std::vector<MotionFrame>;

  // Candidate holds lie kSpacing apart along the way from `origin` (a place on it fixed by the
  // rock, so that the holds do not shift with where the walk started).
  Scramble(const Environment& env, const CharacterModel& character, const FoundScramble& found,
           const glm::dvec3& origin, std::vector<GraspPoint>& grasps, Clock::time_point deadline,
           double handsUpTo = std::numeric_limits<double>::infinity())
      : world_(*env.collision), character_(character), found_(found), grasps_(grasps), handsUpTo_(handsUpTo),
        deadline_(deadline), origin_(horizontal(origin)), right_(glm::cross(found.forward, kUp)),
        wall_{-found.forward, found.top}, pitch_(coordinateOf(character, "pitch")),
        lumbar_(coordinateOf(character, "lumbar_flexion")) {}

  double along(const glm::dvec3& p) const { return glm::dot(horizontal(p) - origin_, found_.forward); }

  // The gait from `key` (standing at the foot) until both feet stand high on the obstacle
  // and `stands(key)` says a walk on sets off from there. Frames appended to `out`.
  bool climb(ClimbKey& key, Frames& out, const std::function<bool(const ClimbKey&)>& stands) {
    if (trace()) {
      ClimbKey check = key;
      std::fprintf(stderr, "scramble: from the pelvis at (%.2f, %.2f, %.2f), %s\n", key.q[0], key.q[1], key.q[2],
                   settle(check) ? "its holds held" : "its holds NOT held (holdKey)");
    }
    int moves = 0;
    for (; moves < kMaxMoves && Clock::now() < deadline_;) {
      if (feetHigh(key) && stands(key)) return true;
      bool advanced = false;
      for (int e : {kLeftHand, kRightHand, kLeftFoot, kRightFoot}) {
        if (feetHigh(key) && stands(key)) return true;
        if (advance(key, e, out)) advanced = true, ++moves;
      }
      // Hands on the top and no foothold in the feet's reach: a press-up on the hands, the feet
      // let go and hanging off the flank, until the feet reach holds higher up. A pressed
      // posture from which no foot reaches a hold is undone and the next one tried.
      if (!advanced && !pressed_) {
        const ClimbKey before = key;
        const std::size_t kept = out.size();
        for (int candidate = 0, tries = 0; tries < kPressTries && pressUp(key, out, candidate); ++candidate, ++tries) {
          for (int e : {kLeftFoot, kRightFoot})
            if (advance(key, e, out)) advanced = true, ++moves;
          if (advanced) break;
          if (trace()) std::fprintf(stderr, "scramble: no foothold from that pressed posture, undone\n");
          key = before;
          out.resize(kept);
        }
        pressed_ = advanced;
      }
      if (!advanced) break;
    }
    if (Clock::now() >= deadline_) return why("no path found within the time limit (scrambling)"), false;
    if (moves >= kMaxMoves) return why("no end on the top within " + std::to_string(kMaxMoves) + " limb moves"), false;
    return why("no limb can move further up"), false;
  }

  // One move of `e` from `key` onto grasp `target` (lifted off the surface in the middle),
  // the body placed for the new holds. Appends its frames and updates `key`.
  bool move(ClimbKey& key, int e, int target, Frames& out) const {
    ClimbKey to = key;
    to.hold[std::size_t(e)] = target;
    if (!place(to, key.q)) return traceMove(e, target, "no body placed for the holds");
    const GraspPoint& g = grasps_[std::size_t(target)];
    const bool free = key.hold[std::size_t(e)] < 0;
    const glm::dvec3 from = free ? effectorAt(key.q, e) : grasps_[std::size_t(key.hold[std::size_t(e)])].p;
    const glm::dvec3 normal = glm::normalize(g.n + kUp);
    // Where the limb passes on its way: off the surface half-way along; a free hand first up
    // in front of its shoulder (a hand hanging at the hip would go through the flank).
    std::vector<glm::dvec3> vias;
    const Config middle = mixed(key.q, to.q, free ? 0.8 : 0.5);
    if (free && !isHand(e)) {
      vias.push_back(g.p + normal * 0.15);
      for (double back : {0.12, 0.25}) vias.push_back(g.p + kUp * 0.12 - found_.forward * back);
    } else if (free) {
      Pose pose;
      character_.forwardKinematics(middle, pose);
      const glm::dvec3 root = pose[std::size_t(character_.limbRootJoint(e))];
      for (double ahead : {0.35, 0.25, 0.45})
        for (double up : {0.05, -0.1, 0.2}) vias.push_back(root + found_.forward * ahead + kUp * up);
      vias.push_back(g.p + normal * 0.15);
      for (double back : {0.15, 0.25}) vias.push_back(g.p + kUp * (0.1 + back) - found_.forward * back);
    } else {
      for (double lift : {0.10, 0.16, 0.06}) vias.push_back(0.5 * (from + g.p) + normal * lift);
      vias.push_back(g.p + kUp * 0.12 - found_.forward * 0.12);  // just above and behind the new hold
    }
    // A foot first straight off its hold along the hold's normal (its toe would catch a slope).
    ClimbKey start = key;
    Frames offFrames;
    if (!free && !isHand(e)) {
      const GraspPoint& old = grasps_[std::size_t(key.hold[std::size_t(e)])];
      for (double off : {0.08, 0.14})
        for (double up : {0.0, 0.08})
          if (offFrames.empty()) {
            start = key;
            start.hold[std::size_t(e)] = -1;
            const Config near = start.q;
            if (character_.reachHoldNear(start.q, e, Hold{old.p + old.n * off + kUp * up, glm::dvec3(0.0)}, &world_, near) &&
                settle(start))
              offFrames = keyedFrames(grasps_, character_, world_, key, start);
          }
      if (offFrames.empty()) start = key;
    }
    std::vector<std::pair<glm::dvec3, const Config*>> tries;  // (via, body)
    for (const Config* through : std::initializer_list<const Config*>{&middle, &to.q, &key.q})
      for (const glm::dvec3& via : vias) tries.push_back({via, through});
    for (const auto& [via, through] : tries) {
      if (Clock::now() > deadline_) return false;
      ClimbKey lifted = key;
      lifted.hold[std::size_t(e)] = -1;
      lifted.q = *through;
      const Config near = lifted.q;
      const bool reached = character_.reachHoldNear(lifted.q, e, Hold{via, glm::dvec3(0.0)}, &world_, near);
      if (!reached || !settle(lifted)) {
        traceMove(e, target, reached ? "no lifted posture (not clear)" : "no lifted posture (out of reach)");
        continue;
      }
      Frames up = keyedFrames(grasps_, character_, world_, start, lifted, start.hold[std::size_t(e)] < 0 ? e : -1);
      if (up.empty()) {
        traceMove(e, target, "no blend up");
        if (trace())
          for (double t : {0.25, 0.5, 0.75}) {
            ClimbKey half = lifted;
            half.q = mixed(start.q, lifted.q, t);
            settle(half);
          }
        continue;
      }
      Frames down = keyedFrames(grasps_, character_, world_, lifted, to);
      if (down.empty()) {
        traceMove(e, target, "no blend down");
        continue;
      }
      // (The blends' frames are each clear; between them a joint's path must not cross the
      // surface either: a foot slid in flat over a rounded rim passes under its corner.)
      Frames moved = offFrames;
      moved.insert(moved.end(), up.begin(), up.end());
      moved.insert(moved.end(), down.begin(), down.end());
      Frames checked{climbFrame(character_, key.q, key.hold)};
      checked.insert(checked.end(), moved.begin(), moved.end());
      if (!pathsClear(checked)) {
        traceMove(e, target, "a joint's path between frames crosses the surface");
        continue;
      }
      out.insert(out.end(), moved.begin(), moved.end());
      key = to;
      return true;
    }
    return false;
  }

  // Hands off the surface, a crouch over the feet, up to standing on them, each foot onto
  // the walk on's first footholds, into `stand` (the walk on's first posture): frames
  // appended. The stand's arms are the walk's.
  bool standUp(ClimbKey key, const ClimbKey& stand, Frames& out) const {
    Frames frames;
    ClimbKey release = key;
    for (int e : {kLeftHand, kRightHand}) {
      release.hold[std::size_t(e)] = -1;
      const GraspPoint& g = grasps_[std::size_t(key.hold[std::size_t(e)])];
      const Config near = release.q;
      if (!character_.reachHoldNear(release.q, e, Hold{g.p + glm::normalize(g.n + kUp) * 0.10, glm::dvec3(0.0)}, &world_, near))
        return why("no way to lift the hands off"), false;
    }
    if (!settle(release)) return why("no way to lift the hands off"), false;
    const glm::dvec3 feet = 0.5 * (grasps_[std::size_t(key.hold[kLeftFoot])].p + grasps_[std::size_t(key.hold[kRightFoot])].p);
    auto over = [&](ClimbKey& k, std::initializer_list<double> heights, std::initializer_list<double> leans, bool walkArms) {
      for (double height : heights)
        for (double lean : leans)
          for (double back : {0.0, 0.06, -0.06}) {
            k.q = body(feet + kUp * height - found_.forward * back, 0.0, lean);
            if (walkArms)
              for (int e : {kLeftHand, kRightHand})
                for (int j : character_.limbCoordinates(e)) k.q[j] = stand.q[j];
            if (settle(k)) return true;
          }
      return false;
    };
    ClimbKey crouch = release, upright = release;
    if (!over(upright, {0.86, 0.83, 0.80}, {0.0, 0.1}, true)) return why("no standing posture over the feet"), false;
    Frames lift = keyedFrames(grasps_, character_, world_, key, release);
    if (lift.empty()) return why("no blend to the hands lifted off"), false;
    frames = lift;
    // Up through a crouch over the feet, or straight up.
    Frames rise = keyedFrames(grasps_, character_, world_, release, upright);
    if (rise.empty() && over(crouch, {0.75, 0.8, 0.7}, {0.4, 0.6, 0.2}, false)) {
      Frames down = keyedFrames(grasps_, character_, world_, release, crouch);
      Frames up = down.empty() ? Frames{} : keyedFrames(grasps_, character_, world_, crouch, upright);
      if (!up.empty()) rise = down, rise.insert(rise.end(), up.begin(), up.end());
    }
    if (rise.empty()) return why("no blend from the hands lifted off to standing"), false;
    frames.insert(frames.end(), rise.begin(), rise.end());
    key = upright;
    // (The foot behind first.)
    const bool leftBehind = along(grasps_[std::size_t(key.hold[kLeftFoot])].p) < along(grasps_[std::size_t(key.hold[kRightFoot])].p);
    for (int foot : {leftBehind ? kLeftFoot : kRightFoot, leftBehind ? kRightFoot : kLeftFoot})
      if (key.hold[std::size_t(foot)] != stand.hold[std::size_t(foot)] && !move(key, foot, stand.hold[std::size_t(foot)], frames))
        return why("no step onto the walk's footholds"), false;
    ClimbKey last = stand;
    const int yaw = coordinateOf(character_, "yaw");
    last.q[yaw] -= 2.0 * kPi * std::round((last.q[yaw] - key.q[yaw]) / (2.0 * kPi));
    Frames into = keyedFrames(grasps_, character_, world_, key, last);
    if (into.empty()) return why("no blend into the walk's first posture"), false;
    frames.insert(frames.end(), into.begin(), into.end());
    frames.back() = climbFrame(character_, stand.q, stand.hold);
    out.insert(out.end(), frames.begin(), frames.end());
    return true;
  }

  // Both feet on holds the body stands up over, within 0.3 m of the top's height.
  bool feetHigh(const ClimbKey& key) const {
    for (int e : {kLeftFoot, kRightFoot}) {
      const int h = key.hold[std::size_t(e)];
      if (h < 0 || grasps_[std::size_t(h)].n.y < kStandCosine || grasps_[std::size_t(h)].p.y < found_.top - 0.3) return false;
    }
    return true;
  }

  const std::string& failure() const { return failure_; }

  // Each hand on as far along as it goes (frames appended).
  void advanceHands(ClimbKey& key, Frames& out) {
    for (int e : {kLeftHand, kRightHand}) advance(key, e, out);
  }

 private:
  bool traceMove(int e, int target, const char* what) const {
    if (trace()) {
      const GraspPoint& g = grasps_[std::size_t(target)];
      std::fprintf(stderr, "scramble: effector %d to (%.2f, %.2f, %.2f) n.y %.2f: %s\n", e, g.p.x, g.p.y, g.p.z, g.n.y, what);
    }
    return false;
  }

  // The press-up (the climbing top-out's, ClimbRoute.h, on a rounded top): each foot lets go
  // and hangs below its hip off the flank; the pelvis rises in 0.15 m keys to above the hands
  // and out from them, the trunk bent over the top at the waist, arms nearly straight.
  bool pressUp(ClimbKey& key, Frames& out, int& candidate) {
    if (key.hold[kLeftHand] < 0 || key.hold[kRightHand] < 0) return false;
    const glm::dvec3 hands = 0.5 * (grasps_[std::size_t(key.hold[kLeftHand])].p + grasps_[std::size_t(key.hold[kRightHand])].p);
    std::vector<ClimbKey> hung{key};
    for (int foot : {kLeftFoot, kRightFoot}) {
      ClimbKey off = hung.back();
      off.hold[std::size_t(foot)] = -1;
      if (!hangFeet(off, foot)) return why("press-up: a foot cannot let go of its hold"), false;
      hung.push_back(off);
    }
    const ClimbKey low = hung.back();
    // The pressed postures in order, from `candidate` on: the first with a clear way up wins.
    int index = -1;
    for (double above : {0.50, 0.45, 0.40, 0.30})
      for (double off : {0.42, 0.38, 0.46, 0.30})
        for (double bend : {1.39, 1.3, 1.1}) {
          if (++index < candidate || Clock::now() > deadline_) continue;
          ClimbKey press = low;
          press.q = body(hands - found_.forward * off + kUp * above, 0.0, bend);
          for (int e = 0; e < kEffectorCount; ++e)
            if (press.hold[std::size_t(e)] < 0)
              for (int j : character_.limbCoordinates(e)) press.q[j] = low.q[j];
          if (!hangFeet(press)) continue;
          if (pressFrames(hung, press, out)) {
            candidate = index;
            key = press;
            if (trace()) std::fprintf(stderr, "scramble: pressed up, pelvis (%.2f, %.2f, %.2f)\n", press.q[0], press.q[1], press.q[2]);
            return true;
          }
        }
    return why("press-up: no pressed posture above the hands with a clear way up"), false;
  }

  // The frames of the press-up through `hung` (the feet let go), then the pelvis rising in
  // 0.15 m keys to `press`: appended to `out` when every key and blend is clear.
  bool pressFrames(std::vector<ClimbKey> keys, const ClimbKey& press, Frames& out) const {
    const ClimbKey low = keys.back();
    const glm::dvec3 from(low.q[0], low.q[1], low.q[2]), to(press.q[0], press.q[1], press.q[2]);
    const int rises = int(std::ceil(glm::length(to - from) / 0.15));
    for (int i = 1; i < rises; ++i) {
      ClimbKey rise = press;
      rise.q = mixed(low.q, press.q, double(i) / rises);
      if (!hangFeet(rise)) return why("press-up: no posture on the way up"), false;
      keys.push_back(rise);
    }
    keys.push_back(press);
    std::size_t k = 0;
    const std::optional<Frames> frames = keyedChain(grasps_, character_, world_, keys, {}, &k);
    if (!frames) return why("press-up: no blend into key " + std::to_string(k)), false;
    out.insert(out.end(), frames->begin(), frames->end());
    return true;
  }

  // Free feet (or only `only`) hanging below their hips, out from the flank: the first
  // place where the whole body is clear.
  bool hangFeet(ClimbKey& key, int only = -1) const {
    Pose pose;
    character_.forwardKinematics(key.q, pose);
    for (double back : {0.3, 0.45, 0.15, 0.6})
      for (double down : {0.75, 0.65, 0.55}) {
        ClimbKey tried = key;
        bool reached = true;
        for (int foot : {kLeftFoot, kRightFoot}) {
          if (tried.hold[std::size_t(foot)] >= 0 || (only >= 0 && foot != only)) continue;
          const glm::dvec3 hip = pose[std::size_t(character_.limbRootJoint(foot))];
          const Config near = tried.q;
          reached = reached && character_.reachHoldNear(tried.q, foot, Hold{hip - kUp * down - found_.forward * back, glm::dvec3(0.0)},
                                                        &world_, near);
        }
        if (reached && settleQuiet(tried)) {
          key = tried;
          return true;
        }
      }
    return false;
  }

  // No joint's straight path between consecutive frames crosses the surface (verify's
  // tunnelling rule, Skeleton.h's jointPathCrosses, with its 0.01 m contact touch).
  bool pathsClear(const Frames& frames) const {
    std::vector<bool> before, after;
    auto held = [&](const MotionFrame& frame, std::vector<bool>& joints) {
      joints.assign(frame.jointsWorld.size(), false);
      for (const Contact& c : frame.contacts)
        joints[std::size_t(character_.skeleton().effectors[std::size_t(c.effector)].joint)] = true;
    };
    for (std::size_t f = 1; f < frames.size(); ++f) {
      held(frames[f - 1], before);
      held(frames[f], after);
      for (std::size_t j = 0; j < frames[f].jointsWorld.size(); ++j)
        if (jointPathCrosses(world_, frames[f - 1].jointsWorld[j], frames[f].jointsWorld[j], before[j], after[j], 0.01))
          return false;
    }
    return true;
  }

  bool settleQuiet(ClimbKey& key) const {
    const Config near = key.q;
    return holdKey(grasps_, character_, world_, key, &near);
  }

  bool why(const std::string& what) const {
    if (trace()) std::fprintf(stderr, "scramble: %s\n", what.c_str());
    failure_ = what;
    return false;
  }

  // Moves `e` as far ahead along the way as it goes (candidate holds kSpacing apart on its
  // side of the way, furthest first).
  bool advance(ClimbKey& key, int e, Frames& out) {
    const bool hand = isHand(e);
    if (hand && key.hold[kLeftFoot] < 0 && key.hold[kRightFoot] < 0) return false;  // hanging: the feet first
    const double side = (e == kLeftHand || e == kLeftFoot ? -1.0 : 1.0) * (hand ? kHandSide : kFootSide);
    const int held = key.hold[std::size_t(e)];
    const double at = held >= 0 ? along(grasps_[std::size_t(held)].p) : along(effectorAt(key.q, e));
    double limit = at + (held >= 0 ? kLimbMove : 2.0 * kLimbMove);  // a first grab reaches further
    if (hand) limit = std::min(limit, handsUpTo_);
    if (!hand) {
      for (int h : {kLeftHand, kRightHand})
        if (key.hold[std::size_t(h)] >= 0) limit = std::min(limit, along(grasps_[std::size_t(key.hold[std::size_t(h)])].p) - kFeetBehindHands);
        else return false;  // feet move once both hands hold
    }
    if (trace()) std::fprintf(stderr, "scramble: effector %d at %.2f m along, holds up to %.2f\n", e, at, limit);
    // (The grid's index rounded with a micrometre to spare: a limit a rounding error short of
    // a grid point would drop that point, and the gait would differ with where the walk began.)
    for (double s = std::floor(limit / kSpacing + 1e-6 / kSpacing) * kSpacing; s > at + 0.08; s -= kSpacing) {
      const int target = holdAt(s, side);
      if (target < 0) continue;
      if (move(key, e, target, out)) {
        if (trace()) std::fprintf(stderr, "scramble: effector %d to %.2f m along, %.2f m high\n", e, s, grasps_[std::size_t(target)].p.y);
        return true;
      }
    }
    return false;
  }

  // The hold `s` along the way and `side` across it (appended to the grasps once), or -1
  // where the surface there is outside the friction cone or is the ground at the foot.
  int holdAt(double s, double side) {
    const glm::dvec3 at = origin_ + found_.forward * s + right_ * side;
    const std::optional<GraspPoint> g = surfacePoint(world_, at, found_.top + 1.0, found_.top - found_.ground + 1.5);
    if (!g || g->n.y < kFrictionCosine || g->p.y < found_.ground + 0.1) return -1;
    for (std::size_t i = firstOwn_; i < grasps_.size(); ++i)
      if (glm::length(grasps_[i].p - g->p) < 1e-9) return int(i);
    grasps_.push_back(*g);
    return int(grasps_.size()) - 1;
  }

  glm::dvec3 effectorAt(const Config& q, int e) const {
    Pose pose;
    character_.forwardKinematics(q, pose);
    return pose[std::size_t(character_.skeleton().effectors[std::size_t(e)].joint)];
  }

  // The climbing body facing along the way at `pelvis`, pitched forward and bent at the waist.
  Config body(const glm::dvec3& pelvis, double pitch, double lean) const {
    Config q = climbingBody(character_, wall_, pelvis);
    q[pitch_] = std::clamp(pitch, character_.lower(pitch_), character_.upper(pitch_));
    q[lumbar_] = std::clamp(lean, character_.lower(lumbar_), character_.upper(lumbar_));
    return q;
  }

  static Config mixed(const Config& a, const Config& b, double t) {
    Config q = a;
    for (int j = 0; j < q.size; ++j) q[j] = a[j] + (b[j] - a[j]) * t;
    return q;
  }

  // Places the body for the holds of `key`: upright over the feet while both stand on holds
  // a foot stands on, else along the line from the feet to the hands, off the surface along
  // the holds' mean normal; the trunk pitched and bent over towards the hands. First clear
  // posture (holdKey) wins.
  bool place(ClimbKey& key, const Config& near) const {
    glm::dvec3 feet(0.0), hands(0.0), normal(0.0);
    int footCount = 0, handCount = 0;
    bool standable = true;
    for (int e = 0; e < kEffectorCount; ++e) {
      const int h = key.hold[std::size_t(e)];
      if (h < 0) continue;
      const GraspPoint& g = grasps_[std::size_t(h)];
      normal += g.n;
      if (isHand(e)) hands += g.p, ++handCount;
      else feet += g.p, ++footCount, standable = standable && g.n.y >= kUprightCosine;
    }
    normal = glm::normalize(normal);
    std::vector<glm::dvec3> pelvises;
    const glm::dvec3 last(near[0], near[1], near[2]);
    if (footCount == 0) feet = last - kUp * 0.8;
    else feet /= footCount;
    if (standable)
      for (double height : {0.84, 0.78, 0.72, 0.66})
        for (double ahead : {0.05, 0.15, 0.25, -0.05}) pelvises.push_back(feet + kUp * height + found_.forward * ahead);
    if (handCount > 0) {
      hands /= handCount;
      for (double t : {0.42, 0.34, 0.50})
        for (double off : {0.28, 0.36, 0.20}) pelvises.push_back(feet + (hands - feet) * t + normal * off);
    }
    // Pressed up above the hands (as the press-up's), a foot coming onto the top.
    if (handCount == 2)
      for (double above : {0.45, 0.35, 0.55})
        for (double off : {0.35, 0.25, 0.45}) pelvises.push_back(hands - found_.forward * off + kUp * above);
    // Else near where the body was: one limb's move shifts it little.
    for (double up : {0.0, 0.08, -0.08})
      for (double ahead : {0.0, -0.1, 0.1, -0.2}) pelvises.push_back(last + kUp * up + found_.forward * ahead);
    const double tilt = handCount > 0 ? std::atan2(glm::length(horizontal(hands - feet)), std::max(0.05, hands.y - feet.y)) : 0.0;
    for (const glm::dvec3& pelvis : pelvises)
      for (double pitch : {0.35 * tilt, 0.0, 0.6 * tilt})
        for (double lean : {0.5, 0.2, 0.8, 1.1, 1.39}) {
          if (Clock::now() > deadline_) return false;
          key.q = body(pelvis, pitch, lean);
          for (int e = 0; e < kEffectorCount; ++e)
            if (key.hold[std::size_t(e)] < 0)
              for (int j : character_.limbCoordinates(e)) key.q[j] = near[j];
          if (!inReach(key)) continue;  // (cheap: no limb IK can reach further than its length)
          if (holdKey(grasps_, character_, world_, key, &near) || (footCount < 2 && hangFeet(key))) return true;
        }
    if (trace()) {
      key.q = body(last, 0.0, near[lumbar_]);
      traceNotClear(character_, world_, key);
    }
    return false;
  }

  // Every held limb's hold within the limb's length of its hip or shoulder.
  bool inReach(const ClimbKey& key) const {
    Pose pose;
    character_.limbRoots(key.q, pose);
    for (int e = 0; e < kEffectorCount; ++e) {
      const int h = key.hold[std::size_t(e)];
      if (h >= 0 && glm::length(grasps_[std::size_t(h)].p - pose[std::size_t(character_.limbRootJoint(e))]) > character_.limbLength(e))
        return false;
    }
    return true;
  }

  bool settle(ClimbKey& key) const { return settleKey(grasps_, character_, world_, key); }

  const CollisionWorld& world_;
  const CharacterModel& character_;
  const FoundScramble found_;
  std::vector<GraspPoint>& grasps_;
  const double handsUpTo_;  // hands no further along than this (a low top's rim and a little) [m]
  const std::size_t firstOwn_ = grasps_.size();
  const Clock::time_point deadline_;
  const glm::dvec3 origin_, right_;
  const ClimbWall wall_;
  const int pitch_, lumbar_;
  mutable std::string failure_;
  bool pressed_ = false;
};

}  // namespace

namespace {

// Where the top first comes within 0.1 m of its height along the way from `origin` (its near
// rim), looked for from the face on, or none within 2 m.
std::optional<double> topRim(const CollisionWorld& world, const glm::dvec3& origin, const FoundScramble& found) {
  auto onTop = [&](double s) {
    glm::dvec3 at = horizontal(origin) + found.forward * s;
    at.y = found.top + 1.0;
    const std::optional<double> h = surfaceBelow(world, at, found.top - found.ground + 1.5);
    return h && *h >= found.top - 0.1;
  };
  for (double s = found.face; s < found.face + 2.0; s += 0.02)
    if (onTop(s)) {
      // (To a micrometre, as surfaceBelow's heights: the standing start and the holds are
      // placed from it, so that they lie the same wherever along the way it was looked from.)
      double before = s - 0.02;
      while (s - before > 1e-6) {
        const double middle = 0.5 * (before + s);
        (onTop(middle) ? s : before) = middle;
      }
      return s;
    }
  return std::nullopt;
}

// How far across a standing person's hand reaches at the top's height: the arm's length
// from the standing shoulder, less what the top lies above or below it [m].
double reachAcross(const CharacterModel& character, double topAboveGround) {
  Pose pose;
  character.forwardKinematics(character.standingPose(glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0)), pose);
  const Landmarks& marks = character.landmarks();
  const double sole = std::min(pose[marks.feet[0]].y, pose[marks.feet[1]].y);
  const double rise = topAboveGround - (pose[marks.shoulders[0]].y - sole);
  const double arm = character.limbLength(kLeftHand);
  return std::sqrt(std::max(0.0, arm * arm - rise * rise));
}

// Where the scramble may start standing, as distances of the pelvis along the way from
// `origin` (the likeliest first): back from the top's near rim by a standing hand's reach
// across at the top's height (the hands' first grab then lands on the top), and a little
// further back or nearer, never within kFaceClear of the face. Empty when the top has no rim
// within 2 m of the face.
std::vector<double> standingPlaces(const CollisionWorld& world, const CharacterModel& character,
                                   const glm::dvec3& origin, const FoundScramble& found) {
  const std::optional<double> rim = topRim(world, origin, found);
  if (!rim) return {};
  // (A long flank puts the rim beyond a hand's reach from the foot: the hands take the
  // flank's holds first, and the body stands as near as the face allows.)
  const double reach = std::min(*rim - reachAcross(character, found.top - found.ground), found.face - kFaceClear);
  if (trace())
    std::fprintf(stderr, "scramble: from (%.3f, %.3f) the face %.3f m along, the top's rim %.3f m, the standing start %.3f m\n",
                 origin.x, origin.z, found.face, *rim, reach);
  std::vector<double> places;
  for (double back : kStandBack)
    if (reach - back <= found.face - kFaceClear) places.push_back(reach - back);
  return places;
}

// How far along the way from `from` the surface first stands 0.3 m above `ground` (probed
// from `probeTop` down through `depth`), or none within `length`.
std::optional<double> firstRise(const CollisionWorld& world, const glm::dvec3& from, const glm::dvec3& forward,
                                double length, double ground, double probeTop, double depth) {
  for (double s = 0.0; s < length; s += 0.02) {
    glm::dvec3 at = horizontal(from) + forward * s;
    at.y = probeTop;
    const std::optional<double> h = surfaceBelow(world, at, depth);
    if (h && *h > ground + 0.3) return s;
  }
  return std::nullopt;
}

bool chestHigh(double ground, double top) { return top >= ground + kTopLow && top <= ground + kTopHigh; }

}  // namespace

std::optional<FoundScramble> findScramble(const Environment& env) {
  const Scene& scene = env.scene;
  const std::optional<double> ground = surfaceBelow(*env.collision, scene.startRoot, 3.0);
  const std::optional<double> top = surfaceBelow(*env.collision, scene.goalRoot, 3.0);
  if (!ground || !top || !chestHigh(*ground, *top)) return std::nullopt;
  glm::dvec3 forward = horizontal(scene.goalRoot - scene.startRoot);
  const double length = glm::length(forward);
  if (length < 0.5) return std::nullopt;
  forward /= length;
  const std::optional<double> face =
      firstRise(*env.collision, scene.startRoot, forward, length, *ground, *top + 1.0, *top - *ground + 1.5);
  if (!face) return std::nullopt;
  return FoundScramble{forward, *ground, *top, *face, scene.startRoot};
}

std::optional<ScrambleAhead> findScrambleAhead(const Environment& env, const CharacterModel& character,
                                               const glm::dvec3& from, const glm::dvec3& to, double pelvisHeight) {
  const CollisionWorld& world = *env.collision;
  const std::optional<double> ground = surfaceBelow(world, from, 3.0);
  glm::dvec3 forward = horizontal(to - from);
  const double length = glm::length(forward);
  if (!ground || length < 0.5) return std::nullopt;
  forward /= length;
  // (Probed from just above the highest top: bars overhead are no rise.)
  const double probeTop = *ground + kTopHigh + 0.3, depth = kTopHigh + 1.5;
  auto heightAt = [&](double s) {
    glm::dvec3 at = horizontal(from) + forward * s;
    at.y = probeTop;
    return surfaceBelow(world, at, depth);
  };
  const std::optional<double> face = firstRise(world, from, forward, length, *ground, probeTop, depth);
  if (!face) return std::nullopt;
  // The top: the highest surface on the way within kTopSearch beyond the face.
  double top = *ground;
  for (double s = *face; s <= std::min(length, *face + kTopSearch); s += 0.02)
    if (const std::optional<double> h = heightAt(s)) top = std::max(top, *h);
  if (!chestHigh(*ground, top)) return std::nullopt;
  ScrambleAhead ahead;
  ahead.found = FoundScramble{forward, *ground, top, *face, from};
  ahead.along = *face;
  const std::vector<double> places = standingPlaces(world, character, from, ahead.found);
  if (places.empty()) return std::nullopt;
  ahead.entry = horizontal(from) + forward * (places.front() - kStepUp);
  ahead.entry.y = *ground + pelvisHeight;
  // The exit: a step on from where the top first comes within 0.1 m of its height.
  for (double s = *face; s <= std::min(length, *face + kTopSearch); s += 0.02) {
    const std::optional<double> h = heightAt(s);
    if (!h || *h < top - 0.1) continue;
    const double on = std::min(length, s + kOnTop);
    const std::optional<double> under = heightAt(on);
    if (!under || *under < top - 0.3) return std::nullopt;
    ahead.exit = horizontal(from) + forward * on;
    ahead.exit.y = *under + pelvisHeight;
    return ahead;
  }
  return std::nullopt;
}

namespace {

// The standing start at the foot (DownClimb.h's standOnGround), else the same pose with its
// pelvis 4 or 8 cm lower, the knees bent to the ground's holds: on an uneven floor before a
// real rise (oa3d-rise-0.65) the standing pose's straight legs reach neither sole's ground.
bool standAtFoot(std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
                 const glm::dvec3& place, const glm::dvec3& facing, ClimbKey& key) {
  for (double lower : {0.0, 0.04, 0.08})
    if (standOnGround(grasps, character, world, place, facing, key, lower)) return true;
  return false;
}

}  // namespace

PlanResult planScrambleRoute(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                             const FoundScramble& found, unsigned long long seed, Clock::time_point searchEnd,
                             Clock::time_point finishEnd, const ProgressSink& progress, const std::string& why) {
  return planScrambleLeg(env, character, params, found, nullptr, seed, searchEnd, finishEnd, progress, why);
}

PlanResult planScrambleLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                           const FoundScramble& found, const Motion* arrived, unsigned long long seed,
                           Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                           const std::string& why) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  std::string legFailure;
  auto walkLeg = [&](const Environment& leg, const std::string& what) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, legFailure);
  };
  const std::vector<double> places = standingPlaces(*env.collision, character, found.from, found);
  if (places.empty()) return unsolvedLeg(seed, why + "no standing place before the rock with its top in reach", started);
  auto placeAt = [&](double s) {
    glm::dvec3 place = horizontal(found.from) + found.forward * s;
    place.y = found.ground + params.guide.walkPelvisHeight;
    return place;
  };

  // The walk to the foot, to the first standing place (a route arrives there: its last frame).
  std::optional<PlanResult> walkTo;
  if (arrived) {
    walkTo.emplace();
    walkTo->motion.grasps = arrived->grasps;
    walkTo->motion.frames = {arrived->frames.back()};
  } else {
    for (double s : places) {
      const std::unique_ptr<Environment> toFoot = legEnvironment(env, scene.startRoot, placeAt(s - kStepUp), 0.1);
      if ((walkTo = walkLeg(*toFoot, "the walk to the obstacle's foot"))) break;
    }
  }
  if (!walkTo) return unsolvedLeg(seed, why + legFailure, started);
  say("walk to the obstacle: " + std::to_string(walkTo->motion.frames.size()) + " frames");
  const ClimbKey walked = keyOfFrame(character, walkTo->motion.frames.back());
  const int yaw = coordinateOf(character, "yaw");
  const double facing = climbingBody(character, ClimbWall{-found.forward, found.top}, glm::dvec3(0.0))[yaw];

  // The walk on from above the feet, tried whenever both feet stand high.
  std::optional<PlanResult> walkOn;
  // (Its start a short step ahead of the feet, on the surface there; each place tried once.)
  std::vector<glm::dvec3> tried;
  std::vector<GraspPoint> grasps;
  auto stands = [&](const ClimbKey& k) {
    const glm::dvec3 feet = 0.5 * (grasps[std::size_t(k.hold[kLeftFoot])].p + grasps[std::size_t(k.hold[kRightFoot])].p);
    for (double ahead : {0.25, 0.35, 0.15, 0.45}) {
      glm::dvec3 place = feet + found.forward * ahead;
      place.y = found.top + 1.0;
      const std::optional<double> under = surfaceBelow(*env.collision, place, 2.0);
      if (!under || *under < found.top - 0.3) continue;
      place.y = *under + params.guide.walkPelvisHeight;
      if (std::any_of(tried.begin(), tried.end(), [&](const glm::dvec3& t) { return glm::length(t - place) < 0.03; })) continue;
      tried.push_back(place);
      const std::unique_ptr<Environment> onTop = legEnvironment(env, place, scene.goalRoot, scene.goalTolerance);
      walkOn = walkLeg(*onTop, "the walk on from the top");
      if (trace()) std::fprintf(stderr, "scramble: walk on from %.2f m along: %s\n", along(found, place),
                                walkOn ? "yes" : legFailure.c_str());
      if (walkOn) return true;
    }
    return false;
  };

  // The scramble starts standing at the foot, the same posture however the walk arrived (its
  // arms, its stride): steps (DownClimb.h's stepRound) from the walk's end into the standing
  // pose facing the way. The nearest standing place first; further back when the gait from
  // there finds no way up.
  std::vector<MotionFrame> climbing;
  std::optional<Scramble> scramble;
  std::optional<ClimbKey> top;
  std::string failure = "no clear standing posture at the rock's foot";
  for (double s : places) {
    if (Clock::now() > searchEnd) break;
    grasps = walkTo->motion.grasps;
    ClimbKey key;
    if (!standAtFoot(grasps, character, *env.collision, placeAt(s), found.forward, key)) {
      if (trace()) {
        std::fprintf(stderr, "scramble: no clear standing posture %.2f m along\n", s);
        if (key.q.size > 0) traceNotClear(character, *env.collision, key);
      }
      continue;
    }
    key.q[yaw] -= 2.0 * kPi * std::round((key.q[yaw] - facing) / (2.0 * kPi));
    climbing = stepRound(grasps, character, *env.collision, walked, key);
    if (climbing.empty()) {
      if (trace()) std::fprintf(stderr, "scramble: no clear steps into the standing start %.2f m along\n", s);
      failure = "no clear steps from the walk's end into the standing start at the rock's foot";
      continue;
    }
    double handsUpTo = std::numeric_limits<double>::infinity();
    if (found.top - found.ground < kChestHigh)
      if (const std::optional<double> rim = topRim(*env.collision, found.from, found))
        handsUpTo = *rim - places.front() + kLowHandsPastRim;
    scramble.emplace(env, character, found, placeAt(places.front()), grasps, searchEnd, handsUpTo);
    if (trace()) std::fprintf(stderr, "scramble: standing start %.2f m along (%zu frames of steps)\n", s, climbing.size());
    if (scramble->climb(key, climbing, stands)) {
      top = key;
      break;
    }
    failure = scramble->failure();
  }
  if (!top) return unsolvedLeg(seed, why + "the scramble: " + failure, started);
  say("scramble: " + std::to_string(climbing.size()) + " frames");

  // The walk on's footholds join the list: its contacts renumbered.
  absorbGrasps(grasps, walkOn->motion, env.grasps.size());
  const ClimbKey stand = keyOfFrame(character, walkOn->motion.frames.front());
  if (stand.hold[kLeftFoot] < 0 || stand.hold[kRightFoot] < 0)
    return unsolvedLeg(seed, why + "the walk on from the top does not start on both feet", started);
  if (!scramble->standUp(*top, stand, climbing))
    return unsolvedLeg(seed, why + "no way to stand up on the top: " + scramble->failure(), started);
  if (Clock::now() > finishEnd) return unsolvedLeg(seed, why + "no path found within the time limit (scrambling)", started);

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), grasps, {}};
  Motion& motion = result.motion;
  motion.frames = walkTo->motion.frames;
  motion.frames.insert(motion.frames.end(), climbing.begin(), climbing.end());
  motion.frames.insert(motion.frames.end(), walkOn->motion.frames.begin() + 1, walkOn->motion.frames.end());
  finishLegReport(result, scene, seed, why + "the walk on from the top ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
