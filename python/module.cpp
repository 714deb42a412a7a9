// The `clamber` Python module (compiled part, clamber._core): thin bindings over the same
// library calls the CLI makes, so results, files and error messages match it.
// Docs: docs/python.md; the typed surface: clamber/__init__.pyi.
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "fields/GoalField.h"
#include "geometry/Error.h"
#include "geometry/Grasps.h"
#include "geometry/Mesh.h"
#include "src/motion/Motion.h"
#include "src/motion/PlanOutputs.h"
#include "src/motion/Viewer.h"
#include "src/motion/Verify.h"
#include "src/planner/PlanScene.h"
#include "src/scene/Environment.h"
#include "src/scene/Scene.h"

namespace py = pybind11;
using namespace clamber;

namespace {

// Embree wants flush-to-zero and denormals-are-zero on the thread that queries it
// (BUILDING-NOTES); the caller's floating-point mode is restored afterwards.
class EmbreeFloatMode {
 public:
  EmbreeFloatMode() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~EmbreeFloatMode() { _mm_setcsr(saved_); }
  EmbreeFloatMode(const EmbreeFloatMode&) = delete;
  EmbreeFloatMode& operator=(const EmbreeFloatMode&) = delete;

 private:
  unsigned int saved_;
};

py::object parseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// What plan() returns: the motion, its report and the environment it was planned in (kept
// for save()).
struct PyResult {
  std::shared_ptr<const Environment> environment;
  std::shared_ptr<const CharacterModel> character;
  Motion motion;
  PlanReport report;
  VerifyResult check;
  std::string failure;
};

py::array_t<double> jointsArray(const PyResult& result) {
  const Motion& motion = result.motion;
  const std::size_t frames = motion.frames.size(), joints = motion.skeleton.joints.size();
  py::array_t<double> array({frames, joints, std::size_t(3)});
  auto out = array.mutable_unchecked<3>();
  const WorldFrame& sceneFrame = result.environment->scene.sceneFrame;
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t j = 0; j < joints && j < motion.frames[f].jointsWorld.size(); ++j) {
      const glm::dvec3 p = sceneFrame.toFile(motion.frames[f].jointsWorld[j]);
      for (int a = 0; a < 3; ++a) out(f, j, a) = p[a];
    }
  return array;
}

py::array_t<double> qArray(const Motion& motion) {
  const std::size_t frames = motion.frames.size(), dof = frames ? motion.frames[0].q.size() : 0;
  py::array_t<double> array({frames, dof});
  auto out = array.mutable_unchecked<2>();
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t i = 0; i < dof; ++i) out(f, i) = i < motion.frames[f].q.size() ? motion.frames[f].q[i] : 0.0;
  return array;
}

py::list contactsList(const Motion& motion) {
  py::list frames;
  for (const MotionFrame& frame : motion.frames) {
    py::list contacts;
    for (const Contact& c : frame.contacts) {
      const bool named = c.effector >= 0 && std::size_t(c.effector) < motion.skeleton.effectors.size();
      contacts.append(py::make_tuple(named ? motion.skeleton.effectors[c.effector].name : std::string("?"), c.grasp));
    }
    frames.append(contacts);
  }
  return frames;
}

PyResult plan(const Scene& given, unsigned long long seed, double timeLimit, py::object progress) {
  if (!(timeLimit > 0.0) || !std::isfinite(timeLimit) || timeLimit > 1e6)
    throw InputError("time_limit must be a positive number of seconds, got " + std::to_string(timeLimit));
  const auto started = std::chrono::steady_clock::now();
  Scene scene = given;
  scene.planner.seed = seed;
  scene.planner.timeLimitSeconds = timeLimit;

  // The progress callable runs with the GIL held; an exception it raises is kept and
  // re-raised when the run ends (the planner itself has no cancel point).
  ProgressSink sink;
  std::unique_ptr<py::error_already_set> progressError;
  if (!progress.is_none()) {
    sink = [&](const std::string& line) {
      py::gil_scoped_acquire gil;
      if (progressError) return;
      try {
        progress(line);
      } catch (py::error_already_set& e) {
        progressError = std::make_unique<py::error_already_set>(std::move(e));
      }
    };
  }
  ScenePlan run;
  {
    py::gil_scoped_release released;
    EmbreeFloatMode floatMode;
    run = planScene(scene, started, sink);
  }
  if (progressError) throw std::move(*progressError);
  PyResult result;
  result.environment = run.environment;
  result.character = run.character;
  result.motion = std::move(run.result.motion);
  result.report = run.result.report;
  result.check = run.check;
  result.failure = run.failureMessage;
  return result;
}

