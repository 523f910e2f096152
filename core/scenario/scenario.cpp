#include "core/scenario/scenario.hpp"

#include "core/scenario/scenario_schema.hpp"

#include <cmath>
#include <tuple>
#include <utility>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace stepsynth {

double Robot::InertiaAboutCog() const {
  if (inertia_kgm2) return *inertia_kgm2;
  return mass_kg * (wheelbase_m * wheelbase_m + body_height_m * body_height_m) / 12.0;
}

namespace {

/// Collects the problems of one scenario in file order.
class Checker {
 public:
  std::vector<FieldError> errors;

  void Add(std::string key, std::string message) {
    errors.push_back({std::move(key), std::move(message)});
  }
  /// "slider.mass = -1 kg: must be > 0".
  void Fail(std::string_view key, double value, std::string_view unit, std::string_view requirement) {
    Add(std::string(key), unit.empty() ? fmt::format("{} = {:.6g}: {}", key, value, requirement)
                                       : fmt::format("{} = {:.6g} {}: {}", key, value, unit, requirement));
  }
  /// A number against its table range; false if it failed.
  bool Number(std::string_view key, double v, const FieldSpec& f) {
    const char* unit = SiUnit(f.dimension);
    if (!std::isfinite(v)) {
      // A field with a stated range says it too.
      Fail(key, v, unit, f.range.text ? fmt::format("must be a finite number; {}", f.range.text) : "must be a finite number");
      return false;
    }
    if (!f.range.Contains(v)) {
      Fail(key, v, unit, RangeRequirement(f.range, v, unit));
      return false;
    }
    return true;
  }
  void Field(const FieldSpec& f, const Scenario& s);
};

void Checker::Field(const FieldSpec& f, const Scenario& s) {
  switch (f.kind) {
    case FieldKind::kQuantity: Number(f.key, *f.read_number(s), f); break;
    case FieldKind::kOptionalQuantity:
      if (const auto& v = *f.read_optional(s)) Number(f.key, *v, f);
      break;
    case FieldKind::kPair:
      Number(fmt::format("{}[0]", f.key), *f.read_number(s), f);
      Number(fmt::format("{}[1]", f.key), *f.read_second(s), f);
      break;
    case FieldKind::kInteger: {
      const long long v = f.get_integer(s);
      if (!f.range.Contains(static_cast<double>(v))) {
        Add(std::string(f.key), fmt::format("{} = {}: {}", f.key, v,
                                            RangeRequirement(f.range, static_cast<double>(v), "")));
      }
      break;
    }
    default: break;  // strings, booleans and enums hold no wrong value; knots below
  }
}

constexpr double kMassRatioMin = 1e-4;   // slider.mass / robot.mass
constexpr double kMassRatioMax = 1e4;
constexpr double kMaxKnotAccel = 1e4;    // m/s^2, |a| of every profile knot

constexpr double kMinMass = 1e-6;        // kg: the physical lower bound of robot.mass and slider.mass

void CheckSlider(Checker& c, const Scenario& s) {
  const Slider& sl = s.slider;
  // Physical lower bounds (a denormal mass passes "> 0" and makes every
  // ratio infinite); the schema's own range reports non-finite values.
  bool masses_finite = true;
  for (const auto& [key, mass] : {std::pair{"robot.mass", s.robot.mass_kg}, std::pair{"slider.mass", sl.mass_kg}}) {
    masses_finite = masses_finite && std::isfinite(mass) && mass > 0.0;
    if (mass > 0.0 && mass < kMinMass) {
      c.Add(key, fmt::format("{} = {:.6g} kg: below the physical lower bound {:g} kg", key, mass, kMinMass));
    }
  }
  const double ratio = sl.mass_kg / s.robot.mass_kg;
  if (masses_finite && !(ratio >= kMassRatioMin && ratio <= kMassRatioMax)) {
    c.Add("slider.mass", fmt::format("slider.mass = {:.6g} kg: is {:.3g} times robot.mass = {:.6g} kg; "
                                     "the ratio must be in [{:g}, {:g}]",
                                     sl.mass_kg, ratio, s.robot.mass_kg, kMassRatioMin, kMassRatioMax));
  }
  if (!(sl.rail_min_m < sl.rail_max_m)) {
    c.Add("slider.rail", fmt::format("slider.rail = [{:.6g}, {:.6g}] m: the rear stop rail[0] must be < "
                                     "the front stop rail[1]",
                                     sl.rail_min_m, sl.rail_max_m));
  } else if (sl.rest_m < sl.rail_min_m || sl.rest_m > sl.rail_max_m) {
    c.Add("slider.rest", fmt::format("slider.rest = {:.6g} m: must be within slider.rail = [{:.6g}, {:.6g}] m",
                                     sl.rest_m, sl.rail_min_m, sl.rail_max_m));
  }
  // The thesis's equations have a horizontal rail; reproducing them with an
  // inclined one would be a model the thesis never wrote.
  if (s.simulation.model == ModelFamily::kThesis && sl.inclination_rad != 0.0) {
    c.Add("slider.inclination", fmt::format("slider.inclination = {:.6g} rad: must be 0 with simulation.model = "
                                            "\"thesis\" (the thesis's rail is horizontal); use the rigid model",
                                            sl.inclination_rad));
  }
}

void CheckStep(Checker& c, const Scenario& s) {
  const Step& st = s.step;
  const Robot& r = s.robot;
  if (st.height_m > 0.0 && st.height_m < r.wheel_radius_m) {
    c.Add("step.height", fmt::format(
        "step.height = {:.6g} m: lower than robot.wheel_radius = {:.6g} m; the wheels roll over such a "
        "step and the rigid model does not cover it (use step.height = 0 for flat ground or a "
        "step at least as tall as the wheel radius)",
        st.height_m, r.wheel_radius_m));
  }
  // gap = 0 starts the front wheel touching the riser face: a contact the
  // start (both wheels on the ground before the step) does not have, and a
  // guard that is exactly zero at t = 0, which the integrators do not report
  // (the wheel would pass through the riser).
  if (st.height_m > 0.0 && st.gap_m == 0.0) {
    c.Add("step.gap", fmt::format(
        "step.gap = 0 m: the front wheel would start touching the riser of the {:.6g} m step; the run "
        "starts on the ground before the step, so step.gap must be > 0",
        st.height_m));
  }
  if (st.height_m >= r.wheelbase_m) {
    c.Add("step.height", fmt::format(
        "step.height = {:.6g} m: must be < robot.wheelbase = {:.6g} m; the front wheel cannot get on "
        "top of a step as tall as the wheelbase",
        st.height_m, r.wheelbase_m));
  }
}

void CheckProfile(Checker& c, const Scenario& s) {
  const auto& knots = s.profile.knots();
  for (size_t i = 0; i < knots.size(); ++i) {
    if (!(std::abs(knots[i].accel_mps2) <= kMaxKnotAccel)) {
      c.Add(fmt::format("profile.knots[{}]", i),
            fmt::format("profile.knots[{}] = ({:.6g} s, {:.6g} m/s^2): the acceleration must be within "
                        "+-{:g} m/s^2",
                        i, knots[i].time_s, knots[i].accel_mps2, kMaxKnotAccel));
    }
  }
  for (DrivePhaseError& e : CheckDrivePhases(s.drive_phases)) c.Add(std::move(e.key), std::move(e.message));
  for (size_t i = 0; i < s.drive_phases.size(); ++i)
    for (const auto& k : s.drive_phases[i].level.knots())
      if (!(std::abs(k.accel_mps2) <= kMaxKnotAccel))
        c.Add(fmt::format("profile.phases[{}].accel", i),
              fmt::format("profile.phases[{}].accel = {:.6g} m/s^2: must be within +-{:g} m/s^2", i, k.accel_mps2,
                          kMaxKnotAccel));
  if (!s.drive_phases.empty() && !knots.empty())
    c.Add("profile.phases", "profile.phases: give phases or knots (or the template), not both");
  if (!s.drive_phases.empty() && s.simulation.model == ModelFamily::kThesis)
    c.Add("profile.phases", "profile.phases: supported by simulation.model = \"rigid\" only");
  if (s.simulation.model == ModelFamily::kThesis && s.start_speed_mps < 0.0) {
    c.Fail("profile.start_speed", s.start_speed_mps, "m/s",
           "must be >= 0 with simulation.model = \"thesis\" (its pop-up trigger assumes the robot "
           "drives towards the step)");
  }
}

void CheckInitial(Checker& c, const Scenario& s) {
  const Slider& sl = s.slider;
  const InitialState& in = s.initial;
  const double b_x = sl.rest_m - in.delta_m;
  if (std::isfinite(b_x) && (b_x < sl.rail_min_m || b_x > sl.rail_max_m)) {
    c.Add("initial.delta", fmt::format(
        "initial.delta = {:.6g} m: puts the slider at b_x = rest - delta = {:.6g} m, outside "
        "slider.rail = [{:.6g}, {:.6g}] m; delta must be in [{:.6g}, {:.6g}] m",
        in.delta_m, b_x, sl.rail_min_m, sl.rail_max_m, sl.DeltaAtFrontStop(), sl.DeltaAtRearStop()));
  }
  // The slider's contact at t = 0 must be one it can have: a welded slider
  // does not move on its rail, and a slider on an end stop cannot be moving
  // into it (that is an impact at t = 0, whose outcome the run would hide by
  // zeroing the speed).
  if (sl.locked && in.delta_dot_mps != 0.0) {
    c.Add("initial.delta_dot", fmt::format(
        "initial.delta_dot = {:.6g} m/s: slider.locked = true welds the slider to the body; its rail speed "
        "must be 0",
        in.delta_dot_mps));
  } else if (!sl.locked && std::isfinite(b_x)) {
    // The same test as the run's start (core/sim/rigid_run.cpp SetInitialState).
    const bool at_rear = in.delta_m >= sl.DeltaAtRearStop(), at_front = in.delta_m <= sl.DeltaAtFrontStop();
    if ((at_rear && in.delta_dot_mps > 0.0) || (at_front && in.delta_dot_mps < 0.0)) {
      c.Add("initial.delta_dot", fmt::format(
          "initial.delta_dot = {:.6g} m/s: the slider starts on its {} end stop (b_x = {:.6g} m) moving into "
          "it; start it off the stop, or at rest or moving away from it (delta_dot {} 0)",
          in.delta_dot_mps, at_rear ? "rear" : "front", b_x, at_rear ? "<=" : ">="));
    }
  }
  // A start beyond a flip limit would end (or, through a landing reset, be
  // snapped back) at t = 0: it is no run of the robot.
  const SimulationOptions& o = s.simulation;
  if (std::isfinite(in.theta_rad) && !(in.theta_rad < o.tip_limit_rad && in.theta_rad > -o.nose_limit_rad)) {
    c.Add("initial.theta", fmt::format(
        "initial.theta = {:.6g} rad ({:.4g} deg): must be strictly inside the flip limits "
        "(-simulation.nose_limit, simulation.tip_limit) = ({:.4g}, {:.4g}) deg",
        in.theta_rad, in.theta_rad * 180.0 / std::numbers::pi, -o.nose_limit_rad * 180.0 / std::numbers::pi,
        o.tip_limit_rad * 180.0 / std::numbers::pi));
  }
}

void CheckSimulation(Checker& c, const Scenario& s) {
  const SimulationOptions& o = s.simulation;
  if (o.dt_s > o.duration_s) {
    c.Fail("simulation.dt", o.dt_s, "s", fmt::format("must be <= simulation.duration = {:.6g} s", o.duration_s));
  }
  const double samples = o.sample_rate_hz * o.duration_s;
  if (samples > static_cast<double>(o.max_samples)) {
    c.Add("simulation.sample_rate", fmt::format(
        "simulation.sample_rate = {:.6g} Hz: with simulation.duration = {:.6g} s gives {:.4g} samples, "
        "more than simulation.max_samples = {}; lower the rate or raise max_samples",
        o.sample_rate_hz, o.duration_s, samples, o.max_samples));
  }
}

/// simulation.corner_landing = "compliant": the combinations its tyre force
/// is not modelled with (docs/model.md section 9, "A compliant corner landing").
void CheckCornerLanding(Checker& c, const Scenario& s) {
  const SimulationOptions& o = s.simulation;
  if (o.corner_landing != CornerLandingLaw::kCompliant) return;
  const char* key = "simulation.corner_landing";
  if (o.model != ModelFamily::kRigid)
    c.Add(key, "simulation.corner_landing = \"compliant\": supported by simulation.model = \"rigid\" only");
  if (o.corner_restitution != 0.0)
    c.Add(key, fmt::format("simulation.corner_landing = \"compliant\": needs simulation.corner_restitution = 0 "
                           "(got {:.6g}; the compliant tyre's damping sets the rebound)",
                           o.corner_restitution));
  if (o.corner_landing_drive != CornerLandingDrive::kFree)
    c.Add(key, "simulation.corner_landing = \"compliant\": needs simulation.corner_landing_drive = \"free\" (the "
               "compliant tyre's friction already acts against the drive's rims)");
  if (s.robot.traction != Traction::kRolling)
    c.Add(key, "simulation.corner_landing = \"compliant\": not modelled with robot.traction = \"slip\"; use "
               "robot.traction = \"rolling\"");
  const Drivetrain& dt = s.drivetrain;
  if (dt.WheelInertia(s.robot.wheel_radius_m) != 0.0 || dt.rotor_inertia_kgm2 != 0.0)
    c.Add(key, "simulation.corner_landing = \"compliant\": not modelled with spinning wheels or rotors "
               "(drivetrain.wheel_mass, drivetrain.rotor_inertia: the tyre's friction would have to spin them up); "
               "use massless wheels");
}

void CheckThesis(Checker& c, const Scenario& s) {
  const ThesisOptions& th = s.thesis;
  // The thesis model's tire springs carry the whole weight: compressed by more
  // than the wheel radius, its geometry (asin of the deflections) has no value
  // and the first right-hand side fails (a 100 kg slider on the final robot).
  const double deflection = (s.robot.mass_kg + s.slider.mass_kg) * 9.80665 / (2.0 * th.tire_stiffness_npm);
  if (s.simulation.model == ModelFamily::kThesis && th.tire_compliance && std::isfinite(deflection) &&
      !(deflection < s.robot.wheel_radius_m)) {
    c.Add("thesis.tire_stiffness", fmt::format(
        "thesis.tire_stiffness = {:.6g} N/m: the static tire deflection (robot.mass + slider.mass) g / "
        "(2 tire_stiffness) = {:.4g} m is not below robot.wheel_radius = {:.4g} m; the thesis model's tire "
        "springs cannot carry this robot (raise thesis.tire_stiffness)",
        th.tire_stiffness_npm, deflection, s.robot.wheel_radius_m));
  }
  if (th.inertia == ThesisInertia::kGiven && !(th.inertia_rear_kgm2 && th.inertia_front_kgm2)) {
    c.Add("thesis.inertia", "thesis.inertia = \"given\": needs both thesis.inertia_rear and thesis.inertia_front");
  }
  // The parallel-axis theorem: a body's inertia about an axle is at least its
  // mass times its COG's squared distance from that axle.
  const Robot& r = s.robot;
  const double ay2 = r.cog_y_m * r.cog_y_m;
  const double least_rear = r.mass_kg * (r.cog_x_m * r.cog_x_m + ay2);
  const double least_front = r.mass_kg * ((r.wheelbase_m - r.cog_x_m) * (r.wheelbase_m - r.cog_x_m) + ay2);
  for (const auto& [key, value, least, axle] :
       {std::tuple{"thesis.inertia_rear", th.inertia_rear_kgm2, least_rear, "rear"},
        std::tuple{"thesis.inertia_front", th.inertia_front_kgm2, least_front, "front"}}) {
    if (th.inertia == ThesisInertia::kGiven && value && std::isfinite(least) && *value < least) {
      c.Add(key, fmt::format("{} = {:.6g} kg m^2: below the parallel-axis minimum robot.mass x (the COG's distance "
                             "from the {} axle)^2 = {:.6g} kg m^2",
                             key, *value, axle, least));
    }
  }
}

/// The drivetrain's relations: the limits that need each other, and the
/// models and traction laws it is not modelled with (docs/model.md section 10).
void CheckDrivetrain(Checker& c, const Scenario& s) {
  const Drivetrain& dt = s.drivetrain;
  if (dt.free_speed_radps && !dt.stall_torque_nm)
    c.Add("drivetrain.free_speed", "drivetrain.free_speed: needs drivetrain.stall_torque (the torque-speed line "
                                   "runs from the stall torque at rest to 0 at the free speed)");
  if (dt.current_limit_a.has_value() != dt.torque_constant_nmpa.has_value()) {
    const char* given = dt.current_limit_a ? "drivetrain.current_limit" : "drivetrain.torque_constant";
    const char* other = dt.current_limit_a ? "drivetrain.torque_constant" : "drivetrain.current_limit";
    c.Add(given, fmt::format("{}: needs {} (the current limit caps the torque at torque_constant * "
                             "current_limit)", given, other));
  }
  if (std::isfinite(dt.wheel_mass_kg) && !(2.0 * dt.wheel_mass_kg < s.robot.mass_kg))
    c.Fail("drivetrain.wheel_mass", dt.wheel_mass_kg, "kg",
           fmt::format("both axles' wheels (2 wheel_mass = {:.6g} kg) must weigh less than robot.mass = {:.6g} kg, "
                       "which includes them",
                       2.0 * dt.wheel_mass_kg, s.robot.mass_kg));
  const bool ideal = dt.IsIdeal(s.robot.wheel_radius_m);
  if (!ideal && s.simulation.model == ModelFamily::kThesis)
    c.Add("drivetrain", "drivetrain: supported by simulation.model = \"rigid\" only (the thesis's equations "
                        "have massless wheels and an ideal drive)");
  if (dt.TorqueLimited() && s.robot.traction == Traction::kSlip)
    c.Add("drivetrain.stall_torque",
          "drivetrain: a motor torque limit is not modelled with robot.traction = \"slip\" (the slip model's "
          "rims follow the profile's speed); use robot.traction = \"rolling\" or no torque limit");
  if (dt.Servo() && s.robot.traction == Traction::kSlip)
    c.Add("drivetrain.servo_time_constant",
          "drivetrain.servo_time_constant: not modelled with robot.traction = \"slip\" (that drive is already a "
          "stiff speed servo whose tyres slide); use robot.traction = \"rolling\"");
  if (dt.Servo() && !s.drive_phases.empty())
    c.Add("drivetrain.servo_time_constant",
          "drivetrain.servo_time_constant: not modelled with a phased drive (profile.phases): the servo's reference "
          "speed needs a clock-timed profile");
}

}  // namespace

std::vector<FieldError> CheckScenario(const Scenario& s) {
  Checker c;
  std::string_view section;
  auto relations = [&](std::string_view done) {
    if (done == "slider") CheckSlider(c, s);
    if (done == "step") CheckStep(c, s);
    if (done == "profile") CheckProfile(c, s);
    if (done == "initial") CheckInitial(c, s);
    if (done == "simulation") CheckSimulation(c, s);
    if (done == "thesis") CheckThesis(c, s);
    if (done == "drivetrain") CheckDrivetrain(c, s), CheckCornerLanding(c, s);
  };
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.Section() != section) {
      relations(section);
      section = f.Section();
    }
    c.Field(f, s);
  }
  relations(section);
  return c.errors;
}

bool IsValid(const Scenario& s, FieldError* error) {
  std::vector<FieldError> errors = CheckScenario(s);
  if (errors.empty()) return true;
  if (error != nullptr) *error = std::move(errors.front());
  return false;
}

void Validate(const Scenario& s) {
  FieldError error;
  if (!IsValid(s, &error)) throw ScenarioError(std::move(error));
}

}  // namespace stepsynth
