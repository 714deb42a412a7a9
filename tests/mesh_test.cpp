// Mesh loading (every format, every bad input) and validation counts (hand-made meshes and
// a brute-force cross-check).
#include <unistd.h>

#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geometry/Error.h"
#include "geometry/Mesh.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Fixtures: hand-made meshes whose counts are known by eye.

// Box [0,1] x [0,2] x [0,3] (distinct extents, so axis swaps show), outward triangles.
TriangleMesh box() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}, {0, 0, 3}, {1, 0, 3}, {1, 2, 3}, {0, 2, 3}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  return m;
}

// Unit square in the y = 0 plane, two triangles: 4 boundary edges, the diagonal shared.
TriangleMesh openSquare() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// Three triangles on one edge (0,1): one non-manifold edge, six boundary edges.
TriangleMesh fin() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  return m;
}

// ---------------------------------------------------------------------------------------
// Writers for every format, so each loader path is exercised from known content.

class TempFolder {
 public:
  TempFolder() {
    path_ = fs::temp_directory_path() / ("clamber_mesh_test_" + std::to_string(::getpid()));
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

const TempFolder& temp() {
  static TempFolder folder;
  return folder;
}

std::string writeBytes(const std::string& name, const std::string& bytes) {
  const std::string path = temp().file(name);
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

std::string objText(const TriangleMesh& m) {
  std::ostringstream out;
  out << "# test mesh\no test\n";
  for (const auto& v : m.vertices) out << "v " << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& t : m.triangles) out << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
  return out.str();
}

std::string offText(const TriangleMesh& m) {
  std::ostringstream out;
  out << "OFF\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& v : m.vertices) out << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& t : m.triangles) out << "3 " << t.x << " " << t.y << " " << t.z << "\n";
  return out.str();
}

std::string plyHeader(const TriangleMesh& m, const char* format) {
  std::ostringstream out;
  out << "ply\nformat " << format << " 1.0\ncomment test\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  return out.str();
}

std::string plyAscii(const TriangleMesh& m) {
  std::ostringstream out;
  out << plyHeader(m, "ascii");
  for (const auto& v : m.vertices) out << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& t : m.triangles) out << "3 " << t.x << " " << t.y << " " << t.z << "\n";
  return out.str();
}

template <class T>
void appendRaw(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes.append(raw, sizeof(T));
}

std::string plyBinary(const TriangleMesh& m) {
  std::string bytes = plyHeader(m, "binary_little_endian");
  for (const auto& v : m.vertices) {
    appendRaw(bytes, v.x);
    appendRaw(bytes, v.y);
    appendRaw(bytes, v.z);
  }
  for (const auto& t : m.triangles) {
    appendRaw(bytes, std::uint8_t(3));
    appendRaw(bytes, std::int32_t(t.x));
    appendRaw(bytes, std::int32_t(t.y));
    appendRaw(bytes, std::int32_t(t.z));
  }
  return bytes;
}

std::string stlAscii(const TriangleMesh& m) {
  std::ostringstream out;
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (unsigned i : {t.x, t.y, t.z})
      out << "   vertex " << m.vertices[i].x << " " << m.vertices[i].y << " " << m.vertices[i].z << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

std::string stlBinary(const TriangleMesh& m) {
  std::string bytes(80, ' ');
  bytes.replace(0, 11, "solid bogus");  // binary headers often start like ASCII ones
  appendRaw(bytes, std::uint32_t(m.triangles.size()));
  for (const auto& t : m.triangles) {
    for (int i = 0; i < 3; ++i) appendRaw(bytes, 0.0f);
    for (unsigned i : {t.x, t.y, t.z}) {
      appendRaw(bytes, m.vertices[i].x);
      appendRaw(bytes, m.vertices[i].y);
      appendRaw(bytes, m.vertices[i].z);
    }
    appendRaw(bytes, std::uint16_t(0));
  }
  return bytes;
}

struct Format {
  const char* name;
  const char* extension;
  std::string (*write)(const TriangleMesh&);
};
const Format kFormats[] = {
    {"obj", "obj", objText},           {"off", "off", offText},       {"ply_ascii", "ply", plyAscii},
    {"ply_binary", "ply", plyBinary}, {"stl_ascii", "stl", stlAscii}, {"stl_binary", "stl", stlBinary},
};

std::string writeMesh(const TriangleMesh& m, const Format& format, const std::string& stem) {
  return writeBytes(stem + "_" + format.name + "." + format.extension, format.write(m));
}

// Loading must fail with one line "PATH: ..." that mentions `problem`.
void expectInputError(const std::string& path, const std::string& problem, const WorldFrame& frame = {}) {
  SCOPED_TRACE(path);
  try {
    loadMesh(path, frame);
    ADD_FAILURE() << "loaded without error; expected: " << problem;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Round trips through every format.

TEST(LoadMesh, ClosedBoxInEveryFormat) {
  for (const Format& format : kFormats) {
    SCOPED_TRACE(format.name);
    const TriangleMesh mesh = loadMesh(writeMesh(box(), format, "box"));
    const MeshReport report = analyseMesh(mesh);
    EXPECT_EQ(report.triangleCount, 12u);
    EXPECT_EQ(report.vertexCount, 8u);  // STL's vertex merging gives back the 8 corners
    EXPECT_EQ(report.boundsMin, glm::vec3(0, 0, 0));
    EXPECT_EQ(report.boundsMax, glm::vec3(1, 2, 3));
    EXPECT_TRUE(report.closed());
    EXPECT_EQ(report.boundaryEdges, 0u);
    EXPECT_TRUE(report.problems().empty());
  }
}

TEST(LoadMesh, OpenSquareInEveryFormat) {
  for (const Format& format : kFormats) {
    SCOPED_TRACE(format.name);
    const MeshReport report = analyseMesh(loadMesh(writeMesh(openSquare(), format, "square")));
    EXPECT_EQ(report.triangleCount, 2u);
    EXPECT_EQ(report.boundsMax, glm::vec3(1, 0, 1));
    EXPECT_FALSE(report.closed());
    EXPECT_EQ(report.boundaryEdges, 4u);
  }
}

TEST(LoadMesh, NonManifoldFinSurvivesLoading) {
  // A half-edge mesh could not hold this fin; the loader keeps all three faces in order.
  for (const Format& format : kFormats) {
    SCOPED_TRACE(format.name);
    const TriangleMesh mesh = loadMesh(writeMesh(fin(), format, "fin"));
    ASSERT_EQ(mesh.triangles.size(), 3u);
    EXPECT_EQ(mesh.vertices[mesh.triangles[2].z], glm::vec3(0.5f, 0, 1));  // third face stays third
    EXPECT_EQ(analyseMesh(mesh).nonManifoldEdges, 1u);
  }
}

TEST(LoadMesh, TrianglesKeepFileOrderAndIndices) {
  const TriangleMesh original = box();
  for (const Format& format : {kFormats[0], kFormats[1], kFormats[2], kFormats[3]}) {  // indexed formats
    SCOPED_TRACE(format.name);
    const TriangleMesh mesh = loadMesh(writeMesh(original, format, "order"));
    EXPECT_EQ(mesh.vertices, original.vertices);
    EXPECT_EQ(mesh.triangles, original.triangles);
  }
}

TEST(LoadMesh, PolygonsAreFanTriangulatedInFileOrder) {
  const std::string path = writeBytes("pentagon.obj",
                                      "v 0 0 0\nv 1 0 0\nv 2 0 1\nv 1 0 2\nv 0 0 1\nf 1 2 3 4 5\nf 1/1/1 2//3 5\n");
  const TriangleMesh mesh = loadMesh(path);
  const std::vector<glm::uvec3> expected = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 1, 4}};
  EXPECT_EQ(mesh.triangles, expected);
  const std::string off = writeBytes("quad.off", "OFF\n# comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const std::vector<glm::uvec3> quad = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(loadMesh(off).triangles, quad);
}

TEST(LoadMesh, WindowsLineEndings) {
  std::string obj = objText(box()), off = offText(box());
  for (std::string* text : {&obj, &off})
    for (std::size_t at = text->find('\n'); at != std::string::npos; at = text->find('\n', at + 2)) text->insert(at, "\r");
  EXPECT_EQ(loadMesh(writeBytes("crlf.obj", obj)).triangles, box().triangles);
  EXPECT_EQ(loadMesh(writeBytes("crlf.off", off)).triangles, box().triangles);
}

TEST(LoadMesh, ObjNegativeIndicesCountBackFromTheLatestVertex) {
  const std::string path = writeBytes("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -1 1 2\n");
  const std::vector<glm::uvec3> expected = {{0, 1, 2}, {3, 0, 1}};
  EXPECT_EQ(loadMesh(path).triangles, expected);
}

TEST(LoadMesh, ExtensionIsCaseInsensitive) {
  EXPECT_EQ(loadMesh(writeBytes("UPPER.OBJ", objText(box()))).triangles.size(), 12u);
  EXPECT_EQ(loadMesh(writeBytes("Mixed.Stl", stlBinary(box()))).triangles.size(), 12u);
}

TEST(LoadMesh, SaveObjRoundTripsExactly) {
  TriangleMesh mesh = fin();
  mesh.vertices[4] = glm::vec3(0.1f, 1e-7f, -12345.678f);  // values that need all float digits
  const std::string path = temp().file("saved.obj");
  saveObj(mesh, path);
  const TriangleMesh back = loadMesh(path);
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.triangles, mesh.triangles);
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

// ---------------------------------------------------------------------------------------
// Frames: scale and up axis.

TEST(WorldFrame, ZUpMapsFileZToInternalY) {
  WorldFrame frame;
  frame.up = UpAxis::PlusZ;
  frame.scale = 2.0;
  EXPECT_EQ(frame.directionToInternal({0, 0, 1}), glm::dvec3(0, 1, 0));
  EXPECT_EQ(frame.directionToInternal({0, 1, 0}), glm::dvec3(0, 0, -1));
  EXPECT_EQ(frame.directionToInternal({1, 0, 0}), glm::dvec3(1, 0, 0));
  EXPECT_EQ(frame.toInternal({1, 2, 3}), glm::dvec3(2, 6, -4));
  EXPECT_EQ(frame.toFile({2, 6, -4}), glm::dvec3(1, 2, 3));
  EXPECT_EQ(frame.directionToFile(frame.directionToInternal({0.3, -0.4, 0.5})), glm::dvec3(0.3, -0.4, 0.5));
  // A rotation, not a reflection: x cross y stays z.
  const glm::dvec3 x = frame.directionToInternal({1, 0, 0}), y = frame.directionToInternal({0, 1, 0});
  EXPECT_EQ(glm::cross(x, y), frame.directionToInternal({0, 0, 1}));
}

TEST(WorldFrame, YUpOnlyScales) {
  WorldFrame frame;
  frame.scale = 0.01;  // centimetres
  EXPECT_EQ(frame.toInternal({100, 200, 300}), glm::dvec3(1, 2, 3));
  EXPECT_EQ(frame.directionToInternal({0, 1, 0}), glm::dvec3(0, 1, 0));
  EXPECT_NEAR(frame.toFile({1, 2, 3}).z, 300.0, 1e-9);
}

TEST(LoadMesh, AppliesScaleAndUpAxis) {
  WorldFrame frame;
  frame.scale = 2.0;
  frame.up = UpAxis::PlusZ;
  for (const Format& format : kFormats) {
    SCOPED_TRACE(format.name);
    const MeshReport report = analyseMesh(loadMesh(writeMesh(box(), format, "zup"), frame));
    // File box [0,1]x[0,2]x[0,3] -> (x, z, -y) * 2.
    EXPECT_EQ(report.boundsMin, glm::vec3(0, 0, -4));
    EXPECT_EQ(report.boundsMax, glm::vec3(2, 6, 0));
    EXPECT_TRUE(report.closed());
  }
}

// ---------------------------------------------------------------------------------------
// analyseMesh on hand-made meshes.

TEST(AnalyseMesh, Box) {
  const MeshReport r = analyseMesh(box());
  EXPECT_EQ(r.vertexCount, 8u);
  EXPECT_EQ(r.triangleCount, 12u);
  EXPECT_EQ(r.boundaryEdges, 0u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  EXPECT_EQ(r.degenerateTriangles, 0u);
  EXPECT_EQ(r.duplicateTriangles, 0u);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.usable());
}

TEST(AnalyseMesh, OpenSquare) {
  const MeshReport r = analyseMesh(openSquare());
  EXPECT_EQ(r.boundaryEdges, 4u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  EXPECT_FALSE(r.closed());
  EXPECT_TRUE(r.usable());
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_NE(r.problems()[0].find("4 boundary edges"), std::string::npos);
}

TEST(AnalyseMesh, Fin) {
  const MeshReport r = analyseMesh(fin());
  EXPECT_EQ(r.nonManifoldEdges, 1u);
  EXPECT_EQ(r.boundaryEdges, 6u);
  EXPECT_FALSE(r.closed());
}

TEST(AnalyseMesh, DuplicateAndDegenerateTriangles) {
  TriangleMesh m = openSquare();
  m.vertices.push_back({0.5f, 0, 0});  // 4: midpoint of edge 0-1
  m.triangles.push_back({2, 0, 1});    // same set as triangle 0, rotated: duplicate
  m.triangles.push_back({1, 0, 2});    // same set, flipped: duplicate
  m.triangles.push_back({3, 3, 1});    // repeated index: degenerate
  m.triangles.push_back({0, 4, 1});    // collinear: zero area, degenerate
  const MeshReport r = analyseMesh(m);
  EXPECT_EQ(r.triangleCount, 6u);
  EXPECT_EQ(r.duplicateTriangles, 2u);
  EXPECT_EQ(r.degenerateTriangles, 2u);
  // Edges: 0-1 and 0-2 have 4 uses, 1-2 has 3 (the repeated-index triangle adds none).
  EXPECT_EQ(r.nonManifoldEdges, 3u);
  // 2-3, 0-3 (square) and 0-4, 4-1 (collinear triangle) are used once.
  EXPECT_EQ(r.boundaryEdges, 4u);
  const auto problems = r.problems();
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_NE(problems[0].find("2 degenerate triangles"), std::string::npos);
  EXPECT_NE(problems[1].find("2 duplicate triangles"), std::string::npos);
}

TEST(AnalyseMesh, NonFiniteVerticesAndBounds) {
  TriangleMesh m = openSquare();
  m.vertices.push_back({std::nanf(""), 0, 0});
  m.vertices.push_back({5, INFINITY, 0});
  m.triangles.push_back({0, 4, 5});
  const MeshReport r = analyseMesh(m);
  EXPECT_EQ(r.nonFiniteVertices, 2u);
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.boundsMin, glm::vec3(0, 0, 0));  // bounds of finite vertices only
  EXPECT_EQ(r.boundsMax, glm::vec3(1, 0, 1));
  EXPECT_NE(r.problems()[0].find("2 vertices have a non-finite coordinate"), std::string::npos);
}

TEST(AnalyseMesh, EmptyMeshIsNotUsable) {
  const MeshReport r = analyseMesh(TriangleMesh{});
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.problems(), std::vector<std::string>{"no triangles"});
}

// Counts by the definitions, with std::map and std::set, on random small meshes (many
// repeated edges and faces), against the sorted-key implementation.
TEST(AnalyseMesh, MatchesBruteForceOnRandomMeshes) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 200; ++trial) {
    TriangleMesh m;
    const int vertexCount = 3 + trial % 9;
    for (int v = 0; v < vertexCount; ++v)  // integer grid: collinear triples happen
      m.vertices.push_back(glm::vec3(float(random() % 3), float(random() % 3), float(random() % 2)));
    std::uniform_int_distribution<unsigned> pick(0, unsigned(vertexCount - 1));
    const int triangleCount = 1 + int(random() % 40);
    for (int t = 0; t < triangleCount; ++t) m.triangles.push_back({pick(random), pick(random), pick(random)});

    std::map<std::pair<unsigned, unsigned>, int> edgeUses;
    std::set<std::multiset<unsigned>> seen;
    std::size_t degenerate = 0, duplicates = 0;
    for (const auto& t : m.triangles) {
      const std::multiset<unsigned> corners{t.x, t.y, t.z};
      if (!seen.insert(corners).second) ++duplicates;
      if (t.x == t.y || t.y == t.z || t.x == t.z) {
        ++degenerate;
        continue;
      }
      const glm::vec3 a = m.vertices[t.x], b = m.vertices[t.y], c = m.vertices[t.z];
      if (glm::cross(b - a, c - a) == glm::vec3(0)) ++degenerate;  // exact on an integer grid
      for (auto [p, q] : {std::pair{t.x, t.y}, std::pair{t.y, t.z}, std::pair{t.z, t.x}})
        ++edgeUses[{std::min(p, q), std::max(p, q)}];
    }
    std::size_t boundary = 0, nonManifold = 0;
    for (const auto& [edge, uses] : edgeUses) {
      boundary += uses == 1;
      nonManifold += uses >= 3;
    }
    const MeshReport r = analyseMesh(m);
    SCOPED_TRACE(trial);
    EXPECT_EQ(r.degenerateTriangles, degenerate);
    EXPECT_EQ(r.duplicateTriangles, duplicates);
    EXPECT_EQ(r.boundaryEdges, boundary);
    EXPECT_EQ(r.nonManifoldEdges, nonManifold);
  }
}

