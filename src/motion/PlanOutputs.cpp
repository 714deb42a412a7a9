#include "src/motion/PlanOutputs.h"

#include <filesystem>

#include "geometry/AtomicWrite.h"
#include "src/motion/Gltf.h"
#include "src/motion/Preview.h"
#include "src/motion/Viewer.h"

namespace clamber {

void writePlanOutputs(const std::string& outdir, const Environment& environment, const Motion& motion,
                      const PlanReport& report, const PlanOutputOptions& options) {
  const std::filesystem::path out(outdir);
  const Scene& scene = environment.scene;
  if (!report.solved) {
    if (options.drawPartial && !motion.frames.empty())
      writeTextAtomically((out / "partial.svg").string(), previewSvg(environment, motion));
  } else {
    writeTextAtomically((out / "motion.json").string(), motionToJson(motion, scene.sceneFrame));
    writeTextAtomically((out / "motion.bvh").string(), motionToBvh(motion));
    GltfOptions gltf;
    if (options.character) gltf = gltfOptions(scene, *options.character, motion);
    else gltf.goal = scene.goalRoot;
    const std::string glb = motionToGlb(motion, environment.mesh, gltf);
    writeTextAtomically((out / "motion.glb").string(), glb);
    if (options.viewerPage) writeTextAtomically((out / "viewer.html").string(), viewerHtml(*options.viewerPage, glb));
    writeTextAtomically((out / "preview.svg").string(), previewSvg(environment, motion));
  }
  writeTextAtomically((out / "report.json").string(), reportToJson(report, scene.sceneFrame));
}

}  // namespace clamber
