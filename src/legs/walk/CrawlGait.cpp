#include "src/legs/walk/CrawlGait.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/geometric.hpp>

#include "src/planner/Contacts.h"

namespace clamber {
namespace {

constexpr double kPi = 3.14159265358979323846;
const glm::dvec3 kUp(0.0, 1.0, 0.0);

glm::dvec3 horizontal(const glm::dvec3& v) { return {v.x, 0.0, v.z}; }
glm::dvec3 leftOf(const glm::dvec3& forward) { return glm::cross(kUp, forward); }
double ease(double u) { return 0.5 - 0.5 * std::cos(kPi * u); }
// +1 for the left limbs (towards leftOf(forward)), -1 for the right.
double lateral(int side) { return side == 0 ? 1.0 : -1.0; }

// The squat with the hands down between walking and crawling: the pelvis `back` behind the
// feet and `height` above the ground, pitched forward, the back bent (lumbar flexion) until
// the hands reach the floor ahead. Tried in this order, most natural first. With the
// ankle's 38 degrees of dorsiflexion and the knee's 135 of flexion, the feet flat need
// the hips 0.15-0.25 m behind them at 0.45-0.55 m.
constexpr double kSquatBack[] = {0.18, 0.22, 0.14, 0.26, 0.1, 0.3};
constexpr double kSquatHeight[] = {0.5, 0.55, 0.45, 0.6, 0.4};
constexpr double kSquatPitch[] = {0.6, 0.75, 0.45};
constexpr double kSquatLumbar[] = {1.2, 1.35, 1.0};

// The crawl posture's trunk and legs (the arms are placed by IK): pelvis pitched forward,
// the back near level, the head in line looking a little ahead; thighs down from the hips
// (turned forward by `kneeAngle` [rad] to keep a knee planted as the pelvis passes), shins
// back and 30 degrees up, feet pointed back.
constexpr double kPitch = 1.3, kLumbar = 0.3, kNeck = -0.2, kHipAbduction = 0.05, kKnee = 2.1;

int coordinateIndex(const CharacterModel& character, const std::string& name) {
  for (int j = 0; j < character.dof(); ++j)
    if (character.coordinateName(j) == name) return j;
  return -1;
}
const SkeletonLink* linkNamed(const Skeleton& skeleton, const std::string& name) {
  for (const SkeletonLink& link : skeleton.links)
    if (link.name == name) return &link;
  return nullptr;
}

Config crawlConfig(const CharacterModel& character, const glm::dvec3& pelvis, const glm::dvec3& forward,
                   const std::array<double, 2>& kneeAngle) {
  Config q = character.modePosture(1, character.standingPose(pelvis, forward));
  const int pitch = coordinateIndex(character, "pitch"), lumbar = coordinateIndex(character, "lumbar_flexion"),
            neck = coordinateIndex(character, "neck_flexion");
  q[pitch] = kPitch;
  q[lumbar] = kLumbar;
  q[neck] = kNeck;
  for (int side = 0; side < 2; ++side) {
    const std::vector<int> leg = character.limbCoordinates(side == 0 ? kLeftFoot : kRightFoot);
    q[leg[0]] = kPitch + kneeAngle[std::size_t(side)];  // the thigh kneeAngle forward of straight down
    q[leg[1]] = kHipAbduction;
    q[leg[2]] = 0.0;
    q[leg[3]] = kKnee;
    q[leg[4]] = character.lower(leg[4]);  // the foot pointed back
    q[leg[5]] = 0.0;
  }
  return q;
}

// [m] a released limb's first move, off its hold: the forearm's 4 cm radius and 1 cm more.
constexpr double kLiftOff = 0.05;

void trace(const char* what, double a, double b, double c, double d) {
  if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "%s (%.2f %.2f %.2f %.2f)\n", what, a, b, c, d);
}

}  // namespace

