#pragma once
// Reading a planned motion.json in tests: where a named joint sits in each frame's
// joints_world (the skeleton's joint order).

#include <cstddef>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace clamber::testing {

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
