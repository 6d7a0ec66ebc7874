#pragma once

#include <cmath>
#include <cstdint>

namespace pcl_greenseg::sim {

/// SplitMix64: a tiny generator whose sequence is fixed by its definition, unlike the
/// distributions of <random>, so a seed gives the same frames on every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  /// A generator for one purpose of one frame: independent streams from one user seed.
  static Random stream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t frame) {
    return Random(mix(mix(seed ^ 0x5bd1e995ULL) ^ mix(purpose + 0x9e37ULL) ^ (frame * 0x2545ULL)));
  }

  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix(state_);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal, Box-Muller.
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// Poisson by inversion; fine for the small means of patch counts.
  int poisson(double mean) {
    const double limit = std::exp(-mean);
    int k = 0;
    for (double p = uniform(); p > limit && k < 1000; p *= uniform()) ++k;
    return k;
  }

  /// The SplitMix64 finaliser, also a good integer hash.
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform [0, 1) hash of integer coordinates: fixed noise in space (porosity, roughness).
  static double hash01(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k = 0) {
    const std::uint64_t h =
        mix(seed ^ mix(static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^
                       mix(static_cast<std::uint64_t>(j) + 0x632be59bd9b4e019ULL) ^
                       (static_cast<std::uint64_t>(k) * 0xd6e8feb86659fd93ULL)));
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

}  // namespace pcl_greenseg::sim
