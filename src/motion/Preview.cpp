// preview.svg: the paper's Figure 1 as a filmstrip. Plane coordinates (a, b) of the 2D
// scene's plane are drawn with b up. A 3D scene gets two views, one above the other: from
// above (x right, z down the page) and from the side (from +z: x right, y up), each with
// slices of the mesh as its outline (CGAL, geometry/Slice.h), the grasps held and the character.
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

#include "src/character/Character.h"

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

// A view of the world: plane coordinates (a, b) of `view` drawn with b up, `header` pixels
// of text above them.
class Canvas {
 public:
  explicit Canvas(const PlaneFrame& view) : view_(view) {}
  glm::dvec2 project(const glm::dvec3& world) const { return view_.toPlane(world); }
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
  // SVG coordinates: x right, y down; the view's b (up) is flipped.
  double x(const glm::dvec2& p) const { return (p.x - lower_.x) * scale_; }
  double y(const glm::dvec2& p) const { return header_ + (upper_.y - p.y) * scale_; }
  std::string point(const glm::dvec3& world) const {
    const glm::dvec2 p = project(world);
    return px(x(p)) + "," + px(y(p));
  }
  double scale() const { return scale_; }
  double width() const { return width_; }
  double height() const { return height_; }
  double header() const { return header_; }

 private:
  static constexpr double kMarginMetres = 0.5;
  PlaneFrame view_;
  glm::dvec2 lower_{std::numeric_limits<double>::infinity()};
  glm::dvec2 upper_{-std::numeric_limits<double>::infinity()};
  double scale_ = 60.0, header_ = 0.0, width_ = 0.0, height_ = 0.0;
};

std::string svgHeader(double width, double height) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(width) + "\" height=\"" + px(height) +
         "\" viewBox=\"0 0 " + px(width) + " " + px(height) + "\" font-family=\"sans-serif\" font-size=\"13\">\n"
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

std::string titleSvg(const std::string& title) {
  return "<text x=\"10\" y=\"20\" font-size=\"15\" font-weight=\"bold\">" + escapeXml(title) + "</text>\n";
}

// Grasp types and modes, one row at `legendY`.
std::string legendSvg(double legendY) {
  std::string svg;
  double legendX = 10.0;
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
  return svg;
}

// Closed polygons filled (even-odd, so holes stay open), open polylines stroked.
std::string sectionSvg(const Canvas& canvas, const std::vector<Polyline2>& polylines, const std::string& id,
                       const char* fill, const char* fillOpacity) {
  std::string closed, open;
  for (const Polyline2& line : polylines) {
    if (line.points.size() < 2) continue;
    std::string d;
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      const glm::dvec2& p = line.points[i];
      d += (i == 0 ? "M" : "L") + px(canvas.x(p)) + "," + px(canvas.y(p));
    }
    if (line.closed) closed += d + "Z";
    else open += "<path d=\"" + d + "\"/>\n";
  }
  std::string svg = "<g id=\"" + id + "\">\n";
  if (!closed.empty())
    svg += "<path d=\"" + closed + "\" fill=\"" + fill + "\"" +
           (std::string(fillOpacity) == "1" ? std::string() : std::string(" fill-opacity=\"") + fillOpacity + "\"") +
           " fill-rule=\"evenodd\" stroke=\"#7a7a7a\" stroke-width=\"1\"/>\n";
  if (!open.empty()) svg += "<g fill=\"none\" stroke=\"#555555\" stroke-width=\"2\">\n" + open + "</g>\n";
  svg += "</g>\n";
  return svg;
}

// Grasp points, small squares by type.
std::string graspsSvg(const Canvas& canvas, const std::vector<GraspPoint>& grasps) {
  std::string svg = "<g id=\"grasps\">\n";
  for (const GraspPoint& g : grasps) {
    const glm::dvec2 p = canvas.project(g.p);
    svg += "<rect x=\"" + px(canvas.x(p) - 3) + "\" y=\"" + px(canvas.y(p) - 3) +
           "\" width=\"6\" height=\"6\" fill=\"" + graspColour(g.type) + "\"/>\n";
  }
  svg += "</g>\n";
  return svg;
}

// The pelvis path, then the character every `every` frames (first and last opaque).
std::string characterSvg(const Canvas& canvas, const Motion& motion, std::size_t every) {
  std::string svg;
  const std::size_t frameCount = motion.frames.size();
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
  return svg;
}

