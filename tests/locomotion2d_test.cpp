// Locomotion over real rises (issue 9, item 2), end to end: each bundled scene where one
// capability is the only way through is planned over 2 seeds, passes `clamber verify`, and
// the motion's contacts show the capability was used.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/RunClamber.h"

namespace {

namespace fs = std::filesystem;
using clamber::testing::runClamber;
using clamber::testing::scratchFolder;
using clamber::testing::shellQuote;
using clamber::testing::slurpFile;
using nlohmann::json;

// What one frame holds: the height of each held grasp, per limb kind.
struct Holds {
  std::vector<double> feet, hands;
};

Holds holdsOf(const json& motion, const json& frame) {
  Holds h;
  for (const json& c : frame["contacts"]) {
    const double y = motion["grasps"][c["grasp"].get<std::size_t>()]["p"][1].get<double>();
    const std::string effector = c["effector"];
    (effector.find("hand") != std::string::npos ? h.hands : h.feet).push_back(y);
  }
  return h;
}

bool allAt(const std::vector<double>& heights, double y) {
  for (double h : heights)
    if (std::abs(h - y) > 0.02) return false;
  return !heights.empty();
}

// The first and last frame whose mode is free ({0, 0} when none is); every free frame holds
// nothing (a test failure names the seed).
std::pair<std::size_t, std::size_t> freeFrames(const json& frames, int seed) {
  std::size_t first = 0, last = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i]["mode"] != "free") continue;
    EXPECT_TRUE(frames[i]["contacts"].empty()) << "seed " << seed;
    if (first == 0) first = i;
    last = i;
  }
  return {first, last};
}

// The step-off down a rock's far side: the last frame before the fall holds only grasps beyond
// x = startX and higher than minHeight, the frame after it lands both feet on the ground beyond
// x = landX (past the lip or bulge), every free frame is one frame of a free fall from rest, the
// fall is at most 1 m, and the motion ends standing on the ground.
void expectFallOffTheFarSide(const json& motion, int seed, double startX, double minHeight, double landX) {
  const json& frames = motion["frames"];
  const auto grasp = [&](const json& c) -> const json& { return motion["grasps"][c["grasp"].get<std::size_t>()]["p"]; };
  const double fps = motion["fps"].get<double>();
  const auto [first, last] = freeFrames(frames, seed);
  ASSERT_GT(first, 1u) << "seed " << seed << ": no fall";
  for (const json& c : frames[first - 1]["contacts"]) {
    EXPECT_GT(grasp(c)[0].get<double>(), startX) << "seed " << seed << ": the fall does not start on the far side";
    EXPECT_GT(grasp(c)[1].get<double>(), minHeight) << "seed " << seed;
  }
  const json& landing = frames[last + 1];
  EXPECT_TRUE(allAt(holdsOf(motion, landing).feet, 0.0)) << "seed " << seed << ": the fall does not land on the ground";
  for (const json& c : landing["contacts"]) EXPECT_GT(grasp(c)[0].get<double>(), landX) << "seed " << seed << ": not beyond the lip";
  const auto pelvisY = [&](std::size_t i) { return frames[i]["joints_world"][0][1].get<double>(); };
  for (std::size_t i = first + 1; i <= last; ++i)
    EXPECT_NEAR((pelvisY(i - 1) - pelvisY(i)) - (pelvisY(i - 2) - pelvisY(i - 1)), 9.81 / (fps * fps), 1e-3)
        << "seed " << seed << " frame " << i;
  EXPECT_LE(pelvisY(first - 1) - pelvisY(last + 1), 1.0) << "seed " << seed;
  EXPECT_TRUE(allAt(holdsOf(motion, frames.back()).feet, 0.0)) << "seed " << seed << ": not standing on the ground";
}

// Plans the bundled scene over two seeds with a 60 s limit, verifies each motion and hands it
// to `check`.
void planEachSeed(const std::string& name, const std::function<void(const json& motion, int seed)>& check,
                  std::initializer_list<int> seeds = {1, 2}) {
  const std::string scene = std::string(CLAMBER_SOURCE_DIR) + "/meshes/" + name + "/scene.json";
  const fs::path folder = scratchFolder("loco2d_" + name);
  for (int seed : seeds) {
    const std::string out = (folder / ("seed" + std::to_string(seed))).string();
    const auto plan = runClamber("plan " + shellQuote(scene) + " -o " + shellQuote(out) +
                                 " --quiet --time-limit 60 --seed " + std::to_string(seed));
    ASSERT_EQ(plan.exitCode, 0) << name << " seed " << seed << ": " << plan.err;
    const auto verify = runClamber("verify " + shellQuote(scene) + " " + shellQuote(out + "/motion.json"));
    EXPECT_EQ(verify.exitCode, 0) << name << " seed " << seed << ": " << verify.out << verify.err;
    check(json::parse(slurpFile(out + "/motion.json")), seed);
  }
  fs::remove_all(folder);
}

