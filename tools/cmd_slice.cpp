// clamber slice MESH --origin X,Y,Z --normal X,Y,Z -o SLICE.json [--svg SLICE.svg]
//
// Writes the plane section as "clamber.slice/1" (CONTRACT.md). --origin and --normal are in
// the file's frame and units (like the mesh's coordinates); the output uses the file's axes
// and metres (scaled by --scale, as `grasps` does). Any plane may be cut; a horizontal one
// gets u and v by the rule in geometry/Slice.h. A plane that misses the mesh is bad input
// (exit 2, one line, nothing written; docs/slice.md).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "geometry/Mesh.h"
#include "geometry/Orientation.h"
#include "geometry/Slice.h"
#include "tools/Commands.h"

namespace clamber::cli {

namespace {

struct SliceOptions {
  std::string meshPath;
  std::string originText, normalText;
  std::string outputPath, svgPath;
  std::vector<std::string> freeTexts;  // --free: points known to be in free space
  double scale = 1.0;
  std::string up = "y";
};

// Rounding noise such as 6e-17 or -0 in a unit vector reads as a different direction.
glm::dvec3 tidyDirection(glm::dvec3 d) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(d[k]) < 1e-12) d[k] = 0.0;
  return d;
}

std::string numberJson(double x) { return nlohmann::json(x).dump(); }  // round-trip precision

std::string vectorJson(const glm::dvec3& v) {
  return "[" + numberJson(v.x) + ", " + numberJson(v.y) + ", " + numberJson(v.z) + "]";
}

// Laid out by hand, one polyline per line: nlohmann's pretty printer puts every
// coordinate on its own line, which makes a section unreadable.
// `sides`/`sides2d`: each open polyline's outward side per segment (+1 right of its direction,
// -1 left), with the reach of the --free points, and by the 2D rule alone.
std::string sliceJson(const Section& section, const WorldFrame& frame, const SectionSides& sides,
                      const SectionSides& sides2d) {
  const PlaneFrame& plane = section.plane;
  std::string out = "{\n \"format\": \"clamber.slice/1\",\n";
  // Metres along the file's axes: then origin + a*u + b*v holds for the points below.
  out += " \"origin\": " + vectorJson(frame.directionToFile(plane.origin)) + ",\n";
  out += " \"normal\": " + vectorJson(tidyDirection(frame.directionToFile(plane.normal))) + ",\n";
  out += " \"u\": " + vectorJson(tidyDirection(frame.directionToFile(plane.u))) + ",\n";
  out += " \"v\": " + vectorJson(tidyDirection(frame.directionToFile(plane.v))) + ",\n";
  out += " \"polylines\": [";
  for (std::size_t i = 0; i < section.polylines.size(); ++i) {
    const Polyline2& line = section.polylines[i];
    out += i == 0 ? "\n" : ",\n";
    out += std::string("  {\"closed\": ") + (line.closed ? "true" : "false") + ", \"points\": [";
    for (std::size_t k = 0; k < line.points.size(); ++k)
      out += (k == 0 ? "[" : ", [") + numberJson(line.points[k].x) + ", " +
             numberJson(line.points[k].y) + "]";
    out += "]";
    if (!line.closed)
      for (const auto& [name, table] : {std::pair{"sides", &sides}, std::pair{"sides_2d", &sides2d}}) {
        out += std::string(", \"") + name + "\": [";
        const std::vector<signed char>& side = table->side[i];
        for (std::size_t k = 0; k < side.size(); ++k) out += (k == 0 ? "" : ", ") + std::to_string(int(side[k]));
        out += "]";
      }
    out += "}";
  }
  out += section.polylines.empty() ? "]\n}\n" : "\n ]\n}\n";
  return out;
}

// A nice scale-bar length: 1, 2 or 5 times a power of ten, at most `limit` metres.
double scaleBarLength(double limit) {
  const double power = std::pow(10.0, std::floor(std::log10(limit)));
  for (double step : {5.0, 2.0, 1.0})
    if (step * power <= limit) return step * power;
  return power;
}