// Start (filled) and goal (its tolerance circle).
std::string endsSvg(const Canvas& canvas, const Scene& scene) {
  const glm::dvec2 start = canvas.project(scene.startRoot);
  const glm::dvec2 goal = canvas.project(scene.goalRoot);
  std::string svg = "<g id=\"ends\" font-size=\"12\">\n";
  svg += "<circle cx=\"" + px(canvas.x(start)) + "\" cy=\"" + px(canvas.y(start)) +
         "\" r=\"6\" fill=\"#000000\" fill-opacity=\"0.6\"/><text x=\"" + px(canvas.x(start) + 9) + "\" y=\"" +
         px(canvas.y(start) - 9) + "\">start</text>\n";
  svg += "<circle cx=\"" + px(canvas.x(goal)) + "\" cy=\"" + px(canvas.y(goal)) + "\" r=\"" +
         px(std::max(4.0, scene.goalTolerance * canvas.scale())) +
         "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>"
         "<circle cx=\"" + px(canvas.x(goal)) + "\" cy=\"" + px(canvas.y(goal)) + "\" r=\"3\" fill=\"#000000\"/>"
         "<text x=\"" + px(canvas.x(goal) + 9) + "\" y=\"" + px(canvas.y(goal) - 9) + "\">goal</text>\n";
  svg += "</g>\n";
  return svg;
}

std::size_t snapshotStride(const PreviewOptions& options, std::size_t frameCount) {
  return options.everyNthFrame > 0 ? std::size_t(options.everyNthFrame)
                                   : std::max<std::size_t>(1, (frameCount + 39) / 40);
}

std::string filmstripTitle(const Scene& scene, std::size_t frameCount, std::size_t every) {
  std::string title = "clamber: " + sceneName(scene.path) + " - " + std::to_string(frameCount) + " frames";
  if (frameCount > 0) title += every == 1 ? std::string(", all drawn") : ", one in " + std::to_string(every) + " drawn";
  return title;
}

// --- 3D: a top view and a side view ------------------------------------------------------

// The standing pelvis height the slice heights are measured from [m] (a 1.75 m adult's).
constexpr double kStandingPelvis = 0.95;

// Looking down: x right, z down the page (plane coordinates (x, -z)).
PlaneFrame topView() {
  PlaneFrame view;
  view.normal = glm::dvec3(0, 1, 0);
  view.u = glm::dvec3(1, 0, 0);
  view.v = glm::dvec3(0, 0, -1);
  return view;
}

// The side view looks across the way: from +z (x right, y up) when the pelvis travels
// further along x than along z, else from -x (z right, y up: a way along z, a traverse
// along a wall, seen end-on from +z, is seen from its side).
struct SideAxis {
  int depth = 2;                     // the world axis the cuts are taken at (2: z, 0: x)
  glm::dvec3 towardsViewer{0, 0, 1};
  std::string name = "from +z (x right, y up)", depthName = "z";
};

SideAxis sideAxisOf(const std::vector<glm::dvec3>& roots) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::dvec3& r : roots) lo = glm::min(lo, r), hi = glm::max(hi, r);
  SideAxis axis;
  if (hi.z - lo.z > hi.x - lo.x) axis = {0, glm::dvec3(-1, 0, 0), "from -x (z right, y up)", "x"};
  return axis;
}

// The slice plane at `depth` along the side axis, its normal towards the viewer.
PlaneFrame sideView(const SideAxis& axis, double depth) {
  glm::dvec3 origin(0.0);
  origin[axis.depth] = depth;
  return PlaneFrame::fromPointNormal(origin, axis.towardsViewer);
}

std::vector<glm::dvec3> rootPoints(const Scene& scene, const Motion& motion) {
  std::vector<glm::dvec3> roots;
  for (const MotionFrame& frame : motion.frames)
    if (!frame.jointsWorld.empty()) roots.push_back(frame.jointsWorld[0]);
  if (roots.empty()) roots = {scene.startRoot, scene.goalRoot};
  return roots;
}

// Which grasps the motion holds (by any effector) and which a hand holds, by grasp index.
struct HeldGrasps {
  std::vector<bool> any, byHand;
};
HeldGrasps heldGrasps(const Motion& motion) {
  HeldGrasps held{std::vector<bool>(motion.grasps.size(), false), std::vector<bool>(motion.grasps.size(), false)};
  for (const MotionFrame& frame : motion.frames)
    for (const Contact& contact : frame.contacts)
      if (contact.grasp >= 0 && std::size_t(contact.grasp) < held.any.size()) {
        held.any[std::size_t(contact.grasp)] = true;
        if (isHand(contact.effector)) held.byHand[std::size_t(contact.grasp)] = true;
      }
  return held;
}

// Where the hands hold, each grasp once, a little inside the surface held: a hold's point lies
// on the surface, and a cut through it would graze the slab, bar or wall it belongs to.
struct HandHold {
  glm::dvec3 point{0.0};  // inside the surface
  bool fromBelow = false;  // a bar's or slab's underside: its normal faces down
};
std::vector<HandHold> handHolds(const Motion& motion, const HeldGrasps& held) {
  constexpr double kInsetMetres = 0.05;
  std::vector<HandHold> holds;
  for (std::size_t g = 0; g < held.byHand.size(); ++g)
    if (held.byHand[g]) {
      const GraspPoint& grasp = motion.grasps[g];
      holds.push_back({grasp.p - kInsetMetres * grasp.n, grasp.n.y < -0.5});
    }
  return holds;
}

