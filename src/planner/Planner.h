#pragma once
// The planner (paper 3): a Randomized Path Planner core (3.1-3.3) that arbitrates between
// three motion sources — gradient descent on the potential, the locomotion FSM's regrasps
// (3.4) and Brownian random walks — backtracks out of deep local minima, corrects posture
// at every grasp change, then smooths (3.5) and resamples the result into a Motion.
//
// It knows a character model, contact kinematics, a validity check (collision) and a
// potential; not OpenVDB, Embree or file formats. One seeded random stream: the same
// seed and inputs give the same motion.

#include <chrono>
#include <functional>
#include <string>

#include "src/character/Character.h"
#include "src/scene/Environment.h"
#include "src/locomotion/Locomotion.h"
#include "src/motion/Motion.h"
#include "src/planner/Smoothing.h"

namespace clamber {

// The two-phase walker (GuidePlanner.h): guide path, then footsteps.
struct GuideParams {
  double lattice = 0.1;          // guide lattice spacing [m] (0.02, 0.5]
  double torsoRadius = 0.30;     // standing torso + swinging arms, as one capsule [m] (the hands
                                 // reach 0.24 m to the side of the pelvis, the forearm 4 cm more)
  double legRadius = 0.14;       // both legs, as one capsule from the pelvis down [m]
  double maxStepRise = 0.22;     // largest rise or drop of the ground between lattice cells [m]
  double maxHighStep = 0.42;     // largest riser taken as a high step (a game level's 0.4 m) [m]
  double maxGap = 0.6;           // widest stretch without ground that a step crosses [m]
  double walkPelvisHeight = 0.88;// pelvis above the (smoothed) ground while walking [m]
  double stepLength = 0.34;      // mean distance between consecutive footholds along the way [m]
  double stepLengthJitter = 0.04;// seeded variation of each step [m]
  double stepWidth = 0.10;       // foothold offset from the guide, each side [m]
  double swingClearance = 0.06;  // lowest bump of a swing arc above the straight line [m]
};

// Every tunable, with its unit, range and default (docs/planner.md explains each).
struct PlannerParams {
  // Gradient descent (3.2)
  int descentSamples = 16;            // random delta-q tried per step [1, 1000]
  int descentStepsPerRound = 150;     // steps before the FSM is consulted [1, 1e6]
  int descentPatience = 4;            // failed steps in a row that make a local minimum [1, 100]
  double descentMinDecrease = 2e-4;   // smallest accepted decrease of P [m, > 0]
  double descentDiscomfortCap = 1.8;  // descent may worsen a walking posture up to this discomfort [>= 1]
  double descentDiscomfortCapOnHolds = 2.5;  // the same crawling, climbing, swinging [>= 1]
  // Random walks and backtracking (3.3)
  int randomWalkSteps = 30;           // Brownian steps per walk [1, 1e4]
  int randomWalkRetries = 30;         // tries per step before giving the step up [1, 1e3]
  int stallRoundsBeforeBacktrack = 30;// rounds without progress before backtracking [1, 1e4]
  double progressEpsilon = 0.03;      // a round must lower the best P by this [m, >= 0]
  int backtracksBeforeWidening = 4;   // fruitless backtracks before reaching one mode further back [1, 1e3]
  int restartAfterBacktracks = 12;    // backtracks before the search starts afresh on a new random
                                      // stream; each restart doubles it [1, 1e6]
  // Posture correction (3.4)
  int postureSamples = 12;            // delta-q tried per correction step [1, 1000]
  int postureSteps = 60;              // correction steps at most [0, 1e4]
  double postureAcceptable = 4.0;     // discomfort allowed after a grasp change [>= 1]
  double transitionAcceptable = 12.0; // the same for the first posture of a new mode [>= 1]
  double posturePotentialSlack = 0.15;// correction may raise P by this much [m, >= 0]
  // Regrasp moves (FSM actions)
  int movesPerRound = 10;             // candidate moves tried per round [1, 100]
  int prepareSteps = 40;              // weight shift / reach adjustment steps [0, 1e4]
  int transitionPrepareSteps = 150;   // the same before a change of mode [0, 1e4]
  double regraspPotentialSlack = 0.3;     // P may rise this much around a regrasp within a mode [m, >= 0]
  double transitionPotentialSlack = 1.0;  // P may rise this much while changing mode (kneeling) [m]
  int postureSynthesisSamples = 600;  // postures tried around a mode's template [1, 1e4]
  int connectViaSamples = 40;         // via postures tried when a posture change is blocked [0, 1e4]
  int connectTreeIterations = 400;    // then RRT-Connect iterations at most [0, 1e5]
  double transferStep = 0.035;        // largest effector move per posture while regrasping [m]
  // Output
  double fps = 30.0;                  // frames per second [1, 240]
  double playbackSpeed = 0.9;         // speed of the fastest joint in playback [m/s]
  SmoothingParams smoothing;
  GuideParams guide;      // characters planned in two phases (CharacterModel::planningStrategy)
  LocomotionParams locomotion;
};

struct PlanResult {
  Motion motion;  // when unsolved: the search's last attempt, unsmoothed (for diagnosis)
  PlanReport report;
};

// Progress lines for long runs ("search: 4.1 s, best distance 3.2 m, 120 grasp changes").
using ProgressSink = std::function<void(const std::string&)>;

// Plans from scene.startRoot to scene.goalRoot. `searchEnd` bounds the search; smoothing
// and resampling stop by `finishEnd`. Throws InputError when the start is in collision or
// unsupported, PlanningFailure when no wavefront joins start and goal; returns
// report.solved = false (with failureReason) when no path was found in time.
PlanResult planMotion(const Environment& environment, const CharacterModel& character,
                      const PlannerParams& params, unsigned long long seed,
                      std::chrono::steady_clock::time_point searchEnd,
                      std::chrono::steady_clock::time_point finishEnd, const ProgressSink& progress);

}  // namespace clamber
