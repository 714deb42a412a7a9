// clamber verify SCENE.json MOTION.json [--quiet] [--json]
//
// Re-checks a motion against its scene (CONTRACT.md, "What verify checks"). Exit 0 when
// every check holds, 1 when any fails (the files were fine, the motion is not), 2 when a
// file is missing or malformed. The failures, or one "verify: ok" line, go to stdout.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "geometry/Error.h"
#include "src/scene/Environment.h"
#include "src/motion/Motion.h"
#include "src/scene/Scene.h"
#include "src/motion/Verify.h"
#include "tools/Commands.h"

namespace clamber::cli {

namespace {

struct VerifyCommandOptions {
  std::string scenePath, motionPath;
  bool quiet = false;  // exit code only
  bool json = false;   // the result as one JSON object
};

std::string figure(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f m", metres);
  return buffer;
}

int runVerify(const VerifyCommandOptions& options) {
  const Scene scene = loadScene(options.scenePath);
  const Motion motion = loadMotion(options.motionPath, scene.sceneFrame);
  const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
  const VerifyResult result = verifyMotion(*environment, motion);

  if (options.json) {
    std::cout << verifyResultToJson(result, motion.frames.size()) << "\n";
  } else if (!options.quiet) {
    if (result.passed) {
      std::cout << "verify: ok: " << motion.frames.size() << " frames, max penetration " << figure(result.maxPenetration)
                << ", max drift " << figure(result.maxContactDrift)
                << (result.configurationChecked ? ", q matches joints_world"
                                                : ", q not checked (the skeleton is not the scene's character's)")
                << "\n";
    } else {
      for (const std::string& line : result.failures) std::cout << "verify: " << line << "\n";
      std::string checks;
      for (const std::string& name : result.failedChecks) checks += (checks.empty() ? "" : ", ") + name;
      std::cout << "verify: FAILED: " << result.failureCount << " failures in " << motion.frames.size()
                << " frames (" << checks << ")\n";
    }
  }
  return result.passed ? 0 : 1;
}

}  // namespace

void addVerifyCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<VerifyCommandOptions>();
  auto* sub = app.add_subcommand(
      "verify", "re-checks a motion against its scene; exit 0 only when every check holds, 1 when one fails");
  sub->add_option("SCENE", options->scenePath, "scene.json the motion was planned for")->required();
  sub->add_option("MOTION", options->motionPath, "motion.json to check")->required();
  sub->add_flag("--quiet", options->quiet, "print nothing; the exit code tells");
  sub->add_flag("--json", options->json, "print the result as a JSON object");
  sub->callback([&run, options] { run = [options] { return runVerify(*options); }; });
}

}  // namespace clamber::cli
