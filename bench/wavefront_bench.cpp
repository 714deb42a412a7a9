// Wavefront throughput (reached free voxels per second, one thread) and Potential evaluations
// per second. Target (docs/fields.md): >= 5e7 voxels/s in 2D and 3D.
//   build-*/bench/wavefront_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <queue>
#include <random>
#include <vector>

#include <glm/common.hpp>

#include "fields/Potential.h"
#include "fields/Wavefront.h"

namespace clamber {
namespace {

constexpr double kVoxel = 0.05;

struct Scene {
  GridFrame frame;
  DenseGrid<std::uint8_t> occupancy;
  glm::ivec3 goal{0};
};

Scene makeScene(const glm::ivec3& dims) {
  Scene scene;
  scene.frame.voxelSize = kVoxel;
  CellBox box;
  box.max = dims - glm::ivec3(1);
  scene.occupancy = DenseGrid<std::uint8_t>(box, 0);
  scene.goal = dims / 2 + glm::ivec3(5);  // off the room walls (multiples of the spacing)
  if (dims.z == 1) scene.goal.z = 0;
  return scene;
}

// Independent random obstacles at the given fill ratio; the goal stays free.
Scene randomScene(const glm::ivec3& dims, double fill) {
  Scene scene = makeScene(dims);
  std::mt19937 random(7);
  std::bernoulli_distribution occupied(fill);
  for (auto& v : scene.occupancy.values) v = occupied(random) ? 1 : 0;
  scene.occupancy.at(scene.goal) = 0;
  return scene;
}

// Rooms: walls every `spacing` cells across each axis (x, y; and z in 3D), each wall of each
// room with one doorway 4 cells wide, plus 2% random clutter: the wavefront winds room to room.
Scene roomScene(const glm::ivec3& dims, int spacing) {
  Scene scene = randomScene(dims, 0.02);
  const int axes = dims.z == 1 ? 2 : 3;
  // Doorway offset inside a room side, different per wall so the rooms are not aligned.
  auto doorway = [&](int axis, int wallIndex, int along, int value) {
    const int offset = 4 + (wallIndex * 13 + along * 7 + axis * 5) % (spacing - 12);
    const int inRoom = value % spacing;
    return inRoom >= offset && inRoom < offset + 4;
  };
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::ivec3 c{i, j, k};
        for (int axis = 0; axis < axes; ++axis) {
          if (c[axis] == 0 || c[axis] % spacing != 0) continue;
          bool open = true;
          for (int along = 0; along < axes; ++along)
            if (along != axis) open = open && doorway(axis, c[axis] / spacing, along, c[along]);
          scene.occupancy.at(c) = open ? 0 : 1;
          if (!open) break;
        }
      }
  scene.occupancy.at(scene.goal) = 0;
  return scene;
}

void runWavefront(benchmark::State& state, const Scene& scene) {
  std::size_t reached = 0;
  double buildSeconds = 0.0;
  for (auto _ : state) {
    DistanceMap map = computeWavefront(scene.frame, scene.occupancy, scene.goal);
    benchmark::DoNotOptimize(map.distance.values.data());
    reached = map.reachedCells;
    buildSeconds = map.buildSeconds;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(reached));
  state.counters["reached"] = double(reached);
  state.counters["build_s"] = buildSeconds;
}

void BM_Wavefront3D_Random10(benchmark::State& state) {
  static const Scene scene = randomScene({256, 256, 256}, 0.10);
  runWavefront(state, scene);
}
void BM_Wavefront3D_Rooms(benchmark::State& state) {
  static const Scene scene = roomScene({256, 256, 256}, 64);
  runWavefront(state, scene);
}
void BM_Wavefront2D_Random10(benchmark::State& state) {
  static const Scene scene = randomScene({4096, 4096, 1}, 0.10);
  runWavefront(state, scene);
}
void BM_Wavefront2D_Rooms(benchmark::State& state) {
  static const Scene scene = roomScene({4096, 4096, 1}, 256);
  runWavefront(state, scene);
}

// The straightforward version for comparison: std::queue, bounds checks, distance as visited.
void BM_TextbookBfs3D_Random10(benchmark::State& state) {
  static const Scene scene = randomScene({256, 256, 256}, 0.10);
  const glm::ivec3 moves[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::size_t reached = 0;
  for (auto _ : state) {
    DenseGrid<float> distance(scene.occupancy.box, kUnreached);
    std::queue<glm::ivec3> queue;
    queue.push(scene.goal);
    distance.at(scene.goal) = 0.0f;
    reached = 1;
    while (!queue.empty()) {
      const glm::ivec3 cell = queue.front();
      queue.pop();
      const float next = distance.at(cell) + float(kVoxel);
      for (const glm::ivec3& move : moves) {
        const glm::ivec3 n = cell + move;
        if (!scene.occupancy.box.contains(n) || scene.occupancy.at(n) != 0 || distance.at(n) >= 0.0f) continue;
        distance.at(n) = next;
        queue.push(n);
        ++reached;
      }
    }
    benchmark::DoNotOptimize(distance.values.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(reached));
}

// Potential at uniformly random points of the box: every call misses the cache (worst case). (mix of free, wall-adjacent and unreachable points).
void runPotential(benchmark::State& state, const Scene& scene) {
  const Potential potential(
      std::make_shared<const DistanceMap>(computeWavefront(scene.frame, scene.occupancy, scene.goal)));
  const glm::dvec3 extent = glm::dvec3(scene.occupancy.box.dims()) * kVoxel;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec3> points(4096);
  for (auto& p : points)
    p = glm::dvec3(unit(random) * extent.x, unit(random) * extent.y,
                   scene.occupancy.box.dims().z == 1 ? 0.0 : unit(random) * extent.z);
  std::size_t next = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += potential(points[next]);
    next = (next + 1) & (points.size() - 1);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(std::int64_t(state.iterations()));
}

// Planner-like queries: a random walk of 0.3-voxel steps through the box (cache-friendly).
void runPotentialWalk(benchmark::State& state, const Scene& scene) {
  const Potential potential(
      std::make_shared<const DistanceMap>(computeWavefront(scene.frame, scene.occupancy, scene.goal)));
  const bool planar = scene.occupancy.box.dims().z == 1;
  const glm::dvec3 extent = glm::dvec3(scene.occupancy.box.dims()) * kVoxel;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> step(-0.3 * kVoxel, 0.3 * kVoxel);
  std::vector<glm::dvec3> points(4096);
  glm::dvec3 p = extent * 0.5;
  for (auto& q : points) {
    p += glm::dvec3(step(random), step(random), planar ? 0.0 : step(random));
    q = p = glm::clamp(p, glm::dvec3(0.0), extent - kVoxel);
    if (planar) q.z = 0.0;
  }
  std::size_t next = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += potential(points[next]);
    next = (next + 1) & (points.size() - 1);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(std::int64_t(state.iterations()));
}

void BM_Potential3D_Walk(benchmark::State& state) {
  static const Scene scene = randomScene({256, 256, 256}, 0.10);
  runPotentialWalk(state, scene);
}
void BM_Potential2D_Walk(benchmark::State& state) {
  static const Scene scene = randomScene({4096, 4096, 1}, 0.10);
  runPotentialWalk(state, scene);
}
void BM_Potential3D(benchmark::State& state) {
  static const Scene scene = randomScene({256, 256, 256}, 0.10);
  runPotential(state, scene);
}
void BM_Potential2D(benchmark::State& state) {
  static const Scene scene = randomScene({4096, 4096, 1}, 0.10);
  runPotential(state, scene);
}

BENCHMARK(BM_Wavefront3D_Random10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Wavefront3D_Rooms)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Wavefront2D_Random10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Wavefront2D_Rooms)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TextbookBfs3D_Random10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Potential3D);
BENCHMARK(BM_Potential2D);
BENCHMARK(BM_Potential3D_Walk);
BENCHMARK(BM_Potential2D_Walk);

}  // namespace
}  // namespace clamber

BENCHMARK_MAIN();
