// What a simulation returns: outcome, event log, margins, peaks, solver
// statistics and the sampled trajectory. A plain value; see result_io.hpp for
// JSON and CSV.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/phase.hpp"

namespace stepsynth {

/// Terminal outcomes of MODEL.md. Every run ends in exactly one.
enum class Outcome {
  kClimbed,
  kFlippedBackward,
  kFlippedForward,
  kFrontBlocked,
  kRearBlocked,
  kStalled,
  kFellBack,
  kAirborne,   ///< lost all contact and did not land within the run (reported, not a crash)
  kTimeout,
  kSolverFailure,
};
const char* ToString(Outcome o);
bool IsSuccess(Outcome o);

struct Event {
  double t_s = 0.0;
  std::string kind;        ///< e.g. "front_liftoff", "front_landing_top", "rear_stop_impact"
  std::string from;        ///< phase name before
  std::string to;          ///< phase name after
  double energy_loss_j = 0.0;  ///< mechanical energy removed by the reset (impacts)
};

/// Signed, SI, negative when violated (MODEL.md, "Margins").
struct Margins {
  double climb_margin_m = 0.0;     ///< min(front_clearance, rear_clearance)
  double front_clearance_m = 0.0;  ///< least distance front wheel circle to the step corner/riser
  double rear_clearance_m = 0.0;   ///< same for the rear wheel
  double tip_margin_rad = 0.0;     ///< tip_limit - theta_max
  double nose_margin_rad = 0.0;    ///< nose_limit + theta_min
  double travel_margin_m = 0.0;    ///< rail left before the end stops (negative: see docs)
  double traction_margin = 0.0;    ///< tire_friction - peak required friction
};

struct Peaks {
  double theta_max_rad = 0.0;
  double theta_max_time_s = 0.0;
  double theta_min_rad = 0.0;
  double theta_min_time_s = 0.0;
  double delta_max_m = 0.0;
  double delta_min_m = 0.0;
  double friction_required_max = 0.0;  ///< peak |traction| / load on driven wheels
};

struct SolverStats {
  long steps = 0;        ///< internal integrator steps, summed over restarts
  long rhs_evals = 0;    ///< right-hand-side evaluations (incl. those inside root finding)
  long root_evals = 0;   ///< root (guard) function evaluations
  long restarts = 0;     ///< CVodeReInit calls (events and profile knots)
  long error_test_failures = 0;
  long nonlinear_failures = 0;
};

/// One trajectory sample.
struct Sample {
  double t_s = 0.0;
  double x_m = 0.0;            ///< rear axle world x
  double z_m = 0.0;            ///< rear axle world z
  double theta_rad = 0.0;
  double theta_dot_radps = 0.0;
  double delta_m = 0.0;
  double delta_dot_mps = 0.0;
  double speed_mps = 0.0;      ///< rear axle horizontal speed
  double drive_accel_mps2 = 0.0;  ///< profile a(t)
  std::string phase;
  double rear_load_n = 0.0;    ///< normal force on the rear wheels (0 when off)
  double front_load_n = 0.0;
  double traction_n = 0.0;     ///< total horizontal force of the driven wheels on the ground
  double friction_required = 0.0;
  double front_clearance_m = 0.0;  ///< instantaneous clearance to corner/riser
  double rear_clearance_m = 0.0;
  double energy_j = 0.0;       ///< total mechanical energy (kinetic + gravity + spring)
  double drive_work_j = 0.0;   ///< work done by the drive since t = 0
  double dissipated_j = 0.0;   ///< damper + rail friction + impacts since t = 0
};

struct Result {
  Outcome outcome = Outcome::kTimeout;
  std::string message;         ///< why it ended, in words
  double end_time_s = 0.0;
  std::vector<Event> events;
  Margins margins;
  Peaks peaks;
  SolverStats solver;
  std::vector<Sample> trajectory;
  /// `climbed`: the time the robot came to rest on the step top (the start
  /// of the at-rest interval held for simulation.settle_time).
  std::optional<double> rest_time_s;

  bool Climbed() const { return outcome == Outcome::kClimbed; }
  /// One paragraph: outcome, margins, counts.
  std::string BriefReport() const;
  /// BriefReport plus every event and peak.
  std::string FullReport() const;
};

}  // namespace stepsynth
