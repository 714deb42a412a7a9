// preview.svg: the paper's Figure 1 as a filmstrip. Plane coordinates (a, b) of the 2D
// scene's plane are drawn with b up; a 3D scene is drawn from above (x right, -z up) with
// its grasps and the character only.
#include "src/motion/Preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace clamber {

namespace {

const char* modeColour(Mode mode) {
  switch (mode) {
    case Mode::Walk: return "#1f5fbf";   // blue
    case Mode::Crawl: return "#7b3fa8";  // purple
    case Mode::Climb: return "#a0522d";  // brown
    case Mode::Swing: return "#138c8c";  // teal
    case Mode::Free: return "#808080";   // grey
  }
  return "#000000";
}

const char* graspColour(GraspType type) {
  switch (type) {
    case GraspType::Load: return "#2ca02c";     // green
    case GraspType::Pendent: return "#d62728";  // red
    case GraspType::Hybrid: return "#ff8c00";   // orange
  }
  return "#000000";
}

std::string escapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string px(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", std::isfinite(x) ? x : 0.0);
  return buffer;
}

// "course2d" for meshes/course2d/scene.json, "tunnel" for scenes/tunnel.json.
std::string sceneName(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string stem = p.stem().string();
  if (stem == "scene" && p.has_parent_path() && !p.parent_path().filename().empty())
    return p.parent_path().filename().string();
  return stem.empty() ? std::string("scene") : stem;
}

class Canvas {
 public:
  Canvas(const Environment& environment) {
    if (environment.section) plane_ = &environment.section->plane;
    else if (environment.scene.plane) plane_ = &*environment.scene.plane;
  }
  bool planar() const { return plane_ != nullptr; }
  glm::dvec2 project(const glm::dvec3& world) const {
    return plane_ ? plane_->toPlane(world) : glm::dvec2(world.x, -world.z);
  }
  void include(const glm::dvec2& p, double pad = 0.0) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    lower_ = glm::min(lower_, p - pad);
    upper_ = glm::max(upper_, p + pad);
  }
  void fix(double pixelsPerMetre, double headerPixels, double minimumWidth) {
    if (!(lower_.x <= upper_.x)) lower_ = upper_ = glm::dvec2(0.0);
    lower_ -= kMarginMetres;
    upper_ += kMarginMetres;
    scale_ = pixelsPerMetre > 0.0 && std::isfinite(pixelsPerMetre) ? pixelsPerMetre : 60.0;
    // Keep huge worlds at a drawable size (16k pixels across at most).
    const double span = std::max(upper_.x - lower_.x, upper_.y - lower_.y);
    scale_ = std::min(scale_, 16000.0 / std::max(span, 1e-6));
    header_ = headerPixels;
    width_ = std::max((upper_.x - lower_.x) * scale_, minimumWidth);
    height_ = header_ + (upper_.y - lower_.y) * scale_;
  }
  // SVG coordinates: x right, y down; the world's b (up) is flipped.
  double x(const glm::dvec2& p) const { return (p.x - lower_.x) * scale_; }
  double y(const glm::dvec2& p) const { return header_ + (upper_.y - p.y) * scale_; }
  std::string point(const glm::dvec3& world) const {
    const glm::dvec2 p = project(world);
    return px(x(p)) + "," + px(y(p));
  }
  double scale() const { return scale_; }
  double width() const { return width_; }
  double height() const { return height_; }

 private:
  static constexpr double kMarginMetres = 0.5;
  const PlaneFrame* plane_ = nullptr;
  glm::dvec2 lower_{std::numeric_limits<double>::infinity()};
  glm::dvec2 upper_{-std::numeric_limits<double>::infinity()};
  double scale_ = 60.0, header_ = 0.0, width_ = 0.0, height_ = 0.0;
};

}  // namespace

