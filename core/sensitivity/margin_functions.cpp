#include "core/sensitivity/margin_functions.hpp"

#include <algorithm>
#include <cmath>

namespace stepsynth {

const char* MarginName(MarginId id) {
  switch (id) {
    case MarginId::kFrontClearance: return "front_clearance";
    case MarginId::kRearClearance: return "rear_clearance";
    case MarginId::kTip: return "tip_margin";
    case MarginId::kNose: return "nose_margin";
    case MarginId::kTravel: return "travel_margin";
    case MarginId::kTraction: return "traction_margin";
    case MarginId::kCount: break;
  }
  return "?";
}

namespace {
bool Fired(const std::vector<int>* fired, GuardId id) {
  return fired != nullptr && !fired->empty() && (*fired)[static_cast<int>(id)] != 0;
}
}  // namespace

std::optional<double> MarginExpression(MarginId id, const RigidRun& run, double t, const double* y,
                                       const std::vector<int>* fired) {
  const RigidModel& m = run.model();
  const SimulationOptions& o = run.scenario().simulation;
  switch (id) {
    case MarginId::kFrontClearance:
    case MarginId::kRearClearance: {
      if (!m.step.HasStep()) return std::nullopt;
      const BothWheels wh = ComputeWheels(m, run.state().mode.pivot, y);
      const bool front = id == MarginId::kFrontClearance;
      const WheelKinematics& w = front ? wh.front : wh.rear;
      const bool recorded = Fired(fired, front ? GuardId::kFrontClearanceMin : GuardId::kRearClearanceMin) ||
                            Fired(fired, front ? GuardId::kFrontCross : GuardId::kRearCross);
      if (w.x > m.step.riser_x_m && !recorded) return std::nullopt;  // RigidRun::Track
      return m.step.Clearance(w.x, w.z);
    }
    case MarginId::kTip: return o.tip_limit_rad - y[kItheta];
    case MarginId::kNose: return o.nose_limit_rad + y[kItheta];
    case MarginId::kTravel: {
      double left = std::min(m.delta_rear_stop - y[kIdelta], y[kIdelta] - m.delta_front_stop);
      if (Fired(fired, GuardId::kRearStopHit) || Fired(fired, GuardId::kFrontStopHit)) {
        const Slider& s = run.scenario().slider;
        const double speed = std::abs(y[kIdeltaDot]);
        left = std::min(left, -(s.stiffness_npm > 0 ? speed * std::sqrt(s.mass_kg / s.stiffness_npm) : speed));
      }
      return left;
    }
    case MarginId::kTraction: {
      const GuardContext c = run.ContextAt(t, y, true);
      if (!c.has_dynamics) return std::nullopt;  // RigidRun::Guards notes the friction only with a solve
      return m.tire_friction - std::min(c.dynamics.friction_required, kFrictionCap);
    }
    case MarginId::kCount: break;
  }
  return std::nullopt;
}

double MarginOf(MarginId id, const Margins& m) {
  switch (id) {
    case MarginId::kFrontClearance: return m.front_clearance_m;
    case MarginId::kRearClearance: return m.rear_clearance_m;
    case MarginId::kTip: return m.tip_margin_rad;
    case MarginId::kNose: return m.nose_margin_rad;
    case MarginId::kTravel: return m.travel_margin_m;
    case MarginId::kTraction: return m.traction_margin;
    case MarginId::kCount: break;
  }
  return 0.0;
}

}  // namespace stepsynth
