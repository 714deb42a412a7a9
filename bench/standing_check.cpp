// standing_check SCENE.json...: whether the humanoid can stand at each scene's start and goal
// (tests/support/Standing.h: its standing pose, each foot put on the ground below by its leg
// IK, no capsule in a solid). For scenes outside meshes/, such as bench/corpus3d's fetched
// ones (docs/corpus3d.md); the bundled 3D scenes are checked by tests/scenes3d_test.cpp.
// Prints one line per end; exit 0 when every end is standable, 1 when one is not, 2 on bad input.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "geometry/Error.h"
#include "src/character/Character.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"
#include "tests/support/Standing.h"

int main(int argc, char** argv) {
  using namespace clamber;
  if (argc < 2) {
    std::fprintf(stderr, "usage: standing_check SCENE.json...\n");
    return 2;
  }
  bool all = true;
  for (int a = 1; a < argc; ++a) {
    try {
      const Scene scene = loadScene(argv[a]);
      const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
      const std::unique_ptr<CharacterModel> humanoid = makeCharacter(scene.character, nullptr);
      glm::dvec3 towards = scene.goalRoot - scene.startRoot;
      towards.y = 0.0;
      const std::string start = testing::standingProblem(*environment, *humanoid, scene.startRoot, towards);
      const std::string goal = testing::standingProblem(*environment, *humanoid, scene.goalRoot, -towards);
      std::printf("%s: %zu triangles, %zu grasps; start: %s; goal: %s\n", argv[a], environment->mesh.triangles.size(),
                  environment->grasps.size(), start.empty() ? "stands" : start.c_str(),
                  goal.empty() ? "stands" : goal.c_str());
      all = all && start.empty() && goal.empty();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "standing_check: %s\n", e.what());
      return 2;
    }
  }
  return all ? 0 : 1;
}
