// Loads a scene through the installed library and prints what its environment holds.
#include <iostream>

#include "geometry/Error.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const clamber::Scene scene = clamber::loadScene(argv[1]);
    const auto environment = clamber::buildEnvironment(scene, false);
    std::cout << "triangles " << environment->mesh.triangles.size() << " grasps " << environment->grasps.size()
              << "\n";
  } catch (const clamber::InputError& e) {
    std::cerr << "app: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
