#pragma once
// Grasp points (paper 3): points of the environment a hand or foot may hold or stand on.
//   load    - load-bearing: a foothold (standing surface)
//   pendent - a handhold to hang from (bar, ledge edge, jug)
//   hybrid  - either
// Positions and normals are in the internal frame (metres, +Y up).

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace clamber {

enum class GraspType { Load, Pendent, Hybrid };

const char* graspTypeName(GraspType type);            // "load", "pendent", "hybrid"
bool parseGraspType(const std::string& name, GraspType& out);  // false on unknown names

struct GraspPoint {
  glm::dvec3 p{0.0};            // on the surface
  glm::dvec3 n{0.0, 1.0, 0.0};  // outward surface normal, unit
  GraspType type = GraspType::Load;
  double score = 1.0;           // [0, 1], higher is a better hold
  int face = -1;                // source triangle index, -1 when typed by hand
};

}  // namespace clamber
