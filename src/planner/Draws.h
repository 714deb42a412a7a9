#pragma once
// Internal to the planner: the random draws of its hot loops, bit for bit the values that
// libstdc++'s std::uniform_real_distribution<double>, std::bernoulli_distribution and
// std::normal_distribution<double> draw from a std::mt19937_64 (generate_canonical: one
// 64-bit word times 2^-64; the Marsaglia polar method), so a seed gives the same motion.
//
// Why: the compiler turns a 64-bit word into a double with a branch on the word's top bit,
// which is random, so the branch is mispredicted on every other draw. Here the two 32-bit
// halves are converted exactly and added: one rounding, the same nearest double, no branch.

#include <cmath>
#include <cstdint>
#include <random>

namespace clamber {

// In [0, 1): std::generate_canonical<double, 53>(random).
inline double unitDraw(std::mt19937_64& random) {
  const std::uint64_t word = random();
  const double value =
      (double(std::uint32_t(word >> 32)) * 0x1p32 + double(std::uint32_t(word))) * 0x1p-64;
  return value < 1.0 ? value : std::nextafter(1.0, 0.0);
}

// std::uniform_real_distribution<double>(lo, hi)(random).
inline double uniformDraw(std::mt19937_64& random, double lo, double hi) {
  return unitDraw(random) * (hi - lo) + lo;
}

// std::bernoulli_distribution(p)(random).
inline bool bernoulliDraw(std::mt19937_64& random, double p) { return unitDraw(random) < p; }

// std::normal_distribution<double>(mean, stddev): draws come in pairs, the second kept for
// the next call, as the standard library's does (one object per run of draws, likewise).
class NormalDraws {
 public:
  NormalDraws(double mean, double stddev) : mean_(mean), stddev_(stddev) {}
  double operator()(std::mt19937_64& random) {
    double value;
    if (saved_) {
      saved_ = false;
      value = savedValue_;
    } else {
      double x, y, r2;
      do {
        x = 2.0 * unitDraw(random) - 1.0;
        y = 2.0 * unitDraw(random) - 1.0;
        r2 = x * x + y * y;
      } while (r2 > 1.0 || r2 == 0.0);
      const double mult = std::sqrt(-2 * std::log(r2) / r2);
      savedValue_ = x * mult;
      saved_ = true;
      value = y * mult;
    }
    return value * stddev_ + mean_;
  }

 private:
  double mean_, stddev_;
  double savedValue_ = 0.0;
  bool saved_ = false;
};

}  // namespace clamber