// The section drawn in plane coordinates, b up: closed loops filled (even-odd, so holes
// show), open polylines as strokes, and a scale bar in metres.
std::string sliceSvg(const Section& section) {
  glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const Polyline2& line : section.polylines)
    for (const glm::dvec2& p : line.points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  const bool empty = !(lo.x <= hi.x);
  if (empty) lo = glm::dvec2(0.0), hi = glm::dvec2(1.0);
  const double size = std::max({hi.x - lo.x, hi.y - lo.y, 1e-6});
  const double margin = 0.05 * size, barRoom = 0.12 * size;
  const double left = lo.x - margin, top = -hi.y - margin;
  const double width = hi.x - lo.x + 2 * margin, height = hi.y - lo.y + 2 * margin + barRoom;
  const double pixelWidth = 800.0;
  const double pixelHeight = std::clamp(pixelWidth * height / width, 100.0, 4000.0);

  std::ostringstream svg;
  svg << std::setprecision(9);
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << pixelWidth << "\" height=\""
      << pixelHeight << "\" viewBox=\"" << left << " " << top << " " << width << " " << height
      << "\">\n"
      << "<title>clamber slice: plane coordinates in metres, v up</title>\n";
  auto point = [&](const glm::dvec2& p) {
    std::ostringstream s;
    s << std::setprecision(9) << p.x << "," << -p.y;
    return s.str();
  };
  std::string loops;
  for (const Polyline2& line : section.polylines) {
    if (!line.closed) continue;
    for (std::size_t i = 0; i < line.points.size(); ++i)
      loops += (i == 0 ? "M" : " L") + point(line.points[i]);
    loops += " Z ";
  }
  if (!loops.empty())
    svg << "<path d=\"" << loops << "\" fill=\"#d9d9d9\" fill-rule=\"evenodd\" stroke=\"#333333\" "
        << "stroke-width=\"1.5\" vector-effect=\"non-scaling-stroke\"/>\n";
  for (const Polyline2& line : section.polylines) {
    if (line.closed) continue;
    svg << "<polyline fill=\"none\" stroke=\"#333333\" stroke-width=\"1.5\" "
        << "vector-effect=\"non-scaling-stroke\" points=\"";
    for (const glm::dvec2& p : line.points) svg << point(p) << " ";
    svg << "\"/>\n";
  }
  const double fontSize = 0.035 * size;
  const double barLength = scaleBarLength(0.3 * (hi.x - lo.x + 2 * margin));
  const double barY = -lo.y + 0.06 * size;
  svg << "<line x1=\"" << lo.x << "\" y1=\"" << barY << "\" x2=\"" << lo.x + barLength << "\" y2=\""
      << barY << "\" stroke=\"#000000\" stroke-width=\"3\" vector-effect=\"non-scaling-stroke\"/>\n"
      << "<text x=\"" << lo.x << "\" y=\"" << barY + 1.3 * fontSize << "\" font-family=\"sans-serif\" "
      << "font-size=\"" << fontSize << "\">" << barLength << " m</text>\n"
      << "</svg>\n";
  return svg.str();
}

int runSlice(const SliceOptions& options) {
  const WorldFrame frame = meshFrameFromOptions(options.scale, options.up);
  const glm::dvec3 origin = frame.toInternal(parseVector3(options.originText, "--origin"));
  const glm::dvec3 normal = frame.directionToInternal(parseVector3(options.normalText, "--normal"));
  PlaneFrame plane;
  try {
    plane = PlaneFrame::fromPointNormal(origin, normal);
  } catch (const InputError& e) {
    throw InputError("--normal " + options.normalText + ": " + e.what());
  }

  const TriangleMesh mesh = loadMesh(options.meshPath, frame);
  Section section;
  try {
    section = sliceMesh(mesh, plane);
  } catch (const InputError& e) {
    std::string reason = e.what();
    if (reason.rfind("mesh: ", 0) == 0) reason.erase(0, 6);
    throw InputError(options.meshPath, reason);
  }

  if (section.polylines.empty())
    throw InputError(options.meshPath, "the plane (origin " + options.originText + ", normal " +
                                           options.normalText + ") misses the mesh: the section is empty");
  // Open polylines carry no face normals: grasp extraction orients them segment by segment by
  // where the free space is (geometry/Orientation.h): the side the --free points reach, else
  // the 2D rule; say how far that departs from the polylines' overall direction and from the
  // 2D rule alone.
  std::vector<glm::dvec2> freePoints;
  for (const std::string& text : options.freeTexts)
    freePoints.push_back(plane.toPlane(frame.toInternal(parseVector3(text, "--free"))));
  const SectionSides sides = orientSectionByFreeSpace(section, freePoints);
  const SectionSides sides2d = freePoints.empty() ? sides : orientSectionByFreeSpace(section);  // the 2D rule alone
  OutputSet outputs;  // the json and the svg together, or neither
  outputs.addText(options.outputPath, sliceJson(section, frame, sides, sides2d));
  if (!options.svgPath.empty()) outputs.addText(options.svgPath, sliceSvg(section));
  outputs.commit();
  std::size_t open = 0;
  for (const Polyline2& line : section.polylines) open += line.closed ? 0 : 1;
  std::cout << "section: " << section.polylines.size() << " polylines (" << open << " open)";
  if (sides.openSegments > 0)
    std::cout << "; open segments oriented by free space: " << sides.reorientedSegments << " of "
              << sides.openSegments << " face the other way from their polyline's overall up; "
              << sides.byReach << " take the side the free points reach (" << sides.reachOverruled
              << " of them against the 2D rule alone)";
  std::cout << "\n";
  return 0;
}

}  // namespace

void addSliceCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<SliceOptions>();
  auto* sub = app.add_subcommand(
      "slice", "CGAL planar slice of the mesh: closed polygons in plane coordinates, for 2D planning");
  sub->add_option("MESH", options->meshPath, "mesh file (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("--origin", options->originText, "a point of the plane, X,Y,Z in file units")
      ->required();
  sub->add_option("--normal", options->normalText, "plane normal X,Y,Z in the file's frame (any direction; horizontal planes: docs/slice.md)")
      ->required();
  sub->add_option("-o,--output", options->outputPath, "SLICE.json to write")->required();
  sub->add_option("--svg", options->svgPath, "also draw the section as SVG");
  sub->add_option("--free", options->freeTexts, "X,Y,Z in file units known to be in free space (a scene's start, goal); repeatable: open segments take the side these reach (docs/grasps.md)");
  sub->add_option("--scale", options->scale, "file units -> metres (default 1)");
  sub->add_option("--up", options->up, "the file's up axis: y (default) or z");
  sub->callback([&run, options] { run = [options] { return runSlice(*options); }; });
}

}  // namespace clamber::cli
