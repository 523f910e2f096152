// The one interface the event loop (event_loop.hpp) drives: restart at a
// state, step to the next stop or guard root, dense output inside the last
// step, which guards fired, counters. Three classes implement it: CVODE
// (cvode_integrator.hpp, Adams or BDF), fixed-step Euler
// (euler_integrator.hpp) and the embedded Runge-Kutta 5(4) integrator
// (rk54_integrator.hpp) with Dormand-Prince's or Tsitouras's pair
// (rk54_pairs.hpp): four methods.
#pragma once

#include <string>
#include <vector>

#include "core/sim/result.hpp"

namespace stepsynth {

/// The system an integrator integrates: dy/dt = f(t, y) and the guard
/// functions g(t, y) whose sign changes are events. Implementations must not
/// throw: return 0 on success, > 0 for a recoverable failure (the integrator
/// may retry a smaller step), < 0 to abort.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int Rhs(double t, const double* y, double* ydot) = 0;
  virtual int Guards(double t, const double* y, double* g) = 0;
  /// The guards listed in `which` (indices into g), with the values Guards
  /// gives them: a root search that brackets only these calls it at the
  /// points inside a step. Entries of g not listed may be left as they were;
  /// the default evaluates every guard.
  virtual int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) {
    (void)which;
    return Guards(t, y, g);
  }
};

/// Which sign changes of a guard count (Drake's WitnessFunctionDirection).
enum class GuardDirection : signed char {
  kNone,     ///< none: the guard cannot fire before the next restart (its value
             ///< stays constant in the current mode); integrators leave it out
             ///< of their scans (CVODE, which cannot, is told "both" and sees none)
  kRising,   ///< from < 0 to >= 0
  kFalling,  ///< from > 0 to <= 0
  kBoth,     ///< either of the two
};
using GuardDirections = std::vector<GuardDirection>;

/// The one crossing test of every integrator: true if a guard going from a
/// (the start of a step or search interval) to b crosses zero in a direction
/// `d` counts. A guard sitting at zero (a == 0: it fired already, or starts
/// there) crosses neither way. One test of a's sign picks the only direction
/// that can count: this runs for every guard at every step.
inline bool Crosses(GuardDirection d, double a, double b) {
  if (a < 0.0) return b >= 0.0 && (d == GuardDirection::kRising || d == GuardDirection::kBoth);
  if (a > 0.0) return b <= 0.0 && (d == GuardDirection::kFalling || d == GuardDirection::kBoth);
  return false;
}

/// The direction of a guard that fires increasing (sign > 0), decreasing (< 0) or both (0).
constexpr GuardDirection DirectionOfSign(int sign) {
  return sign > 0 ? GuardDirection::kRising : sign < 0 ? GuardDirection::kFalling : GuardDirection::kBoth;
}

enum class StepStatus {
  kStepped,      ///< an ordinary step
  kRoot,         ///< stopped at a guard root (FiredGuards says which)
  kReachedStop,  ///< stopped exactly at the stop time
  kFailed,       ///< error() says why
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// (Re)starts at (t, y) with these guard directions; no step goes past t_stop.
  virtual void Restart(double t, const double* y, const GuardDirections& directions, double t_stop) = 0;
  /// One step from the current (t, y); writes the new (t, y).
  virtual StepStatus Step(double* t, double* y) = 0;
  /// The solution at t inside the last step (dense output).
  virtual void Interpolate(double t, double* y) const = 0;
  /// After kRoot: per guard +1 (increasing crossing), -1 (decreasing), 0 (not fired).
  virtual std::vector<int> FiredGuards() const = 0;
  /// The message of the last kFailed.
  virtual const std::string& error() const = 0;
  /// Totals since construction, summed over restarts.
  virtual SolverStats Stats() const = 0;
};

}  // namespace stepsynth
