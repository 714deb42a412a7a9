#pragma once
// `clamber verify`: re-checks a motion against its scene, every check of CONTRACT.md
// ("What verify checks"): kinematics, contacts and drift, collision and tunnelling,
// joint limits, continuity, support, ends, and (2D) planarity. Collision in 2D is against
// the plane's section (Environment::collision is built from it).

#include <cstddef>
#include <string>
#include <vector>

#include "src/scene/Environment.h"
#include "src/motion/Motion.h"

namespace clamber {

struct VerifyOptions {
  double linkLengthTolerance = 1e-4;  // [m]
  double contactTolerance = 0.01;     // effector to grasp point [m]
  double driftTolerance = 0.002;      // effector movement while a contact persists [m]
  double penetrationTolerance = 0.01; // capsule penetration [m]
  double maxJointStep = 0.10;         // per frame [m]
  double planeTolerance = 0.001;      // 2D: distance of joints from the plane [m]
  double startTolerance = 0.01;       // first frame's root to the scene's start root [m]
  double graspSurfaceTolerance = 0.02;  // a used grasp point to the environment surface [m]
  double configurationTolerance = 1e-4;  // joints_world to forward kinematics of q [m]
  std::size_t linesPerCheck = 5;      // failure lines kept per check (the rest are counted)
};

struct VerifyResult {
  bool passed = true;
  std::vector<std::string> failures;  // one line each: "frame 12: collision: l_shin penetrates by 0.034 m"
  // Names of the checks that failed, in CONTRACT order: "structure" (the motion does not fit
  // its own skeleton), "kinematics", "contacts", "collision", "limits", "continuity",
  // "support", "ends", "plane".
  std::vector<std::string> failedChecks;
  std::size_t failureCount = 0;       // all failures found, including lines not kept
  double maxPenetration = 0.0;
  double maxContactDrift = 0.0;
  double maxContactDistance = 0.0;
  double maxJointStep = 0.0;
  double maxLinkLengthError = 0.0;
  // Whether frames[].q was checked: true when the motion's skeleton is the scene's character's
  // (same joints), so that forward kinematics of q must reproduce joints_world (a
  // "kinematics" failure otherwise) and q must lie within the character's coordinate ranges
  // (a "limits" failure). A motion in a skeleton of its own is checked from positions alone.
  bool configurationChecked = false;
  double maxConfigurationError = 0.0;  // [m], over every joint of every frame checked
};

// The result as `clamber verify --json` prints it (one JSON object, 2-space indent):
// passed, frames, failed_checks, failure_count, failures, the max_* figures in metres and
// q_checked.
std::string verifyResultToJson(const VerifyResult& result, std::size_t frameCount);

VerifyResult verifyMotion(const Environment& environment, const Motion& motion,
                          const VerifyOptions& options = {});

}  // namespace clamber
