#include "mujoco/mjcf_export.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/model/rigid_model.hpp"
#include "io/xml_text.hpp"
#include "mujoco/mujoco_model.hpp"

namespace stepsynth::mujoco {

namespace {

/// Positive inertias below this are raised to it (MuJoCo rejects zero ones).
constexpr double kTinyInertia = 1e-12;
constexpr double kPinnedAxleHeight = 1.0;  ///< m, drop-test fixture

/// The base body without the two wheels: mass, COG and pitch inertia about
/// its own COG such that base + wheels have exactly M, (a_x, a_y) and I_G.
struct BaseWithoutWheels {
  double mass, cog_x, cog_z, inertia, wheel_mass, wheel_inertia;
};

BaseWithoutWheels SplitWheels(const Scenario& s, const MjcfOptions& o) {
  const Robot& rb = s.robot;
  BaseWithoutWheels b{};
  // The drivetrain's wheels when it gives a mass (both wheels of an axle are
  // one wheel in this planar model), else the small default share.
  const Drivetrain& dt = s.drivetrain;
  b.wheel_mass = dt.wheel_mass_kg > 0.0 ? dt.wheel_mass_kg : o.wheel_mass_fraction * rb.mass_kg;
  b.mass = rb.mass_kg - 2.0 * b.wheel_mass;
  b.cog_x = (rb.mass_kg * rb.cog_x_m - b.wheel_mass * rb.wheelbase_m) / b.mass;
  b.cog_z = rb.mass_kg * rb.cog_y_m / b.mass;
  auto sq = [](double x, double z) { return x * x + z * z; };
  b.inertia = rb.InertiaAboutCog() - b.mass * sq(b.cog_x - rb.cog_x_m, b.cog_z - rb.cog_y_m) -
              b.wheel_mass * sq(rb.cog_x_m, rb.cog_y_m) -
              b.wheel_mass * sq(rb.wheelbase_m - rb.cog_x_m, rb.cog_y_m);
  if (b.inertia <= 0.0 && rb.InertiaAboutCog() > 0.0) {
    throw std::invalid_argument(fmt::format(
        "export-mjcf: wheel_mass_fraction = {} leaves the base no pitch inertia (robot.inertia = {} kg m^2): "
        "use a smaller fraction",
        o.wheel_mass_fraction, rb.InertiaAboutCog()));
  }
  b.inertia = std::max(b.inertia, kTinyInertia);
  const double spin = dt.WheelInertia(rb.wheel_radius_m);
  b.wheel_inertia = spin > 0.0 ? spin : std::max(0.4 * b.wheel_mass * rb.wheel_radius_m * rb.wheel_radius_m, kTinyInertia);
  return b;
}

}  // namespace

double WheelTorqueEnvelope(const Drivetrain& dt) {
  double t = std::numeric_limits<double>::infinity();
  if (dt.stall_torque_nm) t = std::min(t, dt.gear_ratio * *dt.stall_torque_nm);
  if (dt.current_limit_a) t = std::min(t, dt.gear_ratio * *dt.torque_constant_nmpa * *dt.current_limit_a);
  return t;
}

namespace {

int DrivenWheelCount(DriveLayout d) { return d == DriveLayout::kAll ? 2 : 1; }
bool RearDriven(DriveLayout d) { return d != DriveLayout::kFront; }
bool FrontDriven(DriveLayout d) { return d != DriveLayout::kRear; }

std::string Header(const Scenario& s, const MjcfOptions& o) {
  return fmt::format(
      "<mujoco model=\"stepsynth {}\">\n"
      "  <!-- Written by stepsynth export-mjcf: the scenario's design, step and drive (see\n"
      "       docs/physics-crosscheck.md). Planar: base on slide x, slide z and a pitch hinge about -y\n"
      "       (joint angle = theta, front up > 0); SI units. The drive command is not in MJCF: the\n"
      "       velocity actuators track v_ref(t) / r_eff + theta_dot with v_ref = start_speed + the\n"
      "       integral of the acceleration knots in <custom>. -->\n"
      "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      "  <option timestep=\"{}\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"{}\" "
      "noslip_iterations=\"{}\" gravity=\"0 0 {}\"/>\n",
      XmlAttribute(s.name), o.timestep_s, o.impratio, o.noslip_iterations, -kGravity);
}

std::string Custom(const Scenario& s) {
  std::string knots;
  for (const auto& k : s.profile.knots()) {
    knots += fmt::format("{}{} {}", knots.empty() ? "" : " ", k.time_s, k.accel_mps2);
  }
  std::string out = "  <custom>\n";
  out += fmt::format("    <numeric name=\"stepsynth_start_speed\" data=\"{}\"/>\n", s.start_speed_mps);
  if (!knots.empty()) {
    out += fmt::format("    <numeric name=\"stepsynth_accel_knots\" data=\"{}\"/>\n", knots);
  }
  out += fmt::format("    <numeric name=\"stepsynth_duration\" data=\"{}\"/>\n", s.simulation.duration_s);
  return out + "  </custom>\n";
}

/// Integral of |a| over [0, t_end] for a piecewise-linear profile, bounded
/// from above (each interval by its larger end): what the drive can add to
/// the speed, m/s.
double AbsVelocityChangeBound(const AccelerationProfile& p, double t_end) {
  const auto& k = p.knots();
  if (k.empty()) return 0.0;
  double sum = std::abs(k.front().accel_mps2) * std::max(0.0, std::min(k.front().time_s, t_end));
  for (std::size_t i = 1; i < k.size() && k[i - 1].time_s < t_end; ++i) {
    const double dt = std::min(k[i].time_s, t_end) - k[i - 1].time_s;
    sum += std::max(std::abs(k[i - 1].accel_mps2), std::abs(k[i].accel_mps2)) * dt;
  }
  if (k.back().time_s < t_end) sum += std::abs(k.back().accel_mps2) * (t_end - k.back().time_s);
  return sum;
}

/// The step's top must hold the whole run: at least options.step_length_m,
/// and at least the distance the drive can take the robot in
/// simulation.duration (|v0| + the integral of |a|, times the duration;
/// a phased profile: its largest level over the whole run), plus a wheelbase.
double StepLength(const Scenario& s, const MjcfOptions& o) {
  const double t = s.simulation.duration_s;
  double dv = AbsVelocityChangeBound(s.profile, t);
  for (const DrivePhase& ph : s.drive_phases) dv = std::max(dv, ph.level.PeakAbsAcceleration() * t);
  const double reach = (std::abs(s.start_speed_mps) + dv) * t + 2.0 * s.robot.wheelbase_m;
  return std::max(o.step_length_m, reach);
}

std::string Terrain(const Scenario& s, const MjcfOptions& o) {
  std::string out = "  <worldbody>\n";
  out += fmt::format("    <geom name=\"{}\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"0\"/>\n",
                     names::kFloor);
  if (s.step.height_m > 0.0) {
    const double half_length = 0.5 * StepLength(s, o);
    const double half_height = 0.5 * s.step.height_m;
    out += fmt::format(
        "    <!-- the step: riser at x_s = {}, height H = {} -->\n"
        "    <geom name=\"{}\" type=\"box\" pos=\"{} 0 {}\" size=\"{} 0.5 {}\" contype=\"0\" conaffinity=\"0\" "
        "rgba=\"0.6 0.5 0.4 1\"/>\n",
        s.RiserX(), s.step.height_m, names::kStep, s.RiserX() + half_length, half_height, half_length,
        half_height);
  }
  return out;
}

std::string Wheel(const char* body, const char* joint, const char* tyre, double x, const Scenario& s,
                  const BaseWithoutWheels& b, bool driven) {
  // A driven axle's motor rotor, reflected through the gear: the hinge's
  // armature G^2 I_rotor (MuJoCo's own model of a geared rotor).
  const Drivetrain& dt = s.drivetrain;
  const double armature = driven ? dt.gear_ratio * dt.gear_ratio * dt.rotor_inertia_kgm2 : 0.0;
  const std::string armature_attr = armature > 0.0 ? fmt::format(" armature=\"{}\"", armature) : "";
  return fmt::format(
      "      <body name=\"{}\" pos=\"{} 0 0\">\n"
      "        <joint name=\"{}\" type=\"hinge\" axis=\"0 1 0\"{}/>\n"
      "        <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n"
      "        <geom name=\"{}\" type=\"sphere\" size=\"{}\" contype=\"0\" conaffinity=\"0\" rgba=\"0.1 0.1 0.1 1\"/>\n"
      "      </body>\n",
      body, x, joint, armature_attr, b.wheel_mass, b.wheel_inertia, b.wheel_inertia, b.wheel_inertia, tyre,
      s.robot.wheel_radius_m);
}

std::string SliderXml(const Scenario& s) {
  const Slider& sl = s.slider;
  const double inertia = std::max(sl.inertia_kgm2, kTinyInertia);
  std::string joint;
  if (!sl.locked) {
    // qpos = b_x - b_x0 = -delta along the rail, whose direction in the body
    // frame (x forward, z up) is (cos phi, 0, sin phi): "1 0 0" for a
    // horizontal rail. The joint spring is the slider spring; the friction
    // loss is the Coulomb force at the rail's static normal load m g cos phi
    // (MuJoCo's frictionloss is a constant force, not mu times the normal).
    joint = fmt::format(
        "        <joint name=\"{}\" type=\"slide\" axis=\"{} 0 {}\" stiffness=\"{}\" damping=\"{}\" springref=\"0\" "
        "frictionloss=\"{}\" limited=\"true\" range=\"{} {}\"/>\n",
        names::kJointSlider, std::cos(sl.inclination_rad), std::sin(sl.inclination_rad), sl.stiffness_npm,
        sl.damping_nspm, sl.rail_friction * sl.mass_kg * kGravity * std::cos(sl.inclination_rad),
        sl.rail_min_m - sl.rest_m,
        sl.rail_max_m - sl.rest_m);
  }
  return fmt::format(
      "      <body name=\"slider\" pos=\"{} 0 {}\">\n{}"
      "        <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n"
      "        <geom type=\"box\" size=\"0.01 0.01 0.01\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.2 0.2 1\"/>\n"
      "      </body>\n",
      sl.rest_m, sl.height_m, joint, sl.mass_kg, inertia, inertia, inertia);
}

std::string RobotXml(const Scenario& s, const MjcfOptions& o) {
  const BaseWithoutWheels b = SplitWheels(s, o);
  const double z0 = o.pin_rear_axle ? kPinnedAxleHeight : s.robot.wheel_radius_m;
  std::string joints;
  if (!o.pin_rear_axle) {
    joints += fmt::format("      <joint name=\"{}\" type=\"slide\" axis=\"1 0 0\"/>\n", names::kJointX);
    joints += fmt::format("      <joint name=\"{}\" type=\"slide\" axis=\"0 0 1\"/>\n", names::kJointZ);
    // Lateral freedom: without it the lateral friction rows have no Jacobian
    // and the noslip pass fills them with forces that use up the cone.
    joints += fmt::format("      <joint name=\"{}\" type=\"slide\" axis=\"0 1 0\"/>\n", names::kJointY);
  }
  joints += fmt::format("      <joint name=\"{}\" type=\"hinge\" axis=\"0 -1 0\"/>\n", names::kJointPitch);
  std::string out = fmt::format(
      "    <!-- the base robot: origin at the rear axle; M = {} kg with the wheels, I_G = {} kg m^2 -->\n"
      "    <body name=\"{}\" pos=\"0 0 {}\">\n{}"
      "      <inertial pos=\"{} 0 {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n"
      "      <geom type=\"box\" pos=\"{} 0 {}\" size=\"{} 0.02 {}\" contype=\"0\" conaffinity=\"0\" rgba=\"0.3 0.4 0.8 0.5\"/>\n",
      s.robot.mass_kg, s.robot.InertiaAboutCog(), names::kBase, z0, joints, b.cog_x, b.cog_z, b.mass, b.inertia,
      b.inertia, b.inertia, 0.5 * s.robot.wheelbase_m, 0.5 * s.robot.body_height_m, 0.5 * s.robot.wheelbase_m,
      0.5 * s.robot.body_height_m);
  out += Wheel("rear_wheel", names::kJointRearSpin, names::kRearTyre, 0.0, s, b, RearDriven(s.robot.drive));
  out += Wheel("front_wheel", names::kJointFrontSpin, names::kFrontTyre, s.robot.wheelbase_m, s, b,
               FrontDriven(s.robot.drive));
  out += SliderXml(s);
  return out + "    </body>\n  </worldbody>\n";
}

std::string Pair(const char* tyre, const char* surface, const Scenario& s, const MjcfOptions& o,
                 const TyreContact& c) {
  const double d = o.contact_impedance;
  const double mu = s.robot.tire_friction;
  return fmt::format(
      "    <pair geom1=\"{}\" geom2=\"{}\" condim=\"3\" friction=\"{} {} 0 0 0\" solref=\"{} {}\" "
      "solimp=\"{} {} 0.001 0.5 2\"/>\n",
      tyre, surface, mu, mu, c.solref[0], c.solref[1], d, d);
}

std::string Contacts(const Scenario& s, const MjcfOptions& o, const TyreContact& rear, const TyreContact& front) {
  std::string out = fmt::format(
      "  <!-- tyres: K = {} N/m, B = {} (rear) / {} (front) N s/m, solref = -(1 - d) diagApprox (K, B) -->\n"
      "  <contact>\n",
      rear.stiffness_npm, rear.damping_nspm, front.damping_nspm);
  for (const char* surface : {names::kFloor, names::kStep}) {
    if (surface == names::kStep && !(s.step.height_m > 0.0)) continue;
    out += Pair(names::kRearTyre, surface, s, o, rear);
    out += Pair(names::kFrontTyre, surface, s, o, front);
  }
  return out + "  </contact>\n";
}

std::string Actuators(const Scenario& s, const MjcfOptions& o) {
  const double kv = DriveGain(s, o);
  // The motor's torque envelope at the wheel (stall torque, current limit) as
  // the actuator's force range; its fall with speed is the runner's
  // (mujoco_run.cpp, LimitToMotor).
  const double envelope = WheelTorqueEnvelope(s.drivetrain);
  const std::string limit =
      std::isfinite(envelope) ? fmt::format(" forcelimited=\"true\" forcerange=\"{} {}\"", -envelope, envelope) : "";
  std::string out = "  <actuator>\n";
  if (RearDriven(s.robot.drive)) {
    out += fmt::format("    <velocity name=\"{}\" joint=\"{}\" kv=\"{}\"{}/>\n", names::kRearDrive,
                       names::kJointRearSpin, kv, limit);
  }
  if (FrontDriven(s.robot.drive)) {
    out += fmt::format("    <velocity name=\"{}\" joint=\"{}\" kv=\"{}\"{}/>\n", names::kFrontDrive,
                       names::kJointFrontSpin, kv, limit);
  }
  return out + "  </actuator>\n";
}

/// The initial state: at rest on the ground (or pinned), moving at the start
/// speed with rolling wheels; theta, delta and their rates from [initial].
std::string Keyframe(const Scenario& s, const MjcfOptions& o) {
  const InitialState& in = s.initial;
  const double v0 = o.pin_rear_axle ? 0.0 : s.start_speed_mps;
  const double spin = v0 / s.robot.wheel_radius_m + in.theta_dot_radps;  // relative to the body
  std::string qpos, qvel;
  if (!o.pin_rear_axle) {
    qpos = "0 0 0 ";  // the slide joints (x, z, y) move the base from its pos (rear axle at z0)
    qvel = fmt::format("{} 0 0 ", v0);
  }
  qpos += fmt::format("{} 0 0", in.theta_rad);
  qvel += fmt::format("{} {} {}", in.theta_dot_radps, spin, spin);
  if (!s.slider.locked) {
    qpos += fmt::format(" {}", -in.delta_m);
    qvel += fmt::format(" {}", -in.delta_dot_mps);
  }
  return fmt::format("  <keyframe>\n    <key name=\"{}\" qpos=\"{}\" qvel=\"{}\"/>\n  </keyframe>\n",
                     names::kInitialKey, qpos, qvel);
}

/// The tyre's stiffness and damping as a direct solref for its efc_diagApprox.
TyreContact Calibrated(double diag, const MjcfOptions& o) {
  TyreContact c;
  c.diag_approx = diag;
  c.stiffness_npm = o.tyre_stiffness_npm;
  c.damping_nspm = o.tyre_damping_ratio * 2.0 * std::sqrt(o.tyre_stiffness_npm / diag);
  const double scale = (1.0 - o.contact_impedance) * diag;
  c.solref[0] = -c.stiffness_npm * scale;
  c.solref[1] = -c.damping_nspm * scale;
  return c;
}

/// efc_diagApprox of the normal row of the contact between `tyre` and the
/// floor, or 0 if that tyre does not touch the floor at t = 0.
double FloorDiagApprox(const MujocoModel& mj, const char* tyre) {
  const int tyre_id = mj.Id(mjOBJ_GEOM, tyre);
  const int floor_id = mj.Id(mjOBJ_GEOM, names::kFloor);
  const mjData* d = mj.data();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool match = (c.geom1 == tyre_id && c.geom2 == floor_id) || (c.geom2 == tyre_id && c.geom1 == floor_id);
    if (match && c.efc_address >= 0) return d->efc_diagApprox[c.efc_address];
  }
  return 0.0;
}

}  // namespace

