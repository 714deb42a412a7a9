// A scene's explicit grasp list: the input is the value of "grasps", inside a valid 2D scene,
// so every mutation reaches the grasp reader (and the in-plane check) past the rest.
#include "fuzz/FuzzSupport.h"
#include "src/scene/Scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string scene =
      R"({"format": "clamber.scene/1", "space": "2d", "environment": {"mesh": "wall.obj"},
          "plane": {"origin": [0, 0, 0], "normal": [0, 0, 1]}, "character": "planar10",
          "start": {"root": [0.5, 0.9, 0]}, "goal": {"root": [2, 3, 0], "tolerance": 0.3},
          "grasps": )" +
      clamber::fuzz::bytesOf(data, size) + "}";
  return clamber::fuzz::expectReadOrInputError([&] { clamber::sceneFromJson(scene, "fuzz/scene.json"); });
}