// A 0.25 m kerb and a 0.5 m block: walked over, hands free, a foot on the block's top
// (y = 0.5) while the other stands on the ground (y = 0).
TEST(Locomotion2d, StepsUpAndDownHalfAMetreWhileWalking) {
  planEachSeed("steps2d", [](const json& motion, int seed) {
    bool highStep = false, handUsed = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      const Holds h = holdsOf(motion, f);
      handUsed |= !h.hands.empty();
      if (h.feet.size() == 2 && std::abs(h.feet[0] - h.feet[1]) > 0.48) highStep = true;
    }
    EXPECT_TRUE(highStep) << "seed " << seed << ": no step between the ground and the block's top";
    EXPECT_FALSE(handUsed) << "seed " << seed;
  });
}

// A 0.8 m rise with a smooth face: hands on its top (y = 0.8) while the feet are still on
// the ground, and the motion ends standing on the top.
TEST(Locomotion2d, ClimbsARiseWithTheHandsOnItsTop) {
  planEachSeed("rise2d", [](const json& motion, int seed) {
    bool handsOnTopFromGround = false;
    for (const json& f : motion["frames"]) {
      const Holds h = holdsOf(motion, f);
      if (allAt(h.hands, 0.8) && allAt(h.feet, 0.0)) handsOnTopFromGround = true;
    }
    EXPECT_TRUE(handsOnTopFromGround) << "seed " << seed;
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 0.8)) << "seed " << seed << ": not standing on the top";
  });
}

// A 1.4 m top, no holds on the face: every hand hold is on the top (y = 1.4); the body
// hangs on the hands alone at some point (the press-up), and ends standing on the top.
TEST(Locomotion2d, MantlesOntoAChestHighTopWithoutWallHolds) {
  planEachSeed("mantle2d", [](const json& motion, int seed) {
    bool pressUp = false;
    for (const json& f : motion["frames"]) {
      const Holds h = holdsOf(motion, f);
      if (!h.hands.empty()) {
        EXPECT_TRUE(allAt(h.hands, 1.4)) << "seed " << seed << ": a hand hold off the top";
      }
      if (h.hands.size() == 2 && h.feet.empty()) pressUp = true;
    }
    EXPECT_TRUE(pressUp) << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, motion["frames"].back()).feet, 1.4)) << "seed " << seed;
  });
}

// Three 0.4 m risers up to a 1.2 m landing and two down (a game level's stairs): walked, hands
// free, standing on the landing, and at some frame the feet a whole riser apart (one foot on the
// tread above the other) both going up and coming down.
TEST(Locomotion2d, WalksUpAndDownStairsWithFourTenthRisers) {
  planEachSeed("stairs2d", [](const json& motion, int seed) {
    bool handUsed = false, riserApartUp = false, riserApartDown = false, onLanding = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      const Holds h = holdsOf(motion, f);
      handUsed |= !h.hands.empty();
      onLanding |= allAt(h.feet, 1.2);
      if (h.feet.size() == 2 && std::abs(h.feet[0] - h.feet[1]) > 0.38) (onLanding ? riserApartDown : riserApartUp) = true;
    }
    EXPECT_FALSE(handUsed) << "seed " << seed;
    EXPECT_TRUE(onLanding) << "seed " << seed << ": never stood on the landing";
    EXPECT_TRUE(riserApartUp) << "seed " << seed << ": no step up a riser with the other foot below";
    EXPECT_TRUE(riserApartDown) << "seed " << seed << ": no step down a riser with the other foot above";
    EXPECT_TRUE(allAt(holdsOf(motion, motion["frames"].back()).feet, 0.0)) << "seed " << seed;
  });
}

