#pragma once
// A character model as the planner sees it (paper 3.2): a configuration vector q, forward
// kinematics to joint positions, the centre of mass, re-rooting at a grasping effector and
// per-limb inverse kinematics that reinstate further contacts.
//
// The planner core, the FSM, the heuristics and smoothing use only this interface and
// joint positions, so the same code plans a planar (2D) or a spatial (3D) character.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "src/character/Skeleton.h"

namespace clamber {

constexpr int kMaxDof = 48;
constexpr int kMaxJoints = 32;

// A configuration vector with fixed capacity: copied constantly, so it never allocates.
struct Config {
  std::array<double, kMaxDof> values{};
  int size = 0;
  double& operator[](int i) { return values[std::size_t(i)]; }
  double operator[](int i) const { return values[std::size_t(i)]; }
};

// Joint positions (skeleton order), internal frame.
struct Pose {
  std::array<glm::dvec3, kMaxJoints> joints{};
  int size = 0;
  // The root's body axes (unit, internal frame) for a spatial character; zero for a planar
  // one, whose root orientation the joints already show.
  glm::dvec3 rootUp{0.0}, rootForward{0.0};
  const glm::dvec3& operator[](int i) const { return joints[std::size_t(i)]; }
};

enum Effector : int { kLeftFoot = 0, kRightFoot = 1, kLeftHand = 2, kRightHand = 3, kEffectorCount = 4 };
inline bool isHand(int effector) { return effector >= kLeftHand; }

// A surface point a limb holds, with its outward normal (zero when unknown).
struct Hold {
  glm::dvec3 point{0.0};
  glm::dvec3 normal{0.0};
};

// Joint indices of the body landmarks the heuristics read.
struct Landmarks {
  int pelvis = 0, neck = 1, headTop = 2;
  std::array<int, 2> shoulders{}, elbows{}, hands{}, hips{}, knees{}, feet{};
};

// How the planner searches for this character (docs/planner.md): the paper's single-phase
// core over the whole posture, or a root guide path first and contacts placed along it.
enum class PlanningStrategy { WholeBody, GuideThenContacts };

class CharacterModel {
 public:
  virtual ~CharacterModel() = default;

  virtual const Skeleton& skeleton() const = 0;
  virtual const Landmarks& landmarks() const = 0;
  virtual int dof() const = 0;
  virtual PlanningStrategy planningStrategy() const { return PlanningStrategy::WholeBody; }
  virtual std::string coordinateName(int j) const = 0;
  // Bounds of coordinate j (root translation unbounded).
  virtual double lower(int j) const = 0;
  virtual double upper(int j) const = 0;
  // The largest change of coordinate j in one step such that no point of the body moves
  // more than the character's step length (paper 3.3, the random walk's delta q_j).
  virtual double stepBound(int j) const = 0;
  // Coordinates that translate the root: overwritten by re-rooting when in contact.
  virtual bool isRootTranslation(int j) const = 0;

  virtual void forwardKinematics(const Config& q, Pose& pose) const = 0;
  // Only the joints posture sampling needs before it places the body: pose[0] and every
  // limbRootJoint, bit for bit as forwardKinematics gives them; the other joints are left
  // unspecified. By default the full forwardKinematics.
  virtual void limbRoots(const Config& q, Pose& pose) const { forwardKinematics(q, pose); }
  virtual glm::dvec3 centreOfMass(const Pose& pose) const = 0;

  // Re-rooting (paper 3.2): translates the root so that `effector` lies exactly at `target`.
  virtual void anchorAt(Config& q, int effector, const glm::dvec3& target) const = 0;
  // Inverse kinematics for one limb (analytic two-link): sets the limb's coordinates so
  // `effector` reaches `target` with the body fixed. False when out of reach or beyond a
  // joint limit (q unchanged then).
  virtual bool reach(Config& q, int effector, const glm::dvec3& target) const = 0;
  // The same for a hold on a surface: a spatial character also orients the effector to the
  // hold (a foot flat on it, a hand's forearm on its free side) and, given `world`, picks a
  // collision-free elbow/knee. By default the hold's normal and the world are not needed.
  virtual bool reachHold(Config& q, int effector, const Hold& hold, const CollisionWorld* world) const {
    (void)world;
    return reach(q, effector, hold.point);
  }
  // The same, choosing among the valid elbow/knee positions the one nearest to `near`'s
  // (a limb moving through the air keeps its swivel continuous). By default reachHold.
  virtual bool reachHoldNear(Config& q, int effector, const Hold& hold, const CollisionWorld* world,
                             const Config& near) const {
    (void)near;
    return reachHold(q, effector, hold, world);
  }
  // Re-rooting at a hold: by default anchorAt; a spatial character also lays a foot flat.
  virtual void anchorAtHold(Config& q, int effector, const Hold& hold) const { anchorAt(q, effector, hold.point); }
  // The coordinates of q that move only this limb (limb-by-limb smoothing, paper 3.5).
  virtual std::vector<int> limbCoordinates(int effector) const = 0;
  // Joint where the limb attaches to the body (hip or shoulder) and the limb's full length.
  virtual int limbRootJoint(int effector) const = 0;
  virtual double limbLength(int effector) const = 0;

  // A relaxed standing configuration with the pelvis at `root`, facing `forward` (its
  // horizontal part; a zero vector keeps the character's default facing).
  virtual Config standingPose(const glm::dvec3& root, const glm::dvec3& forward) const = 0;
  // q with its joint angles set to a typical posture of a locomotion mode (0 walk, 1 crawl,
  // 2 climb, 3 swing), root unchanged: where the planner starts looking for the posture of a
  // new mode (docs/planner.md).
  virtual Config modePosture(int mode, const Config& q) const = 0;
  // Clamps every bounded coordinate into its range. Virtual so that a character can do it
  // without a virtual call per coordinate (both run on every sampled posture).
  virtual void clamp(Config& q) const;
  virtual bool withinLimits(const Config& q) const;
};

// The character a scene names ("planar10" in its plane, "humanoid"); throws InputError.
std::unique_ptr<CharacterModel> makeCharacter(const std::string& name, const struct PlaneFrame* plane);

}  // namespace clamber
