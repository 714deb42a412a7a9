// Mesh reader (loadMeshFromBytes) on the format CLAMBER_FUZZ_EXTENSION names.
#include "fuzz/FuzzSupport.h"
#include "geometry/Mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clamber::fuzz::expectReadOrInputError([&] {
    const clamber::TriangleMesh mesh =
        clamber::loadMeshFromBytes(clamber::fuzz::bytesOf(data, size), CLAMBER_FUZZ_EXTENSION, "fuzz." CLAMBER_FUZZ_EXTENSION);
    clamber::analyseMesh(mesh);  // what `clamber info` does next
  });
}
