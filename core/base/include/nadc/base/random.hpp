#pragma once
// Gaussian samples that are the same bits on every standard library: std::mt19937_64 is
// specified exactly by the standard, std::normal_distribution is not, so the Box–Muller
// transform is done here.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace nadc {

class GaussianRng {
 public:
  explicit GaussianRng(std::uint64_t seed) : engine_(seed) {}

  /// One N(0, 1) sample.
  double standardNormal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1]: log(u1) is finite.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = uniform01();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  double normal(double sigma) { return sigma * standardNormal(); }
  /// One sample uniform on [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
  double spare_{0};
  bool has_spare_{false};
};

/// Independent streams derived from one scenario seed (plant noise, initial weights, …).
enum class RngStream : std::uint64_t {
  kMeasurementNoise = 1,
  kInitialWeights = 2,
  kMonteCarloDraws = 3,  ///< nadc mc: the randomised keys of run i (index: i)
  kMonteCarloRun = 4,    ///< nadc mc: the seed key of run i (index: i)
};

/// `index`: the robot id (noise, weights) or the Monte Carlo run.
inline std::uint64_t streamSeed(std::uint64_t seed, RngStream stream, std::uint64_t index) {
  // splitmix64 finaliser over the combined words: well-separated seeds for nearby inputs.
  std::uint64_t z = seed ^ (static_cast<std::uint64_t>(stream) * 0x9E3779B97F4A7C15ull) ^
                    (index * 0xD1B54A32D192ED03ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace nadc
