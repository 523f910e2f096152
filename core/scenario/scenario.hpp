// The immutable description of one simulation run: robot, slider, step,
// drive profile, initial condition and simulation options. Every number is SI
// (m, kg, s, rad, N). Built by LoadScenarioToml (scenario_toml.hpp) or in code;
// Validate() checks a hand-built value the same way the loader does.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scenario/drive_phases.hpp"
#include "core/scenario/enum_names.hpp"
#include "core/scenario/profile.hpp"

namespace stepsynth {

/// Which wheels the motors drive. An undriven wheel rolls freely: it passes no
/// horizontal force to the body.
enum class DriveLayout { kRear, kFront, kAll };
STEPSYNTH_ENUM_NAMES(DriveLayout, "rear", "front", "all")

/// Traction of the driven tyres in the continuous phases (docs/model.md, 3):
/// kRolling, ideal traction (the axle always follows the profile; a friction
/// requirement above mu only lowers traction_margin); kSlip, Coulomb friction:
/// once the profile needs more than mu N the tyres slide, passing mu N against
/// the slip while the motor keeps turning the rims at the profile's speed,
/// until the axle's speed meets the rims' again.
enum class Traction { kRolling, kSlip };
STEPSYNTH_ENUM_NAMES(Traction, "rolling", "slip")

/// The base robot (without the slider). Body frame: origin at the rear axle,
/// x_b towards the front axle, z_b up.
struct Robot {
  double mass_kg = 4.0 * 0.45359237;        ///< M
  double wheelbase_m = 6.75 * 0.0254;       ///< L, rear axle to front axle
  double wheel_radius_m = 1.5 * 0.0254;     ///< r, both axles
  double cog_x_m = 3.25 * 0.0254;           ///< a_x, base COG ahead of the rear axle
  double cog_y_m = 3.0 * 0.0254;            ///< a_y, base COG above the axle line
  double body_height_m = 5.0 * 0.0254;      ///< h, height of the body box (drawing, default inertia)
  /// I_G about the base's own COG, kg m^2. Unset: a uniform box L x h,
  /// M (L^2 + h^2) / 12 (MODEL.md: the thesis's own routines disagree).
  std::optional<double> inertia_kgm2;
  DriveLayout drive = DriveLayout::kRear;
  double tire_friction = 0.8;               ///< mu of tire on ground, for the traction margin
  Traction traction = Traction::kRolling;   ///< robot.traction: ideal rolling, or slip beyond mu N

  double InertiaAboutCog() const;
  bool operator==(const Robot&) const = default;
};

/// The passive sliding mass on its rail through (b_x0, b_y) in the body frame.
/// Rail position b_x = rest - delta, measured along the rail; delta > 0: slider
/// moved back, spring compressed. The rail is inclined by `inclination_rad`
/// (phi) to the body's x axis, positive when it rises toward the front: the
/// slider sits at (b_x0, b_y) - delta (cos phi, sin phi) in the body frame
/// (docs/model.md section 11). With phi = 0 b_x is the body-frame x.
struct Slider {
  double mass_kg = 1.69 * 0.45359237;       ///< m
  double stiffness_npm = 25.0;              ///< k, N/m
  double damping_nspm = 1.0;                ///< b, N s/m
  double rail_friction = 0.005;             ///< Coulomb coefficient slider/rail
  double rest_m = 6.0 * 0.0254;             ///< b_x0, spring unstretched
  double height_m = 7.0 * 0.0254;           ///< b_y
  double rail_min_m = -3.0 * 0.0254;        ///< rear end stop on b_x (along the rail)
  double rail_max_m = 9.0 * 0.0254;         ///< front end stop on b_x (along the rail)
  double inclination_rad = 0.0;             ///< phi, rail to body x, + rising toward the front; |phi| < 90 deg
  double inertia_kgm2 = 0.0;                ///< I_m about its own centre
  bool locked = false;                      ///< welded at rest to the body
  /// Coefficient of restitution at an end stop (0 = plastic).
  double stop_restitution = 0.0;

