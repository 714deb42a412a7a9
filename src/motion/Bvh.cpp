// motion.bvh: the motion as a BVH animation (Biovision hierarchy), readable by Blender,
// three.js, MotionBuilder.
//
// Layout (docs/motion-format.md): the ROOT is the pelvis (joint 0) with 6 channels; every
// skeleton link is one BVH joint placed at the link's `from` joint with 3 rotation channels
// (Zrotation Xrotation Yrotation, so R = Rz * Rx * Ry); a link's children are the links that
// start at its `to` joint; leaf links end with an End Site. The rest pose lays each link
// along its restDirection. A frame's rotations, parent first:
// - the ROOT turns with the pelvis' body frame where the character's forward kinematics of
//   the frame's q gives one (the humanoid: yaw, pitch and roll), else not at all;
// - a link takes its parent's rotation and swings it by the shortest rotation onto its own
//   direction (so it inherits the twist of the pelvis and of the links above it); a link
//   whose children leave it sideways (a chest carrying clavicles, a shin carrying a foot)
//   then twists about its own axis until their rest directions best match where they go,
//   which is how the spine's twist shows;
// - a BVH joint's channels hold parent^-1 * world.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "geometry/Error.h"
#include "src/character/Character.h"
#include "src/character/SceneCharacter.h"
#include "src/motion/Motion.h"

namespace clamber {

namespace {

constexpr double kDegreesPerRadian = 57.29577951308232;

std::string number(double x) {
  if (!std::isfinite(x)) x = 0.0;
  if (std::fabs(x) < 5e-7) x = 0.0;  // no "-0.000000"
  // to_chars prints what printf's "%.6f" prints (C locale), without printf's cost (a third
  // of writing course2d's motion.bvh); printf stays for what does not fit.
  char buffer[48];
  const std::to_chars_result printed = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, 6);
  if (printed.ec == std::errc()) return std::string(buffer, printed.ptr);
  std::snprintf(buffer, sizeof buffer, "%.6f", x);
  return buffer;
}

std::string vectorText(const glm::dvec3& v) { return number(v.x) + " " + number(v.y) + " " + number(v.z); }

// BVH names are single tokens.
std::string bvhName(const std::string& name) {
  std::string out = name.empty() ? std::string("joint") : name;
  for (char& c : out)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '{' || c == '}') c = '_';
  return out;
}

