// The drive input: the horizontal acceleration of the driven axle against time.
#pragma once

#include <string>
#include <utility>
#include <limits>
#include <vector>

namespace stepsynth {

/// A piecewise-linear acceleration profile a(t) of the driven axle, given by
/// knots (t_i s, a_i m/s^2) with strictly increasing times. Before the first
/// knot the first value holds, after the last knot the last value holds.
/// Immutable once built; all evaluation is pure.
class AccelerationProfile {
 public:
  struct Knot {
    double time_s = 0.0;
    double accel_mps2 = 0.0;
    bool operator==(const Knot&) const = default;
  };

  /// No knots: a(t) = 0 everywhere (no drive).
  AccelerationProfile() = default;
  /// Throws std::invalid_argument naming the knot if times are not strictly
  /// increasing or a value is not finite.
  explicit AccelerationProfile(std::vector<Knot> knots);

  /// One constant level of a level profile: `accel_mps2` until `end_s`.
  struct Level {
    double accel_mps2 = 0.0;
    double end_s = 0.0;
  };
  /// The one template builder: each level held from the end of the previous
  /// one (+ `ramp_time`, the first from t = 0) to its end, then `final_accel`
  /// from the last end + `ramp_time`; linear ramps between. FromTemplate and
  /// the problem files' four-level profile (problems/design_space) use it.
  static AccelerationProfile FromLevels(const std::vector<Level>& levels, double final_accel,
                                        double ramp_time);

  /// The compact template of MODEL.md: accelerate `accel` for `accel_time`,
  /// brake `brake` (the signed level; scenario files give its magnitude) for
  /// `brake_time`, then hold `after`: to the end, or, with a finite
  /// `after_time`, for that long and then coast (0). Steps between levels
  /// are ramps of `ramp_time` seconds (the thesis used 1 ms).
  static AccelerationProfile FromTemplate(double accel, double accel_time, double brake,
                                          double brake_time, double after,
                                          double ramp_time = 1e-3,
                                          double after_time = std::numeric_limits<double>::infinity());

  /// a(t) in m/s^2.
  double Acceleration(double t) const;
  /// The same value, looked up from the knot interval `*segment` (a
  /// caller-held hint, updated to t's interval): a simulation asks for
  /// nearby times over and over, so the search is skipped almost always.
  double Acceleration(double t, std::size_t* segment) const;
  /// Integral of a from 0 to t in m/s (the velocity change since t = 0).
  double VelocityChange(double t) const;
  /// Peak |a| over the knots, m/s^2.
  double PeakAbsAcceleration() const;
  const std::vector<Knot>& knots() const { return knots_; }
  /// Knot times strictly inside (t0, t1): places where a(t) has a kink and the
  /// integrator must stop and restart.
  std::vector<double> BreakpointsBetween(double t0, double t1) const;

  /// Same knots (exact comparison).
  bool operator==(const AccelerationProfile&) const = default;

 private:
  /// a(t) on the knot interval [a, b].
  static double Interpolate(const Knot& a, const Knot& b, double t);
  /// Index of the first knot later than t.
  std::size_t FirstKnotAfter(double t) const;
  std::vector<Knot> knots_;
};

}  // namespace stepsynth