// The 10th, 50th and 90th percentile of values (none when empty).
std::vector<double> percentiles(std::vector<double> values) {
  std::vector<double> picked;
  if (values.empty()) return picked;
  std::sort(values.begin(), values.end());
  for (double quantile : {0.1, 0.5, 0.9}) picked.push_back(values[std::size_t(quantile * double(values.size() - 1) + 0.5)]);
  return picked;
}

// Values sorted, those within `apart` of a kept one dropped.
std::vector<double> distinctValues(std::vector<double> values, double apart) {
  std::sort(values.begin(), values.end());
  std::vector<double> kept;
  for (double v : values)
    if (std::isfinite(v) && (kept.empty() || v - kept.back() > apart)) kept.push_back(v);
  return kept;
}

// Top view slices: knee (0.3 m) and chest (1.2 m) height above the floor under the lowest
// root, and under the highest one when the motion climbs more than half a metre; and where
// the hands hold from below (percentiles of those holds' heights: bars and slabs overhead).
std::vector<double> sliceHeights(const std::vector<glm::dvec3>& roots, const std::vector<HandHold>& holds) {
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const glm::dvec3& r : roots) lowest = std::min(lowest, r.y), highest = std::max(highest, r.y);
  std::vector<double> levels = {lowest};
  if (highest - lowest > 0.5) levels.push_back(highest);
  std::vector<double> heights;
  for (double root : levels) {
    const double floor = root - kStandingPelvis;
    heights.push_back(floor + 0.3);
    heights.push_back(floor + 1.2);
  }
  std::vector<double> holdHeights;
  for (const HandHold& hold : holds)
    if (hold.fromBelow) holdHeights.push_back(hold.point.y);
  for (double h : percentiles(holdHeights)) heights.push_back(h);
  return distinctValues(heights, 0.1);
}

// Side view slices: the depths where the pelvis spends its time — the 10th, 50th and 90th
// percentile of its depth over the frames, 0.3 m apart at least — and where the hands hold (a
// slab or wall beside the way; 0.1 m from any other cut).
std::vector<double> sliceDepths(const SideAxis& axis, const std::vector<glm::dvec3>& roots,
                                const std::vector<HandHold>& holds) {
  std::vector<double> z, holdDepths;
  for (const glm::dvec3& r : roots) z.push_back(r[axis.depth]);
  for (const HandHold& hold : holds) holdDepths.push_back(hold.point[axis.depth]);
  std::vector<double> depths = distinctValues(percentiles(z), 0.3);
  for (double d : percentiles(holdDepths)) depths.push_back(d);
  return distinctValues(depths, 0.1);
}

std::string metresLabel(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", std::fabs(x) < 0.005 ? 0.0 : x);
  return buffer;
}

struct View3d {
  std::string id, label;
  PlaneFrame view;
  std::vector<Section> slices;
};

// One view: its slices of the mesh (clipped to the motion's surroundings), the grasps the
// motion holds, the character and the ends. Returns the SVG group; `height` gets its height.
std::string viewSvg(const View3d& view, const Scene& scene, const Motion& motion,
                    const std::vector<GraspPoint>& graspsUsed, const PreviewOptions& options,
                    double headerPixels, double& width, double& height) {
  Canvas canvas(view.view);
  glm::dvec2 lower(std::numeric_limits<double>::infinity()), upper(-std::numeric_limits<double>::infinity());
  auto motionInclude = [&](const glm::dvec3& p, double pad) {
    const glm::dvec2 q = canvas.project(p);
    canvas.include(q, pad);
    lower = glm::min(lower, q - pad);
    upper = glm::max(upper, q + pad);
  };
  for (const MotionFrame& frame : motion.frames)
    for (const glm::dvec3& p : frame.jointsWorld) motionInclude(p, 0.0);
  for (const GraspPoint& g : graspsUsed) motionInclude(g.p, 0.0);
  motionInclude(scene.startRoot, 0.0);
  motionInclude(scene.goalRoot, scene.goalTolerance);
  // The mesh around the motion: up to 4 m beyond it (a whole game level would drown it).
  constexpr double kSurroundMetres = 4.0;
  for (const Section& slice : view.slices)
    for (const Polyline2& line : slice.polylines)
      for (const glm::dvec2& p : line.points)
        if (p.x >= lower.x - kSurroundMetres && p.x <= upper.x + kSurroundMetres &&
            p.y >= lower.y - kSurroundMetres && p.y <= upper.y + kSurroundMetres)
          canvas.include(p);
  canvas.fix(options.pixelsPerMetre, headerPixels, 760.0);
  width = canvas.width();
  height = canvas.height();

  std::string svg = "<g id=\"" + view.id + "\">\n";
  svg += "<text x=\"10\" y=\"" + px(headerPixels - 8) + "\" font-weight=\"bold\">" + escapeXml(view.label) + "</text>\n";
  svg += "<clipPath id=\"clip-" + view.id + "\"><rect x=\"0\" y=\"" + px(headerPixels) + "\" width=\"" +
         px(canvas.width()) + "\" height=\"" + px(canvas.height() - headerPixels) + "\"/></clipPath>\n";
  svg += "<g clip-path=\"url(#clip-" + view.id + ")\">\n";
  for (std::size_t i = 0; i < view.slices.size(); ++i)
    svg += sectionSvg(canvas, view.slices[i].polylines, view.id + "-slice-" + std::to_string(i), "#9a9a9a", "0.35");
  svg += "</g>\n";
  svg += graspsSvg(canvas, graspsUsed);
  svg += characterSvg(canvas, motion, snapshotStride(options, motion.frames.size()));
  svg += endsSvg(canvas, scene);
  svg += "</g>\n";
  return svg;
}