py::object verify(const Scene& scene, py::object motion) {
  Motion loaded;
  const Motion* checked = nullptr;
  if (py::isinstance<PyResult>(motion)) {
    checked = &motion.cast<const PyResult&>().motion;
  } else {
    loaded = loadMotion(py::str(py::module_::import("os").attr("fspath")(motion)), scene.sceneFrame);
    checked = &loaded;
  }
  std::string json;
  {
    py::gil_scoped_release released;
    EmbreeFloatMode floatMode;
    const std::unique_ptr<Environment> environment = buildEnvironment(scene, false);
    json = verifyResultToJson(verifyMotion(*environment, *checked), checked->frames.size());
  }
  return parseJson(json);
}

std::string pathText(py::object path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

py::dict field(py::object meshPath, double voxel, std::array<double, 3> goal, const std::string& up, double scale,
               double memoryCapGiB) {
  if (!(memoryCapGiB > 0.0) || !std::isfinite(memoryCapGiB))
    throw InputError(pathText(meshPath), "memory_cap_gb must be a positive number");
  const std::string mesh = pathText(meshPath);
  const WorldFrame frame = worldFrameFrom(scale, up);
  const std::size_t cap = std::size_t(std::min(memoryCapGiB * double(std::size_t(1) << 30), 1.0e18));
  GoalField computed;
  {
    py::gil_scoped_release released;
    EmbreeFloatMode floatMode;
    computed = computeGoalField(mesh, frame, voxel, {goal[0], goal[1], goal[2]}, cap);
  }
  const DenseGrid<float>& grid = computed.distance.distance;
  const glm::ivec3 dims = grid.box.dims();
  // Values are stored x fastest: a Fortran-ordered (nx, ny, nz) array indexes as [i, j, k].
  const std::vector<py::ssize_t> shape{dims.x, dims.y, dims.z};
  const std::vector<py::ssize_t> floatStrides{4, 4 * py::ssize_t(dims.x), 4 * py::ssize_t(dims.x) * dims.y};
  const std::vector<py::ssize_t> byteStrides{1, py::ssize_t(dims.x), py::ssize_t(dims.x) * dims.y};
  py::array_t<float> distance(shape, floatStrides, grid.values.data());
  py::array_t<bool> occupied(shape, byteStrides);
  auto occupiedOut = occupied.mutable_unchecked<3>();
  const DenseGrid<std::uint8_t>& occupancy = computed.voxels.occupancy;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::ivec3 cell = grid.box.min + glm::ivec3(i, j, k);
        occupiedOut(i, j, k) = occupancy.box.contains(cell) && occupancy.at(cell) != 0;
      }

  // Array index (i, j, k, 1) -> internal-frame point (metres, +Y up), as FIELD.vdb's transform.
  const GridFrame& f = computed.distance.frame;
  py::array_t<double> transform({4, 4});
  auto t = transform.mutable_unchecked<2>();
  const glm::dvec3 zero = f.cellCentre(grid.box.min);
  for (int r = 0; r < 4; ++r) {
    t(r, 0) = r < 3 ? f.axisU[r] * f.voxelSize : 0.0;
    t(r, 1) = r < 3 ? f.axisV[r] * f.voxelSize : 0.0;
    t(r, 2) = r < 3 ? f.axisW[r] * f.voxelSize : 0.0;
    t(r, 3) = r < 3 ? zero[r] : 1.0;
  }
  const glm::ivec3 goalIndex = computed.distance.goalCell - grid.box.min;
  py::dict out;
  out["distance"] = distance;
  out["occupied"] = occupied;
  out["transform"] = transform;
  out["voxel_size"] = f.voxelSize;
  out["goal"] = py::make_tuple(computed.goal.x, computed.goal.y, computed.goal.z);
  out["goal_index"] = py::make_tuple(goalIndex.x, goalIndex.y, goalIndex.z);
  out["reached_cells"] = computed.distance.reachedCells;
  return out;
}

