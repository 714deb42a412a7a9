#pragma once
// motion.glb: a planned motion as one glTF 2.0 binary that Blender, three.js, Godot, Unity
// and Unreal import (layout in docs/viewer.md). Written with tinygltf.
//
// What it holds, in metres, +Y up (clamber's internal frame, which is glTF's convention
// whatever the scene's up axis):
// - node "environment": the scene's mesh, flat shaded;
// - a skin whose joints are the skeleton's joints by name, in skeleton order, bind pose =
//   frame 0; one capsule mesh per link (node "body_<link>"), rigidly skinned to the joint the
//   link ends at;
// - animation "motion": a translation and a rotation channel per joint, one key per frame at
//   the motion's fps; extras {fps, frame_count, modes: [mode of each frame], space: "2d" | "3d"};
// - node "grasps" (hide it to hide them all) with one child per grasp type, small markers
//   coloured load green, pendent blue, hybrid purple; node "goal" (red) and node
//   "centre_of_mass_path" (a line strip) when the options give them.
//
// Works for any tree skeleton (each non-root joint's parent is its link's `from`); a link
// outside the tree is skinned to both its joints.

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Mesh.h"
#include "src/character/Character.h"
#include "src/motion/Motion.h"
#include "src/scene/Scene.h"

namespace clamber {

struct GltfOptions {
  std::optional<glm::dvec3> goal;             // pelvis goal, internal frame
  std::vector<glm::dvec3> centreOfMassPath;   // one point per frame, internal frame; may be empty
  Space space = Space::Planar;                // the scene's; a viewer frames a 3D scene differently
};

// The options for a planned motion: the scene's goal and the character's centre of mass per frame.
GltfOptions gltfOptions(const Scene& scene, const CharacterModel& character, const Motion& motion);

// The .glb file's bytes. `environment` is in the internal frame. Throws std::invalid_argument
// for a motion without frames or whose frames do not hold every joint.
std::string motionToGlb(const Motion& motion, const TriangleMesh& environment, const GltfOptions& options = {});

}  // namespace clamber