std::string previewSvg3d(const Environment& environment, const Motion& motion, const PreviewOptions& options) {
  const Scene& scene = environment.scene;
  const std::vector<glm::dvec3> roots = rootPoints(scene, motion);
  const bool hasMesh = !environment.mesh.triangles.empty();
  const HeldGrasps held = heldGrasps(motion);
  const std::vector<HandHold> holds = handHolds(motion, held);

  View3d top{"top-view", "", topView(), {}};
  std::string heights;
  for (double h : sliceHeights(roots, holds)) {
    PlaneFrame plane = top.view;
    plane.origin = glm::dvec3(0, h, 0);
    if (hasMesh) top.slices.push_back(sliceMesh(environment.mesh, plane));
    heights += (heights.empty() ? "" : ", ") + metresLabel(h);
  }
  top.label = "top view (x right, z down), the mesh cut at y = " + heights + " m";
  const SideAxis sideAxis = sideAxisOf(roots);
  View3d side{"side-view", "", sideView(sideAxis, 0.0), {}};
  std::string depths;
  for (double z : sliceDepths(sideAxis, roots, holds)) {
    if (hasMesh) side.slices.push_back(sliceMesh(environment.mesh, sideView(sideAxis, z)));
    depths += (depths.empty() ? "" : ", ") + metresLabel(z);
  }
  side.label = "side view " + sideAxis.name + ", the mesh cut at " + sideAxis.depthName + " = " + depths + " m";

  // Only the grasps the motion holds: automatic grasps number thousands.
  std::vector<GraspPoint> graspsUsed;
  for (std::size_t g = 0; g < held.any.size(); ++g)
    if (held.any[g]) graspsUsed.push_back(motion.grasps[g]);

  constexpr double kTitlePixels = 64.0, kLabelPixels = 26.0;
  double topWidth = 0, topHeight = 0, sideWidth = 0, sideHeight = 0;
  const std::string topSvg = viewSvg(top, scene, motion, graspsUsed, options, kTitlePixels + kLabelPixels, topWidth, topHeight);
  const std::string sideSvg = viewSvg(side, scene, motion, graspsUsed, options, kLabelPixels, sideWidth, sideHeight);

  const std::size_t frameCount = motion.frames.size();
  std::string svg = svgHeader(std::max(topWidth, sideWidth), topHeight + sideHeight);
  svg += titleSvg(filmstripTitle(scene, frameCount, snapshotStride(options, frameCount)) + ", " +
                  std::to_string(graspsUsed.size()) + " grasps held");
  svg += legendSvg(44.0);
  svg += topSvg;
  svg += "<g transform=\"translate(0," + px(topHeight) + ")\">\n" + sideSvg + "</g>\n";
  svg += "</svg>\n";
  return svg;
}

}  // namespace

std::string previewSvg(const Environment& environment, const Motion& motion, const PreviewOptions& options) {
  if (!environment.section && !environment.scene.plane) return previewSvg3d(environment, motion, options);
  const Scene& scene = environment.scene;
  Canvas canvas(environment.section ? environment.section->plane : *scene.plane);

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
  const std::size_t every = snapshotStride(options, frameCount);
  std::string svg = svgHeader(canvas.width(), canvas.height());
  svg += titleSvg(filmstripTitle(scene, frameCount, every));
  svg += legendSvg(44.0);
  if (environment.section) svg += sectionSvg(canvas, environment.section->polylines, "section", "#c8c8c8", "1");
  svg += graspsSvg(canvas, grasps);
  svg += characterSvg(canvas, motion, every);
  svg += endsSvg(canvas, scene);
  svg += "</svg>\n";
  return svg;
}

}  // namespace clamber
