#include "src/legs/LegEnvironment.h"

#include <exception>

#include <glm/geometric.hpp>

#include "src/legs/walk/GuidePlanner.h"

namespace clamber {

std::optional<double> surfaceBelow(const CollisionWorld& world, const glm::dvec3& p, double depth) {
  const glm::dvec3 up(0.0, 1.0, 0.0);
  auto hits = [&](double d) { return world.segmentHits(glm::vec3(p), glm::vec3(p - up * d)); };
  if (!hits(depth)) return std::nullopt;
  double lo = 0.0, hi = depth;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hits(mid) ? hi : lo) = mid;
  }
  return p.y - hi;
}

std::unique_ptr<Environment> legEnvironment(const Environment& env, const glm::dvec3& start, const glm::dvec3& goal,
                                            double tolerance) {
  auto out = std::make_unique<Environment>();
  out->scene = env.scene;
  out->scene.startRoot = start;
  out->scene.goalRoot = goal;
  out->scene.goalTolerance = tolerance;
  out->mesh = env.mesh;
  out->collision = std::make_unique<CollisionWorld>(out->mesh);
  out->solidsClosed = env.solidsClosed;
  out->grasps = env.grasps;
  return out;
}

bool appendLeg(Motion& route, const Motion& leg) {
  if (leg.frames.empty() || leg.grasps.size() < route.grasps.size()) return false;
  if (!route.frames.empty()) {
    const MotionFrame &last = route.frames.back(), &first = leg.frames.front();
    if (last.q != first.q || last.contacts.size() != first.contacts.size()) return false;
    for (std::size_t c = 0; c < last.contacts.size(); ++c)
      if (last.contacts[c].effector != first.contacts[c].effector || last.contacts[c].grasp != first.contacts[c].grasp)
        return false;
  }
  for (std::size_t g = 0; g < route.grasps.size(); ++g)
    if (route.grasps[g].p != leg.grasps[g].p) return false;
  route.grasps = leg.grasps;
  route.frames.insert(route.frames.end(), leg.frames.begin() + (route.frames.empty() ? 0 : 1), leg.frames.end());
  return true;
}

PlanResult unsolvedLeg(unsigned long long seed, const std::string& reason,
                       std::chrono::steady_clock::time_point started) {
  PlanResult result;
  result.report.seed = seed;
  result.report.failureReason = reason;
  result.report.planSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::optional<PlanResult> walkStretch(const Environment& leg, const CharacterModel& character,
                                      const PlannerParams& params, unsigned long long seed,
                                      std::chrono::steady_clock::time_point searchEnd,
                                      std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                                      const std::string& what, std::string& failure) {
  try {
    PlanResult walked = planAlongGuide(leg, character, params, seed, searchEnd, finishEnd, progress);
    if (walked.report.solved && !walked.motion.frames.empty()) return walked;
    failure = what + ": " + walked.report.failureReason;
  } catch (const std::exception& e) {
    failure = what + ": " + e.what();
  }
  return std::nullopt;
}

void finishLegReport(PlanResult& result, const Scene& scene, unsigned long long seed, const std::string& unreached,
                     std::chrono::steady_clock::time_point started) {
  const Motion& motion = result.motion;
  PlanReport& report = result.report;
  summariseMotion(motion, report);
  report.seed = seed;
  report.solved = glm::length(motion.frames.back().jointsWorld[0] - scene.goalRoot) <= scene.goalTolerance;
  if (!report.solved) report.failureReason = unreached;
  report.planSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

}  // namespace clamber