// A 45 degree bank up to a 1 m plateau (scrambleup2d): too steep to stand on, so the body
// scrambles up it on all fours, a hand pressing on the slope (a friction hold steeper than
// 35 degrees, docs/locomotion.md) while both feet hold too, and ends standing on the plateau.
TEST(Locomotion2d, ScramblesUpA45DegreeBankOnHandsAndFeet) {
  planEachSeed("scrambleup2d", [](const json& motion, int seed) {
    const double stand = std::cos(35.0 * M_PI / 180.0);
    bool handOnSlope = false;
    for (const json& f : motion["frames"]) {
      std::size_t feet = 0;
      bool hand = false;
      for (const json& c : f["contacts"]) {
        const double ny = motion["grasps"][c["grasp"].get<std::size_t>()]["n"][1].get<double>();
        const std::string effector = c["effector"];
        if (effector.find("foot") != std::string::npos) ++feet;
        else if (ny < stand && ny > 0.5) hand = true;
      }
      if (hand && feet == 2) {
        handOnSlope = true;
        EXPECT_EQ(f["mode"], "crawl") << "seed " << seed;
      }
    }
    EXPECT_TRUE(handOnSlope) << "seed " << seed << ": no hand on the 45 degree slope";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 1.0)) << "seed " << seed << ": not standing on the plateau";
  });
}

// A rounded 0.45 m boulder whose steep flanks give friction holds below step height: stepped
// onto and over, hands free (before the rule, a hand went onto a flank and the walker crawled
// onto the boulder and stuck there: no path in 30 s on seed 1).
TEST(Locomotion2d, StepsOverARoundedBoulderHandsFree) {
  planEachSeed("boulder2d", [](const json& motion, int seed) {
    bool onBoulder = false, handUsed = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      const Holds h = holdsOf(motion, f);
      handUsed |= !h.hands.empty();
      for (double y : h.feet) onBoulder |= y > 0.3;
    }
    EXPECT_TRUE(onBoulder) << "seed " << seed << ": no foot on the boulder";
    EXPECT_FALSE(handUsed) << "seed " << seed;
  });
}

// A 0.62 m rock whose only hold is its crest (a pendent rim facing up: flanks at 65-70 deg give
// no friction hold, its rounded top no load point), with the ground's holds either side 1 m
// apart: walked over, hands free, a foot on the crest with the other on the ground before it,
// then on the ground beyond it (the swing over), ending on the far side. Main's rules found
// no path in 30 s (seeds 1 and 2).
TEST(Locomotion2d, StepsOverARockByItsCrest) {
  planEachSeed("knob2d", [](const json& motion, int seed) {
    const json& grasps = motion["grasps"];
    bool upOnIt = false, overIt = false, handUsed = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      const Holds h = holdsOf(motion, f);
      handUsed |= !h.hands.empty();
      bool onCrest = false;
      std::vector<double> groundX;
      for (const json& c : f["contacts"]) {
        const json& g = grasps[c["grasp"].get<std::size_t>()];
        const double x = g["p"][0].get<double>(), y = g["p"][1].get<double>();
        if (std::abs(y - 0.62) < 0.02 && std::abs(x - 2.6) < 0.02 && g["type"] == "pendent") onCrest = true;
        if (std::abs(y) < 0.02) groundX.push_back(x);
      }
      for (double x : groundX) {
        upOnIt |= onCrest && x < 2.3;
        overIt |= onCrest && x > 2.9;
      }
    }
    EXPECT_TRUE(upOnIt) << "seed " << seed << ": no foot on the crest with the other before the rock";
    EXPECT_TRUE(overIt) << "seed " << seed << ": no foot on the crest with the other beyond the rock";
    EXPECT_FALSE(handUsed) << "seed " << seed;
    const json& last = motion["frames"].back();
    for (const json& c : last["contacts"])
      EXPECT_GT(grasps[c["grasp"].get<std::size_t>()]["p"][0].get<double>(), 2.9) << "seed " << seed << ": does not end beyond the rock";
  });
}

// A rock 0.46 m wide whose top, a crest, is 0.76 m up: a knee-up above stepRise, beyond main's
// crestRise of 0.7 m (docs/locomotion.md "A thin rock a knee-up high"). Walked over, hands free:
// a foot on the crest with the other on the ground before the rock, then with the other on the
// ground beyond it, ending on the far side. Main's rules found no path in 30 s (seeds 1 and 2).
TEST(Locomotion2d, StepsOverANarrowRockAKneeUpHigh) {
  planEachSeed("thinrock2d", [](const json& motion, int seed) {
    const json& grasps = motion["grasps"];
    bool upOnIt = false, overIt = false, handUsed = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      handUsed |= !holdsOf(motion, f).hands.empty();
      bool onCrest = false;
      std::vector<double> groundX;
      for (const json& c : f["contacts"]) {
        const json& g = grasps[c["grasp"].get<std::size_t>()];
        const double x = g["p"][0].get<double>(), y = g["p"][1].get<double>();
        if (std::abs(y - 0.76) < 0.02 && std::abs(x - 2.6) < 0.02) onCrest = true;
        if (std::abs(y) < 0.02) groundX.push_back(x);
      }
      for (double x : groundX) {
        upOnIt |= onCrest && x < 2.37;
        overIt |= onCrest && x > 2.83;
      }
    }
    EXPECT_TRUE(upOnIt) << "seed " << seed << ": no foot on the crest with the other before the rock";
    EXPECT_TRUE(overIt) << "seed " << seed << ": no foot on the crest with the other beyond the rock";
    EXPECT_FALSE(handUsed) << "seed " << seed;
    const json& last = motion["frames"].back();
    for (const json& c : last["contacts"])
      EXPECT_GT(grasps[c["grasp"].get<std::size_t>()]["p"][0].get<double>(), 2.83) << "seed " << seed << ": does not end beyond the rock";
  });
}