bool MjcfOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string message) {
    if (error) *error = std::move(message);
    return false;
  };
  if (!(tyre_stiffness_npm > 0.0) || !std::isfinite(tyre_stiffness_npm))
    return fail(fmt::format("tyre_stiffness = {} N/m: must be > 0 and finite", tyre_stiffness_npm));
  if (!(tyre_damping_ratio >= 0.0) || !std::isfinite(tyre_damping_ratio))
    return fail(fmt::format("tyre_damping_ratio = {}: must be >= 0 and finite", tyre_damping_ratio));
  if (!(contact_impedance >= 1e-4 && contact_impedance <= 0.5))
    return fail(fmt::format("contact_impedance = {}: must be in [1e-4, 0.5]", contact_impedance));
  if (!(timestep_s > 0.0 && timestep_s <= 1e-2))
    return fail(fmt::format("timestep = {} s: must be in (0, 0.01]", timestep_s));
  if (noslip_iterations < 0 || noslip_iterations > 1000)
    return fail(fmt::format("noslip_iterations = {}: must be in [0, 1000]", noslip_iterations));
  if (!(drive_time_constant_s > 0.0) || !std::isfinite(drive_time_constant_s))
    return fail(fmt::format("drive_time_constant = {} s: must be > 0 and finite", drive_time_constant_s));
  if (!(drive_feedforward >= 0.0 && drive_feedforward <= 2.0))
    return fail(fmt::format("drive_feedforward = {}: must be in [0, 2]", drive_feedforward));
  if (!(wheel_mass_fraction > 0.0 && wheel_mass_fraction < 0.25))
    return fail(fmt::format("wheel_mass_fraction = {}: must be in (0, 0.25)", wheel_mass_fraction));
  if (!(impratio > 0.0 && impratio <= 1.0))
    return fail(fmt::format("impratio = {}: must be in (0, 1]", impratio));
  if (!(step_length_m > 0.0) || !std::isfinite(step_length_m))
    return fail(fmt::format("step_length = {} m: must be > 0 and finite", step_length_m));
  return true;
}

