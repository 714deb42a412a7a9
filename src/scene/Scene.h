#pragma once
// scene.json ("format": "clamber.scene/1", see CONTRACT.md): what to plan.
//
// loadScene validates everything it reads and throws InputError naming the file and the
// element ("scene.json: start.root: expected 3 finite numbers"). Points are converted to
// clamber's internal frame (+Y up, metres); `sceneFrame` converts back for output.

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "geometry/Slice.h"

namespace clamber {

enum class Space { Planar, Spatial };  // "2d", "3d"

enum class Mode { Walk, Crawl, Climb, Swing, Free };
const char* modeName(Mode mode);
bool parseMode(const std::string& name, Mode& out);

struct PlannerSettings {
  unsigned long long seed = 1;   // random stream seed; same seed, same motion
  double timeLimitSeconds = 60;  // wall-clock limit of the search [s, > 0]
  double voxelSize = 0.05;       // wavefront cell size [m, > 0]
};

struct Scene {
  std::string path;              // the scene file
  Space space = Space::Planar;
  std::string meshPath;          // resolved against the scene's folder
  WorldFrame meshFrame;          // mesh file -> internal (scale and up)
  WorldFrame sceneFrame;         // scene coordinates -> internal (up only, metres)
  std::optional<PlaneFrame> plane;  // 2d only, internal frame
  std::string character;         // "planar10" (2d) or "humanoid" (3d)
  glm::dvec3 startRoot{0.0};     // pelvis, internal frame
  Mode startMode = Mode::Walk;
  glm::dvec3 goalRoot{0.0};      // pelvis, internal frame
  double goalTolerance = 0.3;    // [m]
  bool autoGrasps = false;
  std::vector<GraspPoint> grasps;  // hand-placed, internal frame (empty when auto)
  // Automatic grasp extraction's tunables; the scene's optional "grasp_params" sets
  // rim_width [m, (0, 0.5], default 0.10] and friction_cone_deg [deg, [35, 90), default 60]
  // (docs/grasps.md).
  GraspParams graspParams;
  PlannerSettings planner;
};

// Reads and validates `path`. Numbers have the ranges of geometry/Limits.h (coordinates
// within 1e6 m, seed an integer in [0, 2^64), time limit (0, 1e6] s, goal.tolerance
// (0, 100] m, scale [1e-6, 1e6], voxel [1e-4, 100] m); a 2D scene's start, goal and listed
// grasps lie within 1 mm of its plane. Throws InputError naming the element.
Scene loadScene(const std::string& path);
// The same from the file's text (`path` names it in errors and locates the mesh).
Scene sceneFromJson(const std::string& text, const std::string& path);

}  // namespace clamber
