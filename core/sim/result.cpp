// Outcome names and the human-readable reports of a Result.
#include "core/sim/result.hpp"

#include <cmath>
#include <iterator>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

#include "core/sim/step_touch.hpp"
#include "io/unit_system.hpp"

namespace stepsynth {

bool IsSuccess(Outcome o) { return o == Outcome::kClimbed; }

std::string ToString(const Event& event) {
  if (event.side == Side::kNone) return ToString(event.kind);
  return fmt::format("{}_{}", ToString(event.side), ToString(event.kind));
}

void Result::AddWarning(WarningKind kind, double t_s, std::string text) {
  for (Warning& w : warnings) {
    if (w.kind == kind) {
      ++w.count;
      return;
    }
  }
  warnings.push_back(Warning{kind, 1, t_s, std::move(text)});
}

long Result::WarningCount(WarningKind kind) const {
  for (const Warning& w : warnings)
    if (w.kind == kind) return w.count;
  return 0;
}

void Result::Fail(std::string why) {
  outcome = Outcome::kSolverFailure;
  message = std::move(why);
  margins_known = false;
}

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRpmPerRadps = 60.0 / (2.0 * std::numbers::pi);

using Buffer = fmt::memory_buffer;

/// "OK" for a margin >= 0, "VIOLATED" below, "n/a" when it is not a number,
/// "unknown" when the run failed (its margins say nothing).
std::string_view Flag(double margin, bool known) {
  if (!known) return "unknown";
  if (std::isnan(margin)) return "n/a";
  return margin >= 0.0 ? "OK" : "VIOLATED";
}

/// One margin line; `scale` takes the SI value to `unit`.
void MarginLine(Buffer& out, std::string_view name, double value, double scale, std::string_view unit, int digits,
                bool known) {
  if (!known) {
    fmt::format_to(std::back_inserter(out), "  {:<16} {:>10} {:<3} {}\n", name, "-", unit, Flag(value, known));
    return;
  }
  fmt::format_to(std::back_inserter(out), "  {:<16} {:>+10.{}f} {:<3} {}\n", name, value * scale, digits, unit,
                 Flag(value, known));
}

void AppendBrief(Buffer& out, const Result& r, UnitSystem u) {
  auto it = std::back_inserter(out);
  fmt::format_to(it, "outcome: {} ({})\n", ToString(r.outcome), IsSuccess(r.outcome) ? "success" : "failure");
  if (!r.message.empty()) fmt::format_to(it, "message: {}\n", r.message);
  fmt::format_to(it, "end time: {:.4f} s, {} events, {} samples\n", r.end_time_s, r.events.size(), r.trajectory.size());
  if (r.rest_time_s) fmt::format_to(it, "at rest on the top from: {:.4f} s\n", *r.rest_time_s);

  const Margins& m = r.margins;
  out.append(std::string_view(r.margins_known ? "margins (negative = violated):\n" : "margins (unknown: the run failed):\n"));
  const double length = LengthIn(1.0, u);
  const char* lu = LengthUnit(u);
  const int ld = u == UnitSystem::kImperial ? 4 : 3;  // 0.001 mm, 0.0001 in
  MarginLine(out, "climb_margin", m.climb_margin_m, length, lu, ld, r.margins_known);
  MarginLine(out, "front_clearance", m.front_clearance_m, length, lu, ld, r.margins_known);
  MarginLine(out, "rear_clearance", m.rear_clearance_m, length, lu, ld, r.margins_known);
  MarginLine(out, "tip_margin", m.tip_margin_rad, kDegPerRad, "deg", 3, r.margins_known);
  MarginLine(out, "nose_margin", m.nose_margin_rad, kDegPerRad, "deg", 3, r.margins_known);
  MarginLine(out, "travel_margin", m.travel_margin_m, length, lu, ld, r.margins_known);
  MarginLine(out, "traction_margin", m.traction_margin, 1.0, "", 3, r.margins_known);
  if (m.torque_margin_nm) MarginLine(out, "torque_margin", *m.torque_margin_nm, 1.0, "N m", 3, r.margins_known);
  const StepTouches touches = ClassifyStepTouches(r.events);
  fmt::format_to(it, "step touches (clear, corner, face, foot): front {}, rear {}\n", ToString(touches.front),
                 ToString(touches.rear));

  const Peaks& p = r.peaks;
  fmt::format_to(it,
                 "peaks: theta {:+.2f} deg at {:.3f} s / {:+.2f} deg at {:.3f} s, "
                 "delta {} .. {}, friction required {:.3f}\n",
                 p.theta_max_rad * kDegPerRad, p.theta_max_time_s, p.theta_min_rad * kDegPerRad, p.theta_min_time_s,
                 ShowLength(p.delta_min_m, u, true), ShowLength(p.delta_max_m, u, true), p.friction_required_max);
  fmt::format_to(it,
                 "drive at the wheels: peak torque rear {:.3f} N m, front {:.3f} N m; peak wheel speed "
                 "rear {:.0f} rpm, front {:.0f} rpm; peak power {:.1f} W\n",
                 p.rear_torque_max_nm, p.front_torque_max_nm, p.rear_wheel_speed_max_radps * kRpmPerRadps,
                 p.front_wheel_speed_max_radps * kRpmPerRadps, p.drive_power_max_w);

  const SolverStats& s = r.solver;
  fmt::format_to(it,
                 "solver: {} steps, {} rhs evals, {} root evals, {} restarts, "
                 "{} error-test failures, {} nonlinear failures\n",
                 s.steps, s.rhs_evals, s.root_evals, s.restarts, s.error_test_failures, s.nonlinear_failures);
  if (r.warnings.empty()) return;
  fmt::format_to(it, "warnings:\n");
  for (const Warning& w : r.warnings) {
    fmt::format_to(it, "  {} x{} (first at t = {:.4f} s): {}\n", ToString(w.kind), w.count, w.first_time_s, w.message);
  }
}

void AppendFull(Buffer& out, const Result& r, UnitSystem u) {
  auto it = std::back_inserter(out);
  fmt::format_to(it, "\nevents:\n");
  if (r.events.empty()) {
    fmt::format_to(it, "  (none)\n");
  } else {
    fmt::format_to(it, "  {:>10}  {:<24} {:<40} {:>14}\n", "t [s]", "kind", "from -> to", "energy loss [J]");
    for (const Event& e : r.events) {
      fmt::format_to(it, "  {:>10.5f}  {:<24} {:<40} {:>14.6g}\n", e.t_s, ToString(e),
                     fmt::format("{} -> {}", e.from.Name(), e.to.Name()), e.energy_loss_j);
    }
  }
  const Peaks& p = r.peaks;
  fmt::format_to(it, "\npeaks:\n");
  fmt::format_to(it, "  {:<22} {:>+12.4f} deg ({:+.6g} rad) at t = {:.5f} s\n", "theta_max", p.theta_max_rad * kDegPerRad,
                 p.theta_max_rad, p.theta_max_time_s);
  fmt::format_to(it, "  {:<22} {:>+12.4f} deg ({:+.6g} rad) at t = {:.5f} s\n", "theta_min", p.theta_min_rad * kDegPerRad,
                 p.theta_min_rad, p.theta_min_time_s);
  fmt::format_to(it, "  {:<22} {:>+12.4f} {}\n", "delta_max", LengthIn(p.delta_max_m, u), LengthUnit(u));
  fmt::format_to(it, "  {:<22} {:>+12.4f} {}\n", "delta_min", LengthIn(p.delta_min_m, u), LengthUnit(u));
  fmt::format_to(it, "  {:<22} {:>12.4f}\n", "friction_required_max", p.friction_required_max);
}

}  // namespace

std::string Result::BriefReport(UnitSystem units) const {
  Buffer out;
  AppendBrief(out, *this, units);
  return fmt::to_string(out);
}

std::string Result::FullReport(UnitSystem units) const {
  Buffer out;
  AppendBrief(out, *this, units);
  AppendFull(out, *this, units);
  return fmt::to_string(out);
}

}  // namespace stepsynth
