#include "problems/progress.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "core/model/rest_criterion.hpp"
#include "io/units.hpp"

namespace stepsynth::problems {

const char* ToString(ClimbStage stage) {
  switch (stage) {
    case ClimbStage::kNone: return "no stage of the climb";
    case ClimbStage::kFrontLifts: return "front lifts";
    case ClimbStage::kFrontOverRiser: return "front over the riser";
    case ClimbStage::kFrontOnTop: return "front on the top";
    case ClimbStage::kRearUnloads: return "rear unloads";
    case ClimbStage::kRearLifts: return "rear lifts";
    case ClimbStage::kRearOverCorner: return "rear over the corner";
    case ClimbStage::kRearOnTop: return "rear on the top";
    case ClimbStage::kAtRest: return "at rest on the top";
  }
  return "?";
}

namespace {

constexpr double kMaxFraction = 0.999;          // keeps P below the next integer
constexpr double kClearanceScale_m = 0.005;     // a clearance of 5 mm is "most of the way"
constexpr double kNever = std::numeric_limits<double>::infinity();

/// The only place that reads event kinds: the milestone an event marks, if any.
std::optional<ClimbStage> MilestoneOfEvent(const Event& e) {
  if (e.Is(EventKind::kLiftoff, Side::kFront)) return ClimbStage::kFrontLifts;
  if (e.Is(EventKind::kOverRiser, Side::kFront)) return ClimbStage::kFrontOverRiser;
  if (e.Is(EventKind::kLandingTop, Side::kFront)) return ClimbStage::kFrontOnTop;
  // A rear-driven wheel at zero load enters the skid mode instead of lifting (docs/model.md): unloaded too.
  if (e.Is(EventKind::kLiftoff, Side::kRear) || e.Is(EventKind::kSkidStart, Side::kRear)) return ClimbStage::kRearUnloads;
  if (e.Is(EventKind::kOverRiser, Side::kRear)) return ClimbStage::kRearOverCorner;
  if (e.Is(EventKind::kLandingTop, Side::kRear)) return ClimbStage::kRearOnTop;
  return std::nullopt;
}

/// First time >= after at which an event marks `stage`; kNever if none.
double FirstEventTime(const Result& r, ClimbStage stage, double after) {
  for (const Event& e : r.events)
    if (e.t_s >= after && MilestoneOfEvent(e) == stage) return e.t_s;
  return kNever;
}

double Clamp01(double f) { return std::isfinite(f) ? std::clamp(f, 0.0, kMaxFraction) : 0.0; }
double Squash(double clearance_m) {
  return std::isfinite(clearance_m) ? Clamp01(0.5 + 0.5 * std::tanh(clearance_m / kClearanceScale_m)) : 0.0;
}

/// Rear axle height above its first sample; the first sample time at or after
/// `after` when it reached `rise_m`, kNever if never.
double RearRiseTime(const Result& r, double after, double rise_m) {
  if (r.trajectory.empty()) return kNever;
  const double z0 = r.trajectory.front().z_m;
  for (const Sample& s : r.trajectory)
    if (s.t_s >= after && s.z_m - z0 >= rise_m) return s.t_s;
  return kNever;
}

/// 1 - (least load from `after` on) / (load at `after`): how far a wheel unloaded.
template <typename Load>
double Unloading(const Result& r, double after, double fallback_ref_n, Load load) {
  double ref = NAN, least = kNever;
  for (const Sample& s : r.trajectory) {
    if (s.t_s < after) continue;
    if (std::isnan(ref)) ref = load(s);
    least = std::min(least, load(s));
  }
  if (std::isnan(ref)) return 0.0;
  if (!(ref > 0.0)) ref = fallback_ref_n;
  return Clamp01(1.0 - least / ref);
}

/// How close a wheel came to being over the corner: the largest, over the
/// samples from `after` on, of min(its lowest point's rise / H, 1 - its
/// foremost point's distance to the riser line / that distance at `after`).
/// 1 when it was at the riser line at least H up. `front`: the front wheel
/// (axle at x + L cos theta, z + L sin theta), else the rear one (x, z).
double OverCornerReach(const Result& r, const Scenario& sc, double after, bool front) {
  if (r.trajectory.empty() || !(sc.step.height_m > 0)) return 0.0;
  const Sample& first = r.trajectory.front();
  const double L = sc.robot.wheelbase_m, rw = sc.robot.wheel_radius_m, H = sc.step.height_m;
  const double riser_x = first.x_m + L * std::cos(first.theta_rad) + rw + sc.step.gap_m;
  auto wheel_x = [&](const Sample& s) { return front ? s.x_m + L * std::cos(s.theta_rad) : s.x_m; };
  auto wheel_rise = [&](const Sample& s) {
    return (s.z_m - first.z_m) + (front ? L * (std::sin(s.theta_rad) - std::sin(first.theta_rad)) : 0.0);
  };
  double d0 = NAN, best = 0.0;
  for (const Sample& s : r.trajectory) {
    if (s.t_s < after) continue;
    const double d = riser_x - (wheel_x(s) + rw);
    if (std::isnan(d0)) d0 = std::max(d, 0.01);
    best = std::max(best, std::min(wheel_rise(s) / H, 1.0 - std::max(d, 0.0) / d0));
  }
  return Clamp01(best);
}

/// How near a state on the top is to the rest thresholds of
/// core/model/rest_criterion.hpp, in [0, 1]: the product over pitch, pitch
/// rate, slider speed and slider swing of min(1, threshold / value). A run
/// that stays on the top but never comes to rest (a lightly damped slider
/// still swinging when the run ends) thus still has a slope toward rest.
double RestCloseness(const Sample& s, const Scenario& sc) {
  const SimulationOptions& o = sc.simulation;
  auto ratio = [](double threshold, double value) {
    value = std::abs(value);
    return value <= threshold ? 1.0 : threshold / value;
  };
  const double swing = SliderSwing(sc.slider, s.theta_rad, s.delta_m, s.delta_dot_mps);
  const double c = ratio(o.rest_pitch_rad, s.theta_rad) * ratio(o.rest_pitch_rate_radps, s.theta_dot_radps) *
                   ratio(o.rest_slider_speed_mps, s.delta_dot_mps) * ratio(o.rest_slider_swing_m, swing);
  return std::isfinite(c) ? c : 0.0;
}

/// The continuation inside the stage after `reached` (times[k]: when milestone k happened).
double Fraction(const Result& r, const Scenario& sc, ClimbStage reached, const std::array<double, kClimbStages + 1>& t) {
  const double H = sc.step.height_m, L = sc.robot.wheelbase_m;
  const double weight_n = (sc.robot.mass_kg + sc.slider.mass_kg) * kStandardGravity;
  switch (reached) {
    case ClimbStage::kNone:  // the front wheel unloads before it lifts
      return Unloading(r, 0.0, 0.5 * weight_n, [](const Sample& s) { return s.front_load_n; });
    case ClimbStage::kFrontLifts: {  // pitch gained (that lifts the front wheel by H), and lifted where the riser is
      const double needed = std::asin(std::clamp(H / L, 0.05, 0.99));
      return Clamp01(0.25 * std::min(1.0, r.peaks.theta_max_rad / needed) + 0.75 * OverCornerReach(r, sc, t[1], true));
    }
    case ClimbStage::kFrontOverRiser: return Squash(r.margins.front_clearance_m);
    case ClimbStage::kFrontOnTop:
      return Unloading(r, t[3], 0.5 * weight_n, [](const Sample& s) { return s.rear_load_n; });
    case ClimbStage::kRearUnloads: {
      if (r.trajectory.empty() || !(H > 0)) return 0.0;
      const double z0 = r.trajectory.front().z_m;
      double rise = 0.0;
      for (const Sample& s : r.trajectory)
        if (s.t_s >= t[4]) rise = std::max(rise, s.z_m - z0);
      return Clamp01(rise / H);
    }
    case ClimbStage::kRearLifts:  // lifted where the riser is, and clear of the corner
      return Clamp01(0.75 * OverCornerReach(r, sc, t[5], false) + 0.25 * Squash(r.margins.rear_clearance_m));
    case ClimbStage::kRearOverCorner: {  // clear of the corner, and not nosing over before the rear lands
      const double nose = r.margins.nose_margin_rad / std::max(sc.simulation.nose_limit_rad, 1e-3);
      return Clamp01(0.5 * Squash(r.margins.rear_clearance_m) + 0.5 * Clamp01(nose));
    }
    case ClimbStage::kRearOnTop: {  // held on the top, and (still there at the end) how near to rest
      const double settle = std::max(sc.simulation.settle_time_s, 1e-3);
      const double held = Clamp01((r.end_time_s - t[7]) / settle);
      const bool still_on_top = r.outcome == Outcome::kTimeout && !r.trajectory.empty();
      return Clamp01(0.75 * held + (still_on_top ? 0.25 * RestCloseness(r.trajectory.back(), sc) : 0.0));
    }
    case ClimbStage::kAtRest: return 0.0;
  }
  return 0.0;
}

}  // namespace

ClimbProgressParts MeasureClimbProgress(const Result& r, const Scenario& sc) {
  ClimbProgressParts p;
  if (r.Climbed()) {
    p.stage = ClimbStage::kAtRest;
    p.value = kClimbStages;
    return p;
  }
  // t[k]: when milestone k happened (in order), kNever once one is missing.
  std::array<double, kClimbStages + 1> t;
  t.fill(kNever);
  t[0] = 0.0;
  int k = 0;
  for (int next = 1; next < kClimbStages; ++next) {
    const auto stage = static_cast<ClimbStage>(next);
    double when = kNever;
    if (stage == ClimbStage::kRearLifts) {
      when = RearRiseTime(r, t[next - 1], sc.step.height_m);
      // Without samples the rise is seen only through the rear crossing the riser.
      if (r.trajectory.empty()) when = FirstEventTime(r, ClimbStage::kRearOverCorner, t[next - 1]);
    } else if (stage == ClimbStage::kRearOverCorner) {
      when = FirstEventTime(r, stage, t[next - 2]);  // the crossing may come a sample before the rise is seen
    } else {
      when = FirstEventTime(r, stage, t[next - 1]);
    }
    if (when == kNever) break;
    t[next] = std::max(when, t[next - 1]);
    k = next;
  }
  p.stage = static_cast<ClimbStage>(k);
  p.fraction = Fraction(r, sc, p.stage, t);
  p.value = k + p.fraction;
  return p;
}

std::vector<std::string> ClimbStageNames(const Result& r, const Scenario& sc) {
  std::vector<std::string> names;
  const int reached = static_cast<int>(MeasureClimbProgress(r, sc).stage);
  for (int k = 1; k <= reached; ++k) names.emplace_back(ToString(static_cast<ClimbStage>(k)));
  return names;
}

}  // namespace stepsynth::problems
