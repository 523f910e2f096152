#include "core/sensitivity/discrete_values.hpp"

namespace stepsynth {

DiscreteValues DiscreteValuesOf(const SimState& s) {
  return {s.drive.start_t,
          s.drive.start_x,
          s.drive.switch_at.value_or(0.0),
          s.step_rim.start_time_s,
          s.step_rim.start_speed_mps,
          s.slip_rim.start_time_s,
          s.slip_rim.start_speed_mps};
}

void SetDiscreteValues(SimState& s, const DiscreteValues& v) {
  s.drive.start_t = v[0];
  s.drive.start_x = v[1];
  if (s.drive.switch_at) s.drive.switch_at = v[2];
  s.step_rim.start_time_s = v[3];
  s.step_rim.start_speed_mps = v[4];
  s.slip_rim.start_time_s = v[5];
  s.slip_rim.start_speed_mps = v[6];
}

}  // namespace stepsynth
