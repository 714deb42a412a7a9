// Restarts (docs/planner.md, "Restarts"): a search attempt that has spent its backtracks
// starts afresh from the start posture on a new random stream. Shown on meshes/scramble2d
// with a search made to backtrack sooner (after 4 rounds without progress, not 30), where
// seed 2 wanders off and backtracks 49 times in 10 s without reaching the goal while seeds 1
// and 3 solve after 3 and 4 backtracks.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "src/character/SceneCharacter.h"
#include "src/motion/Verify.h"
#include "src/planner/Planner.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace {

using namespace clamber;

struct ScramblePlan {
  std::unique_ptr<Environment> environment;
  PlanResult result;
};

ScramblePlan planScramble(unsigned long long seed, int restartAfterBacktracks, int seconds) {
  const Scene scene = loadScene(CLAMBER_SOURCE_DIR "/meshes/scramble2d/scene.json");
  ScramblePlan plan;
  plan.environment = buildEnvironment(scene, true);
  const std::unique_ptr<CharacterModel> character = makeSceneCharacter(scene);
  PlannerParams params;
  params.stallRoundsBeforeBacktrack = 4;
  params.restartAfterBacktracks = restartAfterBacktracks;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  plan.result = planMotion(*plan.environment, *character, params, seed, end, end, {});
  return plan;
}

TEST(Restart, ASeedThatWandersOffSolvesOnceItsAttemptStartsAfresh) {
  const ScramblePlan plan = planScramble(2, 6, 120);
  const PlanReport& report = plan.result.report;
  ASSERT_TRUE(report.solved) << report.failureReason;
  EXPECT_GE(report.restarts, 1u);
  // Every attempt but the last spent its whole budget (6, 12, 24, ...): the report's
  // backtracks are the sum over the attempts.
  EXPECT_GE(report.backtracks, 6 * ((std::size_t(1) << report.restarts) - 1));
  EXPECT_EQ(report.seed, 2u);
  const VerifyResult verified = verifyMotion(*plan.environment, plan.result.motion);
  EXPECT_TRUE(verified.passed) << (verified.failures.empty() ? "" : verified.failures.front());
}

TEST(Restart, TheSameSeedRestartsTheSameWay) {
  const ScramblePlan a = planScramble(2, 6, 120);
  const ScramblePlan b = planScramble(2, 6, 120);
  ASSERT_TRUE(a.result.report.solved && b.result.report.solved);
  EXPECT_EQ(a.result.report.restarts, b.result.report.restarts);
  ASSERT_EQ(a.result.motion.frames.size(), b.result.motion.frames.size());
  for (std::size_t f = 0; f < a.result.motion.frames.size(); ++f)
    ASSERT_EQ(a.result.motion.frames[f].q, b.result.motion.frames[f].q) << "frame " << f;
}

// The first attempt runs on the user's seed itself: a search that needs no restart gives the
// motion it gave before restarts existed.
TEST(Restart, ASearchWithinItsBudgetIsTheSearchWithoutRestarts) {
  const ScramblePlan within = planScramble(1, 6, 120);
  const ScramblePlan never = planScramble(1, 1000000, 120);
  ASSERT_TRUE(within.result.report.solved && never.result.report.solved);
  EXPECT_EQ(within.result.report.restarts, 0u);
  ASSERT_EQ(within.result.motion.frames.size(), never.result.motion.frames.size());
  for (std::size_t f = 0; f < within.result.motion.frames.size(); ++f)
    ASSERT_EQ(within.result.motion.frames[f].q, never.result.motion.frames[f].q) << "frame " << f;
}

}  // namespace
