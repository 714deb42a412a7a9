// CollisionWorld throughput on one thread: capsule yes/no and clearance queries, segment
// tests, BVH build. Two scenes, both generated here so the bench needs no files:
//   course: a 24 m obstacle course of 40 boxes on a floor (~500 triangles), like the
//           bundled courses;
//   room:   a 20x20x10 m open room with a bumpy, finely tessellated floor, tessellated
//           walls and pillars (~190k triangles), like the BUILDING-NOTES baseline.
// Queries are character-link capsules (0.15-0.45 m long, radius 0.03-0.12 m, random
// direction) with one end placed uniformly in the lower 2.5 m of the scene, where a
// character moves (near:0), or in the lowest 0.5 m, hugging the floor and obstacle bases
// as feet and hands do (near:1); counters report the fraction that intersect.
//
// Run: build-NAME/bench/collision_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"

namespace {

using clamber::Capsule;
using clamber::CollisionWorld;
using clamber::TriangleMesh;

// Axis-aligned box with each face split into cells x cells quads.
void addBox(TriangleMesh& mesh, glm::vec3 lower, glm::vec3 upper, int cells) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const unsigned base = static_cast<unsigned>(mesh.vertices.size());
      for (int i = 0; i <= cells; ++i)
        for (int j = 0; j <= cells; ++j) {
          glm::vec3 p;
          p[axis] = side ? upper[axis] : lower[axis];
          p[u] = lower[u] + (upper[u] - lower[u]) * static_cast<float>(i) / cells;
          p[v] = lower[v] + (upper[v] - lower[v]) * static_cast<float>(j) / cells;
          mesh.vertices.push_back(p);
        }
      for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j) {
          const unsigned a = base + i * (cells + 1) + j, b = a + cells + 1;
          mesh.triangles.push_back({a, b, b + 1});
          mesh.triangles.push_back({a, b + 1, a + 1});
        }
    }
  }
}

// A rectangular grid of points p(i, j), 0 <= i <= cellsU, 0 <= j <= cellsV.
template <typename Point>
void addGrid(TriangleMesh& mesh, int cellsU, int cellsV, Point point) {
  const unsigned base = static_cast<unsigned>(mesh.vertices.size());
  for (int i = 0; i <= cellsU; ++i)
    for (int j = 0; j <= cellsV; ++j) mesh.vertices.push_back(point(i, j));
  for (int i = 0; i < cellsU; ++i)
    for (int j = 0; j < cellsV; ++j) {
      const unsigned a = base + i * (cellsV + 1) + j, b = a + cellsV + 1;
      mesh.triangles.push_back({a, b, b + 1});
      mesh.triangles.push_back({a, b + 1, a + 1});
    }
}

TriangleMesh courseScene() {
  TriangleMesh mesh;
  addGrid(mesh, 1, 1, [](int i, int j) { return glm::vec3(-1 + 26.0f * i, 0, -3 + 6.0f * j); });
  std::mt19937 random(42);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int k = 0; k < 40; ++k) {
    const float x = 0.6f * k;
    const int kind = k % 4;
    if (kind == 0) addBox(mesh, {x, 0, -1}, {x + 0.5f, 0.3f + 1.2f * unit(random), 1}, 1);  // step
    if (kind == 1) addBox(mesh, {x, 1.8f + unit(random), -1}, {x + 0.08f, 1.9f + unit(random), 1}, 1);  // bar
    if (kind == 2) addBox(mesh, {x, 0, -2}, {x + 0.3f, 2.5f, -1.6f}, 1);  // wall
    if (kind == 3) addBox(mesh, {x, 0.8f, -0.2f}, {x + 0.6f, 1.0f, 0.2f}, 1);  // beam
  }
  return mesh;
}

TriangleMesh roomScene() {
  TriangleMesh mesh;
  const float size = 20.0f, height = 10.0f;
  // Bumpy floor: 250 x 250 cells (125k triangles).
  addGrid(mesh, 250, 250, [&](int i, int j) {
    const float x = size * i / 250, z = size * j / 250;
    return glm::vec3(x, 0.15f * std::sin(1.3f * x) * std::cos(0.9f * z), z);
  });
  // Four walls, 125 x 60 cells each.
  addGrid(mesh, 125, 60, [&](int i, int j) { return glm::vec3(size * i / 125, height * j / 60, 0); });
  addGrid(mesh, 125, 60, [&](int i, int j) { return glm::vec3(size * i / 125, height * j / 60, size); });
  addGrid(mesh, 125, 60, [&](int i, int j) { return glm::vec3(0, height * j / 60, size * i / 125); });
  addGrid(mesh, 125, 60, [&](int i, int j) { return glm::vec3(size, height * j / 60, size * i / 125); });
  // Pillars and crates.
  for (int k = 0; k < 10; ++k) {
    const float x = 2.0f + 1.7f * k, z = 3.0f + 1.3f * ((k * 7) % 11);
    addBox(mesh, {x, 0, z}, {x + 0.6f, k % 2 ? 3.0f : 0.8f, z + 0.6f}, 8);
  }
  return mesh;
}

