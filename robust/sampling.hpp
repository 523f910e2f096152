// Counter-based random draws: the uniform number of sample i for parameter p
// is a pure function of (seed, i, p), so a run gives the same samples whatever
// its thread count, its order of evaluation or how it is cut into shards, and
// every design of an optimisation sees the same draws (common random numbers).
#pragma once

#include <cstdint>
#include <string_view>

namespace stepsynth::robust {

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
std::uint64_t SplitMix64(std::uint64_t x);

/// A stable 64-bit id of a parameter name (FNV-1a): the draws of a parameter
/// do not change when other parameters are added or removed.
std::uint64_t ParameterId(std::string_view name);

/// Uniform in the open interval (0, 1), 53 random bits, from (seed, sample, parameter).
double UniformDraw(std::uint64_t seed, std::uint64_t sample, std::uint64_t parameter);

/// Standard normal CDF.
double NormalCdf(double z);
/// Its inverse for u in (0, 1) (Acklam's rational approximation refined by one
/// Halley step on erfc: about 1e-15 relative).
double NormalQuantile(double u);

}  // namespace stepsynth::robust
