#pragma once
// The skeleton a motion is expressed in (motion.json "skeleton"): joints as points with a
// parent, links between joints with length and collision radius, named effectors, and
// hinge-angle limits that `verify` can check from joint positions alone.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace clamber {

struct SkeletonJoint {
  std::string name;
  int parent = -1;  // -1 for the root (joint 0, the pelvis)
};

struct SkeletonLink {
  std::string name;
  int from = 0, to = 0;   // joint indices
  double length = 0.0;    // [m]
  double radius = 0.0;    // collision capsule radius [m]
  glm::dvec3 restDirection{0.0, -1.0, 0.0};  // unit direction from->to in the rest pose (BVH)
};

struct SkeletonEffector {
  std::string name;       // "l_foot", "r_foot", "l_hand", "r_hand"
  int joint = 0;
  int link = 0;           // the link that ends at this joint
};

// The signed angle from link `parentLink` to link `childLink` about `axis` (right-handed),
// minus `offset` and wrapped to (-pi, pi], in radians, must stay within [min, max].
// (A shoulder's offset is pi: its zero is the arm hanging along the torso.)
struct HingeLimit {
  std::string name;
  int parentLink = 0, childLink = 0;
  glm::dvec3 axis{0.0, 0.0, 1.0};
  double offset = 0.0;
  double min = 0.0, max = 0.0;
};

// The hinge angle of `limit` for these link directions (offset applied, wrapped).
double hingeAngle(const HingeLimit& limit, const glm::dvec3& parentDirection,
                  const glm::dvec3& childDirection);

struct Skeleton {
  std::vector<SkeletonJoint> joints;
  std::vector<SkeletonLink> links;
  std::vector<SkeletonEffector> effectors;  // index = effector id used in contacts
  std::vector<HingeLimit> limits;
  int effectorIndex(const std::string& name) const;  // -1 when absent
};

// Signed angle from a to b about axis (both projected on the plane normal to axis).
double signedAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& axis);

}  // namespace clamber

#include "geometry/Collision.h"

namespace clamber {

struct Contact;

// A link that ends at an effector in contact is trimmed by this many of its radii at that
// end for collision: the contacting end of a limb may touch its grasp surface (CONTRACT
// check 3) — for planar10 the last 0.20 m of the shin (the foot) and 0.16 m of the forearm
// (the hand). The planner and `verify` use the same rule.
constexpr double kContactTrimRadii = 4.0;

// One link's capsule between its joints' positions, trimmed at each end that holds a grasp
// by kContactTrimRadii radii (never past the midpoint: a capsule keeps its centre).
Capsule linkCapsule(const SkeletonLink& link, const glm::dvec3& from, const glm::dvec3& to, bool holdsAtFrom,
                    bool holdsAtTo);

// Tunnelling (CONTRACT check 3): whether a joint's straight path from `a` to `b` crosses the
// surface. A joint holding a grasp at both ends rests on the surface and never counts; holding
// at one end only, it touches the surface there, so `touch` metres at that end are left out.
// The planner and `verify` use the same rule.
bool jointPathCrosses(const CollisionWorld& world, glm::dvec3 a, glm::dvec3 b, bool heldAtA, bool heldAtB,
                      double touch);

// The collision capsules of one frame's links (skeleton order), contact trimming applied.
void frameCapsules(const Skeleton& skeleton, const std::vector<glm::dvec3>& jointsWorld,
                   const std::vector<Contact>& contacts, std::vector<Capsule>& out);

}  // namespace clamber
