#pragma once
// Errors that the command line turns into one line on stderr and an exit code.
//
// InputError: the input is unusable (exit 2). Its message names the file, and where
// possible the line or element, and what is wrong: "course.obj: line 12: face index 9 out of range".
// PlanningFailure: the input is fine but no motion was found (exit 1).

#include <stdexcept>
#include <string>

namespace clamber {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "FILE: REASON"
  InputError(const std::string& file, const std::string& reason)
      : std::runtime_error(file.empty() ? reason : file + ": " + reason) {}
};

class PlanningFailure : public std::runtime_error {
 public:
  explicit PlanningFailure(const std::string& reason) : std::runtime_error(reason) {}
};

}  // namespace clamber
