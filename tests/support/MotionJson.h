#pragma once
// Reading a planned motion.json in tests: the file parsed, and where a named joint sits in
// each frame's joints_world (the skeleton's joint order).

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace clamber::testing {

// The JSON file at `path`, parsed (motion.json, report.json, scene.json); throws on bad JSON.
inline nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The index of joint `name` in motion["skeleton"]["joints"]; a test failure (and 0) when the
// skeleton has no such joint.
inline int jointIndex(const nlohmann::json& motion, const std::string& name) {
  const nlohmann::json& joints = motion["skeleton"]["joints"];
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i]["name"] == name) return int(i);
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

}  // namespace clamber::testing
