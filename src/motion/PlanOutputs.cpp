#include "src/motion/PlanOutputs.h"

#include <filesystem>

#include "geometry/AtomicWrite.h"
#include "src/motion/Preview.h"

namespace clamber {

void writePlanOutputs(const std::string& outdir, const Environment& environment, const Motion& motion,
                      const PlanReport& report, bool drawPartial) {
  const std::filesystem::path out(outdir);
  const bool planar = environment.scene.space == Space::Planar;
  if (!report.solved) {
    if (drawPartial && planar && !motion.frames.empty())
      writeTextAtomically((out / "partial.svg").string(), previewSvg(environment, motion));
  } else {
    writeTextAtomically((out / "motion.json").string(), motionToJson(motion, environment.scene.sceneFrame));
    writeTextAtomically((out / "motion.bvh").string(), motionToBvh(motion));
    if (planar) writeTextAtomically((out / "preview.svg").string(), previewSvg(environment, motion));
  }
  writeTextAtomically((out / "report.json").string(), reportToJson(report));
}

}  // namespace clamber
