// Mesh throughput on one million triangles (what the grasp and mesh modules promise for game
// levels and terrains; docs/grasps.md, BUILDING-NOTES' baselines). Scenes generated here:
//   terrain: a rolling 100 x 100 m heightfield (998,001 triangles... with 200 boxes on it,
//            2,400 more), for grasp extraction;
//   ripples: a 708 x 708-vertex heightfield (999,698 triangles) for loading an OBJ file and
//            for analyseMesh.
// Counters: triangles, grasps found. Wall time is what Google Benchmark reports; the machine
// is shared, so quote medians of repetitions and compare in one run.
//
// Run: build/bench/mesh_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/Grasps.h"
#include "geometry/Mesh.h"

namespace {

using clamber::TriangleMesh;

void addBox(TriangleMesh& m, const glm::dvec3& lo, const glm::dvec3& hi) {
  const auto base = static_cast<unsigned>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x : lo.x, (i >> 1) & 1 ? hi.y : lo.y, (i >> 2) & 1 ? hi.z : lo.z);
  const unsigned quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

// A cells x cells heightfield over size x size metres, height(x, z), two triangles a cell.
template <typename Height>
TriangleMesh heightfield(int cells, double size, Height height) {
  TriangleMesh m;
  for (int k = 0; k <= cells; ++k)
    for (int i = 0; i <= cells; ++i) {
      const double x = size * i / cells, z = size * k / cells;
      m.vertices.emplace_back(x, height(i, k, x, z), z);
    }
  auto id = [&](int i, int k) { return static_cast<unsigned>(k * (cells + 1) + i); };
  for (int k = 0; k < cells; ++k)
    for (int i = 0; i < cells; ++i) {
      m.triangles.emplace_back(id(i, k), id(i, k + 1), id(i + 1, k + 1));
      m.triangles.emplace_back(id(i, k), id(i + 1, k + 1), id(i + 1, k));
    }
  return m;
}

TriangleMesh terrainWithBoxes() {
  TriangleMesh m = heightfield(706, 100.0, [](int, int, double x, double z) {
    return 0.4 * std::sin(0.3 * x) * std::cos(0.2 * z);
  });
  for (int b = 0; b < 200; ++b) {
    const double x = 5.0 + 6.0 * (b % 15), z = 5.0 + 6.0 * (b / 15);
    addBox(m, {x, 0.0, z}, {x + 1.0, 1.5, z + 1.0});
  }
  return m;
}

TriangleMesh ripples() {
  return heightfield(707, 0.03 * 707, [](int i, int k, double, double) { return 0.2 * std::sin(0.05 * i * k); });
}

void BM_ExtractGraspsMillionTriangles(benchmark::State& state) {
  const TriangleMesh mesh = terrainWithBoxes();
  std::size_t grasps = 0;
  for (auto _ : state) {
    const std::vector<clamber::GraspPoint> points = clamber::extractGrasps(mesh);
    grasps = points.size();
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["triangles"] = double(mesh.triangles.size());
  state.counters["grasps"] = double(grasps);
}
BENCHMARK(BM_ExtractGraspsMillionTriangles)->Unit(benchmark::kMillisecond);

void BM_LoadObjMillionTriangles(benchmark::State& state) {
  const TriangleMesh mesh = ripples();
  const std::string path = (std::filesystem::temp_directory_path() / "clamber_mesh_bench.obj").string();
  {
    std::ofstream out(path);
    char line[96];
    for (const glm::vec3& v : mesh.vertices) {
      std::snprintf(line, sizeof line, "v %.6g %.6g %.6g\n", v.x, v.y, v.z);
      out << line;
    }
    for (const glm::uvec3& t : mesh.triangles) out << "f " << t.x + 1 << ' ' << t.y + 1 << ' ' << t.z + 1 << '\n';
  }
  for (auto _ : state) {
    const TriangleMesh loaded = clamber::loadMesh(path);
    if (loaded.triangles.size() != mesh.triangles.size()) state.SkipWithError("the OBJ did not load whole");
    benchmark::DoNotOptimize(loaded.vertices.data());
  }
  state.counters["triangles"] = double(mesh.triangles.size());
  state.counters["MB"] = double(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}
BENCHMARK(BM_LoadObjMillionTriangles)->Unit(benchmark::kMillisecond);

void BM_AnalyseMeshMillionTriangles(benchmark::State& state) {
  const TriangleMesh mesh = ripples();
  for (auto _ : state) {
    const clamber::MeshReport report = clamber::analyseMesh(mesh);
    if (report.boundaryEdges != 4u * 707u) state.SkipWithError("unexpected boundary");
    benchmark::DoNotOptimize(report.triangleCount);
  }
  state.counters["triangles"] = double(mesh.triangles.size());
}
BENCHMARK(BM_AnalyseMeshMillionTriangles)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
