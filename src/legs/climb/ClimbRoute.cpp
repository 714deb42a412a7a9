#include "src/legs/climb/ClimbRoute.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/legs/walk/GuidePlanner.h"
#include "src/legs/LegEnvironment.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
const glm::dvec3 kUp(0.0, 1.0, 0.0);
const double kPi = 3.14159265358979323846;
const double kTopFootDepth = 0.315;    // a foot comes onto a top at most this far in from its edge [m]
const double kWallAheadLateral = 1.0;  // a wall ahead's top edge at most this far from the way [m]
const int kNearWallKeysTried = 8;      // TopOut::frames' nearWallKeys, 0 (none) first

glm::dvec3 horizontal(const glm::dvec3& v) { return glm::dvec3(v.x, 0.0, v.z); }

double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-12), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

// The ground's load point nearest `p` (on the ground at height `ground`), within 0.15 m.
int groundPoint(const std::vector<GraspPoint>& grasps, const glm::dvec3& p, double ground) {
  int best = -1;
  double bestDistance = 0.15;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const GraspPoint& g = grasps[i];
    if (g.type != GraspType::Load || g.n.y < 0.9 || std::abs(g.p.y - ground) > 0.02) continue;
    const double d = glm::length(horizontal(g.p - p));
    if (d < bestDistance) bestDistance = d, best = int(i);
  }
  return best;
}

// CLAMBER_TRACE=1: why a top-out try stopped (as GuidePlanner's trace lines).
bool traceFailure(const char* what, int firstFoot, double lean) {
  if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "top-out (foot %d first, lean %.2f): %s\n", firstFoot, lean, what);
  return false;
}

// The top-out's keyed postures, from the last climbing posture to the walk's first.
class TopOut {
 public:
  using Frames = std::vector<MotionFrame>;
  TopOut(const std::vector<GraspPoint>& grasps, const CharacterModel& character, const CollisionWorld& world,
         const ClimbWall& wall)
      : grasps_(grasps), character_(character), world_(world), wall_(wall),
        pitch_(coordinateOf(character, "pitch")), yaw_(coordinateOf(character, "yaw")),
        lumbar_(coordinateOf(character, "lumbar_flexion")) {}

