#include "src/legs/walk/GuidePlanner.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <random>
#include <sstream>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/planner/Contacts.h"
#include "src/legs/walk/CrawlGait.h"
#include "src/planner/Path.h"

namespace clamber {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
const glm::dvec3 kUp(0.0, 1.0, 0.0);
// A change of ground between lattice neighbours above this is a stair's riser, not a slope
// (0.1 m apart: a 27 degree slope changes 0.05 m).
constexpr double kStairStep = 0.05;

glm::dvec3 horizontal(const glm::dvec3& v) { return {v.x, 0.0, v.z}; }
glm::dvec3 leftOf(const glm::dvec3& forward) { return glm::cross(kUp, forward); }  // +y up: up x forward = left

std::string point(const glm::dvec3& p) {
  std::ostringstream s;
  s.precision(3);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

// Where the character can stand and walk: ground probes and the standing body's capsules.
class Walkable {
 public:
  Walkable(const CollisionWorld& world, const GuideParams& p, const CrawlShape& crawl)
      : world_(world), p_(p), crawl_(crawl) {}

  // Height of the first surface met going down from (x, top, z) over `depth`; nothing when
  // there is none, or when `top` is itself inside the surface (a wall, not a floor).
  std::optional<double> groundBelow(double x, double z, double top, double depth) const {
    const glm::vec3 a(static_cast<float>(x), static_cast<float>(top), static_cast<float>(z));
    if (!world_.segmentHits(a, glm::vec3(float(x), float(top - depth), float(z)))) return std::nullopt;
    double free = 0.0, hit = depth;  // [top, top-free] is clear, [top, top-hit] hits
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (free + hit);
      if (world_.segmentHits(a, glm::vec3(float(x), float(top - mid), float(z)))) hit = mid;
      else free = mid;
    }
    if (hit < 1e-3) return std::nullopt;
    return top - hit;
  }
  // The ground of a high step from `from`: more than maxStepRise and at most maxHighStep up
  // or down (nothing when the ground there is within a step, or beyond a high one).
  std::optional<double> highStepGround(double x, double z, double from) const {
    const std::optional<double> g = groundBelow(x, z, from + p_.maxHighStep, 2.0 * p_.maxHighStep);
    if (!g || std::abs(*g - from) <= p_.maxStepRise) return std::nullopt;
    return g;
  }
  // A step's ground, or else a high step's. A tread a high step up comes first: the step
  // probe would start inside its riser's solid and find that solid's underside.
  std::optional<double> stepOrHighGround(double x, double z, double from) const {
    const std::optional<double> high = highStepGround(x, z, from);
    if (high && *high > from) return high;
    const std::optional<double> g = stepGround(x, z, from);
    return g ? g : high;
  }
  // The ground of a step from a place whose ground is at `from`: within maxStepRise up or down.
  std::optional<double> stepGround(double x, double z, double from) const {
    return groundBelow(x, z, from + p_.maxStepRise, 2.0 * p_.maxStepRise);
  }
  // The standing body at pelvis xz over ground y is free: torso and arms, then the legs
  // down to a step's height above the ground.
  bool bodyFree(double x, double z, double ground) const {
    const double pelvis = ground + p_.walkPelvisHeight;
    const Capsule torso{glm::vec3(float(x), float(pelvis + 0.15), float(z)),
                        glm::vec3(float(x), float(pelvis + 0.78), float(z)), float(p_.torsoRadius)};
    const Capsule legs{glm::vec3(float(x), float(pelvis), float(z)),
                       glm::vec3(float(x), float(ground + p_.maxStepRise + p_.legRadius + 0.02), float(z)),
                       float(p_.legRadius)};
    return !world_.capsuleIntersects(torso) && !world_.capsuleIntersects(legs);
  }
  // A crawling body fits at pelvis xz over ground y: a column as wide as the crawling body
  // and as high as its back (the character's crawl posture, CrawlGait.h), its foot a few
  // centimetres above the ground (the knees' floor is the ground itself).
  bool crawlFree(double x, double z, double ground) const {
    const double radius = crawl_.halfWidth;
    const double bottom = ground + radius + 0.03, top = std::max(bottom, ground + crawl_.headroom - radius);
    const Capsule body{glm::vec3(float(x), float(bottom), float(z)), glm::vec3(float(x), float(top), float(z)), float(radius)};
    return !world_.capsuleIntersects(body);
  }
  // Ground on every side within a foot's offset (0.15 m): away from stair sides and edges.
  bool supportedAround(double x, double z, double ground) const {
    constexpr double r = 0.15;
    const double dx[4] = {r, -r, 0, 0}, dz[4] = {0, 0, r, -r};
    for (int i = 0; i < 4; ++i)
      if (!stepGround(x + dx[i], z + dz[i], ground)) return false;
    return true;
  }
  // The ground at (x, z) is level with `ground` (within 3 cm) and free above it.
  bool levelWith(double x, double z, double ground) const {
    const auto at = [&](double y) { return glm::vec3(float(x), float(y), float(z)); };
    return !world_.segmentHits(at(ground + 0.2), at(ground + 0.03)) && world_.segmentHits(at(ground + 0.03), at(ground - 0.03));
  }
  // Level ground from (x, z) along horizontal unit `along` (sense +1) or against it (-1),
  // sampled every 2 cm up to `limit` [m].
  double levelReach(double x, double z, double ground, const glm::dvec3& along, double sense, double limit) const {
    constexpr double kSample = 0.02;
    double reach = 0.0;
    for (double t = kSample; t <= limit + 1e-9; t += kSample) {
      if (!levelWith(x + sense * along.x * t, z + sense * along.z * t, ground)) break;
      reach = t;
    }
    return reach;
  }
  // A step onto (or off) the place at (x, z) along horizontal unit `along` has a tread that
  // holds the feet: along the way through the place, and along each foot's line (stepWidth to
  // either side), the ground stays level for kTreadDepth. With `bothFeet` both foot lines
  // must lie on this tread (the lattice: people take a stair square to it); without, a foot
  // line beside the tread is let be (the straightened way may cross a tread's corner).
  // Wedge treads of a spiral stair are too shallow near the newel, and a way that cuts
  // across them meets them askew; this keeps the way on the walking line.
  bool treadHoldsFeet(double x, double z, double ground, const glm::dvec3& along, bool bothFeet) const {
    constexpr double kTreadDepth = 0.24;
    const glm::dvec3 side = leftOf(along);
    for (const double lateral : {0.0, p_.stepWidth, -p_.stepWidth}) {
      const double lx = x + side.x * lateral, lz = z + side.z * lateral;
      if (!levelWith(lx, lz, ground)) {
        if (lateral == 0.0 || bothFeet) return false;
        continue;  // that foot is beside this tread (its side, or another tread)
      }
      const double back = levelReach(lx, lz, ground, along, -1.0, kTreadDepth);
      if (back + levelReach(lx, lz, ground, along, 1.0, kTreadDepth - back) < kTreadDepth - 1e-9) return false;
    }
    return true;
  }
  // Surface normal at a ground point (from probes around it); up where they disagree.
  glm::dvec3 normalAt(double x, double y, double z) const {
    constexpr double h = 0.04;
    const auto px = groundBelow(x + h, z, y + 0.05, 0.1), mx = groundBelow(x - h, z, y + 0.05, 0.1);
    const auto pz = groundBelow(x, z + h, y + 0.05, 0.1), mz = groundBelow(x, z - h, y + 0.05, 0.1);
    if (!px || !mx || !pz || !mz) return kUp;
    const glm::dvec3 n = glm::cross(glm::dvec3(0, *pz - *mz, 2 * h), glm::dvec3(2 * h, *px - *mx, 0));
    return glm::normalize(n);
  }
  const CollisionWorld& world() const { return world_; }

 private:
  const CollisionWorld& world_;
  const GuideParams& p_;
  CrawlShape crawl_;
};

// ---------------------------------------------------------------------------------------
// Phase 1: the guide.

struct LatticeNode {
  int i = 0, k = 0;
  double ground = 0.0;
  double distance = kInfinity;  // walking wavefront: metres to the goal
  bool crawl = false;           // no standing room here, but crawling room
  signed char supported = -1;   // Walkable::supportedAround, once probed (-1: not yet)
};

// Crawling costs twice its length (a person crawls at about half the walking pace), and
// each change between standing and crawling a metre more: the way stands where it can.
constexpr double kCrawlCost = 2.0, kPostureChangeCost = 1.0;

class GuideSearch {
 public:
  GuideSearch(const Walkable& walkable, const GuideParams& p, const glm::dvec3& origin)
      : walk_(walkable), p_(p), origin_(origin) {}

  glm::dvec3 at(const LatticeNode& n) const {
    return {origin_.x + n.i * p_.lattice, n.ground, origin_.z + n.k * p_.lattice};
  }

