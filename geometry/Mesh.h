#pragma once
// Triangle meshes: loading (OpenMesh: OBJ, OFF, PLY, STL) and validation.
//
// Units are metres after loading (MeshLoadOptions::scale converts file units) and the
// frame is clamber's internal one, +Y up (MeshLoadOptions::up converts a +Z-up file).
// Polygons are fan-triangulated in file order, so a triangle index names the same face
// in every module (grasp `face`, error messages).

#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace clamber {

struct TriangleMesh {
  std::vector<glm::vec3> vertices;    // metres
  std::vector<glm::uvec3> triangles;  // indices into vertices
};

enum class UpAxis { PlusY, PlusZ };

// Maps between a file's frame and clamber's internal +Y-up frame (metres).
struct WorldFrame {
  double scale = 1.0;          // file units -> metres; > 0
  UpAxis up = UpAxis::PlusY;   // which file axis points up
  glm::dvec3 toInternal(const glm::dvec3& filePoint) const;   // scales and rotates
  glm::dvec3 toFile(const glm::dvec3& internalPoint) const;   // inverse of toInternal
  glm::dvec3 directionToInternal(const glm::dvec3& fileDirection) const;  // rotation only
  glm::dvec3 directionToFile(const glm::dvec3& internalDirection) const;
};

// A file's frame from a scale and an up-axis name (y, +y, z or +z, either case), as the
// CLI's --scale and --up and the Python module take them; throws InputError for a scale that
// is not a positive finite number or another axis name.
WorldFrame worldFrameFrom(double scale, const std::string& up);

// Loads OBJ, OFF, PLY or STL (chosen by extension, case-insensitive) into the internal
// frame. Throws InputError("FILE: reason") for a missing, empty, truncated or
// unreadable file, an unknown extension, out-of-range face indices, non-finite
// coordinates, or a mesh with no triangles.
// Limits (file size, counts, corners per face, coordinates): geometry/Limits.h. Reading
// never follows a path the file names (an OBJ's mtllib is ignored).
TriangleMesh loadMesh(const std::string& path, const WorldFrame& frame = {});

// The same from bytes already read; `extension` is "obj", "off", "ply" or "stl" and `path`
// only names the input in errors (the fuzz targets use this).
TriangleMesh loadMeshFromBytes(const std::string& bytes, const std::string& extension, const std::string& path,
                               const WorldFrame& frame = {});

// What `clamber info` prints. Open meshes (boundary edges) are normal: terrains, rooms.
struct MeshReport {
  std::size_t vertexCount = 0;
  std::size_t triangleCount = 0;
  glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};
  std::size_t nonFiniteVertices = 0;
  std::size_t degenerateTriangles = 0;  // zero area, or repeated vertex index
  std::size_t duplicateTriangles = 0;   // same vertex set as an earlier triangle
  std::size_t boundaryEdges = 0;        // used by exactly one triangle
  std::size_t nonManifoldEdges = 0;     // used by three or more triangles
  // Normal down, nothing above: wound the wrong way (Orientation.h). analyseMesh leaves it
  // 0 (it needs a ray-tracing pass); `clamber info` fills it in.
  std::size_t downFacingUnderOpenSky = 0;
  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
  bool usable() const { return triangleCount > 0 && nonFiniteVertices == 0; }
  std::vector<std::string> problems() const;  // one human-readable line per kind found
};

MeshReport analyseMesh(const TriangleMesh& mesh);

// Writes a mesh as OBJ (used by tools and tests; atomic).
void saveObj(const TriangleMesh& mesh, const std::string& path);

}  // namespace clamber
