#pragma once
// Smoothing / motion filters (paper 3.5, after RPP [3]) and even-speed resampling.
//
// Pass 1 replaces stretches of the path that keep one contact set by an interpolation of
// whole configurations, with IK holding the grasps at every step. Pass 2 does the same
// limb by limb, interpolating only that limb's coordinates, so a hand or foot anticipates
// its next hold. A replacement is kept only when every interpolated posture is valid.
// Resampling then places frames at an even speed of the fastest-moving joint, which fixes
// the uneven playback speed the paper names as a limitation.
// Nodes of mode free (a fall: no contact, one node per frame at its physical timing) are
// left as they are by both passes and by resampling.

#include <functional>

#include "src/planner/Draws.h"
#include "src/planner/Path.h"

namespace clamber {

struct SmoothingParams {
  int attemptsPerNode = 2;       // shortcut attempts per path node, pass 1 [>= 0]
  int limbAttemptsPerNode = 1;   // per node and limb, pass 2 [>= 0]
  double interpolationStep = 0.02;  // largest joint move between interpolated postures [m]
  double maxDiscomfortGrowth = 1.5;  // a shortcut may not worsen discomfort beyond this factor
};

// Smooths `path` in place; stops early when `outOfTime()` turns true.
void smoothPath(Path& path, const ContactKinematics& kinematics, const SmoothingParams& params,
                MersenneTwister64& random, const std::function<bool()>& outOfTime);

// Frames at `frameStep` metres of fastest-joint travel apart. Never interpolates across a
// change of contacts (both postures are kept as consecutive frames); free nodes are frames
// as they are.
Path resampleEvenly(const Path& path, const ContactKinematics& kinematics, double frameStep);

}  // namespace clamber