  // The walking wavefront from the goal's cell over valid root cells, spread as A* towards
  // the start's cell: each cell's priority is its walking distance to the goal plus its
  // straight horizontal distance to the start (a lower bound: no move is shorter than its
  // span), and the spread stops once the start's cell is settled. The cells on the start's
  // descent then hold their exact walking distance, as with a full Dijkstra, while open
  // ground is not flooded (measured on a 9 m terrain walk: 9,720 cells explored before).
  void spread(double goalGround, const glm::dvec3& goal, double startGround, const glm::dvec3& start,
              std::size_t nodeLimit, const std::function<bool()>& outOfTime) {
    const int gi = int(std::lround((goal.x - origin_.x) / p_.lattice)), gk = int(std::lround((goal.z - origin_.z) / p_.lattice));
    const int si = int(std::lround((start.x - origin_.x) / p_.lattice)), sk = int(std::lround((start.z - origin_.z) / p_.lattice));
    const long long startKey = key(si, sk, startGround);
    auto toStart = [&](int i, int k) { return p_.lattice * std::hypot(double(i - si), double(k - sk)); };
    using Item = std::pair<double, int>;  // (distance + bound to the start, node)
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    const int g = node(gi, gk, goalGround);
    nodes_[std::size_t(g)].distance = 0.0;
    open.push({toStart(gi, gk), g});
    static const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dk[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    const int gapCells = int(std::floor(p_.maxGap / p_.lattice + 1e-9)) + 1;
    int from = g;
    auto relax = [&](int i, int k, double ground, bool crawls, double distance) {
      const int m = node(i, k, ground, crawls);
      if (distance < nodes_[std::size_t(m)].distance) {
        nodes_[std::size_t(m)].distance = distance;
        next_[std::size_t(m)] = from;
        open.push({distance + toStart(i, k), m});
      }
    };
    while (!open.empty() && nodes_.size() < nodeLimit && !outOfTime()) {
      const auto [priority, n] = open.top();
      open.pop();
      const LatticeNode here = nodes_[std::size_t(n)];
      const double d = here.distance;
      if (priority > d + toStart(here.i, here.k) + 1e-12) continue;  // a stale entry
      if (key(here.i, here.k, here.ground) == startKey) return;
      from = n;
      for (int dir = 0; dir < 8; ++dir) {
        // A neighbour cell; along the axes, a gap of up to maxGap is stepped over.
        for (int reach = 1; reach <= (dir < 4 ? gapCells : 1); ++reach) {
          const int i = here.i + reach * di[dir], k = here.k + reach * dk[dir];
          const double x = origin_.x + i * p_.lattice, z = origin_.z + k * p_.lattice;
          const std::optional<double> ground = walk_.stepGround(x, z, here.ground);
          if (!ground) {
            // Over a hole: the body must still be free there, the way continues beyond.
            if (here.crawl || !walk_.bodyFree(x, z, here.ground)) break;
            continue;
          }
          // Standing room, or else (not over a gap) crawling room.
          const bool crawls = !walk_.bodyFree(x, z, *ground);
          if (crawls && (reach > 1 || !walk_.crawlFree(x, z, *ground))) break;
          // A stair step (not a slope's change of ground): both treads hold both feet.
          if (std::abs(*ground - here.ground) > kStairStep) {
            if (crawls || here.crawl) break;  // crawling on level ground only
            const glm::dvec3 along = glm::normalize(glm::dvec3(di[dir], 0.0, dk[dir]));
            if (!walk_.treadHoldsFeet(x, z, *ground, along, true) || !walk_.treadHoldsFeet(at(here).x, at(here).z, here.ground, along, true))
              break;
          }
          // Edges cost extra, so the way keeps the feet off stair sides (a gap's edges are
          // crossed once).
          const int m = node(i, k, *ground, crawls);
          LatticeNode& there = nodes_[std::size_t(m)];
          if (there.supported < 0) there.supported = walk_.supportedAround(x, z, there.ground) ? 1 : 0;
          const double walkCost = reach * p_.lattice * (dir < 4 ? 1.0 : std::sqrt(2.0)) + (reach > 1 ? 0.3 : 0.0) +
                                  (there.supported ? 0.0 : 0.3);
          const double cost = (crawls ? kCrawlCost : 1.0) * walkCost + (crawls != here.crawl ? kPostureChangeCost : 0.0);
          relax(i, k, *ground, crawls, d + cost);
          break;
        }
        if (dir < 4 && !here.crawl) highStep(here, d, di[dir], dk[dir], relax);
      }
    }
  }

  // A high step (issue 10: a game level's 0.4 m risers): along an axis, within
  // kHighStepCells, the first cell whose ground is more than maxStepRise and at most
  // maxHighStep above or below with the body free over it (cells at a riser's foot or edge,
  // where the standing body's leg capsule touches the riser, are passed over), and treads
  // for both feet on both sides. It costs a metre more than its length, so the way
  // takes ordinary stairs where there are any.
  template <class Relax>
  void highStep(const LatticeNode& here, double d, int di, int dk, Relax& relax) {
    const glm::dvec3 along(di, 0.0, dk);
    for (int reach = 1; reach <= kHighStepCells; ++reach) {
      const int i = here.i + reach * di, k = here.k + reach * dk;
      const double x = origin_.x + i * p_.lattice, z = origin_.z + k * p_.lattice;
      const std::optional<double> ground = walk_.highStepGround(x, z, here.ground);
      if (!ground) continue;
      if (!walk_.bodyFree(x, z, *ground)) continue;  // at a riser's foot: the next cell
      if (!walk_.treadHoldsFeet(x, z, *ground, along, true) ||
          !walk_.treadHoldsFeet(at(here).x, at(here).z, here.ground, along, true))
        return;
      relax(i, k, *ground, false, d + reach * p_.lattice + kHighStepCost);
      return;
    }
  }
  static constexpr int kHighStepCells = 3;
  static constexpr double kHighStepCost = 1.0;

  // The cell of a point, when the wavefront reached it.
  std::optional<int> find(const glm::dvec3& p, double ground) const {
    const int i = int(std::lround((p.x - origin_.x) / p_.lattice)), k = int(std::lround((p.z - origin_.z) / p_.lattice));
    auto it = index_.find(key(i, k, ground));
    if (it == index_.end() || !std::isfinite(nodes_[std::size_t(it->second)].distance)) return std::nullopt;
    return it->second;
  }

  // Gradient descent on the wavefront from a cell: each step to the neighbour of lowest
  // distance (the Dijkstra successor is that neighbour).
  // `crawl`, when given, gets which of the cells are crawling places.
  std::vector<glm::dvec3> descend(int from, std::vector<bool>* crawl = nullptr) const {
    std::vector<glm::dvec3> out;
    for (int n = from; n >= 0; n = next_[std::size_t(n)]) {
      out.push_back(at(nodes_[std::size_t(n)]));
      if (crawl) crawl->push_back(nodes_[std::size_t(n)].crawl);
    }
    return out;
  }
  std::size_t size() const { return nodes_.size(); }

 private:
  static long long key(int i, int k, double ground) {
    const long long level = std::lround(ground / 0.05);
    return ((long long)(i + (1 << 20)) << 42) ^ ((long long)(k + (1 << 20)) << 21) ^ (level + (1 << 20));
  }
  int node(int i, int k, double ground, bool crawl = false) {
    const long long id = key(i, k, ground);
    auto it = index_.find(id);
    if (it != index_.end()) return it->second;
    nodes_.push_back({i, k, ground, kInfinity, crawl});
    next_.push_back(-1);
    index_.emplace(id, int(nodes_.size() - 1));
    return int(nodes_.size() - 1);
  }

  const Walkable& walk_;
  const GuideParams& p_;
  glm::dvec3 origin_;
  std::vector<LatticeNode> nodes_;
  std::vector<int> next_;
  std::unordered_map<long long, int> index_;
};

// A straight walk from a to b (ground points) keeps the body free and the ground within
// steps, and lands on b's ground.
bool straightWalkable(const Walkable& walk, const GuideParams& p, const glm::dvec3& a, const glm::dvec3& b) {
  const double length = glm::length(horizontal(b - a));
  const int samples = std::max(1, int(std::ceil(length / 0.05)));
  const glm::dvec3 along = horizontal(b - a) / std::max(length, 1e-9);
  double ground = a.y, gap = 0.0;
  glm::dvec3 previous = a;
  for (int s = 1; s <= samples; ++s) {
    const glm::dvec3 q = a + (b - a) * (double(s) / samples);
    const std::optional<double> g = walk.stepGround(q.x, q.z, ground);
    // A stair step on the way: both treads hold the feet (measured on rooms3d, seeds 1-10:
    // requiring both feet here too made 5 of 10 walks fail at the stair's open side).
    if (g && std::abs(*g - ground) > kStairStep &&
        (!walk.treadHoldsFeet(q.x, q.z, *g, along, false) || !walk.treadHoldsFeet(previous.x, previous.z, ground, along, false)))
      return false;
    previous = q;
    // Both feet have ground beside the way, or neither (a gap across it).
    const glm::dvec3 side = (p.stepWidth + 0.06) * leftOf(along);
    const bool left = walk.stepGround(q.x + side.x, q.z + side.z, ground).has_value();
    const bool right = walk.stepGround(q.x - side.x, q.z - side.z, ground).has_value();
    if (left != right) return false;
    if (g && left) {
      ground = *g;
      gap = 0.0;
    } else if ((gap += length / samples) > p.maxGap) {
      return false;
    }
    if (!walk.bodyFree(q.x, q.z, ground)) return false;
  }
  return std::fabs(ground - b.y) < 0.03;
}

// A straight crawl from a to b (ground points) over level ground with crawling room.
bool straightCrawlable(const Walkable& walk, const glm::dvec3& a, const glm::dvec3& b) {
  const int samples = std::max(1, int(std::ceil(glm::length(horizontal(b - a)) / 0.05)));
  double ground = a.y;
  for (int s = 1; s <= samples; ++s) {
    const glm::dvec3 q = a + (b - a) * (double(s) / samples);
    const std::optional<double> g = walk.stepGround(q.x, q.z, ground);
    if (!g || std::abs(*g - a.y) > kStairStep || !walk.crawlFree(q.x, q.z, *g)) return false;
    ground = *g;
  }
  return std::fabs(ground - b.y) < 0.03;
}

// The descended lattice path pulled straight (farthest shortcut from each point that
// `straight(a, b)` accepts), then its corners cut (Chaikin) where the cut stays accepted.
template <class Straight>
std::vector<glm::dvec3> pullStraight(const Walkable& walk, const std::vector<glm::dvec3>& path, Straight straight) {
  std::vector<glm::dvec3> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && straight(path[i], path[j + 1])) ++j;
    out.push_back(path[j]);
    i = j;
  }
  for (int round = 0; round < 3; ++round) {
    std::vector<glm::dvec3> cut{out.front()};
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      const glm::dvec3 before = out[k] + 0.3 * (out[k - 1] - out[k]), after = out[k] + 0.3 * (out[k + 1] - out[k]);
      const std::optional<double> gb = walk.stepGround(before.x, before.z, out[k].y);
      const std::optional<double> ga = walk.stepGround(after.x, after.z, out[k].y);
      glm::dvec3 b2 = before, a2 = after;
      if (gb) b2.y = *gb;
      if (ga) a2.y = *ga;
      if (gb && ga && straight(cut.back(), b2) && straight(b2, a2) &&
          straight(a2, out[k + 1])) {
        cut.push_back(b2);
        cut.push_back(a2);
      } else {
        cut.push_back(out[k]);
      }
    }
    cut.push_back(out.back());
    out = cut;
  }
  return out;
}

// The guide's corners: the lattice path cut into runs of standing and of crawling places
// (a standing stretch shorter than kShortestStand between two crawls is crawled through:
// standing up for it is not worth two changes of posture), each run pulled straight on its
// own terms. `crawlRanges` gets, per crawling run, the arc length of the last standing
// corner before it and of the first one after it.
constexpr double kShortestStand = 1.0;
std::vector<glm::dvec3> guideCorners(const Walkable& walk, const GuideParams& p, const std::vector<glm::dvec3>& lattice,
                                     std::vector<bool> crawl, std::vector<std::pair<double, double>>& crawlRanges) {
  for (std::size_t i = 0; i < lattice.size();) {
    std::size_t j = i;
    while (j < lattice.size() && crawl[j] == crawl[i]) ++j;
    // The run's length, summed over its neighbouring pairs by iterator: GCC 12 at -O3 read
    // the index form (lattice[k - 1] for k from i + 1) as possibly wrapping and warned
    // (-Waggressive-loop-optimizations); k never passes j <= lattice.size(), so no UB.
    double length = 0.0;
    const auto runEnd = lattice.begin() + long(j);
    for (auto it = lattice.begin() + long(i); it + 1 < runEnd; ++it) length += glm::length(horizontal(*(it + 1) - *it));
    if (!crawl[i] && i > 0 && j < lattice.size() && length < kShortestStand)
      for (std::size_t k = i; k < j; ++k) crawl[k] = true;
    i = j;
  }
  std::vector<glm::dvec3> corners;
  std::vector<std::pair<std::size_t, std::size_t>> crawlCorners;  // first and last corner of each crawl run
  for (std::size_t i = 0; i < lattice.size();) {
    std::size_t j = i;
    while (j < lattice.size() && crawl[j] == crawl[i]) ++j;
    const std::vector<glm::dvec3> run(lattice.begin() + long(i), lattice.begin() + long(j));
    const std::vector<glm::dvec3> pulled =
        crawl[i] ? pullStraight(walk, run, [&](const glm::dvec3& a, const glm::dvec3& b) { return straightCrawlable(walk, a, b); })
                 : pullStraight(walk, run, [&](const glm::dvec3& a, const glm::dvec3& b) { return straightWalkable(walk, p, a, b); });
    if (crawl[i]) crawlCorners.push_back({corners.size(), corners.size() + pulled.size() - 1});
    corners.insert(corners.end(), pulled.begin(), pulled.end());
    i = j;
  }
  std::vector<double> s{0.0};
  for (std::size_t k = 1; k < corners.size(); ++k) s.push_back(s.back() + glm::length(horizontal(corners[k] - corners[k - 1])));
  for (const auto& [first, last] : crawlCorners)
    crawlRanges.push_back({s[first > 0 ? first - 1 : first], s[std::min(last + 1, corners.size() - 1)]});
  return corners;
}

