#include "core/sim/failure_margins.hpp"

#include <algorithm>
#include <cmath>

namespace stepsynth {

namespace {

/// A violated margin: kept if negative, else the unmeasured violation.
void Violated(double& margin) {
  if (std::isnan(margin)) return;
  margin = std::min(margin, -kUnmeasuredViolation);
}

/// A wheel that stopped short of the corner: its least distance to it, negated.
void ShortOfTheCorner(double& clearance) {
  if (std::isnan(clearance)) return;
  clearance = std::isfinite(clearance) ? std::min(-std::abs(clearance), -kUnmeasuredViolation) : -kUnmeasuredViolation;
}

}  // namespace

void MarkFailedMargins(Outcome outcome, bool front_on_top, Margins& m) {
  switch (outcome) {
    case Outcome::kFlippedBackward: Violated(m.tip_margin_rad); return;
    case Outcome::kFlippedForward: Violated(m.nose_margin_rad); return;
    case Outcome::kFrontBlocked: Violated(m.front_clearance_m); break;
    case Outcome::kRearBlocked:
    case Outcome::kFellBack: Violated(m.rear_clearance_m); break;
    case Outcome::kStalled: ShortOfTheCorner(front_on_top ? m.rear_clearance_m : m.front_clearance_m); break;
    default: return;
  }
  if (!std::isnan(m.climb_margin_m)) m.climb_margin_m = std::min(m.front_clearance_m, m.rear_clearance_m);
}

void MarkFailedMargins(Result& r) {
  if (!r.margins_known) return;
  const bool front_on_top = !r.events.empty() && r.events.back().to.front == Surface::kTop;
  MarkFailedMargins(r.outcome, front_on_top, r.margins);
}

}  // namespace stepsynth
