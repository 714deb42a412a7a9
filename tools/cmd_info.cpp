// clamber info MESH: loads and validates a mesh, prints what it holds and what is wrong.
// Exit 0 when the mesh is usable; an unusable one (unreadable, non-finite, no triangles)
// makes loadMesh throw InputError, which main turns into one line and exit 2.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "geometry/Mesh.h"
#include "geometry/Orientation.h"
#include "tools/Commands.h"

namespace clamber::cli {

namespace {

struct InfoOptions {
  std::string meshPath;
  double scale = 1.0;
  std::string up = "y";
  bool json = false;
};

std::string formatPoint(const glm::vec3& p) {
  std::ostringstream out;
  out << std::setprecision(6) << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return out.str();
}

int runInfo(const InfoOptions& options) {
  const WorldFrame frame = meshFrameFromOptions(options.scale, options.up);

  const TriangleMesh mesh = loadMesh(options.meshPath, frame);
  MeshReport report = analyseMesh(mesh);
  if (report.nonFiniteVertices == 0) report.downFacingUnderOpenSky = countDownFacingUnderOpenSky(mesh);
  if (!report.usable()) throw InputError(options.meshPath, "mesh is not usable");  // loadMesh refuses these
  const std::vector<std::string> problems = report.problems();

  if (options.json) {
    nlohmann::json out = {
        {"file", options.meshPath},
        {"vertices", report.vertexCount},
        {"triangles", report.triangleCount},
        {"bounds", {{"min", {report.boundsMin.x, report.boundsMin.y, report.boundsMin.z}},
                    {"max", {report.boundsMax.x, report.boundsMax.y, report.boundsMax.z}}}},
        {"units", "m"},
        {"up", "+y"},
        {"closed", report.closed()},
        {"non_finite_vertices", report.nonFiniteVertices},
        {"degenerate_triangles", report.degenerateTriangles},
        {"duplicate_triangles", report.duplicateTriangles},
        {"boundary_edges", report.boundaryEdges},
        {"non_manifold_edges", report.nonManifoldEdges},
        {"down_facing_open_above", report.downFacingUnderOpenSky},
        {"problems", problems},
    };
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  const glm::vec3 size = report.boundsMax - report.boundsMin;
  std::cout << "mesh:      " << options.meshPath << "\n"
            << "vertices:  " << report.vertexCount << "\n"
            << "triangles: " << report.triangleCount << "\n"
            << "bounds:    " << formatPoint(report.boundsMin) << " to " << formatPoint(report.boundsMax)
            << " m (internal frame, +Y up)\n"
            << "size:      " << std::setprecision(6) << size.x << " x " << size.y << " x " << size.z << " m\n"
            << "surface:   " << (report.closed() ? "closed" : "open") << "\n";
  if (problems.empty()) {
    std::cout << "problems:  none\n";
  } else {
    std::cout << "problems:\n";
    for (const std::string& line : problems) std::cout << "  - " << line << "\n";
  }
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<InfoOptions>();
  auto* sub = app.add_subcommand("info", "Load and validate a mesh: counts, bounds, problems found");
  sub->add_option("MESH", options->meshPath, "Mesh file (.obj, .off, .ply, .stl)")->required();
  sub->add_option("--scale", options->scale, "File units to metres (default 1)");
  sub->add_option("--up", options->up, "Which file axis points up: y (default) or z")
      ->check(CLI::IsMember({"y", "z", "+y", "+z"}));
  sub->add_flag("--json", options->json, "Print the report as JSON");
  sub->callback([&run, options] { run = [options] { return runInfo(*options); }; });
}

}  // namespace clamber::cli