// Big enough to take the radix-sort path (> 4096 keys).
TEST(AnalyseMesh, LargeGridWithOneDuplicate) {
  // An n x n grid of quads in y = 0: 2n^2 triangles, 4n boundary edges, no duplicates.
  const unsigned n = 100;
  TriangleMesh m;
  for (unsigned j = 0; j <= n; ++j)
    for (unsigned i = 0; i <= n; ++i) m.vertices.push_back(glm::vec3(float(i), 0.0f, float(j)));
  for (unsigned j = 0; j < n; ++j)
    for (unsigned i = 0; i < n; ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  m.triangles.push_back(m.triangles[5000]);  // an interior triangle twice: its 3 edges get 3 uses
  MeshReport r = analyseMesh(m);
  EXPECT_EQ(r.triangleCount, 2u * n * n + 1);
  EXPECT_EQ(r.duplicateTriangles, 1u);
  EXPECT_EQ(r.boundaryEdges, 4u * n);
  EXPECT_EQ(r.nonManifoldEdges, 3u);
}

// ---------------------------------------------------------------------------------------
// Bad input: each names the file and the problem, in one line.

TEST(LoadMeshErrors, MissingFile) { expectInputError(temp().file("nowhere.obj"), "file not found"); }

TEST(LoadMeshErrors, Folder) {
  const std::string folder = temp().file("folder.obj");
  fs::create_directories(folder);
  expectInputError(folder, "is a folder");
}

TEST(LoadMeshErrors, UnknownExtension) {
  expectInputError(writeBytes("mesh.xyz", objText(box())), "unknown mesh format '.xyz'");
  expectInputError(writeBytes("noextension", objText(box())), "no file extension");
}

TEST(LoadMeshErrors, EmptyFiles) {
  for (const char* name : {"empty.obj", "empty.off", "empty.ply", "empty.stl"})
    expectInputError(writeBytes(name, ""), "file is empty");
}

TEST(LoadMeshErrors, BinaryGarbageWithAMeshExtension) {
  std::mt19937 random(3);
  std::string garbage(5000, '\0');
  for (char& c : garbage) c = char(random() & 0xFF);
  expectInputError(writeBytes("garbage.obj", garbage), "binary data in a text OBJ file");
  expectInputError(writeBytes("garbage.off", garbage), "not an OFF file");
  expectInputError(writeBytes("garbage.ply", garbage), "not a PLY file");
  expectInputError(writeBytes("garbage.stl", garbage), "not an STL file");
  // Garbage behind a plausible start.
  expectInputError(writeBytes("garbage2.stl", "solid x\n" + garbage), "not a valid STL file");
  expectInputError(writeBytes("garbage2.ply", "ply\nformat ascii 1.0\nend_header\n" + garbage),
                   "binary data in a text PLY file");
}

TEST(LoadMeshErrors, TruncatedFiles) {
  const std::string obj = objText(box());
  // Cut inside the last face line ("f 1 8 4" -> "f 1 8 ").
  expectInputError(writeBytes("cut_face.obj", obj.substr(0, obj.size() - 2)), "line 22: face has 2 corners");
  // Cut inside the vertex block: the faces then point past the end.
  const std::size_t firstFace = obj.find("\nf ");
  const std::size_t sixthVertex = obj.find("v 1 2 3");
  expectInputError(writeBytes("cut_vertices.obj", obj.substr(0, sixthVertex) + obj.substr(firstFace + 1)),
                   "out of range (6 vertices)");
  expectInputError(writeBytes("cut_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1"),
                   "line 3: vertex 3 has fewer than three coordinates");

  const std::string off = offText(box());
  expectInputError(writeBytes("cut.off", off.substr(0, off.size() - 8)), "truncated file?");
  expectInputError(writeBytes("cut_vertices.off", off.substr(0, off.find("1 2 0"))), "file ends after 2 of 8 vertices");

  const std::string plyA = plyAscii(box());
  expectInputError(writeBytes("cut_ascii.ply", plyA.substr(0, plyA.size() - 4)), "file ends inside face 11 of 12");
  const std::string plyB = plyBinary(box());
  expectInputError(writeBytes("cut_binary.ply", plyB.substr(0, plyB.size() - 3)), "file ends inside face 11 of 12");
  expectInputError(writeBytes("cut_header.ply", plyB.substr(0, 60)), "no end_header");
  expectInputError(writeBytes("cut_body.ply", plyB.substr(0, plyB.find("end_header") + 20)), "shorter than its PLY header");

  const std::string stlA = stlAscii(box());
  expectInputError(writeBytes("cut_ascii.stl", stlA.substr(0, stlA.size() - 33)), "file ends inside facet 11");
  const std::string stlB = stlBinary(box());
  expectInputError(writeBytes("cut_binary.stl", stlB.substr(0, stlB.size() - 10)), "not a valid STL file");
}

TEST(LoadMeshErrors, NonFiniteCoordinates) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string faces = "f 1 2 3\nf 1 2 4\n";
  expectInputError(writeBytes("nan.obj", head + "v nan 0 1\n" + faces), "line 4: vertex 4 has a non-finite coordinate");
  expectInputError(writeBytes("inf.obj", head + "v 0 -inf 1\n" + faces), "vertex 4 has a non-finite coordinate");
  expectInputError(writeBytes("huge.obj", head + "v 0 1e39 1\n" + faces), "vertex 4 has a non-finite coordinate");
  expectInputError(writeBytes("overflow.obj", head + "v 0 1e999 1\n" + faces), "vertex 4 has a non-finite coordinate");
  expectInputError(writeBytes("word.obj", head + "v 0 zero 1\n" + faces), "line 4: vertex 4: 'zero' is not a number");

  TriangleMesh bad = box();
  bad.vertices[5].y = std::nanf("");
  expectInputError(writeMesh(bad, kFormats[1], "nan"), "line 8: vertex 5 has a non-finite coordinate");  // OFF
  expectInputError(writeMesh(bad, kFormats[2], "nan"), "line 16: vertex 5 has a non-finite coordinate");  // PLY ascii
  expectInputError(writeMesh(bad, kFormats[3], "nan"), "vertex 5 has a non-finite coordinate");  // PLY binary
  expectInputError(writeMesh(bad, kFormats[4], "nan"), "has a non-finite coordinate");  // STL ascii
  expectInputError(writeMesh(bad, kFormats[5], "nan"), "has a non-finite coordinate");  // STL binary
  bad.vertices[5].y = INFINITY;
  expectInputError(writeMesh(bad, kFormats[3], "inf"), "vertex 5 has a non-finite coordinate");
  expectInputError(writeMesh(bad, kFormats[5], "inf"), "has a non-finite coordinate");

  // Finite in the file, beyond float range and the coordinate limit once scaled to metres.
  WorldFrame frame;
  frame.scale = 1e6;
  expectInputError(writeBytes("big.obj", head + "v 0 1e30 1\n" + faces), "beyond the coordinate limit of 1e6 m after scaling",
                   frame);
}

