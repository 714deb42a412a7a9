#pragma once
// Internal to the planner: posture synthesis and moves between postures that hold one
// contact set (docs/planner.md, "Posture synthesis").
//
// `sample` draws a posture that holds a contact set: joint noise around a base posture, the
// body placed in task space where every held limb can reach its hold, the limbs put on their
// holds by IK. `connect` moves the body from one posture to another with the contacts held:
// joint interpolation, else through a sampled via posture, else RRT-Connect. Every posture
// it returns is valid (IK, collision, no tunnelling, under 2.5 transfer steps of joint motion
// apart). One random stream, shared with the planner: same seed, same result.

#include <chrono>
#include <functional>
#include <vector>

#include "src/planner/Draws.h"
#include "src/planner/Path.h"

namespace clamber {

class PostureMoves {
 public:
  struct Params {
    double transferStep = 0.035;  // joint motion per interpolated posture [m]
    int viaSamples = 40;          // via postures tried when the straight way is blocked
    int treeIterations = 400;     // RRT-Connect iterations at most
    double room = 0.01;           // clearance sampled postures keep from the world [m]
  };
  // Why task-space samples fail (progress and trace lines).
  struct Stats {
    long unplaced = 0, unreachable = 0, infeasible = 0, colliding = 0;
  };

  PostureMoves(const ContactKinematics& kinematics, const Params& params, MersenneTwister64& random,
               std::chrono::steady_clock::time_point end)
      : kin_(kinematics), character_(kinematics.character()), params_(params), random_(random), end_(end) {
    for (int j = 0; j < character_.dof(); ++j)
      if (!character_.isRootTranslation(j)) jointCoordinates_.push_back(j);
  }

  // A posture holding `after`: the joints of `base` with noise, the pelvis within `spread` of
  // `rootHint` and where every held limb reaches its hold, collision-free with room.
  // `shape`, when given, places the free limbs of a drawn posture (legs over a rim) before the
  // collision test, or rejects the posture (false).
  using Shape = std::function<bool(Config&)>;
  bool sample(const Config& base, const Contacts& after, const glm::dvec3& rootHint, double spread, double jointNoise,
              Config& q, Pose& pose, const Shape& shape = {});
  // Appends the postures after `from` up to `to` holding `during`; false (nodes partly
  // appended) when the straight way is blocked.
  bool interpolate(const PathNode& from, const Config& to, const Contacts& during, std::vector<PathNode>& nodes);
  // `interpolate`, or round what blocks it; false when no way was found.
  bool connect(const PathNode& from, const Config& to, const Contacts& during, std::vector<PathNode>& nodes);

  const Stats& stats() const { return stats_; }

 private:
  bool outOfTime() const { return std::chrono::steady_clock::now() >= end_; }
  const std::vector<glm::dvec3>& rootAxes();
  bool rrtConnect(const PathNode& from, const Config& to, const Contacts& during, std::vector<PathNode>& nodes);

  const ContactKinematics& kin_;
  const CharacterModel& character_;
  Params params_;
  MersenneTwister64& random_;
  std::chrono::steady_clock::time_point end_;
  std::vector<glm::dvec3> rootAxes_;  // per entry of rootCoordinates_: how it moves the body
  std::vector<int> rootCoordinates_;
  std::vector<int> jointCoordinates_;  // every coordinate but the root's translation, in order
  Stats stats_;
};

}  // namespace clamber
