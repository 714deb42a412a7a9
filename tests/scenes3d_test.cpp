// The bundled 3D scenes as the planner will meet them: each loads, its mesh is closed, the
// humanoid can stand at its start and its goal (the standing pose's soles on the floor, no
// capsule in a solid, the feet put on the ground by the legs' IK), the goal's wavefront reaches the start, and the automatic grasps hold
// the footholds the scene is about (every tread of spiral3d, every riser of risers3d).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/Standing.h"

namespace clamber {
namespace {

using glm::dvec3;
using testing::standingProblem;

std::string scenePath(const std::string& name) { return std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + name + "/scene.json"; }

struct Bundled {
  std::unique_ptr<Environment> environment;
  std::unique_ptr<CharacterModel> humanoid;
};

Bundled load(const std::string& name, bool withField) {
  const Scene scene = loadScene(scenePath(name));
  Bundled b;
  b.environment = buildEnvironment(scene, withField);
  b.humanoid = makeCharacter(scene.character, nullptr);
  return b;
}

class BundledScene3d : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledScene3d, TheHumanoidStandsAtItsStartAndGoal) {
  const Bundled b = load(GetParam(), false);
  const Scene& scene = b.environment->scene;
  EXPECT_EQ(scene.character, "humanoid");
  EXPECT_TRUE(b.environment->solidsClosed);
  // Facing along the way to the goal, and the other way round at the goal, as a walk ends.
  dvec3 towards = scene.goalRoot - scene.startRoot;
  towards.y = 0.0;
  for (const dvec3& forward : {towards, -towards, dvec3(1, 0, 0), dvec3(0, 0, 1)}) {
    EXPECT_EQ(standingProblem(*b.environment, *b.humanoid, scene.startRoot, forward), "") << GetParam() << " start";
    EXPECT_EQ(standingProblem(*b.environment, *b.humanoid, scene.goalRoot, forward), "") << GetParam() << " goal";
  }
}

// The check itself can fail: a pelvis 0.3 m too high leaves the ground beyond the legs'
// reach, 2 m too high beyond the search; one in the dividing wall of rooms3d (x 5.0-5.2)
// buries the body.
TEST(StandingCheck, RefusesFloatingAndBuriedPoses) {
  const Bundled b = load("rooms3d", false);
  const dvec3 start = b.environment->scene.startRoot;
  EXPECT_NE(standingProblem(*b.environment, *b.humanoid, start + dvec3(0, 0.3, 0), {1, 0, 0}).find("cannot reach"),
            std::string::npos);
  EXPECT_NE(standingProblem(*b.environment, *b.humanoid, start + dvec3(0, 2.0, 0), {1, 0, 0}).find("no ground"),
            std::string::npos);
  EXPECT_NE(standingProblem(*b.environment, *b.humanoid, dvec3(5.1, start.y, 2.0), {1, 0, 0}).find("is in a solid"),
            std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Meshes, BundledScene3d,
                         ::testing::Values("rooms3d", "stairs3d", "crawl3d", "spiral3d", "risers3d", "bars3d", "climbwall3d",
                                           "course3d"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// The load grasps on horizontal tops at height y (within 1 cm) that satisfy `where`.
template <class Where>
std::size_t loadGraspsAt(const Environment& environment, double y, Where where) {
  std::size_t count = 0;
  for (const GraspPoint& g : environment.grasps)
    if (g.type == GraspType::Load && std::fabs(g.p.y - y) < 0.01 && g.n.y > 0.99 && where(g.p)) ++count;
  return count;
}

TEST(SpiralStaircase, EveryTreadHoldsFootholdsAndTheLandingIsReachable) {
  const Bundled b = load("spiral3d", true);
  const Environment& environment = *b.environment;
  constexpr double kPi = 3.14159265358979323846;
  const dvec3 centre(4.0, 0.0, 4.0);
  for (int i = 1; i <= 12; ++i) {
    // Tread i spans 22.5 degrees from 270 + 22.5 (i - 1), 0.12 to 1.4 m from the newel's axis.
    const double a0 = 1.5 * kPi + (i - 1) * kPi / 8;
    const std::size_t footholds = loadGraspsAt(environment, 0.18 * i, [&](const dvec3& p) {
      const double radius = std::hypot(p.x - centre.x, p.z - centre.z);
      double angle = std::atan2(p.z - centre.z, p.x - centre.x);
      while (angle < a0 - 1e-9) angle += 2 * kPi;
      return radius > 0.3 && radius < 1.35 && angle <= a0 + kPi / 8 + 1e-9;
    });
    EXPECT_GE(footholds, 3u) << "tread " << i;
  }
  // Up the stair is the only way to the landing: the wavefront from the goal reaches the start,
  // along a path longer than the straight line.
  const double start = (*environment.potential)(environment.scene.startRoot);
  ASSERT_TRUE(std::isfinite(start));
  EXPECT_GT(start, glm::length(environment.scene.goalRoot - environment.scene.startRoot) + 1.0);
}

TEST(GameLevelRisers, EachRiserTopHoldsFootholdsAcrossTheFlight) {
  const Bundled b = load("risers3d", true);
  const Environment& environment = *b.environment;
  for (int i = 1; i <= 3; ++i) {
    const double y = 0.4 * i;
    // Up: tread i over x 2.0 + 0.5 (i - 1) .. 2.5 + 0.5 (i - 1); down: its mirror past the landing.
    const double upX0 = 2.0 + 0.5 * (i - 1), downX0 = 5.0 + 0.5 * (3 - i);
    auto across = [](const dvec3& p) { return p.z > 1.05 && p.z < 2.95; };
    EXPECT_GE(loadGraspsAt(environment, y, [&](const dvec3& p) { return across(p) && p.x > upX0 && p.x < upX0 + 0.5; }), 3u)
        << "up riser " << i;
    if (i < 3) {
      EXPECT_GE(loadGraspsAt(environment, y,
                             [&](const dvec3& p) { return across(p) && p.x > downX0 && p.x < downX0 + 0.5; }),
                3u)
          << "down riser " << i;
    }
  }
  const double start = (*environment.potential)(environment.scene.startRoot);
  ASSERT_TRUE(std::isfinite(start));
  EXPECT_GT(start, glm::length(environment.scene.goalRoot - environment.scene.startRoot));
}

}  // namespace
}  // namespace clamber
