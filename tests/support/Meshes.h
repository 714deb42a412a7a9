#pragma once
// Tiny hand-made meshes for tests: every cell, distance and hit can be worked out by hand.

#include <string>

#include "geometry/Mesh.h"

namespace clamber::testing {

// Axis-aligned box, 12 outward-facing triangles. `skipFace` drops one face (0..5:
// -x, +x, -y, +y, -z, +z) to make the mesh open.
inline TriangleMesh makeBox(const glm::vec3& lo, const glm::vec3& hi, int skipFace = -1) {
  TriangleMesh mesh;
  for (int n = 0; n < 8; ++n)
    mesh.vertices.push_back({(n & 1) ? hi.x : lo.x, (n & 2) ? hi.y : lo.y, (n & 4) ? hi.z : lo.z});
  // Quads as (a, b, c, d) counter-clockwise seen from outside.
  const unsigned quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    if (f == skipFace) continue;
    const unsigned* q = quads[f];
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

// The closed box [x0, x1] x [y0, y1] x [z0, z1] as OBJ text (8 "v" lines, 12 outward "f"
// triangles), its vertex indices starting at `base` + 1: boxes written one after another
// pass the count of vertices before them (8 per box).
inline std::string boxObj(double x0, double y0, double z0, double x1, double y1, double z1, int base) {
  std::string text;
  for (int n = 0; n < 8; ++n)
    text += "v " + std::to_string(n & 1 ? x1 : x0) + " " + std::to_string(n & 2 ? y1 : y0) + " " +
            std::to_string(n & 4 ? z1 : z0) + "\n";
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    text += "f " + std::to_string(base + q[0] + 1) + " " + std::to_string(base + q[1] + 1) + " " +
            std::to_string(base + q[2] + 1) + "\n";
    text += "f " + std::to_string(base + q[0] + 1) + " " + std::to_string(base + q[2] + 1) + " " +
            std::to_string(base + q[3] + 1) + "\n";
  }
  return text;
}

}  // namespace clamber::testing