  /// delta at the rear stop (b_x = rail_min) and at the front stop.
  double DeltaAtRearStop() const { return rest_m - rail_min_m; }
  double DeltaAtFrontStop() const { return rest_m - rail_max_m; }
  bool operator==(const Slider&) const = default;
};

/// The step: riser at world x = x_s, top at height H, flat ground z = 0 before it.
struct Step {
  double height_m = 1.625 * 0.0254;         ///< H; 0 = flat ground, no step
  double gap_m = 0.6;                       ///< front wheel's foremost point to the riser at t = 0
  bool operator==(const Step&) const = default;
};

struct InitialState {
  double theta_rad = 0.0;
  double delta_m = 0.0;
  double theta_dot_radps = 0.0;
  double delta_dot_mps = 0.0;
  bool operator==(const InitialState&) const = default;
};

enum class ModelFamily { kRigid, kThesis };
STEPSYNTH_ENUM_NAMES(ModelFamily, "rigid", "thesis")
enum class IntegratorKind { kCvode, kEuler, kDopri5, kTsit5 };
STEPSYNTH_ENUM_NAMES(IntegratorKind, "cvode", "euler", "dopri5", "tsit5")
enum class CvodeMethod { kAdams, kBdf };
STEPSYNTH_ENUM_NAMES(CvodeMethod, "adams", "bdf")
/// Landing impulse: the complementarity impulse over all contacts without
/// friction limits, the thesis's simple "theta_dot -> 0, slider rail momentum
/// kept", or (the default) the frictional complementarity law of
/// core/model/impact.hpp (Coulomb friction at every driven contact, the
/// landing wheel included).
enum class ImpactModel { kComplementarity, kSimple, kFrictional };
STEPSYNTH_ENUM_NAMES(ImpactModel, "complementarity", "simple", "frictional")
/// A driven wheel landing on the step's corner from the air: kFree (the
/// default) takes no tangential impulse (its rims' speed is not modelled in
/// the air); kHeld turns at the drive's rim speed (the speed servo's
/// reference with robot.traction = "slip", else the rolling driven axle's
/// speed) and the impact gives it Coulomb friction against that speed
/// (sticking within mu times the normal impulse, else sliding on the cone's
/// edge), when no rolling driven wheel stays closed in the impact
/// (docs/model.md section 9, "A driven wheel landing on the corner").
enum class CornerLandingDrive { kFree, kHeld };
STEPSYNTH_ENUM_NAMES(CornerLandingDrive, "free", "held")
/// A wheel meeting the step's corner from the air: kImpact (the default), the
/// instantaneous plastic impulse at the corner point; kCompliant, a finite
/// contact force from the corner on the wheel's tyre, a penalty spring-damper
/// along the line from the corner to the wheel's centre with regularised
/// Coulomb friction, carried through the rigid dynamics until the tyre leaves
/// the corner, rolls over onto the top or drops to the riser face
/// (docs/model.md section 9, "A compliant corner landing").
enum class CornerLandingLaw { kImpact, kCompliant };
STEPSYNTH_ENUM_NAMES(CornerLandingLaw, "impact", "compliant")
/// Reaction torque of the traction on the body: r times the exact horizontal
/// contact force (default), or the thesis's r (M + m) a.
enum class TractionTorque { kExact, kSimple };
STEPSYNTH_ENUM_NAMES(TractionTorque, "exact", "simple")
/// The slider's rail friction, mu |N| against its motion on the rail:
/// kSmooth, the sign of delta' smoothed by tanh(delta' / friction_smoothing);
/// kCoulomb (default), exact stick/slip: the sign is held by the mode while
/// the slider slides, and a slider whose speed reaches 0 sticks while the force
/// that holds it stays within mu |N| (docs/model.md, "Exact Coulomb rail friction").
enum class RailFriction { kSmooth, kCoulomb };
STEPSYNTH_ENUM_NAMES(RailFriction, "smooth", "coulomb")

/// How the `thesis` model computes the moments of inertia J1 (about the rear
/// axle) and J2 (about the front axle) of Appendix B. kBy7: the program's
/// calc_I_M1_by7 / calc_I_M2_by7 component sums (the final robot, slider at
/// 7 in), J = I_M + I_m + m L_b^2. kBox: the program's other branch,
/// J1 = M L_a^2 + m L_b^2 + M (L^2 + h^2) / 12 (no I_m). kGiven: I_M1 and I_M2
/// from thesis.inertia_rear / thesis.inertia_front, J = I_M + I_m + m L_b^2.
enum class ThesisInertia { kBy7, kBox, kGiven };
STEPSYNTH_ENUM_NAMES(ThesisInertia, "by7", "box", "given")

/// The `thesis` model family's own parameters (the [thesis] table). Defaults
/// are the Appendix B program's. The switches after `sign_deadband_mps` take
/// one of the thesis's modelling differences out of its equations (defaults:
/// the thesis as published); docs/validation.md uses them one at a time.
struct ThesisOptions {
  double tire_stiffness_npm = 2500.0;        ///< K_tire
  double tire_damping_nspm = 50.0;           ///< B_tire
  ThesisInertia inertia = ThesisInertia::kBy7;
  std::optional<double> inertia_rear_kgm2;   ///< I_M1 about the rear axle (kGiven)
  std::optional<double> inertia_front_kgm2;  ///< I_M2 about the front axle (kGiven)
  /// track_pop_theta; unset: asin(step.height / robot.wheelbase).
  std::optional<double> pop_theta_rad;
  double pop_tolerance_rad = 0.01;           ///< |theta - pop_theta| < this ...
  double pop_rate_radps = 0.001;             ///< ... and theta_dot <= this starts the pop-up
  double sign_deadband_mps = 0.001;          ///< sign(delta_dot) = 0 below this speed
  bool slider_in_inertia = true;   ///< J includes m L_b^2 (m L_d^2): the slider as if welded
  bool extra_inertia_term = true;  ///< the "- m alpha L_a^2" / "- M alpha L_c^2" torque term
  bool coriolis = false;           ///< add the missing -2 m theta_dot delta_dot to the rail normal force
  bool tire_compliance = true;     ///< false: the program's commented-out rigid-tire lines
  bool step_geometry = false;      ///< true: pop-up only over the step top; riser/corner contact blocks
  bool operator==(const ThesisOptions&) const = default;
};

/// The drivetrain (the [drivetrain] table, docs/model.md section 10): the
/// wheels' spin inertia and, per driven axle, a motor with a gear. Every
/// default is today's ideal drive (massless wheels, a motor without a torque
/// limit), and with all of them the rigid model computes exactly what it did
/// without a drivetrain (IsIdeal; tests/core/sim/drivetrain_run_test.cpp).
/// The same motor and gear drive each driven axle. Torques are at the motor
/// shaft, speeds the shaft's relative to the body; the gear multiplies the
/// torque by gear_ratio and divides the speed by it at the wheel.
struct Drivetrain {
  /// Both wheels of one axle, kg: part of robot.mass (it moves with the
  /// body); sets the default spin inertia only.
  double wheel_mass_kg = 0.0;
  /// Spin inertia of both wheels of one axle about the axle, kg m^2; unset:
  /// solid discs, wheel_mass r^2 / 2.
  std::optional<double> wheel_inertia_kgm2;
  double gear_ratio = 1.0;                   ///< motor turns per wheel turn (> 0)
  double rotor_inertia_kgm2 = 0.0;           ///< the motor's rotor (one motor per driven axle), kg m^2
  /// Motor torque-speed line tau_stall (1 -+ omega / omega_free) at the shaft.
  /// Unset stall torque: no torque-speed limit; unset free speed: the stall
  /// torque at every speed.
  std::optional<double> stall_torque_nm;
  std::optional<double> free_speed_radps;
  /// Optional current limit: |tau| <= torque_constant * current_limit (A, N m/A; both or neither).
  std::optional<double> current_limit_a;
  std::optional<double> torque_constant_nmpa;
  /// The drive's speed servo (docs/model.md section 10, "The speed servo"):
  /// unset, the ideal drive that prescribes the driven axle's acceleration
  /// (the infinitely stiff limit); set, a first-order speed loop of this
  /// time constant, s, whose wheel torque is (M + m) r / tau (v_ref - v) in
  /// the flat phases, as MuJoCo's velocity actuators (both engines use it).
  std::optional<double> servo_time_constant_s;

