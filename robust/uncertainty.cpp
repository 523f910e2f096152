#include "robust/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "robust/phase_uncertainty.hpp"
#include "robust/sampling.hpp"

namespace stepsynth::robust {

namespace {

constexpr Target kTargets[] = {
    Target::kStepGap,      Target::kStartSpeed,      Target::kStepHeight,
    Target::kKnotTime,     Target::kKnotLevel,       Target::kSliderMass,
    Target::kSliderStiffness, Target::kSliderDamping, Target::kSliderRest, Target::kSliderHeight,
    Target::kTireFriction, Target::kImpactLaw,      Target::kTriggerNoise,
    Target::kTriggerDelay};

constexpr ImpactModel kImpactLaws[] = {ImpactModel::kComplementarity, ImpactModel::kSimple};

/// The smallest value a target may take, and whether it is excluded
/// (friction > 0) or allowed (gap >= 0); -inf: no bound checked here (the
/// scenario's Validate checks the rest per sample).
struct LowerBound {
  double value = -std::numeric_limits<double>::infinity();
  bool strict = false;
};

LowerBound LowerBoundOf(Target t) {
  switch (t) {
    case Target::kStepGap: return {0.0, false};
    case Target::kStepHeight: return {0.0, false};
    case Target::kSliderMass: return {0.0, true};
    case Target::kSliderStiffness: return {0.0, false};
    case Target::kSliderDamping: return {0.0, false};
    case Target::kTireFriction: return {0.0, true};
    case Target::kTriggerDelay: return {0.0, false};
    default: return {};
  }
}

/// Groups of consecutive knots: a new group starts where the time gap to the
/// previous knot exceeds `within` (time groups) or the level changes (plateaus).
std::vector<std::vector<int>> KnotGroups(const std::vector<AccelerationProfile::Knot>& knots,
                                         bool by_level, double within) {
  std::vector<std::vector<int>> groups;
  for (int k = 0; k < static_cast<int>(knots.size()); ++k) {
    const bool same = k > 0 && (by_level ? knots[k].accel_mps2 == knots[k - 1].accel_mps2
                                         : knots[k].time_s - knots[k - 1].time_s <= within);
    if (!same) groups.emplace_back();
    groups.back().push_back(k);
  }
  return groups;
}

double Combine(Mode mode, double nominal, double draw) {
  switch (mode) {
    case Mode::kOffset: return nominal + draw;
    case Mode::kAbsolute: return draw;
    case Mode::kFraction: return nominal * (1.0 + draw);
  }
  return draw;
}

double NominalValue(const Parameter& p, const Scenario& s) {
  if (IsPhaseKnotParameter(p)) return PhaseKnotNominal(p, s);
  switch (p.target) {
    case Target::kStepGap: return s.step.gap_m;
    case Target::kStartSpeed: return s.start_speed_mps;
    case Target::kStepHeight: return s.step.height_m;
    case Target::kKnotTime: return s.profile.knots().at(p.knots.front()).time_s;
    case Target::kKnotLevel: return s.profile.knots().at(p.knots.front()).accel_mps2;
    case Target::kSliderMass: return s.slider.mass_kg;
    case Target::kSliderStiffness: return s.slider.stiffness_npm;
    case Target::kSliderDamping: return s.slider.damping_nspm;
    case Target::kSliderRest: return s.slider.rest_m;
    case Target::kSliderHeight: return s.slider.height_m;
    case Target::kTireFriction: return s.robot.tire_friction;
    case Target::kImpactLaw: {
      const auto it = std::find(std::begin(kImpactLaws), std::end(kImpactLaws), s.simulation.impact);
      return static_cast<double>(it - std::begin(kImpactLaws));
    }
    case Target::kTriggerNoise: {
      const Trigger& tr = *s.drive_phases.at(static_cast<std::size_t>(p.phase)).until;
      return IsContactTrigger(tr.kind) ? tr.delay_s : tr.threshold;
    }
    case Target::kTriggerDelay: return s.drive_phases.at(static_cast<std::size_t>(p.phase)).until->delay_s;
  }
  return 0.0;
}

/// The value a trigger.noise draw gives: nominal + noise x draw, kept
/// physical (a delay >= 0, an elapsed time > 0).
double NoisyTriggerValue(const Parameter& p, const Scenario& s, double draw) {
  const Trigger& tr = *s.drive_phases.at(static_cast<std::size_t>(p.phase)).until;
  const double v = NominalValue(p, s) + p.noise * draw;
  if (IsContactTrigger(tr.kind)) return std::max(v, 0.0);
  if (tr.kind == TriggerKind::kElapsed) return std::max(v, 1e-6);
  return v;
}

/// Checks that every value the parameter can take is allowed for its target.
void CheckSupport(const Parameter& p) {
  const double a = Combine(p.mode, p.nominal, p.distribution.SupportMin());
  const double b = Combine(p.mode, p.nominal, p.distribution.SupportMax());
  const double lo = std::isnan(a) ? -std::numeric_limits<double>::infinity() : std::min(a, b);
  const LowerBound bound = LowerBoundOf(p.target);
  const bool bad = bound.strict ? !(lo > bound.value) : !(lo >= bound.value);
  if (bad && std::isfinite(bound.value)) {
    throw std::invalid_argument(fmt::format(
        "uncertainty.\"{}\": the distribution can give {} = {:g} {} (nominal {:g}); allowed {} {:g}{}",
        KeyOf(p.target), p.name, lo, SiUnit(DimensionOf(p.target)), p.nominal,
        bound.strict ? ">" : ">=", bound.value,
        std::isinf(lo) ? " (truncate the normal distribution)" : ""));
  }
}

}  // namespace

const char* KeyOf(Target t) {
  switch (t) {
    case Target::kStepGap: return "step.gap";
    case Target::kStartSpeed: return "profile.start_speed";
    case Target::kStepHeight: return "step.height";
    case Target::kKnotTime: return "profile.knot_time";
    case Target::kKnotLevel: return "profile.knot_level";
    case Target::kSliderMass: return "slider.mass";
    case Target::kSliderStiffness: return "slider.stiffness";
    case Target::kSliderDamping: return "slider.damping";
    case Target::kSliderRest: return "slider.rest";
    case Target::kSliderHeight: return "slider.height";
    case Target::kTireFriction: return "robot.tire_friction";
    case Target::kImpactLaw: return "simulation.impact";
    case Target::kTriggerNoise: return "trigger.noise";
    case Target::kTriggerDelay: return "trigger.delay";
  }
  return "?";
}

Dimension DimensionOf(Target t) {
  switch (t) {
    case Target::kStepGap:
    case Target::kStepHeight:
    case Target::kSliderRest: return Dimension::kLength;
    case Target::kSliderHeight: return Dimension::kLength;
    case Target::kStartSpeed: return Dimension::kSpeed;
    case Target::kKnotTime:
    case Target::kTriggerDelay: return Dimension::kTime;
    case Target::kKnotLevel: return Dimension::kAcceleration;
    case Target::kSliderMass: return Dimension::kMass;
    case Target::kSliderStiffness: return Dimension::kStiffness;
    case Target::kSliderDamping: return Dimension::kDamping;
    case Target::kTireFriction:
    case Target::kImpactLaw:
    case Target::kTriggerNoise: return Dimension::kDimensionless;
  }
  return Dimension::kDimensionless;
}

std::span<const Target> AllTargets() { return kTargets; }
std::span<const ImpactModel> ImpactLaws() { return kImpactLaws; }

const char* ToString(Mode m) {
  switch (m) {
    case Mode::kOffset: return "offset";
    case Mode::kAbsolute: return "absolute";
    case Mode::kFraction: return "fraction";
  }
  return "?";
}

double Distribution::FromUniform(double u) const {
  switch (kind) {
    case Kind::kUniform: return lower + u * (upper - lower);
    case Kind::kNormal: {
      const double fa = std::isinf(lower) ? 0.0 : NormalCdf((lower - mean) / sd);
      const double fb = std::isinf(upper) ? 1.0 : NormalCdf((upper - mean) / sd);
      const double z = NormalQuantile(fa + u * (fb - fa));
      return std::clamp(mean + sd * z, lower, upper);
    }
    case Kind::kDiscrete: {
      const auto n = values.size();
      const auto i = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
      return values[i];
    }
  }
  return 0.0;
}

double Distribution::SupportMin() const {
  if (kind == Kind::kDiscrete) return *std::min_element(values.begin(), values.end());
  return lower;
}

double Distribution::SupportMax() const {
  if (kind == Kind::kDiscrete) return *std::max_element(values.begin(), values.end());
  return upper;
}

UncertaintyModel DefaultUncertainty() {
  auto uniform = [](Target t, double lo, double hi, Mode mode) {
    UncertainInput in;
    in.target = t;
    in.distribution.kind = Distribution::Kind::kUniform;
    in.distribution.lower = lo;
    in.distribution.upper = hi;
    in.mode = mode;
    return in;
  };
  UncertaintyModel m;
  m.inputs = {uniform(Target::kStepGap, -0.010, 0.010, Mode::kOffset),
              uniform(Target::kKnotTime, -0.010, 0.010, Mode::kOffset),
              uniform(Target::kKnotLevel, -0.05, 0.05, Mode::kFraction),
              uniform(Target::kTireFriction, 0.7, 1.0, Mode::kAbsolute)};
  UncertainInput noise;
  noise.target = Target::kTriggerNoise;
  noise.distribution.kind = Distribution::Kind::kNormal;
  noise.distribution.mean = 0.0;
  noise.distribution.sd = 1.0;
  noise.distribution.lower = -3.0;
  noise.distribution.upper = 3.0;
  m.inputs.push_back(noise);
  return m;
}

SampleSpace::SampleSpace(const Scenario& nominal, const UncertaintyModel& model)
    : model_(model), knot_count_(nominal.profile.knots().size()), phase_count_(nominal.drive_phases.size()) {
  const auto& knots = nominal.profile.knots();
  for (const DrivePhase& ph : nominal.drive_phases) phase_knot_counts_.push_back(ph.level.knots().size());
  for (const UncertainInput& in : model.inputs) {
    if (in.distribution.kind == Distribution::Kind::kDiscrete && in.distribution.values.empty()) {
      throw std::invalid_argument(fmt::format("uncertainty.\"{}\": values = []: give at least one value", KeyOf(in.target)));
    }
    const bool trigger = in.target == Target::kTriggerNoise || in.target == Target::kTriggerDelay;
    auto add = [&](std::string name, std::vector<int> group, int phase = -1, const PhaseSlot* slot = nullptr) {
      Parameter p;
      p.name = std::move(name);
      p.target = in.target;
      p.distribution = in.distribution;
      p.mode = in.mode;
      p.knots = std::move(group);
      p.phase = phase;
      if (slot) p.phase_knots = slot->knots, p.phase_time = slot->time;
      if (trigger) p.noise = nominal.drive_phases[static_cast<std::size_t>(phase)].until->noise;
      p.nominal = NominalValue(p, nominal);
      p.id = ParameterId(p.name);
      CheckSupport(p);
      parameters_.push_back(std::move(p));
    };
    const bool knot_target = in.target == Target::kKnotTime || in.target == Target::kKnotLevel;
    if (knot_target && !nominal.drive_phases.empty()) {
      // A phased profile: its durations, time-outs, inner switches and plateaus.
      const auto slots = in.target == Target::kKnotTime
                             ? PhaseTimeSlots(nominal.drive_phases, model.knot_group_s)
                             : PhaseLevelSlots(nominal.drive_phases, in.mode == Mode::kFraction);
      for (const PhaseSlot& slot : slots)
        add(fmt::format("{}[{}]", KeyOf(in.target), slot.label), {}, slot.phase, &slot);
    } else if (knot_target) {
      const bool by_level = in.target == Target::kKnotLevel;
      const auto groups = KnotGroups(knots, by_level, model.knot_group_s);
      for (std::size_t g = 0; g < groups.size(); ++g) {
        const auto& first = knots[groups[g].front()];
        // t <= 0 is the start of the run, not a switch; a fraction of a zero
        // level is zero: neither would move anything.
        if (!by_level && first.time_s <= 0.0) continue;
        if (by_level && in.mode == Mode::kFraction && first.accel_mps2 == 0.0) continue;
        add(fmt::format("{}[{}]", KeyOf(in.target), g), groups[g]);
      }
    } else if (trigger) {
      if (in.target == Target::kTriggerNoise && in.mode != Mode::kOffset)
        throw std::invalid_argument("uncertainty.\"trigger.noise\": the draw is in units of each trigger's noise: "
                                    "mode = \"offset\" only");
      // One parameter per phase: trigger.noise for a trigger with a noise,
      // trigger.delay for a sensed trigger (an elapsed time is the clock).
      for (std::size_t i = 0; i < nominal.drive_phases.size(); ++i) {
        const std::optional<Trigger>& tr = nominal.drive_phases[i].until;
        if (!tr) continue;
        if (in.target == Target::kTriggerNoise && !(tr->noise > 0.0)) continue;
        if (in.target == Target::kTriggerDelay && tr->kind == TriggerKind::kElapsed) continue;
        add(fmt::format("{}[{}]", KeyOf(in.target), nominal.drive_phases[i].name), {}, static_cast<int>(i));
      }
    } else {
      add(KeyOf(in.target), {});
    }
  }
}

void SampleSpace::Draw(std::uint64_t seed, std::uint64_t index, std::vector<double>& draws) const {
  draws.resize(parameters_.size());
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    draws[p] = parameters_[p].distribution.FromUniform(UniformDraw(seed, index, parameters_[p].id));
  }
}