// A 1.3 m ledge, deeper than a leg (a walking step reaches about 0.9 m down): stepped off
// from the rim. The last frame on the top has one foot on the rim (y = 1.3), then frames of
// mode free with no contact fall under gravity at the frame rate (each frame's drop grows by
// g/fps^2, 1.09 cm at 30 fps) for at most 0.45 m, and a foot lands on the ground (y = 0).
// Main's rules found no path in 15 s (seed 1).
TEST(Locomotion2d, StepsOffALedgeDeeperThanALegAndDrops) {
  planEachSeed("lowerdown2d", [](const json& motion, int seed) {
    const json& frames = motion["frames"];
    const double fps = motion["fps"].get<double>();
    const auto [first, last] = freeFrames(frames, seed);
    ASSERT_GT(first, 0u) << "seed " << seed << ": no fall";
    EXPECT_TRUE(allAt(holdsOf(motion, frames[first - 1]).feet, 1.3)) << "seed " << seed << ": the fall does not start on the top";
    EXPECT_TRUE(allAt(holdsOf(motion, frames[last + 1]).feet, 0.0)) << "seed " << seed << ": the fall does not land on the ground";
    const auto pelvisY = [&](std::size_t i) { return frames[i]["joints_world"][0][1].get<double>(); };
    // Every frame of the fall is one frame of a free fall: the drop per frame grows by g/fps^2.
    for (std::size_t i = first + 1; i <= last; ++i)
      EXPECT_NEAR((pelvisY(i - 1) - pelvisY(i)) - (pelvisY(i - 2) - pelvisY(i - 1)), 9.81 / (fps * fps), 1e-3)
          << "seed " << seed << " frame " << i;
    EXPECT_LT(pelvisY(first - 1) - pelvisY(last + 1), 0.46) << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, frames.back()).feet, 0.0)) << "seed " << seed << ": not standing on the ground";
  });
}

// A 1.85 m ledge with a smooth face: the step-off ends in a fall longer than 30 fps keeps within
// 0.10 m a frame (0.54 m), so the motion is at 60 fps. The last frame on the top stands on the
// rim, every free frame holds nothing and is one frame of a free fall from rest, the fall is
// longer than 0.54 m and at most 1 m, no joint moves more than 0.10 m a frame in it, a foot
// lands on the ground and the motion ends standing there (main's rules: no path in 60 s).
TEST(Locomotion2d, StepsOffA185mLedgeWithAFallAt60Fps) {
  planEachSeed("deepdrop2d", [](const json& motion, int seed) {
    const json& frames = motion["frames"];
    const double fps = motion["fps"].get<double>();
    EXPECT_EQ(fps, 60.0) << "seed " << seed;
    const auto [first, last] = freeFrames(frames, seed);
    ASSERT_GT(first, 1u) << "seed " << seed << ": no fall";
    const Holds before = holdsOf(motion, frames[first - 1]);
    EXPECT_TRUE(before.hands.empty() && allAt(before.feet, 1.85)) << "seed " << seed << ": the fall does not start on the top";
    EXPECT_TRUE(allAt(holdsOf(motion, frames[last + 1]).feet, 0.0)) << "seed " << seed << ": the fall does not land on the ground";
    const auto pelvisY = [&](std::size_t i) { return frames[i]["joints_world"][0][1].get<double>(); };
    // From rest: the first frame drops g/(2 fps^2), and every later one g/fps^2 more.
    EXPECT_NEAR(pelvisY(first - 1) - pelvisY(first), 0.5 * 9.81 / (fps * fps), 1e-3) << "seed " << seed;
    for (std::size_t i = first + 1; i <= last + 1; ++i)
      EXPECT_NEAR((pelvisY(i - 1) - pelvisY(i)) - (pelvisY(i - 2) - pelvisY(i - 1)), 9.81 / (fps * fps), 1e-3)
          << "seed " << seed << " frame " << i;
    const double fall = pelvisY(first - 1) - pelvisY(last + 1);
    EXPECT_GT(fall, 0.54) << "seed " << seed;
    EXPECT_LE(fall, 1.0) << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, frames.back()).feet, 0.0)) << "seed " << seed << ": not standing on the ground";
  });
}

