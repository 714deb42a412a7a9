#pragma once
// Stepping off a rim too high to step down and low enough to drop from on the feet
// (docs/locomotion.md, "Rims in 3D: a rule over heights"; issues 9 and 11): the ground ahead
// ends at an edge 0.42-1.0 m above the ground beyond it. As a person does it:
//   1. a walk on the top to 0.6 m in from the edge, and steps (DownClimb.h's stepRound) into
//      a stand at the edge facing over it, the toes near the edge;
//   2. the lead foot (the seed picks it) up off the top and out over the edge, the body
//      leaning on over the rear foot;
//   3. the fall (Fall3d.h): the rear foot leaves the rim, lifted over its edge; the body falls
//      from rest at g, frame k at g (k/fps)^2 / 2 below the stand, moving out at a constant
//      speed to land on both feet 0.35 m out from the face, the knees absorbing the landing;
//   4. up from the crouch, steps towards the way on, and the walk on to the goal.
// The feet fall the rim's height (at most `maxDepth`, 1 m); a fall longer than the scene's
// frame rate can show within verify's 0.10 m a frame is shown at a multiple of it
// (FreeFall.h's fallRate: 60 fps for rims over about 0.5 m), and the route's whole motion is
// then at that rate (RoutePlanner.h). Modes follow from contacts: walk, free, walk.
//
// Units: metres. Nothing here throws: a part that finds nothing gives report.solved = false
// with `why` and the part's reason.

#include <chrono>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "src/planner/Planner.h"

namespace clamber {

struct StepOffParams {
  double minDepth = 0.42;  // shallower: the walker's high step (GuideParams::maxHighStep) [m]
  double maxDepth = 1.0;   // deeper: the feet would fall more than 1 m (a lower-down) [m]
  double entryIn = 0.6;    // the walk on the top ends this far in from the edge [m] > 0
  double standIn = 0.2;    // the stand at the edge: the pelvis this far in (the toes at the edge) [m] > 0
  double landOut = 0.35;   // the landing: the pelvis this far out from the face [m] > 0
};

// A rim to step off: where the way crosses the edge, over it, the grounds above and below.
struct FoundStepOff {
  glm::dvec3 edge{0.0};     // the edge's point on the way, at the top's height
  glm::dvec3 outward{0.0};  // horizontal, unit: over the edge
  double topGround = 0.0, landingGround = 0.0;
  double along = 0.0;       // the edge's distance ahead of where it was looked for from [m]
};

// The first rim on the straight way from `from` (a standing pelvis) towards `to`: the ground
// sampled every 2.5 cm along it, walkable (no rise or drop of more than 0.22 m between samples)
// up to an edge where it falls by minDepth to maxDepth onto ground that is level (within 5 cm)
// for the 0.7 m beyond the edge. None when the first drop along the way is not such a rim.
std::vector<FoundStepOff> findStepOffsAhead(const Environment& environment, const glm::dvec3& from,
                                            const glm::dvec3& to, const StepOffParams& stepOff = {});

// How far the pelvis falls stepping off `found`: the rim's height (the stand and the landing
// both at the walking pelvis height) [m]. The route's frame rate is chosen by it.
double stepOffFall(const FoundStepOff& found);

// Where a step-off starts standing on the top (a route's walk there ends within 0.1 m), and
// where the walk on starts below: at the walking pelvis height.
glm::dvec3 stepOffEntry(const FoundStepOff& found, const PlannerParams& params, const StepOffParams& stepOff = {});
glm::dvec3 stepOffLanding(const FoundStepOff& found, const PlannerParams& params, const StepOffParams& stepOff = {});

// One leg off `found` (steps 1-4 above) from `arrived`'s last frame when given (a route's
// motion so far, standing at stepOffEntry; its grasps start the leg's), else from the scene's
// start, to the scene's goal; its frames at params.fps, which must show the fall (fallRate).
PlanResult planStepOffLeg(const Environment& environment, const CharacterModel& character,
                          const PlannerParams& params, const FoundStepOff& found, const Motion* arrived,
                          unsigned long long seed, std::chrono::steady_clock::time_point searchEnd,
                          std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress,
                          const std::string& why, const StepOffParams& stepOff = {});

}  // namespace clamber