CrawlShape crawlShape(const CharacterModel& character) {
  CrawlShape shape;
  const Skeleton& skeleton = character.skeleton();
  const SkeletonLink* thigh = linkNamed(skeleton, "l_thigh");
  const double thighRadius = thigh ? thigh->radius : 0.07;
  Pose pose;
  character.forwardKinematics(crawlConfig(character, glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(1, 0, 0), {0.0, 0.0}), pose);
  const double knee = std::min(pose[character.landmarks().knees[0]].y, pose[character.landmarks().knees[1]].y);
  shape.pelvisHeight = 1.0 - knee + thighRadius + shape.kneeClearance;
  const double ground = 1.0 - shape.pelvisHeight;
  for (const SkeletonLink& link : skeleton.links) {
    for (const glm::dvec3& p : {pose[link.from], pose[link.to]}) {
      shape.headroom = std::max(shape.headroom, p.y + link.radius - ground);
      shape.halfWidth = std::max(shape.halfWidth, std::fabs(p.z) + link.radius);
    }
  }
  return shape;
}

struct CrawlPlanner::Limbs {
  std::array<glm::dvec3, 2> hand{};   // hand targets: on the floor while held [left, right]
  std::array<glm::dvec3, 2> knee{};   // planted knee points (their horizontal place counts)
  std::array<double, 2> kneeLift{0.0, 0.0};
};

CrawlPlanner::CrawlPlanner(const Environment& environment, const CharacterModel& character, const CrawlWay& way,
                           std::vector<GraspPoint>& grasps, long& order, std::mt19937_64& random,
                           std::chrono::steady_clock::time_point end)
    : env_(environment), character_(character), way_(way), kin_(character, environment), grasps_(grasps),
      order_(order), random_(random), end_(end), shape_(crawlShape(character)) {
  pitch_ = coordinateIndex(character, "pitch");
  lumbar_ = coordinateIndex(character, "lumbar_flexion");
  neck_ = coordinateIndex(character, "neck_flexion");
  const Skeleton& skeleton = character.skeleton();
  const SkeletonLink* thigh = linkNamed(skeleton, "l_thigh");
  const SkeletonLink* pelvis = linkNamed(skeleton, "l_pelvis");
  const SkeletonLink* clavicle = linkNamed(skeleton, "l_clavicle");
  thigh_ = thigh ? thigh->length : 0.43;
  hipHalfWidth_ = pelvis ? pelvis->length : 0.09;
  shoulderHalfWidth_ = clavicle ? clavicle->length : 0.18;
}

int CrawlPlanner::addGrasp(const Hold& hold) {
  GraspPoint g;
  g.p = hold.point;
  g.n = hold.normal;
  g.type = GraspType::Load;
  grasps_.push_back(g);
  return int(grasps_.size()) - 1;
}

std::optional<Hold> CrawlPlanner::floorAt(const glm::dvec3& near) const {
  const std::optional<double> ground = way_.groundBelow(near.x, near.z, near.y + 0.1);
  if (!ground) return std::nullopt;
  return Hold{glm::dvec3(near.x, *ground, near.z), kUp};
}

bool CrawlPlanner::holdLimbs(Config& q, const std::array<std::optional<Hold>, 4>& holds, const Config* previous) const {
  const CollisionWorld* world = env_.collision.get();
  for (int e = 0; e < kEffectorCount; ++e) {
    const std::optional<Hold>& hold = holds[std::size_t(e)];
    if (!hold) continue;
    if (!(previous ? character_.reachHoldNear(q, e, *hold, world, *previous) : character_.reachHold(q, e, *hold, world))) {
      if (std::getenv("CLAMBER_TRACE")) {
        Pose pose;
        character_.forwardKinematics(q, pose);
        std::fprintf(stderr, "crawl: ik effector %d, %.3f from its limb root\n", e,
                     glm::length(hold->point - pose[character_.limbRootJoint(e)]));
      }
      return false;
    }
  }
  return true;
}

