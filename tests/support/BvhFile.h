#pragma once
// A BVH file read back for tests (motion_test, bvh3d_test): the hierarchy with offsets and
// channels, the frames' values, and forward kinematics of the file itself, written apart
// from src/motion/Bvh.cpp so that a test compares two independent readings.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace clamber::testing {

using glm::dvec3;

// A BVH file read back: nodes in file order with their channels, and the frame values.
struct BvhNode {
  std::string name;
  int parent = -1;
  dvec3 offset{0.0};
  std::vector<std::string> channels;
  bool hasEndSite = false;
  dvec3 endOffset{0.0};
};
struct BvhFile {
  std::vector<BvhNode> nodes;
  std::size_t frameCount = 0;
  double frameTime = 0.0;
  std::vector<std::vector<double>> frames;
};

inline BvhFile parseBvh(const std::string& text) {
  std::istringstream in(text);
  BvhFile file;
  std::string token;
  in >> token;
  EXPECT_EQ(token, "HIERARCHY");
  std::vector<int> stack;  // open nodes; -2 marks an End Site block
  while (in >> token) {
    if (token == "ROOT" || token == "JOINT") {
      BvhNode node;
      in >> node.name;
      node.parent = stack.empty() ? -1 : stack.back();
      file.nodes.push_back(node);
      in >> token;
      EXPECT_EQ(token, "{");
      stack.push_back(int(file.nodes.size()) - 1);
    } else if (token == "End") {
      in >> token;
      EXPECT_EQ(token, "Site");
      in >> token;
      EXPECT_EQ(token, "{");
      file.nodes[std::size_t(stack.back())].hasEndSite = true;
      stack.push_back(-2);
    } else if (token == "OFFSET") {
      dvec3 offset;
      in >> offset.x >> offset.y >> offset.z;
      if (stack.back() == -2) file.nodes[std::size_t(stack[stack.size() - 2])].endOffset = offset;
      else file.nodes[std::size_t(stack.back())].offset = offset;
    } else if (token == "CHANNELS") {
      int count = 0;
      in >> count;
      for (int i = 0; i < count; ++i) {
        in >> token;
        file.nodes[std::size_t(stack.back())].channels.push_back(token);
      }
    } else if (token == "}") {
      stack.pop_back();
    } else if (token == "MOTION") {
      EXPECT_TRUE(stack.empty());
      break;
    } else {
      ADD_FAILURE() << "unexpected token " << token;
      break;
    }
  }
  in >> token;
  EXPECT_EQ(token, "Frames:");
  in >> file.frameCount;
  in >> token;
  EXPECT_EQ(token, "Frame");
  in >> token;
  EXPECT_EQ(token, "Time:");
  in >> file.frameTime;
  std::size_t channelCount = 0;
  for (const BvhNode& node : file.nodes) channelCount += node.channels.size();
  for (std::size_t f = 0; f < file.frameCount; ++f) {
    std::vector<double> values(channelCount);
    for (double& v : values) in >> v;
    EXPECT_TRUE(bool(in)) << "frame " << f << " is short";
    file.frames.push_back(values);
  }
  in >> token;
  EXPECT_TRUE(in.eof()) << "trailing data";
  return file;
}

inline glm::dmat3 axisRotation(char axis, double degreesAngle) {
  const double a = degreesAngle * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  glm::dmat3 m(1.0);  // column-major: m[column][row]
  const int i = axis == 'X' ? 1 : axis == 'Y' ? 2 : 0;  // the two axes turned, i and j
  const int j = axis == 'X' ? 2 : axis == 'Y' ? 0 : 1;
  m[i][i] = c;
  m[j][i] = -s;
  m[i][j] = s;
  m[j][j] = c;
  return m;
}

// Forward kinematics of the file: per node its world position and end-site position.
// `worlds`, when given, gets each node's world rotation.
inline void bvhPositions(const BvhFile& file, std::size_t frame, std::vector<dvec3>& positions, std::vector<dvec3>& ends,
                         std::vector<glm::dmat3>* worlds = nullptr) {
  positions.assign(file.nodes.size(), dvec3(0.0));
  ends.assign(file.nodes.size(), dvec3(0.0));
  std::vector<glm::dmat3> world(file.nodes.size(), glm::dmat3(1.0));
  std::size_t c = 0;
  const std::vector<double>& values = file.frames[frame];
  for (std::size_t n = 0; n < file.nodes.size(); ++n) {
    const BvhNode& node = file.nodes[n];
    const glm::dmat3 parentWorld = node.parent < 0 ? glm::dmat3(1.0) : world[std::size_t(node.parent)];
    const dvec3 parentPosition = node.parent < 0 ? dvec3(0.0) : positions[std::size_t(node.parent)];
    dvec3 translation(0.0);
    glm::dmat3 local(1.0);
    for (const std::string& channel : node.channels) {
      const double v = values[c++];
      if (channel == "Xposition") translation.x = v;
      else if (channel == "Yposition") translation.y = v;
      else if (channel == "Zposition") translation.z = v;
      else local = local * axisRotation(channel[0], v);  // channel order: R = R1 * R2 * R3
    }
    positions[n] = parentPosition + parentWorld * (node.offset + translation);
    world[n] = parentWorld * local;
    if (node.hasEndSite) ends[n] = positions[n] + world[n] * node.endOffset;
  }
  if (worlds) *worlds = world;
}

// three.js's BVHLoader (what a web viewer would use), from the three package tools/setup
// installs in viewer/node_modules (or CLAMBER_THREE_DIR, holding node_modules/three).
inline std::string findThree() {
  std::vector<std::string> candidates;
  if (const char* dir = std::getenv("CLAMBER_THREE_DIR")) candidates.push_back(dir);
  candidates.push_back(std::string(CLAMBER_SOURCE_DIR) + "/viewer");
  for (const std::string& dir : candidates)
    if (std::filesystem::exists(dir + "/node_modules/three/examples/jsm/loaders/BVHLoader.js")) return dir;
  return "";
}

}  // namespace clamber::testing
