#include "core/scenario/scenario_schema.hpp"

#include <numbers>

#include <fmt/format.h>

namespace stepsynth {
namespace {

using D = Dimension;
constexpr double kInf = 1e300;
constexpr double kHalfPi = std::numbers::pi / 2.0;

// Absolute windows: beyond these a run has no physical meaning and
// the integrator only burns time. Relative windows are cross checks in scenario.cpp.
constexpr double kMaxLength = 100.0;        // m
constexpr double kMaxMass = 1e4;            // kg
constexpr double kMaxInertia = 1e4;         // kg m^2
constexpr double kMaxStiffness = 1e7;       // N/m
constexpr double kMaxDamping = 1e5;         // N s/m
constexpr double kMaxFriction = 10.0;       // coefficient
constexpr double kMaxSpeed = 100.0;         // m/s
constexpr double kMaxRate = 1000.0;         // rad/s
constexpr double kMaxTime = 1e5;            // s
constexpr double kMinStep = 1e-9;           // s, smallest integration step
constexpr double kMinTolerance = 1e-14;     // CVODE tolerances

constexpr FieldRange Positive(double max) { return {0.0, max, true, false}; }
constexpr FieldRange NonNegative(double max) { return {0.0, max, false, false}; }
constexpr FieldRange Symmetric(double max) { return {-max, max, false, false}; }
constexpr FieldRange Between(double min, double max) { return {min, max, false, false}; }

/// An entry without member access (the caller sets the accessor).
FieldSpec Make(std::string_view key, FieldKind kind, D dim, const char* def, const char* doc,
               FieldRange range = {}, bool required = false) {
  FieldSpec f;
  f.key = key;
  f.kind = kind;
  f.dimension = dim;
  f.default_text = def;
  f.doc = doc;
  f.range = range;
  f.required = required;
  return f;
}

// A member's two accessors, from one path: to write it, and to read it from a
// const Scenario (FieldSpec's Read* functions).
#define NUM(path) \
  [](Scenario& s) -> double* { return &s.path; }, [](const Scenario& s) -> const double* { return &s.path; }
#define OPT(path)                                                 \
  [](Scenario& s) -> std::optional<double>* { return &s.path; }, \
      [](const Scenario& s) -> const std::optional<double>* { return &s.path; }
#define FLAG(path) \
  [](Scenario& s) -> bool* { return &s.path; }, [](const Scenario& s) -> const bool* { return &s.path; }

template <class T>
using Mutable = T* (*)(Scenario&);
template <class T>
using Reader = const T* (*)(const Scenario&);

FieldSpec Quantity(std::string_view key, D dim, Mutable<double> member, Reader<double> reader, const char* def,
                   const char* doc, FieldRange range, bool required = false) {
  FieldSpec f = Make(key, FieldKind::kQuantity, dim, def, doc, range, required);
  f.number = member;
  f.read_number = reader;
  return f;
}
FieldSpec Optional(std::string_view key, D dim, Mutable<std::optional<double>> member,
                   Reader<std::optional<double>> reader, const char* def, const char* doc, FieldRange range) {
  FieldSpec f = Make(key, FieldKind::kOptionalQuantity, dim, def, doc, range);
  f.optional = member;
  f.read_optional = reader;
  return f;
}
FieldSpec Pair(std::string_view key, Mutable<double> first, Reader<double> read_first, Mutable<double> second,
               Reader<double> read_second, const char* def, const char* doc, FieldRange range, bool required) {
  FieldSpec f = Make(key, FieldKind::kPair, D::kLength, def, doc, range, required);
  f.number = first;
  f.read_number = read_first;
  f.second = second;
  f.read_second = read_second;
  return f;
}
FieldSpec Bool(std::string_view key, Mutable<bool> member, Reader<bool> reader, const char* def, const char* doc) {
  FieldSpec f = Make(key, FieldKind::kBool, D::kDimensionless, def, doc);
  f.flag = member;
  f.read_flag = reader;
  return f;
}
FieldSpec Template(std::string_view key, D dim, const char* def, const char* doc, FieldRange range) {
  return Make(key, FieldKind::kTemplate, dim, def, doc, range);
}

/// An enum member whose values are 0..count-1, named by ToString.
template <class E>
FieldSpec Enum(std::string_view key, int (*get)(const Scenario&), void (*set)(Scenario&, int), const char* def,
               const char* doc) {
  FieldSpec f = Make(key, FieldKind::kEnum, D::kDimensionless, def, doc);
  f.get_enum = get;
  f.set_enum = set;
  for (const char* name : EnumNames(E{})) f.enum_names.emplace_back(name);
  return f;
}
#define ENUM(E, path, key, def, doc)                                                      \
  Enum<E>(key, [](const Scenario& s) { return static_cast<int>(s.path); },                 \
          [](Scenario& s, int v) { s.path = static_cast<E>(v); }, def, doc)

FieldSpec Integer(std::string_view key, long long (*get)(const Scenario&),
                  void (*set)(Scenario&, long long), const char* def, const char* doc,
                  FieldRange range) {
  FieldSpec f = Make(key, FieldKind::kInteger, D::kDimensionless, def, doc, range);
  f.get_integer = get;
  f.set_integer = set;
  return f;
}
#define INTEGER(T, path, key, def, doc, range)                                            \
  Integer(key, [](const Scenario& s) { return static_cast<long long>(s.path); },        \
             [](Scenario& s, long long v) { s.path = static_cast<T>(v); }, def, doc, range)

void AddRobotAndSlider(std::vector<FieldSpec>& t) {
  FieldSpec name = Make("name", FieldKind::kString, D::kDimensionless, "\"unnamed\"", "scenario name");
  name.text = [](Scenario& s) { return &s.name; };
  name.read_text = [](const Scenario& s) { return &s.name; };
  t.push_back(name);

  // [robot]
  t.push_back(Quantity("robot.mass", D::kMass, NUM(robot.mass_kg), "required", "M, the base robot without the slider", Positive(kMaxMass), true));
  t.push_back(Quantity("robot.wheelbase", D::kLength, NUM(robot.wheelbase_m), "required", "L, rear axle to front axle", Positive(kMaxLength), true));
  t.push_back(Quantity("robot.wheel_radius", D::kLength, NUM(robot.wheel_radius_m), "required", "r, both axles", Positive(kMaxLength), true));
  t.push_back(Pair("robot.cog", NUM(robot.cog_x_m), NUM(robot.cog_y_m), "required", "[a_x, a_y], base COG from the rear axle", Symmetric(kMaxLength), true));
  t.push_back(Quantity("robot.height", D::kLength, NUM(robot.body_height_m), "2 a_y", "h, body box (drawing, default inertia)", Positive(kMaxLength)));
  t.push_back(Optional("robot.inertia", D::kInertia, OPT(robot.inertia_kgm2), "box M (L^2 + h^2) / 12", "about the base's own COG", Positive(kMaxInertia)));
  t.push_back(ENUM(DriveLayout, robot.drive, "robot.drive", "\"rear\"", "the driven wheels"));
  t.push_back(Quantity("robot.tire_friction", D::kDimensionless, NUM(robot.tire_friction), "0.8", "mu tire/ground, for the traction margin", Positive(kMaxFriction)));
  t.push_back(ENUM(Traction, robot.traction, "robot.traction", "\"rolling\"", "driven tyres in the continuous phases: \"rolling\" (ideal traction, the profile always obeyed) or \"slip\" (Coulomb: they slide at mu N once the profile needs more)"));

  // [slider]
  t.push_back(Quantity("slider.mass", D::kMass, NUM(slider.mass_kg), "required", "m", Positive(kMaxMass), true));
  t.push_back(Quantity("slider.stiffness", D::kStiffness, NUM(slider.stiffness_npm), "required", "k", NonNegative(kMaxStiffness), true));
  t.push_back(Quantity("slider.damping", D::kDamping, NUM(slider.damping_nspm), "1 N s/m", "b", NonNegative(kMaxDamping)));
  t.push_back(Quantity("slider.rail_friction", D::kDimensionless, NUM(slider.rail_friction), "0.005", "Coulomb mu slider/rail", NonNegative(kMaxFriction)));
  t.push_back(Quantity("slider.rest", D::kLength, NUM(slider.rest_m), "required", "b_x0, spring unstretched", Symmetric(kMaxLength), true));
  t.push_back(Quantity("slider.height", D::kLength, NUM(slider.height_m), "required", "b_y, rail above the axle line", Symmetric(kMaxLength), true));
  t.push_back(Pair("slider.rail", NUM(slider.rail_min_m), NUM(slider.rail_max_m), "[-wheelbase, 2 wheelbase]", "end stops on b_x (along the rail)", Symmetric(kMaxLength), false));
  t.push_back(Quantity("slider.inclination", D::kAngle, NUM(slider.inclination_rad), "0", "phi, the rail's angle to the body's x axis, positive rising toward the front", {-kHalfPi, kHalfPi, true, true, "must be in (-90, 90) deg (-pi/2, pi/2) rad: a rail at 90 deg or beyond is no rail that runs front to back"}));
  t.push_back(Quantity("slider.inertia", D::kInertia, NUM(slider.inertia_kgm2), "0", "about its own centre", NonNegative(kMaxInertia)));
  t.push_back(Bool("slider.locked", FLAG(slider.locked), "false", "welded at rest to the body"));
  t.push_back(Quantity("slider.stop_restitution", D::kDimensionless, NUM(slider.stop_restitution), "0 (plastic)", "restitution at an end stop", {0.0, 1.0, false, false, "must be in [0, 1]"}));

}

void AddStepProfileAndInitial(std::vector<FieldSpec>& t) {
  // [step]
  t.push_back(Quantity("step.height", D::kLength, NUM(step.height_m), "1.625 in (0.041275 m)", "H, 0 = flat ground", NonNegative(kMaxLength)));
  t.push_back(Quantity("step.gap", D::kLength, NUM(step.gap_m), "0.6 m", "front wheel's foremost point to the riser at t = 0", NonNegative(kMaxLength)));

  // [profile]
  t.push_back(Quantity("profile.start_speed", D::kSpeed, NUM(start_speed_mps), "0.2 m/s", "forward speed at t = 0", Symmetric(kMaxSpeed)));
  t.push_back(Make("profile.knots", FieldKind::kKnots, D::kAcceleration, "(knots or template)", "[[time, acceleration], ...], piecewise linear"));
  t.push_back(Make("profile.phases", FieldKind::kPhases, D::kAcceleration, "(knots, template or phases)", "drive phases ended by sensed triggers"));
  t.push_back(Template("profile.accel", D::kAcceleration, "required with the template", "first level (signed)", Symmetric(kMaxSpeed * 100)));
  t.push_back(Template("profile.accel_time", D::kTime, "required with the template", "duration of the first level", Positive(kMaxTime)));
  t.push_back(Template("profile.brake", D::kAcceleration, "required with the template", "braking deceleration, a magnitude: the level is -brake", NonNegative(kMaxSpeed * 100)));
  t.push_back(Template("profile.brake_time", D::kTime, "required with the template", "duration of the braking", Positive(kMaxTime)));
  t.push_back(Template("profile.after", D::kAcceleration, "0", "held after the braking (signed)", Symmetric(kMaxSpeed * 100)));
  t.push_back(Template("profile.after_time", D::kTime, "(to the end)", "duration of `after`, then coast at 0", Positive(kMaxTime)));
  t.push_back(Template("profile.ramp_time", D::kTime, "0.001 s", "ramp between levels", Positive(kMaxTime)));

  // [initial]
  t.push_back(Quantity("initial.theta", D::kAngle, NUM(initial.theta_rad), "0", "pitch at t = 0", {-kHalfPi, kHalfPi, false, false}));
  t.push_back(Quantity("initial.delta", D::kLength, NUM(initial.delta_m), "0", "slider deflection, b_x = rest - delta", Symmetric(kMaxLength)));
  t.push_back(Quantity("initial.theta_dot", D::kAngularSpeed, NUM(initial.theta_dot_radps), "0", "pitch rate at t = 0", Symmetric(kMaxRate)));
  t.push_back(Quantity("initial.delta_dot", D::kSpeed, NUM(initial.delta_dot_mps), "0", "slider speed on the rail at t = 0", Symmetric(kMaxSpeed)));

}

void AddSimulation(std::vector<FieldSpec>& t) {
  // [simulation]
  t.push_back(ENUM(ModelFamily, simulation.model, "simulation.model", "\"rigid\"", "model family"));
  t.push_back(ENUM(IntegratorKind, simulation.integrator, "simulation.integrator", "\"tsit5\"", "integrator"));
  t.push_back(ENUM(CvodeMethod, simulation.method, "simulation.method", "\"adams\"", "CVODE method"));
  t.push_back(Quantity("simulation.rtol", D::kDimensionless, NUM(simulation.rtol), "1e-8", "CVODE relative tolerance", {kMinTolerance, 1.0, false, true, "must be in (0, 1) and >= 1e-14 (a tighter tolerance never finishes)"}));
  t.push_back(Quantity("simulation.atol", D::kDimensionless, NUM(simulation.atol), "1e-10", "CVODE absolute tolerance", {kMinTolerance, 1.0, false, true, "must be in (0, 1) and >= 1e-14 (a tighter tolerance never finishes)"}));
  t.push_back(Quantity("simulation.max_step", D::kTime, NUM(simulation.max_step_s), "0.05 s", "CVODE largest step", {kMinStep, kMaxTime, false, false}));
  t.push_back(Quantity("simulation.dt", D::kTime, NUM(simulation.dt_s), "0.001 s", "Euler step", {kMinStep, kMaxTime, false, false}));
  t.push_back(Quantity("simulation.duration", D::kTime, NUM(simulation.duration_s), "6 s", "time simulated (a climb runs until it is at rest on the top)", Positive(kMaxTime)));
  t.push_back(Quantity("simulation.settle_time", D::kTime, NUM(simulation.settle_time_s), "0.5 s", "time at rest on the step top before `climbed`", NonNegative(kMaxTime)));
  t.push_back(Quantity("simulation.tip_limit", D::kAngle, NUM(simulation.tip_limit_rad), "80 deg", "theta beyond which it flipped backward", {0.0, kHalfPi, true, false, "must be in (0, pi/2] rad (0 to 90 deg]"}));
  t.push_back(Quantity("simulation.nose_limit", D::kAngle, NUM(simulation.nose_limit_rad), "80 deg", "-theta beyond which it flipped forward", {0.0, kHalfPi, true, false, "must be in (0, pi/2] rad (0 to 90 deg]"}));
  t.push_back(Quantity("simulation.sample_rate", D::kDimensionless, NUM(simulation.sample_rate_hz), "200", "trajectory samples per second, Hz (0: events only)", NonNegative(1e9)));
  t.back().unit = "Hz";
  t.push_back(ENUM(ImpactModel, simulation.impact, "simulation.impact", "\"frictional\"", "landing impulse: \"frictional\" (Coulomb friction at every driven contact), \"complementarity\" (no friction limit) or \"simple\" (thesis)"));
  t.push_back(Quantity("simulation.corner_restitution", D::kDimensionless, NUM(simulation.corner_restitution), "0", "a wheel landing on the step's corner leaves it at this fraction of its normal approach speed (0: plastic)", {0.0, 1.0, false, false, "must be in [0, 1] (0 plastic, 1 elastic)"}));
  t.push_back(ENUM(CornerLandingDrive, simulation.corner_landing_drive, "simulation.corner_landing_drive", "\"free\"", "a driven wheel landing on the step's corner from the air: \"free\" (no tangential impulse) or \"held\" (its rims at the drive's speed, Coulomb friction in the impact)"));
  t.push_back(ENUM(CornerLandingLaw, simulation.corner_landing, "simulation.corner_landing", "\"impact\"", "a wheel landing on the step's corner from the air: \"impact\" (a plastic impulse at the corner point) or \"compliant\" (a tyre spring-damper with friction carries it until it leaves the corner)"));
  t.push_back(Quantity("simulation.corner_tyre_stiffness", D::kStiffness, NUM(simulation.corner_tyre_stiffness_npm), "1e5 N/m", "K of the tyre of corner_landing = \"compliant\" (MuJoCo's tyre_stiffness)", Positive(kMaxStiffness)));
  t.push_back(Quantity("simulation.corner_tyre_damping_ratio", D::kDimensionless, NUM(simulation.corner_tyre_damping_ratio), "1", "that tyre's damping / critical 2 sqrt(K m_eff), m_eff the wheel's on the floor at the start (MuJoCo's tyre_damping_ratio)", NonNegative(100.0)));
  t.push_back(Quantity("simulation.corner_tyre_slip_smoothing", D::kSpeed, NUM(simulation.corner_tyre_slip_smoothing_mps), "0.01 m/s", "that tyre's friction mu N tanh(v_slip / this)", Positive(kMaxSpeed)));
  t.push_back(ENUM(TractionTorque, simulation.traction_torque, "simulation.traction_torque", "\"exact\"", "reaction torque of the traction"));
  t.push_back(Quantity("simulation.friction_smoothing", D::kSpeed, NUM(simulation.friction_smoothing_mps), "1e-4 m/s", "rail-friction sign smoothing tanh(v / this)", Positive(kMaxSpeed)));
  t.push_back(ENUM(RailFriction, simulation.rail_friction_model, "simulation.rail_friction_model", "\"coulomb\"", "slider's rail friction: \"smooth\" (the sign of delta' smoothed by friction_smoothing) or \"coulomb\" (exact stick/slip)"));
  t.push_back(INTEGER(int, simulation.max_events, "simulation.max_events", "1000", "guard against Zeno chattering", Between(1.0, 1e9)));
  t.push_back(Quantity("simulation.zeno_velocity", D::kSpeed, NUM(simulation.zeno_velocity_mps), "0.01 m/s", "a landing that would throw the other wheel up slower keeps both down", NonNegative(kMaxSpeed)));
  t.push_back(Quantity("simulation.rest_pitch", D::kAngle, NUM(simulation.rest_pitch_rad), "1 deg", "at rest on the top: largest abs(pitch)", NonNegative(kHalfPi)));
  t.push_back(Quantity("simulation.rest_pitch_rate", D::kAngularSpeed, NUM(simulation.rest_pitch_rate_radps), "0.05 rad/s", "at rest: largest abs(pitch rate)", NonNegative(kMaxRate)));
  t.push_back(Quantity("simulation.rest_slider_speed", D::kSpeed, NUM(simulation.rest_slider_speed_mps), "0.01 m/s", "at rest: largest abs(delta_dot)", NonNegative(kMaxSpeed)));
  t.push_back(Quantity("simulation.rest_slider_swing", D::kLength, NUM(simulation.rest_slider_swing_m), "0.005 m", "at rest: largest slider swing sqrt((delta - delta_eq)^2 + delta_dot^2 m / k)", NonNegative(kMaxLength)));
  t.push_back(INTEGER(long, simulation.max_steps, "simulation.max_steps", "1000000", "integrator step budget per run", Between(1.0, 1e12)));
  t.push_back(Quantity("simulation.max_wall_time", D::kTime, NUM(simulation.max_wall_time_s), "0 (none)", "wall-clock budget per run", NonNegative(1e6)));
  t.push_back(INTEGER(long, simulation.max_samples, "simulation.max_samples", "1000000", "trajectory samples kept per run (sample_rate * duration must not exceed it)", Between(1.0, 1e9)));

}

void AddThesis(std::vector<FieldSpec>& t) {
  // [thesis]
  t.push_back(Quantity("thesis.tire_stiffness", D::kStiffness, NUM(thesis.tire_stiffness_npm), "2500 N/m", "K_tire", Positive(1e8)));
  t.push_back(Quantity("thesis.tire_damping", D::kDamping, NUM(thesis.tire_damping_nspm), "50 N s/m", "B_tire", NonNegative(1e6)));
  t.push_back(ENUM(ThesisInertia, thesis.inertia, "thesis.inertia", "\"by7\"", "how J1 and J2 are computed"));
  t.push_back(Optional("thesis.inertia_rear", D::kInertia, OPT(thesis.inertia_rear_kgm2), "required with \"given\"", "I_M1 about the rear axle", Positive(kMaxInertia)));
  t.push_back(Optional("thesis.inertia_front", D::kInertia, OPT(thesis.inertia_front_kgm2), "required with \"given\"", "I_M2 about the front axle", Positive(kMaxInertia)));
  t.push_back(Optional("thesis.pop_theta", D::kAngle, OPT(thesis.pop_theta_rad), "asin(step.height / wheelbase)", "track_pop_theta", {0.0, kHalfPi, true, true, "must be in (0, pi/2) rad"}));
  t.push_back(Quantity("thesis.pop_tolerance", D::kAngle, NUM(thesis.pop_tolerance_rad), "0.01 rad", "pop-up starts when abs(theta - pop_theta) < this", Positive(std::numbers::pi)));
  t.push_back(Quantity("thesis.pop_rate", D::kAngularSpeed, NUM(thesis.pop_rate_radps), "0.001 rad/s", "... and theta_dot <= this", Symmetric(kMaxRate)));
  t.push_back(Quantity("thesis.sign_deadband", D::kSpeed, NUM(thesis.sign_deadband_mps), "0.001 m/s", "sign(delta_dot) = 0 below this", NonNegative(kMaxSpeed)));
  t.push_back(Bool("thesis.slider_in_inertia", FLAG(thesis.slider_in_inertia), "true", "J includes m L_b^2"));
  t.push_back(Bool("thesis.extra_inertia_term", FLAG(thesis.extra_inertia_term), "true", "the - m alpha L_a^2 torque term"));
  t.push_back(Bool("thesis.coriolis", FLAG(thesis.coriolis), "false", "add -2 m theta_dot delta_dot to the rail normal force"));
  t.push_back(Bool("thesis.tire_compliance", FLAG(thesis.tire_compliance), "true", "false: rigid tires"));
  t.push_back(Bool("thesis.step_geometry", FLAG(thesis.step_geometry), "false", "pop-up only over the step top"));
}

void AddDrivetrain(std::vector<FieldSpec>& t) {
  // [drivetrain] (docs/model.md section 10): every default is the ideal drive.
  constexpr double kMaxTorque = 1e4;       // N m
  constexpr double kMaxMotorSpeed = 1e5;   // rad/s (about 950,000 rpm)
  t.push_back(Quantity("drivetrain.wheel_mass", D::kMass, NUM(drivetrain.wheel_mass_kg), "0", "both wheels of one axle, part of robot.mass; sets the default wheel_inertia", NonNegative(kMaxMass)));
  t.push_back(Optional("drivetrain.wheel_inertia", D::kInertia, OPT(drivetrain.wheel_inertia_kgm2), "wheel_mass r^2 / 2", "spin inertia of both wheels of one axle about the axle", NonNegative(kMaxInertia)));
  t.push_back(Quantity("drivetrain.gear_ratio", D::kDimensionless, NUM(drivetrain.gear_ratio), "1", "motor turns per wheel turn", Positive(1e4)));
  t.push_back(Quantity("drivetrain.rotor_inertia", D::kInertia, NUM(drivetrain.rotor_inertia_kgm2), "0", "motor rotor, one motor per driven axle (reflected: gear_ratio^2 times)", NonNegative(kMaxInertia)));
  t.push_back(Optional("drivetrain.stall_torque", D::kTorque, OPT(drivetrain.stall_torque_nm), "(no torque limit)", "motor stall torque at the shaft", Positive(kMaxTorque)));
  t.push_back(Optional("drivetrain.free_speed", D::kAngularSpeed, OPT(drivetrain.free_speed_radps), "(stall torque at every speed)", "motor no-load speed at the shaft", Positive(kMaxMotorSpeed)));
  t.push_back(Optional("drivetrain.current_limit", D::kDimensionless, OPT(drivetrain.current_limit_a), "(none)", "motor current limit, A (with torque_constant)", Positive(1e5)));
  t.back().unit = "A";
  t.push_back(Optional("drivetrain.torque_constant", D::kDimensionless, OPT(drivetrain.torque_constant_nmpa), "(none)", "motor torque constant, N m/A (with current_limit)", Positive(1e3)));
  t.back().unit = "N m/A";
  t.push_back(Optional("drivetrain.servo_time_constant", D::kTime, OPT(drivetrain.servo_time_constant_s), "(ideal: the profile's acceleration prescribed)", "time constant of the drive's speed servo (wheel torque (M + m) r / tau (v_ref - v) in the flat phases, as MuJoCo's)", Positive(10.0)));
}

std::vector<FieldSpec> BuildTable() {
  std::vector<FieldSpec> t;
  AddRobotAndSlider(t);
  AddStepProfileAndInitial(t);
  AddSimulation(t);
  AddThesis(t);
  AddDrivetrain(t);
  return t;
}

}  // namespace

std::string_view FieldSpec::Section() const {
  const size_t dot = key.find('.');
  return dot == std::string_view::npos ? std::string_view() : key.substr(0, dot);
}

std::string_view FieldSpec::Name() const {
  const size_t dot = key.find('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

const std::vector<FieldSpec>& ScenarioFields() {
  static const std::vector<FieldSpec> kTable = BuildTable();
  return kTable;
}

const std::vector<std::string_view>& ProfileTemplateKeys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> k;
    for (const FieldSpec& f : ScenarioFields())
      if (f.kind == FieldKind::kTemplate) k.push_back(f.Name());
    return k;
  }();
  return keys;
}

const FieldSpec* FindField(std::string_view key) {
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

const std::vector<std::string_view>& ScenarioSections() {
  static const std::vector<std::string_view> kSections = {"robot",   "slider",     "step",  "profile",
                                                          "initial", "simulation", "thesis",
                                                          "drivetrain"};
  return kSections;
}

std::string DisplayUnit(const FieldSpec& f) {
  if (f.unit != nullptr) return f.unit;
  switch (f.kind) {
    case FieldKind::kQuantity:
    case FieldKind::kOptionalQuantity:
    case FieldKind::kPair:
    case FieldKind::kTemplate:
      return f.dimension == Dimension::kDimensionless ? "1" : SiUnit(f.dimension);
    case FieldKind::kKnots: return "[s, m/s^2]";
    default: return "";
  }
}

std::string RangeRequirement(const FieldRange& r, double v, std::string_view unit) {
  if (r.text != nullptr) return r.text;
  // "must be > 0" carries no unit (as the messages always read); other bounds do.
  auto with_unit = [&](double bound) {
    return bound == 0.0 || unit.empty() ? fmt::format("{:.6g}", bound)
                                        : fmt::format("{:.6g} {}", bound, unit);
  };
  const bool below = r.min_open ? !(v > r.min) : !(v >= r.min);
  if (below) return fmt::format("must be {} {}", r.min_open ? ">" : ">=", with_unit(r.min));
  return fmt::format("must be {} {}", r.max_open ? "<" : "<=", with_unit(r.max));
}

}  // namespace stepsynth
