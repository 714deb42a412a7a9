#include "src/character/Character.h"

#include <algorithm>
#include <cmath>

#include "geometry/Error.h"
#include "geometry/Slice.h"
#include "src/character/Humanoid.h"
#include "src/character/Planar10.h"

namespace clamber {

void CharacterModel::clamp(Config& q) const {
  for (int j = 0; j < dof(); ++j) q[j] = std::clamp(q[j], lower(j), upper(j));
}

bool CharacterModel::withinLimits(const Config& q) const {
  for (int j = 0; j < dof(); ++j)
    if (q[j] < lower(j) || q[j] > upper(j)) return false;
  return true;
}

std::unique_ptr<CharacterModel> makeCharacter(const std::string& name, const PlaneFrame* plane) {
  if (name == "planar10") {
    if (!plane) throw InputError("character planar10 needs a plane");
    return makePlanar10(*plane, 1.0);
  }
  if (name == "humanoid") {
    if (plane) throw InputError("character humanoid is spatial: it plans 3d scenes, not a plane");
    return makeHumanoid();
  }
  throw InputError("character \"" + name + "\" is not available (planar10 and humanoid are)");
}

}  // namespace clamber