bool CrawlPlanner::finish(const Config& q, const Contacts& contacts, Mode mode, PathNode& out) const {
  if (!character_.withinLimits(q)) {
    if (std::getenv("CLAMBER_TRACE"))
      for (int j = 0; j < character_.dof(); ++j)
        if (q[j] < character_.lower(j) || q[j] > character_.upper(j))
          std::fprintf(stderr, "crawl: limit %s %.3f\n", character_.coordinateName(j).c_str(), q[j]);
    return ++refused_, false;
  }
  out.q = q;
  character_.forwardKinematics(q, out.pose);
  out.contacts = contacts;
  out.mode = mode;
  for (int e = 0; e < kEffectorCount; ++e)
    if (contacts.holds(e) &&
        glm::length(kin_.effectorPosition(out.pose, e) - grasps_[std::size_t(contacts.grasp[std::size_t(e)])].p) > 1e-6)
      return ++refused_, false;
  if (!kin_.collisionFree(out.pose, contacts, 0.0)) {
    if (std::getenv("CLAMBER_TRACE"))
      for (const SkeletonLink& link : character_.skeleton().links)
        if (env_.collision->capsuleClearance(linkCapsule(link, out.pose[link.from], out.pose[link.to], false, false), 0.5f) < 0.0f)
          std::fprintf(stderr, "crawl: collision %s from (%.3f %.3f %.3f) to (%.3f %.3f %.3f)\n", link.name.c_str(),
                       out.pose[link.from].x, out.pose[link.from].y, out.pose[link.from].z, out.pose[link.to].x,
                       out.pose[link.to].y, out.pose[link.to].z);
    return ++refused_, false;
  }
  if (env_.solidsClosed) {
    std::vector<glm::dvec3> joints(out.pose.joints.begin(), out.pose.joints.begin() + out.pose.size);
    std::vector<Capsule> capsules;
    frameCapsules(character_.skeleton(), joints, contacts.list(), capsules);
    for (const Capsule& c : capsules)
      if (env_.collision->insideClosed(c.a) || env_.collision->insideClosed(c.b)) return ++refused_, false;
  }
  return true;
}

bool CrawlPlanner::append(Path& into, const PathNode& node, double limit) const {
  const PathNode& previous = into.back();
  if (maxJointDisplacement(previous.pose, node.pose) > limit) {
    if (std::getenv("CLAMBER_TRACE"))
      for (int j = 0; j < node.pose.size; ++j)
        if (glm::length(node.pose[j] - previous.pose[j]) > limit)
          std::fprintf(stderr, "crawl: jump %s %.3f\n", character_.skeleton().joints[std::size_t(j)].name.c_str(),
                       glm::length(node.pose[j] - previous.pose[j]));
    return ++refused_, false;
  }
  if (!kin_.pathClear(previous.pose, previous.contacts, node.pose, node.contacts)) {
    if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "crawl: tunnel\n");
    return ++refused_, false;
  }
  into.push_back(node);
  return true;
}

// Joint-space interpolation from into.back() to `to`, the held limbs kept on their holds by
// IK at every sample; the pelvis rises by `bump` at mid-way (room for the legs to fold).
// The samples are spaced by what the joints travel (a turning trunk sweeps the hands along
// arcs): a step moving any joint more than 4 cm is halved.
bool CrawlPlanner::move(Path& into, const Config& to, const std::array<std::optional<Hold>, 4>& holds,
                        const Contacts& contacts, Mode mode) const {
  const std::size_t mark = into.size();
  const Config from = into.back().q;
  Pose toPose;
  character_.forwardKinematics(to, toPose);
  const double initial = 1.0 / std::max(2.0, std::ceil(maxJointDisplacement(into.back().pose, toPose) / 0.03));
  for (double bump : {0.0, 0.05, 0.1, 0.16}) {
    bool ok = true;
    double u = 0.0, du = initial;
    while (ok && u < 1.0) {
      const double next = std::min(1.0, u + du);
      Config q = from;
      for (int j = 0; j < character_.dof(); ++j) q[j] = (1 - next) * from[j] + next * to[j];
      q[1] += bump * std::sin(kPi * next);  // coordinate 1: the root's height
      PathNode node;
      ok = holdLimbs(q, holds, &into.back().q) && finish(q, contacts, mode, node);
      if (ok && maxJointDisplacement(into.back().pose, node.pose) > 0.04 && du > 1e-3) {
        du *= 0.5;
        continue;
      }
      ok = ok && append(into, node);
      u = next;
      du = std::min(initial, 2.0 * du);
    }
    if (ok) return true;
    into.resize(mark);
  }
  return false;
}

