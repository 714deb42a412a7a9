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
  std::optional<std::string> seed;       // unset: the scene's planner.seed
  std::optional<std::string> timeLimit;  // unset: the scene's planner.time_limit_s
  bool quiet = false;
  bool partial = false;      // on failure, draw the last attempt to OUTDIR/partial.svg
  bool noViewer = false;     // skip OUTDIR/viewer.html
};

int runPlan(const PlanOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  Scene scene = loadScene(options.scene);
  if (options.seed) scene.planner.seed = parseSeed(*options.seed, "--seed");
  if (options.timeLimit) scene.planner.timeLimitSeconds = parseTimeLimit(*options.timeLimit, "--time-limit");
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool folderExisted = fs::exists(options.outdir, ec);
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

  ScenePlan plan;
  try {
    plan = planScene(scene, started, progress);
  } catch (const InputError&) {
    // Bad input leaves nothing behind, not even the folder this run made (it is empty).
    if (!folderExisted) fs::remove(options.outdir, ec);
    throw;
  }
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
  // Kept as text and parsed by parseSeed/parseTimeLimit: CLI11's own conversion saturates
  // 2^64 and lets nan through.
  sub->add_option_function<std::string>(
      "--seed", [options](const std::string& text) { options->seed = text; },
      "random seed, an integer in [0, 2^64) (default: the scene's planner.seed)");
  sub->add_option_function<std::string>(
      "--time-limit", [options](const std::string& text) { options->timeLimit = text; },
      "time limit in seconds, in (0, 1e6] (default: the scene's planner.time_limit_s)");
  sub->add_flag("--quiet", options->quiet, "no progress output");
  sub->add_flag("--no-viewer", options->noViewer, "do not write OUTDIR/viewer.html");
  sub->add_flag("--partial", options->partial, "on failure, draw the search's last attempt to OUTDIR/partial.svg");
  sub->callback([&run, options] { run = [options] { return runPlan(*options); }; });
}

}  // namespace clamber::cli
