// clamber plan SCENE.json -o OUTDIR [--seed N] [--time-limit S] [--quiet]
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <glm/geometric.hpp>

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "src/scene/Environment.h"
#include "src/character/Planar10.h"
#include "src/planner/Planner.h"
#include "src/motion/Preview.h"
#include "src/motion/Verify.h"
#include "tools/Commands.h"

namespace clamber::cli {
namespace {

struct PlanOptions {
  std::string scene, outdir;
  std::optional<std::string> seed;       // unset: the scene's planner.seed
  std::optional<std::string> timeLimit;  // unset: the scene's planner.time_limit_s
  bool quiet = false;
  bool partial = false;      // on failure, draw the last attempt to OUTDIR/partial.svg
};

int runPlan(const PlanOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  Scene scene = loadScene(options.scene);
  if (options.seed) scene.planner.seed = parseSeed(*options.seed, "--seed");
  if (options.timeLimit) scene.planner.timeLimitSeconds = parseTimeLimit(*options.timeLimit, "--time-limit");
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(options.outdir, ec);
  if (ec || !fs::is_directory(options.outdir)) throw InputError(options.outdir, "cannot create output folder");

  const double limit = scene.planner.timeLimitSeconds;
  auto at = [&](double fraction) {
    return started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(fraction * limit));
  };
  auto say = [&](const std::string& line) {
    if (!options.quiet) std::cerr << "clamber: " << line << "\n";
  };

  PlanReport failed;
  failed.seed = scene.planner.seed;
  const std::string reportPath = (fs::path(options.outdir) / "report.json").string();
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, true);
  say("field: " + std::to_string(environment->fieldVoxels) + " cells in " +
      std::to_string(environment->fieldBuildSeconds) + " s, " + std::to_string(environment->grasps.size()) +
      " grasp points");

  std::unique_ptr<CharacterModel> character;
  if (scene.space == Space::Planar) {
    const double along = glm::dot(scene.goalRoot - scene.startRoot, scene.plane->u);
    character = makePlanar10(*scene.plane, along >= 0 ? 1.0 : -1.0);
  } else {
    character = makeCharacter(scene.character, nullptr);
  }

  PlannerParams params;
  ProgressSink progress;
  if (!options.quiet) progress = [&](const std::string& line) { say(line); };
  PlanResult result;
  try {
    result = planMotion(*environment, *character, params, scene.planner.seed, at(0.85), at(0.95), progress);
  } catch (const PlanningFailure& e) {
    failed.failureReason = e.what();
    failed.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
    OutputSet outputs;
    outputs.addText(reportPath, reportToJson(failed));
    outputs.commit();
    throw;
  }
  result.report.fieldVoxels = environment->fieldVoxels;
  result.report.fieldBuildSeconds = environment->fieldBuildSeconds;
  result.report.planSeconds = std::chrono::duration<double>(Clock::now() - started).count();
  if (!result.report.solved) {
    OutputSet outputs;
    outputs.addText(reportPath, reportToJson(result.report));
    if (options.partial && scene.space == Space::Planar && !result.motion.frames.empty())
      outputs.addText((fs::path(options.outdir) / "partial.svg").string(), previewSvg(*environment, result.motion));
    outputs.commit();
    throw PlanningFailure(result.report.failureReason + " (" + std::to_string(limit) + " s, seed " +
                          std::to_string(scene.planner.seed) + ")");
  }

  const VerifyResult check = verifyMotion(*environment, result.motion);
  result.report.maxPenetrationMetres = check.maxPenetration;
  result.report.maxContactDriftMetres = check.maxContactDrift;
  for (const std::string& failure : check.failures) say("warning: " + failure);

  const fs::path out(options.outdir);
  // All of the run's files or none of them (geometry/AtomicWrite.h): add new outputs here.
  OutputSet outputs;
  outputs.addText((out / "motion.json").string(), motionToJson(result.motion, scene.sceneFrame));
  outputs.addText((out / "motion.bvh").string(), motionToBvh(result.motion));
  if (scene.space == Space::Planar) outputs.addText((out / "preview.svg").string(), previewSvg(*environment, result.motion));
  outputs.addText(reportPath, reportToJson(result.report));
  outputs.commit();
  say("planned " + std::to_string(result.report.frames) + " frames in " + std::to_string(result.report.planSeconds) +
      " s; " + std::to_string(result.report.graspChanges) + " grasp changes, " +
      std::to_string(result.report.modeChanges) + " mode changes; verify " + (check.passed ? "ok" : "FAILED"));
  return check.passed ? 0 : 1;
}

}  // namespace

void addPlanCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand("plan", "plan a motion: writes OUTDIR/motion.json, motion.bvh, report.json, preview.svg");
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
  sub->add_flag("--partial", options->partial, "on failure, draw the search's last attempt to OUTDIR/partial.svg");
  sub->callback([&run, options] { run = [options] { return runPlan(*options); }; });
}

}  // namespace clamber::cli