py::dict grasps(py::object meshPath, const std::string& up, double scale) {
  const std::string mesh = pathText(meshPath);
  const WorldFrame frame = worldFrameFrom(scale, up);
  std::vector<GraspPoint> points;
  {
    py::gil_scoped_release released;
    EmbreeFloatMode floatMode;
    const TriangleMesh triangles = loadMesh(mesh, frame);
    try {
      points = extractGrasps(triangles);
    } catch (const InputError& e) {
      throw InputError(mesh, e.what());
    }
  }
  const std::size_t count = points.size();
  py::array_t<double> p({count, std::size_t(3)}), n({count, std::size_t(3)});
  py::array_t<double> score(count);
  py::array_t<int> face(count);
  py::list types;
  auto pOut = p.mutable_unchecked<2>(), nOut = n.mutable_unchecked<2>();
  auto scoreOut = score.mutable_unchecked<1>();
  auto faceOut = face.mutable_unchecked<1>();
  for (std::size_t i = 0; i < count; ++i) {
    // The file's axes in metres, as `clamber grasps` writes them.
    const glm::dvec3 position = frame.directionToFile(points[i].p), normal = frame.directionToFile(points[i].n);
    for (int a = 0; a < 3; ++a) {
      pOut(i, a) = position[a];
      nOut(i, a) = normal[a];
    }
    scoreOut(i) = points[i].score;
    faceOut(i) = points[i].face;
    types.append(graspTypeName(points[i].type));
  }
  py::dict out;
  out["p"] = p;
  out["n"] = n;
  out["type"] = py::module_::import("numpy").attr("array")(types, "U7");
  out["score"] = score;
  out["face"] = face;
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "clamber: grasp-based motion planning for animated characters (compiled core)";

  // Bad input: the one-line message the CLI prints before exiting 2; no motion: exit 1.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<PlanningFailure>(m, "PlanningFailure", PyExc_RuntimeError);

  py::class_<Scene>(m, "Scene", "A loaded scene.json (clamber.scene/1); internal frame +Y up, metres.")
      .def_readonly("path", &Scene::path, "the scene file")
      .def_readonly("mesh_path", &Scene::meshPath, "the environment mesh, resolved against the scene's folder")
      .def_property_readonly("space", [](const Scene& s) { return s.space == Space::Planar ? "2d" : "3d"; },
                             "'2d' or '3d'")
      .def_readonly("character", &Scene::character, "'planar10' (2d) or 'humanoid' (3d)")
      .def_property_readonly("seed", [](const Scene& s) { return s.planner.seed; }, "the scene's planner.seed")
      .def_property_readonly("time_limit", [](const Scene& s) { return s.planner.timeLimitSeconds; },
                             "the scene's planner.time_limit_s [s]")
      .def("__repr__", [](const Scene& s) { return "<clamber.Scene " + s.path + ">"; });

  py::class_<PyResult>(m, "Result", "The outcome of plan(): a motion and its report.")
      .def_property_readonly("solved", [](const PyResult& r) { return r.report.solved; },
                             "True when a motion reached the goal")
      .def_property_readonly("report", [](const PyResult& r) { return parseJson(reportToJson(r.report)); },
                             "report.json as a dict")
      .def_property_readonly("failure", [](const PyResult& r) { return r.failure; },
                             "when unsolved: the CLI's 'no path' reason, with time limit and seed; else ''")
      .def_property_readonly("verified", [](const PyResult& r) { return r.report.solved && r.check.passed; },
                             "True when solved and every verify check holds")
      .def_property_readonly("fps", [](const PyResult& r) { return r.motion.fps; })
      .def_property_readonly("joints", &jointsArray,
                             "joint positions, numpy float64 (frames, joints, 3), metres, the scene's axes")
      .def_property_readonly("q", [](const PyResult& r) { return qArray(r.motion); },
                             "configuration vectors, numpy float64 (frames, dof)")
      .def_property_readonly("modes",
                             [](const PyResult& r) {
                               std::vector<std::string> modes;
                               for (const MotionFrame& f : r.motion.frames) modes.push_back(modeName(f.mode));
                               return modes;
                             },
                             "locomotion mode of each frame: 'walk', 'crawl', 'climb', 'swing'")
      .def_property_readonly("contacts", [](const PyResult& r) { return contactsList(r.motion); },
                             "per frame, a list of (effector name, grasp id)")
      .def_property_readonly("joint_names",
                             [](const PyResult& r) {
                               std::vector<std::string> names;
                               for (const auto& joint : r.motion.skeleton.joints) names.push_back(joint.name);
                               return names;
                             })
      .def(
          "save",
          [](const PyResult& r, py::object outdir, bool partial) {
            const std::string folder = pathText(outdir);
            std::error_code ec;
            std::filesystem::create_directories(folder, ec);
            if (ec || !std::filesystem::is_directory(folder)) throw InputError(folder, "cannot create output folder");
            // The page template is installed beside this module (python/CMakeLists.txt).
            const std::filesystem::path here =
                std::filesystem::path(pathText(py::module_::import("clamber._core").attr("__file__"))).parent_path();
            py::gil_scoped_release released;
            std::string whyNoViewer;  // no template found: no viewer.html, as `clamber plan` with a warning
            const std::optional<std::string> page = loadViewerPage(whyNoViewer, here);
            PlanOutputOptions outputs;
            outputs.drawPartial = partial;
            outputs.character = r.character.get();
            if (page) outputs.viewerPage = &*page;
            writePlanOutputs(folder, *r.environment, r.motion, r.report, outputs);
          },
          py::arg("outdir"), py::arg("partial") = false,
          "Writes the files `clamber plan` writes into outdir (created if needed): motion.json, motion.bvh, "
          "motion.glb, preview.svg, report.json and viewer.html when solved; report.json (and partial.svg with partial=True) when not.");

  m.def(
      "load_scene", [](py::object path) { return loadScene(pathText(path)); }, py::arg("path"),
      "Loads and validates scene.json; raises InputError with the CLI's message.");
  m.def("plan", &plan, py::arg("scene"), py::arg("seed") = 1, py::arg("time_limit") = 60.0,
        py::arg("progress") = py::none(),
        "Plans a motion as `clamber plan` does (same seed, same motion). The GIL is released while planning, "
        "so threads plan in parallel. progress: callable taking one progress line. An unsolved run returns "
        "solved=False; a bad scene raises InputError.");
  m.def("verify", &verify, py::arg("scene"), py::arg("motion"),
        "Re-checks a motion (a Result or a motion.json path) against the scene; returns the dict "
        "`clamber verify --json` prints.");
  m.def("field", &field, py::arg("mesh"), py::arg("voxel"), py::arg("goal"), py::arg("up") = "y",
        py::arg("scale") = 1.0, py::arg("memory_cap_gb") = 4.0,
        "Voxelises the mesh and runs the wavefront from goal (metres, the mesh file's axes), as `clamber field`. "
        "Returns a dict: distance (float32 [i,j,k], metres, -1 unreached or occupied), occupied (bool), "
        "transform (4x4: index -> internal-frame point, +Y up), voxel_size, goal, goal_index, reached_cells.");
  m.def("grasps", &grasps, py::arg("mesh"), py::arg("up") = "y", py::arg("scale") = 1.0,
        "Grasp points of a mesh, as `clamber grasps`: a dict of numpy arrays p (n,3), n (n,3), type (str), "
        "score (n), face (n), in metres on the file's axes.");
}