// A rounded rock 1.16 m high whose undercut flanks give no foothold and whose rim is too
// round for a hand hold: both hands press on load points of its top (y > 0.85, well above its
// widest point at 0.56 m) while both feet still stand on the ground (y = 0), in crawl, and the
// motion ends standing on the top (the top-out of a crawler whose hands are more than stepRise
// above its feet; main's rules found no path in 30 s on seed 1).
TEST(Locomotion2d, PressesUpOntoARoundedRockTopFromTheGround) {
  planEachSeed("rocktop2d", [](const json& motion, int seed) {
    bool pressUp = false;
    for (const json& f : motion["frames"]) {
      const Holds h = holdsOf(motion, f);
      bool handsOnTop = h.hands.size() == 2;
      for (double y : h.hands) handsOnTop &= y > 0.85;
      if (handsOnTop && allAt(h.feet, 0.0) && h.feet.size() == 2 && f["mode"] == "crawl") pressUp = true;
    }
    EXPECT_TRUE(pressUp) << "seed " << seed << ": no press-up from the ground with both hands on the top";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    // On the top: above the line the hands pressed on (a foot may end on the edge's hold, where
    // a hand pressed, 1.04 m up on seed 1: docs/locomotion.md, the top-out's edge as a foothold).
    for (double y : holdsOf(motion, last).feet) EXPECT_GT(y, 0.85) << "seed " << seed << ": not standing on the top";
  });
}

// A trench 0.85 m wide and 2 m deep: strided over, walking, hands free, with a frame whose feet
// stand on both rims (x <= 3.0 and x >= 3.85, both at y = 2.0). The step is longer than
// stepLength (0.8 m) and the far rim beyond a standing leg's reach; main's rules found no path
// in 30 s (seed 1).
TEST(Locomotion2d, StridesOverAGapLongerThanAStep) {
  planEachSeed("gap2d", [](const json& motion, int seed) {
    bool stride = false, handUsed = false;
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      bool nearRim = false, farRim = false;
      for (const json& c : f["contacts"]) {
        const json& p = motion["grasps"][c["grasp"].get<std::size_t>()]["p"];
        if (c["effector"].get<std::string>().find("hand") != std::string::npos) handUsed = true;
        if (std::abs(p[1].get<double>() - 2.0) > 0.02) continue;
        nearRim |= p[0].get<double>() <= 3.0 + 1e-6;
        farRim |= p[0].get<double>() >= 3.85 - 1e-6;
      }
      stride |= nearRim && farRim;
    }
    EXPECT_TRUE(stride) << "seed " << seed << ": no frame with a foot on each side of the gap";
    EXPECT_FALSE(handUsed) << "seed " << seed;
  });
}

// A ridge 1.2 m high with 45-degree flanks (top 3.2-4.4 m, far flank down to the ground at
// 5.6 m): down the far flank as a crab, seated feet first with the hands behind. A crawl frame
// holds both hands on the far flank's holds (x in 4.4-5.6 m, below the top) at least 0.3 m
// behind the pelvis and above both feet, which stand on the flank too or one of them on the
// ground at its foot (x 5.6-6.0 m: the crab's last steps take the ground there); the motion
// ends walking on the ground beyond the flank. Main's rules found no path (seeds 1 and 2, 60 s).
TEST(Locomotion2d, ScramblesDownAFortyFiveDegreeFlankAsACrab) {
  planEachSeed("scramble2d", [](const json& motion, int seed) {
    auto onFarFlank = [](const json& p) {
      const double x = p[0].get<double>(), y = p[1].get<double>();
      return x > 4.4 && x < 5.6 && y > 0.05 && y < 1.15;
    };
    bool crab = false;
    for (const json& f : motion["frames"]) {
      if (f["mode"] != "crawl") continue;
      const double pelvisX = f["joints_world"][0][0].get<double>();
      int handsBehind = 0, feetBelow = 0;
      double lowestHand = 1e9, highestFoot = -1e9;
      for (const json& c : f["contacts"]) {
        const json& p = motion["grasps"][c["grasp"].get<std::size_t>()]["p"];
        const bool hand = c["effector"].get<std::string>().find("hand") != std::string::npos;
        const bool atFoot = !hand && std::abs(p[1].get<double>()) < 0.01 && p[0].get<double>() > 5.6 &&
                            p[0].get<double>() < 6.0;
        if (!onFarFlank(p) && !atFoot) continue;
        if (hand) {
          handsBehind += p[0].get<double>() < pelvisX - 0.3;
          lowestHand = std::min(lowestHand, p[1].get<double>());
        } else {
          ++feetBelow;
          highestFoot = std::max(highestFoot, p[1].get<double>());
        }
      }
      crab |= handsBehind == 2 && feetBelow == 2 && lowestHand > highestFoot;
    }
    EXPECT_TRUE(crab) << "seed " << seed << ": no crab frame with both hands behind on the far flank";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    const Holds end = holdsOf(motion, last);
    EXPECT_TRUE(allAt(end.feet, 0.0)) << "seed " << seed << ": not standing on the ground beyond the ridge";
    EXPECT_GT(last["joints_world"][0][0].get<double>(), 5.6) << "seed " << seed;
  });
}

