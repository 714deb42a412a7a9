#pragma once
// preview.svg for 2D motions: a filmstrip like the paper's Figure 1 — the plane section
// of the environment, the grasp points by type, the character every N frames coloured by
// locomotion mode, the start and the goal.

#include <string>

#include "src/scene/Environment.h"
#include "src/motion/Motion.h"

namespace clamber {

struct PreviewOptions {
  int everyNthFrame = 0;   // 0: choose so that about 40 snapshots are drawn
  double pixelsPerMetre = 60.0;
};

std::string previewSvg(const Environment& environment, const Motion& motion,
                       const PreviewOptions& options = {});

}  // namespace clamber
