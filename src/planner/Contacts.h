#pragma once
// Internal to the planner: contact sets, and the constrained body that holds them.
//
// A contact set says which grasp each effector holds. ContactKinematics turns any
// configuration into one that honours its contacts (paper 3.2): it re-roots at the oldest
// contact (the anchor) and reinstates the others with per-limb IK. It also answers the
// validity (collision) and the potential and discomfort of a posture.

#include <array>
#include <limits>
#include <vector>

#include "geometry/Collision.h"
#include "src/character/Character.h"
#include "src/scene/Environment.h"
#include "src/locomotion/Heuristics.h"
#include "src/motion/Motion.h"

namespace clamber {

struct Contacts {
  std::array<int, kEffectorCount> grasp{-1, -1, -1, -1};  // grasp id per effector, -1 free
  std::array<long, kEffectorCount> since{};               // acquisition order (anchor = oldest)

  bool holds(int effector) const { return grasp[std::size_t(effector)] >= 0; }
  int count() const;
  int handCount() const;
  int footCount() const;
  int anchor() const;  // effector holding the oldest contact, -1 when none
  bool holdsGrasp(int g) const {  // some effector holds grasp g
    return grasp[0] == g || grasp[1] == g || grasp[2] == g || grasp[3] == g;
  }
  bool operator==(const Contacts& o) const { return grasp == o.grasp; }
  bool operator!=(const Contacts& o) const { return !(*this == o); }
  std::vector<Contact> list() const;  // for Motion frames
};

class ContactKinematics {
 public:
  ContactKinematics(const CharacterModel& character, const Environment& environment);

  const CharacterModel& character() const { return character_; }
  const Environment& environment() const { return environment_; }
  const GraspPoint& grasp(int id) const { return environment_.grasps[std::size_t(id)]; }

  // Re-roots and solves IK so q honours c; fills pose. False when a contact is out of
  // reach or a joint limit would break.
  bool satisfy(Config& q, const Contacts& c, Pose& pose) const;
  // No link penetrates the world (contacting ends trimmed, CONTRACT check 3).
  // With a margin > 0 the links count as that much thicker: postures that the planner moves
  // to keep some room (a body hugging a wall could not move from there without touching it).
  bool collisionFree(const Pose& pose, const Contacts& c, double margin = 0.0) const;
  // Only the links of one limb (cheap check while that limb moves alone).
  bool limbCollisionFree(const Pose& pose, const Contacts& c, int effector) const;
  // Smallest clearance of the limb's links [m] (negative: penetration), capped at `cap`.
  double limbClearance(const Pose& pose, const Contacts& c, int effector, double cap) const;
  // No joint's path between two poses crosses the surface (tunnelling). An effector that
  // holds in both poses rests on its grasp; one holding in just one of them touches the
  // surface at that end, so 1 cm at that end is left out (as `verify` does).
  bool pathClear(const Pose& from, const Contacts& fromContacts, const Pose& to, const Contacts& toContacts) const;

  // The potential P(q) (paper 3.2): wavefront distance at the centre of mass, plus a
  // small pull of the pelvis to the goal root so the final approach converges.
  double potential(const Pose& pose) const;
  // The same measure for one point: wavefront distance plus the goal pull.
  double pointPotential(const glm::dvec3& p) const;
  // Horizontal unit direction in which the potential falls fastest at p (central
  // differences 0.25 m apart, wider than a wavefront cell); zero where it is flat or unknown.
  glm::dvec3 travelDirection(const glm::dvec3& p) const;
  // A crawler going feet first (both hands held behind the pelvis along the way, a held foot
  // ahead of it): marks that foot's leg seated in `in` (Heuristics.h, kneesDown). With one hand
  // or none held (the crab's entry) only both feet ahead, on holds steeper than the grasps'
  // slope limit and nearer the goal than the held hand.
  void markSeatedLegs(const Pose& pose, const Contacts& c, PostureInput& in) const;
  // The mode's discomfort (Heuristics.h). Every factor is at least 1, so once the product
  // of the cheap ones exceeds `ceiling` that partial product (a lower bound, above the
  // ceiling too) is returned without the dear ones (the torso's clearance query): a caller
  // that rejects values above `ceiling` gets the same verdict.
  double discomfort(Mode mode, const Pose& pose, const Contacts& c,
                    double ceiling = std::numeric_limits<double>::infinity()) const;
  glm::dvec3 effectorPosition(const Pose& pose, int effector) const;
  // Mean position of the grasps c holds (the origin when it holds none).
  glm::dvec3 meanHold(const Contacts& c) const;
  glm::dvec3 up() const { return glm::dvec3(0.0, 1.0, 0.0); }

 private:
  const CharacterModel& character_;
  const Environment& environment_;
  std::vector<int> effectorJoint_, effectorLink_;
  std::vector<std::array<int, 2>> limbLinks_;  // per effector: its two links
  int torsoLink_ = 0;
};

}  // namespace clamber