// A plateau 2.4 m high whose 42-degree bank (x 2.0-4.67 m) runs down to the ground: too long
// for one crab's search (the whole way in one depth-first search ran out of its posture shifts
// halfway down a 4 m slope), so the crab goes down it a leg at a time. Every crawl frame with
// both hands and both feet on the bank is feet first (both hands above both feet); a crab frame
// has both feet on the bank's lower half (below 1.2 m) with both hands behind on the bank, and
// the motion ends walking on the ground beyond it. The rules before found no path (seed 1, 60 s).
TEST(Locomotion2d, ScramblesDownALongFortyTwoDegreeBankAsACrabInLegs) {
  planEachSeed("slopedown2d", [](const json& motion, int seed) {
    auto onBank = [](const json& p) {
      const double x = p[0].get<double>(), y = p[1].get<double>();
      return x > 2.0 && x < 4.67 && y > 0.05 && y < 2.35;
    };
    bool lowCrab = false;
    for (const json& f : motion["frames"]) {
      if (f["mode"] != "crawl") continue;
      const double pelvisX = f["joints_world"][0][0].get<double>();
      int hands = 0, handsBehind = 0, feet = 0;
      double lowestHand = 1e9, highestFoot = -1e9;
      for (const json& c : f["contacts"]) {
        const json& p = motion["grasps"][c["grasp"].get<std::size_t>()]["p"];
        if (!onBank(p)) continue;
        if (c["effector"].get<std::string>().find("hand") != std::string::npos) {
          ++hands;
          handsBehind += p[0].get<double>() < pelvisX - 0.3;
          lowestHand = std::min(lowestHand, p[1].get<double>());
        } else {
          ++feet;
          highestFoot = std::max(highestFoot, p[1].get<double>());
        }
      }
      if (hands == 2 && feet == 2) {
        EXPECT_GT(lowestHand, highestFoot) << "seed " << seed << ": head first down the bank";
      }
      lowCrab |= handsBehind == 2 && feet == 2 && lowestHand > highestFoot && highestFoot < 1.2;
    }
    EXPECT_TRUE(lowCrab) << "seed " << seed << ": no crab frame on the bank's lower half, hands behind";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 0.0)) << "seed " << seed << ": not standing on the ground below";
    EXPECT_GT(last["joints_world"][0][0].get<double>(), 4.67) << "seed " << seed;
  });
}

// A plateau 3 m high whose 54-degree bank (x 2.0-4.18 m) runs down to the ground. Near the
// bank's foot the holds' potentials rise (each is read off the body's field a little out from
// the hold, and the field lifts where the slope meets the ground): the crab's gait took only
// holds of lower potential for its feet and stopped a step short of the ground. Now a foot
// goes on ahead the way the crab goes (hands to feet) too. A crawl frame has a foot on the
// ground with both hands still on the bank (the last step off it), and the motion ends
// walking on the ground beyond. The rules before: seeds 2-5 no path (30 s; 4.7-9.7 s of CPU),
// seed 6 solved. Seed 1 also needs the seated crab's rear foot to make lift room (the body
// had come down over it after the hands; before, no path in 30 s, docs/locomotion.md).
TEST(Locomotion2d, CrabsOnDownToTheFootOfAFiftyFourDegreeBank) {
  planEachSeed(
      "steepdown2d",
      [](const json& motion, int seed) {
        auto onBank = [](const json& p) {
          const double x = p[0].get<double>(), y = p[1].get<double>();
          return x > 2.0 && x < 4.19 && y > 0.05 && y < 2.95;
        };
        bool offTheBank = false;
        for (const json& f : motion["frames"]) {
          if (f["mode"] != "crawl") continue;
          int handsOnBank = 0, feetOnGround = 0;
          for (const json& c : f["contacts"]) {
            const json& p = motion["grasps"][c["grasp"].get<std::size_t>()]["p"];
            if (c["effector"].get<std::string>().find("hand") != std::string::npos)
              handsOnBank += onBank(p);
            else
              feetOnGround += std::abs(p[1].get<double>()) < 0.01 && p[0].get<double>() > 4.18;
          }
          offTheBank |= handsOnBank == 2 && feetOnGround >= 1;
        }
        EXPECT_TRUE(offTheBank) << "seed " << seed << ": no crawl frame stepping from the bank onto the ground";
        const json& last = motion["frames"].back();
        EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
        EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 0.0)) << "seed " << seed << ": not standing on the ground below";
        EXPECT_GT(last["joints_world"][0][0].get<double>(), 4.18) << "seed " << seed;
      },
      {1, 2, 3});
}