TEST(LoadMeshErrors, FaceIndicesOutOfRange) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  expectInputError(writeBytes("range.obj", head + "f 1 2 3\nf 1 2 9\n"), "line 6: face index 9 out of range (4 vertices)");
  expectInputError(writeBytes("zero.obj", head + "f 0 1 2\n"), "line 5: face index 0 out of range (4 vertices)");
  expectInputError(writeBytes("negative.obj", head + "f -1 -2 -5\n"), "line 5: face index -5 out of range (4 vertices)");
  expectInputError(writeBytes("slash.obj", head + "f 1/1 2/2 7/3\n"), "line 5: face index 7 out of range");
  expectInputError(writeBytes("notindex.obj", head + "f 1 2 x\n"), "line 5: face corner 'x' is not a vertex index");

  TriangleMesh bad = box();
  bad.triangles[7].y = 8;
  expectInputError(writeMesh(bad, kFormats[1], "range"), "line 18: face index 8 out of range (8 vertices)");  // OFF
  expectInputError(writeMesh(bad, kFormats[2], "range"), "line 26: face index 8 out of range (8 vertices)");  // PLY ascii
  expectInputError(writeMesh(bad, kFormats[3], "range"), "face 7: face index 8 out of range (8 vertices)");  // PLY binary
  bad.triangles[7].y = unsigned(-1);  // int32 -1 in binary PLY
  expectInputError(writeMesh(bad, kFormats[3], "negative"), "face index -1 out of range");
  expectInputError(writeBytes("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                   "line 6: face index -1 out of range (3 vertices)");
}

TEST(LoadMeshErrors, NoTriangles) {
  expectInputError(writeBytes("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no triangles (3 vertices, no faces)");
  expectInputError(writeBytes("comments.obj", "# nothing here\n\n"), "no vertices and no triangles");
  expectInputError(writeBytes("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no triangles");
  expectInputError(writeBytes("nofacets.stl", "solid x\nendsolid x\n"), "no triangles");
  expectInputError(writeBytes("line.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "face 0 has 2 corners");
}

TEST(LoadMeshErrors, BadScale) {
  const std::string path = writeBytes("scale.obj", objText(box()));
  for (double scale : {0.0, -1.0, double(NAN), double(INFINITY), 1e-300, 1e7}) {
    WorldFrame frame;
    frame.scale = scale;
    expectInputError(path, "scale must be in [1e-6, 1e6]", frame);
  }
}

}  // namespace
}  // namespace clamber
