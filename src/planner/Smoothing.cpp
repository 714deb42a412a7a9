#include "src/planner/Smoothing.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace clamber {

MotionFrame motionFrameOf(const PathNode& node, int dof) {
  MotionFrame frame;
  frame.q.assign(node.q.values.begin(), node.q.values.begin() + dof);
  frame.mode = node.mode;
  frame.jointsWorld.assign(node.pose.joints.begin(), node.pose.joints.begin() + node.pose.size);
  frame.contacts = node.contacts.list();
  return frame;
}

double maxJointDisplacement(const Pose& a, const Pose& b) {
  double best = 0.0;
  for (int j = 0; j < a.size; ++j) best = std::max(best, glm::length(a[j] - b[j]));
  return best;
}

namespace {

// Interpolates whole configurations from a to b in `steps` equal steps, holding a's
// contacts; fills `out` with the postures strictly between. False when any is invalid (IK
// fails, collision, tunnelling, or discomfort grows past the allowed factor).
bool interpolate(const PathNode& a, const PathNode& b, int steps, const ContactKinematics& kin,
                 const SmoothingParams& params, std::vector<PathNode>& out) {
  out.clear();
  const double limit =
      params.maxDiscomfortGrowth * std::max(kin.discomfort(a.mode, a.pose, a.contacts), kin.discomfort(b.mode, b.pose, b.contacts));
  const CharacterModel& character = kin.character();
  for (int s = 1; s < steps; ++s) {
    const double t = double(s) / steps;
    PathNode node = a;
    for (int j = 0; j < character.dof(); ++j) node.q[j] = (1 - t) * a.q[j] + t * b.q[j];
    if (!kin.satisfy(node.q, node.contacts, node.pose)) return false;
    if (!kin.collisionFree(node.pose, node.contacts)) return false;
    if (kin.discomfort(node.mode, node.pose, node.contacts) > limit) return false;
    const PathNode& previous = out.empty() ? a : out.back();
    if (!kin.pathClear(previous.pose, previous.contacts, node.pose, node.contacts)) return false;
    node.fromRandomWalk = false;
    out.push_back(node);
  }
  const PathNode& last = out.empty() ? a : out.back();
  return kin.pathClear(last.pose, last.contacts, b.pose, b.contacts);
}

int stepsBetween(const PathNode& a, const PathNode& b, double step) {
  return std::max(1, int(std::ceil(maxJointDisplacement(a.pose, b.pose) / step)));
}

// Maximal runs [first, last] of nodes sharing one contact set.
std::vector<std::pair<std::size_t, std::size_t>> contactRuns(const Path& path) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t first = 0;
  for (std::size_t i = 1; i <= path.size(); ++i)
    if (i == path.size() || path[i].contacts != path[first].contacts || path[i].mode != path[first].mode) {
      runs.emplace_back(first, i - 1);
      first = i;
    }
  return runs;
}

// One shortcut attempt inside [first, last]: replace nodes between i and j.
bool tryShortcut(Path& path, std::size_t first, std::size_t last, const std::vector<int>& which,
                 const ContactKinematics& kin, const SmoothingParams& params, MersenneTwister64& random) {
  if (last < first + 2) return false;
  std::uniform_int_distribution<std::size_t> pick(first, last);
  std::size_t i = pick(random), j = pick(random);
  if (i > j) std::swap(i, j);
  if (j < i + 2) return false;
  const int steps = stepsBetween(path[i], path[j], params.interpolationStep);
  if (steps >= int(j - i)) return false;  // no shorter than what is there
  std::vector<PathNode> replacement;
  if (!which.empty()) {
    // Limb pass: the rest of the body keeps its own motion (resampled to `steps`
    // postures); only the limb's coordinates are interpolated.
    std::vector<PathNode> body;
    for (int s = 1; s < steps; ++s) {
      const std::size_t k = i + std::size_t(std::lround(double(s) / steps * double(j - i)));
      PathNode node = path[k];
      const double t = double(s) / steps;
      for (int c : which) node.q[c] = (1 - t) * path[i].q[c] + t * path[j].q[c];
      if (!kin.satisfy(node.q, node.contacts, node.pose) || !kin.collisionFree(node.pose, node.contacts)) return false;
      body.push_back(node);
    }
    // Continuity: the new postures must not jump.
    const PathNode* previous = &path[i];
    for (const PathNode& n : body) {
      if (maxJointDisplacement(previous->pose, n.pose) > 2.5 * params.interpolationStep) return false;
      if (!kin.pathClear(previous->pose, previous->contacts, n.pose, n.contacts)) return false;
      previous = &n;
    }
    if (maxJointDisplacement(previous->pose, path[j].pose) > 2.5 * params.interpolationStep) return false;
    if (!kin.pathClear(previous->pose, previous->contacts, path[j].pose, path[j].contacts)) return false;
    replacement = std::move(body);
  } else if (!interpolate(path[i], path[j], steps, kin, params, replacement)) {
    return false;
  }
  path.erase(path.begin() + long(i) + 1, path.begin() + long(j));
  path.insert(path.begin() + long(i) + 1, replacement.begin(), replacement.end());
  return true;
}