// The guide as a curve of arc length s: ground points, the ground's smoothed height and
// the travel direction.
class Guide {
 public:
  Guide(const Walkable& walk, const std::vector<glm::dvec3>& corners) {
    for (std::size_t i = 0; i < corners.size(); ++i) {
      if (i > 0) {
        const double length = glm::length(horizontal(corners[i] - corners[i - 1]));
        if (length < 1e-6) continue;
        s_.push_back(s_.back() + length);
      } else {
        s_.push_back(0.0);
      }
      points_.push_back(corners[i]);
    }
    // Ground height every 5 cm along the way (holes take the last ground), smoothed over
    // ±0.3 m so the pelvis climbs a stair as a ramp.
    const int n = std::max(2, int(std::ceil(length() / kSample)) + 1);
    std::vector<double> raw(static_cast<std::size_t>(n));
    double last = points_.front().y;
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 q = flat(i * kSample);
      const std::optional<double> g = walk.stepOrHighGround(q.x, q.z, last);
      raw[std::size_t(i)] = last = g ? *g : last;
    }
    raw_ = raw;
    const int window = int(std::lround(0.3 / kSample));
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      int count = 0;
      for (int j = std::max(0, i - window); j <= std::min(n - 1, i + window); ++j, ++count) sum += raw[std::size_t(j)];
      ground_.push_back(sum / count);
    }
  }
  double length() const { return s_.back(); }
  // The largest change of the ground between neighbouring samples over [a, b]: a riser's.
  double largestRise(double a, double b) const {
    const int i0 = std::max(0, int(std::floor(std::min(a, b) / kSample))), i1 = int(std::ceil(std::max(a, b) / kSample));
    double rise = 0.0;
    for (int i = i0 + 1; i <= std::min(i1, int(raw_.size()) - 1); ++i)
      rise = std::max(rise, std::abs(raw_[std::size_t(i)] - raw_[std::size_t(i - 1)]));
    return rise;
  }
  // The first drop of more than `drop` between neighbouring samples over (a, b]: the arc
  // lengths of the last sample above it and the first below it, and the upper height.
  struct Drop {
    double above, below, height;
  };
  std::optional<Drop> firstDrop(double a, double b, double drop) const {
    const int i0 = std::max(0, int(std::floor(a / kSample))), i1 = std::min(int(std::ceil(b / kSample)), int(raw_.size()) - 1);
    for (int i = i0 + 1; i <= i1; ++i)
      if (raw_[std::size_t(i - 1)] - raw_[std::size_t(i)] > drop) return Drop{(i - 1) * kSample, i * kSample, raw_[std::size_t(i - 1)]};
    return std::nullopt;
  }
  // The guide point at s, at its corner heights (linear between corners).
  glm::dvec3 flat(double s) const {
    s = std::clamp(s, 0.0, length());
    const std::size_t i = std::size_t(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
    if (i >= s_.size()) return points_.back();
    if (i == 0) return points_.front();
    const double t = (s - s_[i - 1]) / (s_[i] - s_[i - 1]);
    return points_[i - 1] + t * (points_[i] - points_[i - 1]);
  }
  // The same, continued straight on past the end along the last direction: a rolled step up a
  // slope, short, lands past the goal rather than short of it (StepPlanner::run).
  glm::dvec3 along(double s) const {
    if (s <= length()) return flat(s);
    return flat(length()) + (s - length()) * direction(length());
  }
  double ground(double s) const {
    const double u = std::clamp(s, 0.0, length()) / kSample;
    const std::size_t i = std::min(ground_.size() - 2, std::size_t(u));
    const double t = std::clamp(u - double(i), 0.0, 1.0);
    return (1 - t) * ground_[i] + t * ground_[i + 1];
  }
  // Horizontal unit travel direction at s, averaged over ±0.35 m (turns spread over a step).
  glm::dvec3 direction(double s) const {
    glm::dvec3 d = horizontal(flat(s + 0.35) - flat(s - 0.35));
    if (glm::length(d) < 1e-6) d = horizontal(points_.back() - points_.front());
    if (glm::length(d) < 1e-6) d = glm::dvec3(1, 0, 0);
    return glm::normalize(d);
  }

 private:
  static constexpr double kSample = 0.05;
  std::vector<double> s_;
  std::vector<glm::dvec3> points_;
  std::vector<double> ground_, raw_;
};

// ---------------------------------------------------------------------------------------
// Phase 2: footsteps and postures.

// A trailing foot rolled onto its toe (a rolled step: the heel lifted, as people walk up a
// steep slope). Out of contact, so it bears no weight (the stance foot is the support); it
// pitches toe-down by `pitch` about the surface point under its flat toe joint, the toe
// joint sinking from its flat height as the heel rises, so that the heel's and the toe's
// capsules stay kClearance above the surface: the toe rests on the ground, and the ankle
// needs `pitch` less dorsiflexion than the flat foot (both feet flat on a 25 degree slope
// need about 46 degrees, the humanoid has 38). Sizes from the flat foot's own posture.
class RolledFoot {
 public:
  RolledFoot(const CharacterModel& character, const Pose& flat, int side, const glm::dvec3& normal) : n_(glm::normalize(normal)) {
    const Skeleton& skeleton = character.skeleton();
    const SkeletonEffector& foot = skeleton.effectors[std::size_t(side)];
    const int toe = foot.joint + 1, ankle = skeleton.joints[std::size_t(foot.joint)].parent;
    ankleHeight_ = glm::length(flat[ankle] - flat[foot.joint]);
    toeLength_ = glm::length(flat[toe] - flat[ankle]);
    heelRadius_ = skeleton.links[std::size_t(foot.link)].radius;
    for (const SkeletonLink& link : skeleton.links)
      if (link.to == toe) toeRadius_ = link.radius;
    const glm::dvec3 along = flat[toe] - flat[ankle];
    forward_ = glm::normalize(along - glm::dot(along, n_) * n_);
    pivot = flat[toe] - glm::dot(flat[toe] - flat[foot.joint], n_) * n_;
  }
  // The sole point and normal (the IK's hold) of the foot pitched by `pitch` [rad].
  Hold sole(double pitch) const {
    const double toeHeight = std::clamp(heelRadius_ + kClearance + ankleHeight_ * std::cos(pitch) - toeLength_ * std::sin(pitch),
                                        toeRadius_ + kToeClearance, ankleHeight_);
    const glm::dvec3 footForward = std::cos(pitch) * forward_ - std::sin(pitch) * n_;
    const glm::dvec3 footUp = std::cos(pitch) * n_ + std::sin(pitch) * forward_;
    return Hold{pivot + toeHeight * n_ - toeLength_ * footForward - ankleHeight_ * footUp, footUp};
  }
  // Pitches to try after `pitch` (0: the foot still flat), nearest first, rising before
  // falling: the heel lifts in steps of at most 0.05 rad (under 1 cm of heel travel).
  static std::vector<double> pitchesNear(double pitch) {
    if (pitch == 0.0) return {kLeast, kLeast + 0.05, kLeast + 0.1};
    std::vector<double> out;
    for (double d : {0.0, 0.05, -0.05, 0.1, 0.15, 0.2})
      if (pitch + d >= kLeast && pitch + d <= kMost) out.push_back(pitch + d);
    return out;
  }
  glm::dvec3 pivot{0.0};  // on the surface under the flat foot's toe joint

 private:
  // [m] capsules' clearance; [rad] the least pitch that lifts the heel clear (heel-off's),
  // the most the ankle's plantarflexion allows with the shin upright.
  static constexpr double kClearance = 0.005, kToeClearance = 0.015, kLeast = 0.15, kMost = 0.85;
  glm::dvec3 n_, forward_{1.0, 0.0, 0.0};
  double ankleHeight_ = 0.08, toeLength_ = 0.17, heelRadius_ = 0.02, toeRadius_ = 0.03;
};

struct Foothold {
  int grasp = -1;  // index into the motion's grasps
  double s = 0.0;  // along the guide
  Hold hold;
};

class StepPlanner {
 public:
  StepPlanner(const Environment& env, const CharacterModel& character, const PlannerParams& params,
              const Walkable& walk, const Guide& guide, std::mt19937_64& random, Clock::time_point end)
      : env_(env), character_(character), p_(params.guide), walk_(walk), guide_(guide),
        kin_(character, env), random_(random), end_(end) {
    grasps_ = env.grasps;
    for (int j = 0; j < character.dof(); ++j)
      if (character.coordinateName(j) == "lumbar_flexion") lumbarFlexion_ = j;
  }

