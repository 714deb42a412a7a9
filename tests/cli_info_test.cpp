// `clamber info` as a user runs it: the built binary, exit codes, stdout, and exactly one
// line on stderr for bad input.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/RunClamber.h"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(CLAMBER_SOURCE_DIR) + "/tests/data/mesh/";

using Result = clamber::testing::CliResult;
using clamber::testing::runClamber;
using clamber::testing::shellQuote;
std::string slurp(const std::string& path) { return clamber::testing::slurpFile(path); }

std::string temporaryPath(const std::string& name) {
  return (fs::temp_directory_path() / ("clamber_cli_info_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string writeTemporary(const std::string& name, const std::string& contents) {
  const std::string path = temporaryPath(name);
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

void expectOneErrorLine(const Result& r, const std::string& file, const std::string& problem) {
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
}

TEST(CliInfo, ClosedBox) {
  const Result r = runClamber("info " + shellQuote(kData + "box_quads.obj"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("vertices:  8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangles: 12\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds:    (0, 0, 0) to (1, 2, 3) m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("surface:   closed\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems:  none\n"), std::string::npos) << r.out;
}

TEST(CliInfo, OpenSquareListsItsBoundary) {
  const Result r = runClamber("info " + shellQuote(kData + "open_square.off"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("triangles: 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("surface:   open\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  - 4 boundary edges"), std::string::npos) << r.out;
}

// A terrain whose two faces both wind downwards (normals -Y, open sky above): reported, and
// counted in --json.
TEST(CliInfo, DownWoundTerrainIsReported) {
  const std::string path = writeTemporary("down.obj", "v 0 0 0\nv 2 0 0\nv 2 0 2\nv 0 0 2\nf 1 2 3\nf 1 3 4\n");
  const Result r = runClamber("info " + shellQuote(path));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("  - 2 faces face down with open space above (wound the wrong way?): grasp extraction "
                       "orients them by free space"), std::string::npos) << r.out;
  const Result j = runClamber("info " + shellQuote(path) + " --json");
  ASSERT_EQ(j.exitCode, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(j.out)["down_facing_open_above"], 2);
  fs::remove(path);
}

TEST(CliInfo, JsonWithScaleAndUpAxis) {
  const Result r = runClamber("info " + shellQuote(kData + "box_quads.obj") + " --scale 2 --up z --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["triangles"], 12);
  EXPECT_EQ(report["vertices"], 8);
  EXPECT_EQ(report["closed"], true);
  EXPECT_EQ(report["boundary_edges"], 0);
  // File box [0,1]x[0,2]x[0,3], +Z up, x2: internal (x, z, -y) * 2.
  EXPECT_EQ(report["bounds"]["min"], nlohmann::json({0.0, 0.0, -4.0}));
  EXPECT_EQ(report["bounds"]["max"], nlohmann::json({2.0, 6.0, 0.0}));
  EXPECT_TRUE(report["problems"].empty());
}

TEST(CliInfo, DegenerateAndNonManifoldAreReportedButUsable) {
  const std::string path = writeTemporary(
      "fin.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 2 5\nf 1 2 6\n");
  const Result r = runClamber("info " + shellQuote(path));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("  - 1 degenerate triangle (zero area"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  - 1 non-manifold edge"), std::string::npos) << r.out;
  fs::remove(path);
}

TEST(CliInfo, BadInputGivesOneLineAndExitTwo) {
  const std::string missing = temporaryPath("missing.obj");
  expectOneErrorLine(runClamber("info " + shellQuote(missing)), missing, "file not found");

  const std::string badIndex = kData + "bad_index.obj";
  expectOneErrorLine(runClamber("info " + shellQuote(badIndex)), badIndex,
                     "line 5: face index 4 out of range (3 vertices)");

  const std::string nan = writeTemporary("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  expectOneErrorLine(runClamber("info " + shellQuote(nan)), nan, "vertex 2 has a non-finite coordinate");

  const std::string empty = writeTemporary("empty.stl", "");
  expectOneErrorLine(runClamber("info " + shellQuote(empty)), empty, "file is empty");

  std::string garbage(4000, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 2654435761u) >> 13);
  const std::string binary = writeTemporary("garbage.ply", garbage);
  expectOneErrorLine(runClamber("info " + shellQuote(binary)), binary, "not a PLY file");

  const std::string truncated = writeTemporary("cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000\n"
                                                          "property float x\nproperty float y\nproperty float z\n"
                                                          "end_header\n\x01\x02\x03");
  expectOneErrorLine(runClamber("info " + shellQuote(truncated)), truncated, "truncated");

  const std::string points = writeTemporary("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  expectOneErrorLine(runClamber("info " + shellQuote(points)), points, "no triangles");

  for (const std::string& path : {nan, empty, binary, truncated, points}) fs::remove(path);
}

TEST(CliInfo, BadOptionsExitTwo) {
  const std::string box = shellQuote(kData + "box_quads.obj");
  EXPECT_EQ(runClamber("info " + box + " --up x").exitCode, 2);
  const Result scale = runClamber("info " + box + " --scale -1");
  EXPECT_EQ(scale.exitCode, 2);
  EXPECT_NE(scale.err.find("scale"), std::string::npos) << scale.err;
  EXPECT_EQ(runClamber("info").exitCode, 2);  // MESH is required
}

TEST(CliInfo, Help) {
  const Result r = runClamber("info --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("--scale"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--up"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--json"), std::string::npos) << r.out;
}

}  // namespace
