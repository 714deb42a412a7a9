// `clamber field` end to end (CLAMBER_BINARY through popen): a good run checked against
// distances worked out by hand, and every kind of bad input: exit 2, one stderr line naming
// the file, no output file (nor a temporary) left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fields/VdbExport.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exitCode = -1;
  std::string out, err;
};

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class FieldCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("clamber_field_cli_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    // Two unit cubes, [0,1]^3 and [2,3] x [0,1] x [0,1]: a closed mesh with free space between.
    std::ofstream obj(folder_ / "cubes.obj");
    for (float x0 : {0.0f, 2.0f}) {
      for (int n = 0; n < 8; ++n)
        obj << "v " << ((n & 1) ? x0 + 1 : x0) << " " << ((n & 2) ? 1 : 0) << " " << ((n & 4) ? 1 : 0) << "\n";
    }
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (int base : {1, 9})
      for (const auto& q : quads)
        obj << "f " << base + q[0] << " " << base + q[1] << " " << base + q[2] << " " << base + q[3] << "\n";
    std::ofstream(folder_ / "garbage.obj") << "this is not a mesh\n\x01\x02\x03 v v f 1 2\n";
  }
  void TearDown() override { fs::remove_all(folder_); }

  Result run(const std::string& arguments) {
    const fs::path errPath = folder_ / "stderr.txt";
    const std::string command = std::string(CLAMBER_BINARY) + " field " + arguments + " 2>" + errPath.string();
    Result result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
    const int status = ::pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.err = readText(errPath);
    fs::remove(errPath);
    return result;
  }

  std::string mesh(const std::string& name) const { return (folder_ / name).string(); }
  std::string output() const { return (folder_ / "out.vdb").string(); }

  // Exit 2, a single line on stderr that names the file and says `problem`, no output.
  void expectBadInput(const std::string& arguments, const std::string& file, const std::string& problem) {
    SCOPED_TRACE(arguments);
    const Result result = run(arguments);
    EXPECT_EQ(result.exitCode, 2);
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_FALSE(result.err.empty());
    if (!result.err.empty()) {
      EXPECT_EQ(result.err.back(), '\n');
    }
    EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(problem), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(output()));
    for (const auto& entry : fs::directory_iterator(folder_))
      EXPECT_EQ(entry.path().filename().string().find(".out.vdb"), std::string::npos) << entry.path();
  }

  fs::path folder_;
};

// Goal (1.5, 0.5, 0.5) is cell (6,2,2), between the cubes (cells [0,4] and [8,12] in x).
TEST_F(FieldCli, WritesFieldWithHandCheckedDistances) {
  const Result result = run(mesh("cubes.obj") + " --voxel 0.25 --goal 1.5,0.5,0.5 -o " + output());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_TRUE(result.err.empty()) << result.err;
  EXPECT_NE(result.out.find("cells"), std::string::npos) << result.out;
  ASSERT_TRUE(fs::exists(output()));

  const FieldReadback field = readFieldVdb(output());
  EXPECT_EQ(field.goal, glm::dvec3(1.5, 0.5, 0.5));
  EXPECT_DOUBLE_EQ(field.voxelSize, 0.25);
  EXPECT_EQ(field.units, "m");
  EXPECT_TRUE(field.sameTransform);
  EXPECT_TRUE(field.sdfIsLevelSet);
  // The mesh's cells [0,12]x[0,4]x[0,4] padded by 2.5 m = 10 cells (kStandingRoomMetres).
  EXPECT_EQ(field.occupancy.box.min, glm::ivec3(-10, -10, -10));
  EXPECT_EQ(field.occupancy.box.max, glm::ivec3(22, 14, 14));
  EXPECT_EQ(field.distance.at({6, 2, 2}), 0.0f);
  EXPECT_EQ(field.distance.at({5, 2, 2}), 0.25f);
  EXPECT_EQ(field.distance.at({6, 2, 3}), 0.25f);
  // Cube walls and insides: occupied, never reached.
  for (const glm::ivec3 cell : {glm::ivec3(4, 2, 2), glm::ivec3(2, 2, 2), glm::ivec3(10, 2, 2), glm::ivec3(8, 0, 0)}) {
    EXPECT_EQ(field.occupancy.at(cell), 1);
    EXPECT_EQ(field.distance.at(cell), -1.0f);
  }
  // The grid corner: 8 + 4 + 4 steps by a path that avoids the cubes (down to j = -2,
  // then k to -2, then along i), and no path can be shorter than the Manhattan distance.
  EXPECT_EQ(field.distance.at({-2, -2, -2}), 16 * 0.25f);
  // Same far corner on the other side: 8 + 4 + 4 steps as well.
  EXPECT_EQ(field.distance.at({14, 6, 6}), 16 * 0.25f);

  if (fs::exists("/usr/bin/vdb_print")) {
    FILE* pipe = ::popen(("/usr/bin/vdb_print -l " + output() + " 2>&1").c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string listing;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) listing.append(buffer, n);
    EXPECT_EQ(::pclose(pipe), 0) << listing;
    for (const char* name : {"occupancy", "distance", "sdf"})
      EXPECT_NE(listing.find(name), std::string::npos) << name << " missing in:\n" << listing;
  }
}