  // Plans the whole walk; false with `failure` set when a step finds no valid posture.
  bool run(const glm::dvec3& startRoot, std::string& failure) {
    const double startGround = guide_.ground(0.0);
    startLift_ = startRoot.y - (startGround + p_.walkPelvisHeight);
    // The start stance: both feet beside the pelvis, across the way.
    std::array<Foothold, 2> feet;
    for (int side = 0; side < 2; ++side) {
      std::optional<Foothold> f = foothold(0.0, side, -1.0);
      if (!f)
        throw InputError(env_.scene.path, "start.root: unsupported: no flat ground for the " +
                                              std::string(side == 0 ? "left" : "right") + " foot beside " +
                                              point(guide_.flat(0.0)));
      f->grasp = int(grasps_.size());
      commit(*f);
      feet[std::size_t(side)] = *f;
    }
    Contacts both;
    for (int side = 0; side < 2; ++side) {
      both.grasp[std::size_t(side)] = feet[std::size_t(side)].grasp;
      both.since[std::size_t(side)] = side;
    }
    PathNode first;
    if (!posture(startRoot, guide_.direction(0.0), 0.0, feet, both, -1, glm::dvec3(0.0), first))
      throw InputError(env_.scene.path, "start.root: unsupported: the " + env_.scene.character +
                                            " cannot stand there with both feet on the ground");
    dense_.push_back(first);
    double pelvisS = 0.0;
    int swing = 1;  // the right foot steps first
    // Walking sections end where the guide's next crawl begins (the feet closed there).
    std::size_t nextCrawl = 0;
    auto sectionEnd = [&] {
      return nextCrawl < crawlRanges_.size() ? std::max(pelvisS, crawlRanges_[nextCrawl].first - kKneelLead) : guide_.length();
    };
    double total = sectionEnd_ = sectionEnd();
    std::uniform_real_distribution<double> jitter(-p_.stepLengthJitter, p_.stepLengthJitter);
    for (int step = 0; step < 10000; ++step) {
      if (Clock::now() > end_) {
        failure = "no path found within the time limit";
        return false;
      }
      const Foothold& stance = feet[std::size_t(1 - swing)];
      const Foothold& old = feet[std::size_t(swing)];
      if (nextCrawl < crawlRanges_.size() && old.s >= total - 0.1 && stance.s >= total - 0.1) {
        if (!crawlThrough(feet, pelvisS, crawlRanges_[nextCrawl].second + kStandUpMargin, failure)) return false;
        ++nextCrawl;
        total = sectionEnd_ = sectionEnd();
        swing = 1;
        continue;
      }
      if (old.s >= total - 1e-6 && stance.s >= total - 1e-6) break;
      // Arrived: both feet down with the pelvis well within the goal's tolerance.
      if (nextCrawl == crawlRanges_.size() && glm::length(dense_.back().pose[0] - env_.scene.goalRoot) < 0.5 * env_.scene.goalTolerance &&
          dense_.back().contacts.footCount() == 2)
        break;
      bool done = false;
      const double wanted = closeUpAtDrop(stance, stance.s + p_.stepLength + jitter(random_));
      // Shorter steps first fall back, then longer ones (over a gap); the last step closes
      // the feet at the end. Only when no step keeps both feet flat does the trailing heel
      // lift (takeStep's `roll`), shortest steps first, as people climb a steep slope.
      // Passes: flat-footed steps up to the wanted length, rolled ones, then the longer ones
      // (over a gap) flat and rolled: a long step is for a gap, not for a steep slope.
      const bool shortFirst = highDropAhead(stance, wanted, swing);
      for (const auto& [roll, longer] : {std::pair{false, false}, {true, false}, {false, true}, {true, true}}) {
      if (done) break;
      if (!roll && rolledTrailing_) continue;  // the trailing foot is on its toe: it swings from there
      for (double shrink : roll ? kShortFirst : shortFirst ? kShortFirst : kLongFirst) {
        if ((shrink > 1.0) != longer) continue;
        // A rolled step near the end may land past it (Guide::along), the walk's end being the
        // guide's: a step of at least a short step's length is what the slope allows.
        const bool past = roll && nextCrawl == crawlRanges_.size();
        const double target = std::min(past ? total + p_.stepLength : total, std::max(stance.s, stance.s + shrink * (wanted - stance.s)));
        // (A rolled step, short, ends at the end only when within a short step of it.)
        const double lastLeg = target > total || total - target >= (roll ? 0.05 : 0.15) ? target : total;
        for (const Foothold& next : footholds(lastLeg, swing, stance.s, 3)) {
          // One stair at a time: a step rises or drops at most kMaxFootRise from the stance foot,
          // or a high step's riser and 2 cm where the guide crosses one.
          // A high step is a step-to: the swinging foot itself rises or drops at most one riser
          // (the rear foot comes up beside the lead foot before the next riser).
          const bool high = guide_.largestRise(std::min(stance.s, old.s), next.s) > p_.maxStepRise;
          const double maxRise = high ? p_.maxHighStep + 0.02 : kMaxFootRise;
          if (std::fabs(next.hold.point.y - stance.hold.point.y) > maxRise ||
              (high && std::fabs(next.hold.point.y - old.hold.point.y) > maxRise)) {
            ++stats_.noFoothold;
            continue;
          }
          // Down a high riser the squat goes deeper the further back the pelvis (squatStepDownS).
          const bool highDrop = stance.hold.point.y - next.hold.point.y > p_.maxStepRise;
          for (double squatBack : highDrop ? kSquatBacks : kNoSquat)
            if ((done = takeStep(feet, swing, next, pelvisS, squatBack, roll))) break;
          if (done) break;
        }
        if (done) break;
      }
      }
      if (!done) {
        failure = "no valid step from " + point(stance.hold.point) + " (step " + std::to_string(step) + "; " + statsLine() + ")";
        return false;
      }
      swing = 1 - swing;
    }
    return true;
  }

  // Step lengths tried, as fractions of the wanted step: the wanted one, shorter ones, then
  // longer ones (over a gap); down a high riser the short ones first (highDropAhead).
  static constexpr std::array<double, 7> kLongFirst{1.0, 0.75, 0.5, 0.3, 1.3, 1.55, 1.8};
  static constexpr std::array<double, 7> kShortFirst{0.3, 0.5, 0.75, 1.0, 1.3, 1.55, 1.8};
  // Whether the step from `stance` towards `wanted` goes down a high riser (more than
  // maxStepRise). Then the lead foot lands near the riser's foot: the stance leg squats
  // less deep (squatStepDownS), and the rear foot, stepping to, finds toe room beside it on
  // a tread of 0.5 m (landing 0.3 m out, the rear foot had none: footholds stay 5 cm ahead).
  bool highDropAhead(const Foothold& stance, double wanted, int swing) {
    if (guide_.largestRise(stance.s, wanted) <= p_.maxStepRise) return false;
    const std::optional<Foothold> ahead = foothold(std::min(wanted, sectionEnd_), swing, stance.s);
    return ahead && stance.hold.point.y - ahead->hold.point.y > p_.maxStepRise;
  }

  // Before a high step down the feet close up at its nosing, so the step down's stance
  // foot stands at most 2 cm short of it (squatStepDownS's figures): a stance foot 5 cm
  // short left the lead leg no posture clear of the nosing. So when the step towards
  // `wanted` would cross the nosing from a stance foot more than 4 cm short of it, it ends
  // at the nosing instead (the edge bisected to under 1 cm along the guide).
  double closeUpAtDrop(const Foothold& stance, double wanted) const {
    const std::optional<Guide::Drop> drop = guide_.firstDrop(stance.s, wanted + 0.05, p_.maxStepRise);
    if (!drop) return wanted;
    double above = drop->above, below = drop->below;
    for (int k = 0; k < 3; ++k) {
      const double mid = 0.5 * (above + below);
      const glm::dvec3 c = guide_.flat(mid);
      const std::optional<double> g = walk_.groundBelow(c.x, c.z, drop->height + 0.05, p_.maxStepRise);
      (g ? above : below) = mid;
    }
    const double nosing = above - 0.01;
    return nosing - stance.s > 0.04 ? nosing : wanted;
  }

  // Where the guide crawls: [last standing place, first standing place again] by arc length.
  void setCrawlRanges(std::vector<std::pair<double, double>> ranges) { crawlRanges_ = std::move(ranges); }
  const Path& dense() const { return dense_; }
  const std::vector<GraspPoint>& grasps() const { return grasps_; }
  const ContactKinematics& kinematics() const { return kin_; }
  std::size_t footholds() const { return grasps_.size() - env_.grasps.size(); }

 private:
  // The walk stops kKneelLead before the last standing place (a squat with the hands down
  // reaches 0.6-0.7 m ahead of the pelvis, under the low roof); the crawl goes on until the
  // pelvis is kStandUpMargin past the first standing place again.
  static constexpr double kKneelLead = 0.6, kStandUpMargin = 0.1;
  std::vector<std::pair<double, double>> crawlRanges_;
  double sectionEnd_ = 0.0;

  // Kneels from the closed stance, crawls until the pelvis is at sTo, stands up (CrawlGait.h).
  bool crawlThrough(std::array<Foothold, 2>& feet, double& pelvisS, double sTo, std::string& failure) {
    const CrawlWay way{[this](double s) {
                         glm::dvec3 g = guide_.flat(s);
                         g.y = guide_.ground(s);
                         return g;
                       },
                       [this](double s) { return guide_.direction(s); },
                       [this](double x, double z, double top) { return walk_.groundBelow(x, z, top, 1.0); },
                       guide_.length(), p_.walkPelvisHeight};
    CrawlPlanner crawler(env_, character_, way, grasps_, order_, random_, end_);
    std::array<HeldFoot, 2> held{HeldFoot{feet[0].grasp, feet[0].hold}, HeldFoot{feet[1].grasp, feet[1].hold}};
    double endS = pelvisS;
    step_.active = false;
    if (!crawler.crawl(dense_, held, pelvisS, std::min(sTo, guide_.length()), endS, failure)) return false;
    for (int side = 0; side < 2; ++side)
      feet[std::size_t(side)] = Foothold{held[std::size_t(side)].grasp, endS, held[std::size_t(side)].hold};
    pelvisS = endS;
    return true;
  }

  // Adds a foothold's grasp (a load point on the surface under the heel) to the motion's.
  void commit(const Foothold& f) {
    GraspPoint g;
    g.p = f.hold.point;
    g.n = f.hold.normal;
    g.type = GraspType::Load;
    grasps_.push_back(g);
  }

  // A foothold for `side` near the guide at s: the heel on ground, the foot flat and clear.
  // Searched along the way (back first, so a toe stays clear of a riser ahead).
  std::optional<Foothold> foothold(double s, int side, double notBefore) {
    const std::vector<Foothold> all = footholds(s, side, notBefore, 1);
    if (all.empty()) return std::nullopt;
    return all.front();
  }
  // Up to `count` of them, nearest to s first.
  std::vector<Foothold> footholds(double s, int side, double notBefore, std::size_t count) {
    std::vector<Foothold> out;
    const glm::dvec3 forward = guide_.direction(s);
    const glm::dvec3 across = leftOf(forward) * (side == 0 ? 1.0 : -1.0);
    // Shifts along the way, nearest first, back before forward (a toe stays off a riser).
    static const std::vector<double> shifts = [] {
      std::vector<double> out{0.0};
      for (int k = 1; k <= 10; ++k) {
        out.push_back(-0.02 * k);
        if (k <= 6) out.push_back(0.02 * k);
      }
      return out;
    }();
    for (double shift : shifts) {
      const double at = s + shift;
      if (notBefore >= 0.0 && at < notBefore + 0.05 && at < sectionEnd_ - 1e-6) continue;
      const glm::dvec3 c = guide_.along(at) + p_.stepWidth * across;
      // Near a high step's riser the smoothed ground lies up to half the riser below a tread.
      const double reachUp = guide_.largestRise(at - 0.5, at + 0.5) > p_.maxStepRise ? p_.maxHighStep : p_.maxStepRise;
      const std::optional<double> ground = walk_.groundBelow(c.x, c.z, guide_.ground(at) + reachUp + 0.05, 2 * reachUp + 0.1);
      if (std::getenv("CLAMBER_TRACE_FEET"))
        std::fprintf(stderr, "foothold at s %.3f x %.3f: smoothed %.3f reach %.2f ground %.3f\n", at, c.x, guide_.ground(at), reachUp, ground ? *ground : -9.0);
      if (!ground) {
        ++stats_.footNoGround;
        continue;
      }
      const glm::dvec3 sole(c.x, *ground, c.z);
      const glm::dvec3 normal = walk_.normalAt(sole.x, sole.y, sole.z);
      if (glm::dot(normal, kUp) < std::cos(35.0 * 3.14159265358979 / 180.0)) {
        ++stats_.footSteep;
        continue;
      }
      // The foot posed flat: ankle above the sole, toe ahead; clear of the world.
      const glm::dvec3 ankle = sole + 0.08 * normal;
      // The foot's yaw follows the pelvis, which stands about half a step behind when the
      // foot lands: the toe must be clear in that direction and in the way's.
      bool clear = true;
      for (const glm::dvec3& way : {forward, guide_.direction(at - 0.5 * p_.stepLength)}) {
        const glm::dvec3 toe = ankle + 0.17 * glm::normalize(way - glm::dot(way, normal) * normal);
        const Capsule foot{glm::vec3(ankle), glm::vec3(toe), 0.065f};  // the toe link's 3 cm and 3.5 cm to spare
        clear = clear && !walk_.world().capsuleIntersects(foot);
      }
      if (!clear) {
        ++stats_.footToe;
        continue;
      }
      // Its grasp id is given when a step takes it (commit).
      out.push_back(Foothold{int(grasps_.size()), std::max(at, 0.0), Hold{sole, normal}});
      if (out.size() >= count) break;
    }
    return out;
  }

