#pragma once
// The files of a planning run (CONTRACT.md, `clamber plan`), written by the CLI and by the
// Python module's Result.save alike. Each file is written atomically; the folder must exist.
//   solved:   motion.json, motion.bvh, motion.glb, preview.svg, report.json, and viewer.html
//             when a viewer page template is given
//   unsolved: report.json, and with drawPartial partial.svg (the last attempt)
// Throws InputError naming the file when the folder is not writable.

#include <string>

#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/scene/Environment.h"

namespace clamber {

struct PlanOutputOptions {
  bool drawPartial = false;                    // unsolved: draw the last attempt to partial.svg
  const CharacterModel* character = nullptr;   // gives motion.glb its centre-of-mass path
  const std::string* viewerPage = nullptr;     // viewer.html's template (loadViewerPage); none: no page
};

void writePlanOutputs(const std::string& outdir, const Environment& environment, const Motion& motion,
                      const PlanReport& report, const PlanOutputOptions& options = {});

}  // namespace clamber
