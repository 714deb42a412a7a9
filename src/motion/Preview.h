#pragma once
// preview.svg: a filmstrip like the paper's Figure 1 — the environment, the grasp points by
// type, the character every N frames coloured by locomotion mode, the start and the goal.
// 2D: the plane section, every grasp. 3D: a top view and a side view, each outlining the mesh
// by slices (top: horizontal cuts at knee and chest height over the lowest and highest floor
// the pelvis stands on; side: vertical cuts at the depths the pelvis spends its time at), with
// only the grasps the motion holds.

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
