#include "src/planner/PostureMoves.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "src/planner/Draws.h"

namespace clamber {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

// How each root translation coordinate moves the body (per unit): orthogonal, constant
// directions for every character (a planar one's lie in its plane).
const std::vector<glm::dvec3>& PostureMoves::rootAxes() {
  if (!rootAxes_.empty()) return rootAxes_;
  Config q = character_.standingPose(glm::dvec3(0.0), {});
  Pose at, moved;
  character_.forwardKinematics(q, at);
  for (int j = 0; j < character_.dof(); ++j) {
    if (!character_.isRootTranslation(j)) continue;
    Config step = q;
    step[j] += 1.0;
    character_.forwardKinematics(step, moved);
    rootCoordinates_.push_back(j);
    rootAxes_.push_back(moved[0] - at[0]);
  }
  return rootAxes_;
}

// Posture synthesis in task space: the joints of `base` with noise, the pelvis within
// `spread` of `rootHint`, every limb that holds in `after` put on its hold by IK. Sampling the
// body's place directly finds the narrow postures (a press-up over a wall's top) that joint
// noise around a template, re-rooted at a hold, almost never hits.
bool PostureMoves::sample(const Config& base, const Contacts& after, const glm::dvec3& rootHint, double spread,
                          double jointNoise, Config& q, Pose& pose, const Shape& shape) {
  NormalDraws noise(0.0, jointNoise);
  // IK is cheap and fails often (a hip or shoulder at its limit): draw the joints and the
  // body's place again until every held limb is on its hold, then test collision once.
  Pose shaped;  // only the pelvis and the limbs' roots are read (limbRoots sets them each attempt)
  for (int attempt = 0; attempt < 30; ++attempt) {
    q = base;
    for (int j : jointCoordinates_) q[j] += noise(random_);
    character_.clamp(q);
    character_.limbRoots(q, shaped);
    // Where the pelvis may be: the box around the hint, cut down to the boxes that bound
    // each held limb's reach; then drawn there until every held limb's root lies within
    // the limb's reach of its hold.
    glm::dvec3 lo = rootHint - glm::dvec3(spread), hi = rootHint + glm::dvec3(spread);
    for (int e = 0; e < kEffectorCount; ++e) {
      if (!after.holds(e)) continue;
      const glm::dvec3 centre =
          kin_.grasp(after.grasp[std::size_t(e)]).p - (shaped[character_.limbRootJoint(e)] - shaped[0]);
      lo = glm::max(lo, centre - glm::dvec3(character_.limbLength(e)));
      hi = glm::min(hi, centre + glm::dvec3(character_.limbLength(e)));
    }
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) {
      ++stats_.unplaced;
      continue;
    }
    // The root coordinates move the whole body linearly (rootAxes_): a point of the box is
    // projected onto what they can reach (a planar body stays in its plane) without FK.
    const std::vector<glm::dvec3>& axes = rootAxes();
    // Per held limb, what the tries below test (no Config copy nor virtual call per try: this
    // loop was the planner's hottest spot).
    // The distance tests compare squares first (no square root's latency per try): only a
    // square within a relative 1e-9 of a bound's square takes the root, so every verdict is
    // the root's own.
    struct Held {
      glm::dvec3 hold, root;
      double longest, shortest;
      double surelyShorterSq, surelyLongerSq;    // below: d < longest; above: not
      double surelyPastShortSq, surelyNotPastSq;  // above: d > shortest; below: not
    };
    Held held[kEffectorCount];
    int heldCount = 0;
    for (int e = 0; e < kEffectorCount; ++e) {
      if (!after.holds(e)) continue;
      const double length = character_.limbLength(e), longest = 0.99 * length, shortest = 0.2 * length;
      held[heldCount++] = {kin_.grasp(after.grasp[std::size_t(e)]).p,
                           shaped[character_.limbRootJoint(e)],
                           longest,
                           shortest,
                           longest * longest * (1.0 - 1e-9),
                           longest * longest * (1.0 + 1e-9),
                           shortest * shortest * (1.0 + 1e-9),
                           shortest * shortest * (1.0 - 1e-9)};
    }
    std::array<double, 3> amounts{};  // along each root axis (at most three)
    bool placed = false;
    for (int tries = 0; tries < 20 && !placed; ++tries) {
      // z, y, x: the order GCC evaluated glm::dvec3(unit(random_), ...) in (the stream's order).
      const double uz = unitDraw(random_), uy = unitDraw(random_), ux = unitDraw(random_);
      const glm::dvec3 wanted = lo + (hi - lo) * glm::dvec3(ux, uy, uz) - shaped[0];
      glm::dvec3 shift(0.0);
      for (std::size_t k = 0; k < axes.size(); ++k) {
        amounts[k] = glm::dot(wanted, axes[k]) / glm::dot(axes[k], axes[k]);
        shift += amounts[k] * axes[k];
      }
      placed = true;
      for (int h = 0; h < heldCount && placed; ++h) {
        const Held& limb = held[h];
        const glm::dvec3 between = limb.hold - (limb.root + shift);
        const double sq = glm::dot(between, between);
        const bool inside = sq < limb.surelyShorterSq   ? true
                            : sq > limb.surelyLongerSq ? false
                                                       : glm::length(between) < limb.longest;
        const bool outside = sq > limb.surelyPastShortSq ? true
                             : sq < limb.surelyNotPastSq ? false
                                                         : glm::length(between) > limb.shortest;
        placed = inside && outside;
      }
    }
    if (!placed) {
      ++stats_.unplaced;
      continue;
    }
    for (std::size_t k = 0; k < axes.size(); ++k) q[rootCoordinates_[k]] += amounts[k];
    bool reached = true;
    for (int e = 0; e < kEffectorCount && reached; ++e)
      reached = !after.holds(e) || character_.reach(q, e, kin_.grasp(after.grasp[std::size_t(e)]).p);
    if (!reached) {
      ++stats_.unreachable;
      continue;
    }
    if (shape && !shape(q)) {
      ++stats_.unreachable;
      continue;
    }
    // The potential may be infinite here: the wavefront keeps the centre of mass a body's
    // clearance from walls, and a body pressed over a wall's top comes closer than that.
    if (!kin_.satisfy(q, after, pose)) return ++stats_.infeasible, false;
    if (!kin_.collisionFree(pose, after, params_.room)) return ++stats_.colliding, false;
    return true;
  }
  return false;
}

