#include "geometry/Orientation.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"

namespace clamber {

namespace {

constexpr float kDownFacing = -0.17f;  // normal.y below this: facing down by more than ~10 deg

std::vector<std::size_t> downFacingUnderOpenSky(const TriangleMesh& mesh) {
  std::vector<std::size_t> faces;
  if (mesh.triangles.empty()) return faces;
  glm::vec3 lo(HUGE_VALF), hi(-HUGE_VALF);
  for (const glm::vec3& v : mesh.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const float extent = glm::length(hi - lo);
  const float lift = 1e-4f * extent + 1e-5f;  // off the face itself, well below any real gap
  std::vector<std::size_t> candidates;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::vec3 n = glm::cross(mesh.vertices[t.y] - mesh.vertices[t.x], mesh.vertices[t.z] - mesh.vertices[t.x]);
    const float length = glm::length(n);
    if (length > 0.0f && n.y / length < kDownFacing) candidates.push_back(f);
  }
  if (candidates.empty()) return faces;
  const CollisionWorld world(mesh);
  for (std::size_t f : candidates) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::vec3 centre = (mesh.vertices[t.x] + mesh.vertices[t.y] + mesh.vertices[t.z]) / 3.0f;
    const glm::vec3 from(centre.x, centre.y + lift, centre.z);
    const glm::vec3 to(centre.x, hi.y + 1.0f, centre.z);
    if (!world.segmentHits(from, to)) faces.push_back(f);
  }
  return faces;
}

}  // namespace

std::size_t countDownFacingUnderOpenSky(const TriangleMesh& mesh) { return downFacingUnderOpenSky(mesh).size(); }

std::size_t orientByFreeSpace(TriangleMesh& mesh) {
  const std::vector<std::size_t> faces = downFacingUnderOpenSky(mesh);
  for (std::size_t f : faces) std::swap(mesh.triangles[f].y, mesh.triangles[f].z);
  return faces.size();
}

}  // namespace clamber