  double pelvisHeight(double s) const {
    // From the start's height, the pelvis settles to the walking height over the first 0.5 m.
    const double blend = std::clamp(s / 0.5, 0.0, 1.0);
    return guide_.ground(s) + p_.walkPelvisHeight + (1.0 - blend) * startLift_;
  }
  // How far s lies from `from` to `to`, in [0, 1], either way: a high step down's pelvis
  // may travel back (squatStepDownS).
  static double progress(double s, double from, double to) {
    const double span = to - from;
    return std::clamp((s - from) / (span < 0.0 ? span : std::max(1e-9, span)), 0.0, 1.0);
  }
  // The pelvis on the guide at s: the walking height over the smoothed ground, lowered where
  // a foot would be out of reach — of the stance foot's hold and of the swinging foot's
  // reference (its old hold blending into its new one over the step), so the height is
  // continuous across contact changes.
  glm::dvec3 pelvisAt(double s) const {
    const glm::dvec3 g = guide_.along(s);
    glm::dvec3 pelvis(g.x, pelvisHeight(s), g.z);
    if (!step_.active) return pelvis;
    // The swing's progress; a high step down's pelvis may travel back (squatStepDownS), so
    // swingEnd may lie before swingStart.
    const double t = progress(s, step_.swingStart, step_.swingEnd);
    const double ease = 0.5 - 0.5 * std::cos(3.14159265358979 * t);
    const glm::dvec3 left = leftOf(guide_.direction(s));
    const glm::dvec3 swingRef = step_.swingFrom + ease * (step_.swingTo - step_.swingFrom);
    // Up a stair the pelvis stands over the higher foot (its knee bends, the lower leg
    // straightens under the reach caps below), as a person climbs.
    pelvis.y = std::max(pelvis.y, std::max(step_.stance.y, swingRef.y) + p_.walkPelvisHeight);
    for (int side = 0; side < 2; ++side) {
      // A rolled step's trailing foot reaches from its toe until it lifts (RolledFoot), then
      // from its new hold: the heel up, the hip can pass over the stance foot.
      const bool rolledFoot = side == step_.swing && step_.toePivot;
      const glm::dvec3 sole = !rolledFoot ? (side == step_.swing ? swingRef : step_.stance)
                                          : (t > 0.0 ? step_.swingTo : *step_.toePivot);
      const double reach = rolledFoot && t == 0.0 ? kToeReach : kReach;
      const glm::dvec3 hip = pelvis + (side == 0 ? 0.09 : -0.09) * left;
      const double across = glm::length(horizontal(hip - sole));
      const double cap = sole.y + std::sqrt(std::max(0.0, reach * reach - across * across));
      pelvis.y = std::min(pelvis.y, cap);
    }
    pelvis.y -= step_.landingDrop * ease;
    return pelvis;
  }
  static constexpr double kReach = 0.91;
  static constexpr double kMaxFootRise = 0.24;  // [m] between consecutive footholds  // hip to sole, a little short of the straight leg's 0.93 m
  struct StepContext {
    bool active = false;
    int swing = 0;
    glm::dvec3 stance{0.0}, swingFrom{0.0}, swingTo{0.0};
    double swingStart = 0.0, swingEnd = 0.0;
    glm::dvec3 forward{1.0, 0.0, 0.0};              // horizontal travel direction at the step's end
    double pelvisFrom = 0.0, pelvisTo = 0.0;         // pelvis heights at the step's start and end
    std::optional<glm::dvec3> toePivot;              // a rolled step's trailing toe (RolledFoot::pivot)
    double landingDrop = 0.0;                        // [m] a rolled step's pelvis sinks by this to land
  } step_;
  // Rolled steps (takeStep's `roll`): the pelvis lands kRollLanding of the step beyond the
  // stance foot, the weight shift takes kRollShift of the pelvis' travel, the landing pelvis
  // sinks by one of kRollLandingDrops (the first that poses), and the hip reaches at most
  // kToeReach to the rolled foot's toe.
  static constexpr double kRollLanding = 0.05, kRollShift = 0.2, kToeReach = 0.95;
  inline static const std::vector<double> kRollLandingDrops{0.0, 0.02, 0.04, 0.06, 0.08}, kNoDrop{0.0};
  inline static const std::vector<double> kRollLandingRises{0.0, 0.01, 0.02, 0.03};
  // The trailing foot rolled onto its toe at the last landing (and its pitch), if it was.
  std::optional<RolledFoot> rolledTrailing_;
  double rolledPitch_ = 0.0;

  // Down a high riser the trunk leans forward over the squatting stance leg, as a person's
  // does: with the pelvis 0.2-0.3 m behind the stance foot and the trunk upright, the body's
  // centre of mass lay 0.12 m behind the stance sole (measured at each landing, risers3d seed
  // 1). The lean puts it over the sole of the foot at the nosing (the stance foot of the step
  // down, the rear foot of the step-to after it), found from two trial leans (the centre of
  // mass moves about linearly with it); during the step down it grows as the pelvis sinks,
  // and in the step-to it fades as the pelvis comes forward over the lower feet. Elsewhere
  // the standing pose's lean is kept.
  int lumbarFlexion_ = -1;
  static constexpr double kUprightLean = 0.05, kDeepestLean = 0.9;  // [rad]; standingPose's 0.05
  void leanToBalance(Config& q) const {
    if (lumbarFlexion_ < 0 || !step_.active) return;
    const bool down = step_.stance.y - step_.swingTo.y > p_.maxStepRise;
    const bool stepTo = step_.swingFrom.y - step_.stance.y > p_.maxStepRise;
    if (!down && !stepTo) return;
    const glm::dvec3 over = down ? step_.stance : step_.swingFrom;
    double pelvisHeight = 0.0;
    auto offset = [&](double lean) {
      Config trial = q;
      trial[lumbarFlexion_] = lean;
      Pose pose;
      character_.forwardKinematics(trial, pose);
      pelvisHeight = pose[0].y;
      return glm::dot(character_.centreOfMass(pose) - over, step_.forward);
    };
    const double a = offset(kUprightLean), b = offset(0.5);
    double lean = std::fabs(b - a) < 1e-9 ? kUprightLean : kUprightLean + (0.0 - a) * (0.5 - kUprightLean) / (b - a);
    lean = std::clamp(lean, kUprightLean, kDeepestLean);
    // As the pelvis sinks (the step down), fully in the step-to.
    const double sunk = down ? progress(pelvisHeight, step_.pelvisFrom, step_.pelvisTo) : 1.0;
    q[lumbarFlexion_] = kUprightLean + sunk * (lean - kUprightLean);
  }

  // The posture with the pelvis at `root` facing `forward`: held feet on their holds by IK,
  // the swinging foot (if any) at `swingPoint`, arms swinging against the legs.
  // `swingNormal` (zero: level) is the surface the swinging sole is held parallel to.
  bool posture(const glm::dvec3& root, const glm::dvec3& forward, double armSwing, const std::array<Foothold, 2>& feet,
               const Contacts& contacts, int swingFoot, const glm::dvec3& swingPoint, PathNode& out,
               const Config* previous = nullptr, const glm::dvec3& swingNormal = glm::dvec3(0.0)) const {
    return atPelvisHeight(root, previous, [&](const glm::dvec3& pelvis) {
      Config q = character_.standingPose(pelvis, forward);
      if (swingFoot >= 0) {
        const Hold air{swingPoint, swingNormal};
        const CollisionWorld* world = env_.collision.get();
        if (!(previous ? character_.reachHoldNear(q, swingFoot, air, world, *previous)
                       : character_.reachHold(q, swingFoot, air, world)))
          return ++stats_.swingIk, false;
      }
      return finishPosture(q, armSwing, feet, contacts, swingFoot, out, previous);
    });
  }

  // Tries `build` with the pelvis at root's height, moved at most kPelvisRate from the
  // previous posture's (continuity), then a little above or below that where the legs
  // cannot reach or bend that far (a stair, a long step): the pelvis height follows the
  // feet's needs, not only the guide's.
  template <class Build>
  bool atPelvisHeight(const glm::dvec3& root, const Config* previous, Build build) const {
    if (!previous) return build(root);
    Pose before;
    character_.forwardKinematics(*previous, before);
    const double from = before[0].y;
    const double target = std::clamp(root.y, from - kPelvisRate, from + kPelvisRate);
    for (double offset : {0.0, 0.01, -0.01, 0.02, -0.02}) {
      if (build(glm::dvec3(root.x, target + offset, root.z))) return true;
    }
    return false;
  }
  static constexpr double kLevelFoot = 5.0 * 3.14159265358979 / 180.0;  // [rad] a hold this close to level is level
  static constexpr double kPelvisRate = 0.012;  // [m] per dense posture (about 1 cm of travel)

  // The rest of a posture whose swinging leg (if any) is set: arms, held feet by IK, checks.
  bool finishPosture(Config& q, double armSwing, const std::array<Foothold, 2>& feet, const Contacts& contacts,
                     int swingFoot, PathNode& out, const Config* previous = nullptr) const {
    // Arms: the shoulders' flexion (limbCoordinates' first entry per arm) swings them.
    const std::vector<int> leftArm = character_.limbCoordinates(kLeftHand), rightArm = character_.limbCoordinates(kRightHand);
    q[leftArm[0]] = std::clamp(armSwing, character_.lower(leftArm[0]), character_.upper(leftArm[0]));
    q[rightArm[0]] = std::clamp(-armSwing, character_.lower(rightArm[0]), character_.upper(rightArm[0]));
    const CollisionWorld* world = env_.collision.get();
    for (int side = 0; side < 2; ++side) {
      if (side == swingFoot) continue;
      const Hold& hold = feet[std::size_t(side)].hold;
      if (!(previous ? character_.reachHoldNear(q, side, hold, world, *previous) : character_.reachHold(q, side, hold, world))) {
        if (std::getenv("CLAMBER_TRACE")) {
          Pose pose;
          character_.forwardKinematics(q, pose);
          const glm::dvec3 hip = pose[character_.limbRootJoint(side)];
          const glm::dvec3 local = hold.point - hip;
          std::fprintf(stderr, "stance ik side %d hip-sole %.3f (dy %.3f, horizontal %.3f) swing %d\n", side,
                       glm::length(local), local.y, glm::length(horizontal(local)), swingFoot);
        }
        return ++stats_.stanceIk, false;
      }
    }
    leanToBalance(q);
    if (!character_.withinLimits(q)) return ++stats_.limits, false;
    out.q = q;
    character_.forwardKinematics(q, out.pose);
    // In a step's swing samples (continuousPostures_), a posture whose joints leave the
    // previous one's by more than append allows (the stance knee's swivel flipped where its
    // branch ran out of range, crossing a ramp's crest) is refused here, so that
    // atPelvisHeight tries the next pelvis height instead of the step failing. (In the weight
    // shift too, it led other seeds into dead ends on the level top: docs/planner.md.)
    if (previous && continuousPostures_) {
      Pose before;
      character_.forwardKinematics(*previous, before);
      if (maxJointDisplacement(before, out.pose) > kAppendLimit) return ++stats_.jump, false;
    }
    out.contacts = contacts;
    out.mode = Mode::Walk;
    // Exact contact: a held foot's sole on its hold (reachHold's fallback may miss).
    for (int side = 0; side < 2; ++side)
      if (contacts.holds(side) && glm::length(kin_.effectorPosition(out.pose, side) - feet[std::size_t(side)].hold.point) > 1e-6)
        return ++stats_.drift, false;
    if (!kin_.collisionFree(out.pose, contacts, 0.0)) {
      if (std::getenv("CLAMBER_TRACE")) {
        const Skeleton& sk = character_.skeleton();
        for (const SkeletonLink& link : sk.links) {
          const Capsule c = linkCapsule(link, out.pose[link.from], out.pose[link.to], false, false);
          const float clear = env_.collision->capsuleClearance(c, 0.5f);
          if (clear < 0.0f)
            std::fprintf(stderr, "collide swing %d holds %d %d %s %.3f from (%.3f %.3f %.3f) to (%.3f %.3f %.3f)\n", swingFoot, contacts.grasp[0], contacts.grasp[1], link.name.c_str(), clear,
                         out.pose[link.from].x, out.pose[link.from].y, out.pose[link.from].z, out.pose[link.to].x,
                         out.pose[link.to].y, out.pose[link.to].z);
        }
      }
      return ++stats_.collision, false;
    }
    // verify's inside-a-solid test on the capsules' ends, the same rule as verify's (its ray
    // parity can misjudge a point a hair below a face two solids share; such a posture is
    // refused and the pelvis height search moves on by a centimetre).
    if (env_.solidsClosed) {
      std::vector<glm::dvec3> joints(out.pose.joints.begin(), out.pose.joints.begin() + out.pose.size);
      std::vector<Capsule> capsules;
      frameCapsules(character_.skeleton(), joints, contacts.list(), capsules);
      for (const Capsule& c : capsules)
        if (env_.collision->insideClosed(c.a) || env_.collision->insideClosed(c.b)) return ++stats_.inside, false;
    }
    return true;
  }

