// Regression tests for the reliability findings (issue 8, docs/reliability.md): each hostile
// input found by fuzzing gets exit 2 and one line naming the file and the limit, quickly;
// numbers from outside are range-checked; a failed write leaves no output behind.
#include <sys/mount.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cerrno>
#include <cstring>
#include <vector>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/RunClamber.h"

namespace {

namespace fs = std::filesystem;
using clamber::testing::CliResult;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using clamber::testing::slurpFile;

const std::string kSource = CLAMBER_SOURCE_DIR;
const std::string kFindings = kSource + "/tests/data/fuzz/";
const std::string kHill = kSource + "/meshes/hill2d/scene.json";

void expectOneLine(const CliResult& r, int exitCode, const std::string& mentions) {
  EXPECT_EQ(r.exitCode, exitCode) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
}

// Runs clamber and requires it to finish within `seconds` (the findings hung or took 14-300 s).
CliResult runQuickly(const std::string& arguments, double seconds) {
  const auto start = std::chrono::steady_clock::now();
  CliResult r = runClamber(arguments);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(took, seconds) << arguments;
  return r;
}

std::string writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// The hill2d scene with one element replaced (a JSON pointer), written beside the mesh so its
// relative mesh path still resolves.
std::string hillSceneWith(const std::string& pointer, const nlohmann::json& value, const std::string& name) {
  nlohmann::json scene = nlohmann::json::parse(slurpFile(kHill));
  scene[nlohmann::json::json_pointer(pointer)] = value;
  const fs::path folder = scratchFolder("scene_" + name);
  fs::copy_file(kSource + "/meshes/hill2d/hill.obj", folder / "hill.obj");
  return writeText(folder / "scene.json", scene.dump());
}

// ---- Mesh readers: hangs, floods and quadratic cases ------------------------------------

TEST(ReliabilityMesh, FourDimensionalOffIsRefusedAtOnce) {
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "4off.off"), 5), 2, "4OFF");
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "noff.off"), 5), 2, "nOFF");
}

// Fuzz findings that spun OpenMesh's readers (or, for the OFF counts line, misread it): each
// reproducer is refused with one line naming what our scan found.
TEST(ReliabilityMesh, HeaderAndFaceLinesOpenMeshWouldMisreadAreRefused) {
  const std::pair<const char*, const char*> findings[] = {
      {"hang-element-keyword.ply", "line 3: unknown line in the PLY header (starts 'element.8')"},
      {"hang-off-face-colour.off", "line 203: face 48 has '28' after its 3 corners"},
      {"hang-ply-words-after-format.ply", "line 2: 'element' after the format line's words in the PLY header"},
      {"hang-off-counts-line-extra.off",
       "line 2: '80' after the counts: the counts line holds vertices, faces and edges only"},
      {"hang-off-text-after-faces.off", "line 9: text after the last of 1 faces"},
      {"hang-off-header-prefix.off", "is not an OFF header ([ST][C][N]OFF)"},
      {"hang-off-counts-on-header.off",
       "line 1: '0' after the OFF header: the vertex and face counts must be on a line of their own"},
  };
  for (const auto& [file, message] : findings)
    expectOneLine(runQuickly("info " + shellQuote(kFindings + file), 5), 2, message);
}

TEST(ReliabilityMesh, PlyElementWithoutPropertiesAndHugeCount) {
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "junk-element.ply"), 5), 2, "kPlyElementRows");
  const fs::path folder = scratchFolder("ply_rows");
  const std::string empty = writeText(folder / "empty.ply", "ply\nformat ascii 1.0\nelement junk 5\nend_header\n");
  expectOneLine(runQuickly("info " + shellQuote(empty), 5), 2, "no properties");
}

TEST(ReliabilityMesh, PlyFormatLineWithoutVersion) {
  const fs::path folder = scratchFolder("ply_format");
  const std::string ply = writeText(folder / "noversion.ply",
                                    "ply\nformat ascii\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  expectOneLine(runQuickly("info " + shellQuote(ply), 5), 2, "format TYPE 1.0");
}

TEST(ReliabilityMesh, VerticalTabInHeaderIsRefused) {
  // Found by fuzz_off and fuzz_ply_ascii: a \v read as a separator by one parser and not by
  // the other made the readers spin past the 5 s fuzz timeout.
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "vtab-header.off"), 5), 2, "binary data in a text OFF");
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "vtab-header.ply"), 5), 2, "binary data in a text PLY");
}

