// The planner's random draws (src/planner/Draws.h) are the standard library's, bit for bit:
// a seed must give the motion it gave before they replaced std::*_distribution.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "src/planner/Draws.h"

namespace clamber {
namespace {

TEST(Draws, UniformAndBernoulliAreTheStandardLibrarysValues) {
  std::mt19937_64 mine(5), theirs(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  int topBitSet = 0;
  for (int i = 0; i < 200000; ++i) {
    std::mt19937_64 peek = mine;
    topBitSet += (peek() >> 63) != 0;
    switch (i % 3) {
      case 0: ASSERT_EQ(unitDraw(mine), unit(theirs)) << "draw " << i; break;
      case 1: ASSERT_EQ(uniformDraw(mine, -1.0, 1.0), wide(theirs)) << "draw " << i; break;
      default: ASSERT_EQ(bernoulliDraw(mine, 0.5), coin(theirs)) << "draw " << i; break;
    }
  }
  EXPECT_GT(topBitSet, 90000);  // both halves of the conversion were exercised
  EXPECT_EQ(mine(), theirs());  // and the streams are where each other's are
}

TEST(Draws, NormalIsTheStandardLibrarysValues) {
  std::mt19937_64 mine(9), theirs(9);
  for (double stddev : {0.3, 0.5, 1.0}) {
    NormalDraws noise(0.0, stddev);
    std::normal_distribution<double> normal(0.0, stddev);
    for (int i = 0; i < 100001; ++i) ASSERT_EQ(noise(mine), normal(theirs)) << "draw " << i;  // odd: one kept
  }
  EXPECT_EQ(mine(), theirs());
}

}  // namespace
}  // namespace clamber