  // The same with the swinging leg's coordinates given (in joint space) instead of by IK.
  bool swingPosture(const glm::dvec3& root, const glm::dvec3& forward, double armSwing, const std::array<Foothold, 2>& feet,
                    const Contacts& contacts, int swingFoot, const std::array<double, 6>& legCoordinates, PathNode& out,
                    const Config* previous) const {
    return atPelvisHeight(root, previous, [&](const glm::dvec3& pelvis) {
      Config q = character_.standingPose(pelvis, forward);
      const std::vector<int> leg = character_.limbCoordinates(swingFoot);
      for (std::size_t k = 0; k < leg.size(); ++k) q[leg[k]] = legCoordinates[k];
      return finishPosture(q, armSwing, feet, contacts, swingFoot, out, previous);
    });
  }

  // Appends node when it follows into.back() closely (at most `limit` of any joint's
  // travel: lift-off and touchdown are one short move) and no joint's path tunnels.
  static constexpr double kAppendLimit = 0.06;  // [m] a joint's travel between dense postures
  // While set, finishPosture refuses a posture that append would refuse for its jump from
  // `previous` (ContinuousPostures: a step's swing samples).
  bool continuousPostures_ = false;
  struct ContinuousPostures {
    explicit ContinuousPostures(bool& flag) : flag_(flag) { flag_ = true; }
    ~ContinuousPostures() { flag_ = false; }
    ContinuousPostures(const ContinuousPostures&) = delete;
    ContinuousPostures& operator=(const ContinuousPostures&) = delete;
    bool& flag_;
  };
  bool append(std::vector<PathNode>& into, const PathNode& node, double limit = kAppendLimit) const {
    const PathNode& previous = into.back();
    if (maxJointDisplacement(previous.pose, node.pose) > limit) {
      if (std::getenv("CLAMBER_TRACE"))
        for (int j = 0; j < node.pose.size; ++j)
          if (glm::length(node.pose[j] - previous.pose[j]) > 0.06)
            std::fprintf(stderr, "jump %s %.3f at node %zu contacts %d %d -> %d %d\n", character_.skeleton().joints[std::size_t(j)].name.c_str(),
                         glm::length(node.pose[j] - previous.pose[j]), into.size(), previous.contacts.grasp[0],
                         previous.contacts.grasp[1], node.contacts.grasp[0], node.contacts.grasp[1]);
      return ++stats_.jump, false;
    }
    if (!kin_.pathClear(previous.pose, previous.contacts, node.pose, node.contacts)) {
      if (std::getenv("CLAMBER_TRACE"))
        for (int j = 0; j < node.pose.size; ++j)
          if (jointPathCrosses(*env_.collision, previous.pose[j], node.pose[j], false, false, 0.01))
            std::fprintf(stderr, "tunnel %s at node %zu from (%.3f %.3f %.3f) to (%.3f %.3f %.3f)\n",
                         character_.skeleton().joints[std::size_t(j)].name.c_str(), into.size(), previous.pose[j].x,
                         previous.pose[j].y, previous.pose[j].z, node.pose[j].x, node.pose[j].y, node.pose[j].z);
      return ++stats_.tunnel, false;
    }
    into.push_back(node);
    return true;
  }

  // Down a high step's riser (more than maxStepRise) the stance leg squats: the lead foot
  // reaches 0.4 m down while the stance foot stays flat on the upper tread, whose ankle
  // allows 38 degrees of dorsiflexion. Worked by hand (docs/walk3d.md, "High steps"): the
  // stance shin then leans at most 38 degrees with the knee at most 135 degrees bent, which
  // puts the lowest hip about 0.36 m above the stance sole and 0.17 m behind its ankle; with
  // the lead foot 0.1-0.25 m beyond the stance foot it is then within reach. So the pelvis
  // ends such a step `squatBack` (kSquatBacks, nearest first) behind the stance foot, not
  // between the feet (there the stance ankle would need about 75 degrees), travelling back
  // by at most kSquatBackTravel. The same worked by hand: 0.15 m back leaves no posture,
  // 0.2 m a margin of 8-12 cm of hip height, 0.3 m 15-21 cm (a stance foot 0-6 cm short of
  // the nosing, the lead foot 0.10-0.14 m beyond it).
  inline static const std::vector<double> kSquatBacks{0.2, 0.25, 0.3}, kNoSquat{0.0};
  static constexpr double kSquatBackTravel = 0.15;
  double squatStepDownS(const Foothold& stance, double startS, double squatBack) const {
    return std::max({0.0, startS - kSquatBackTravel, stance.s - squatBack});
  }

