#include <cmath>
#include <sstream>

#include "geometry/Error.h"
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

WorldFrame meshFrameFromOptions(double scale, const std::string& up) { return worldFrameFrom(scale, up); }

}  // namespace clamber::cli