TEST(ReliabilityMesh, ObjMtllibIsNeverFollowed) {
  // mtllib /dev/zero read forever; now the line is ignored and the triangle loads.
  const CliResult r = runQuickly("info " + shellQuote(kFindings + "mtllib-devzero.obj"), 5);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("triangles: 1"), std::string::npos) << r.out;
}

TEST(ReliabilityMesh, NonFloatCoordinateIsOneLine) {
  // A uchar y: the reader printed one line per vertex (1001 lines).
  expectOneLine(runQuickly("info " + shellQuote(kFindings + "uchar-y.ply"), 5), 2, "must be float or double");
}

TEST(ReliabilityMesh, HugeFaceIsRefusedQuickly) {
  const CliResult r = runQuickly("field " + shellQuote(kFindings + "line-polygon.obj") +
                                     " --voxel 0.25 --goal 0,0.5,0 -o " +
                                     shellQuote((scratchFolder("huge_face") / "f.vdb").string()),
                                 5);
  expectOneLine(r, 2, "kFaceCorners");
  EXPECT_NE(r.err.find("line 20001"), std::string::npos) << r.err;
}

TEST(ReliabilityMesh, RepeatedFacesAreLinearInGrasps) {
  // 4,000 copies of one triangle took 14 s; a copy now counts once.
  const fs::path out = scratchFolder("dup_faces") / "g.json";
  const CliResult r = runQuickly("grasps " + shellQuote(kFindings + "dup-faces.obj") + " -o " + shellQuote(out.string()), 5);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json grasps = nlohmann::json::parse(slurpFile(out.string()));
  ASSERT_FALSE(grasps["grasps"].empty());
  for (const auto& g : grasps["grasps"]) EXPECT_EQ(g["face"], 0) << "a grasp on a copy, not the first face";
}