  /// The axle's wheels' spin inertia (kg m^2) for wheels of radius r.
  double WheelInertia(double wheel_radius_m) const {
    return wheel_inertia_kgm2 ? *wheel_inertia_kgm2 : 0.5 * wheel_mass_kg * wheel_radius_m * wheel_radius_m;
  }
  /// True if the motor has a torque limit (a stall torque or a current limit).
  bool TorqueLimited() const { return stall_torque_nm.has_value() || current_limit_a.has_value(); }
  /// True if the drive is the speed servo (servo_time_constant set).
  bool Servo() const { return servo_time_constant_s.has_value(); }
  /// True if nothing differs from the ideal drive: no spin inertia, no limit, no servo.
  bool IsIdeal(double wheel_radius_m) const {
    return WheelInertia(wheel_radius_m) == 0.0 && rotor_inertia_kgm2 == 0.0 && !TorqueLimited() && !Servo();
  }
  bool operator==(const Drivetrain&) const = default;
};

struct SimulationOptions {
  ModelFamily model = ModelFamily::kRigid;
  IntegratorKind integrator = IntegratorKind::kTsit5;  ///< docs/performance.md "The default configuration"
  CvodeMethod method = CvodeMethod::kAdams;
  double rtol = 1e-8;                        ///< CVODE relative tolerance
  double atol = 1e-10;                       ///< CVODE absolute tolerance (SI units of each state)
  double max_step_s = 0.05;                  ///< CVODE largest internal step, s
  double dt_s = 1e-3;                        ///< Euler step, s
  double duration_s = 6.0;                   ///< simulated time, s
  double settle_time_s = 0.5;                ///< time at rest on the step top before declaring `climbed`, s
  double tip_limit_rad = 80.0 * 3.14159265358979323846 / 180.0;   ///< theta beyond which it flipped backward
  double nose_limit_rad = 80.0 * 3.14159265358979323846 / 180.0;  ///< -theta beyond which it flipped forward
  double sample_rate_hz = 200.0;             ///< trajectory samples per second (0: events only)
  ImpactModel impact = ImpactModel::kFrictional;
  /// Newton's restitution of a wheel landing on the step's corner: it leaves
  /// the corner at this fraction of its approach speed along the corner's
  /// normal (0, the default: the plastic impact; docs/model.md section 9,
  /// "Restitution at the corner"). A rebound slower than zeno_velocity ends
  /// in contact, as a plastic one.
  double corner_restitution = 0.0;
  CornerLandingDrive corner_landing_drive = CornerLandingDrive::kFree;  ///< CornerLandingDrive
  CornerLandingLaw corner_landing = CornerLandingLaw::kImpact;  ///< CornerLandingLaw
  /// The tyre of simulation.corner_landing = "compliant": its normal stiffness
  /// K (N/m) and damping ratio zeta, B = zeta 2 sqrt(K m_eff) with m_eff the
  /// wheel's effective mass on the floor at the start pose; both the MuJoCo
  /// export's defaults (mujoco/mjcf_export.hpp MjcfOptions, its tyres' K and
  /// damping ratio), so that the two engines model the same tyre.
  double corner_tyre_stiffness_npm = 1e5;
  double corner_tyre_damping_ratio = 1.0;
  /// Its friction's regularisation: mu N tanh(v_slip / this), m/s.
  double corner_tyre_slip_smoothing_mps = 0.01;
  TractionTorque traction_torque = TractionTorque::kExact;
  /// Rail-friction sign regularisation: sign(v) ~ tanh(v / this), m/s (kSmooth only).
  double friction_smoothing_mps = 1e-4;
  RailFriction rail_friction_model = RailFriction::kCoulomb;  ///< the rail friction law (RailFriction)
  int max_events = 1000;                     ///< guard against Zeno chattering
  /// A landing whose impulse would throw the other wheel up slower than this
  /// keeps both wheels down instead (ends a rocking sequence in contact), m/s.
  double zeno_velocity_mps = 0.01;
  /// `climbed` means at rest on the step top (core/model/rest_criterion.hpp): both
  /// wheels on the top, no acceleration left in the profile, and these four
  /// below their thresholds.
  double rest_pitch_rad = 3.14159265358979323846 / 180.0;  ///< |theta|, rad (1 deg)
  double rest_pitch_rate_radps = 0.05;       ///< |theta_dot|, rad/s
  double rest_slider_speed_mps = 0.01;       ///< |delta_dot|, m/s
  /// The slider's remaining swing about its equilibrium,
  /// sqrt((delta - delta_eq)^2 + delta_dot^2 m / k), m.
  double rest_slider_swing_m = 0.005;
  /// Budgets that bound every run. An exhausted budget ends the run
  /// as Outcome::kSolverFailure with a message naming the budget.
  long max_steps = 1000000;                  ///< integrator steps per run, summed over restarts
  double max_wall_time_s = 0.0;              ///< wall-clock time per run, s; 0 = no wall-clock budget
  long max_samples = 1000000;                ///< trajectory samples kept per run (duration * sample_rate is checked against it)
  bool operator==(const SimulationOptions&) const = default;
};

struct Scenario {
  std::string name = "unnamed";
  Robot robot;
  Slider slider;
  Step step;
  AccelerationProfile profile;
  std::vector<DrivePhase> drive_phases;      ///< profile.phases (core/scenario/drive_phases.hpp); non-empty replaces `profile`
  double start_speed_mps = 0.2;              ///< forward speed at t = 0
  InitialState initial;
  SimulationOptions simulation;
  ThesisOptions thesis;                      ///< used only by simulation.model = "thesis"
  Drivetrain drivetrain;                     ///< wheels' spin inertia, motors and gears (rigid model only)