struct Scene {
  TriangleMesh mesh;
  std::unique_ptr<CollisionWorld> world;
  std::vector<Capsule> capsules[2];  // [near surface]
};

Scene makeScene(TriangleMesh mesh) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  Scene scene;
  glm::vec3 lower(1e30f), upper(-1e30f);
  for (const auto& v : mesh.vertices) {
    lower = glm::min(lower, v);
    upper = glm::max(upper, v);
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int near = 0; near < 2; ++near) {
    upper.y = lower.y + (near ? 0.5f : 2.5f);
    for (int i = 0; i < 8192; ++i) {
      glm::vec3 a;
      for (int k = 0; k < 3; ++k) a[k] = lower[k] + (upper[k] - lower[k]) * unit(random);
      glm::vec3 direction(unit(random) - 0.5f, unit(random) - 0.5f, unit(random) - 0.5f);
      direction = glm::length(direction) > 1e-3f ? glm::normalize(direction) : glm::vec3(0, 1, 0);
      scene.capsules[near].push_back(
          {a, a + direction * (0.15f + 0.3f * unit(random)), 0.03f + 0.09f * unit(random)});
    }
  }
  scene.world = std::make_unique<CollisionWorld>(mesh);
  scene.mesh = std::move(mesh);
  return scene;
}

const Scene& course() {
  static const Scene scene = makeScene(courseScene());
  return scene;
}
const Scene& room() {
  static const Scene scene = makeScene(roomScene());
  return scene;
}
const Scene& sceneFor(const benchmark::State& state) { return state.range(0) ? room() : course(); }
const std::vector<Capsule>& capsulesFor(const benchmark::State& state) {
  return sceneFor(state).capsules[state.range(1) ? 1 : 0];
}

void capsuleIntersects(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  const std::vector<Capsule>& capsules = capsulesFor(state);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const bool hit = scene.world->capsuleIntersects(capsules[i++ & 8191]);
    hits += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(scene.world->triangleCount());
  state.counters["hit_fraction"] = static_cast<double>(hits) / state.iterations();
}

// maxClearance (third argument, cm): how far the planner looks for a safety margin.
void capsuleClearance(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  const std::vector<Capsule>& capsules = capsulesFor(state);
  const float maxClearance = 0.01f * static_cast<float>(state.range(2));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scene.world->capsuleClearance(capsules[i++ & 8191], maxClearance));
  state.SetItemsProcessed(state.iterations());
}

void pointDistance(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  const std::vector<Capsule>& capsules = capsulesFor(state);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scene.world->pointDistance(capsules[i++ & 8191].a, 0.5f));
  state.SetItemsProcessed(state.iterations());
}

// 0.3 m segments (a joint's step between frames is at most 0.1 m; links are ~0.3 m).
void segmentHits(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  const std::vector<Capsule>& capsules = capsulesFor(state);
  std::size_t i = 0;
  for (auto _ : state) {
    const Capsule& c = capsules[i++ & 8191];
    benchmark::DoNotOptimize(scene.world->segmentHits(c.a, c.a + 0.3f * glm::normalize(c.b - c.a)));
  }
  state.SetItemsProcessed(state.iterations());
}

// Inside tests from the capsules' ends: every hit along three rays (insideClosed).
void insideClosed(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  const std::vector<Capsule>& capsules = capsulesFor(state);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scene.world->insideClosed(capsules[i++ & 8191].a));
  state.SetItemsProcessed(state.iterations());
}

void build(benchmark::State& state) {
  const Scene& scene = sceneFor(state);
  for (auto _ : state) {
    CollisionWorld world(scene.mesh);
    benchmark::DoNotOptimize(world.triangleCount());
  }
  state.counters["triangles"] = static_cast<double>(scene.mesh.triangles.size());
}

BENCHMARK(capsuleIntersects)->ArgNames({"room", "near"})->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(capsuleClearance)->ArgNames({"room", "near", "maxcm"})->ArgsProduct({{0, 1}, {0, 1}, {10, 50}});
BENCHMARK(pointDistance)->ArgNames({"room", "near"})->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(segmentHits)->ArgNames({"room", "near"})->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(insideClosed)->ArgNames({"room", "near"})->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(build)->ArgName("room")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
