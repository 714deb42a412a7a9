#include "src/planner/FreeFall.h"

namespace clamber {

double fallenAfter(double seconds) { return 0.5 * kGravity * seconds * seconds; }

double longestFall(double fps) {
  const double dt = 1.0 / fps;
  double fallen = 0.0;
  for (int k = 1;; ++k) {
    const double next = 0.5 * kGravity * (k * dt) * (k * dt);
    if (next - fallen > kMaxFallFrameMotion) return fallen + kMaxFallFrameMotion;
    fallen = next;
  }
}

double fallRate(double height, double sceneFps, double from, double margin) {
  for (double fps = from; fps <= 240.0; fps += sceneFps)
    if (longestFall(fps) - margin >= height) return fps;
  return 0.0;
}

}  // namespace clamber