void SampleSpace::AppliedValues(const Scenario& nominal, std::span<const double> draws,
                                std::vector<double>& applied) const {
  applied.resize(parameters_.size());
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    const Parameter& par = parameters_[p];
    applied[p] = par.target == Target::kImpactLaw      ? draws[p]
                 : par.target == Target::kTriggerNoise ? NoisyTriggerValue(par, nominal, draws[p])
                                                       : Combine(par.mode, NominalValue(par, nominal), draws[p]);
    if (IsPhaseKnotParameter(par)) applied[p] = KeepPhaseTimePhysical(par, applied[p]);
  }
}

void SampleSpace::Apply(const Scenario& nominal, std::span<const double> applied, Scenario& out) const {
  if (nominal.profile.knots().size() != knot_count_) {
    throw std::invalid_argument(fmt::format(
        "uncertainty: the profile has {} knots, the sample space was built for {}",
        nominal.profile.knots().size(), knot_count_));
  }
  if (nominal.drive_phases.size() != phase_count_) {
    throw std::invalid_argument(fmt::format("uncertainty: the profile has {} phases, the sample space was built for {}",
                                            nominal.drive_phases.size(), phase_count_));
  }
  for (std::size_t i = 0; i < phase_count_; ++i) {
    const std::size_t n = nominal.drive_phases[i].level.knots().size();
    if (n != phase_knot_counts_[i]) {
      throw std::invalid_argument(fmt::format("uncertainty: phase {} has {} level knots, the sample space was built for {}",
                                              nominal.drive_phases[i].name, n, phase_knot_counts_[i]));
    }
  }
  out = nominal;
  std::vector<AccelerationProfile::Knot> knots;
  PhaseKnotEdits phase_edits;
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    const Parameter& par = parameters_[p];
    const double v = applied[p];
    switch (par.target) {
      case Target::kStepGap: out.step.gap_m = v; break;
      case Target::kStartSpeed: out.start_speed_mps = v; break;
      case Target::kStepHeight: out.step.height_m = v; break;
      case Target::kSliderMass: out.slider.mass_kg = v; break;
      case Target::kSliderStiffness: out.slider.stiffness_npm = v; break;
      case Target::kSliderDamping: out.slider.damping_nspm = v; break;
      case Target::kSliderRest: out.slider.rest_m = v; break;
      case Target::kSliderHeight: out.slider.height_m = v; break;
      case Target::kTireFriction: out.robot.tire_friction = v; break;
      case Target::kImpactLaw:
        out.simulation.impact = kImpactLaws[std::clamp<std::size_t>(static_cast<std::size_t>(v), 0,
                                                                     std::size(kImpactLaws) - 1)];
        break;
      case Target::kTriggerNoise: break;  // below: after the delays, which a contact's jitter adds to
      case Target::kTriggerDelay: out.drive_phases[static_cast<std::size_t>(par.phase)].until->delay_s = v; break;
      case Target::kKnotTime:
      case Target::kKnotLevel: {
        if (IsPhaseKnotParameter(par)) {
          phase_edits.Apply(par, nominal, v, out);
          break;
        }
        if (knots.empty()) knots = nominal.profile.knots();
        const double shift = v - NominalValue(par, nominal);
        for (int k : par.knots) {
          if (par.target == Target::kKnotTime) knots[k].time_s += shift;
          else knots[k].accel_mps2 = v;
        }
        break;
      }
    }
  }
  phase_edits.Finish(out);
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    const Parameter& par = parameters_[p];
    if (par.target != Target::kTriggerNoise) continue;
    Trigger& tr = *out.drive_phases[static_cast<std::size_t>(par.phase)].until;
    if (IsContactTrigger(tr.kind)) {
      tr.delay_s = std::max(0.0, tr.delay_s + applied[p] - NominalValue(par, nominal));
    } else {
      // On top of a knot_time jitter of an elapsed duration (0 without one).
      const double jitter = tr.threshold - NominalValue(par, nominal);
      tr.threshold = applied[p] + jitter;
      if (tr.kind == TriggerKind::kElapsed) tr.threshold = std::max(tr.threshold, 1e-6);
    }
  }
  if (!knots.empty()) {
    // A jitter larger than the time between two switches would reorder them:
    // keep the knots strictly increasing, 1 us apart at least.
    for (std::size_t k = 1; k < knots.size(); ++k) {
      knots[k].time_s = std::max(knots[k].time_s, knots[k - 1].time_s + 1e-6);
    }
    out.profile = AccelerationProfile(std::move(knots));
  }
}

}  // namespace stepsynth::robust
