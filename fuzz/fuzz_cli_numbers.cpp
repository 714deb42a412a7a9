// The command line's numeric options: --seed, --time-limit, X,Y,Z vectors (--goal, --origin,
// --normal) and --scale/--up. The input's first byte picks the parser, the rest is the text.
#include <charconv>

#include "fuzz/FuzzSupport.h"
#include "tools/Commands.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text = clamber::fuzz::bytesOf(data + 1, size - 1);
  return clamber::fuzz::expectReadOrInputError([&] {
    namespace cli = clamber::cli;
    switch (data[0] % 4) {
      case 0: cli::parseSeed(text, "--seed"); break;
      case 1: cli::parseTimeLimit(text, "--time-limit"); break;
      case 2: cli::parseVector3(text, "--goal"); break;
      default: {
        // "SCALE UP", as CLI11 hands them over: a double (from_chars, like CLI11) and a word.
        const std::size_t space = text.find(' ');
        double scale = 1.0;
        const std::string number = text.substr(0, space);
        std::from_chars(number.data(), number.data() + number.size(), scale);
        cli::meshFrameFromOptions(scale, space == std::string::npos ? "y" : text.substr(space + 1));
      }
    }
  });
}
