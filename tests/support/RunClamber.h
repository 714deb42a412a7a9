#pragma once
// Runs the built `clamber` binary (CLAMBER_BINARY) as a user would: exit code, stdout, stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace clamber::testing {

struct CliResult {
  int exitCode = -1;  // -1: killed by a signal
  std::string out, err;
};

inline std::string slurpFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string shellQuote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// A fresh folder under the temporary directory, unique to this process and `name`.
inline std::filesystem::path scratchFolder(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("clamber_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

inline CliResult runClamber(const std::string& arguments) {
  const auto folder = scratchFolder("cli_output");
  const std::string outPath = (folder / "stdout").string(), errPath = (folder / "stderr").string();
  const std::string command = shellQuote(CLAMBER_BINARY) + " " + arguments + " >" + shellQuote(outPath) + " 2>" +
                              shellQuote(errPath) + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurpFile(outPath);
  result.err = slurpFile(errPath);
  std::filesystem::remove_all(folder);
  return result;
}

}  // namespace clamber::testing
