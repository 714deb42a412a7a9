#include "src/scene/Scene.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "geometry/InputFile.h"
#include "geometry/Limits.h"

namespace clamber {

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::Walk: return "walk";
    case Mode::Crawl: return "crawl";
    case Mode::Climb: return "climb";
    case Mode::Swing: return "swing";
    case Mode::Free: return "free";
  }
  return "walk";
}

bool parseMode(const std::string& name, Mode& out) {
  for (Mode m : {Mode::Walk, Mode::Crawl, Mode::Climb, Mode::Swing, Mode::Free})
    if (name == modeName(m)) {
      out = m;
      return true;
    }
  return false;
}

namespace {

using json = nlohmann::ordered_json;

// Reads typed fields of one JSON file, naming the element in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& element, const std::string& reason) const {
    throw InputError(file_, element + ": " + reason);
  }
  const json& member(const json& object, const std::string& key, const std::string& element) const {
    if (!object.is_object()) fail(element, "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(element.empty() ? key : element + "." + key, "missing");
    return *it;
  }
  double number(const json& value, const std::string& element) const {
    if (!value.is_number()) fail(element, "expected a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(element, "expected a finite number");
    return x;
  }
  std::string text(const json& value, const std::string& element) const {
    if (!value.is_string()) fail(element, "expected a string");
    return value.get<std::string>();
  }
  // A number in [lower, upper]; `range` says it for the message ("(0, 100] m").
  double number(const json& value, const std::string& element, double lower, double upper,
                const std::string& range) const {
    const double x = number(value, element);
    if (!(x >= lower && x <= upper)) fail(element, "must be in " + range + ", got " + value.dump());
    return x;
  }
  // Points and directions: three finite numbers within limits::kCoordinateMetres.
  glm::dvec3 vector3(const json& value, const std::string& element) const {
    if (!value.is_array() || value.size() != 3) fail(element, "expected 3 finite numbers [x, y, z]");
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) {
      v[i] = number(value[i], element + "[" + std::to_string(i) + "]");
      if (std::abs(v[i]) > limits::kCoordinateMetres)
        fail(element + "[" + std::to_string(i) + "]", "beyond the coordinate limit of 1e6 m (kCoordinateMetres)");
    }
    return v;
  }

 private:
  std::string file_;
};

}  // namespace

Scene loadScene(const std::string& path) {
  return sceneFromJson(readInputFile(path, limits::kJsonFileBytes, "scene file"), path);
}

