// The planner's random stream and draws (src/planner/Draws.h) are the standard library's, bit
// for bit: a seed must give the motion it gave before they replaced std::mt19937_64 and
// std::*_distribution.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "src/planner/Draws.h"

namespace clamber {
namespace {

TEST(Draws, TheTwisterIsStdMt19937_64) {
  // The standard's check ([rand.predef]): the 10000th word of a default-constructed engine.
  MersenneTwister64 standard;
  for (int i = 1; i < 10000; ++i) standard();
  EXPECT_EQ(standard(), 9981545732273789042ULL);
  // Seeds the planner uses (1-20, 0) and large ones; several refills each (312 words per one).
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 7ULL, 20ULL, 5489ULL, 0xffffffffffffffffULL, 0x8000000000000001ULL}) {
    MersenneTwister64 mine(seed);
    std::mt19937_64 theirs(seed);
    for (int i = 0; i < 5000; ++i) ASSERT_EQ(mine(), theirs()) << "seed " << seed << ", word " << i;
  }
  // As the bit generator of the std distributions the planner still uses.
  MersenneTwister64 mine(3);
  std::mt19937_64 theirs(3);
  std::uniform_int_distribution<std::size_t> pick(0, 997);
  std::uniform_real_distribution<double> magnitude(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    ASSERT_EQ(pick(mine), pick(theirs)) << "draw " << i;
    ASSERT_EQ(magnitude(mine), magnitude(theirs)) << "draw " << i;
  }
}

TEST(Draws, UniformAndBernoulliAreTheStandardLibrarysValues) {
  MersenneTwister64 mine(5);
  std::mt19937_64 theirs(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  int topBitSet = 0;
  for (int i = 0; i < 200000; ++i) {
    MersenneTwister64 peek = mine;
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
  MersenneTwister64 mine(9);
  std::mt19937_64 theirs(9);
  for (double stddev : {0.3, 0.5, 1.0}) {
    NormalDraws noise(0.0, stddev);
    std::normal_distribution<double> normal(0.0, stddev);
    for (int i = 0; i < 100001; ++i) ASSERT_EQ(noise(mine), normal(theirs)) << "draw " << i;  // odd: one kept
  }
  EXPECT_EQ(mine(), theirs());
}

}  // namespace
}  // namespace clamber
