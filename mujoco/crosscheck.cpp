#include "mujoco/crosscheck.hpp"
#include "mujoco/mjcf_option_set.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/sim/result_io.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/phase_replay.hpp"
#include "io/unit_system.hpp"
#include "io/json_number.hpp"

namespace stepsynth::mujoco {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string Time(const std::optional<double>& t) { return t ? fmt::format("{:.3f} s", *t) : "-"; }
std::string Length(double m, UnitSystem u) { return std::isfinite(m) ? ShowLength(m, u, true) : "-"; }
std::string Deg(double rad) { return fmt::format("{:.2f} deg", rad * kDeg); }

nlohmann::json EventsJson(const ClimbEventTimes& e) {
  return {{"front_liftoff", FiniteOrNull(e.front_liftoff_s)},
          {"front_on_top", FiniteOrNull(e.front_on_top_s)},
          {"rear_liftoff", FiniteOrNull(e.rear_liftoff_s)},
          {"rear_on_top", FiniteOrNull(e.rear_on_top_s)}};
}

nlohmann::json VerdictJson(Outcome outcome, const std::string& message, double end_time, const ClimbEventTimes& e,
                           const Peaks& p, const Margins& m) {
  return {{"outcome", ToString(outcome)},
          {"message", message},
          {"end_time", FiniteOrNull(end_time)},
          {"events", EventsJson(e)},
          {"peaks", PeaksToJson(p)},
          {"margins", MarginsToJson(m)}};
}

}  // namespace

ClimbEventTimes RigidEventTimes(const Result& result) {
  ClimbEventTimes out;
  auto take = [](std::optional<double>& slot, double t) {
    if (!slot) slot = t;
  };
  for (const Event& e : result.events) {
    const std::string kind = ToString(e);  // the one read of Event::kind: its JSON name
    // A wheel also leaves the ground inside another wheel's impact (the front
    // landing on the top lifts the rear: REAR_PIVOT -> FRONT_PIVOT), and
    // reaches the top by rolling over the corner: read the phases too. (The
    // thesis model's events carry no phases; their kinds still count.)
    for (const Surface Phase::*wheel : {&Phase::rear, &Phase::front}) {
      const bool rear = wheel == &Phase::rear;
      const bool lifts = e.from.*wheel == Surface::kGround && e.to.*wheel == Surface::kNone;
      const bool onto_top = e.from.*wheel != Surface::kTop && e.to.*wheel == Surface::kTop;
      if (lifts || kind == (rear ? "rear_liftoff" : "front_liftoff"))
        take(rear ? out.rear_liftoff_s : out.front_liftoff_s, e.t_s);
      if (onto_top || kind == (rear ? "rear_landing_top" : "front_landing_top"))
        take(rear ? out.rear_on_top_s : out.front_on_top_s, e.t_s);
    }
  }
  return out;
}

Crosscheck RunCrosscheck(const Scenario& scenario, const MujocoRunOptions& options) {
  Crosscheck c;
  c.scenario = scenario;
  c.mujoco_options = options;
  if (scenario.drive_phases.empty()) {
    c.mujoco = RunMujoco(scenario, options);  // validates the scenario first
    c.rigid = Simulate(scenario);
  } else {
    // MuJoCo has no triggers: it drives the phases at the instants the rigid run switched them.
    c.rigid = Simulate(scenario);
    Scenario replayed = scenario;
    replayed.profile = ReplayedProfile(scenario.drive_phases, c.rigid.events);
    replayed.drive_phases.clear();
    c.mujoco = RunMujoco(replayed, options);
  }
  c.rigid_events = RigidEventTimes(c.rigid);
  return c;
}

std::string CrosscheckTable(const Crosscheck& c, UnitSystem units) {
  const Result& r = c.rigid;
  const MujocoRun& j = c.mujoco;
  const std::string ours = fmt::format("stepsynth ({})", ToString(c.scenario.simulation.model));
  std::string out = fmt::format("{:<24} {:<22} {:<22}\n", "", ours, "MuJoCo");
  auto row = [&](const char* name, const std::string& a, const std::string& b) {
    out += fmt::format("{:<24} {:<22} {:<22}\n", name, a, b);
  };
  row("outcome", ToString(r.outcome), ToString(j.outcome));
  row("end time", fmt::format("{:.3f} s", r.end_time_s), fmt::format("{:.3f} s", j.end_time_s));
  row("front lift-off", Time(c.rigid_events.front_liftoff_s), Time(j.events.front_liftoff_s));
  row("front on top", Time(c.rigid_events.front_on_top_s), Time(j.events.front_on_top_s));
  row("rear lift-off", Time(c.rigid_events.rear_liftoff_s), Time(j.events.rear_liftoff_s));
  row("rear on top", Time(c.rigid_events.rear_on_top_s), Time(j.events.rear_on_top_s));
  row("theta max", Deg(r.peaks.theta_max_rad), Deg(j.peaks.theta_max_rad));
  row("  at", fmt::format("{:.3f} s", r.peaks.theta_max_time_s), fmt::format("{:.3f} s", j.peaks.theta_max_time_s));
  row("theta min", Deg(r.peaks.theta_min_rad), Deg(j.peaks.theta_min_rad));
  row("  at", fmt::format("{:.3f} s", r.peaks.theta_min_time_s), fmt::format("{:.3f} s", j.peaks.theta_min_time_s));
  row("delta max", Length(r.peaks.delta_max_m, units), Length(j.peaks.delta_max_m, units));
  row("climb margin", Length(r.margins.climb_margin_m, units), Length(j.margins.climb_margin_m, units));
  row("front clearance", Length(r.margins.front_clearance_m, units), Length(j.margins.front_clearance_m, units));
  row("rear clearance", Length(r.margins.rear_clearance_m, units), Length(j.margins.rear_clearance_m, units));
  row("required friction", fmt::format("{:.3f}", r.peaks.friction_required_max),
      fmt::format("{:.3f}", j.peaks.friction_required_max));
  out += fmt::format("stepsynth: {}\nMuJoCo:    {}\n", r.message, j.message);
  out += fmt::format("MuJoCo run: {} steps, {:.2f} s wall, warnings: {}\n", j.steps, j.wall_time_s,
                     j.warning_summary.empty() ? "none" : j.warning_summary);
  out += c.SameOutcome() ? "verdict: same outcome\n" : "verdict: DIFFERENT outcomes (see docs/physics-crosscheck.md)\n";
  return out;
}

