// Seeded, platform-independent random numbers: xoshiro256** seeded by splitmix64, normal
// deviates by Box-Muller. std::normal_distribution is not used because its output differs
// between standard libraries (libstdc++ natively, libc++ under Emscripten). The native and
// Wasm builds draw the same sequence (tests/web/cli_agreement.sh compares their outputs).
#pragma once

#include <cmath>
#include <cstdint>

#include "magcone/conventions.hpp"

namespace magcone {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) s = splitmix64(z);
    has_spare_ = false;
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal deviate.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const SinCos sc = sin_cos(2.0 * kPi * u2);
    spare_ = r * sc.sin;
    has_spare_ = true;
    return r * sc.cos;
  }

  // x, y, z drawn in that order (one statement each: the order of evaluation of function
  // arguments differs between compilers, GCC natively and Clang under Emscripten).
  Vec3 normal3(double sigma) {
    const double x = normal();
    const double y = normal();
    const double z = normal();
    return Vec3(x, y, z) * sigma;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace magcone
