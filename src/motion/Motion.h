#pragma once
// A planned motion (motion.json "clamber.motion/1", see CONTRACT.md) and its writers:
// motion.json, motion.bvh, report.json and the 2D preview.svg filmstrip.
//
// Frames hold joint positions in the internal frame; writers convert to the scene's frame.

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/Grasps.h"
#include "src/scene/Scene.h"
#include "src/character/Skeleton.h"

namespace clamber {

class CharacterModel;

constexpr int kMaxEffectors = 4;

struct Contact {
  int effector = -1;  // index into Skeleton::effectors
  int grasp = -1;     // index into Motion::grasps
};

struct MotionFrame {
  std::vector<double> q;                 // the character's configuration vector
  Mode mode = Mode::Walk;
  std::vector<glm::dvec3> jointsWorld;   // internal frame, skeleton order
  std::vector<Contact> contacts;
};

struct Motion {
  double fps = 30.0;
  Skeleton skeleton;
  std::vector<GraspPoint> grasps;        // internal frame; id = index
  std::vector<MotionFrame> frames;
};

// A stretch of consecutive frames in one mode (report.json "segments"): the motion is cut
// where the frames' mode changes, so the segments are consecutive and cover every frame.
struct MotionSegment {
  Mode mode = Mode::Walk;
  std::size_t firstFrame = 0, lastFrame = 0;    // inclusive
  glm::dvec3 rootFirst{0.0}, rootLast{0.0};     // pelvis at those frames, internal frame
};

// The motion's segments, in frame order; empty for a motion with no frames.
std::vector<MotionSegment> motionSegments(const Motion& motion);

// Statistics of a planning run (report.json).
struct PlanReport {
  bool solved = false;
  unsigned long long seed = 0;
  double planSeconds = 0.0;
  std::size_t frames = 0;
  std::vector<std::string> modesUsed;    // in order of first use
  std::size_t modeChanges = 0, graspChanges = 0, backtracks = 0, randomWalks = 0;
  std::size_t restarts = 0;              // searches started afresh on a new random stream
  double pathLengthMetres = 0.0;         // root (pelvis) path length
  double maxPenetrationMetres = 0.0, maxContactDriftMetres = 0.0;
  std::size_t fieldVoxels = 0;
  double fieldBuildSeconds = 0.0;
  std::string failureReason;             // when !solved
  std::vector<MotionSegment> segments;   // of the motion written (empty when unsolved)
};

// Fills report's counts from the motion's frames: frames, modes used (in order of first use),
// mode changes, grasp changes (an effector taking a grasp it did not hold the frame before)
// and the pelvis' path length. The other fields are left as they are.
void summariseMotion(const Motion& motion, PlanReport& report);

// JSON text in the scene's frame (sceneFrame.toFile on every point).
std::string motionToJson(const Motion& motion, const WorldFrame& sceneFrame);
// Parses motion.json back into the internal frame; throws InputError naming `path` and element.
Motion motionFromJson(const std::string& text, const std::string& path, const WorldFrame& sceneFrame);
// Reads and parses a motion.json file; throws InputError naming `path` when it is missing,
// unreadable or malformed.
Motion loadMotion(const std::string& path, const WorldFrame& sceneFrame);
// BVH: one BVH joint per link (at the link's `from` joint), rest pose = the skeleton's link
// lengths along its rest directions, metres, +Y up (internal frame). Given the motion's
// character (its skeleton's joints), the ROOT turns with the pelvis' frame from forward
// kinematics of each frame's q; links inherit their parent's twist and show their own where
// sideways children define it (docs/motion-format.md). Throws InputError for a skeleton
// that is not one tree from the root.
std::string motionToBvh(const Motion& motion, const CharacterModel* character = nullptr);
// report.json; segment roots are written in the scene's frame.
std::string reportToJson(const PlanReport& report, const WorldFrame& sceneFrame = {});

}  // namespace clamber
