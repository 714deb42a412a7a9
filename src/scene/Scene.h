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
  PlannerSettings planner;
};

Scene loadScene(const std::string& path);

}  // namespace clamber
