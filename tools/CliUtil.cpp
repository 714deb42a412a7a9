#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "geometry/Error.h"
#include "geometry/Limits.h"
#include "tools/Commands.h"

namespace clamber::cli {

glm::dvec3 parseVector3(const std::string& text, const std::string& what) {
  glm::dvec3 v(0.0);
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  if (!(in >> v.x >> comma1 >> v.y >> comma2 >> v.z) || comma1 != ',' || comma2 != ',' ||
      !(in >> std::ws).eof() || !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw InputError(what + " must be three finite numbers X,Y,Z, got '" + text + "'");
  return v;
}

unsigned long long parseSeed(const std::string& text, const std::string& what) {
  unsigned long long seed = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, seed);
  // from_chars takes no sign and no exponent; it reports overflow instead of saturating.
  if (text.empty() || error != std::errc() || stop != end)
    throw InputError(what + " must be an integer in [0, 2^64), got '" + text + "'");
  return seed;
}

double parseTimeLimit(const std::string& text, const std::string& what) {
  double seconds = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, seconds);
  if (text.empty() || error != std::errc() || stop != end || !(seconds > 0.0 && seconds <= limits::kTimeLimitSeconds))
    throw InputError(what + " must be a number of seconds in (0, 1e6], got '" + text + "'");
  return seconds;
}

WorldFrame meshFrameFromOptions(double scale, const std::string& up) { return worldFrameFrom(scale, up); }

}  // namespace clamber::cli