TEST_F(FieldCli, QuietPrintsNothing) {
  const Result result = run(mesh("cubes.obj") + " --voxel 0.25 --goal 1.5,0.5,0.5 --quiet -o " + output());
  EXPECT_EQ(result.exitCode, 0) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_TRUE(fs::exists(output()));
}

TEST_F(FieldCli, MissingMesh) {
  expectBadInput(mesh("nope.obj") + " --voxel 0.25 --goal 1.5,0.5,0.5 -o " + output(), "nope.obj", "");
}

TEST_F(FieldCli, GarbageMesh) {
  expectBadInput(mesh("garbage.obj") + " --voxel 0.25 --goal 1.5,0.5,0.5 -o " + output(), "garbage.obj", "");
}

TEST_F(FieldCli, GoalOutsideBounds) {
  expectBadInput(mesh("cubes.obj") + " --voxel 0.25 --goal 9,0.5,0.5 -o " + output(), "cubes.obj",
                 "goal (9,0.5,0.5) is outside the grid (the mesh bounds and 2.5 m around them) "
                 "[(-2.5,-2.5,-2.5), (5.5,3.5,3.5)]");
}

// A goal standing on the mesh's top (above its bounds) is inside the padded grid, as for the planner.
TEST_F(FieldCli, GoalAboveTheMeshTop) {
  const Result result = run(mesh("cubes.obj") + " --voxel 0.25 --goal 1.5,2.0,0.5 -o " + output() + " --quiet");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_TRUE(fs::exists(output()));
}

TEST_F(FieldCli, GoalInsideWall) {
  expectBadInput(mesh("cubes.obj") + " --voxel 0.25 --goal 0.5,0.5,0.5 -o " + output(), "cubes.obj",
                 "goal (0.5,0.5,0.5) is inside a wall");
}

TEST_F(FieldCli, VoxelOverMemoryCap) {
  expectBadInput(mesh("cubes.obj") + " --voxel 0.0005 --goal 1.5,0.5,0.5 -o " + output(), "cubes.obj",
                 "more than the 4 GiB cap");
  expectBadInput(mesh("cubes.obj") + " --voxel 0.01 --memory-cap-gb 0.001 --goal 1.5,0.5,0.5 -o " + output(),
                 "cubes.obj", "GiB cap");
}

TEST_F(FieldCli, NonPositiveVoxel) {
  expectBadInput(mesh("cubes.obj") + " --voxel 0 --goal 1.5,0.5,0.5 -o " + output(), "cubes.obj", "voxel size");
  expectBadInput(mesh("cubes.obj") + " --voxel -0.25 --goal 1.5,0.5,0.5 -o " + output(), "cubes.obj", "voxel size");
}

TEST_F(FieldCli, MalformedGoal) {
  expectBadInput(mesh("cubes.obj") + " --voxel 0.25 --goal 1.5,0.5 -o " + output(), "cubes.obj", "--goal");
}

TEST_F(FieldCli, OutputFolderMissing) {
  const std::string missing = (folder_ / "no-such-folder" / "out.vdb").string();
  const Result result = run(mesh("cubes.obj") + " --voxel 0.25 --goal 1.5,0.5,0.5 -o " + missing);
  EXPECT_EQ(result.exitCode, 2);
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find("no-such-folder"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(missing));
}

}  // namespace
}  // namespace clamber
