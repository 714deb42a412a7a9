// clamber field MESH --voxel S --goal X,Y,Z -o FIELD.vdb: voxelise, run the wavefront from
// the goal (paper 3.2) and write FIELD.vdb (CONTRACT.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "fields/GoalField.h"
#include "fields/VdbExport.h"
#include "geometry/Error.h"
#include "geometry/Mesh.h"
#include "tools/Commands.h"

namespace clamber::cli {
namespace {

struct FieldOptions {
  std::string meshPath, outputPath, goalText, up = "y";
  double voxelSize = 0.0;
  double scale = 1.0;
  double memoryCapGiB = 4.0;
  bool quiet = false;
};

int runField(const FieldOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const std::string& mesh = options.meshPath;

  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError(mesh, "--scale must be a positive number, got " + std::to_string(options.scale));
  if (!(options.memoryCapGiB > 0.0) || !std::isfinite(options.memoryCapGiB))
    throw InputError(mesh, "--memory-cap-gb must be a positive number");
  glm::dvec3 goalGiven;
  try {
    goalGiven = parseVector3(options.goalText, "--goal");
  } catch (const InputError& e) {
    throw InputError(mesh, e.what());
  }
  const WorldFrame world = meshFrameFromOptions(options.scale, options.up);
  const std::size_t memoryCap = std::size_t(std::min(options.memoryCapGiB * double(std::size_t(1) << 30), 1.0e18));
  const GoalField field = computeGoalField(mesh, world, options.voxelSize, goalGiven, memoryCap);
  const VoxelField& voxels = field.voxels;
  const DistanceMap& distance = field.distance;
  writeFieldVdb(options.outputPath, voxels, distance, field.goal);

  if (!options.quiet) {
    std::size_t occupied = 0;
    for (std::uint8_t v : voxels.occupancy.values) occupied += v;
    const glm::ivec3 dims = voxels.occupancy.box.dims();
    std::printf("%s: %dx%dx%d cells (%zu), %zu occupied, %zu reached from the goal; "
                "voxelise %.2f s (sdf %.2f s), wavefront %.2f s, total %.2f s\n",
                options.outputPath.c_str(), dims.x, dims.y, dims.z, voxels.occupancy.box.cellCount(), occupied,
                distance.reachedCells, voxels.buildSeconds, voxels.sdfSeconds, distance.buildSeconds,
                std::chrono::duration<double>(Clock::now() - start).count());
  }
  return 0;
}

}  // namespace

void addFieldCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<FieldOptions>();
  auto* sub = app.add_subcommand(
      "field",
      "Voxelise MESH (OpenVDB), compute the wavefront distance to the goal through free space "
      "(paper 3.2) and write FIELD.vdb with grids occupancy, distance and sdf, in clamber's "
      "internal frame (metres, +Y up)");
  sub->add_option("mesh", options->meshPath, "mesh file (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("--voxel", options->voxelSize, "voxel size [m, > 0]")->required();
  sub->add_option("--goal", options->goalText, "goal point X,Y,Z [m], on the mesh file's axes")->required();
  sub->add_option("-o,--output", options->outputPath, "output FIELD.vdb")->required();
  sub->add_option("--scale", options->scale, "mesh file units -> metres (default 1)");
  sub->add_option("--up", options->up, "the mesh file's up axis: y (default) or z")
      ->check(CLI::IsMember({"y", "z"}));
  sub->add_option("--memory-cap-gb", options->memoryCapGiB, "refuse grids needing more memory [GiB] (default 4)");
  sub->add_flag("--quiet", options->quiet, "print nothing on success");
  sub->callback([&run, options] { run = [options] { return runField(*options); }; });
}

}  // namespace clamber::cli
