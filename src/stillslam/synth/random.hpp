#pragma once
// Deterministic random numbers for the synthetic generator. The same seed must give the same
// scene, path and images on every platform, so neither std:: distributions (whose algorithms
// are implementation-defined) nor OpenCV's global RNG are used. Per-pixel noise is drawn from
// a counter-based hash of (seed, frame, pixel), which makes it independent of thread order.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace stillslam::synth {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

// Derives an independent stream key from a parent key and a label (surface id, frame, ...).
constexpr std::uint64_t derive_key(std::uint64_t parent, std::uint64_t label) {
  return mix64(parent ^ mix64(label + 0x632be59bd9b4e019ULL));
}

// The top 53 bits as a double in [0, 1).
constexpr double to_unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11U) * (1.0 / 9007199254740992.0);
}

// A small sequential generator for building scenes and paths.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t key) : state_(mix64(key)) {}

  std::uint64_t next_bits() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix64(state_);
  }
  double uniform() { return to_unit_interval(next_bits()); }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // Integer in [low, high], both inclusive.
  int uniform_int(int low, int high) {
    const auto span = static_cast<std::uint64_t>(high - low + 1);
    return low + static_cast<int>(next_bits() % span);
  }
  // -1 or +1 with equal probability.
  double sign() { return (next_bits() & 1U) != 0U ? 1.0 : -1.0; }
  // Standard normal variate by Box–Muller.
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1], keeps log finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace stillslam::synth
