// The uncertainty model: which inputs of a scenario scatter, and how. A model
// is a list of declared inputs (the [uncertainty] table, uncertainty_toml.hpp);
// a SampleSpace expands it for one scenario's structure into scalar
// parameters (one per profile switch or level), draws them deterministically
// (sampling.hpp) and applies a draw to a Scenario by member access.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "io/units.hpp"

namespace stepsynth::robust {

/// The scenario inputs that can be uncertain.
enum class Target {
  kStepGap,          ///< step.gap, m
  kStartSpeed,       ///< profile.start_speed, m/s
  kStepHeight,       ///< step.height, m
  kKnotTime,         ///< profile.knot_time: each switch instant of the profile, s
  kKnotLevel,        ///< profile.knot_level: each plateau of the profile, m/s^2
  kSliderMass,       ///< slider.mass, kg
  kSliderStiffness,  ///< slider.stiffness, N/m
  kSliderDamping,    ///< slider.damping, N s/m
  kSliderRest,       ///< slider.rest, m
  kSliderHeight,     ///< slider.height, m (the rail's mounting height)
  kTireFriction,     ///< robot.tire_friction, 1
  kImpactLaw,        ///< simulation.impact, the index in ImpactLaws()
  /// trigger.noise: each drive phase's trigger with a `noise` > 0 (profile.phases):
  /// the draw is in units of that trigger's noise (dimensionless; offset mode
  /// only): its threshold moves by noise x draw (an elapsed time stays > 0), a
  /// contact trigger's delay by noise x draw s (clamped at 0: a sensor cannot
  /// act before the contact).
  kTriggerNoise,
  kTriggerDelay,     ///< trigger.delay: each sensed trigger's delay-to-act, s (>= 0)
};

/// The key of a target as written in [uncertainty] ("step.gap").
const char* KeyOf(Target t);
/// The dimension of the target's values (kDimensionless for the impact law).
Dimension DimensionOf(Target t);
/// Every target, in the order of the enum.
std::span<const Target> AllTargets();
/// The impact laws a discrete set may name, in index order (the one place that
/// lists ImpactModel values).
std::span<const ImpactModel> ImpactLaws();

/// How a draw d combines with the nominal value v0 of the scenario.
enum class Mode {
  kOffset,    ///< v = v0 + d (default)
  kAbsolute,  ///< v = d
  kFraction,  ///< v = v0 (1 + d)
};
const char* ToString(Mode m);

struct Distribution {
  enum class Kind { kUniform, kNormal, kDiscrete };
  Kind kind = Kind::kUniform;
  double lower = 0.0;   ///< uniform: lower bound; normal: truncation (-inf: none)
  double upper = 0.0;   ///< uniform: upper bound; normal: truncation (+inf: none)
  double mean = 0.0;    ///< normal
  double sd = 0.0;      ///< normal, > 0
  std::vector<double> values;  ///< discrete: equally likely values (impact law: indices)

  /// The draw for a uniform u in (0, 1): inverse-CDF sampling, so one uniform
  /// per parameter and sample (truncated normal: u mapped into [F(lo), F(hi)]).
  double FromUniform(double u) const;
  /// Smallest and largest value a draw can take (may be infinite).
  double SupportMin() const;
  double SupportMax() const;
};

/// One declared input of the [uncertainty] table.
struct UncertainInput {
  Target target = Target::kStepGap;
  Distribution distribution;
  Mode mode = Mode::kOffset;
};

struct UncertaintyModel {
  std::vector<UncertainInput> inputs;
  /// Profile knots closer than this in time form one switch (a ramp) that a
  /// time jitter moves rigidly, s.
  double knot_group_s = 0.005;
  long samples = 1000;           ///< default sample count ([uncertainty] samples)
  std::uint64_t seed = 1;        ///< default seed ([uncertainty] seed)
};

/// The stated default set used when a scenario has no [uncertainty] table:
/// gap +/- 10 mm, every profile switch time +/- 10 ms, every non-zero level
/// +/- 5 %, tyre friction 0.7 to 1.0 (all uniform); each drive-phase trigger
/// off by its own noise (trigger.noise: normal, sd 1, truncated at +/- 3).
UncertaintyModel DefaultUncertainty();

/// A knot of a drive phase's level (profile.phases): the phase's index in
/// profile.phases and the knot's index in that phase's level.
struct PhaseKnot {
  int phase = 0;
  int knot = 0;
  bool operator==(const PhaseKnot&) const = default;
};
/// Which time of a drive phase a profile.knot_time parameter of a phased
/// profile moves (robust/phase_uncertainty.hpp).
enum class PhaseTime {
  kNone,     ///< not a phase time
  kElapsed,  ///< the phase's `elapsed` trigger: its duration, s
  kTimeout,  ///< its time-out, s after the phase start
  kKnot,     ///< a switch inside its level (knots at t > 0 of the phase, moved together)
};

/// One scalar the sampler draws.
struct Parameter {
  std::string name;            ///< "step.gap", "profile.knot_time[1]" (switch 1), ...
  Target target = Target::kStepGap;
  Distribution distribution;
  Mode mode = Mode::kOffset;
  std::vector<int> knots;      ///< knot targets: the knot indices it moves
  int phase = -1;              ///< trigger and phase-time targets: the index in profile.phases
  /// knot targets of a phased profile: the phase-level knots it moves (a
  /// plateau may run on from one phase into the next one's opening ramp)
  std::vector<PhaseKnot> phase_knots;
  PhaseTime phase_time = PhaseTime::kNone;  ///< knot_time of a phased profile: which time of `phase`
  double noise = 0.0;          ///< trigger.noise: the trigger's noise (its threshold's unit, or s)
  double nominal = 0.0;        ///< the scenario's value (SI; impact law: index)
  std::uint64_t id = 0;        ///< ParameterId(name)
};

/// A model expanded for a scenario's structure (its knots, or its drive
/// phases: robust/phase_uncertainty.hpp).
class SampleSpace {
 public:
  /// Throws std::invalid_argument naming the key when a distribution can
  /// produce an impossible value (e.g. a negative mass) for this scenario.
  SampleSpace(const Scenario& nominal, const UncertaintyModel& model);

  const std::vector<Parameter>& parameters() const { return parameters_; }
  const UncertaintyModel& model() const { return model_; }

  /// The raw draws (distribution values, before combining with the nominal)
  /// of sample `index`: draws[p] depends only on (seed, index, parameter p's name).
  void Draw(std::uint64_t seed, std::uint64_t index, std::vector<double>& draws) const;
  /// The value each draw gives in `nominal` (SI; the impact law as an index).
  void AppliedValues(const Scenario& nominal, std::span<const double> draws,
                     std::vector<double>& applied) const;
  /// out = nominal with the applied values set. `out` may be reused between
  /// calls (its storage is reused). Throws std::invalid_argument if nominal's
  /// profile has a different number of knots than the space was built for.
  void Apply(const Scenario& nominal, std::span<const double> applied, Scenario& out) const;

 private:
  UncertaintyModel model_;
  std::size_t knot_count_ = 0;
  std::size_t phase_count_ = 0;
  std::vector<std::size_t> phase_knot_counts_;  ///< level knots of each drive phase
  std::vector<Parameter> parameters_;
};

}  // namespace stepsynth::robust
