#include "core/sensitivity/difference_check.hpp"

#include <algorithm>
#include <cmath>

#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {

double DifferenceCheck::RelativeError() const {
  if (!difference || !(std::abs(*difference) >= 100 * kAbsoluteFloor)) return std::nan("");
  return std::abs(gradient - *difference) / std::abs(*difference);
}

bool DifferenceCheck::Agrees(double rel_tol, double abs_tol) const {
  return difference && std::abs(gradient - *difference) <= rel_tol * std::abs(*difference) + abs_tol + 10 * spread;
}

std::optional<double> OutputValue(const Result& r, const std::string& n) {
  const Margins& m = r.margins;
  if (n == "climb_margin") return m.climb_margin_m;
  if (n == "front_clearance") return m.front_clearance_m;
  if (n == "rear_clearance") return m.rear_clearance_m;
  if (n == "tip_margin") return m.tip_margin_rad;
  if (n == "nose_margin") return m.nose_margin_rad;
  if (n == "travel_margin") return m.travel_margin_m;
  if (n == "traction_margin") return m.traction_margin;
  if (n == "end_time") return r.end_time_s;
  if (n.rfind("event.", 0) == 0) {
    const std::size_t i = std::stoul(n.substr(6));
    return i < r.events.size() ? std::optional<double>(r.events[i].t_s) : std::nullopt;
  }
  if (n.rfind("end.", 0) == 0 && !r.trajectory.empty()) {
    const Sample& s = r.trajectory.back();
    const std::string c = n.substr(4);
    if (c == "x") return s.x_m;
    if (c == "z") return s.z_m;
    if (c == "theta") return s.theta_rad;
    if (c == "delta") return s.delta_m;
    if (c == "x_dot") return s.speed_mps;
    if (c == "theta_dot") return s.theta_dot_radps;
    if (c == "delta_dot") return s.delta_dot_mps;
    if (c == "drive_work") return s.drive_work_j;
  }
  return std::nullopt;
}

namespace {
bool SameSequence(const Result& a, const Result& b) {
  if (a.events.size() != b.events.size() || a.outcome != b.outcome) return false;
  for (std::size_t i = 0; i < a.events.size(); ++i)
    if (!(a.events[i].kind == b.events[i].kind && a.events[i].side == b.events[i].side)) return false;
  return true;
}
}  // namespace

std::vector<DifferenceCheck> CheckAgainstDifferences(const Scenario& sc,
                                                     const std::vector<SensitivityParameter>& parameters,
                                                     const SensitivityResult& r, double rel_step) {
  std::vector<const OutputSensitivity*> outs;
  // A run ended by the at-rest test ends at a step, not an event: its end
  // state moves with the end time's jumps, and the replay gives it at a fixed time.
  const bool end_at_event = !r.end_state.empty() && r.end_state.front().known;
  for (const auto* list : {&r.margins, &r.events, &r.end_state})
    for (const OutputSensitivity& o : *list)
      if (o.known && std::isfinite(o.value) && OutputValue(r.run, o.name) &&
          (end_at_event || o.name.rfind("end.", 0) != 0))
        outs.push_back(&o);
  std::vector<DifferenceCheck> checks;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const SensitivityParameter& p = parameters[k];
    std::optional<std::vector<double>> d[2];
    for (int j = 0; j < 2; ++j) {
      const double h = rel_step * p.scale / (j == 0 ? 1.0 : 2.0);
      Scenario plus = sc, minus = sc;
      p.set(plus, p.value + h), p.set(minus, p.value - h);
      if (p.value - h < p.lower) break;  // central differences would leave the key's domain
      const Result rp = Simulate(plus), rm = Simulate(minus);
      if (!SameSequence(rp, r.run) || !SameSequence(rm, r.run)) break;
      std::vector<double> diff;
      for (const OutputSensitivity* o : outs) diff.push_back((*OutputValue(rp, o->name) - *OutputValue(rm, o->name)) / (2 * h));
      d[j] = diff;
    }
    for (std::size_t i = 0; i < outs.size(); ++i) {
      DifferenceCheck c;
      c.output = outs[i]->name, c.key = p.key, c.gradient = outs[i]->gradient[k];
      if (d[0] && d[1]) {
        c.difference = (*d[1])[i];
        c.spread = std::abs((*d[0])[i] - (*d[1])[i]);
        c.stable = std::isfinite(c.gradient) && c.spread <= std::max(1e-3 * std::abs(*c.difference), kAbsoluteFloor);
      }
      checks.push_back(c);
    }
  }
  return checks;
}

}  // namespace stepsynth
