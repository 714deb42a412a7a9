#pragma once
// The configuration-space potential's point part (paper 3.2): wavefront distance to the
// goal at any world point, interpolated (trilinear in 3D, bilinear in a plane) between
// reached cells. Points with no reached cell around them get +infinity.

#include <memory>

#include <glm/vec3.hpp>

#include "fields/Wavefront.h"

namespace clamber {

class Potential {
 public:
  explicit Potential(std::shared_ptr<const DistanceMap> map);
  // Distance to goal through free space [m]; +inf where unreachable.
  double operator()(const glm::dvec3& world) const;
  bool reachable(const glm::dvec3& world) const;
  const DistanceMap& map() const { return *map_; }

 private:
  std::shared_ptr<const DistanceMap> map_;
};

}  // namespace clamber
