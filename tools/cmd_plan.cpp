// clamber plan SCENE.json -o OUTDIR [--seed N] [--time-limit S] [--quiet] [--no-viewer]
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "geometry/Error.h"
#include "src/motion/PlanOutputs.h"
#include "src/motion/Viewer.h"
#include "src/planner/PlanScene.h"
#include "tools/Commands.h"

namespace clamber::cli {
namespace {

struct PlanOptions {
  std::string scene, outdir;
  long long seed = -1;       // -1: the scene's planner.seed
  double timeLimit = -1.0;   // <0: the scene's planner.time_limit_s
  bool quiet = false;
  bool partial = false;      // on failure, draw the last attempt to OUTDIR/partial.svg
  bool noViewer = false;     // skip OUTDIR/viewer.html
};

int runPlan(const PlanOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  Scene scene = loadScene(options.scene);
  // The humanoid and its IK exist (src/character/Humanoid.h), but the planner does not yet
  // find 3D walks (docs/planner.md, "3D"): refuse rather than search for a minute in vain.
  if (scene.space == Space::Spatial)
    throw InputError(scene.path, "3d planning is not available yet (the humanoid character is; the 3D locomotion rules are not)");
  if (options.seed >= 0) scene.planner.seed = static_cast<unsigned long long>(options.seed);
  if (options.timeLimit >= 0.0) {
    if (!(options.timeLimit > 0.0) || !std::isfinite(options.timeLimit) || options.timeLimit > 1e6)
      throw InputError("--time-limit must be a positive number of seconds, got " + std::to_string(options.timeLimit));
    scene.planner.timeLimitSeconds = options.timeLimit;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(options.outdir, ec);
  if (ec || !fs::is_directory(options.outdir)) throw InputError(options.outdir, "cannot create output folder");

  auto say = [&](const std::string& line) {
    if (!options.quiet) std::cerr << "clamber: " << line << "\n";
  };

  std::string whyNoViewer;
  std::optional<std::string> viewerPage;
  if (!options.noViewer && !(viewerPage = loadViewerPage(whyNoViewer)))
    say("warning: viewer.html will not be written: " + whyNoViewer);

  ProgressSink progress;
  if (!options.quiet) progress = [&](const std::string& line) { say(line); };

  const ScenePlan plan = planScene(scene, started, progress);
  const PlanReport& report = plan.result.report;
  PlanOutputOptions outputs;
  outputs.drawPartial = options.partial;
  outputs.character = plan.character.get();
  if (viewerPage) outputs.viewerPage = &*viewerPage;
  writePlanOutputs(options.outdir, *plan.environment, plan.result.motion, report, outputs);
  if (!report.solved) throw PlanningFailure(plan.failureMessage);

  for (const std::string& failure : plan.check.failures) say("warning: " + failure);
  say("planned " + std::to_string(report.frames) + " frames in " + std::to_string(report.planSeconds) + " s; " +
      std::to_string(report.graspChanges) + " grasp changes, " + std::to_string(report.modeChanges) +
      " mode changes; verify " + (plan.check.passed ? "ok" : "FAILED"));
  return plan.check.passed ? 0 : 1;
}

}  // namespace

void addPlanCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand("plan", "plan a motion: writes OUTDIR/motion.json, motion.bvh, motion.glb, report.json, preview.svg, viewer.html");
  sub->add_option("scene", options->scene, "scene.json (clamber.scene/1)")->required();
  sub->add_option("-o,--output", options->outdir, "output folder")->required();
  sub->add_option("--seed", options->seed, "random seed (default: the scene's planner.seed)");
  sub->add_option("--time-limit", options->timeLimit, "time limit in seconds (default: the scene's planner.time_limit_s)");
  sub->add_flag("--quiet", options->quiet, "no progress output");
  sub->add_flag("--no-viewer", options->noViewer, "do not write OUTDIR/viewer.html");
  sub->add_flag("--partial", options->partial, "on failure, draw the search's last attempt to OUTDIR/partial.svg");
  sub->callback([&run, options] { run = [options] { return runPlan(*options); }; });
}

}  // namespace clamber::cli