  // One step: weight shift with both feet down, lift-off, swing, touchdown. The pelvis
  // moves from the middle of the old stance to the middle of the new one.
  // With `roll` (the trailing heel lifted, tried when no flat-footed step exists) the step
  // lands with the pelvis low and just ahead of the stance foot, and its weight shift
  // carries the pelvis on over the stance foot with the trailing foot rolled onto its toe
  // once it can no longer stand flat (rolledFoot): out of contact, the stance foot the one
  // support.
  bool takeStep(std::array<Foothold, 2>& feet, int swing, const Foothold& next, double& pelvisS, double squatBack,
                bool roll = false) {
    const Foothold stance = feet[std::size_t(1 - swing)], old = feet[std::size_t(swing)];
    // The pelvis ends the step between the feet; stepping up it stays nearer the lower foot,
    // so the leading knee can stand over its foot instead of far ahead of the ankle.
    const double rise = std::clamp((next.hold.point.y - stance.hold.point.y) / 0.17, 0.0, 1.0);
    // Up a high step's riser it stays further back, behind the riser until the rear foot
    // comes up: over a lead foot 0.4 m up the knee would need more than the ankle's 38
    // degrees of dorsiflexion with the hips less than 0.2 m behind that foot.
    const double highRise = std::clamp((next.hold.point.y - stance.hold.point.y - p_.maxStepRise) / 0.18, 0.0, 1.0);
    const double startS = pelvisS;
    const bool highDrop = stance.hold.point.y - next.hold.point.y > p_.maxStepRise;
    const double landAt = roll ? kRollLanding : 0.5 - 0.2 * rise - 0.15 * highRise;
    const double endS = highDrop ? squatStepDownS(stance, startS, squatBack)
                                 : std::min(guide_.length(), stance.s + landAt * (next.s - stance.s));
    // The rear foot of a high step down lifts at once: its leg squats at the limit of the
    // ankle's dorsiflexion (squatStepDownS), and a weight shift forward would pass it.
    const bool fromHighDrop = old.hold.point.y - stance.hold.point.y > p_.maxStepRise;
    const double shiftEnd = fromHighDrop ? startS : startS + (roll ? kRollShift : 0.15) * (endS - startS);
    if (std::getenv("CLAMBER_TRACE"))
      std::fprintf(stderr, "step swing %d from %s to %s, stance %s, pelvis s %.3f -> %.3f\n", swing, point(old.hold.point).c_str(),
                   point(next.hold.point).c_str(), point(stance.hold.point).c_str(), startS, endS);
    step_ = StepContext{true, swing, stance.hold.point, old.hold.point, next.hold.point, shiftEnd, endS,
                        glm::normalize(horizontal(guide_.direction(endS))), dense_.back().pose[0].y, 0.0, std::nullopt, 0.0};
    // The trailing foot: rolled already (the last step landed so), or flat, to roll if it must.
    std::optional<RolledFoot> rolled = rolledTrailing_;
    double pitch = rolledTrailing_ ? rolledPitch_ : 0.0;  // the rolled foot's, 0 while it stands flat
    if (roll && !rolled) rolled = RolledFoot(character_, dense_.back().pose, swing, old.hold.normal);
    step_.toePivot = rolled ? std::optional<glm::dvec3>(rolled->pivot) : std::nullopt;
    step_.pelvisTo = pelvisAt(endS).y;
    Contacts both = dense_.back().contacts, single = both;
    single.grasp[std::size_t(swing)] = -1;
    Contacts after = single;
    after.grasp[std::size_t(swing)] = next.grasp;
    after.since[std::size_t(swing)] = ++order_;
    std::array<Foothold, 2> landed = feet;
    landed[std::size_t(swing)] = next;
    const double armFrom = armSwingOf(feet), armTo = armSwingOf(landed);
    auto headingAt = [&](double s) { return guide_.direction(s); };

    std::vector<PathNode> stepNodes{dense_.back()};
    // Weight shift: both feet flat while they can be; with `roll`, then the trailing foot on
    // its toe (its pitch the nearest to the last one that poses: the heel rises smoothly).
    const int shiftSamples = std::max(1, int(std::ceil((shiftEnd - startS) / 0.01)));
    for (int i = 1; i <= shiftSamples; ++i) {
      const double s = startS + (shiftEnd - startS) * i / shiftSamples;
      PathNode node;
      const Config& last = stepNodes.back().q;
      if (pitch == 0.0 && posture(pelvisAt(s), headingAt(s), armFrom, feet, both, -1, glm::dvec3(0.0), node, &last) &&
          append(stepNodes, node))
        continue;
      if (!rolled) return false;
      // Of the pitches near the last, the one whose posture keeps the pelvis nearest the
      // guide's height (the heel rises as the hip does), then the least change.
      const double wantedY = pelvisAt(s).y;
      bool posed = false;
      double best = kInfinity, bestPitch = pitch;
      PathNode bestNode;
      for (double candidate : RolledFoot::pitchesNear(pitch)) {
        const Hold sole = rolled->sole(candidate);
        std::vector<PathNode> trial{stepNodes.back()};
        if (!posture(pelvisAt(s), headingAt(s), armFrom, feet, single, swing, sole.point, node, &last, sole.normal) ||
            !append(trial, node))
          continue;
        // Below the guide's height the heel rises further (the ankle, and so the hip, rises
        // with it); at it, the least change.
        const double below = wantedY - node.pose[0].y;
        const double score = std::fabs(below) + (below > 0.005 ? -0.001 * candidate : 0.001 * std::fabs(candidate - pitch));
        if (score < best) {
          best = score, bestPitch = candidate, bestNode = node;
          posed = true;
        }
      }
      if (std::getenv("CLAMBER_TRACE"))
        std::fprintf(stderr, "roll s %.3f pitch %.2f posed %d pelvis %.3f wanted %.3f\n", s, bestPitch, int(posed),
                     posed ? bestNode.pose[0].y : 0.0, wantedY);
      if (!posed) return false;
      pitch = bestPitch;
      stepNodes.push_back(bestNode);
    }
    // Swing: the foot lifts along the old hold's normal by the heel's radius + 1.5 cm (IK),
    // the leg swings through in joint space with hip and knee flexed by a bump (as a person's
    // swing leg does: no IK in mid-air, so the knee never flips), then the foot comes down
    // along the new hold's normal (IK). The bump grows until the leg is clear.
    constexpr double kLift = 0.035;
    const int kEndSamples = 1;  // one short move: in between the heel would touch the floor unheld
    const std::vector<int> leg = character_.limbCoordinates(swing);
    // Lift-off and touchdown move the foot alone (the pelvis travels during the swing).
    const double sLift = shiftEnd, sDown = endS;
    const glm::dvec3 a = old.hold.point, b = next.hold.point;
    const glm::dvec3 na = old.hold.normal, nb = next.hold.normal;
    auto armAt = [&](double s) {
      const double t = progress(s, shiftEnd, endS);
      return armFrom + (armTo - armFrom) * (0.5 - 0.5 * std::cos(3.14159265358979 * t));
    };
    std::array<Foothold, 2> holdsAfter = feet;
    holdsAfter[std::size_t(swing)] = next;
    // The posture just above the new hold, where the swing in joint space ends.
    // Touchdown first (the foot flat on its hold, the preferred knee), then the posture just
    // above it with the knee nearest to that.
    // Onto a slope the foot comes down already tilted to it, as a person's does (held level
    // until touchdown, its toe would swing 0.1 m in the last move onto a 25 degree slope);
    // onto level ground (within kLevelFoot) it stays level in the air.
    const glm::dvec3 aboveNormal = glm::dot(nb, kUp) < std::cos(kLevelFoot) ? nb : glm::dvec3(0.0);
    PathNode landing, above;
    // The lead foot lands flat. A rolled step lands with the pelvis as high as the lead foot,
    // flat on the slope, allows (the pelvis moves to it over the swing: pelvisAt's
    // landingDrop); where both feet cannot then stand flat, the stance foot rolls onto its
    // toe as the lead foot lands (out of contact: the lead foot takes the support).
    const RolledFoot stanceRoll(character_, dense_.back().pose, 1 - swing, stance.hold.normal);
    Contacts leadOnly = after;
    leadOnly.grasp[std::size_t(1 - swing)] = -1;
    double landedPitch = 0.0;  // the stance foot's roll at landing, 0: flat
    // The stance foot rolling, the pelvis may rise by `landingRise` as the lead foot lands:
    // flat on a 25 degree slope, that foot needs its leg nearly straight above it, higher
    // than the flat stance foot reaches in the last posture of the swing.
    double landingRise = 0.0;
    auto land = [&](double s, const Config* previous, PathNode& out) {
      if (landedPitch == 0.0)
        return posture(pelvisAt(s), headingAt(s), armAt(s), holdsAfter, after, -1, glm::dvec3(0.0), out, previous);
      const Hold sole = stanceRoll.sole(landedPitch);
      return posture(pelvisAt(s) + glm::dvec3(0.0, landingRise, 0.0), headingAt(s), armAt(s), holdsAfter, leadOnly, 1 - swing,
                     sole.point, out, previous, sole.normal);
    };
    bool landingPosed = false;
    std::vector<double> landingPitches{0.0};
    if (roll)
      for (double p : RolledFoot::pitchesNear(0.0)) landingPitches.push_back(p);
    for (double p : landingPitches) {
      landedPitch = p;
      for (double drop : roll ? kRollLandingDrops : kNoDrop) {
        for (double rise : p > 0.0 ? kRollLandingRises : kNoDrop) {
          step_.landingDrop = drop;
          landingRise = rise;
          // The posture just above the new hold, where the swing in joint space ends.
          if ((landingPosed = land(endS, nullptr, landing) &&
                              posture(pelvisAt(sDown), headingAt(sDown), armAt(sDown), feet, single, swing, b + kLift * nb,
                                      above, &landing.q, aboveNormal)))
            break;
        }
        if (landingPosed) break;
      }
      if (landingPosed) break;
    }
    if (landingPosed && std::getenv("CLAMBER_TRACE"))
      std::fprintf(stderr, "landing: centre of mass %.3f m ahead of the stance sole, pelvis %.3f m\n",
                   glm::dot(character_.centreOfMass(landing.pose) - stance.hold.point, step_.forward),
                   glm::dot(landing.pose[0] - stance.hold.point, step_.forward));
    if (!landingPosed) return false;
    const double hipRange = character_.upper(leg[0]), kneeRange = character_.upper(leg[3]);
    // A high step's swing lifts the foot higher still (the toe must clear a 0.4 m riser).
    std::vector<double> bumps{0.5, 0.8, 1.1, 1.4, 1.8};
    // Then (negative) a swing through keyframes above the nosing (highSwing).
    if (std::fabs(b.y - a.y) > p_.maxStepRise) bumps.insert(bumps.end(), {2.3, 2.8, 3.4, -1.0, -2.0, -3.0});
    for (double bump : bumps) {
      std::vector<PathNode> swingNodes = stepNodes;
      bool ok = true;
      // Lift-off: the heel rises as the foot pitches toe-down about its toe (heel-off), far
      // enough that the heel clears the floor; the trailing ankle then needs less
      // dorsiflexion than with the foot kept level.
      // A foot already rolled onto its toe in the weight shift swings from there.
      if (pitch == 0.0) {
        PathNode node;
        const double s0 = shiftEnd;
        ok = posture(pelvisAt(s0), headingAt(s0), armAt(s0), feet, both, -1, glm::dvec3(0.0), node, &swingNodes.back().q) &&
             append(swingNodes, node);
        const glm::dvec3 toeward = glm::normalize(horizontal(headingAt(s0)));
        bool lifted = false;
        for (double pitch : {0.15, 0.2, 0.25, 0.35}) {
          if (!ok) break;
          // The sole point turns about the toe joint (0.17 ahead, at the ankle's height).
          const glm::dvec3 toe = a + 0.17 * toeward + 0.08 * na;
          const glm::dvec3 heel = toe + std::cos(pitch) * (-0.17 * toeward - 0.08 * na) +
                                  std::sin(pitch) * (0.17 * na - 0.08 * toeward) ;
          const glm::dvec3 tilted = std::cos(pitch) * na + std::sin(pitch) * toeward;
          PathNode up;
          const Config& last = swingNodes.back().q;
          const bool posed = atPelvisHeight(pelvisAt(s0), &last, [&](const glm::dvec3& pelvis) {
            Config q = character_.standingPose(pelvis, headingAt(s0));
            if (!character_.reachHoldNear(q, swing, Hold{heel, tilted}, env_.collision.get(), last))
              return ++stats_.swingIk, false;
            return finishPosture(q, armAt(s0), feet, single, swing, up, &last);
          });
          if (posed && append(swingNodes, up, 0.09)) {
            lifted = true;
            break;
          }
        }
        ok = ok && lifted;
      }
      if (!ok) continue;
      if (bump < 0.0 && !highSwing(swingNodes, feet, single, swing, a, b + kLift * nb, -bump, sLift, sDown, above.q, armAt))
        continue;
      // Through the air in joint space.
      const Config liftQ = swingNodes.back().q;
      const int baseSamples = std::max(8, int(std::ceil((sDown - sLift) / 0.01)) + int(std::ceil(glm::length(b - a) / 0.012)));
      // The high bumps move the leg faster: more samples, so no joint jumps (ordinary ones unchanged).
      const int samples = bump > 1.8 ? int(std::ceil(baseSamples * bump / 1.4)) : baseSamples;
      for (int i = 1; i <= samples && ok && bump > 0.0; ++i) {
        const ContinuousPostures continuity(continuousPostures_);
        const double u = double(i) / samples;
        const double s = sLift + (sDown - sLift) * u;
        // The knee folds first (the foot rises and leaves the riser ahead), the hip follows.
        const double ease = 0.5 - 0.5 * std::cos(3.14159265358979 * u);
        const double kneeLift = std::sin(3.14159265358979 * std::pow(u, 0.7)), hipLift = std::sin(3.14159265358979 * u);
        const double lift = kneeLift;
        std::array<double, 6> coordinates{};
        for (std::size_t k = 0; k < leg.size(); ++k)
          coordinates[k] = (1 - ease) * liftQ[leg[k]] + ease * above.q[leg[k]];
        coordinates[0] = std::min(hipRange, coordinates[0] + 0.35 * bump * hipLift);   // hip flexion
        coordinates[3] = std::min(kneeRange, coordinates[3] + 0.8 * bump * lift);   // knee
        // The ankle lifts the toe against the knee's bend, so the toe clears a nosing.
        coordinates[4] = std::clamp(coordinates[4] + 0.6 * bump * lift, character_.lower(leg[4]), character_.upper(leg[4]));
        PathNode node;
        ok = swingPosture(pelvisAt(s), headingAt(s), armAt(s), feet, single, swing, coordinates, node, &swingNodes.back().q) &&
             append(swingNodes, node);
      }
      if (!ok) continue;
      // Touchdown.
      for (int i = 1; i <= kEndSamples && ok; ++i) {
        const double s = sDown + (endS - sDown) * i / kEndSamples;
        PathNode node;
        if (i == kEndSamples)
          ok = land(s, &landing.q, node);
        else
          ok = posture(pelvisAt(s), headingAt(s), armAt(s), feet, single, swing, b + (kLift * (kEndSamples - i) / kEndSamples) * nb,
                       node, &swingNodes.back().q);
        ok = ok && append(swingNodes, node, 0.09);
      }
      if (!ok) continue;  // the nodes were collected apart: nothing to undo
      dense_.insert(dense_.end(), swingNodes.begin() + 1, swingNodes.end());  // [0] is dense_.back()
      commit(next);
      feet[std::size_t(swing)] = next;
      pelvisS = endS;
      if (landedPitch > 0.0) rolledTrailing_ = stanceRoll;
      else rolledTrailing_.reset();
      rolledPitch_ = landedPitch;
      return true;
    }
    return false;
  }