// The limbs `released` lift off their holds along the holds' normals (the rest held), so
// that the next motion starts clear of the floor.
bool CrawlPlanner::lift(Path& into, const std::vector<int>& released, const std::array<std::optional<Hold>, 4>& held,
                        const Contacts& contacts, Mode mode) const {
  std::array<std::optional<Hold>, 4> holds = held;
  for (int e : released) {
    const GraspPoint& g = grasps_[std::size_t(into.back().contacts.grasp[std::size_t(e)])];
    holds[std::size_t(e)] = Hold{g.p + kLiftOff * g.n, glm::dvec3(0.0)};
  }
  Config q = into.back().q;
  PathNode node;
  return holdLimbs(q, holds, &into.back().q) && finish(q, contacts, mode, node) && append(into, node);
}

bool CrawlPlanner::crawlPose(double s, const Limbs& limbs, const Contacts& contacts, const Config* previous,
                             PathNode& out) const {
  const glm::dvec3 g = way_.point(s), forward = way_.direction(s), left = leftOf(forward);
  std::array<double, 2> angle{};
  double pelvisY = g.y;
  for (int side = 0; side < 2; ++side) {
    const glm::dvec3 hip = g + lateral(side) * hipHalfWidth_ * left;
    const double ahead = glm::dot(horizontal(limbs.knee[std::size_t(side)] - hip), forward);
    const double a = std::asin(std::clamp(ahead / thigh_, -0.7, 0.7));
    angle[std::size_t(side)] = a;
    // The pelvis stands high enough for each knee at its clearance (and a swinging knee's lift).
    pelvisY = std::max(pelvisY, g.y + shape_.pelvisHeight - thigh_ + limbs.kneeLift[std::size_t(side)] + thigh_ * std::cos(a));
  }
  Config q = crawlConfig(character_, glm::dvec3(g.x, pelvisY, g.z), forward, angle);
  std::array<std::optional<Hold>, 4> holds;
  for (int side = 0; side < 2; ++side) {
    const int hand = side == 0 ? kLeftHand : kRightHand;
    holds[std::size_t(hand)] = Hold{limbs.hand[std::size_t(side)], contacts.holds(hand) ? kUp : glm::dvec3(0.0)};
  }
  return holdLimbs(q, holds, previous) && finish(q, contacts, Mode::Crawl, out);
}

bool CrawlPlanner::squatPose(const glm::dvec3& pelvis, const glm::dvec3& forward, double pitch, double lumbar,
                             const std::array<std::optional<Hold>, 4>& holds, const Contacts& contacts, Mode mode,
                             const Config* previous, PathNode& out) const {
  Config q = squatConfig(pelvis, forward, pitch, lumbar);
  return holdLimbs(q, holds, previous) && finish(q, contacts, mode, out);
}

Config CrawlPlanner::squatConfig(const glm::dvec3& pelvis, const glm::dvec3& forward, double pitch, double lumbar) const {
  Config q = character_.standingPose(pelvis, forward);
  q[pitch_] = pitch;
  q[lumbar_] = lumbar;
  q[neck_] = -0.3;  // looking ahead, not at the floor
  for (int hand : {kLeftHand, kRightHand}) {
    const std::vector<int> arm = character_.limbCoordinates(hand);
    q[arm[0]] = 1.2;  // arms reaching forward and down
  }
  return q;
}