// Joint interpolation from `from` to `to` holding `during`, appending the postures to `nodes`;
// false (nodes partly appended) at the first invalid or tunnelling step.
bool PostureMoves::interpolate(const PathNode& fromNode, const Config& to, const Contacts& during, std::vector<PathNode>& nodes) {
  // `fromNode` may be an element of `nodes` (nodes.back() when chaining through a via
  // posture): push_back below can reallocate it away, so work from a copy.
  const PathNode from = fromNode;
  Pose toPose;
  character_.forwardKinematics(to, toPose);
  const int steps = std::max(1, int(std::ceil(maxJointDisplacement(from.pose, toPose) / params_.transferStep)));
  PathNode previous = from;
  for (int k = 1; k <= steps; ++k) {
    const double t = double(k) / steps;
    PathNode node = previous;
    for (int j = 0; j < character_.dof(); ++j) node.q[j] = (1 - t) * from.q[j] + t * to[j];
    node.contacts = during;
    node.fromRandomWalk = false;
    static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
    const char* why = !kin_.satisfy(node.q, during, node.pose)      ? "ik"
                      : !kin_.collisionFree(node.pose, during)      ? "hit"
                      : !kin_.pathClear(previous.pose, previous.contacts, node.pose, during) ? "tunnel"
                      : maxJointDisplacement(previous.pose, node.pose) >= 2.5 * params_.transferStep ? "jump"
                                                                                                     : nullptr;
    if (why) {
      if (trace && std::string(why) == "hit") {
        std::string limbs;
        for (int e = 0; e < kEffectorCount; ++e)
          if (!kin_.limbCollisionFree(node.pose, during, e)) limbs += " e" + std::to_string(e);
        std::fprintf(stderr, "      interpolate: %s at step %d/%d%s; clearance before %.3f %.3f, hand before (%.2f,%.2f) after (%.2f,%.2f)\n", why, k, steps, limbs.c_str(),
                     kin_.limbClearance(previous.pose, previous.contacts, 2, 0.5), kin_.limbClearance(previous.pose, previous.contacts, 3, 0.5),
                     kin_.effectorPosition(previous.pose, 2).x, kin_.effectorPosition(previous.pose, 2).y, kin_.effectorPosition(node.pose, 2).x, kin_.effectorPosition(node.pose, 2).y);
      } else if (trace) {
        std::fprintf(stderr, "      interpolate: %s at step %d/%d\n", why, k, steps);
      }
      return false;
    }
    nodes.push_back(node);
    previous = node;
  }
  return true;
}

