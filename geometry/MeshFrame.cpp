#include <cmath>
#include <sstream>

#include "geometry/Error.h"
#include "geometry/Limits.h"
#include "geometry/Mesh.h"

namespace clamber {

WorldFrame worldFrameFrom(double scale, const std::string& up) {
  if (!(scale >= limits::kScaleMin && scale <= limits::kScaleMax)) {
    std::ostringstream message;
    message << "--scale must be in [1e-6, 1e6], got " << scale;
    throw InputError(message.str());
  }
  WorldFrame frame;
  frame.scale = scale;
  if (up == "y" || up == "+y" || up == "Y" || up == "+Y") frame.up = UpAxis::PlusY;
  else if (up == "z" || up == "+z" || up == "Z" || up == "+Z") frame.up = UpAxis::PlusZ;
  else throw InputError("--up must be y or z, got '" + up + "'");
  return frame;
}

}  // namespace clamber