  // Frames after `hang` (both hands on the top edge) up to `stand` (the walk's first
  // posture, its feet on their footholds), or empty. `firstFoot` goes up first; in the
  // crouch over the feet the torso bends 0.4 `lean` radians forward. In the last
  // `nearWallKeys` keys rising to the press-up the feet hang near the wall (kFeetNearWall),
  // not only where their usual places are not clear: legs that come in to the wall's side of
  // a rung in front of it (bars ending there) must do so below it, not as they pass it.
  std::vector<MotionFrame> frames(const ClimbKey& hang, const ClimbKey& stand, int firstFoot, double lean,
                                  int nearWallKeys = 0) const {
    const int secondFoot = firstFoot == kLeftFoot ? kRightFoot : kLeftFoot;
    const glm::dvec3 hands = 0.5 * (grasp(hang, kLeftHand) + grasp(hang, kRightHand));
    const glm::dvec3 firstSpot = grasp(stand, firstFoot), secondSpot = grasp(stand, secondFoot);
    bool placed = false;
    std::vector<ClimbKey> keys{hang};
    std::vector<std::string> names{"hang"};  // for CLAMBER_TRACE
    std::vector<int> straightMover;  // per key: the free effector that goes straight to it
    // The feet let go of their holds, out from the wall (the knees away from the jugs); feet
    // that hold nothing (hanging below a smooth face, LowerOff.h) stay as they are.
    ClimbKey letGo = hang;
    const bool feetHold = hang.hold[kLeftFoot] >= 0 && hang.hold[kRightFoot] >= 0;
    letGo.hold[kLeftFoot] = letGo.hold[kRightFoot] = -1;
    for (double away : {0.25, 0.35, 0.15})
      if (!placed && feetHold) {
        letGo.q = hang.q;
        placed = true;
        for (int e : {kLeftFoot, kRightFoot})
          placed = placed && inAir(letGo, e, grasp(hang, e) + wall_.outward * away - kUp * 0.05);
        placed = placed && settle(letGo);
      }
    if (!placed && feetHold) return traceFailure("feet off the wall", firstFoot, lean), Frames{};
    if (feetHold) keys.push_back(letGo), names.push_back("letGo");
    // The press-up: the pelvis up above the hands, off the wall, the torso bent over the top
    // (the shoulders over the edge, the arms nearly straight), the feet hanging out from the
    // wall. High enough that a foot can come up in front of the edge and over it: the hip
    // flexes at most 120 degrees, so the foot goes onto the top nearly straight (0.6-0.7 m
    // from the hip) rather than folded up under the body.
    ClimbKey press;
    press.hold = {-1, -1, hang.hold[kLeftHand], hang.hold[kRightHand]};
    placed = false;
    for (double above : {0.50, 0.45, 0.40, 0.30})
      for (double off : {0.42, 0.38, 0.46, 0.30})
        for (double bend : {1.39, 1.3, 1.1})
          if (!placed) {
            press.q = body(hands + wall_.outward * off + kUp * above, bend);
            placed = hangFeet(press) && settle(press);
            // From here the first foot must reach the top, in the air and standing on it.
            ClimbKey reaching = press, onTop = press;
            onTop.hold[std::size_t(firstFoot)] = stand.hold[std::size_t(firstFoot)];
            placed = placed && inAir(reaching, firstFoot, firstSpot + kUp * 0.12 + wall_.outward * 0.04) &&
                     settle(reaching) && holdKey(grasps_, character_, world_, onTop);
          }
    if (!placed) return traceFailure("press-up", firstFoot, lean), Frames{};
    // On the way up the feet keep hanging below the hips (keys every 0.15 m or so).
    const glm::dvec3 from(letGo.q[0], letGo.q[1], letGo.q[2]), to(press.q[0], press.q[1], press.q[2]);
    const int rises = int(std::ceil(glm::length(to - from) / 0.15));
    for (int i = 1; i < rises; ++i) {
      const double t = double(i) / rises;
      ClimbKey rise = press;
      rise.q = body(glm::mix(from, to, t), t * press.q[lumbar_]);
      // (Nearer the wall first when that is not clear: something out there, a rung of bars
      // that end in front of the wall.)
      const ClimbKey unplaced = rise;
      if (!(i < rises - nearWallKeys && hangFeet(rise) && settle(rise)) && !((rise = unplaced), hangFeetNearWall(rise)))
        return traceFailure("rising to the press-up", firstFoot, lean), Frames{};
      keys.push_back(rise), names.push_back("rise");
    }
    keys.push_back(press), names.push_back("press");
    // Each foot in turn comes up in front of the edge and over it onto the top, the body
    // staying pressed up.
    ClimbKey stepped = press;
    for (int foot : {firstFoot, secondFoot}) {
      const glm::dvec3 spot = foot == firstFoot ? firstSpot : secondSpot;
      if (!footOntoTop(stepped, foot, hands, spot + kUp * 0.12 + wall_.outward * 0.04, keys, straightMover))
        return traceFailure(foot == firstFoot ? "first foot up" : "second foot up", firstFoot, lean), Frames{};
      names.resize(keys.size(), "foot up");
      stepped = keys.back();
      stepped.hold[std::size_t(foot)] = stand.hold[std::size_t(foot)];
      // (The swivel nearest the foot's way there, else any clear one.)
      ClimbKey fresh = stepped;
      if (!settle(stepped) && !(holdKey(grasps_, character_, world_, fresh) && (stepped = fresh, true))) return traceFailure(foot == firstFoot ? "first foot onto the top" : "second foot onto the top", firstFoot, lean), Frames{};
      keys.push_back(stepped), names.push_back("stepped");
    }
    // The hands let go, lifting off the edge.
    ClimbKey release = stepped;
    release.hold[kLeftHand] = release.hold[kRightHand] = -1;
    for (int e : {kLeftHand, kRightHand})
      if (!inAir(release, e, grasp(hang, e) + kUp * 0.10)) return traceFailure("hands off the edge", firstFoot, lean), Frames{};
    if (!settle(release)) return traceFailure("hands off the edge", firstFoot, lean), Frames{};
    keys.push_back(release), names.push_back("release");
    // The pelvis forward over the feet, crouching, the hands in front of the chest.
    ClimbKey both;
    both.hold = release.hold;
    placed = false;
    // (Not deeper: the ankle's dorsiflexion limits how far the knee goes over the toes.)
    for (double height : {0.80, 0.75, 0.85})
      for (double back : {0.0, 0.08})
        if (!placed) {
          glm::dvec3 pelvis = 0.5 * (firstSpot + secondSpot) + wall_.outward * back;
          pelvis.y = firstSpot.y + height;
          both.q = body(pelvis, 0.4 * lean);
          placed = true;
          for (int e : {kLeftHand, kRightHand})
            placed = placed && inAir(both, e, pelvis - wall_.outward * 0.30 + kUp * 0.20 +
                                                  rightOf() * (e == kRightHand ? 0.22 : -0.22));
          placed = placed && settle(both);
        }
    if (!placed) return traceFailure("crouch over the feet", firstFoot, lean), Frames{};
    keys.push_back(both), names.push_back("crouch");
    // Stand: into the walk's first posture (its yaw taken the short way round).
    ClimbKey last = stand;
    const double turn = last.q[yaw_] - both.q[yaw_];
    last.q[yaw_] -= 2.0 * kPi * std::round(turn / (2.0 * kPi));
    keys.push_back(last), names.push_back("last");
    std::size_t k = 0;
    std::optional<std::vector<MotionFrame>> chain = keyedChain(grasps_, character_, world_, keys, straightMover, &k);
    if (!chain) return traceFailure(("blend to " + names[k] + " (key " + std::to_string(k) + " of " + std::to_string(keys.size()) + ")").c_str(), firstFoot, lean), Frames{};
    std::vector<MotionFrame> out = std::move(*chain);
    // The walk starts from the stand's own yaw: the last frame is exactly its first.
    out.back() = climbFrame(character_, stand.q, stand.hold);
    return out;
  }

