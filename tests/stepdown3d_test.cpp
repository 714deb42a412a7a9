// Down a high riser (meshes/risers3d, 0.4 m risers) the humanoid squats on its stance leg
// with the pelvis behind the stance foot, and leans its trunk forward so that its centre of
// mass stays over that foot (docs/walk3d.md, "High steps"). Checked on the planned motion:
// the humanoid's own model (forward kinematics and centre of mass on each frame's q) at the
// landing of each step down — the first frame where the lead foot holds on the lower tread
// while the stance foot still holds on the upper one.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/character/Character.h"
#include "tests/support/MotionJson.h"
#include "tests/support/RunClamber.h"

namespace clamber {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::jointIndex;

TEST(StepDown3d, CentreOfMassOverTheStanceFootAtEachLanding) {
  const fs::path out = testing::scratchFolder("stepdown3d") / "1";
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/risers3d/scene.json";
  const auto plan = testing::runClamber("plan " + testing::shellQuote(scene) + " -o " + testing::shellQuote(out.string()) +
                                        " --seed 1 --quiet");
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  std::ifstream in(out / "motion.json");
  const json motion = json::parse(in);
  const std::unique_ptr<CharacterModel> humanoid = makeCharacter("humanoid", nullptr);
  const int feet[2] = {jointIndex(motion, "l_foot"), jointIndex(motion, "r_foot")};

  int landings = 0;
  bool bothHeldBefore = false;
  for (const json& frame : motion["frames"]) {
    const json& contacts = frame["contacts"];
    const bool both = contacts.size() == 2;
    if (both && !bothHeldBefore) {
      const json& joints = frame["joints_world"];
      const double left = joints[std::size_t(feet[0])][1], right = joints[std::size_t(feet[1])][1];
      if (std::fabs(left - right) > 0.3 && double(joints[0][0]) > 5.0) {  // a step down, past the landing
        const int upper = left > right ? feet[0] : feet[1];
        Config q;
        q.size = humanoid->dof();
        for (int j = 0; j < q.size; ++j) q[j] = frame["q"][std::size_t(j)];
        Pose pose;
        humanoid->forwardKinematics(q, pose);
        const glm::dvec3 com = humanoid->centreOfMass(pose);
        const double upperSole = joints[std::size_t(upper)][0];
        // The flight runs along +x: the centre of mass between the stance heel and toe
        // (the sole point is under the ankle; the heel reaches 5 cm behind it, the toe 0.2 m
        // ahead), and the pelvis behind the stance foot (the squat).
        EXPECT_GT(com.x, upperSole - 0.05) << "landing " << landings;
        EXPECT_LT(com.x, upperSole + 0.2) << "landing " << landings;
        EXPECT_LT(double(joints[0][0]), upperSole - 0.1) << "landing " << landings;
        ++landings;
      }
    }
    bothHeldBefore = both;
  }
  EXPECT_EQ(landings, 3);  // one per riser of the flight down
}

}  // namespace
}  // namespace clamber