std::string previewSvg(const Environment& environment, const Motion& motion, const PreviewOptions& options) {
  const Scene& scene = environment.scene;
  Canvas canvas(environment);

  // Bounds: the section, the grasps, every joint of every frame, start and goal.
  if (environment.section)
    for (const Polyline2& line : environment.section->polylines)
      for (const glm::dvec2& p : line.points) canvas.include(p);
  const std::vector<GraspPoint>& grasps = motion.grasps.empty() ? environment.grasps : motion.grasps;
  for (const GraspPoint& g : grasps) canvas.include(canvas.project(g.p));
  for (const MotionFrame& frame : motion.frames)
    for (const glm::dvec3& p : frame.jointsWorld) canvas.include(canvas.project(p));
  canvas.include(canvas.project(scene.startRoot));
  canvas.include(canvas.project(scene.goalRoot), scene.goalTolerance);
  constexpr double kHeaderPixels = 64.0;
  canvas.fix(options.pixelsPerMetre, kHeaderPixels, 760.0);

  const std::size_t frameCount = motion.frames.size();
  std::size_t every = options.everyNthFrame > 0 ? std::size_t(options.everyNthFrame)
                                                : std::max<std::size_t>(1, (frameCount + 39) / 40);

  std::string svg;
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(canvas.width()) + "\" height=\"" +
         px(canvas.height()) + "\" viewBox=\"0 0 " + px(canvas.width()) + " " + px(canvas.height()) +
         "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  // Title and legends.
  std::string title = "clamber: " + sceneName(scene.path) + " - " + std::to_string(frameCount) + " frames";
  if (frameCount > 0) title += every == 1 ? std::string(", all drawn") : ", one in " + std::to_string(every) + " drawn";
  if (!canvas.planar()) title += ", seen from above";
  svg += "<text x=\"10\" y=\"20\" font-size=\"15\" font-weight=\"bold\">" + escapeXml(title) + "</text>\n";
  double legendX = 10.0;
  const double legendY = 44.0;
  svg += "<g id=\"legend\">\n";
  for (GraspType type : {GraspType::Load, GraspType::Pendent, GraspType::Hybrid}) {
    svg += "<rect x=\"" + px(legendX) + "\" y=\"" + px(legendY - 9) + "\" width=\"9\" height=\"9\" fill=\"" +
           graspColour(type) + "\"/><text x=\"" + px(legendX + 14) + "\" y=\"" + px(legendY) + "\">" +
           graspTypeName(type) + "</text>\n";
    legendX += 82.0;
  }
  legendX += 20.0;
  for (Mode mode : {Mode::Walk, Mode::Crawl, Mode::Climb, Mode::Swing, Mode::Free}) {
    svg += "<line x1=\"" + px(legendX) + "\" y1=\"" + px(legendY - 4) + "\" x2=\"" + px(legendX + 18) + "\" y2=\"" +
           px(legendY - 4) + "\" stroke=\"" + modeColour(mode) +
           "\" stroke-width=\"5\" stroke-linecap=\"round\"/><text x=\"" + px(legendX + 24) + "\" y=\"" +
           px(legendY) + "\">" + modeName(mode) + "</text>\n";
    legendX += 82.0;
  }
  svg += "</g>\n";

  // The world: closed polygons filled (even-odd, so holes stay open), open polylines stroked.
  if (environment.section) {
    std::string closed, open;
    for (const Polyline2& line : environment.section->polylines) {
      if (line.points.size() < 2) continue;
      std::string d;
      for (std::size_t i = 0; i < line.points.size(); ++i) {
        const glm::dvec2& p = line.points[i];
        d += (i == 0 ? "M" : "L") + px(canvas.x(p)) + "," + px(canvas.y(p));
      }
      if (line.closed) closed += d + "Z";
      else open += "<path d=\"" + d + "\"/>\n";
    }
    svg += "<g id=\"section\">\n";
    if (!closed.empty())
      svg += "<path d=\"" + closed + "\" fill=\"#c8c8c8\" fill-rule=\"evenodd\" stroke=\"#7a7a7a\" stroke-width=\"1\"/>\n";
    if (!open.empty()) svg += "<g fill=\"none\" stroke=\"#555555\" stroke-width=\"2\">\n" + open + "</g>\n";
    svg += "</g>\n";
  }

  // Grasp points, small squares by type.
  svg += "<g id=\"grasps\">\n";
  for (const GraspPoint& g : grasps) {
    const glm::dvec2 p = canvas.project(g.p);
    svg += "<rect x=\"" + px(canvas.x(p) - 3) + "\" y=\"" + px(canvas.y(p) - 3) +
           "\" width=\"6\" height=\"6\" fill=\"" + graspColour(g.type) + "\"/>\n";
  }
  svg += "</g>\n";

  // The pelvis path, then the character every `every` frames (first and last opaque).
  if (frameCount > 1) {
    svg += "<polyline id=\"root-path\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\" stroke-dasharray=\"4 3\" points=\"";
    for (const MotionFrame& frame : motion.frames)
      if (!frame.jointsWorld.empty()) svg += canvas.point(frame.jointsWorld[0]) + " ";
    svg += "\"/>\n";
  }
  svg += "<g id=\"character\" stroke-linecap=\"round\">\n";
  const Skeleton& skeleton = motion.skeleton;
  for (std::size_t f = 0; f < frameCount; ++f) {
    const bool ends = f == 0 || f + 1 == frameCount;
    if (!ends && f % every != 0) continue;
    const MotionFrame& frame = motion.frames[f];
    svg += "<g stroke=\"" + std::string(modeColour(frame.mode)) + "\" opacity=\"" + (ends ? "1" : "0.3") + "\">\n";
    for (const SkeletonLink& link : skeleton.links) {
      if (link.from < 0 || link.to < 0 || std::size_t(link.from) >= frame.jointsWorld.size() ||
          std::size_t(link.to) >= frame.jointsWorld.size())
        continue;
      const glm::dvec2 a = canvas.project(frame.jointsWorld[std::size_t(link.from)]);
      const glm::dvec2 b = canvas.project(frame.jointsWorld[std::size_t(link.to)]);
      const double width = std::max(1.0, 2.0 * link.radius * canvas.scale());
      svg += "<line x1=\"" + px(canvas.x(a)) + "\" y1=\"" + px(canvas.y(a)) + "\" x2=\"" + px(canvas.x(b)) +
             "\" y2=\"" + px(canvas.y(b)) + "\" stroke-width=\"" + px(width) + "\"/>\n";
    }
    svg += "</g>\n";
  }
  svg += "</g>\n";

  // Start (filled) and goal (its tolerance circle).
  const glm::dvec2 start = canvas.project(scene.startRoot);
  const glm::dvec2 goal = canvas.project(scene.goalRoot);
  svg += "<g id=\"ends\" font-size=\"12\">\n";
  svg += "<circle cx=\"" + px(canvas.x(start)) + "\" cy=\"" + px(canvas.y(start)) +
         "\" r=\"6\" fill=\"#000000\" fill-opacity=\"0.6\"/><text x=\"" + px(canvas.x(start) + 9) + "\" y=\"" +
         px(canvas.y(start) - 9) + "\">start</text>\n";
  svg += "<circle cx=\"" + px(canvas.x(goal)) + "\" cy=\"" + px(canvas.y(goal)) + "\" r=\"" +
         px(std::max(4.0, scene.goalTolerance * canvas.scale())) +
         "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>"
         "<circle cx=\"" + px(canvas.x(goal)) + "\" cy=\"" + px(canvas.y(goal)) + "\" r=\"3\" fill=\"#000000\"/>"
         "<text x=\"" + px(canvas.x(goal) + 9) + "\" y=\"" + px(canvas.y(goal) - 9) + "\">goal</text>\n";
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace clamber