 private:
  glm::dvec3 rightOf() const { return glm::cross(-wall_.outward, kUp); }

  glm::dvec3 grasp(const ClimbKey& key, int effector) const {
    return grasps_[std::size_t(key.hold[std::size_t(effector)])].p;
  }

  // The climbing body at `pelvis`, its torso bent `lean` radians towards the wall at the
  // waist (the pelvis upright: a leaning pelvis would use up the hip's 120 degrees of flexion
  // that a foot onto the top needs).
  Config body(const glm::dvec3& pelvis, double lean) const {
    Config q = climbingBody(character_, wall_, pelvis);
    q[pitch_] = 0.0;
    q[lumbar_] = std::clamp(lean, character_.lower(lumbar_), character_.upper(lumbar_));
    return q;
  }

  // Puts `effector` in the air at `point` (limb IK, clear of the world).
  bool inAir(ClimbKey& key, int effector, const glm::dvec3& point) const {
    const Config near = key.q;
    return character_.reachHoldNear(key.q, effector, Hold{point, glm::dvec3(0.0)}, &world_, near);
  }

  // Moves `foot` (in the air, hanging) from key `from` up in front of the edge and over it to
  // `end` above the top, appending the keys (the foot going straight between them): below
  // the hip, in front of the face far enough for the toe (it points at the wall), above the
  // edge, over the top. Each posture's swivel nearest the last. The hip flexes at most 120
  // degrees, so the foot never comes nearer the hip than ~0.45 m: the pelvis must be pressed
  // up high above the edge for these to be reachable.
  bool footOntoTop(const ClimbKey& from, int foot, const glm::dvec3& hands, const glm::dvec3& end,
                   std::vector<ClimbKey>& keys, std::vector<int>& straightMover) const {
    Pose pose;
    character_.forwardKinematics(from.q, pose);
    const glm::dvec3 hip = pose[character_.limbRootJoint(foot)];
    const glm::dvec3 side = rightOf();
    const glm::dvec3 level = hands + side * glm::dot(end - hands, side);
    const glm::dvec3 via[] = {hip - kUp * 0.78 + wall_.outward * 0.05, hip - kUp * 0.65 - wall_.outward * 0.12,
                              level + wall_.outward * 0.32 - kUp * 0.15, level + wall_.outward * 0.20 + kUp * 0.10,
                              level + wall_.outward * 0.02 + kUp * 0.14, end};
    ClimbKey along = from;
    for (const glm::dvec3& point : via) {
      if (!inAir(along, foot, point) || !settle(along)) return false;
      keys.push_back(along);
      straightMover.resize(keys.size(), -1);
      straightMover.back() = foot;
    }
    return true;
  }

  // Free feet (or only `only`) hanging below their hips and out from the wall.
  static constexpr std::array<double, 3> kFeetOut{0.3, 0.45, 0.15}, kFeetNearWall{0.15, 0.1, 0.2},
                                         kFeetNearerWall{0.05, 0.05, 0.05}, kFeetBelowHips{0.0, 0.0, 0.0};
  bool hangFeet(ClimbKey& key, int only = -1, const std::array<double, 3>& outs = kFeetOut) const {
    Pose pose;
    character_.forwardKinematics(key.q, pose);
    for (int e : {kLeftFoot, kRightFoot}) {
      if (key.hold[std::size_t(e)] >= 0 || (only >= 0 && e != only)) continue;
      const glm::dvec3 hip = pose[character_.limbRootJoint(e)];
      bool placed = false;
      for (double out : outs)
        for (double down : {0.8, 0.7, 0.6})
          if (!placed) placed = inAir(key, e, hip - kUp * down + wall_.outward * out);
      if (!placed) return false;
    }
    return true;
  }

  // `key`'s free feet hanging near the wall (kFeetNearWall), the body clear; else straight
  // below the hips or nearly (a rung 0.6 m from the face passes between hips 0.4 m out and
  // feet hung 0.15 m out from them: its heels would meet it). Unchanged when false.
  bool hangFeetNearWall(ClimbKey& key) const {
    const ClimbKey unplaced = key;
    for (const std::array<double, 3>& outs : {kFeetNearWall, kFeetNearerWall, kFeetBelowHips}) {
      key = unplaced;
      if (hangFeet(key, -1, outs) && settle(key)) return true;
    }
    key = unplaced;
    return false;
  }

  // Every held limb of `key` on its hold (swivels nearest its posture), the body clear.
  bool settle(ClimbKey& key) const { return settleKey(grasps_, character_, world_, key); }

  const std::vector<GraspPoint>& grasps_;
  const CharacterModel& character_;
  const CollisionWorld& world_;
  const ClimbWall wall_;
  const int pitch_, yaw_, lumbar_;
};

}  // namespace