Scene sceneFromJson(const std::string& text, const std::string& path) {
  namespace fs = std::filesystem;
  const json root = parseJsonDocument(text, path);
  const Reader r(path);
  if (!root.is_object()) r.fail("(top level)", "expected a JSON object");

  Scene scene;
  scene.path = path;
  const std::string format = r.text(r.member(root, "format", ""), "format");
  if (format != "clamber.scene/1")
    r.fail("format", "expected \"clamber.scene/1\", got \"" + format + "\"");

  const std::string space = r.text(r.member(root, "space", ""), "space");
  if (space == "2d") scene.space = Space::Planar;
  else if (space == "3d") scene.space = Space::Spatial;
  else r.fail("space", "expected \"2d\" or \"3d\", got \"" + space + "\"");

  const json& environment = r.member(root, "environment", "");
  const std::string mesh = r.text(r.member(environment, "mesh", "environment"), "environment.mesh");
  scene.meshPath = (fs::path(path).parent_path() / mesh).lexically_normal().string();
  UpAxis up = UpAxis::PlusY;
  if (environment.contains("up")) {
    const std::string upText = r.text(environment["up"], "environment.up");
    if (upText == "+y" || upText == "y") up = UpAxis::PlusY;
    else if (upText == "+z" || upText == "z") up = UpAxis::PlusZ;
    else r.fail("environment.up", "expected \"+y\" or \"+z\", got \"" + upText + "\"");
  }
  double scale = 1.0;
  if (environment.contains("scale")) {
    scale = r.number(environment["scale"], "environment.scale", limits::kScaleMin, limits::kScaleMax, "[1e-6, 1e6]");
  }
  scene.meshFrame = WorldFrame{scale, up};
  scene.sceneFrame = WorldFrame{1.0, up};

  if (scene.space == Space::Spatial && root.contains("plane"))
    r.fail("plane", "a 3d scene plans in the whole mesh and takes no plane (\"plane\" is for \"space\": \"2d\")");
  if (scene.space == Space::Planar) {
    const json& plane = r.member(root, "plane", "");
    const glm::dvec3 origin = r.vector3(r.member(plane, "origin", "plane"), "plane.origin");
    const glm::dvec3 normal = r.vector3(r.member(plane, "normal", "plane"), "plane.normal");
    try {
      scene.plane = PlaneFrame::fromPointNormal(scene.sceneFrame.toInternal(origin),
                                                scene.sceneFrame.directionToInternal(normal));
    } catch (const InputError& e) {
      r.fail("plane.normal", e.what());
    }
    if (scene.plane->horizontal())
      r.fail("plane.normal", "is parallel to up: a 2d scene is planned in a vertical plane");
  }

  scene.character = r.text(r.member(root, "character", ""), "character");
  const std::string expected = scene.space == Space::Planar ? "planar10" : "humanoid";
  if (scene.character != expected)
    r.fail("character", "a " + space + " scene needs \"" + expected + "\", got \"" + scene.character + "\"");

  const json& start = r.member(root, "start", "");
  scene.startRoot = scene.sceneFrame.toInternal(r.vector3(r.member(start, "root", "start"), "start.root"));
  if (start.contains("mode")) {
    const std::string mode = r.text(start["mode"], "start.mode");
    if (!parseMode(mode, scene.startMode) || scene.startMode == Mode::Free)
      r.fail("start.mode", "unknown mode \"" + mode + "\" (walk, crawl, climb or swing)");
  }
  const json& goal = r.member(root, "goal", "");
  scene.goalRoot = scene.sceneFrame.toInternal(r.vector3(r.member(goal, "root", "goal"), "goal.root"));
  if (goal.contains("tolerance")) {
    scene.goalTolerance = r.number(goal["tolerance"], "goal.tolerance", 0.0, limits::kGoalToleranceMetres, "(0, 100] m");
    if (!(scene.goalTolerance > 0.0)) r.fail("goal.tolerance", "must be in (0, 100] m, got 0");
  }

  const json& grasps = r.member(root, "grasps", "");
  if (grasps.is_string()) {
    if (grasps.get<std::string>() != "auto") r.fail("grasps", "expected \"auto\" or a list of grasp points");
    scene.autoGrasps = true;
  } else if (grasps.is_array()) {
    if (grasps.size() > limits::kGraspPoints)
      r.fail("grasps", std::to_string(grasps.size()) + " grasp points, over the limit of " +
                           std::to_string(limits::kGraspPoints) + " (kGraspPoints)");
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      const std::string element = "grasps[" + std::to_string(i) + "]";
      GraspPoint g;
      g.p = scene.sceneFrame.toInternal(r.vector3(r.member(grasps[i], "p", element), element + ".p"));
      const std::string type = r.text(r.member(grasps[i], "type", element), element + ".type");
      if (!parseGraspType(type, g.type))
        r.fail(element + ".type", "unknown grasp type \"" + type + "\" (load, pendent or hybrid)");
      if (grasps[i].contains("n")) {
        const glm::dvec3 n = r.vector3(grasps[i]["n"], element + ".n");
        const double length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        if (!(length > 1e-9)) r.fail(element + ".n", "normal must not be zero");
        g.n = scene.sceneFrame.directionToInternal(n / length);
      } else {
        g.n = glm::dvec3(0.0);  // derived from the surface by buildEnvironment
      }
      scene.grasps.push_back(g);
    }
  } else {
    r.fail("grasps", "expected \"auto\" or a list of grasp points");
  }

  if (root.contains("grasp_params")) {
    // Automatic grasps' tunables a scene may set (others keep GraspParams' defaults).
    const json& params = root["grasp_params"];
    if (!params.is_object()) r.fail("grasp_params", "expected an object");
    for (const auto& item : params.items())
      if (item.key() != "rim_width" && item.key() != "friction_cone_deg")
        r.fail("grasp_params." + item.key(), "unknown parameter (rim_width, friction_cone_deg)");
    if (params.contains("rim_width")) {
      scene.graspParams.rimWidth = r.number(params["rim_width"], "grasp_params.rim_width", 0.0, 0.5, "(0, 0.5] m");
      if (!(scene.graspParams.rimWidth > 0.0)) r.fail("grasp_params.rim_width", "must be in (0, 0.5] m, got 0");
    }
    if (params.contains("friction_cone_deg")) {
      const double limit = scene.graspParams.slopeLimitDeg;
      scene.graspParams.frictionConeDeg = r.number(params["friction_cone_deg"], "grasp_params.friction_cone_deg",
                                                   limit, 90.0, "[35, 90) deg");
      if (!(scene.graspParams.frictionConeDeg < 90.0))
        r.fail("grasp_params.friction_cone_deg", "must be in [35, 90) deg, got 90");
    }
  }

  if (root.contains("planner")) {
    const json& planner = root["planner"];
    if (!planner.is_object()) r.fail("planner", "expected an object");
    if (planner.contains("seed")) {
      // Integers only: a JSON double cannot hold every seed, and 1.8e19 would saturate.
      const json& seed = planner["seed"];
      if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
        r.fail("planner.seed", "expected an integer in [0, 2^64), got " + seed.dump());
      scene.planner.seed = seed.get<unsigned long long>();
    }
    if (planner.contains("time_limit_s")) {
      scene.planner.timeLimitSeconds = r.number(planner["time_limit_s"], "planner.time_limit_s", 0.0,
                                                limits::kTimeLimitSeconds, "(0, 1e6] s");
      if (!(scene.planner.timeLimitSeconds > 0.0)) r.fail("planner.time_limit_s", "must be in (0, 1e6] s, got 0");
    }
    if (planner.contains("voxel"))
      scene.planner.voxelSize = r.number(planner["voxel"], "planner.voxel", limits::kVoxelMin, limits::kVoxelMax,
                                         "[1e-4, 100] m");
  }

  if (scene.plane) {
    // A 2D world is the plane's section: a start, goal or grasp off it cannot be reached.
    auto checkInPlane = [&](const glm::dvec3& p, const std::string& element) {
      const double distance = std::abs(scene.plane->signedDistance(p));
      if (distance > limits::kPlaneDistanceMetres)
        r.fail(element, "lies " + json(distance).dump() + " m off the scene's plane (at most 0.001 m)");
    };
    checkInPlane(scene.startRoot, "start.root");
    checkInPlane(scene.goalRoot, "goal.root");
    for (std::size_t i = 0; i < scene.grasps.size(); ++i)
      checkInPlane(scene.grasps[i].p, "grasps[" + std::to_string(i) + "].p");
  }
  return scene;
}

}  // namespace clamber