  /// World x of the riser, with the rear axle at x = 0 at t = 0.
  double RiserX() const { return robot.wheelbase_m + robot.wheel_radius_m + step.gap_m; }
  /// Field-by-field exact comparison (the TOML round trip is exact).
  bool operator==(const Scenario&) const = default;
};

/// One problem with a scenario: the scenario-file key it is about
/// ("slider.mass", "robot.cog[1]", "profile.knots[3]") and the whole message
/// ("slider.mass = -1 kg: must be > 0"), naming the value and the allowed range.
struct FieldError {
  std::string key;
  std::string message;
};

/// Every problem of the scenario, in file order (empty: valid). The ranges of
/// single keys come from the field table (core/scenario/scenario_schema.hpp); the
/// relations between keys (rail order, step height against the wheels, masses
/// relative to each other, the initial state against the limits) are checked here.
std::vector<FieldError> CheckScenario(const Scenario& scenario);
/// Ceres-style: true if valid; else the first problem in *error (if given).
bool IsValid(const Scenario& scenario, FieldError* error = nullptr);

/// What Validate throws: a std::invalid_argument whose what() is the message,
/// carrying the key so that a reader can point at the file's node.
class ScenarioError : public std::invalid_argument {
 public:
  explicit ScenarioError(FieldError error)
      : std::invalid_argument(error.message), error_(std::move(error)) {}
  const FieldError& error() const { return error_; }

 private:
  FieldError error_;
};

/// Throws ScenarioError (the first problem) if the scenario is not physically possible.
void Validate(const Scenario& scenario);

}  // namespace stepsynth