std::vector<MotionFrame> topOutFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                      const CollisionWorld& world, const ClimbWall& wall, const ClimbKey& hang,
                                      const ClimbKey& stand, Clock::time_point deadline) {
  const TopOut topOut(grasps, character, world, wall);
  std::vector<MotionFrame> frames;
  // (The feet near the wall in more and more of the last rising keys only when no top-out
  // with their usual places is clear.)
  for (int nearWallKeys = 0; nearWallKeys <= kNearWallKeysTried; ++nearWallKeys)
    for (int firstFoot : {kRightFoot, kLeftFoot})
      for (double lean : {0.9, 0.7, 1.1})
        if (frames.empty() && Clock::now() < deadline) frames = topOut.frames(hang, stand, firstFoot, lean, nearWallKeys);
  return frames;
}

std::optional<FoundWall> findClimbWall(const Environment& env) {
  const Scene& scene = env.scene;
  const std::optional<double> startGround = surfaceBelow(*env.collision, scene.startRoot, 3.0);
  const std::optional<double> topGround = surfaceBelow(*env.collision, scene.goalRoot, 3.0);
  if (!startGround || !topGround || *topGround < *startGround + 1.0) return std::nullopt;
  const glm::dvec3 a = horizontal(scene.startRoot), b = horizontal(scene.goalRoot);
  std::optional<FoundWall> found;
  double nearest = HUGE_VAL;
  for (const GraspPoint& g : env.grasps) {
    const glm::dvec3 across = horizontal(g.n);
    if (g.type == GraspType::Load || g.n.y <= 0.0 || std::abs(g.p.y - *topGround) > 0.03 || glm::length(across) < 0.3 ||
        glm::dot(across, scene.startRoot - g.p) <= 0.0)
      continue;
    const double d = distanceToSegment(horizontal(g.p), a, b);
    if (d >= nearest) continue;
    nearest = d;
    found = FoundWall{ClimbWall{glm::normalize(across), g.p.y}, g.p, *startGround, *topGround};
  }
  return found;
}

namespace {

// Walls whose top edge is ahead of `from` on the way to `to`: facing back along the way (a
// climb up) or, `down`, facing along it with the ground under `from` as their top (a climb
// down). The rest as findClimbWallsAhead says.
std::vector<FoundWall> wallsAhead(const Environment& env, const glm::dvec3& from, const glm::dvec3& to, bool down) {
  std::optional<double> here;
  if (down && !(here = surfaceBelow(*env.collision, from, 3.0))) return {};
  glm::dvec3 forward = horizontal(to - from);
  if (glm::length(forward) < 1e-6) return {};
  forward = glm::normalize(forward);
  const double reach = glm::length(horizontal(to - from));
  std::vector<std::pair<double, FoundWall>> edges;  // (along the way, wall), the nearest the way per wall
  std::vector<double> lateral;
  for (const GraspPoint& g : env.grasps) {
    const glm::dvec3 across = horizontal(g.n);
    if (g.type == GraspType::Load || g.n.y <= 0.0 || glm::length(across) < 0.3) continue;
    const glm::dvec3 outward = glm::normalize(across);
    if (glm::dot(outward, down ? forward : -forward) < 0.5) continue;  // facing back along the way (or on)
    const glm::dvec3 offset = horizontal(g.p - from);
    const double along = glm::dot(offset, forward), side = glm::length(offset - along * forward);
    if (along < 0.4 || along > reach + 0.5 || side > kWallAheadLateral) continue;
    // A top to stand on behind the edge, and ground out in front of it 1 m or more lower.
    const std::optional<double> top = surfaceBelow(*env.collision, g.p - outward * 0.3 + kUp * 0.3, 0.6);
    const std::optional<double> foot = surfaceBelow(*env.collision, g.p + outward * 0.8, 4.0);
    if (!top || std::abs(*top - g.p.y) > 0.03 || !foot || g.p.y < *foot + 1.0) continue;
    if (down && std::abs(*top - *here) > 0.05) continue;  // the top is the ground the way stands on
    const FoundWall wall{ClimbWall{outward, g.p.y}, g.p, *foot, *top};
    // One entry per wall: edges within 0.3 m along and of the same height are the same wall.
    std::size_t k = 0;
    while (k < edges.size() && !(std::abs(edges[k].first - along) < 0.3 && std::abs(edges[k].second.topGround - *top) < 0.05)) ++k;
    if (k == edges.size()) edges.push_back({along, wall}), lateral.push_back(side);
    else if (side < lateral[k]) edges[k] = {along, wall}, lateral[k] = side;
  }
  std::stable_sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<FoundWall> out;
  for (const auto& e : edges) out.push_back(e.second);
  return out;
}

}  // namespace

std::vector<FoundWall> findClimbWallsAhead(const Environment& env, const glm::dvec3& from, const glm::dvec3& to) {
  return wallsAhead(env, from, to, false);
}