bool CrawlPlanner::kneel(Path& path, const std::array<HeldFoot, 2>& feet, double s, Limbs& limbs, double& crawlS,
                         std::string& failure) {
  const glm::dvec3 forward = way_.direction(s), left = leftOf(forward);
  const glm::dvec3 middle = 0.5 * (feet[0].hold.point + feet[1].hold.point);
  const double ground = middle.y;
  Contacts onFeet = path.back().contacts;
  std::array<std::optional<Hold>, 4> feetHeld;
  for (int side = 0; side < 2; ++side) feetHeld[std::size_t(side)] = feet[std::size_t(side)].hold;
  const std::size_t mark = path.size();
  for (double back : kSquatBack)
    for (double height : kSquatHeight)
      for (double pitch : kSquatPitch)
        for (double lumbar : kSquatLumbar) {
          if (std::chrono::steady_clock::now() > end_) {
            failure = "no path found within the time limit (kneeling)";
            return false;
          }
          const glm::dvec3 pelvis = horizontal(middle - back * forward) + glm::dvec3(0.0, ground + height, 0.0);
          // The squat on the feet alone, for where its shoulders are (its arms are placed next).
          PathNode probe;
          probe.q = squatConfig(pelvis, forward, pitch, lumbar);
          if (!holdLimbs(probe.q, feetHeld, &path.back().q) || !character_.withinLimits(probe.q)) {
            trace("kneel: squat refused", back, height, pitch, lumbar);
            continue;
          }
          character_.forwardKinematics(probe.q, probe.pose);
          // The hands go down ahead of the shoulders, shoulder-wide.
          std::array<std::optional<Hold>, 4> all = feetHeld, air = feetHeld;
          bool placed = true;
          for (int side = 0; side < 2 && placed; ++side) {
            const int hand = side == 0 ? kLeftHand : kRightHand;
            const glm::dvec3 shoulder = probe.pose[character_.landmarks().shoulders[std::size_t(side)]];
            const std::optional<Hold> floor = floorAt(horizontal(shoulder) + 0.08 * forward + glm::dvec3(0.0, ground, 0.0));
            placed = floor.has_value();
            if (!placed) break;
            all[std::size_t(hand)] = floor;
            air[std::size_t(hand)] = Hold{floor->point + 0.05 * kUp, glm::dvec3(0.0)};
          }
          if (!placed) continue;
          const std::size_t graspMark = grasps_.size();
          Contacts onAll = onFeet, onHands;
          for (int side = 0; side < 2; ++side) {
            const int hand = side == 0 ? kLeftHand : kRightHand;
            onAll.grasp[std::size_t(hand)] = onHands.grasp[std::size_t(hand)] = addGrasp(*all[std::size_t(hand)]);
            onAll.since[std::size_t(hand)] = onHands.since[std::size_t(hand)] = order_ + 1 + side;
          }
          PathNode above, down;
          bool ok = squatPose(pelvis, forward, pitch, lumbar, air, onFeet, Mode::Walk, &probe.q, above) &&
                    squatPose(pelvis, forward, pitch, lumbar, all, onAll, Mode::Crawl, &above.q, down);
          // Bend down with the hands just above the floor, then put them down.
          if (!ok) trace("kneel: hands down refused", back, height, pitch, lumbar);
          ok = ok && move(path, above.q, feetHeld, onFeet, Mode::Walk);
          if (!ok) trace("kneel: bending down refused", back, height, pitch, lumbar);
          ok = ok && append(path, down, 0.06);
          if (ok) {
            // The feet let go and the knees come down under the hips: the crawl posture
            // holding the same hands, its pelvis where the arms reach them.
            std::array<std::optional<Hold>, 4> handsHeld;
            handsHeld[kLeftHand] = all[kLeftHand];
            handsHeld[kRightHand] = all[kRightHand];
            bool crawling = false;
            for (double shift : {-0.1, -0.05, -0.15, 0.0, -0.2, 0.05, -0.25}) {
              const double sc = s - back + shift;
              Limbs start;
              start.hand = {all[kLeftHand]->point, all[kRightHand]->point};
              for (int side = 0; side < 2; ++side)
                start.knee[std::size_t(side)] = way_.point(sc) + lateral(side) * hipHalfWidth_ * left;
              PathNode crawl;
              if (!crawlPose(sc, start, onHands, &path.back().q, crawl)) continue;
              const std::size_t before = path.size();
              if (lift(path, {kLeftFoot, kRightFoot}, handsHeld, onHands, Mode::Crawl) &&
                  move(path, crawl.q, handsHeld, onHands, Mode::Crawl)) {
                limbs = start;
                crawlS = sc;
                crawling = true;
                break;
              }
              path.resize(before);
            }
            ok = crawling;
            if (!ok) trace("kneel: knees down refused", back, height, pitch, lumbar);
          }
          if (ok) {
            order_ += 2;
            return true;
          }
          path.resize(mark);
          grasps_.resize(graspMark);
        }
  failure = "no way to kneel down onto the hands near " + std::to_string(middle.x) + ", " + std::to_string(middle.z) +
            " (" + std::to_string(refused_) + " postures refused)";
  return false;
}

