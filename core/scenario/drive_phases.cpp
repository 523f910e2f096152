#include "core/scenario/drive_phases.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth {

bool IsContactTrigger(TriggerKind kind) {
  return kind == TriggerKind::kFrontTouchdown || kind == TriggerKind::kRearTouchdown ||
         kind == TriggerKind::kFrontLiftoff || kind == TriggerKind::kRearLiftoff;
}

namespace {

class PhaseErrors {
 public:
  std::vector<DrivePhaseError> errors;
  void Add(size_t i, const std::string& field, const std::string& what) {
    const std::string key = fmt::format("profile.phases[{}].{}", i, field);
    errors.push_back({key, fmt::format("{}: {}", key, what)});
  }
};

void CheckTrigger(PhaseErrors& e, size_t i, const Trigger& tr) {
  const std::string field = fmt::format("until.{}", ToString(tr.kind));
  if (!std::isfinite(tr.threshold)) e.Add(i, field, fmt::format("{} must be a finite number", tr.threshold));
  if ((tr.kind == TriggerKind::kElapsed || tr.kind == TriggerKind::kEncoderDistance) && !(tr.threshold > 0.0))
    e.Add(i, field, fmt::format("{} must be > 0 ({})", tr.threshold, tr.kind == TriggerKind::kElapsed ? "s" : "m"));
  if (!std::isfinite(tr.delay_s) || tr.delay_s < 0.0)
    e.Add(i, "until.delay", fmt::format("{} s must be finite and >= 0", tr.delay_s));
  if (!std::isfinite(tr.noise) || tr.noise < 0.0)
    e.Add(i, "until.noise", fmt::format("{} must be finite and >= 0", tr.noise));
}

}  // namespace

std::vector<DrivePhaseError> CheckDrivePhases(const std::vector<DrivePhase>& phases) {
  PhaseErrors e;
  std::set<std::string> names;
  for (size_t i = 0; i < phases.size(); ++i) {
    const DrivePhase& p = phases[i];
    if (p.name.empty()) e.Add(i, "name", "must be a non-empty string");
    if (!p.name.empty() && !names.insert(p.name).second)
      e.Add(i, "name", fmt::format("\"{}\" is used by an earlier phase (names must be unique)", p.name));
    if (p.level.knots().empty()) {
      e.Add(i, "accel", "give accel (a level) or knots ([[t, a], ...], t from the phase start)");
    } else if (p.level.knots().front().time_s < 0.0) {
      e.Add(i, "knots", fmt::format("first time {} s must be >= 0 (times from the phase start)",
                                    p.level.knots().front().time_s));
    }
    if (!(p.timeout_s > 0.0)) e.Add(i, "timeout", fmt::format("{} s must be > 0", p.timeout_s));
    if (p.until) CheckTrigger(e, i, *p.until);
    if (i + 1 == phases.size() && p.Ends())
      e.Add(i, p.until ? "until" : "timeout",
            fmt::format("the last phase (\"{}\") drives to the end of the run: give it no until and no "
                        "timeout (add a final phase after it)",
                        p.name));
  }
  return e.errors;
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

bool DriveProgress::FinishedAt(double t) const {
  if (!Active()) return true;
  const AccelerationProfile& level = Current().level;
  if (level.Acceleration(t - start_t) != 0.0) return false;
  for (const auto& k : level.knots())
    if (k.time_s > t - start_t && k.accel_mps2 != 0.0) return false;
  for (size_t i = index + 1; i < phases->size(); ++i)
    for (const auto& k : (*phases)[i].level.knots())
      if (k.accel_mps2 != 0.0) return false;
  return true;
}

}  // namespace stepsynth