std::vector<FoundWall> findDownClimbsAhead(const Environment& env, const glm::dvec3& from, const glm::dvec3& to) {
  return wallsAhead(env, from, to, true);
}

namespace {

// The climb's first stance for a pelvis standing at the wall's foot: both feet on the
// ground's load points standOff nearer the wall (as placePelvis places the pelvis).
ClimbStance climbStart(const Environment& env, const FoundWall& found, const ClimbParams& climb, const glm::dvec3& pelvis) {
  const glm::dvec3 right = glm::cross(-found.wall.outward, kUp);
  ClimbStance stance;
  glm::dvec3 feet = pelvis - found.wall.outward * climb.standOff;
  feet.y = found.startGround;
  stance.hold[kLeftFoot] = groundPoint(env.grasps, feet - right * 0.1, found.startGround);
  stance.hold[kRightFoot] = groundPoint(env.grasps, feet + right * 0.1, found.startGround);
  return stance;
}

}  // namespace

std::optional<glm::dvec3> wallFoot(const Environment& env, const CharacterModel& character, const FoundWall& found,
                                   const PlannerParams& params, Clock::time_point searchEnd) {
  const ClimbParams climb;
  const glm::dvec3 right = glm::cross(-found.wall.outward, kUp);
  for (double along : {0.0, 0.2, -0.2, 0.4, -0.4, 0.6, -0.6}) {
    glm::dvec3 p = horizontal(found.edge) + found.wall.outward * 0.8 + right * along;
    p.y = found.startGround + params.guide.walkPelvisHeight;
    const ClimbStance stance = climbStart(env, found, climb, p);
    // Bounded by the search's expansions (ClimbParams::maxExpansions), not by a slice of wall
    // time: which obstacles a route takes must not depend on how loaded the machine is.
    if (stance.hold[kLeftFoot] >= 0 && stance.hold[kRightFoot] >= 0 &&
        !planHoldSequence(env.grasps, character, found.wall, stance, climb, searchEnd).empty())
      return p;
  }
  return std::nullopt;
}

ClimbKey armsAside(const CharacterModel& character, const ClimbKey& key, bool high) {
  ClimbKey out = key;
  for (const char* side : {"l_", "r_"}) {
    const std::string prefix(side);
    const int flexion = coordinateOf(character, prefix + "shoulder_flexion"), abduction = coordinateOf(character, prefix + "shoulder_abduction");
    const int rotation = coordinateOf(character, prefix + "shoulder_rotation"), elbow = coordinateOf(character, prefix + "elbow");
    if (flexion < 0 || abduction < 0 || rotation < 0 || elbow < 0) continue;
    out.q[flexion] = high ? 0.3 : 0.2, out.q[abduction] = high ? 2.7 : 1.5, out.q[rotation] = 0.0, out.q[elbow] = 0.3;
  }
  return out;
}

