#pragma once
// A bundled scene planned as `clamber plan` plans it (planScene: plan, then verify) with a
// given seed, and what the end-to-end tests of the 3D legs assert first about it: solved and
// verified, and the modes of its segments in order.

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/motion/Motion.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Scene.h"

namespace clamber::testing {

// The scene at `path` planned with `seed`, its time limit the scene's own.
inline ScenePlan planWithSeed(const std::string& path, unsigned long long seed) {
  Scene scene = loadScene(path);
  scene.planner.seed = seed;
  return planScene(scene, std::chrono::steady_clock::now(), nullptr);
}

// Success when the plan is solved and its motion passed verify; else the reason or verify's
// first failure line.
inline ::testing::AssertionResult solvedAndVerified(const ScenePlan& plan) {
  if (!plan.result.report.solved) return ::testing::AssertionFailure() << "not solved: " << plan.result.report.failureReason;
  if (!plan.check.passed)
    return ::testing::AssertionFailure() << "verify: " << (plan.check.failures.empty() ? "" : plan.check.failures[0]);
  return ::testing::AssertionSuccess();
}

// The modes of the report's segments, in order.
inline std::vector<Mode> segmentModes(const PlanReport& report) {
  std::vector<Mode> modes;
  for (const MotionSegment& segment : report.segments) modes.push_back(segment.mode);
  return modes;
}

}  // namespace clamber::testing