TEST(ReliabilityMesh, OverCoordinateLimit) {
  const fs::path folder = scratchFolder("far_mesh");
  const std::string obj = writeText(folder / "far.obj", "v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n");
  expectOneLine(runQuickly("info " + shellQuote(obj), 5), 2, "kCoordinateMetres");
  const std::string ok = writeText(folder / "near.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expectOneLine(runQuickly("info " + shellQuote(ok) + " --scale 1e-300", 5), 2, "--scale");
  expectOneLine(runQuickly("info " + shellQuote(ok) + " --scale 1e7", 5), 2, "--scale");
}

// ---- Scene and motion files ---------------------------------------------------------------

TEST(ReliabilityScene, DevZeroIsRefusedWithinItsLimit) {
  // /dev/zero was slurped without bound (1.8 GB after 20 s).
  expectOneLine(runQuickly("plan /dev/zero -o " + shellQuote(scratchFolder("devzero").string()), 5), 2,
                "/dev/zero: is a device, not a regular file");
}

TEST(ReliabilityScene, HugeNumberNamesFileAndLine) {
  const fs::path folder = scratchFolder("e400");
  std::string text = slurpFile(kHill);
  text.replace(text.find("\"tolerance\": 0.3"), 16, "\"tolerance\": 1e400");
  const std::string scene = writeText(folder / "scene.json", text);
  const CliResult r = runQuickly("plan " + shellQuote(scene) + " -o " + shellQuote((folder / "out").string()), 5);
  expectOneLine(r, 2, scene + ": line 8: number 1e400 is out of range");
}

TEST(ReliabilityScene, DeepNestingIsRefused) {
  const fs::path folder = scratchFolder("deep");
  const std::string scene = writeText(folder / "scene.json", std::string(100000, '[') + std::string(100000, ']'));
  expectOneLine(runQuickly("plan " + shellQuote(scene) + " -o " + shellQuote((folder / "out").string()), 5), 2,
                "kJsonDepth");
}

TEST(ReliabilityScene, NumbersOutOfRange) {
  const struct {
    const char* pointer;
    nlohmann::json value;
    const char* message;
  } cases[] = {
      {"/goal/tolerance", 1e308, "goal.tolerance: must be in (0, 100] m"},
      {"/planner/time_limit_s", 1e12, "planner.time_limit_s: must be in (0, 1e6] s"},
      {"/planner/seed", -5, "planner.seed: expected an integer in [0, 2^64)"},
      {"/planner/seed", 1.8446744073709552e19, "planner.seed: expected an integer"},
      {"/start/root", nlohmann::json::array({0.5, 0.9, 5.0}), "start.root: lies 5.0 m off the scene's plane"},
      {"/goal/root", nlohmann::json::array({7.5, 1e19, 0.0}), "goal.root[1]: beyond the coordinate limit"},
      {"/grasps/0/p", nlohmann::json::array({0.0, 0.0, 0.01}), "grasps[0].p: lies 0.01 m off"},
      {"/environment/scale", 1e-300, "environment.scale: must be in [1e-6, 1e6]"},
  };
  int index = 0;
  for (const auto& c : cases) {
    const std::string scene = hillSceneWith(c.pointer, c.value, std::to_string(index++));
    const CliResult r = runQuickly("plan " + shellQuote(scene) + " -o " +
                                       shellQuote((fs::path(scene).parent_path() / "out").string()),
                                   10);
    expectOneLine(r, 2, c.message);
    EXPECT_FALSE(fs::exists(fs::path(scene).parent_path() / "out" / "motion.json")) << c.pointer;
  }
}

TEST(ReliabilityCli, SeedsAndTimeLimitsAreValidated) {
  const std::string out = " -o " + shellQuote((scratchFolder("cli_numbers") / "out").string());
  // Each message names the value it refuses (CLI11 may refuse "-inf" itself, as an option).
  for (const char* seed : {"-5", "18446744073709551616", "1e3", "0x10", "", "7 8"})
    expectOneLine(runQuickly("plan " + shellQuote(kHill) + " --seed '" + seed + "'" + out, 5), 2, seed);
  for (const char* limit : {"1e12", "nan", "-1", "-inf", "inf", "0", "abc"})
    expectOneLine(runQuickly("plan " + shellQuote(kHill) + " --time-limit '" + limit + "'" + out, 5), 2, limit);
}

// A planned hill2d motion, then the same file with one value changed.
class ReliabilityMotion : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = scratchFolder("motion");
    const CliResult r = runClamber("plan " + shellQuote(kHill) + " -o " + shellQuote(folder_.string()) +
                                   " --seed 1 --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    motion_ = nlohmann::json::parse(slurpFile((folder_ / "motion.json").string()));
  }
  CliResult verifyWith(const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json changed = motion_;
    changed[nlohmann::json::json_pointer(pointer)] = value;
    const std::string path = writeText(folder_ / "changed.json", changed.dump());
    return runQuickly("verify " + shellQuote(kHill) + " " + shellQuote(path), 20);
  }
  fs::path folder_;
  nlohmann::json motion_;
};

TEST_F(ReliabilityMotion, FarJointIsBadInputNotAnAssertion) {
  EXPECT_EQ(verifyWith("/fps", 30).exitCode, 0);  // the unchanged motion passes
  // y = 1e19 aborted in Embree's ray.valid() assert (exit 134).
  expectOneLine(verifyWith("/frames/3/joints_world/2/1", 1e19), 2, "frames[3].joints_world[2][1]: beyond the coordinate limit");
}

TEST_F(ReliabilityMotion, ConfigurationIsValidated) {
  expectOneLine(verifyWith("/frames/2/q", nlohmann::json::array({1.0, 2.0})), 2, "frames[2].q: has 2 values, frame 0 has");
  expectOneLine(verifyWith("/frames/0/q/0", "x"), 2, "frames[0].q[0]: expected a number");
  expectOneLine(verifyWith("/frames/1/q", nlohmann::json::array()), 2, "frames[1].q: expected 1 to");
}