// One half-cycle: the pelvis from sA to sB along the way while hand `swingHand` and the
// diagonal knee swing forward, to the floor at handS (shoulder-wide) and kneeS (under the
// hip). The hand lifts straight off first and lands straight down last.
bool CrawlPlanner::swingPair(Path& path, Limbs& limbs, int swingHand, double sA, double sB, double handS, double kneeS) {
  const int knee = 1 - swingHand, hand = swingHand == 0 ? kLeftHand : kRightHand;
  const glm::dvec3 forward = way_.direction(sB), left = leftOf(forward);
  const std::optional<Hold> newHand = floorAt(way_.point(handS) + lateral(swingHand) * shoulderHalfWidth_ * left);
  if (!newHand) return false;
  const glm::dvec3 newKnee = way_.point(kneeS) + lateral(knee) * hipHalfWidth_ * left;
  for (double handLift : {0.07, 0.11, 0.15}) {
    const std::size_t mark = path.size();
    const int grasp = addGrasp(*newHand);
    Contacts swinging = path.back().contacts;
    swinging.grasp[std::size_t(hand)] = -1;
    Contacts landed = swinging;
    landed.grasp[std::size_t(hand)] = grasp;
    landed.since[std::size_t(hand)] = order_ + 1;
    const int samples = std::max(12, int(std::ceil((sB - sA) / 0.01)));
    Limbs now = limbs;
    bool ok = true;
    for (int i = 1; i <= samples && ok; ++i) {
      const double u = double(i) / samples;
      now.hand[std::size_t(swingHand)] = limbs.hand[std::size_t(swingHand)] +
                                         ease(u) * (newHand->point - limbs.hand[std::size_t(swingHand)]) +
                                         (kLiftOff + (handLift - kLiftOff) * std::pow(std::sin(kPi * u), 2)) * kUp;
      now.knee[std::size_t(knee)] = limbs.knee[std::size_t(knee)] + ease(u) * (newKnee - limbs.knee[std::size_t(knee)]);
      now.kneeLift[std::size_t(knee)] = 0.02 * std::sin(kPi * u);
      if (i == samples) now.hand[std::size_t(swingHand)] = newHand->point;
      PathNode node;
      ok = crawlPose(sA + u * (sB - sA), now, i == samples ? landed : swinging, &path.back().q, node) && append(path, node);
    }
    if (ok) {
      ++order_;
      now.kneeLift = {0.0, 0.0};
      limbs = now;
      return true;
    }
    path.resize(mark);
    grasps_.resize(std::size_t(grasp));
  }
  return false;
}

bool CrawlPlanner::gait(Path& path, Limbs& limbs, double& s, double sTo, std::string& failure) {
  // The hands' neutral place ahead of the pelvis, as the kneel left them.
  const glm::dvec3 forward0 = way_.direction(s);
  const double handLead = glm::dot(horizontal(0.5 * (limbs.hand[0] + limbs.hand[1]) - way_.point(s)), forward0);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  int swingHand = 0;  // the left hand (and the right knee) first
  double lastLead = 0.0;
  while (s < sTo - 0.01) {
    if (std::chrono::steady_clock::now() > end_) {
      failure = "no path found within the time limit (crawling)";
      return false;
    }
    const double stride = 0.36 + jitter(random_);
    bool done = false;
    for (double scale : {1.0, 0.6, 0.35}) {
      const double sB = std::min(sTo, s + 0.5 * scale * stride), lead = 0.25 * scale * stride;
      if (swingPair(path, limbs, swingHand, s, sB, sB + handLead + lead, sB + lead)) {
        s = sB;
        lastLead = lead;
        done = true;
        break;
      }
    }
    if (!done) {
      failure = "no crawling step from " + std::to_string(way_.point(s).x) + ", " + std::to_string(way_.point(s).z) +
                " (" + std::to_string(refused_) + " postures refused)";
      return false;
    }
    swingHand = 1 - swingHand;
  }
  // The trailing hand and knee come level with the leading ones, ready to stand up.
  if (!swingPair(path, limbs, swingHand, s, s, s + handLead + lastLead, s + lastLead)) {
    failure = "no closing crawl step at " + std::to_string(way_.point(s).x) + ", " + std::to_string(way_.point(s).z);
    return false;
  }
  return true;
}

