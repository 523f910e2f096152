#include "problems/phase_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "problems/design_space.hpp"

namespace stepsynth::problems {

namespace {

constexpr TriggerKind kContinuousKinds[] = {TriggerKind::kElapsed,        TriggerKind::kPitchAbove,
                                            TriggerKind::kPitchBelow,     TriggerKind::kPitchRateAbove,
                                            TriggerKind::kPitchRateBelow, TriggerKind::kRangeBelow,
                                            TriggerKind::kEncoderDistance};

Dimension DimensionOf(TriggerKind kind) {
  switch (kind) {
    case TriggerKind::kElapsed: return Dimension::kTime;
    case TriggerKind::kPitchAbove:
    case TriggerKind::kPitchBelow: return Dimension::kAngle;
    case TriggerKind::kPitchRateAbove:
    case TriggerKind::kPitchRateBelow: return Dimension::kAngularSpeed;
    default: return Dimension::kLength;
  }
}

/// One static entry per suffix: "phases.<name>.accel", ".delay", ".<kind>".
struct PhaseInfo {
  std::string suffix;
  ParameterInfo info;
};
const std::vector<PhaseInfo>& PhaseInfos() {
  static const std::vector<PhaseInfo> kInfos = [] {
    std::vector<PhaseInfo> v;
    v.push_back({"accel", {"phases.<name>.accel", Dimension::kAcceleration, "the level a drive phase holds (signed)"}});
    v.back().info.phase = PhaseMember::kLevel;
    v.push_back({"delay", {"phases.<name>.delay", Dimension::kTime, "a trigger's sensing + acting delay"}});
    v.back().info.phase = PhaseMember::kDelay;
    for (TriggerKind k : kContinuousKinds) {
      v.push_back({ToString(k), {"phases.<name>.<trigger>", DimensionOf(k), "a trigger's threshold"}});
      v.back().info.phase = PhaseMember::kThreshold;
    }
    return v;
  }();
  return kInfos;
}

}  // namespace

std::optional<PhaseKey> SplitPhaseKey(const std::string& key) {
  constexpr std::string_view kPrefix = "phases.";
  if (key.rfind(kPrefix, 0) != 0) return std::nullopt;
  const std::size_t dot = key.rfind('.');
  if (dot <= kPrefix.size() || dot + 1 >= key.size()) return std::nullopt;
  return PhaseKey{key.substr(kPrefix.size(), dot - kPrefix.size()), key.substr(dot + 1)};
}

const ParameterInfo* FindPhaseParameter(const std::string& key) {
  const std::optional<PhaseKey> k = SplitPhaseKey(key);
  if (!k) return nullptr;
  for (const PhaseInfo& p : PhaseInfos())
    if (p.suffix == k->suffix) return &p.info;
  return nullptr;
}

const char* PhaseParameterForms() {
  return "phases.<name>.accel, phases.<name>.delay, phases.<name>.<trigger kind> (elapsed, pitch_above, "
         "pitch_below, pitch_rate_above, pitch_rate_below, range_below, encoder_distance)";
}

int ResolvePhase(const std::vector<DrivePhase>& phases, const std::string& key, PhaseMember member) {
  const std::optional<PhaseKey> k = SplitPhaseKey(key);
  if (!k) throw std::invalid_argument(fmt::format("{}: not a phase parameter ({})", key, PhaseParameterForms()));
  const auto it = std::find_if(phases.begin(), phases.end(), [&](const DrivePhase& p) { return p.name == k->phase; });
  if (it == phases.end())
    throw std::invalid_argument(fmt::format("{}: the base scenario has no drive phase \"{}\" (profile.phases)", key, k->phase));
  if (member != PhaseMember::kLevel && !it->until)
    throw std::invalid_argument(fmt::format("{}: phase \"{}\" has no trigger (until)", key, k->phase));
  if (member == PhaseMember::kThreshold && k->suffix != ToString(it->until->kind))
    throw std::invalid_argument(fmt::format("{}: phase \"{}\" ends on {}, not {}", key, k->phase,
                                            ToString(it->until->kind), k->suffix));
  return static_cast<int>(it - phases.begin());
}

double PhaseValue(const DrivePhase& phase, PhaseMember member) {
  switch (member) {
    case PhaseMember::kThreshold: return phase.until->threshold;
    case PhaseMember::kDelay: return phase.until->delay_s;
    case PhaseMember::kLevel: return phase.level.knots().empty() ? 0.0 : phase.level.knots().back().accel_mps2;
    case PhaseMember::kNone: break;
  }
  return NAN;
}

namespace {
AccelerationProfile WithKnot(const AccelerationProfile& level, bool last, double accel) {
  std::vector<AccelerationProfile::Knot> knots = level.knots();
  if (knots.empty()) return AccelerationProfile({{0.0, accel}});
  (last ? knots.back() : knots.front()).accel_mps2 = accel;
  return AccelerationProfile(std::move(knots));
}
}  // namespace

void SetPhaseValue(std::vector<DrivePhase>& phases, int index, PhaseMember member, double value) {
  DrivePhase& p = phases.at(static_cast<std::size_t>(index));
  switch (member) {
    case PhaseMember::kThreshold: p.until->threshold = value; break;
    case PhaseMember::kDelay: p.until->delay_s = value; break;
    case PhaseMember::kLevel:
      p.level = WithKnot(p.level, true, value);
      if (static_cast<std::size_t>(index) + 1 < phases.size() && phases[index + 1].level.knots().size() >= 2)
        phases[index + 1].level = WithKnot(phases[index + 1].level, false, value);
      break;
    case PhaseMember::kNone: break;
  }
}

double PhasesPeakAbs(const std::vector<DrivePhase>& phases) {
  double peak = 0.0;
  for (const DrivePhase& p : phases) peak = std::max(peak, p.level.PeakAbsAcceleration());
  return peak;
}

double PeakDriveAccel(const Scenario& scenario) {
  return std::max(scenario.profile.PeakAbsAcceleration(), PhasesPeakAbs(scenario.drive_phases));
}

double PhasesIntegralOfSquare(const std::vector<DrivePhase>& phases) {
  double sum = 0.0;
  for (const DrivePhase& p : phases) {
    double duration = p.timeout_s;
    if (p.until && p.until->kind == TriggerKind::kElapsed)
      duration = std::min(duration, p.until->threshold + p.until->delay_s);
    if (p.level.PeakAbsAcceleration() == 0.0) continue;
    // An open-ended phase counts to its last knot if it ends at a = 0 there.
    if (!std::isfinite(duration) && p.level.knots().back().accel_mps2 == 0.0) duration = p.level.knots().back().time_s;
    if (!std::isfinite(duration))
      throw std::invalid_argument(fmt::format(
          "phase \"{}\": the squared-acceleration objective needs its duration: an elapsed trigger or a time-out", p.name));
    // Exact for piecewise-linear a(t): Simpson's rule on each linear piece.
    std::vector<double> ts = {0.0};
    for (double k : p.level.BreakpointsBetween(0.0, duration)) ts.push_back(k);
    ts.push_back(duration);
    for (std::size_t i = 1; i < ts.size(); ++i) {
      const double a = p.level.Acceleration(ts[i - 1]), b = p.level.Acceleration(ts[i]);
      sum += (ts[i] - ts[i - 1]) * (a * a + a * b + b * b) / 3.0;
    }
  }
  return sum;
}

}  // namespace stepsynth::problems
