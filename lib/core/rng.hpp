// Counter-based random streams: the stream of event k of a run is a pure function
// of (seed, k, purpose), so any event can be re-drawn alone and a resumed run draws
// exactly what an uninterrupted one would. Generator: xoshiro256** (Blackman &
// Vigna 2018) seeded through splitmix64; the uniform variate is built from the top
// 53 bits, so results are identical on every platform (std:: distributions are not).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace shearagg {

enum class StreamPurpose : std::uint64_t {
  Schedule = 1,                  // mc-schedule: waiting time, pair, offset (E4-E7)
  Orientation = 2,               // random initial rotation of the aggregates (optional)
  Encounter = 3,                 // anything stochastic inside one encounter
  BootstrapAggregates = 1001,    // fit-fractal: resampling aggregates
  BootstrapRealizations = 1002,  // fit-fractal: resampling realizations
  Test = 99,
};

inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t event_index, StreamPurpose purpose) {
    std::uint64_t x = seed;
    std::uint64_t mix = splitmix64(x) ^ (event_index * 0xd1b54a32d192ed03ull) ^
                        (static_cast<std::uint64_t>(purpose) * 0x8cb92ba72f3d8dd7ull);
    for (auto& s : s_) s = splitmix64(mix);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    ++draws_;
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller, uses two uniforms).
  double normal() {
    double u1 = 1.0 - uniform();  // (0, 1]
    double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  std::uint64_t draws() const { return draws_; }
  static std::string name() { return "xoshiro256**/splitmix64(seed, event, purpose)"; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
  std::uint64_t draws_ = 0;
};

}  // namespace shearagg