// The rotation taking unit vector `from` to unit vector `to` about their common normal.
glm::dmat3 shortestRotation(const glm::dvec3& from, const glm::dvec3& to) {
  const glm::dvec3 axis = glm::cross(from, to);
  const double sine = glm::length(axis);
  const double cosine = glm::dot(from, to);
  if (sine < 1e-12) {
    if (cosine > 0.0) return glm::dmat3(1.0);
    // Opposite: a half turn about any axis perpendicular to `from`.
    glm::dvec3 helper = std::fabs(from.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 a = glm::normalize(glm::cross(from, helper));
    // 2 a a^T - I (glm is column-major: m[column][row]).
    glm::dmat3 m(0.0);
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m[c][r] = 2.0 * a[r] * a[c] - (r == c ? 1.0 : 0.0);
    return m;
  }
  // Rodrigues: R = I + K + K^2 (1 - cos) / sin^2, K the cross-product matrix of the axis.
  glm::dmat3 k(0.0);
  k[1][0] = -axis.z; k[2][0] = axis.y;
  k[0][1] = axis.z;  k[2][1] = -axis.x;
  k[0][2] = -axis.y; k[1][2] = axis.x;
  return glm::dmat3(1.0) + k + k * k * ((1.0 - cosine) / (sine * sine));
}

// The rotation by `angle` about unit `axis` (Rodrigues).
glm::dmat3 axisAngle(const glm::dvec3& axis, double angle) {
  glm::dmat3 k(0.0);
  k[1][0] = -axis.z; k[2][0] = axis.y;
  k[0][1] = axis.z;  k[2][1] = -axis.x;
  k[0][2] = -axis.y; k[1][2] = axis.x;
  return glm::dmat3(1.0) + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

// Pairs of where a rotation currently takes a direction and where it should go.
struct TwistCue {
  glm::dvec3 predicted, actual;
};

// The angle about unit `axis` that best turns the cues' predicted directions onto their
// actual ones, both seen in the plane normal to the axis (least squares); 0 without cues.
double bestTwist(const glm::dvec3& axis, const std::vector<TwistCue>& cues) {
  double sine = 0.0, cosine = 0.0;
  for (const TwistCue& cue : cues) {
    const glm::dvec3 p = cue.predicted - glm::dot(cue.predicted, axis) * axis;
    const glm::dvec3 a = cue.actual - glm::dot(cue.actual, axis) * axis;
    sine += glm::dot(axis, glm::cross(p, a));
    cosine += glm::dot(p, a);
  }
  return std::hypot(sine, cosine) > 1e-9 ? std::atan2(sine, cosine) : 0.0;
}

// Z, X, Y angles (radians) with R = Rz(z) * Rx(x) * Ry(y).
glm::dvec3 eulerZXY(const glm::dmat3& m) {
  auto at = [&](int row, int column) { return m[column][row]; };
  // R = [[cz cy - sz sx sy, -sz cx, cz sy + sz sx cy],
  //      [sz cy + cz sx sy,  cz cx, sz sy - cz sx cy],
  //      [-cx sy,            sx,    cx cy]]
  const double cx = std::hypot(at(0, 1), at(1, 1));
  const double x = std::atan2(at(2, 1), cx);  // better conditioned than asin near +-90 degrees
  double z, y;
  if (cx > 1e-9) {
    z = std::atan2(-at(0, 1), at(1, 1));
    y = std::atan2(-at(2, 0), at(2, 2));
  } else {  // gimbal lock: only z + y (or z - y) is determined; put it all in z
    z = std::atan2(at(1, 0), at(0, 0));
    y = 0.0;
  }
  return {z, x, y};
}

struct BvhTree {
  std::vector<int> parentLink;                // -1: child of the ROOT
  std::vector<std::vector<int>> childLinks;   // per link
  std::vector<int> rootChildren;
  std::vector<int> order;                     // links in hierarchy (channel) order
  // Per link, its children whose rest direction is at least 30 degrees off its own: they
  // show its twist (a child along the link's axis cannot).
  std::vector<std::vector<int>> sideChildren;
};

BvhTree buildTree(const Skeleton& skeleton) {
  BvhTree tree;
  const std::size_t count = skeleton.links.size();
  tree.parentLink.assign(count, -1);
  tree.childLinks.assign(count, {});
  for (std::size_t i = 0; i < count; ++i) {
    const SkeletonLink& link = skeleton.links[i];
    if (link.from == 0) {
      tree.rootChildren.push_back(int(i));
      continue;
    }
    int parent = -1;
    for (std::size_t p = 0; p < count; ++p)
      if (p != i && skeleton.links[p].to == link.from) parent = int(p);
    if (parent < 0)
      throw InputError("motion.bvh", "link " + link.name + " starts at joint " + std::to_string(link.from) +
                                         ", which no link reaches from the root");
    tree.parentLink[i] = parent;
    tree.childLinks[std::size_t(parent)].push_back(int(i));
  }
  // Depth-first order from the root; a cycle would leave links unvisited.
  std::vector<int> stack(tree.rootChildren.rbegin(), tree.rootChildren.rend());
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    tree.order.push_back(link);
    if (tree.order.size() > count) break;
    const std::vector<int>& children = tree.childLinks[std::size_t(link)];
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  if (tree.order.size() != count)
    throw InputError("motion.bvh", "the skeleton's links do not form one tree from the root joint");
  tree.sideChildren.assign(count, {});
  for (std::size_t i = 0; i < count; ++i)
    for (int child : tree.childLinks[i]) {
      const glm::dvec3 own = glm::normalize(skeleton.links[i].restDirection);
      const glm::dvec3 theirs = glm::normalize(skeleton.links[std::size_t(child)].restDirection);
      if (glm::length(glm::cross(own, theirs)) > 0.5) tree.sideChildren[i].push_back(child);
    }
  return tree;
}

void writeJoint(const Skeleton& skeleton, const BvhTree& tree, int link, const glm::dvec3& offset,
                int depth, std::string& out) {
  const std::string indent(std::size_t(depth) * 2, ' ');
  const SkeletonLink& l = skeleton.links[std::size_t(link)];
  out += indent + "JOINT " + bvhName(l.name) + "\n" + indent + "{\n";
  out += indent + "  OFFSET " + vectorText(offset) + "\n";
  out += indent + "  CHANNELS 3 Zrotation Xrotation Yrotation\n";
  const glm::dvec3 restVector = glm::normalize(l.restDirection) * l.length;
  const std::vector<int>& children = tree.childLinks[std::size_t(link)];
  if (children.empty()) {
    out += indent + "  End Site\n" + indent + "  {\n";
    out += indent + "    OFFSET " + vectorText(restVector) + "\n";
    out += indent + "  }\n";
  }
  for (int child : children) writeJoint(skeleton, tree, child, restVector, depth + 1, out);
  out += indent + "}\n";
}

// The pelvis' rotation from its rest frame (facing +x, up +y) at one frame, from the
// character's forward kinematics of q; identity when there is none to be had.
glm::dmat3 rootRotation(const CharacterModel* character, const MotionFrame& frame) {
  if (!character || int(frame.q.size()) != character->dof()) return glm::dmat3(1.0);
  Config q;
  q.size = character->dof();
  for (int j = 0; j < q.size; ++j) q[j] = frame.q[std::size_t(j)];
  Pose pose;
  character->forwardKinematics(q, pose);
  if (!(glm::length(pose.rootForward) > 0.5) || !(glm::length(pose.rootUp) > 0.5)) return glm::dmat3(1.0);
  const glm::dvec3 forward = glm::normalize(pose.rootForward);
  const glm::dvec3 up = glm::normalize(pose.rootUp - glm::dot(pose.rootUp, forward) * forward);
  return glm::dmat3(forward, up, glm::cross(forward, up));
}

}  // namespace

std::string motionToBvh(const Motion& motion, const CharacterModel* character) {
  // q describes this motion only when its skeleton is the character's.
  if (character && !sameJoints(character->skeleton(), motion.skeleton)) character = nullptr;
  const Skeleton& skeleton = motion.skeleton;
  if (skeleton.joints.empty()) throw InputError("motion.bvh", "the skeleton has no joints");
  for (const SkeletonLink& link : skeleton.links)
    if (link.from < 0 || link.to < 0 || link.from >= int(skeleton.joints.size()) ||
        link.to >= int(skeleton.joints.size()) || !(glm::length(link.restDirection) > 0.0))
      throw InputError("motion.bvh", "link " + link.name + " has bad joint indices or rest direction");
  const BvhTree tree = buildTree(skeleton);

  std::string out = "HIERARCHY\n";
  out += "ROOT " + bvhName(skeleton.joints[0].name) + "\n{\n";
  out += "  OFFSET 0.000000 0.000000 0.000000\n";
  out += "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  if (tree.rootChildren.empty()) out += "  End Site\n  {\n    OFFSET 0.000000 0.000000 0.000000\n  }\n";
  for (int child : tree.rootChildren) writeJoint(skeleton, tree, child, glm::dvec3(0.0), 1, out);
  out += "}\n";

  out += "MOTION\n";
  out += "Frames: " + std::to_string(motion.frames.size()) + "\n";
  char frameTime[48];
  std::snprintf(frameTime, sizeof frameTime, "%.8f", motion.fps > 0.0 ? 1.0 / motion.fps : 1.0 / 30.0);
  out += std::string("Frame Time: ") + frameTime + "\n";

  std::vector<glm::dmat3> world(skeleton.links.size(), glm::dmat3(1.0));
  // Each Euler angle may move by whole turns without changing the rotation: keep every
  // channel within half a turn of its previous value, so curves in an editor do not jump
  // from +179 to -179 degrees (a planar arm swinging through straight up).
  std::vector<glm::dvec3> previousAngles(skeleton.links.size(), glm::dvec3(0.0));
  glm::dvec3 previousRootAngles(0.0);
  std::vector<TwistCue> twistCues;
  std::string line;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<glm::dvec3>& joints = motion.frames[f].jointsWorld;
    if (joints.size() != skeleton.joints.size())
      throw InputError("motion.bvh", "frame " + std::to_string(f) + " has " + std::to_string(joints.size()) +
                                         " joints, the skeleton " + std::to_string(skeleton.joints.size()));
    const glm::dmat3 root = rootRotation(character, motion.frames[f]);
    glm::dvec3 rootAngles = eulerZXY(root) * kDegreesPerRadian;
    for (int k = 0; k < 3; ++k) rootAngles[k] += 360.0 * std::round((previousRootAngles[k] - rootAngles[k]) / 360.0);
    previousRootAngles = rootAngles;
    line = vectorText(joints[0]) + " " + vectorText(rootAngles);
    auto direction = [&](int link) {
      const SkeletonLink& l = skeleton.links[std::size_t(link)];
      return joints[std::size_t(l.to)] - joints[std::size_t(l.from)];
    };
    for (int link : tree.order) {
      const SkeletonLink& l = skeleton.links[std::size_t(link)];
      const glm::dvec3 rest = glm::normalize(l.restDirection);
      const glm::dvec3 axis = direction(link);
      const double length = glm::length(axis);
      const int parent = tree.parentLink[std::size_t(link)];
      const glm::dmat3 parentWorld = parent < 0 ? root : world[std::size_t(parent)];
      // A collapsed link keeps its parent's orientation (nothing to aim).
      glm::dmat3 linkWorld = parentWorld;
      if (length > 1e-12) {
        const glm::dvec3 along = axis / length;
        linkWorld = shortestRotation(glm::normalize(parentWorld * rest), along) * parentWorld;
        std::vector<TwistCue>& cues = twistCues;
        cues.clear();
        for (int child : tree.sideChildren[std::size_t(link)]) {
          const glm::dvec3 goes = direction(child);
          if (glm::length(goes) > 1e-12)
            cues.push_back({linkWorld * glm::normalize(skeleton.links[std::size_t(child)].restDirection),
                            glm::normalize(goes)});
        }
        linkWorld = axisAngle(along, bestTwist(along, cues)) * linkWorld;
      }
      world[std::size_t(link)] = linkWorld;
      const glm::dmat3 local = glm::transpose(parentWorld) * linkWorld;
      glm::dvec3 angles = eulerZXY(local) * kDegreesPerRadian;
      for (int k = 0; k < 3; ++k)
        angles[k] += 360.0 * std::round((previousAngles[std::size_t(link)][k] - angles[k]) / 360.0);
      previousAngles[std::size_t(link)] = angles;
      line += " " + vectorText(angles);
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace clamber
