// motion.glb and viewer.html writing time for a planned motion (closing figures of issue 12).
//   ./build/tools/clamber plan meshes/course2d/scene.json -o /tmp/course2d
//   ./build/bench/gltf_bench meshes/course2d/scene.json /tmp/course2d
#include <benchmark/benchmark.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "src/motion/Gltf.h"
#include "src/motion/Viewer.h"
#include "src/scene/Environment.h"

namespace {

std::string scenePath, motionFolder;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Loaded {
  std::unique_ptr<clamber::Environment> environment;
  clamber::Motion motion;
};

const Loaded& loaded() {
  static const Loaded data = [] {
    Loaded d;
    const clamber::Scene scene = clamber::loadScene(scenePath);
    d.environment = clamber::buildEnvironment(scene, false);
    const std::string path = motionFolder + "/motion.json";
    d.motion = clamber::motionFromJson(slurp(path), path, scene.sceneFrame);
    return d;
  }();
  return data;
}

void BM_MotionToGlb(benchmark::State& state) {
  const Loaded& data = loaded();
  clamber::GltfOptions options;
  options.goal = data.environment->scene.goalRoot;
  std::size_t bytes = 0;
  for (auto _ : state) bytes = clamber::motionToGlb(data.motion, data.environment->mesh, options).size();
  state.counters["frames"] = double(data.motion.frames.size());
  state.counters["glb_bytes"] = double(bytes);
}
BENCHMARK(BM_MotionToGlb)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_ViewerHtml(benchmark::State& state) {
  const Loaded& data = loaded();
  std::string whyNot;
  const auto page = clamber::loadViewerPage(whyNot);
  if (!page) {
    state.SkipWithError(whyNot.c_str());
    return;
  }
  const std::string glb = clamber::motionToGlb(data.motion, data.environment->mesh);
  std::size_t bytes = 0;
  for (auto _ : state) bytes = clamber::viewerHtml(*page, glb).size();
  state.counters["html_bytes"] = double(bytes);
}
BENCHMARK(BM_ViewerHtml)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc != 3) {
    std::cerr << "usage: gltf_bench SCENE.json PLANNED_FOLDER (a `clamber plan` output folder)\n";
    return 2;
  }
  scenePath = argv[1];
  motionFolder = argv[2];
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
