#pragma once
// Verifying a test's hand-made motion with its own ends as start and goal, and reading the
// failure lines back: shared by tests/verify3d_test.cpp and tests/verify_q_test.cpp.

#include <string>

#include "src/motion/Motion.h"
#include "src/motion/Verify.h"
#include "src/scene/Environment.h"

namespace clamber::testing {

// `motion` verified in `environment` whose scene starts and ends where the motion does.
inline VerifyResult verifyWithEnds(Environment& environment, const Motion& motion) {
  environment.scene.startRoot = motion.frames.front().jointsWorld[0];
  environment.scene.goalRoot = motion.frames.back().jointsWorld[0];
  environment.scene.goalTolerance = 0.3;
  VerifyOptions options;
  options.linesPerCheck = 100000;  // every failure line, so a test can look for any of them
  return verifyMotion(environment, motion, options);
}

// The failure lines, indented, for a test's message.
inline std::string describe(const VerifyResult& result) {
  std::string text;
  for (const std::string& line : result.failures) text += "  " + line + "\n";
  return text;
}

// Whether some failure line contains `part`.
inline bool hasLine(const VerifyResult& result, const std::string& part) {
  for (const std::string& line : result.failures)
    if (line.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace clamber::testing
