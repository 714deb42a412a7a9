// voxelize() on procedurally generated meshes of about a million triangles over a
// >= 256^3 grid (target: <= 3 s for occupancy + sdf on the 2-core machine).
// Run: ./build/bench/voxelize_bench --benchmark_repetitions=5  (one voxelize per repetition).
#include <benchmark/benchmark.h>

#include <cmath>

#include "fields/Voxelize.h"

namespace {

using clamber::TriangleMesh;

// Latitude-longitude sphere: 2 * slices * (stacks - 1) triangles.
TriangleMesh makeSphere(float radius, int stacks, int slices) {
  TriangleMesh mesh;
  const float pi = 3.14159265358979f;
  mesh.vertices.push_back({0, radius, 0});
  for (int s = 1; s < stacks; ++s) {
    const float theta = pi * float(s) / float(stacks);
    for (int l = 0; l < slices; ++l) {
      const float phi = 2 * pi * float(l) / float(slices);
      mesh.vertices.push_back({radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                               radius * std::sin(theta) * std::sin(phi)});
    }
  }
  mesh.vertices.push_back({0, -radius, 0});
  const unsigned south = unsigned(mesh.vertices.size() - 1);
  auto ring = [&](int s, int l) { return unsigned(1 + (s - 1) * slices + (l % slices)); };
  for (int l = 0; l < slices; ++l) {
    mesh.triangles.push_back({0, ring(1, l + 1), ring(1, l)});
    mesh.triangles.push_back({south, ring(stacks - 1, l), ring(stacks - 1, l + 1)});
  }
  for (int s = 1; s + 1 < stacks; ++s)
    for (int l = 0; l < slices; ++l) {
      mesh.triangles.push_back({ring(s, l), ring(s, l + 1), ring(s + 1, l + 1)});
      mesh.triangles.push_back({ring(s, l), ring(s + 1, l + 1), ring(s + 1, l)});
    }
  return mesh;
}

// Rolling terrain (an open surface) over [0, size]^2 with heights in [0, size]:
// 2 * quads^2 triangles.
TriangleMesh makeTerrain(float size, int quads) {
  TriangleMesh mesh;
  for (int z = 0; z <= quads; ++z)
    for (int x = 0; x <= quads; ++x) {
      const float u = size * float(x) / float(quads), w = size * float(z) / float(quads);
      const float h = size * (0.5f + 0.25f * std::sin(4.0f * u / size * 3.14159f) * std::cos(3.0f * w / size * 3.14159f) +
                              0.2f * std::sin(11.0f * (u + w) / size));
      mesh.vertices.push_back({u, h, w});
    }
  auto id = [&](int x, int z) { return unsigned(z * (quads + 1) + x); };
  for (int z = 0; z < quads; ++z)
    for (int x = 0; x < quads; ++x) {
      mesh.triangles.push_back({id(x, z), id(x, z + 1), id(x + 1, z + 1)});
      mesh.triangles.push_back({id(x, z), id(x + 1, z + 1), id(x + 1, z)});
    }
  return mesh;
}

// state.range(0): the sdf's narrow band half-width [voxels].
void runVoxelize(benchmark::State& state, const TriangleMesh& mesh, double voxelSize) {
  clamber::VoxelizeOptions options;
  options.frame.voxelSize = voxelSize;
  options.sdfBandVoxels = double(state.range(0));
  clamber::VoxelField field;
  for (auto _ : state) {
    field = clamber::voxelize(mesh, options);
    benchmark::DoNotOptimize(field.occupancy.values.data());
  }
  std::size_t occupied = 0;
  for (std::uint8_t v : field.occupancy.values) occupied += v;
  state.counters["triangles"] = double(mesh.triangles.size());
  state.counters["cells"] = double(field.occupancy.box.cellCount());
  state.counters["occupied"] = double(occupied);
  state.counters["sdf_s"] = field.sdfSeconds;
  state.counters["occupancy_s"] = field.occupancySeconds;
  state.counters["other_s"] = field.buildSeconds - field.sdfSeconds - field.occupancySeconds;
}

// 1.05 M triangles, radius 1 m, voxel 2/256 m: a 261^3 grid (17.8 M cells), closed.
void BM_VoxelizeSphere(benchmark::State& state) {
  static const TriangleMesh sphere = makeSphere(1.0f, 512, 1024);
  runVoxelize(state, sphere, 2.0 / 256.0);
}

// 1.05 M triangles over 2 m x 2 m, voxel 2/256 m: about 261 x 200 x 261 cells, open.
void BM_VoxelizeTerrain(benchmark::State& state) {
  static const TriangleMesh terrain = makeTerrain(2.0f, 725);
  runVoxelize(state, terrain, 2.0 / 256.0);
}

BENCHMARK(BM_VoxelizeSphere)->Arg(3)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_VoxelizeTerrain)->Arg(3)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