bool CrawlPlanner::standUp(Path& path, const Limbs& limbs, double s, std::array<HeldFoot, 2>& feet, double& endS,
                           std::string& failure) {
  const glm::dvec3 forward = way_.direction(s), left = leftOf(forward);
  Contacts onHands = path.back().contacts;
  std::array<std::optional<Hold>, 4> handsHeld;
  handsHeld[kLeftHand] = Hold{limbs.hand[0], kUp};
  handsHeld[kRightHand] = Hold{limbs.hand[1], kUp};
  const std::size_t mark = path.size();
  for (double ahead : {0.15, 0.2, 0.1, 0.25, 0.3, 0.05})
    for (double back : kSquatBack)
      for (double height : kSquatHeight)
        for (double pitch : kSquatPitch)
          for (double lumbar : kSquatLumbar) {
            if (std::chrono::steady_clock::now() > end_) {
              failure = "no path found within the time limit (standing up)";
              return false;
            }
            const double sf = s + ahead;
            const glm::dvec3 g = way_.point(sf);
            std::array<std::optional<Hold>, 4> all = handsHeld, air = handsHeld, feetHeld;
            bool placed = true;
            for (int side = 0; side < 2 && placed; ++side) {
              const std::optional<Hold> floor = floorAt(g + lateral(side) * 0.1 * left);
              placed = floor.has_value();
              if (!placed) break;
              all[std::size_t(side)] = feetHeld[std::size_t(side)] = floor;
              air[std::size_t(side)] = Hold{floor->point + 0.05 * kUp, glm::dvec3(0.0)};
            }
            if (!placed) continue;
            const glm::dvec3 pelvis = horizontal(g - back * forward) + glm::dvec3(0.0, g.y + height, 0.0);
            PathNode above;
            if (!squatPose(pelvis, forward, pitch, lumbar, air, onHands, Mode::Crawl, &path.back().q, above)) continue;
            const std::size_t graspMark = grasps_.size();
            Contacts onAll = onHands, onFeet;
            for (int side = 0; side < 2; ++side) {
              onAll.grasp[std::size_t(side)] = onFeet.grasp[std::size_t(side)] = addGrasp(*all[std::size_t(side)]);
              onAll.since[std::size_t(side)] = onFeet.since[std::size_t(side)] = order_ + 1 + side;
            }
            PathNode down, standing;
            Config upright = character_.standingPose(glm::dvec3(g.x, g.y + way_.walkPelvisHeight, g.z), forward);
            for (int hand : {kLeftHand, kRightHand}) upright[character_.limbCoordinates(hand)[0]] = 0.0;  // as walking starts
            bool ok = squatPose(pelvis, forward, pitch, lumbar, all, onAll, Mode::Crawl, &above.q, down) &&
                      holdLimbs(upright, feetHeld, nullptr) && finish(upright, onFeet, Mode::Walk, standing);
            // The feet come forward under the hips, touch down, the hands let go and the
            // body rises over the feet.
            ok = ok && move(path, above.q, handsHeld, onHands, Mode::Crawl) && append(path, down, 0.06) &&
                 lift(path, {kLeftHand, kRightHand}, feetHeld, onFeet, Mode::Walk) &&
                 move(path, standing.q, feetHeld, onFeet, Mode::Walk);
            if (ok) {
              order_ += 2;
              for (int side = 0; side < 2; ++side)
                feet[std::size_t(side)] = HeldFoot{onFeet.grasp[std::size_t(side)], *feetHeld[std::size_t(side)]};
              endS = sf;
              return true;
            }
            path.resize(mark);
            grasps_.resize(graspMark);
          }
  failure = "no way to stand up from the crawl near " + std::to_string(way_.point(s).x) + ", " +
            std::to_string(way_.point(s).z) + " (" + std::to_string(refused_) + " postures refused)";
  return false;
}

bool CrawlPlanner::crawl(Path& path, std::array<HeldFoot, 2>& feet, double sFrom, double sTo, double& endS,
                         std::string& failure) {
  Limbs limbs;
  double s = sFrom;
  if (!kneel(path, feet, sFrom, limbs, s, failure)) return false;
  if (!gait(path, limbs, s, sTo, failure)) return false;
  return standUp(path, limbs, s, feet, endS, failure);
}

}  // namespace clamber
