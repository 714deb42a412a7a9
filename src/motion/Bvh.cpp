// motion.bvh: the motion as a BVH animation (Biovision hierarchy), readable by Blender,
// three.js, MotionBuilder.
//
// Layout (docs/motion-format.md): the ROOT is the pelvis (joint 0) with 6 channels; every
// skeleton link is one BVH joint placed at the link's `from` joint with 3 rotation channels
// (Zrotation Xrotation Yrotation, so R = Rz * Rx * Ry); a link's children are the links that
// start at its `to` joint; leaf links end with an End Site. The rest pose lays each link
// along its restDirection. A frame's rotations are found from joint positions alone: each
// link's world rotation is the shortest rotation taking its rest direction to its current
// direction, and a BVH joint's channels hold parent^-1 * world.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "geometry/Error.h"
#include "src/motion/Motion.h"

namespace clamber {

namespace {

constexpr double kDegreesPerRadian = 57.29577951308232;

std::string number(double x) {
  if (!std::isfinite(x)) x = 0.0;
  if (std::fabs(x) < 5e-7) x = 0.0;  // no "-0.000000"
  char buffer[48];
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

}  // namespace

std::string motionToBvh(const Motion& motion) {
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
  std::string line;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<glm::dvec3>& joints = motion.frames[f].jointsWorld;
    if (joints.size() != skeleton.joints.size())
      throw InputError("motion.bvh", "frame " + std::to_string(f) + " has " + std::to_string(joints.size()) +
                                         " joints, the skeleton " + std::to_string(skeleton.joints.size()));
    // The root carries the pelvis position and no rotation of its own.
    line = vectorText(joints[0]) + " 0.000000 0.000000 0.000000";
    for (int link : tree.order) {
      const SkeletonLink& l = skeleton.links[std::size_t(link)];
      const glm::dvec3 rest = glm::normalize(l.restDirection);
      const glm::dvec3 axis = joints[std::size_t(l.to)] - joints[std::size_t(l.from)];
      const double length = glm::length(axis);
      // A collapsed link keeps its parent's orientation (nothing to aim).
      const int parent = tree.parentLink[std::size_t(link)];
      const glm::dmat3 parentWorld = parent < 0 ? glm::dmat3(1.0) : world[std::size_t(parent)];
      world[std::size_t(link)] = length > 1e-12 ? shortestRotation(rest, axis / length) : parentWorld;
      const glm::dmat3 local = glm::transpose(parentWorld) * world[std::size_t(link)];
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
