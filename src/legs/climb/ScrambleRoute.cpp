#include "src/legs/climb/ScrambleRoute.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "src/character/Skeleton.h"
#include "src/legs/climb/ClimbPlanner.h"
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

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

bool trace() { return std::getenv("CLAMBER_TRACE") != nullptr; }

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

  Scramble(const Environment& env, const CharacterModel& character, const FoundScramble& found,
           std::vector<GraspPoint>& grasps, Clock::time_point deadline)
      : world_(*env.collision), character_(character), found_(found), grasps_(grasps),
        deadline_(deadline), origin_(horizontal(env.scene.startRoot)), right_(glm::cross(found.forward, kUp)),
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
      // let go and hanging off the flank, until the feet reach holds higher up.
      if (!advanced && !pressed_ && pressUp(key, out)) pressed_ = advanced = true;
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
      out.insert(out.end(), offFrames.begin(), offFrames.end());
      out.insert(out.end(), up.begin(), up.end());
      out.insert(out.end(), down.begin(), down.end());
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
  bool pressUp(ClimbKey& key, Frames& out) {
    if (key.hold[kLeftHand] < 0 || key.hold[kRightHand] < 0) return false;
    const glm::dvec3 hands = 0.5 * (grasps_[std::size_t(key.hold[kLeftHand])].p + grasps_[std::size_t(key.hold[kRightHand])].p);
    std::vector<ClimbKey> keys{key};
    for (int foot : {kLeftFoot, kRightFoot}) {
      ClimbKey off = keys.back();
      off.hold[std::size_t(foot)] = -1;
      if (!hangFeet(off, foot)) return why("press-up: a foot cannot let go of its hold"), false;
      keys.push_back(off);
    }
    ClimbKey press = keys.back();
    bool placed = false;
    for (double above : {0.50, 0.45, 0.40, 0.30})
      for (double off : {0.42, 0.38, 0.46, 0.30})
        for (double bend : {1.39, 1.3, 1.1})
          if (!placed) {
            press.q = body(hands - found_.forward * off + kUp * above, 0.0, bend);
            for (int e = 0; e < kEffectorCount; ++e)
              if (press.hold[std::size_t(e)] < 0)
                for (int j : character_.limbCoordinates(e)) press.q[j] = keys.back().q[j];
            placed = hangFeet(press);
          }
    if (!placed) return why("press-up: no pressed posture above the hands"), false;
    const ClimbKey low = keys.back();  // a copy: keys grows below
    const glm::dvec3 from(low.q[0], low.q[1], low.q[2]), to(press.q[0], press.q[1], press.q[2]);
    const int rises = int(std::ceil(glm::length(to - from) / 0.15));
    for (int i = 1; i < rises; ++i) {
      const double t = double(i) / rises;
      ClimbKey rise = press;
      rise.q = mixed(low.q, press.q, t);
      if (!hangFeet(rise))
        return why("press-up: no posture on the way up"), false;
      keys.push_back(rise);
    }
    keys.push_back(press);
    Frames frames;
    for (std::size_t k = 1; k < keys.size(); ++k) {
      Frames part = keyedFrames(grasps_, character_, world_, keys[k - 1], keys[k]);
      if (part.empty()) return why("press-up: no blend into key " + std::to_string(k)), false;
      frames.insert(frames.end(), part.begin(), part.end());
    }
    out.insert(out.end(), frames.begin(), frames.end());
    key = press;
    if (trace()) std::fprintf(stderr, "scramble: pressed up, pelvis (%.2f, %.2f, %.2f)\n", press.q[0], press.q[1], press.q[2]);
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
    if (!hand) {
      for (int h : {kLeftHand, kRightHand})
        if (key.hold[std::size_t(h)] >= 0) limit = std::min(limit, along(grasps_[std::size_t(key.hold[std::size_t(h)])].p) - kFeetBehindHands);
        else return false;  // feet move once both hands hold
    }
    if (trace()) std::fprintf(stderr, "scramble: effector %d at %.2f m along, holds up to %.2f\n", e, at, limit);
    for (double s = std::floor(limit / kSpacing) * kSpacing; s > at + 0.08; s -= kSpacing) {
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
      traceCollisions(key);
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

  bool settle(ClimbKey& key) const {
    const Config near = key.q;
    const bool ok = holdKey(grasps_, character_, world_, key, &near);
    if (!ok && trace()) traceCollisions(key);
    return ok;
  }

  // CLAMBER_TRACE: the links of `key`'s posture that meet the world.
  void traceCollisions(const ClimbKey& key) const {
    Pose pose;
    character_.forwardKinematics(key.q, pose);
    const std::vector<glm::dvec3> joints(pose.joints.begin(), pose.joints.begin() + pose.size);
    std::vector<Contact> contacts;
    for (int e = 0; e < kEffectorCount; ++e)
      if (key.hold[std::size_t(e)] >= 0) contacts.push_back(Contact{e, 0});
    std::vector<Capsule> capsules;
    frameCapsules(character_.skeleton(), joints, contacts, capsules);
    std::string line;
    for (std::size_t l = 0; l < capsules.size(); ++l)
      if (world_.capsuleIntersects(capsules[l])) line += " " + character_.skeleton().links[l].name;
    std::fprintf(stderr, "  (not clear:%s)\n", line.empty() ? " a limb out of reach" : line.c_str());
  }

  const CollisionWorld& world_;
  const CharacterModel& character_;
  const FoundScramble found_;
  std::vector<GraspPoint>& grasps_;
  const std::size_t firstOwn_ = grasps_.size();
  const Clock::time_point deadline_;
  const glm::dvec3 origin_, right_;
  const ClimbWall wall_;
  const int pitch_, lumbar_;
  mutable std::string failure_;
  bool pressed_ = false;
};

}  // namespace

