#pragma once
// The files of a planning run (CONTRACT.md, `clamber plan`), written by the CLI and by the
// Python module's Result.save alike. Each file is written atomically; the folder must exist.
//   solved:   motion.json, motion.bvh, preview.svg (2D), report.json
//   unsolved: report.json, and with drawPartial partial.svg (2D, the last attempt)
// Throws InputError naming the file when the folder is not writable.

#include <string>

#include "src/motion/Motion.h"
#include "src/scene/Environment.h"

namespace clamber {

void writePlanOutputs(const std::string& outdir, const Environment& environment, const Motion& motion,
                      const PlanReport& report, bool drawPartial = false);

}  // namespace clamber
