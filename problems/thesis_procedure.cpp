#include "problems/thesis_procedure.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "io/unit_system.hpp"
#include "optimize/stop.hpp"
#include "problems/progress.hpp"
#include "problems/questions.hpp"

namespace stepsynth::problems {
namespace {

struct Change {
  const char* key;
  std::function<double(double)> apply;
};

enum class Verdict { kNoLiftOff, kNoPopUp, kRearShort, kFlipsForward };

Verdict Diagnose(const Result& r, const Scenario& sc) {
  const ClimbStage stage = MeasureClimbProgress(r, sc).stage;
  if (r.outcome == Outcome::kFlippedForward || stage >= ClimbStage::kRearOnTop) return Verdict::kFlipsForward;
  if (r.outcome == Outcome::kFlippedBackward) return Verdict::kNoPopUp;
  if (stage >= ClimbStage::kRearUnloads) return Verdict::kRearShort;
  if (stage == ClimbStage::kFrontOnTop) return Verdict::kNoPopUp;
  return Verdict::kNoLiftOff;
}

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kNoLiftOff: return "no lift-off (the front does not get onto the step)";
    case Verdict::kNoPopUp: return "lift-off but no pop-up";
    case Verdict::kRearShort: return "rear up but not onto the step";
    case Verdict::kFlipsForward: return "climbs but flips forward";
  }
  return "?";
}

std::vector<Change> Rules(Verdict v, const ThesisProcedureOptions& o) {
  switch (v) {
    case Verdict::kNoLiftOff:
      return {{"slider.stiffness", [&o](double k) { return k * o.stiffness_factor; }},
              {"slider.height", [&o](double h) { return h + o.height_step_m; }},
              {"slider.mass", [&o](double m) { return m * o.mass_factor; }}};
    case Verdict::kNoPopUp:
      return {{"slider.height", [&o](double h) { return h - o.height_step_m; }},
              {"slider.rest", [&o](double b) { return b + o.rest_step_m; }},
              {"slider.mass", [&o](double m) { return m / o.mass_factor; }}};
    case Verdict::kRearShort:
      return {{"profile.start_speed", [&o](double v) { return v + o.speed_step_mps; }}};
    case Verdict::kFlipsForward:
      return {{"profile.brake_time", [&o](double t) { return t * o.brake_factor; }},
              {"profile.after", [&o](double a) { return a + o.after_step_mps2; }}};
  }
  return {};
}

int FreeIndex(const DesignSpace& space, const std::string& key) {
  for (std::size_t j = 0; j < space.free().size(); ++j)
    if (space.free()[j].key == key) return static_cast<int>(j);
  return -1;
}

/// The thesis's starting rules on the free slider parameters, clamped into their bounds.
std::vector<double> StartingPoint(const ProblemSpec& spec, const DesignSpace& space) {
  std::vector<double> x = space.InitialPoint();
  const Scenario hand = HandTuned(space.Apply(x), spec.requirements.accel_limit_mps2);
  const std::pair<const char*, double> values[] = {{"slider.mass", hand.slider.mass_kg},
                                                   {"slider.stiffness", hand.slider.stiffness_npm},
                                                   {"slider.rest", hand.slider.rest_m},
                                                   {"slider.height", hand.slider.height_m}};
  for (const auto& [key, value] : values) {
    const int j = FreeIndex(space, key);
    if (j >= 0) x[j] = std::clamp(value, space.free()[j].lower, space.free()[j].upper);
  }
  return x;
}

}  // namespace

ThesisProcedureResult RunThesisProcedure(const ProblemSpec& spec, const ThesisProcedureOptions& o) {
  ThesisProcedureResult out;
  const DesignSpace space = spec.Space();
  std::vector<double> x = StartingPoint(spec, space);
  int turn[4] = {0, 0, 0, 0};  // the next rule of each verdict
  while (out.simulations < o.max_simulations && !optimize::StopRequested()) {
    out.design = space.Apply(x);
    out.design.name = spec.name + " (thesis procedure)";
    out.result = Simulate(out.design);
    ++out.simulations;
    ThesisProcedureStep step{out.simulations, "", "", out.result.outcome, ClimbProgress(out.result, out.design)};
    Result verification;
    std::string why;
    if (out.result.Climbed() && Verify(out.design, spec.requirements, &verification, &why)) {
      out.met = true;
      step.verdict = "climbs with every requirement met";
      out.steps.push_back(step);
      break;
    }
    const Verdict v = out.result.Climbed() ? Verdict::kFlipsForward : Diagnose(out.result, out.design);
    step.verdict = out.result.Climbed() ? "climbs, but a requirement is not met (" + why + ")" : ToString(v);
    const std::vector<Change> rules = Rules(v, o);
    for (std::size_t tries = 0; tries < rules.size() && step.change.empty(); ++tries) {
      const Change& c = rules[static_cast<std::size_t>(turn[static_cast<int>(v)]++) % rules.size()];
      const int j = FreeIndex(space, c.key);
      if (j < 0) continue;
      const DesignParameter& p = space.free()[static_cast<std::size_t>(j)];
      const double next = std::clamp(c.apply(x[j]), p.lower, p.upper);
      if (next == x[j]) continue;
      step.change = fmt::format("{} {:.4g} -> {:.4g}", c.key, x[j], next);
      x[j] = next;
    }
    out.steps.push_back(step);
    if (step.change.empty()) break;  // every rule for this verdict is at a bound or fixed
  }
  return out;
}

std::string ThesisProcedureResult::Report(UnitSystem units) const {
  std::string s = fmt::format("thesis procedure: {} after {} simulations; slider height {}\n",
                              met ? "climbs with every requirement met" : "no climb meeting the requirements",
                              simulations, ShowLength(design.slider.height_m, units));
  for (const ThesisProcedureStep& st : steps)
    s += fmt::format("  {:3d} {:16s} progress {:5.2f}  {}{}\n", st.simulation, stepsynth::ToString(st.outcome),
                     st.progress, st.verdict, st.change.empty() ? "" : ": " + st.change);
  return s;
}

}  // namespace stepsynth::problems