std::optional<FoundScramble> findScramble(const Environment& env) {
  const Scene& scene = env.scene;
  const std::optional<double> ground = surfaceBelow(*env.collision, scene.startRoot, 3.0);
  const std::optional<double> top = surfaceBelow(*env.collision, scene.goalRoot, 3.0);
  if (!ground || !top || *top < *ground + 0.8 || *top > *ground + 1.7) return std::nullopt;
  glm::dvec3 forward = horizontal(scene.goalRoot - scene.startRoot);
  const double length = glm::length(forward);
  if (length < 0.5) return std::nullopt;
  forward /= length;
  // The first place along the way where the surface is 0.3 m above the ground.
  for (double s = 0.0; s < length; s += 0.02) {
    glm::dvec3 at = horizontal(scene.startRoot) + forward * s;
    at.y = *top + 1.0;
    const std::optional<double> h = surfaceBelow(*env.collision, at, *top - *ground + 1.5);
    if (h && *h > *ground + 0.3) return FoundScramble{forward, *ground, *top, s};
  }
  return std::nullopt;
}

PlanResult planScrambleRoute(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                             const FoundScramble& found, unsigned long long seed, Clock::time_point searchEnd,
                             Clock::time_point finishEnd, const ProgressSink& progress, const std::string& why) {
  const auto started = Clock::now();
  const Scene& scene = env.scene;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  std::string legFailure;
  auto walkLeg = [&](const Environment& leg, const std::string& what) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, legFailure);
  };

  // The walk to the foot: the nearest standing place before the face the walker reaches.
  std::optional<PlanResult> walkTo;
  for (double back : {0.35, 0.45, 0.55, 0.70}) {
    glm::dvec3 place = horizontal(scene.startRoot) + found.forward * (found.face - back);
    place.y = found.ground + params.guide.walkPelvisHeight;
    const std::unique_ptr<Environment> toFoot = legEnvironment(env, scene.startRoot, place, 0.1);
    if ((walkTo = walkLeg(*toFoot, "the walk to the obstacle's foot"))) break;
  }
  if (!walkTo) return unsolvedLeg(seed, why + legFailure, started);
  say("walk to the obstacle: " + std::to_string(walkTo->motion.frames.size()) + " frames");

  std::vector<GraspPoint> grasps = walkTo->motion.grasps;
  Scramble scramble(env, character, found, grasps, searchEnd);
  ClimbKey key{configOf(character, walkTo->motion.frames.back()), {-1, -1, -1, -1}};
  for (const Contact& c : walkTo->motion.frames.back().contacts) key.hold[std::size_t(c.effector)] = c.grasp;
  // (The walk's yaw taken the short way round to the way's: the same joints.)
  {
    const int yaw = coordinateOf(character, "yaw");
    const double facing = climbingBody(character, ClimbWall{-found.forward, found.top}, glm::dvec3(0.0))[yaw];
    key.q[yaw] -= 2.0 * kPi * std::round((key.q[yaw] - facing) / (2.0 * kPi));
  }

  // The walk on from above the feet, tried whenever both feet stand high.
  std::optional<PlanResult> walkOn;
  // (Its start a short step ahead of the feet, on the surface there; each place tried once.)
  std::vector<glm::dvec3> tried;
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
      if (std::getenv("CLAMBER_TRACE"))
        std::fprintf(stderr, "scramble: walk on from %.2f m along: %s\n", scramble.along(place), walkOn ? "yes" : legFailure.c_str());
      if (walkOn) return true;
    }
    return false;
  };
  std::vector<MotionFrame> climbing;
  if (!scramble.climb(key, climbing, stands))
    return unsolvedLeg(seed, why + "the scramble: " + scramble.failure(), started);
  say("scramble: " + std::to_string(climbing.size()) + " frames");

  // The walk on's footholds join the list: its contacts renumbered.
  const std::size_t base = grasps.size();
  grasps.insert(grasps.end(), walkOn->motion.grasps.begin() + std::ptrdiff_t(env.grasps.size()), walkOn->motion.grasps.end());
  for (MotionFrame& frame : walkOn->motion.frames)
    for (Contact& c : frame.contacts)
      if (std::size_t(c.grasp) >= env.grasps.size()) c.grasp += int(base - env.grasps.size());
  ClimbKey stand{configOf(character, walkOn->motion.frames.front()), {-1, -1, -1, -1}};
  for (const Contact& c : walkOn->motion.frames.front().contacts) stand.hold[std::size_t(c.effector)] = c.grasp;
  if (stand.hold[kLeftFoot] < 0 || stand.hold[kRightFoot] < 0)
    return unsolvedLeg(seed, why + "the walk on from the top does not start on both feet", started);
  if (!scramble.standUp(key, stand, climbing))
    return unsolvedLeg(seed, why + "no way to stand up on the top: " + scramble.failure(), started);
  if (Clock::now() > finishEnd) return unsolvedLeg(seed, why + "no path found within the time limit (scrambling)", started);

  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), grasps, {}};
  Motion& motion = result.motion;
  // (The walk's last frame is the scramble's first key, its yaw unwound: the same joints.)
  motion.frames = walkTo->motion.frames;
  motion.frames.insert(motion.frames.end(), climbing.begin(), climbing.end());
  motion.frames.insert(motion.frames.end(), walkOn->motion.frames.begin() + 1, walkOn->motion.frames.end());
  finishLegReport(result, scene, seed, why + "the walk on from the top ended outside the goal tolerance", started);
  return result;
}

}  // namespace clamber
