#include "core/sim/phase_replay.hpp"

#include <limits>

namespace stepsynth {

AccelerationProfile ReplayedProfile(const std::vector<DrivePhase>& phases, const std::vector<Event>& events) {
  if (phases.empty()) return AccelerationProfile();
  std::vector<double> starts = {0.0};
  for (const Event& e : events)
    if (e.kind == EventKind::kTrigger && starts.size() < phases.size()) starts.push_back(e.t_s);
  std::vector<AccelerationProfile::Knot> knots;
  for (size_t i = 0; i < starts.size(); ++i) {
    const AccelerationProfile& level = phases[i].level;
    const double start = starts[i] + (i == 0 ? 0.0 : kSwitchRamp_s);
    const double end = i + 1 < starts.size() ? starts[i + 1] : std::numeric_limits<double>::infinity();
    knots.push_back({start, level.Acceleration(start - starts[i])});
    for (const AccelerationProfile::Knot& k : level.knots())
      if (starts[i] + k.time_s > start && starts[i] + k.time_s < end) knots.push_back({starts[i] + k.time_s, k.accel_mps2});
    if (end > knots.back().time_s && end < std::numeric_limits<double>::infinity())
      knots.push_back({end, level.Acceleration(end - starts[i])});
  }
  return AccelerationProfile(std::move(knots));
}

}  // namespace stepsynth
