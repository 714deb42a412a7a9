#include "src/planner/PlanScene.h"

#include <cstdio>

#include <glm/geometric.hpp>

#include "geometry/Error.h"
#include "src/character/Planar10.h"

namespace clamber {

ScenePlan planScene(const Scene& scene, std::chrono::steady_clock::time_point started,
                    const ProgressSink& progress) {
  using Clock = std::chrono::steady_clock;
  const double limit = scene.planner.timeLimitSeconds;
  auto at = [&](double fraction) {
    return started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(fraction * limit));
  };
  auto secondsSinceStart = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };

  ScenePlan plan;
  std::shared_ptr<CharacterModel> character;
  if (scene.space == Space::Planar) {
    const double along = glm::dot(scene.goalRoot - scene.startRoot, scene.plane->u);
    character = makePlanar10(*scene.plane, along >= 0 ? 1.0 : -1.0);
  } else {
    character = makeCharacter(scene.character, nullptr);
  }
  plan.character = character;

  // The wavefront field is the single-phase core's potential. A two-phase walker plans on
  // its own walking wavefront (GuidePlanner.h) and never reads it, so it is not built; the
  // goal checks the field would make are then made against the mesh (checkGoalRoom), and
  // report.json's field says 0 voxels in 0 s, which is what was built.
  const bool withField = character->planningStrategy() == PlanningStrategy::WholeBody;
  std::shared_ptr<Environment> environment = buildEnvironment(scene, withField);
  if (!withField) checkGoalRoom(*environment);
  plan.environment = environment;
  // The scene's own checks (a root inside a solid) come first, in buildEnvironment.
  if (progress)
    progress("field: " + std::to_string(environment->fieldVoxels) + " cells in " +
             std::to_string(environment->fieldBuildSeconds) + " s, " + std::to_string(environment->grasps.size()) +
             " grasp points");

  PlannerParams params;
  try {
    plan.result = planMotion(*environment, *character, params, scene.planner.seed, at(0.85), at(0.95), progress);
  } catch (const PlanningFailure& e) {
    plan.result = PlanResult{};
    plan.result.report.seed = scene.planner.seed;
    plan.result.report.failureReason = e.what();
    plan.result.report.planSeconds = secondsSinceStart();
    plan.failureMessage = e.what();
    return plan;
  }
  PlanReport& report = plan.result.report;
  report.fieldVoxels = environment->fieldVoxels;
  report.fieldBuildSeconds = environment->fieldBuildSeconds;
  report.planSeconds = secondsSinceStart();
  if (!report.solved) {
    char limitText[32];
    std::snprintf(limitText, sizeof limitText, "%g", limit);
    plan.failureMessage = report.failureReason + " (" + limitText + " s, seed " +
                          std::to_string(scene.planner.seed) + ")";
    return plan;
  }
  report.segments = motionSegments(plan.result.motion);
  plan.check = verifyMotion(*environment, plan.result.motion);
  report.maxPenetrationMetres = plan.check.maxPenetration;
  report.maxContactDriftMetres = plan.check.maxContactDrift;
  return plan;
}

}  // namespace clamber