double DriveTimeConstant(const Scenario& s, const MjcfOptions& o) {
  return s.drivetrain.servo_time_constant_s.value_or(o.drive_time_constant_s);
}

double DriveGain(const Scenario& s, const MjcfOptions& o) {
  const double r = s.robot.wheel_radius_m;
  return (s.robot.mass_kg + s.slider.mass_kg) * r * r / (DrivenWheelCount(s.robot.drive) * DriveTimeConstant(s, o));
}

std::string WriteMjcf(const Scenario& scenario, const MjcfOptions& options, const TyreContact& rear,
                      const TyreContact& front) {
  return Header(scenario, options) + Custom(scenario) + Terrain(scenario, options) + RobotXml(scenario, options) +
         Contacts(scenario, options, rear, front) + Actuators(scenario, options) + Keyframe(scenario, options) +
         "</mujoco>\n";
}

MjcfExport ExportMjcf(const Scenario& scenario, const MjcfOptions& options) {
  Validate(scenario);
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("export-mjcf: " + error);
  MjcfExport out;
  out.drive_gain = DriveGain(scenario, options);
  if (options.pin_rear_axle) {
    // No contact in the fixture: the tyre constants only need to be valid.
    out.rear = out.front = Calibrated(1.0 / (scenario.robot.mass_kg + scenario.slider.mass_kg), options);
  } else {
    // Calibration: any valid solref; only efc_diagApprox is read.
    TyreContact guess;
    guess.solref[0] = 0.002;
    guess.solref[1] = 1.0;
    const MujocoModel first = MujocoModel::FromXml(WriteMjcf(scenario, options, guess, guess));
    // Sink the wheels slightly so both floor contacts exist at t = 0.
    first.ResetToKey(names::kInitialKey);
    first.data()->qpos[first.model()->jnt_qposadr[first.Id(mjOBJ_JOINT, names::kJointZ)]] -= 1e-6;
    mj_forward(first.model(), first.data());
    double rear = FloorDiagApprox(first, names::kRearTyre);
    double front = FloorDiagApprox(first, names::kFrontTyre);
    // A wheel in the air at t = 0 (initial.theta != 0) takes the other's
    // value; with neither, the whole robot's 1 / (M + m).
    const double fallback = 1.0 / (scenario.robot.mass_kg + scenario.slider.mass_kg);
    if (rear <= 0.0) rear = front > 0.0 ? front : fallback;
    if (front <= 0.0) front = rear;
    out.rear = Calibrated(rear, options);
    out.front = Calibrated(front, options);
  }
  out.xml = WriteMjcf(scenario, options, out.rear, out.front);
  MujocoModel::FromXml(out.xml);  // the final model must compile too
  return out;
}

}  // namespace stepsynth::mujoco