// `interpolate`, or through a via posture when the straight way is blocked (round a wall's
// edge rather than through it): via postures are sampled between the two, the body's place
// around the midpoint.
bool PostureMoves::connect(const PathNode& from, const Config& to, const Contacts& during, std::vector<PathNode>& nodes) {
  const std::size_t mark = nodes.size();
  if (interpolate(from, to, during, nodes)) return true;
  nodes.resize(mark);
  Pose toPose;
  character_.forwardKinematics(to, toPose);
  Config middle = from.q;
  for (int j = 0; j < character_.dof(); ++j) middle[j] = 0.5 * (from.q[j] + to[j]);
  for (int i = 0; i < params_.viaSamples && !outOfTime(); ++i) {
    PathNode via = from;
    if (!sample(middle, during, 0.5 * (from.pose[0] + toPose[0]), 0.4, 0.4, via.q, via.pose)) continue;
    via.contacts = during;
    if (interpolate(from, via.q, during, nodes) && interpolate(nodes.back(), to, during, nodes)) return true;
    nodes.resize(mark);
  }
  return rrtConnect(from, to, during, nodes);
}

// The last resort of `connect`: a bidirectional rapidly-exploring random tree (RRT-Connect)
// in joint space, every posture projected onto the held contacts (re-rooting and IK) and
// every edge a short valid step. Its jagged path is straightened by smoothing later.
bool PostureMoves::rrtConnect(const PathNode& from, const Config& to, const Contacts& during, std::vector<PathNode>& nodes) {
  struct TreeNode {
    Config q;
    Pose pose;
    int parent;
  };
  std::vector<TreeNode> trees[2];
  trees[0].push_back({from.q, from.pose, -1});
  TreeNode goal{to, {}, -1};
  if (!kin_.satisfy(goal.q, during, goal.pose) || !kin_.collisionFree(goal.pose, during)) return false;
  trees[1].push_back(goal);
  const int dof = character_.dof();
  Config lo = from.q, hi = from.q;
  for (int j = 0; j < dof; ++j) {
    if (character_.isRootTranslation(j)) continue;
    lo[j] = std::max(character_.lower(j), std::min(from.q[j], to[j]) - 0.8);
    hi[j] = std::min(character_.upper(j), std::max(from.q[j], to[j]) + 0.8);
  }
  // The nearest-node scan reads each tree's joint angles from a dense copy (`angles`, one
  // row of jointCoordinates_ per node): the nodes themselves are a kilobyte apart.
  // Its columns run from the widest sampling range to the narrowest: a node's scan stops at
  // the first angle as far off as the best so far, which a wide joint reaches soonest (the
  // largest difference is the same whichever column comes first, so is the node found).
  const std::size_t width = jointCoordinates_.size();
  std::vector<int> columns = jointCoordinates_;
  std::stable_sort(columns.begin(), columns.end(), [&](int a, int b) { return hi[a] - lo[a] > hi[b] - lo[b]; });
  std::vector<double> angles[2];
  auto addAngles = [&](int tree, const Config& q) {
    for (int j : columns) angles[tree].push_back(q[j]);
  };
  addAngles(0, trees[0][0].q);
  addAngles(1, trees[1][0].q);
  constexpr double kStep = 0.1;  // largest joint change per tree edge [rad]
  long why[4] = {0, 0, 0, 0};
  // Grows `tree` one step from its node nearest `target`: -1 trapped, else the new node, which
  // is `target` itself when `reached`.
  auto extend = [&](int which, const Config& target, bool& reached) {
    std::vector<TreeNode>& tree = trees[which];
    double wanted[kMaxDof];
    for (std::size_t k = 0; k < width; ++k) wanted[k] = target[columns[k]];
    std::size_t nearest = 0;
    double best = kInfinity;
    const double* row = angles[which].data();
    for (std::size_t i = 0; i < tree.size(); ++i, row += width) {
      double d = 0.0;  // largest joint angle difference; a node as far as the best is out
      for (std::size_t k = 0; k < width && d < best; ++k) d = std::max(d, std::abs(row[k] - wanted[k]));
      if (d < best) best = d, nearest = i;
    }
    double t = best <= kStep ? 1.0 : kStep / best;
    TreeNode node{tree[nearest].q, {}, int(nearest)};
    // Shorter steps where a small change of angle moves a limb's end a lot.
    for (int halving = 0;; ++halving, t *= 0.5) {
      node.q = tree[nearest].q;
      for (int j : jointCoordinates_) node.q[j] += t * (target[j] - node.q[j]);
      if (!kin_.satisfy(node.q, during, node.pose)) return ++why[0], -1;
      if (maxJointDisplacement(tree[nearest].pose, node.pose) < 2.0 * params_.transferStep) break;
      if (halving == 3) return ++why[1], -1;
    }
    reached = t >= 1.0;
    if (!kin_.collisionFree(node.pose, during)) return ++why[2], -1;
    if (!kin_.pathClear(tree[nearest].pose, during, node.pose, during)) return ++why[3], -1;
    tree.push_back(node);
    addAngles(which, node.q);
    return int(tree.size()) - 1;
  };
  int a = 0;  // the tree grown towards the random sample this round
  for (int iteration = 0; iteration < params_.treeIterations && !outOfTime() &&
                         trees[0].size() + trees[1].size() < 3000;
       ++iteration, a = 1 - a) {
    Config sample = from.q;
    for (int j : jointCoordinates_) sample[j] = lo[j] + (hi[j] - lo[j]) * unitDraw(random_);
    bool reached = false;
    const int grown = extend(a, sample, reached);
    if (grown < 0) continue;
    // Greedily grow the other tree towards the new node.
    const Config meet = trees[a][std::size_t(grown)].q;
    int other = -1;
    for (int k = 0; k < 40; ++k) {
      const int next = extend(1 - a, meet, reached);
      if (next < 0) break;
      other = next;
      if (reached) break;
    }
    if (!reached || other < 0) continue;
    // Join: the start tree's branch from its root, then the goal tree's branch to its root.
    const int startEnd = a == 0 ? grown : other, goalEnd = a == 0 ? other : grown;
    std::vector<int> head;
    for (int i = startEnd; i >= 0; i = trees[0][std::size_t(i)].parent) head.push_back(i);
    std::reverse(head.begin(), head.end());
    PathNode node = from;
    node.contacts = during;
    node.fromRandomWalk = false;
    for (std::size_t i = 1; i < head.size(); ++i) {
      node.q = trees[0][std::size_t(head[i])].q;
      node.pose = trees[0][std::size_t(head[i])].pose;
      nodes.push_back(node);
    }
    for (int i = trees[1][std::size_t(goalEnd)].parent; i >= 0; i = trees[1][std::size_t(i)].parent) {
      node.q = trees[1][std::size_t(i)].q;
      node.pose = trees[1][std::size_t(i)].pose;
      nodes.push_back(node);
    }
    return true;
  }
  static const bool trace = std::getenv("CLAMBER_TRACE") != nullptr;
  if (trace)
    std::fprintf(stderr, "    rrt: trees of %zu and %zu postures, from pelvis (%.2f,%.2f) to (%.2f,%.2f); ik %ld, jump %ld, hit %ld, tunnel %ld\n", trees[0].size(),
                 trees[1].size(), from.pose[0].x, from.pose[0].y, trees[1][0].pose[0].x, trees[1][0].pose[0].y, why[0], why[1], why[2], why[3]);
  return false;
}

}  // namespace clamber
