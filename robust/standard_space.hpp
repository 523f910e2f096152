// The map between the standard normal space of first-order reliability
// (robust/form.hpp) and a distribution's draws: independent inputs, each
// mapped by its marginal's inverse CDF, d = F^-1(Phi(u)) (Rosenblatt's
// transformation for independent variables). u = 0 is the median of each
// marginal. Continuous kinds only: a discrete input (the impact law) has no
// such map and is held at its nominal value by the reliability analysis.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

/// True for the kinds the map covers (uniform, normal, truncated normal).
bool HasStandardMap(const Distribution& d);

/// The draw (the distribution's value, before Mode combines it with the
/// nominal) at standard normal u: F^-1(Phi(u)). An untruncated normal gives
/// mean + sd u exactly; a truncated one stays inside [lower, upper].
double DrawOfStandard(const Distribution& d, double u);

/// d(draw)/du at u: phi(u) / f(draw) (uniform: (upper - lower) phi(u);
/// truncated normal: sd (F(upper) - F(lower)) phi(u) / phi(z), z the
/// standardised draw). In the draw's unit per unit of u, > 0.
double DrawDerivative(const Distribution& d, double u);

/// The inverse: u = Phi^-1(F(draw)), for a draw inside the support
/// (a bound itself maps to -inf or +inf).
double StandardOfDraw(const Distribution& d, double draw);

/// The coordinates of u: the indices, in the parameters' order, of the inputs
/// the map covers (HasStandardMap). The reliability analysis
/// (robust/climb_reliability.hpp) and importance sampling about its design
/// points (robust/importance_sampling.hpp) share this order, so a design point
/// of the one is a centre of the other.
std::vector<std::size_t> StandardCoordinates(const std::vector<Parameter>& parameters);

/// Standard normal density.
double NormalDensity(double z);

/// The dot product of two points (or a point and a direction) of the standard
/// space, summed in index order.
inline double Dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace stepsynth::robust
