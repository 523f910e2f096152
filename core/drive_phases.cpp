#include "core/drive_phases.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth {

const char* ToString(TriggerKind kind) {
  switch (kind) {
    case TriggerKind::kElapsed: return "elapsed";
    case TriggerKind::kPitchAbove: return "pitch_above";
    case TriggerKind::kPitchBelow: return "pitch_below";
    case TriggerKind::kPitchRateAbove: return "pitch_rate_above";
    case TriggerKind::kPitchRateBelow: return "pitch_rate_below";
    case TriggerKind::kRangeBelow: return "range_below";
    case TriggerKind::kEncoderDistance: return "encoder_distance";
    case TriggerKind::kFrontTouchdown: return "front_touchdown";
    case TriggerKind::kRearTouchdown: return "rear_touchdown";
    case TriggerKind::kFrontLiftoff: return "front_liftoff";
    case TriggerKind::kRearLiftoff: return "rear_liftoff";
  }
  return "?";
}

bool IsContactTrigger(TriggerKind kind) {
  return kind == TriggerKind::kFrontTouchdown || kind == TriggerKind::kRearTouchdown ||
         kind == TriggerKind::kFrontLiftoff || kind == TriggerKind::kRearLiftoff;
}

namespace {

[[noreturn]] void Fail(size_t i, const std::string& field, const std::string& what) {
  throw std::invalid_argument(fmt::format("profile.phases[{}].{}: {}", i, field, what));
}

void ValidateTrigger(size_t i, const Trigger& tr) {
  if (!std::isfinite(tr.threshold)) Fail(i, "until", fmt::format("threshold {} must be finite", tr.threshold));
  if (tr.kind == TriggerKind::kElapsed && !(tr.threshold > 0.0))
    Fail(i, "until.elapsed", fmt::format("{} s must be > 0", tr.threshold));
  if (tr.kind == TriggerKind::kEncoderDistance && !(tr.threshold > 0.0))
    Fail(i, "until.encoder_distance", fmt::format("{} m must be > 0", tr.threshold));
  if (!std::isfinite(tr.delay_s) || tr.delay_s < 0.0)
    Fail(i, "until.delay", fmt::format("{} s must be finite and >= 0", tr.delay_s));
  if (!std::isfinite(tr.noise) || tr.noise < 0.0)
    Fail(i, "until.noise", fmt::format("{} must be finite and >= 0", tr.noise));
}

}  // namespace

void ValidateDrivePhases(const std::vector<DrivePhase>& phases) {
  std::set<std::string> names;
  for (size_t i = 0; i < phases.size(); ++i) {
    const DrivePhase& p = phases[i];
    if (p.name.empty()) Fail(i, "name", "must be a non-empty string");
    if (!names.insert(p.name).second) Fail(i, "name", fmt::format("\"{}\" is used by an earlier phase", p.name));
    if (p.level.knots().empty()) Fail(i, "accel", "give accel (a level) or knots ([[t, a], ...] from the phase start)");
    if (p.level.knots().front().time_s < 0.0)
      Fail(i, "knots", fmt::format("first time {} s must be >= 0 (times from the phase start)",
                                   p.level.knots().front().time_s));
    if (!(p.timeout_s > 0.0)) Fail(i, "timeout", fmt::format("{} s must be > 0", p.timeout_s));
    if (p.until) ValidateTrigger(i, *p.until);
    const bool last = i + 1 == phases.size();
    if (last && p.Ends())
      Fail(i, "until", fmt::format("the last phase (\"{}\") drives to the end of the run: give it no until and no "
                                   "timeout (add a final phase after it)",
                                   p.name));
  }
}

double DriveProgress::NextStop(double t) const {
  double stop = std::numeric_limits<double>::infinity();
  if (!Active()) return stop;
  const DrivePhase& p = Current();
  if (switch_at && *switch_at > t) stop = std::min(stop, *switch_at);
  if (p.timeout_s < std::numeric_limits<double>::infinity()) {
    const double timeout_at = start_t + p.timeout_s;
    if (timeout_at > t) stop = std::min(stop, timeout_at);
  }
  for (double k : p.level.BreakpointsBetween(t - start_t, stop - start_t)) {
    if (start_t + k > t + 1e-12) return std::min(stop, start_t + k);
  }
  return stop;
}

bool DriveProgress::DrivesAheadFrom() const {
  if (!Active()) return false;
  for (size_t i = index; i < phases->size(); ++i)
    for (const auto& k : (*phases)[i].level.knots())
      if (k.accel_mps2 > 0.0) return true;
  return false;
}

}  // namespace stepsynth
