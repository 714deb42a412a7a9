// scene.json reader (sceneFromJson): the whole file is the input.
#include "fuzz/FuzzSupport.h"
#include "src/scene/Scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clamber::fuzz::expectReadOrInputError(
      [&] { clamber::sceneFromJson(clamber::fuzz::bytesOf(data, size), "fuzz/scene.json"); });
}
