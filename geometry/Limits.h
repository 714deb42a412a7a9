#pragma once
// Every limit on what clamber reads, in one place (docs/reliability.md has the table).
//
// Inputs are untrusted: a file's header may declare 10^18 elements and a number may be 1e400.
// Each limit below is checked BEFORE anything is allocated for it, and going over one is
// bad input (InputError, exit 2) with a message that names the limit, e.g.
// "big.obj: 20000 corners in one face (limit 1024 corners per face)".
// The figures are far above anything the planner can use, and low enough that a run at
// the limit stays within a few GiB and near-linear time.

#include <cstdint>

namespace clamber::limits {

// ---- Files -------------------------------------------------------------------------------
// A mesh file [bytes]: 1 GiB. The largest mesh we measured (223k triangles) is 15 MB as OBJ.
constexpr std::uint64_t kMeshFileBytes = std::uint64_t(1) << 30;
// A JSON file (scene, motion, grasp list) [bytes]: 64 MiB. A humanoid frame is ~1.2 KB, so this
// holds ~50,000 frames (28 min at 30 fps; a solved course is ~5,000). nlohmann's DOM of the
// densest file at the limit (an array of zeros) peaks near 1 GiB (bench/limit_edges.py).
constexpr std::uint64_t kJsonFileBytes = std::uint64_t(64) << 20;
// Nesting depth of JSON arrays and objects: clamber's formats need 5; nlohmann's parser
// recurses per level, so a deep file would otherwise exhaust the stack.
constexpr int kJsonDepth = 64;

// ---- Meshes ------------------------------------------------------------------------------
// Vertices in a mesh (declared in a header, or counted): 2^24 (16.7 M), ~400 MB as doubles.
constexpr std::uint64_t kMeshVertices = std::uint64_t(1) << 24;
// Triangles after fan triangulation: 2^25 (33.5 M).
constexpr std::uint64_t kMeshTriangles = std::uint64_t(1) << 25;
// Corners of one polygon [corners]: OpenMesh's OBJ reader compares every corner of a face
// with every other (quadratic: one 20,000-corner face took 22 s).
constexpr std::uint64_t kFaceCorners = 1024;
// Rows of any element a PLY header declares (vertex, face or other): as many as triangles.
constexpr std::uint64_t kPlyElementRows = kMeshTriangles;

// ---- Grids ---------------------------------------------------------------------------------
// Memory of a voxel grid (occupancy + distance + sdf) that a run may allocate [bytes]: 4 GiB.
// `clamber field --memory-cap-gb` changes it for that command.
constexpr std::uint64_t kGridBytes = std::uint64_t(4) << 30;

// ---- Motions and scenes ---------------------------------------------------------------------
// Frames in a motion.json: 10^6 (9 hours at 30 fps; a solved course is ~5,000).
constexpr std::uint64_t kMotionFrames = 1000000;
// Joints in a motion's skeleton (the character model's own limit).
constexpr std::uint64_t kSkeletonJoints = 32;
// Grasp points listed in a scene or a motion.
constexpr std::uint64_t kGraspPoints = 1000000;

// ---- Numbers from outside (scene files, motion files, command-line options) ---------------
// Every coordinate [m], after scaling: |x| <= 10^6 m. Beyond it float precision is worse than
// a centimetre and Embree's ray validity asserts (a joint at 1e19 aborted verify).
constexpr double kCoordinateMetres = 1e6;
// A seed is an integer 0 <= seed < 2^64 (written in decimal, no sign, no exponent).
// Time limits [s]: 0 < t <= 10^6 (11.6 days): converted to the clock without overflow.
constexpr double kTimeLimitSeconds = 1e6;
// Mesh scale (file units -> metres): 1e-6 <= scale <= 1e6.
constexpr double kScaleMin = 1e-6;
constexpr double kScaleMax = 1e6;
// goal.tolerance [m]: 0 < tolerance <= 100.
constexpr double kGoalToleranceMetres = 100.0;
// Voxel size [m]: 1e-4 <= voxel <= 100.
constexpr double kVoxelMin = 1e-4;
constexpr double kVoxelMax = 100.0;
// In a 2D scene, start, goal and listed grasps lie in the plane within this [m] (verify's
// in-plane tolerance, CONTRACT.md check 8).
constexpr double kPlaneDistanceMetres = 1e-3;

}  // namespace clamber::limits