  // A high step's swing (a riser of more than maxStepRise between a and b): the sole is put
  // by IK at a few keyframes only — straight up from its lift-off to above the higher hold
  // plus clearance, then over the riser's nosing, then at `aboveQ`'s posture over the new
  // hold — and the leg moves between keyframes in joint space. IK at every sample moved
  // the knee between swivel choices (joints jumping more than 6 cm); each keyframe's IK
  // starts from the previous keyframe's posture, and between keyframes the joints
  // interpolate, so the knee's circle stays continuous. `level` (1, 2, 3) raises the
  // clearance. Appends to `nodes` (whose last is the lift-off posture); false if refused.
  template <class ArmAt>
  bool highSwing(std::vector<PathNode>& nodes, const std::array<Foothold, 2>& feet, const Contacts& single, int swing,
                 const glm::dvec3& from, const glm::dvec3& to, double level, double sLift, double sDown,
                 const Config& aboveQ, ArmAt armAt) const {
    auto headingAt = [&](double s) { return guide_.direction(s); };
    const double top = std::max(from.y, to.y) + 0.04 + 0.04 * level;
    const glm::dvec3 run = horizontal(to - from);
    // Sole points: up over its own hold (a little forward), then over the middle of the way.
    const std::array<glm::dvec3, 2> points{glm::dvec3(from.x, top, from.z) + 0.15 * run,
                                           glm::dvec3(from.x, top, from.z) + 0.55 * run};
    const std::array<double, 2> at{0.35, 0.7};  // where each keyframe lies between sLift and sDown
    std::vector<Config> keys;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double s = sLift + (sDown - sLift) * at[k];
      PathNode key;
      const Config& near = keys.empty() ? nodes.back().q : keys.back();
      // The foot may hang toe-down (its sole parallel to a plane tilted forward by `pitch`):
      // held level, a foot high behind the hip needs more dorsiflexion than the ankle's 38°.
      const glm::dvec3 toeward = glm::normalize(horizontal(headingAt(s)));
      bool posed = false;
      for (double pitch : {0.0, 0.3, 0.6, 0.9, 1.2}) {
        const glm::dvec3 tilt = std::cos(pitch) * kUp + std::sin(pitch) * toeward;
        const glm::dvec3 point = points[k] + glm::dvec3(0.0, 0.17 * std::sin(pitch), 0.0);
        // The pelvis where the guide has it at s (not within a step of `near`'s height: the
        // keyframe lies far along the swing); the knee's swivel nearest to `near`'s.
        for (double offset : {0.0, 0.03, -0.03, 0.06}) {
          Config q = character_.standingPose(pelvisAt(s) + glm::dvec3(0.0, offset, 0.0), headingAt(s));
          const Hold air{point, pitch > 0.0 ? tilt : glm::dvec3(0.0)};
          if (!character_.reachHoldNear(q, swing, air, env_.collision.get(), near)) {
            ++stats_.swingIk;
            continue;
          }
          if ((posed = finishPosture(q, armAt(s), feet, single, swing, key, &near))) break;
        }
        if (posed) break;
      }
      if (!posed) {
        if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "high level %g key %zu refused at (%.3f %.3f %.3f)\n", level, k, points[k].x, points[k].y, points[k].z);
        return false;
      }
      keys.push_back(key.q);
    }
    keys.push_back(aboveQ);
    const std::vector<int> leg = character_.limbCoordinates(swing);
    double uFrom = 0.0;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const Config legFrom = nodes.back().q;
      const double uTo = k < at.size() ? at[k] : 1.0;
      int samples = 1;
      for (int coordinate : leg) samples = std::max(samples, int(std::ceil(std::fabs(keys[k][coordinate] - legFrom[coordinate]) / 0.03)));
      samples = std::max(samples, int(std::ceil((uTo - uFrom) * (sDown - sLift) / 0.01)));
      for (int i = 1; i <= samples; ++i) {
        const double t = double(i) / samples, u = uFrom + (uTo - uFrom) * t;
        const double s = sLift + (sDown - sLift) * u;
        std::array<double, 6> coordinates{};
        for (std::size_t c = 0; c < leg.size(); ++c) coordinates[c] = (1 - t) * legFrom[leg[c]] + t * keys[k][leg[c]];
        PathNode node;
        if (!swingPosture(pelvisAt(s), headingAt(s), armAt(s), feet, single, swing, coordinates, node, &nodes.back().q) ||
            !append(nodes, node)) {
          if (std::getenv("CLAMBER_TRACE")) std::fprintf(stderr, "high level %g segment %zu refused at t %.3f\n", level, k, t);
          return false;
        }
      }
      uFrom = uTo;
    }
    return true;
  }

  // The arms swing against the legs: the left arm forward while the right foot leads.
  double armSwingOf(const std::array<Foothold, 2>& feet) const {
    return 0.25 * std::clamp((feet[1].s - feet[0].s) / std::max(0.1, p_.stepLength), -1.0, 1.0);
  }

  const Environment& env_;
  const CharacterModel& character_;
  const GuideParams& p_;
  const Walkable& walk_;
  const Guide& guide_;
  ContactKinematics kin_;
  std::mt19937_64& random_;
  Clock::time_point end_;
  std::vector<GraspPoint> grasps_;
  Path dense_;
  struct Stats {
    long stanceIk = 0, swingIk = 0, limits = 0, drift = 0, collision = 0, jump = 0, tunnel = 0, noFoothold = 0;
    long footNoGround = 0, footSteep = 0, footToe = 0, inside = 0;
  };
  mutable Stats stats_;

 public:
  std::string statsLine() const {
    std::ostringstream s;
    s << "inside " << stats_.inside << ", stance ik " << stats_.stanceIk << ", swing ik " << stats_.swingIk << ", limits " << stats_.limits << ", drift "
      << stats_.drift << ", collision " << stats_.collision << ", jump " << stats_.jump << ", tunnel " << stats_.tunnel
      << ", rise " << stats_.noFoothold << "; footholds: no ground " << stats_.footNoGround << ", steep " << stats_.footSteep
      << ", toe " << stats_.footToe;
    return s.str();
  }

 private:
  double startLift_ = 0.0;
  long order_ = 2;
};

}  // namespace

// Path.h. Frames picked, not blended: each dense posture is exact, so contacts hold exactly.
Path evenFrames(const Path& dense, double frameStep) {
  Path frames{dense.front()};
  for (std::size_t i = 1; i < dense.size(); ++i) {
    const bool change = dense[i].contacts != dense[i - 1].contacts;
    const bool nextChanges = i + 1 < dense.size() && dense[i + 1].contacts != dense[i].contacts;
    if (change || nextChanges || i + 1 == dense.size() ||
        maxJointDisplacement(frames.back().pose, dense[i + 1].pose) > frameStep)
      frames.push_back(dense[i]);
  }
  return frames;
}

PlanResult planAlongGuide(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                          unsigned long long seed, Clock::time_point searchEnd, Clock::time_point finishEnd,
                          const ProgressSink& progress) {
  return planAlongGuideFrom(env, character, params, seed, env.scene.startRoot, searchEnd, finishEnd, progress);
}

PlanResult planAlongGuideFrom(const Environment& env, const CharacterModel& character, const PlannerParams& params,
                              unsigned long long seed, const glm::dvec3& startRoot, Clock::time_point searchEnd,
                              Clock::time_point finishEnd, const ProgressSink& progress) {
  const auto started = Clock::now();
  const GuideParams& p = params.guide;
  Scene scene = env.scene;
  scene.startRoot = startRoot;
  const CrawlShape crawl = crawlShape(character);
  Walkable walk(*env.collision, p, crawl);
  if (std::getenv("CLAMBER_TRACE"))
    std::fprintf(stderr, "crawl shape: pelvis %.3f, headroom %.3f, half width %.3f m\n", crawl.pelvisHeight,
                 crawl.headroom, crawl.halfWidth);
  std::mt19937_64 random(seed);

  // The start: ground within a standing leg's reach under the pelvis.
  // The highest: the leg straight under the hip, less a centimetre (the knee cannot lock).
  const double highest = character.limbLength(kLeftFoot) - 0.01, lowest = p.walkPelvisHeight - 0.25;
  const std::optional<double> startGround = walk.groundBelow(scene.startRoot.x, scene.startRoot.z, scene.startRoot.y, 3.0);
  if (!startGround || scene.startRoot.y - *startGround > highest || scene.startRoot.y - *startGround < lowest) {
    std::ostringstream line;
    line.precision(3);
    if (!startGround) line << "start.root: unsupported: no ground within 3 m below the pelvis";
    else
      line << "start.root: unsupported: the pelvis is " << scene.startRoot.y - *startGround << " m above the ground at "
           << point(glm::dvec3(scene.startRoot.x, *startGround, scene.startRoot.z)) << "; " << scene.character
           << " stands with its pelvis " << lowest << "-" << highest << " m above it";
    throw InputError(scene.path, line.str());
  }
  if (!walk.bodyFree(scene.startRoot.x, scene.startRoot.z, *startGround))
    throw InputError(scene.path, "start.root: the standing " + scene.character + " collides with the environment there");
  const std::optional<double> goalGround = walk.groundBelow(scene.goalRoot.x, scene.goalRoot.z, scene.goalRoot.y, 3.0);
  if (!goalGround) throw PlanningFailure("goal: no ground within 3 m below goal.root to walk to");

  // Phase 1: the walking wavefront from the goal, then descent from the start.
  // The lattice is offset from the start by a few millimetres, so that guide corners do not
  // fall on round coordinates level with a mesh's faces and edges (where a ray-parity inside
  // test, as verify's, is unreliable).
  GuideSearch search(walk, p, scene.startRoot + glm::dvec3(0.0037, 0.0, 0.0061));
  auto outOfTime = [&] { return Clock::now() > searchEnd; };
  search.spread(*goalGround, scene.goalRoot, *startGround, scene.startRoot, 4000000, outOfTime);
  const std::optional<int> startCell = search.find(scene.startRoot, *startGround);
  if (!startCell) {
    if (outOfTime()) {
      PlanResult result;
      result.report.seed = seed;
      result.report.failureReason = "no path found within the time limit (guide)";
      return result;
    }
    throw PlanningFailure("the goal cannot be reached walking from the start (no walkable route: " +
                          std::to_string(search.size()) + " standing places explored from the goal)");
  }
  std::vector<bool> crawlCells;
  std::vector<glm::dvec3> lattice = search.descend(*startCell, &crawlCells);
  lattice.front() = glm::dvec3(scene.startRoot.x, *startGround, scene.startRoot.z);
  std::vector<std::pair<double, double>> crawlRanges;
  const std::vector<glm::dvec3> corners = guideCorners(walk, p, lattice, crawlCells, crawlRanges);
  const Guide guide(walk, corners);
  if (std::getenv("CLAMBER_TRACE"))
    for (const glm::dvec3& c : corners) std::fprintf(stderr, "guide corner %s\n", point(c).c_str());
  auto secondsSince = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  if (progress)
    progress("guide: " + std::to_string(search.size()) + " standing places, " + std::to_string(lattice.size()) +
             " cells descended, " + std::to_string(corners.size()) + " corners, " + std::to_string(guide.length()) +
             " m, in " + std::to_string(secondsSince(started)) + " s");
  const auto stepsStarted = Clock::now();

  // Phase 2: footsteps and postures.
  StepPlanner steps(env, character, params, walk, guide, random, searchEnd);
  steps.setCrawlRanges(crawlRanges);
  std::string failure;
  PlanResult result;
  PlanReport& report = result.report;
  report.seed = seed;
  const bool solved = steps.run(scene.startRoot, failure);
  if (progress)
    progress("footsteps: " + std::to_string(steps.footholds()) + " footholds, " + std::to_string(steps.dense().size()) +
             " postures, in " + std::to_string(secondsSince(stepsStarted)) + " s");
  const Path frames = steps.dense().empty() ? Path{} : evenFrames(steps.dense(), params.playbackSpeed / params.fps);
  (void)finishEnd;  // nothing to smooth: every posture is exact and frames are picked, not blended
  result.motion = Motion{params.fps, character.skeleton(), steps.grasps(), {}};
  Motion& motion = result.motion;
  for (const PathNode& node : frames) motion.frames.push_back(motionFrameOf(node, character.dof()));
  summariseMotion(motion, report);
  const bool arrived = solved && !frames.empty() &&
                       glm::length(frames.back().pose[0] - scene.goalRoot) <= scene.goalTolerance;
  report.solved = arrived;
  if (!arrived) report.failureReason = solved ? "the walk ended outside the goal tolerance" : failure;
  report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace clamber
