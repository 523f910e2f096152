// A scrambled Sobol sequence in [0, 1)^d for space-filling designs of
// experiments (NLopt has a Sobol generator inside MLSL but does not export it).
// Direction numbers of Joe and Kuo (2008) for the first 21 dimensions; linear
// matrix scrambling and a random digital shift (Matousek 1998), both seeded,
// keep every 2^k-point block a (t, k, d)-net.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace stepsynth::optimize {

class ScrambledSobol {
 public:
  static constexpr int kMaxDimensions = 21;
  /// dimensions in [1, kMaxDimensions] (std::invalid_argument otherwise);
  /// seed 0 gives the unscrambled sequence.
  ScrambledSobol(int dimensions, unsigned seed);
  int dimensions() const { return static_cast<int>(direction_.size()); }
  /// The next point (the first is the shift itself, the image of the origin).
  std::vector<double> Next();

 private:
  std::vector<std::vector<std::uint32_t>> direction_;  // [dimension][bit], MSB-aligned
  std::vector<std::uint32_t> state_;
  std::uint64_t index_ = 0;
};

}  // namespace stepsynth::optimize