// A rounded rock 1.45 m high (an ellipse, widest at 0.65 m, undercut below) to climb over:
// no step onto it, no hand hold on its round rim, and no two holds level with the hands on its
// flank. Up: both hands on the near flank (x < 4, above its widest point) with both feet on the
// ground, in crawl (the press-up of a top that rises on at a standable slope), then both feet
// on the rock. Down: the far lip bulges out to x = 5.3 below the last foothold; the last frame
// before the fall stands on the rock's far side, every free frame is one frame of a free fall,
// and the foot lands on the ground beyond the bulge. Ends standing on the ground beyond.
// main's rules found no path in 60 s (seed 1).
TEST(Locomotion2d, ClimbsOverARoundedRockPressUpAndStepOffBeyondItsLip) {
  planEachSeed("roundrock2d", [](const json& motion, int seed) {
    const json& frames = motion["frames"];
    const auto graspX = [&](const json& c) { return motion["grasps"][c["grasp"].get<std::size_t>()]["p"][0].get<double>(); };
    bool pressUp = false, onTheRock = false;
    for (const json& f : frames) {
      const Holds h = holdsOf(motion, f);
      bool handsOnFlank = h.hands.size() == 2;
      for (double y : h.hands) handsOnFlank &= y > 0.65 && y < 1.45;
      for (const json& c : f["contacts"])
        if (c["effector"].get<std::string>().find("hand") != std::string::npos) handsOnFlank &= graspX(c) < 4.0;
      pressUp |= handsOnFlank && h.feet.size() == 2 && allAt(h.feet, 0.0) && f["mode"] == "crawl";
      bool feetOnRock = h.feet.size() == 2;
      for (double y : h.feet) feetOnRock &= y > 0.65;
      onTheRock |= feetOnRock;
    }
    EXPECT_TRUE(pressUp) << "seed " << seed << ": no press-up with both hands on the near flank, feet on the ground";
    EXPECT_TRUE(onTheRock) << "seed " << seed << ": never stood on the rock";
    expectFallOffTheFarSide(motion, seed, 4.0, 0.65, 5.3);
  });
}

// A boulder whose far side is undercut (issue 9, the fresh set's blob): a 30 deg ramp up to a
// top 0.85 m high, the far rim (x = 3.3, 0.78 m) above a 72 deg face that bulges out to x = 3.62
// 0.4 m up and curves back under. The drop (0.78 m) is less than a leg, but the bulge stops a
// walking step down: the step-off past the lip. Walk only, hands free; the last frame before the
// fall stands on the rock's far side, every free frame is one frame of a free fall from rest, at
// most 1 m, and the foot lands on the ground beyond the bulge; ends standing on the ground.
// The branch's start found no path in 40 s (seed 1).
TEST(Locomotion2d, StepsOffAnUndercutBoulderPastItsBulge) {
  planEachSeed("undercut2d", [](const json& motion, int seed) {
    const json& frames = motion["frames"];
    bool onTheRock = false;
    for (const json& f : frames) {
      const Holds h = holdsOf(motion, f);
      EXPECT_TRUE(h.hands.empty()) << "seed " << seed << ": a hand held";
      EXPECT_TRUE(f["mode"] == "walk" || f["mode"] == "free") << "seed " << seed << ": mode " << f["mode"];
      bool feetOnRock = h.feet.size() == 2;
      for (double y : h.feet) feetOnRock &= y > 0.6;
      onTheRock |= feetOnRock;
    }
    EXPECT_TRUE(onTheRock) << "seed " << seed << ": never stood on the rock";
    expectFallOffTheFarSide(motion, seed, 2.9, 0.6, 3.62);
  });
}

