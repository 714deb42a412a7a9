// motion.json reader (motionFromJson), what `clamber verify` reads.
#include "fuzz/FuzzSupport.h"
#include "src/motion/Motion.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clamber::fuzz::expectReadOrInputError([&] {
    clamber::motionFromJson(clamber::fuzz::bytesOf(data, size), "fuzz/motion.json", clamber::WorldFrame{});
  });
}
