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

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "fields/VdbExport.h"
#include "fields/Voxelize.h"
#include "fields/Wavefront.h"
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

std::string formatPoint(const glm::dvec3& p) {
  char text[128];
  std::snprintf(text, sizeof text, "(%g,%g,%g)", p.x, p.y, p.z);
  return text;
}

int runField(const FieldOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const std::string& mesh = options.meshPath;

  if (!(options.memoryCapGiB > 0.0) || !std::isfinite(options.memoryCapGiB))
    throw InputError(mesh, "--memory-cap-gb must be a positive number");
  if (!(options.voxelSize > 0.0) || !std::isfinite(options.voxelSize)) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", options.voxelSize);
    throw InputError(mesh, "voxel size must be a positive finite number of metres, got " + std::string(text));
  }
  glm::dvec3 goalGiven;
  try {
    goalGiven = parseVector3(options.goalText, "--goal");
  } catch (const InputError& e) {
    throw InputError(mesh, e.what());
  }

  const WorldFrame world = meshFrameFromOptions(options.scale, options.up);
  const TriangleMesh triangles = loadMesh(mesh, world);

  // The goal is in metres on the mesh file's axes; the field lives in the internal frame.
  const glm::dvec3 goal = world.directionToInternal(goalGiven);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::vec3& v : triangles.vertices) {
    lo = glm::min(lo, glm::dvec3(v));
    hi = glm::max(hi, glm::dvec3(v));
  }
  if (glm::any(glm::lessThan(goal, lo)) || glm::any(glm::greaterThan(goal, hi))) {
    const glm::dvec3 a = world.directionToFile(lo), b = world.directionToFile(hi);
    throw InputError(mesh, "goal " + formatPoint(goalGiven) + " is outside the mesh bounds [" +
                               formatPoint(glm::min(a, b)) + ", " + formatPoint(glm::max(a, b)) + "]");
  }

  VoxelizeOptions voxelOptions;
  voxelOptions.frame.voxelSize = options.voxelSize;
  voxelOptions.memoryCapBytes =
      std::size_t(std::min(options.memoryCapGiB * double(std::size_t(1) << 30), 1.0e18));
  VoxelField voxels;
  try {
    voxels = voxelize(triangles, voxelOptions);
  } catch (const InputError& e) {
    throw InputError(mesh, e.what());
  }

  const glm::ivec3 goalCell = voxels.frame.cellOf(goal);
  if (voxels.occupancy.at(goalCell)) {
    char cell[96];
    std::snprintf(cell, sizeof cell, "(%d,%d,%d)", goalCell.x, goalCell.y, goalCell.z);
    throw InputError(mesh, "goal " + formatPoint(goalGiven) + " is inside a wall: its cell " + cell +
                               " is occupied");
  }
  const DistanceMap distance = computeWavefront(voxels.frame, voxels.occupancy, goalCell);
  writeFieldVdb(options.outputPath, voxels, distance, goal);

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
