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
  // All of the run's files or none of them (geometry/AtomicWrite.h): add new outputs here.
  OutputSet outputs;
  if (!report.solved) {
    if (options.drawPartial && !motion.frames.empty())
      outputs.addText((out / "partial.svg").string(), previewSvg(environment, motion));
  } else {
    outputs.addText((out / "motion.json").string(), motionToJson(motion, scene.sceneFrame));
    outputs.addText((out / "motion.bvh").string(), motionToBvh(motion, options.character));
    GltfOptions gltf;
    if (options.character) gltf = gltfOptions(scene, *options.character, motion);
    else gltf.goal = scene.goalRoot;
    const std::string glb = motionToGlb(motion, environment.mesh, gltf);
    if (options.viewerPage) outputs.addText((out / "viewer.html").string(), viewerHtml(*options.viewerPage, glb));
    outputs.addText((out / "motion.glb").string(), glb);
    outputs.addText((out / "preview.svg").string(), previewSvg(environment, motion));
  }
  outputs.addText((out / "report.json").string(), reportToJson(report, scene.sceneFrame));
  outputs.commit();
}

}  // namespace clamber
