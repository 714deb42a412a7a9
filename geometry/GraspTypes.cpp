#include "geometry/Grasps.h"

namespace clamber {

const char* graspTypeName(GraspType type) {
  switch (type) {
    case GraspType::Load: return "load";
    case GraspType::Pendent: return "pendent";
    case GraspType::Hybrid: return "hybrid";
  }
  return "load";
}

bool parseGraspType(const std::string& name, GraspType& out) {
  if (name == "load") out = GraspType::Load;
  else if (name == "pendent") out = GraspType::Pendent;
  else if (name == "hybrid") out = GraspType::Hybrid;
  else return false;
  return true;
}

}  // namespace clamber
