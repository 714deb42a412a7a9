// clamber field MESH --voxel S --goal X,Y,Z -o FIELD.vdb: voxelise, run the wavefront from
// the goal (paper 3.2) and write FIELD.vdb (CONTRACT.md). With --png SLICE.png --at AXIS=H,
// also one slice of the distance field as a colour image (fields/SliceImage.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "fields/GoalField.h"
#include "fields/SliceImage.h"
#include "fields/VdbExport.h"
#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "geometry/Mesh.h"
#include "tools/Commands.h"

namespace clamber::cli {
namespace {

struct FieldOptions {
  std::string meshPath, outputPath, goalText, up = "y";
  std::string pngPath, sliceAt;  // --png SLICE.png --at AXIS=H (mesh file axes, metres)
  double voxelSize = 0.0;
  double scale = 1.0;
  double memoryCapGiB = 4.0;
  bool quiet = false;
};

// "--at y=1.5" on the mesh file's axes -> the slice's axis and position in the internal frame.
SliceRequest parseSliceAt(const std::string& text, const WorldFrame& world) {
  const std::size_t equals = text.find('=');
  const std::string axisName = text.substr(0, equals);
  if (equals == std::string::npos || axisName.size() != 1 || std::string("xyz").find(axisName) == std::string::npos)
    throw InputError("--at must be AXIS=H with AXIS x, y or z, got '" + text + "'");
  char* end = nullptr;
  const std::string valueText = text.substr(equals + 1);
  const double value = std::strtod(valueText.c_str(), &end);
  if (valueText.empty() || *end != '\0' || !std::isfinite(value))
    throw InputError("--at " + text + ": the position must be a finite number of metres");
  glm::dvec3 fileAxis(0.0);
  fileAxis[int(std::string("xyz").find(axisName))] = 1.0;
  const glm::dvec3 internal = world.directionToInternal(fileAxis);
  SliceRequest request;
  request.axis = std::abs(internal.x) > 0.5 ? 0 : std::abs(internal.y) > 0.5 ? 1 : 2;
  request.at = value * internal[request.axis];
  return request;
}

int runField(const FieldOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const std::string& mesh = options.meshPath;

  if (!(options.memoryCapGiB > 0.0) || !std::isfinite(options.memoryCapGiB))
    throw InputError(mesh, "--memory-cap-gb must be a positive number");
  glm::dvec3 goalGiven;
  try {
    goalGiven = parseVector3(options.goalText, "--goal");
  } catch (const InputError& e) {
    throw InputError(mesh, e.what());
  }
  const WorldFrame world = meshFrameFromOptions(options.scale, options.up);
  if (options.pngPath.empty() != options.sliceAt.empty())
    throw InputError(mesh, "--png and --at go together: --png SLICE.png --at y=H");
  std::optional<SliceRequest> slice;
  if (!options.sliceAt.empty()) {
    try {
      slice = parseSliceAt(options.sliceAt, world);
    } catch (const InputError& e) {
      throw InputError(mesh, e.what());
    }
  }
  const std::size_t memoryCap = std::size_t(std::min(options.memoryCapGiB * double(std::size_t(1) << 30), 1.0e18));
  const GoalField field = computeGoalField(mesh, world, options.voxelSize, goalGiven, memoryCap);
  const VoxelField& voxels = field.voxels;
  const DistanceMap& distance = field.distance;
  std::string png;  // made before any output is written: a slice outside the field writes nothing
  if (slice) {
    try {
      png = encodePng(distanceSliceImage(voxels, distance, *slice));
    } catch (const InputError& e) {
      throw InputError(mesh, e.what());
    }
  }
  OutputSet outputs;  // FIELD.vdb and the slice image together, or neither
  outputs.addText(options.outputPath, fieldVdbBytes(options.outputPath, voxels, distance, field.goal));
  if (slice) outputs.addText(options.pngPath, std::move(png));
  outputs.commit();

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
  sub->add_option("--png", options->pngPath, "also write one slice of the distance field as a colour image (needs --at)");
  sub->add_option("--at", options->sliceAt, "the slice for --png: AXIS=H, the plane AXIS = H m on the mesh file's axes (e.g. y=1.2)");
  sub->add_flag("--quiet", options->quiet, "print nothing on success");
  sub->callback([&run, options] { run = [options] { return runField(*options); }; });
}

}  // namespace clamber::cli