TEST_F(ReliabilityMotion, FrameLimitIsReachedInLinearTime) {
  // 10^6 + 1 empty frames (3 MB): refused by kMotionFrames. Parsed with nlohmann's depth
  // callback this took over 600 s (its DOM builder rescans the frames array at every '}');
  // now the depth is a linear pre-scan and it takes seconds.
  nlohmann::json changed = motion_;
  changed["frames"] = nlohmann::json::array();
  for (int i = 0; i <= 1000000; ++i) changed["frames"].push_back(nlohmann::json::object());
  const std::string path = writeText(folder_ / "many_frames.json", changed.dump());
  expectOneLine(runQuickly("verify " + shellQuote(kHill) + " " + shellQuote(path), 120), 2,
                "frames: 1000001 entries, over the limit of 1000000 (kMotionFrames)");
}

TEST_F(ReliabilityMotion, BracketsInsideStringsAreNotNesting) {
  // The depth pre-scan skips strings: 100 '[' in a name is not a 100-level document.
  nlohmann::json changed = motion_;
  changed["skeleton"]["joints"][0]["name"] = std::string(100, '[') + "\\\"" + std::string(100, '{');
  const std::string path = writeText(folder_ / "brackets.json", changed.dump());
  const CliResult r = runQuickly("verify " + shellQuote(kHill) + " " + shellQuote(path), 20);
  EXPECT_EQ(r.err.find("kJsonDepth"), std::string::npos) << r.err;
}

// ---- Writes that fail ---------------------------------------------------------------------

// A 16 KiB tmpfs: too small for a planned motion or a field. CI runs as root, as this needs.
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    mountPoint_ = scratchFolder("full_disk");
    ASSERT_EQ(::mount("tmpfs", mountPoint_.c_str(), "tmpfs", 0, "size=16k"), 0)
        << "mounting a tmpfs needs root: " << std::strerror(errno);
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(mountPoint_.c_str());
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(mountPoint_)) names.push_back(entry.path().filename());
    return names;
  }
  fs::path mountPoint_;
  bool mounted_ = false;
};

TEST_F(FullDisk, PlanLeavesNoneOfItsOutputsAndKeepsTheOldOnes) {
  const fs::path out = mountPoint_ / "out";
  fs::create_directories(out);
  writeText(out / "report.json", "old report\n");
  const CliResult r = runClamber("plan " + shellQuote(kHill) + " -o " + shellQuote(out.string()) + " --quiet");
  expectOneLine(r, 2, "No space left on device");
  EXPECT_EQ(files(), std::vector<std::string>({"out", "report.json"}));  // no motion.json, no temporaries
  EXPECT_EQ(slurpFile((out / "report.json").string()), "old report\n");
}

TEST_F(FullDisk, FieldLeavesNoVdb) {
  const fs::path vdb = mountPoint_ / "field.vdb";
  const CliResult r = runClamber("field " + shellQuote(kSource + "/meshes/wall2d/wall.obj") +
                                 " --voxel 0.02 --goal 0.5,0.5,0 -o " + shellQuote(vdb.string()));
  expectOneLine(r, 2, "No space left on device");
  EXPECT_TRUE(files().empty());
}

TEST(FailedWrites, SliceWritesBothFilesOrNeither) {
  const fs::path folder = scratchFolder("slice_pair");
  const std::string json = (folder / "s.json").string();
  const CliResult r = runClamber("slice " + shellQuote(kSource + "/meshes/wall2d/wall.obj") +
                                 " --origin 0,0,0 --normal 0,0,1 -o " + shellQuote(json) + " --svg " +
                                 shellQuote((folder / "missing" / "s.svg").string()));
  expectOneLine(r, 2, "s.svg");
  EXPECT_FALSE(fs::exists(json));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 0);
}

}  // namespace

TEST(ReliabilityMotionFile, IntegerFarOutOfRangeIsNamedWithoutUndefinedBehaviour) {
  // fuzz_motion: an effector index of 4.8e109 was cast to long long for the message (UBSan:
  // outside the range of representable values); the ASan+UBSan suite runs this too.
  expectOneLine(runQuickly("verify " + shellQuote(kHill) + " " + shellQuote(kFindings + "ub-parent-out-of-range.json"), 20), 2,
                "skeleton.effectors.l_hand: expected an integer in [0, 10], got 4.7777777777777778e+109");
}
