#pragma once
// One planning run of a loaded scene, exactly as `clamber plan` makes it: build the
// environment and field, choose the character, search until 85 % of the time limit,
// smooth by 95 %, verify the result. Used by the CLI and the Python module.

#include <chrono>
#include <memory>
#include <string>

#include "src/character/Character.h"
#include "src/motion/Verify.h"
#include "src/planner/Planner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace clamber {

struct ScenePlan {
  std::shared_ptr<const Environment> environment;
  std::shared_ptr<const CharacterModel> character;  // the scene's character, as planned with
  PlanResult result;       // report: field figures, planSeconds since `started`, verify figures
  VerifyResult check;      // filled when result.report.solved
  // When unsolved, the CLI's "no path" line: the reason, with time limit and seed.
  std::string failureMessage;
};

// Plans with scene.planner.seed and scene.planner.timeLimitSeconds, counted from `started`.
// Throws InputError for a scene the environment or planner rejects (bad mesh, start in
// collision). An unreachable goal or no path in time is not thrown: report.solved is false.
ScenePlan planScene(const Scene& scene, std::chrono::steady_clock::time_point started,
                    const ProgressSink& progress);

}  // namespace clamber
