#pragma once
// Internal to the planner: the solution path the planner core writes (paper 3.1), a
// sequence of configurations with the contacts and mode in force at each.

#include <vector>

#include "src/motion/Motion.h"
#include "src/planner/Contacts.h"

namespace clamber {

struct PathNode {
  Config q;
  Pose pose;
  Contacts contacts;
  Mode mode = Mode::Walk;
  bool fromRandomWalk = false;  // backtracking restarts from these (paper 3.3)
};

using Path = std::vector<PathNode>;

// Largest displacement of any joint between two poses [m].
double maxJointDisplacement(const Pose& a, const Pose& b);

// The motion frame of a path node: its first `dof` coordinates, mode, joints and contacts.
MotionFrame motionFrameOf(const PathNode& node, int dof);

// Frames at `frameStep` of fastest-joint travel apart, picked from dense postures (a few
// centimetres apart); every contact change is kept, with the posture before it.
Path evenFrames(const Path& dense, double frameStep);

}  // namespace clamber
