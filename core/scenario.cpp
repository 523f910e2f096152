#include "core/scenario.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

namespace stepsynth {

double Robot::InertiaAboutCog() const {
  if (inertia_kgm2) return *inertia_kgm2;
  return mass_kg * (wheelbase_m * wheelbase_m + body_height_m * body_height_m) / 12.0;
}

namespace {

// Each check names the scenario file's key (section.key), the value in SI with
// its unit, and the allowed range, e.g. "slider.mass = -1 kg: must be > 0".
[[noreturn]] void Fail(std::string_view key, double value, std::string_view unit,
                       std::string_view requirement) {
  if (unit.empty()) {
    throw std::invalid_argument(fmt::format("{} = {:.6g}: {}", key, value, requirement));
  }
  throw std::invalid_argument(fmt::format("{} = {:.6g} {}: {}", key, value, unit, requirement));
}

void Finite(std::string_view key, double v, std::string_view unit) {
  if (!std::isfinite(v)) Fail(key, v, unit, "must be a finite number");
}
void Positive(std::string_view key, double v, std::string_view unit) {
  Finite(key, v, unit);
  if (!(v > 0.0)) Fail(key, v, unit, "must be > 0");
}
void NonNegative(std::string_view key, double v, std::string_view unit) {
  Finite(key, v, unit);
  if (!(v >= 0.0)) Fail(key, v, unit, "must be >= 0");
}
void OpenUnit(std::string_view key, double v) {
  Finite(key, v, "");
  if (!(v > 0.0 && v < 1.0)) Fail(key, v, "", "must be in (0, 1)");
}

}  // namespace

void Validate(const Scenario& s) {
  const Robot& r = s.robot;
  Positive("robot.mass", r.mass_kg, "kg");
  Positive("robot.wheelbase", r.wheelbase_m, "m");
  Positive("robot.wheel_radius", r.wheel_radius_m, "m");
  Finite("robot.cog[0]", r.cog_x_m, "m");
  Finite("robot.cog[1]", r.cog_y_m, "m");
  Positive("robot.height", r.body_height_m, "m");
  if (r.inertia_kgm2) Positive("robot.inertia", *r.inertia_kgm2, "kg m^2");
  Positive("robot.tire_friction", r.tire_friction, "");

  const Slider& sl = s.slider;
  Positive("slider.mass", sl.mass_kg, "kg");
  NonNegative("slider.stiffness", sl.stiffness_npm, "N/m");
  NonNegative("slider.damping", sl.damping_nspm, "N s/m");
  NonNegative("slider.rail_friction", sl.rail_friction, "");
  Finite("slider.rest", sl.rest_m, "m");
  Finite("slider.height", sl.height_m, "m");
  Finite("slider.rail[0]", sl.rail_min_m, "m");
  Finite("slider.rail[1]", sl.rail_max_m, "m");
  NonNegative("slider.inertia", sl.inertia_kgm2, "kg m^2");
  Finite("slider.stop_restitution", sl.stop_restitution, "");
  if (!(sl.stop_restitution >= 0.0 && sl.stop_restitution <= 1.0)) {
    Fail("slider.stop_restitution", sl.stop_restitution, "", "must be in [0, 1]");
  }
  if (!(sl.rail_min_m < sl.rail_max_m)) {
    throw std::invalid_argument(fmt::format(
        "slider.rail = [{:.6g}, {:.6g}] m: the rear stop rail[0] must be < the front stop rail[1]",
        sl.rail_min_m, sl.rail_max_m));
  }
  if (sl.rest_m < sl.rail_min_m || sl.rest_m > sl.rail_max_m) {
    throw std::invalid_argument(
        fmt::format("slider.rest = {:.6g} m: must be within slider.rail = [{:.6g}, {:.6g}] m", sl.rest_m,
                    sl.rail_min_m, sl.rail_max_m));
  }

  const Step& st = s.step;
  NonNegative("step.height", st.height_m, "m");
  NonNegative("step.gap", st.gap_m, "m");
  if (st.height_m > 0.0 && st.height_m < r.wheel_radius_m) {
    throw std::invalid_argument(fmt::format(
        "step.height = {:.6g} m: lower than robot.wheel_radius = {:.6g} m; the wheels roll over such a "
        "step and the rigid model does not cover it (use step.height = 0 for flat ground or a "
        "step at least as tall as the wheel radius)",
        st.height_m, r.wheel_radius_m));
  }
  if (st.height_m >= r.wheelbase_m) {
    throw std::invalid_argument(fmt::format(
        "step.height = {:.6g} m: must be < robot.wheelbase = {:.6g} m; the front wheel cannot get on "
        "top of a step as tall as the wheelbase",
        st.height_m, r.wheelbase_m));
  }

  Finite("profile.start_speed", s.start_speed_mps, "m/s");
  ValidateDrivePhases(s.drive_phases);
  if (!s.drive_phases.empty() && !s.profile.knots().empty())
    throw std::invalid_argument("profile.phases: give phases or knots/the template, not both");
  if (!s.drive_phases.empty() && s.simulation.model == ModelFamily::kThesis)
    throw std::invalid_argument("profile.phases: supported by simulation.model = \"rigid\" only");

  const InitialState& in = s.initial;
  Finite("initial.theta", in.theta_rad, "rad");
  Finite("initial.delta", in.delta_m, "m");
  Finite("initial.theta_dot", in.theta_dot_radps, "rad/s");
  Finite("initial.delta_dot", in.delta_dot_mps, "m/s");
  const double b_x = sl.rest_m - in.delta_m;
  if (b_x < sl.rail_min_m || b_x > sl.rail_max_m) {
    throw std::invalid_argument(fmt::format(
        "initial.delta = {:.6g} m: puts the slider at b_x = rest - delta = {:.6g} m, outside "
        "slider.rail = [{:.6g}, {:.6g}] m; delta must be in [{:.6g}, {:.6g}] m",
        in.delta_m, b_x, sl.rail_min_m, sl.rail_max_m, sl.DeltaAtFrontStop(),
        sl.DeltaAtRearStop()));
  }

  const SimulationOptions& o = s.simulation;
  OpenUnit("simulation.rtol", o.rtol);
  OpenUnit("simulation.atol", o.atol);
  Positive("simulation.max_step", o.max_step_s, "s");
  Positive("simulation.duration", o.duration_s, "s");
  Positive("simulation.dt", o.dt_s, "s");
  if (o.dt_s > o.duration_s) {
    Fail("simulation.dt", o.dt_s, "s",
         fmt::format("must be <= simulation.duration = {:.6g} s", o.duration_s));
  }
  NonNegative("simulation.settle_time", o.settle_time_s, "s");
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  for (auto [key, v] : {std::pair{"simulation.tip_limit", o.tip_limit_rad},
                        std::pair{"simulation.nose_limit", o.nose_limit_rad}}) {
    Finite(key, v, "rad");
    if (!(v > 0.0 && v <= kHalfPi)) Fail(key, v, "rad", "must be in (0, pi/2] rad (0 to 90 deg]");
  }
  NonNegative("simulation.sample_rate", o.sample_rate_hz, "Hz");
  Positive("simulation.friction_smoothing", o.friction_smoothing_mps, "m/s");
  if (o.max_events < 1) Fail("simulation.max_events", o.max_events, "", "must be >= 1");
  NonNegative("simulation.zeno_velocity", o.zeno_velocity_mps, "m/s");

  const ThesisOptions& th = s.thesis;
  Positive("thesis.tire_stiffness", th.tire_stiffness_npm, "N/m");
  NonNegative("thesis.tire_damping", th.tire_damping_nspm, "N s/m");
  if (th.inertia_rear_kgm2) Positive("thesis.inertia_rear", *th.inertia_rear_kgm2, "kg m^2");
  if (th.inertia_front_kgm2) Positive("thesis.inertia_front", *th.inertia_front_kgm2, "kg m^2");
  if (th.inertia == ThesisInertia::kGiven && !(th.inertia_rear_kgm2 && th.inertia_front_kgm2)) {
    throw std::invalid_argument(
        "thesis.inertia = \"given\": needs both thesis.inertia_rear and thesis.inertia_front");
  }
  if (th.pop_theta_rad) {
    Finite("thesis.pop_theta", *th.pop_theta_rad, "rad");
    if (!(*th.pop_theta_rad > 0.0 && *th.pop_theta_rad < kHalfPi)) {
      Fail("thesis.pop_theta", *th.pop_theta_rad, "rad", "must be in (0, pi/2) rad");
    }
  }
  Positive("thesis.pop_tolerance", th.pop_tolerance_rad, "rad");
  Finite("thesis.pop_rate", th.pop_rate_radps, "rad/s");
  NonNegative("thesis.sign_deadband", th.sign_deadband_mps, "m/s");
}

const char* ToString(DriveLayout d) {
  switch (d) {
    case DriveLayout::kRear: return "rear";
    case DriveLayout::kFront: return "front";
    case DriveLayout::kAll: return "all";
  }
  return "?";
}

const char* ToString(ModelFamily m) {
  switch (m) {
    case ModelFamily::kRigid: return "rigid";
    case ModelFamily::kThesis: return "thesis";
  }
  return "?";
}

const char* ToString(IntegratorKind i) {
  switch (i) {
    case IntegratorKind::kCvode: return "cvode";
    case IntegratorKind::kEuler: return "euler";
  }
  return "?";
}

const char* ToString(CvodeMethod m) {
  switch (m) {
    case CvodeMethod::kAdams: return "adams";
    case CvodeMethod::kBdf: return "bdf";
  }
  return "?";
}

const char* ToString(ImpactModel m) {
  switch (m) {
    case ImpactModel::kComplementarity: return "complementarity";
    case ImpactModel::kSimple: return "simple";
  }
  return "?";
}

const char* ToString(TractionTorque t) {
  switch (t) {
    case TractionTorque::kExact: return "exact";
    case TractionTorque::kSimple: return "simple";
  }
  return "?";
}

const char* ToString(ThesisInertia i) {
  switch (i) {
    case ThesisInertia::kBy7: return "by7";
    case ThesisInertia::kBox: return "box";
    case ThesisInertia::kGiven: return "given";
  }
  return "?";
}

}  // namespace stepsynth
