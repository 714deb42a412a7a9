#pragma once
// Internal to the planner: its random stream and the draws of its hot loops, bit for bit the
// values of std::mt19937_64 and of what libstdc++'s std::uniform_real_distribution<double>,
// std::bernoulli_distribution and std::normal_distribution<double> draw from it
// (generate_canonical: one 64-bit word times 2^-64; the Marsaglia polar method), so a seed
// gives the same motion.
//
// Why: the compiler turns a 64-bit word into a double with a branch on the word's top bit,
// which is random, so the branch is mispredicted on every other draw. Here the two 32-bit
// halves are converted exactly and added: one rounding, the same nearest double, no branch.
// Likewise libstdc++'s twister refills its state with a branch on each word's low bit
// (mispredicted on every other word); `MersenneTwister64` refills without one.

#include <cmath>
#include <cstdint>
#include <random>

namespace clamber {

// std::mt19937_64: the same words from the same seed (the standard's recurrence, seeding and
// tempering), a uniform random bit generator for the std distributions too.
class MersenneTwister64 {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }

  explicit MersenneTwister64(result_type seed = 5489u) {
    state_[0] = seed;
    for (int i = 1; i < kN; ++i)
      state_[i] = 6364136223846793005ULL * (state_[i - 1] ^ (state_[i - 1] >> 62)) + result_type(i);
    next_ = kN;
  }

  result_type operator()() {
    if (next_ >= kN) refill();
    result_type z = state_[next_++];
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }

 private:
  static constexpr int kN = 312, kM = 156;
  static result_type twist(result_type high, result_type low, result_type far) {
    const result_type y = (high & ~0x7fffffffULL) | (low & 0x7fffffffULL);
    return far ^ (y >> 1) ^ ((0 - (y & 1)) & 0xb5026f5aa96619e9ULL);  // no branch on the bit
  }
  // The recurrence in libstdc++'s three runs (each reads only words it has not yet replaced,
  // or has, as the standard's order has it).
  void refill() {
    int k = 0;
    for (; k < kN - kM; ++k) state_[k] = twist(state_[k], state_[k + 1], state_[k + kM]);
    for (; k < kN - 1; ++k) state_[k] = twist(state_[k], state_[k + 1], state_[k + kM - kN]);
    state_[kN - 1] = twist(state_[kN - 1], state_[0], state_[kM - 1]);
    next_ = 0;
  }

  result_type state_[kN];
  int next_;
};

// In [0, 1): std::generate_canonical<double, 53>(random).
inline double unitDraw(MersenneTwister64& random) {
  const std::uint64_t word = random();
  const double value =
      (double(std::uint32_t(word >> 32)) * 0x1p32 + double(std::uint32_t(word))) * 0x1p-64;
  return value < 1.0 ? value : std::nextafter(1.0, 0.0);
}

// std::uniform_real_distribution<double>(lo, hi)(random).
inline double uniformDraw(MersenneTwister64& random, double lo, double hi) {
  return unitDraw(random) * (hi - lo) + lo;
}

// std::bernoulli_distribution(p)(random).
inline bool bernoulliDraw(MersenneTwister64& random, double p) { return unitDraw(random) < p; }

// std::normal_distribution<double>(mean, stddev): draws come in pairs, the second kept for
// the next call, as the standard library's does (one object per run of draws, likewise).
class NormalDraws {
 public:
  NormalDraws(double mean, double stddev) : mean_(mean), stddev_(stddev) {}
  double operator()(MersenneTwister64& random) {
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