nlohmann::json CrosscheckToJson(const Crosscheck& c) {
  const Result& r = c.rigid;
  const MujocoRun& j = c.mujoco;
  nlohmann::json mujoco = VerdictJson(j.outcome, j.message, j.end_time_s, j.events, j.peaks, j.margins);
  mujoco["steps"] = j.steps;
  mujoco["wall_time"] = FiniteOrNull(j.wall_time_s);
  mujoco["warnings"] = j.warnings;
  mujoco["warning_summary"] = j.warning_summary;
  mujoco["drive_gain"] = FiniteOrNull(j.drive_gain);
  mujoco["options"] = MjcfOptionsToJson(c.mujoco_options.mjcf);
  mujoco["tyres"] = {
      {"rear", {{"diag_approx", FiniteOrNull(j.rear_contact.diag_approx)}, {"stiffness", FiniteOrNull(j.rear_contact.stiffness_npm)}, {"damping", FiniteOrNull(j.rear_contact.damping_nspm)}}},
      {"front", {{"diag_approx", FiniteOrNull(j.front_contact.diag_approx)}, {"stiffness", FiniteOrNull(j.front_contact.stiffness_npm)}, {"damping", FiniteOrNull(j.front_contact.damping_nspm)}}}};
  nlohmann::json trajectory = nlohmann::json::object();
  for (const char* key : {"t", "x", "z", "theta", "thetadot", "delta", "deltadot", "speed"}) trajectory[key] = nlohmann::json::array();
  for (const MujocoSample& s : j.trajectory) {
    const double values[] = {s.t_s, s.x_m, s.z_m, s.theta_rad, s.theta_dot_radps, s.delta_m, s.delta_dot_mps, s.speed_mps};
    int i = 0;
    for (const char* key : {"t", "x", "z", "theta", "thetadot", "delta", "deltadot", "speed"}) trajectory[key].push_back(FiniteOrNull(values[i++]));
  }
  mujoco["trajectory"] = std::move(trajectory);
  if (c.mujoco_options.contact_log) {
    // Column arrays, one entry per logged step (MujocoRunOptions::contact_log).
    static constexpr const char* kColumns[] = {
        "t", "x", "z", "theta", "xdot", "zdot", "thetadot", "deltadot", "rear_spin", "front_spin",
        "rear_step_fx", "rear_step_fz", "rear_floor_n", "rear_step_penetration",
        "front_step_fx", "front_step_fz", "front_floor_n", "front_step_penetration"};
    nlohmann::json log = nlohmann::json::object();
    for (const char* key : kColumns) log[key] = nlohmann::json::array();
    for (const ContactLogSample& s : j.contact_log) {
      const double values[] = {s.t_s, s.x_m, s.z_m, s.theta_rad, s.x_dot_mps, s.z_dot_mps, s.theta_dot_radps,
                               s.delta_dot_mps, s.rear_spin_radps, s.front_spin_radps, s.rear_step_fx_n,
                               s.rear_step_fz_n, s.rear_floor_n, s.rear_step_penetration_m, s.front_step_fx_n,
                               s.front_step_fz_n, s.front_floor_n, s.front_step_penetration_m};
      int i = 0;
      for (const char* key : kColumns) log[key].push_back(FiniteOrNull(values[i++]));
    }
    mujoco["contact_log"] = std::move(log);
  }
  return {{"kind", "crosscheck"},
          {"scenario_name", c.scenario.name},
          {"same_outcome", c.SameOutcome()},
          {"stepsynth_model", ToString(c.scenario.simulation.model)},
          {"rigid", VerdictJson(r.outcome, r.message, r.end_time_s, c.rigid_events, r.peaks, r.margins)},
          {"mujoco", std::move(mujoco)},
          {"scenario", ScenarioToJson(c.scenario)}};
}

}  // namespace stepsynth::mujoco