std::vector<MotionFrame> leadInFrames(const std::vector<GraspPoint>& grasps, const CharacterModel& character,
                                      const CollisionWorld& world, const ClimbWall& wall, const ClimbKey& standing,
                                      bool raiseArms, const glm::dvec3& standPelvis, const ClimbStance& first,
                                      const Config& firstPosture, std::string& failure) {
  std::vector<ClimbKey> leadKeys{standing};
  if (raiseArms) {
    // The walk's hanging arms go up to the climbing body's, out to the sides and overhead on
    // the way (a blend straight up in front would swing the hands into the jugs).
    const ClimbKey armsOut = armsAside(character, standing, false), armsHigh = armsAside(character, standing, true);
    ClimbKey armsUp = standing;
    const Config climbing = climbingBody(character, wall, standPelvis);
    for (int hand : {kLeftHand, kRightHand})
      for (int j : character.limbCoordinates(hand)) armsUp.q[j] = climbing[j];
    // Then straight up overhead (limb IK from the arms high at the sides), then forward a
    // little into the climbing arms.
    ClimbKey overhead = armsHigh;
    Pose pose;
    character.forwardKinematics(armsHigh.q, pose);
    for (int hand : {kLeftHand, kRightHand}) {
      const glm::dvec3 shoulder = pose[character.limbRootJoint(hand)];
      const Config near = overhead.q;
      if (!character.reachHoldNear(overhead.q, hand, Hold{shoulder + kUp * 0.6, glm::dvec3(0.0)}, &world, near))
        return failure = "no way to raise the arms at the wall's foot", std::vector<MotionFrame>{};
    }
    leadKeys.push_back(armsOut);
    leadKeys.push_back(armsHigh);
    leadKeys.push_back(overhead);
    leadKeys.push_back(armsUp);
  }
  // (The pelvis sinking to the climb's first place on the way: a foot 0.3 m ahead is beyond a
  // leg's reach from the standing pelvis.)
  const glm::dvec3 firstPelvis = first.pelvis;
  for (int foot : {kLeftFoot, kRightFoot}) {
    ClimbKey lifted = leadKeys.back(), down = leadKeys.back();
    const double t = foot == kLeftFoot ? 0.0 : 0.5;
    lifted.q = climbingBody(character, wall, glm::mix(standPelvis, firstPelvis, t + 0.25));
    lifted.hold[std::size_t(foot)] = -1;
    const glm::dvec3 mid = 0.5 * (grasps[std::size_t(standing.hold[std::size_t(foot)])].p +
                                  grasps[std::size_t(first.hold[std::size_t(foot)])].p);
    const Config near = leadKeys.back().q;
    down.hold[std::size_t(foot)] = first.hold[std::size_t(foot)];
    if (!character.reachHoldNear(lifted.q, foot, Hold{mid + kUp * 0.10, glm::dvec3(0.0)}, &world, near) ||
        !holdKey(grasps, character, world, lifted, &near) ||
        (down.q = climbingBody(character, wall, glm::mix(standPelvis, firstPelvis, t + 0.5)), false) ||
        !holdKey(grasps, character, world, down, &lifted.q))
      return failure = "no step from the start to the wall's foot", std::vector<MotionFrame>{};
    // The foot first straight up off the ground where it stands (a heel dragged along it
    // would graze it), the body as it was.
    ClimbKey off = leadKeys.back();
    off.hold[std::size_t(foot)] = -1;
    const Config before = off.q;
    if (!character.reachHoldNear(off.q, foot, Hold{grasps[std::size_t(standing.hold[std::size_t(foot)])].p + kUp * 0.08, glm::dvec3(0.0)},
                                 &world, before) ||
        !holdKey(grasps, character, world, off, &before))
      return failure = "no step from the start to the wall's foot", std::vector<MotionFrame>{};
    leadKeys.push_back(off);
    leadKeys.push_back(lifted);
    leadKeys.push_back(down);
  }
  leadKeys.push_back(ClimbKey{firstPosture, first.hold});
  std::size_t k = 0;
  std::optional<std::vector<MotionFrame>> leadIn = keyedChain(grasps, character, world, leadKeys, {}, &k);
  if (!leadIn) {
    if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "lead-in: no blend into key %zu of %zu\n", k, leadKeys.size());
    return failure = "no clear way from the start into the climb", std::vector<MotionFrame>{};
  }
  return std::move(*leadIn);
}

PlanResult planClimbRoute(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                          unsigned long long seed, Clock::time_point searchEnd, Clock::time_point finishEnd,
                          const ProgressSink& progress, const std::string& walkingFailure) {
  const std::optional<FoundWall> found = findClimbWall(env);
  if (!found) throw PlanningFailure(walkingFailure);
  const double out = glm::dot(horizontal(env.scene.startRoot - found->edge), found->wall.outward);
  if (out < 0.4)
    throw PlanningFailure(walkingFailure + "; a wall to climb is only " + std::to_string(out) +
                          " m from the start: too near to stand at its foot (0.4 m)");
  return planClimbLeg(env, character, params, *found, nullptr, seed, searchEnd, finishEnd, progress,
                      walkingFailure + "; climbing the wall: ");
}

