#include "robust/standard_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "robust/sampling.hpp"

namespace stepsynth::robust {

namespace {

/// F(lower), F(upper) of a normal's truncation (0 and 1 without one).
std::pair<double, double> TruncationMass(const Distribution& d) {
  const double fa = std::isinf(d.lower) ? 0.0 : NormalCdf((d.lower - d.mean) / d.sd);
  const double fb = std::isinf(d.upper) ? 1.0 : NormalCdf((d.upper - d.mean) / d.sd);
  return {fa, fb};
}

bool Truncated(const Distribution& d) { return !std::isinf(d.lower) || !std::isinf(d.upper); }

void RequireMap(const Distribution& d) {
  if (!HasStandardMap(d)) throw std::invalid_argument("a discrete distribution has no standard normal map");
}

}  // namespace

bool HasStandardMap(const Distribution& d) { return d.kind != Distribution::Kind::kDiscrete; }

double NormalDensity(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

double DrawOfStandard(const Distribution& d, double u) {
  RequireMap(d);
  if (d.kind == Distribution::Kind::kUniform) {
    // Phi(u) and Phi(-u) = 1 - Phi(u) from the nearer tail: exact to the
    // bounds at |u| of 8 and more.
    return u <= 0.0 ? d.lower + NormalCdf(u) * (d.upper - d.lower) : d.upper - NormalCdf(-u) * (d.upper - d.lower);
  }
  if (!Truncated(d)) return d.mean + d.sd * u;
  const auto [fa, fb] = TruncationMass(d);
  // p in (fa, fb); kept inside (0, 1) where NormalQuantile is finite.
  const double p = u <= 0.0 ? fa + NormalCdf(u) * (fb - fa) : fb - NormalCdf(-u) * (fb - fa);
  const double tiny = std::numeric_limits<double>::min();
  const double z = NormalQuantile(std::clamp(p, tiny, 1.0 - std::numeric_limits<double>::epsilon() / 2));
  return std::clamp(d.mean + d.sd * z, d.lower, d.upper);
}

double DrawDerivative(const Distribution& d, double u) {
  RequireMap(d);
  if (d.kind == Distribution::Kind::kUniform) return (d.upper - d.lower) * NormalDensity(u);
  if (!Truncated(d)) return d.sd;
  const auto [fa, fb] = TruncationMass(d);
  const double z = (DrawOfStandard(d, u) - d.mean) / d.sd;
  const double fz = NormalDensity(z);
  return fz > 0.0 ? d.sd * (fb - fa) * NormalDensity(u) / fz : 0.0;
}

double StandardOfDraw(const Distribution& d, double draw) {
  RequireMap(d);
  if (d.kind == Distribution::Kind::kUniform) {
    const double p = (draw - d.lower) / (d.upper - d.lower);
    if (p <= 0.0) return -std::numeric_limits<double>::infinity();
    if (p >= 1.0) return std::numeric_limits<double>::infinity();
    return NormalQuantile(p);
  }
  if (!Truncated(d)) return (draw - d.mean) / d.sd;
  const auto [fa, fb] = TruncationMass(d);
  const double p = (NormalCdf((draw - d.mean) / d.sd) - fa) / (fb - fa);
  if (p <= 0.0) return -std::numeric_limits<double>::infinity();
  if (p >= 1.0) return std::numeric_limits<double>::infinity();
  return NormalQuantile(p);
}

std::vector<std::size_t> StandardCoordinates(const std::vector<Parameter>& parameters) {
  std::vector<std::size_t> coordinates;
  for (std::size_t p = 0; p < parameters.size(); ++p)
    if (HasStandardMap(parameters[p].distribution)) coordinates.push_back(p);
  return coordinates;
}

}  // namespace stepsynth::robust
