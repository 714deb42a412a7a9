// clamber grasps MESH [--up y|z] [--scale S] [-o GRASPS.json] [--ply GRASPS.ply]
//
// Writes automatic grasp points as "clamber.grasps/1" (CONTRACT.md), to stdout without -o.
// Points and normals use the file's axes in metres (scaled by --scale, as `slice` does);
// `face` is the triangle index in file order after triangulation. A mesh with no usable
// grasp surface is not an error: an empty list is written and one warning line goes to
// stderr (docs/grasps.md).
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "tools/Commands.h"

namespace clamber::cli {

namespace {

struct GraspsOptions {
  std::string meshPath;
  std::string outputPath, plyPath;
  double scale = 1.0;
  std::string up = "y";
};

// Micrometres are plenty (the contract asks for 1 cm) and keep 0.1 from printing as
// 0.10000000000000001; -0 prints as 0.
double tidy(double x) {
  const double rounded = std::round(x * 1e6) / 1e6;
  return rounded == 0.0 ? 0.0 : rounded;
}

std::string numberJson(double x) { return nlohmann::json(tidy(x)).dump(); }

std::string vectorJson(const glm::dvec3& v) {
  return "[" + numberJson(v.x) + ", " + numberJson(v.y) + ", " + numberJson(v.z) + "]";
}

struct FileGrasp {
  glm::dvec3 p, n;
  const GraspPoint* grasp;
};

// One grasp per line: readable and diffable.
std::string graspsJson(const std::vector<FileGrasp>& grasps) {
  std::string out = "{\n \"format\": \"clamber.grasps/1\",\n \"units\": \"m\",\n \"grasps\": [";
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const FileGrasp& g = grasps[i];
    out += i == 0 ? "\n" : ",\n";
    out += "  {\"id\": " + std::to_string(i) + ", \"p\": " + vectorJson(g.p) + ", \"n\": " + vectorJson(g.n) +
           ", \"type\": \"" + graspTypeName(g.grasp->type) + "\", \"score\": " + numberJson(g.grasp->score) +
           ", \"face\": " + std::to_string(g.grasp->face) + "}";
  }
  out += grasps.empty() ? "]\n}\n" : "\n ]\n}\n";
  return out;
}

// ASCII point cloud, coloured by type, for MeshLab or Blender.
std::string graspsPly(const std::vector<FileGrasp>& grasps) {
  std::ostringstream ply;
  ply.precision(9);
  ply << "ply\nformat ascii 1.0\ncomment clamber grasps: load green, pendent red, hybrid orange\n"
      << "element vertex " << grasps.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const FileGrasp& g : grasps) {
    const char* colour = "0 200 0";
    if (g.grasp->type == GraspType::Pendent) colour = "220 0 0";
    if (g.grasp->type == GraspType::Hybrid) colour = "255 150 0";
    ply << tidy(g.p.x) << " " << tidy(g.p.y) << " " << tidy(g.p.z) << " " << tidy(g.n.x) << " " << tidy(g.n.y)
        << " " << tidy(g.n.z) << " " << colour << "\n";
  }
  return ply.str();
}

int runGrasps(const GraspsOptions& options) {
  const WorldFrame frame = meshFrameFromOptions(options.scale, options.up);
  const TriangleMesh mesh = loadMesh(options.meshPath, frame);
  std::vector<GraspPoint> grasps;
  try {
    grasps = extractGrasps(mesh);
  } catch (const InputError& e) {
    throw InputError(options.meshPath, e.what());
  }

  // Back to the file's axes, staying in metres (rotation only): the "scaled coordinates".
  std::vector<FileGrasp> inFile;
  inFile.reserve(grasps.size());
  for (const GraspPoint& g : grasps)
    inFile.push_back({frame.directionToFile(g.p), frame.directionToFile(g.n), &g});

  const std::string json = graspsJson(inFile);
  OutputSet outputs;  // the json and the ply together, or neither
  if (!options.outputPath.empty()) outputs.addText(options.outputPath, json);
  if (!options.plyPath.empty()) outputs.addText(options.plyPath, graspsPly(inFile));
  outputs.commit();
  if (options.outputPath.empty()) {
    std::cout << json << std::flush;
    if (!std::cout) throw InputError("standard output: write failed");
  }
  if (grasps.empty())
    std::cerr << "clamber: warning: " << options.meshPath
              << ": no surface to stand on or hold (no up-facing room for a foot, no holdable edge or bar); "
              << "wrote an empty grasp list\n";
  return 0;
}

}  // namespace

void addGraspsCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<GraspsOptions>();
  auto* sub = app.add_subcommand(
      "grasps", "generates grasp points (load, pendent, hybrid) from surface geometry (docs/grasps.md)");
  sub->add_option("MESH", options->meshPath, "mesh file (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("-o,--output", options->outputPath, "GRASPS.json to write (default: stdout)");
  sub->add_option("--ply", options->plyPath, "also write the points as a coloured ASCII PLY");
  sub->add_option("--scale", options->scale, "file units -> metres (default 1)");
  sub->add_option("--up", options->up, "the file's up axis: y (default) or z");
  sub->callback([&run, options] { run = [options] { return runGrasps(*options); }; });
}

}  // namespace clamber::cli