PlanResult planClimbLeg(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                        const FoundWall& foundWall, const Motion* arrived, unsigned long long seed,
                        Clock::time_point searchEnd, Clock::time_point finishEnd, const ProgressSink& progress,
                        const std::string& why, std::size_t* walkOnStart, const ClimbGoal* stopOnWall) {
  const auto started = Clock::now();
  const FoundWall* const found = &foundWall;
  const Scene& scene = env.scene;
  const ClimbWall& wall = found->wall;
  const glm::dvec3 right = glm::cross(-wall.outward, kUp);
  const double out = glm::dot(horizontal(scene.startRoot - found->edge), wall.outward);
  if (!arrived && out < 0.4) return unsolvedLeg(seed, why + "the start is too near the wall to stand at its foot", started);
  ClimbParams climb;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  // A leg by the walking planner (to the wall's foot, on from the top); on failure `legFailure`
  // says `what` failed and why, and the result is empty.
  std::string legFailure;
  auto walkLeg = [&](const Environment& leg, const std::string& what) {
    return walkStretch(leg, character, params, seed, searchEnd, finishEnd, progress, what, legFailure);
  };

  // Further out than the wall's foot: the walking planner first, to a standing place 0.8 m out
  // from the face (as the start of a climb from its foot stands) in front of the top edge's
  // hold or beside it (wallFoot). A leg that arrived from another one stands there already:
  // its last frame is the walk there's.
  std::vector<GraspPoint> grasps = env.grasps;  // env's, the walks' footholds appended
  PlanResult walkTo;
  glm::dvec3 standPelvis = scene.startRoot;
  const bool walkFirst = arrived || out > 1.2;
  if (arrived) {
    walkTo.motion.grasps = arrived->grasps;
    walkTo.motion.frames = {arrived->frames.back()};
    grasps = arrived->grasps;
    standPelvis = arrived->frames.back().jointsWorld[0];
  } else if (walkFirst) {
    const std::optional<glm::dvec3> place = wallFoot(env, character, *found, params, searchEnd);
    if (!place) return unsolvedLeg(seed, why + "no standing place at the wall's foot with its holds in reach", started);
    std::unique_ptr<Environment> toFoot = legEnvironment(env, scene.startRoot, *place, 0.1);
    std::optional<PlanResult> walked = walkLeg(*toFoot, "the walk to the wall's foot");
    if (!walked) return unsolvedLeg(seed, why + legFailure, started);
    walkTo = std::move(*walked);
    grasps = walkTo.motion.grasps;
    standPelvis = walkTo.motion.frames.back().jointsWorld[0];
    say("walk to the wall: " + std::to_string(walkTo.motion.frames.size()) + " frames");
  }
  // A leg that arrives on the wall itself (from the bars: SwingToClimb.h), all four limbs on
  // its holds, climbs on from that stance: no lead-in.
  const ClimbKey arrivedKey = arrived ? keyOfFrame(character, arrived->frames.back()) : ClimbKey{};
  const bool onWall = arrived && arrivedKey.hold[kLeftHand] >= 0 && arrivedKey.hold[kRightHand] >= 0 &&
                      arrivedKey.hold[kLeftFoot] >= 0 && arrivedKey.hold[kRightFoot] >= 0;
  ClimbStance start = climbStart(env, *found, climb, standPelvis);
  if (onWall) start.hold = arrivedKey.hold, climb.continuousMoves = true;
  else if (start.hold[kLeftFoot] < 0 || start.hold[kRightFoot] < 0 || start.hold[kLeftHand] >= 0 || start.hold[kRightHand] >= 0)
    return unsolvedLeg(seed, why + "the climb does not start on both feet at the wall's foot", started);
  const std::vector<ClimbStance> stances =
      stopOnWall ? planHoldSequenceTo(grasps, character, wall, start, climb, searchEnd, env.collision.get(), *stopOnWall)
                 : planHoldSequence(grasps, character, wall, start, climb, searchEnd, env.collision.get());
  if (stances.empty()) return unsolvedLeg(seed, why + "no hold sequence up the wall within the time limit", started);
  std::vector<MotionFrame> climbing = climbFrames(grasps, character, wall, *env.collision, stances, climb.moveSteps);
  if (climbing.empty()) return unsolvedLeg(seed, why + "the hold sequence's moves could not be made continuous", started);
  // (climbFrames has no deadline of its own: the limit is checked after it and each part.)
  auto late = [&] { return Clock::now() > finishEnd; };
  const std::string outOfTime = "no path found within the time limit (climbing)";
  if (late()) return unsolvedLeg(seed, why + outOfTime, started);
  say("climb: " + std::to_string(stances.size()) + " stances, " + std::to_string(climbing.size()) + " frames");

  // Stopping on the wall (a climb onto bars over it): no walk on, no top-out.
  std::vector<MotionFrame> toppingOut, walkOnFrames;
  if (!stopOnWall) {
    // The walk on from the top: from a standing place on the top behind the hands. The feet
    // come onto the top no further than kTopFootDepth from the edge (the hip's flexion): a walk
    // that sets off at an angle to the edge has one foot ahead of the other, so its start moves
    // nearer the edge by what that foot is beyond it.
    const ClimbStance& top = stances.back();
    const glm::dvec3 topHands = 0.5 * (grasps[std::size_t(top.hold[kLeftHand])].p + grasps[std::size_t(top.hold[kRightHand])].p);
    std::optional<PlanResult> walkedOn;
    for (double back = 0.30; back > 0.2;) {
      glm::dvec3 standPlace = topHands - wall.outward * back;
      standPlace.y = found->topGround + params.guide.walkPelvisHeight;
      const std::unique_ptr<Environment> onTop = legEnvironment(env, standPlace, scene.goalRoot, scene.goalTolerance);
      std::optional<PlanResult> tried = walkLeg(*onTop, "the walk on from the top");
      if (!tried) break;
      double deepest = 0.0;
      for (const Contact& c : tried->motion.frames.front().contacts)
        deepest = std::max(deepest, glm::dot(horizontal(topHands - tried->motion.grasps[std::size_t(c.grasp)].p), wall.outward));
      const bool first = !walkedOn;
      if (first || deepest <= kTopFootDepth) walkedOn = std::move(tried);
      if (deepest <= kTopFootDepth || !first) break;
      back -= deepest - kTopFootDepth + 0.005;
    }
    if (!walkedOn) return unsolvedLeg(seed, why + legFailure, started);
    PlanResult& walkOn = *walkedOn;
    // Its footholds join the list after the walk there's: its contacts renumbered.
    const std::size_t walkOnBase = grasps.size();
    grasps.insert(grasps.end(), walkOn.motion.grasps.begin() + std::ptrdiff_t(env.grasps.size()), walkOn.motion.grasps.end());
    for (MotionFrame& frame : walkOn.motion.frames)
      for (Contact& c : frame.contacts)
        if (std::size_t(c.grasp) >= env.grasps.size()) c.grasp += int(walkOnBase - env.grasps.size());

    // The top-out, from the last climbing posture into the walk's first.
    ClimbKey hang{configOf(character, climbing.back()), top.hold};
    ClimbKey stand{configOf(character, walkOn.motion.frames.front()), {-1, -1, -1, -1}};
    for (const Contact& c : walkOn.motion.frames.front().contacts) stand.hold[std::size_t(c.effector)] = c.grasp;
    if (stand.hold[kLeftFoot] < 0 || stand.hold[kRightFoot] < 0)
      return unsolvedLeg(seed, why + "the walk on from the top does not start on both feet", started);
    toppingOut = topOutFrames(grasps, character, *env.collision, wall, hang, stand, searchEnd);
    if (late()) return unsolvedLeg(seed, why + outOfTime, started);
    if (toppingOut.empty()) return unsolvedLeg(seed, why + "no clear top-out onto the top of the wall", started);
    say("top-out: " + std::to_string(toppingOut.size()) + " frames");
    walkOnFrames = std::move(walkOn.motion.frames);
  }

  // The lead-in: from the walk there's last posture, or from the start itself (the scene's
  // start root, standing with the feet under the hips) a step of each foot up to the wall;
  // then into the climb's first posture.
  // The lead-in: from the start's own posture (standing with the feet under the hips) or the
  // walk there's last, a step of each foot up to the wall, then into the climb's first posture.
  ClimbKey standing{climbingBody(character, wall, scene.startRoot), {-1, -1, -1, -1}};
  if (onWall) {
    standing = arrivedKey;
  } else if (walkFirst) {
    standing.q = configOf(character, walkTo.motion.frames.back());
    for (const Contact& c : walkTo.motion.frames.back().contacts) standing.hold[std::size_t(c.effector)] = c.grasp;
    // (Its yaw taken the short way round to the wall's: the same joints, a blend that turns
    // less than half a turn.)
    const int yaw = coordinateOf(character, "yaw");
    const double facing = climbingBody(character, wall, standPelvis)[yaw];
    standing.q[yaw] -= 2.0 * kPi * std::round((standing.q[yaw] - facing) / (2.0 * kPi));
  } else {
    glm::dvec3 under = scene.startRoot;
    under.y = found->startGround;
    standing.hold[kLeftFoot] = groundPoint(env.grasps, under - right * 0.1, found->startGround);
    standing.hold[kRightFoot] = groundPoint(env.grasps, under + right * 0.1, found->startGround);
  }
  if (!onWall && (standing.hold[kLeftFoot] < 0 || standing.hold[kRightFoot] < 0 || standing.hold[kLeftHand] >= 0 ||
                  standing.hold[kRightHand] >= 0 || !holdKey(grasps, character, *env.collision, standing)))
    return unsolvedLeg(seed, why + "the start's feet do not stand on the ground under it", started);
  std::string leadFailure;
  std::vector<MotionFrame> leadIn;
  const ClimbKey firstKey{configOf(character, climbing.front()), stances.front().hold};
  if (!onWall)
    leadIn = leadInFrames(grasps, character, *env.collision, wall, standing, walkFirst, standPelvis, stances.front(),
                          firstKey.q, leadFailure);
  else if (arrived->frames.back().q != climbing.front().q)  // (on the wall: a blend into the climb's first posture when it differs)
    leadIn = keyedFrames(grasps, character, *env.collision, standing, firstKey);
  const bool seamless = onWall && arrived->frames.back().q == climbing.front().q;
  if (leadIn.empty() && !seamless) return unsolvedLeg(seed, why + (onWall ? "no clear way into the climb from the wall's holds" : leadFailure), started);

  if (late()) return unsolvedLeg(seed, why + outOfTime, started);
  PlanResult result;
  result.motion = Motion{params.fps, character.skeleton(), grasps, {}};
  Motion& motion = result.motion;
  if (walkFirst) motion.frames = walkTo.motion.frames;
  else motion.frames.push_back(climbFrame(character, standing.q, standing.hold));
  motion.frames.insert(motion.frames.end(), leadIn.begin(), leadIn.end());
  // (The climb's first frame is the lead-in's last: the same posture, on the first stance.)
  motion.frames.insert(motion.frames.end(), climbing.begin() + 1, climbing.end());
  motion.frames.insert(motion.frames.end(), toppingOut.begin(), toppingOut.end());
  if (walkOnStart && !stopOnWall) *walkOnStart = motion.frames.size() - 1;  // the top-out's last frame is the walk's first
  if (!walkOnFrames.empty()) motion.frames.insert(motion.frames.end(), walkOnFrames.begin() + 1, walkOnFrames.end());
  finishLegReport(result, scene, seed, "the walk on from the top ended outside the goal tolerance", started);
  if (stopOnWall) {  // the leg ends on the wall, not at the goal
    result.report.solved = true;
    result.report.failureReason.clear();
  }
  return result;
}

}  // namespace clamber
