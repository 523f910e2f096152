// Outcome names and the human-readable reports of a Result.
#include "core/result.hpp"

#include <cmath>
#include <iterator>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

namespace stepsynth {

const char* ToString(Outcome o) {
  switch (o) {
    case Outcome::kClimbed: return "climbed";
    case Outcome::kFlippedBackward: return "flipped_backward";
    case Outcome::kFlippedForward: return "flipped_forward";
    case Outcome::kFrontBlocked: return "front_blocked";
    case Outcome::kRearBlocked: return "rear_blocked";
    case Outcome::kStalled: return "stalled";
    case Outcome::kFellBack: return "fell_back";
    case Outcome::kAirborne: return "airborne";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kSolverFailure: return "solver_failure";
  }
  return "unknown";
}

bool IsSuccess(Outcome o) { return o == Outcome::kClimbed; }

namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

using Buffer = fmt::memory_buffer;

/// "OK" for a margin >= 0, "VIOLATED" below, "n/a" when it is not a number.
std::string_view Flag(double margin) {
  if (std::isnan(margin)) return "n/a";
  return margin >= 0.0 ? "OK" : "VIOLATED";
}

void MarginLine(Buffer& out, std::string_view name, double value, double scale,
                std::string_view unit) {
  fmt::format_to(std::back_inserter(out), "  {:<16} {:>+10.3f} {:<3} {}\n", name, value * scale,
                 unit, Flag(value));
}

void AppendBrief(Buffer& out, const Result& r) {
  auto it = std::back_inserter(out);
  fmt::format_to(it, "outcome: {} ({})\n", ToString(r.outcome),
                 IsSuccess(r.outcome) ? "success" : "failure");
  if (!r.message.empty()) fmt::format_to(it, "message: {}\n", r.message);
  fmt::format_to(it, "end time: {:.4f} s, {} events, {} samples\n", r.end_time_s,
                 r.events.size(), r.trajectory.size());
  if (r.rest_time_s) fmt::format_to(it, "at rest on the top from: {:.4f} s\n", *r.rest_time_s);

  const Margins& m = r.margins;
  fmt::format_to(it, "margins (negative = violated):\n");
  MarginLine(out, "climb_margin", m.climb_margin_m, kMmPerM, "mm");
  MarginLine(out, "front_clearance", m.front_clearance_m, kMmPerM, "mm");
  MarginLine(out, "rear_clearance", m.rear_clearance_m, kMmPerM, "mm");
  MarginLine(out, "tip_margin", m.tip_margin_rad, kDegPerRad, "deg");
  MarginLine(out, "nose_margin", m.nose_margin_rad, kDegPerRad, "deg");
  MarginLine(out, "travel_margin", m.travel_margin_m, kMmPerM, "mm");
  MarginLine(out, "traction_margin", m.traction_margin, 1.0, "");

  const Peaks& p = r.peaks;
  fmt::format_to(it,
                 "peaks: theta {:+.2f} deg at {:.3f} s / {:+.2f} deg at {:.3f} s, "
                 "delta {:+.2f} .. {:+.2f} mm, friction required {:.3f}\n",
                 p.theta_max_rad * kDegPerRad, p.theta_max_time_s, p.theta_min_rad * kDegPerRad,
                 p.theta_min_time_s, p.delta_min_m * kMmPerM, p.delta_max_m * kMmPerM,
                 p.friction_required_max);

  const SolverStats& s = r.solver;
  fmt::format_to(it,
                 "solver: {} steps, {} rhs evals, {} root evals, {} restarts, "
                 "{} error-test failures, {} nonlinear failures\n",
                 s.steps, s.rhs_evals, s.root_evals, s.restarts, s.error_test_failures,
                 s.nonlinear_failures);
}

}  // namespace

std::string Result::BriefReport() const {
  Buffer out;
  AppendBrief(out, *this);
  return fmt::to_string(out);
}

std::string Result::FullReport() const {
  Buffer out;
  AppendBrief(out, *this);
  auto it = std::back_inserter(out);

  fmt::format_to(it, "\nevents:\n");
  if (events.empty()) {
    fmt::format_to(it, "  (none)\n");
  } else {
    fmt::format_to(it, "  {:>10}  {:<24} {:<40} {:>14}\n", "t [s]", "kind", "from -> to",
                   "energy loss [J]");
    for (const Event& e : events) {
      fmt::format_to(it, "  {:>10.5f}  {:<24} {:<40} {:>14.6g}\n", e.t_s, e.kind,
                     fmt::format("{} -> {}", e.from, e.to), e.energy_loss_j);
    }
  }

  const Peaks& p = peaks;
  fmt::format_to(it, "\npeaks:\n");
  fmt::format_to(it, "  {:<22} {:>+12.4f} deg ({:+.6g} rad) at t = {:.5f} s\n", "theta_max",
                 p.theta_max_rad * kDegPerRad, p.theta_max_rad, p.theta_max_time_s);
  fmt::format_to(it, "  {:<22} {:>+12.4f} deg ({:+.6g} rad) at t = {:.5f} s\n", "theta_min",
                 p.theta_min_rad * kDegPerRad, p.theta_min_rad, p.theta_min_time_s);
  fmt::format_to(it, "  {:<22} {:>+12.4f} mm\n", "delta_max", p.delta_max_m * kMmPerM);
  fmt::format_to(it, "  {:<22} {:>+12.4f} mm\n", "delta_min", p.delta_min_m * kMmPerM);
  fmt::format_to(it, "  {:<22} {:>12.4f}\n", "friction_required_max", p.friction_required_max);
  return fmt::to_string(out);
}

}  // namespace stepsynth
