#include "core/scenario/profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth {

AccelerationProfile::AccelerationProfile(std::vector<Knot> knots) : knots_(std::move(knots)) {
  if (knots_.empty()) {
    throw std::invalid_argument("profile.knots: needs at least one knot (t s, a m/s^2)");
  }
  for (size_t i = 0; i < knots_.size(); ++i) {
    const Knot& k = knots_[i];
    if (!std::isfinite(k.time_s) || !std::isfinite(k.accel_mps2)) {
      throw std::invalid_argument(fmt::format(
          "profile.knots[{}] = ({}, {}): time and acceleration must be finite", i, k.time_s,
          k.accel_mps2));
    }
    if (i > 0 && !(k.time_s > knots_[i - 1].time_s)) {
      throw std::invalid_argument(fmt::format(
          "profile.knots[{}]: time {} s must be greater than the previous knot's {} s "
          "(times strictly increasing)",
          i, k.time_s, knots_[i - 1].time_s));
    }
  }
}

AccelerationProfile AccelerationProfile::FromTemplate(double accel, double accel_time,
                                                      double brake, double brake_time,
                                                      double after, double ramp_time, double after_time) {
  auto require = [](bool ok, const char* what, double value, const char* range) {
    if (!ok) {
      throw std::invalid_argument(fmt::format("profile.{} = {}: must be {}", what, value, range));
    }
  };
  require(std::isfinite(accel), "accel", accel, "finite");
  require(std::isfinite(brake), "brake", brake, "finite");
  require(std::isfinite(after), "after", after, "finite");
  require(std::isfinite(ramp_time) && ramp_time > 0.0, "ramp_time", ramp_time, "> 0 s");
  require(std::isfinite(accel_time) && accel_time > 0.0, "accel_time", accel_time, "> 0 s");
  require(std::isfinite(brake_time) && brake_time > ramp_time, "brake_time", brake_time,
          "> ramp_time s");
  if (after_time == std::numeric_limits<double>::infinity())
    return FromLevels({{accel, accel_time}, {brake, accel_time + brake_time}}, after, ramp_time);
  require(std::isfinite(after_time) && after_time > ramp_time, "after_time", after_time, "> ramp_time s");
  return FromLevels({{accel, accel_time}, {brake, accel_time + brake_time}, {after, accel_time + brake_time + after_time}},
                    0.0, ramp_time);
}

AccelerationProfile AccelerationProfile::FromLevels(const std::vector<Level>& levels, double final_accel,
                                                    double ramp_time) {
  std::vector<Knot> knots;
  double start = 0.0;
  for (size_t i = 0; i < levels.size(); ++i) {
    knots.push_back({i == 0 ? 0.0 : start + ramp_time, levels[i].accel_mps2});
    knots.push_back({levels[i].end_s, levels[i].accel_mps2});
    start = levels[i].end_s;
  }
  knots.push_back({levels.empty() ? 0.0 : start + ramp_time, final_accel});
  return AccelerationProfile(std::move(knots));
}

double AccelerationProfile::Interpolate(const Knot& a, const Knot& b, double t) {
  const double s = (t - a.time_s) / (b.time_s - a.time_s);
  return a.accel_mps2 + s * (b.accel_mps2 - a.accel_mps2);
}

double AccelerationProfile::Acceleration(double t) const {
  if (knots_.empty()) return 0.0;
  if (t <= knots_.front().time_s) return knots_.front().accel_mps2;
  if (t >= knots_.back().time_s) return knots_.back().accel_mps2;
  const std::size_t i = FirstKnotAfter(t);
  return Interpolate(knots_[i - 1], knots_[i], t);
}

std::size_t AccelerationProfile::FirstKnotAfter(double t) const {
  // Inside the knots it exists and is not the first one.
  return static_cast<std::size_t>(
      std::upper_bound(knots_.begin(), knots_.end(), t, [](double x, const Knot& k) { return x < k.time_s; }) -
      knots_.begin());
}

double AccelerationProfile::Acceleration(double t, std::size_t* segment) const {
  if (knots_.empty() || t <= knots_.front().time_s || t >= knots_.back().time_s) return Acceleration(t);
  // *segment = i names the interval [knot i - 1, knot i), whose knot i is the
  // first later than t, as Acceleration(t) finds it; re-found when t left it.
  std::size_t i = *segment;
  if (!(i > 0 && i < knots_.size() && knots_[i - 1].time_s <= t && t < knots_[i].time_s))
    *segment = i = FirstKnotAfter(t);
  return Interpolate(knots_[i - 1], knots_[i], t);
}

namespace {

/// Integral of a(t) from -infinity-anchored reference: F(t) with F(t0) = 0 at the
/// first knot; valid for any t.
double Antiderivative(const std::vector<AccelerationProfile::Knot>& k, double t) {
  const double t0 = k.front().time_s;
  if (t <= t0) return k.front().accel_mps2 * (t - t0);
  double sum = 0.0;
  for (size_t i = 1; i < k.size(); ++i) {
    const double ta = k[i - 1].time_s;
    const double tb = k[i].time_s;
    const double aa = k[i - 1].accel_mps2;
    const double ab = k[i].accel_mps2;
    if (t <= tb) {
      const double u = t - ta;
      const double slope = (ab - aa) / (tb - ta);
      return sum + aa * u + 0.5 * slope * u * u;
    }
    sum += 0.5 * (aa + ab) * (tb - ta);
  }
  return sum + k.back().accel_mps2 * (t - k.back().time_s);
}

}  // namespace

double AccelerationProfile::VelocityChange(double t) const {
  if (knots_.empty()) return 0.0;
  return Antiderivative(knots_, t) - Antiderivative(knots_, 0.0);
}

double AccelerationProfile::PeakAbsAcceleration() const {
  double peak = 0.0;
  for (const Knot& k : knots_) peak = std::max(peak, std::abs(k.accel_mps2));
  return peak;
}

std::vector<double> AccelerationProfile::BreakpointsBetween(double t0, double t1) const {
  std::vector<double> out;
  for (const Knot& k : knots_) {
    if (k.time_s > t0 && k.time_s < t1) out.push_back(k.time_s);
  }
  return out;
}

}  // namespace stepsynth