// A block 1.4 m wide whose vertical sides (1.1 m, undercut below 0.25 m) carry a peaked roof
// rising at 21 deg to a ridge 0.27 m higher (issue 9, the fresh set's icosahedron): only the
// roof's holds next to each eave lie level with the near eave, so the top-out needs the row
// over the ridge as footholds. Up by a press-up: a frame with both hands on the roof and no
// foot on the ground, then both feet on the roof (above 1.15 m) with the hands free in walk;
// ends on the ground beyond the block. The branch's start found no path (seeds 1 and 2, 30 s).
TEST(Locomotion2d, ClimbsOverAPeakedRoofByItsRidge) {
  planEachSeed("roofrock2d", [](const json& motion, int seed) {
    bool pressUp = false, standing = false;
    for (const json& f : motion["frames"]) {
      const Holds h = holdsOf(motion, f);
      bool handsOnRoof = h.hands.size() == 2, feetOnRoof = h.feet.size() == 2;
      for (double y : h.hands) handsOnRoof &= y > 1.05;
      for (double y : h.feet) feetOnRoof &= y > 1.15;
      bool footDown = false;
      for (double y : h.feet) footDown |= y < 0.05;
      pressUp |= handsOnRoof && !footDown;
      standing |= feetOnRoof && h.hands.empty() && f["mode"] == "walk";
    }
    EXPECT_TRUE(pressUp) << "seed " << seed << ": no press-up with both hands on the roof";
    EXPECT_TRUE(standing) << "seed " << seed << ": never stood on the roof";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 0.0)) << "seed " << seed << ": not on the ground";
    EXPECT_GT(last["joints_world"][0][0].get<double>(), 3.4) << "seed " << seed << ": not beyond the block";
  });
}

// A goal 0.24 m beside a pillar whose capital overhangs a notch a hand wide (OpenArena's
// h2-oa-drop-1.8 in small): there is no standing room under the capital, but it lies past the
// goal, so it is no tunnel to kneel before (Locomotion::ceilingAhead ends its scan at the
// goal). Walked to the goal on the feet alone, ending on the floor (y = 0); main's binary
// knelt there and found no path in 30 s.
TEST(Locomotion2d, WalksToAGoalBesideAnOverhangingCapital) {
  planEachSeed("capital2d", [](const json& motion, int seed) {
    for (const json& f : motion["frames"]) {
      EXPECT_EQ(f["mode"], "walk") << "seed " << seed;
      EXPECT_TRUE(holdsOf(motion, f).hands.empty()) << "seed " << seed;
    }
    EXPECT_TRUE(allAt(holdsOf(motion, motion["frames"].back()).feet, 0.0)) << "seed " << seed;
  });
}

// A thin slab 0.8 m up, 5 cm thick, the floor going on under it to a wall (OpenArena's
// h2-oa-ledge-0.8 in small), the goal on its top: the walker does not kneel to crawl under
// it (a top nearer the goal than the room beneath is no tunnel's roof) but puts both hands on
// the top (y = 0.8: its rim or its load points) with both feet on the ground, and ends
// standing on the top. No limb ever holds the floor under the slab (x > 3.0, y = 0).
// main's binary crawled under it and found no path in 30 s.
TEST(Locomotion2d, GetsOntoAThinSlabRatherThanCrawlingUnderIt) {
  planEachSeed("slab2d", [](const json& motion, int seed) {
    bool handsOnTop = false;
    for (const json& f : motion["frames"]) {
      const Holds h = holdsOf(motion, f);
      handsOnTop |= h.hands.size() == 2 && allAt(h.hands, 0.8) && h.feet.size() == 2 && allAt(h.feet, 0.0);
      for (const json& c : f["contacts"]) {
        const json& p = motion["grasps"][c["grasp"].get<std::size_t>()]["p"];
        EXPECT_FALSE(p[0].get<double>() > 3.0 && std::abs(p[1].get<double>()) < 0.02)
            << "seed " << seed << ": a limb on the floor under the slab";
      }
    }
    EXPECT_TRUE(handsOnTop) << "seed " << seed << ": no hands on the top with both feet on the ground";
    const json& last = motion["frames"].back();
    EXPECT_EQ(last["mode"], "walk") << "seed " << seed;
    EXPECT_TRUE(allAt(holdsOf(motion, last).feet, 0.8)) << "seed " << seed << ": not standing on the top";
  });
}

}  // namespace