// Shortcuts inside one run never change another run, so each run is smoothed on its own
// copy with attempts in proportion to its length, and the path is put back together once:
// no per-attempt scan of the whole path, no per-attempt shift of everything after the run.
void smoothRuns(Path& path, const std::vector<std::pair<std::size_t, std::size_t>>& runs, const std::vector<int>& which,
                int attemptsPerNode, const ContactKinematics& kin, const SmoothingParams& params, MersenneTwister64& random,
                const std::function<bool()>& outOfTime) {
  if (runs.empty()) return;
  Path out;
  out.reserve(path.size());
  std::size_t next = 0;  // first node of `path` not yet copied to `out`
  for (const auto& run : runs) {
    out.insert(out.end(), path.begin() + long(next), path.begin() + long(run.first));
    Path segment(path.begin() + long(run.first), path.begin() + long(run.second) + 1);
    const std::size_t attempts = std::size_t(attemptsPerNode) * segment.size();
    for (std::size_t a = 0; a < attempts && segment.size() >= 3 && !outOfTime(); ++a)
      tryShortcut(segment, 0, segment.size() - 1, which, kin, params, random);
    out.insert(out.end(), segment.begin(), segment.end());
    next = run.second + 1;
  }
  out.insert(out.end(), path.begin() + long(next), path.end());
  path.swap(out);
}

}  // namespace

void smoothPath(Path& path, const ContactKinematics& kin, const SmoothingParams& params,
                MersenneTwister64& random, const std::function<bool()>& outOfTime) {
  // Pass 1: whole body, within runs of constant contacts.
  {
    std::vector<std::pair<std::size_t, std::size_t>> longRuns;
    for (const auto& r : contactRuns(path))
      if (r.second >= r.first + 2 && path[r.first].mode != Mode::Free) longRuns.push_back(r);
    smoothRuns(path, longRuns, {}, params.attemptsPerNode, kin, params, random, outOfTime);
  }
  // Pass 2: limb by limb, over runs where that limb is free (its swing phase) while the
  // number of holds stays the same.
  for (int effector = 0; effector < kEffectorCount && !outOfTime(); ++effector) {
    const std::vector<int> which = kin.character().limbCoordinates(effector);
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    std::size_t first = 0;
    for (std::size_t i = 1; i <= path.size(); ++i) {
      const bool breaks = i == path.size() ||
                          path[i].contacts.grasp[std::size_t(effector)] != path[first].contacts.grasp[std::size_t(effector)] ||
                          path[i].contacts.count() != path[i - 1].contacts.count() || path[i].mode != path[i - 1].mode;
      if (breaks) {
        if (!path[first].contacts.holds(effector) && i - 1 >= first + 2 && path[first].mode != Mode::Free)
          runs.emplace_back(first, i - 1);
        first = i;
      }
    }
    smoothRuns(path, runs, which, params.limbAttemptsPerNode, kin, params, random, outOfTime);
  }
}

Path resampleEvenly(const Path& path, const ContactKinematics& kin, double frameStep) {
  Path frames;
  if (path.empty()) return frames;
  frames.push_back(path.front());
  double carried = 0.0;  // travel since the last emitted frame
  for (std::size_t i = 1; i < path.size(); ++i) {
    const PathNode& a = path[i - 1];
    const PathNode& b = path[i];
    const bool sameContacts = a.contacts == b.contacts && a.mode == b.mode;
    const double length = maxJointDisplacement(a.pose, b.pose);
    if (!sameContacts || b.mode == Mode::Free) {
      // A grasp change, or a fall's frames: keep the postures as they are, one frame apart.
      if (frames.back().contacts != a.contacts || maxJointDisplacement(frames.back().pose, a.pose) > 1e-9)
        frames.push_back(a);
      frames.push_back(b);
      carried = 0.0;
      continue;
    }
    double position = frameStep - carried;  // along a->b where the next frame falls
    while (position <= length + 1e-12) {
      const double t = length > 0 ? position / length : 1.0;
      PathNode node = a;
      for (int j = 0; j < kin.character().dof(); ++j) node.q[j] = (1 - t) * a.q[j] + t * b.q[j];
      if (!kin.satisfy(node.q, node.contacts, node.pose) || !kin.collisionFree(node.pose, node.contacts))
        node = t < 0.5 ? a : b;  // interpolation failed: fall back to the nearer original
      frames.push_back(node);
      position += frameStep;
    }
    carried = length - (position - frameStep);
  }
  // End exactly on the last posture.
  if (maxJointDisplacement(frames.back().pose, path.back().pose) > 1e-9) frames.push_back(path.back());
  return frames;
}

}  // namespace clamber
