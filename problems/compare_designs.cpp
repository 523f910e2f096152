#include "problems/questions.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <span>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <toml++/toml.h>

#include "core/scenario/scenario_toml.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "io/toml_reader.hpp"
#include "io/unit_system.hpp"
#include "io/units.hpp"
#include "problems/compare_robustness.hpp"
#include "problems/method_designs.hpp"
#include "problems/phase_parameters.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::problems {

namespace {

/// One [[design]] table of a designs file, loaded (not yet simulated).
ComparedDesign ReadDesign(const Locator& loc, const toml::node& node, int index, const std::filesystem::path& dir,
                          std::optional<double> step_height, const SecondOpinionEngine& engine,
                          const std::function<void(const std::string&)>& note) {
  const std::string where = fmt::format("design[{}]", index);
  const toml::table* t = node.as_table();
  if (!t) loc.Fail(&node, where + ": expected a table");
  const Section sec(loc, t, where, {"name", "scenario", "hand_tuned", "accel_limit", "thesis_procedure", "synthesis"});
  ComparedDesign d;
  const auto scen = sec.String("scenario");
  const auto hand = sec.String("hand_tuned");
  const auto procedure = sec.String("thesis_procedure");
  const auto synthesis = sec.String("synthesis");
  if (scen.has_value() + hand.has_value() + procedure.has_value() + synthesis.has_value() != 1)
    loc.Fail(t, where + ": give exactly one of scenario, hand_tuned, thesis_procedure or synthesis (a file)");
  if (procedure || synthesis) {
    // A design found by a method on a problem file, on the problem's own step:
    // common.step_height does not apply.
    const std::string method = procedure ? "thesis_procedure" : "synthesis";
    const std::string problem = procedure ? *procedure : *synthesis;
    note(fmt::format("{}: {} on {} ...", where, method, problem));
    const MethodDesign m = DesignByMethod(method, dir / problem, engine);
    note(fmt::format("{}: {} on {}: {} simulations, {}", where, method, problem, m.simulations,
                     m.met ? "met the requirements" : "did NOT meet the requirements"));
    d.scenario = m.scenario;
    d.source = m.source;
    d.simulations = m.simulations;
    d.method_verified = m.met;
    d.mujoco = m.mujoco;
    d.name = sec.String("name").value_or(d.scenario.name);
    return d;
  }
  if (scen) {
    d.scenario = LoadScenarioToml(dir / *scen);
    d.source = *scen;
  } else {
    const double accel = sec.Quantity("accel_limit", Dimension::kAcceleration, 0.5 * kStandardGravity);
    if (!(accel > 0.0 && accel <= 100.0 * kStandardGravity))
      loc.Fail(sec.Find("accel_limit"), fmt::format("{}.accel_limit = {:.6g} m/s^2: must be in (0, 980.665] m/s^2", where, accel));
    d.scenario = HandTuned(LoadScenarioToml(dir / *hand), accel);
    d.source = "hand-tuned from " + *hand;
  }
  d.name = sec.String("name").value_or(d.scenario.name);
  if (step_height) d.scenario.step.height_m = *step_height;
  FieldError error;
  if (!IsValid(d.scenario, &error)) loc.Fail(t, fmt::format("{} ({}): {}", where, d.source, error.message));
  return d;
}

}  // namespace

std::vector<ComparedDesign> LoadAndCompare(const std::string& designs_path, const SecondOpinionEngine& engine,
                                           const std::function<void(const std::string&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto note = [&](const std::string& line) {
    if (!progress) return;
    progress(fmt::format("compare: {} [{:.1f} s]\n", line,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
  };
  const toml::table root = ParseTomlText(ReadInputFile(designs_path, "designs file"), designs_path);
  const Locator loc(designs_path);
  const Section top(loc, &root, "", {"common", "design"});
  const Section common(loc, top.SubTable("common"), "common",
                       {"step_height", "robustness_samples", "robustness_seed", "uncertainty", "gap_sweep", "mujoco_samples"});
  const std::optional<double> step_height = common.OptionalQuantity("step_height", Dimension::kLength);
  const std::filesystem::path dir = std::filesystem::path(designs_path).parent_path();
  CompareRobustnessSpec robustness;
  robustness.samples = common.Integer("robustness_samples", 0, 0, 10000000);
  robustness.seed = static_cast<std::uint64_t>(common.Integer("robustness_seed", 2, 0, 1LL << 62));
  robustness.engine_samples = common.Integer("mujoco_samples", robustness.engine_samples, 0, 100000);
  if (const auto file = common.String("uncertainty")) {
    const std::optional<robust::UncertaintyModel> model = robust::LoadUncertaintyToml(dir / *file);
    if (!model) loc.Fail(common.Find("uncertainty"), "common.uncertainty = \"" + *file + "\": that file has no [uncertainty] table");
    robustness.uncertainty = *model;
  }
  const GapSweepSpec gap_sweep = ReadGapSweep(common);
  const toml::node* designs_node = top.Find("design");
  const toml::array* designs = designs_node ? designs_node->as_array() : nullptr;
  if (!designs || designs->empty()) loc.Fail(designs_node, "design: at least one [[design]] table is needed");
  std::vector<ComparedDesign> out;
  int index = 0;
  for (const toml::node& node : *designs) out.push_back(ReadDesign(loc, node, ++index, dir, step_height, engine, note));
  for (ComparedDesign& d : out) {
    d.result = Simulate(d.scenario);
    // MuJoCo's opinion of every rigid climb (a method design may bring its own).
    if (engine && d.result.Climbed() && !d.mujoco) d.mujoco = AskSecondOpinion({.required = true, .engine = engine}, d.scenario);
    note(fmt::format("{}: {}{}", d.name, ToString(d.result.outcome),
                     d.mujoco ? fmt::format(", MuJoCo {}", ToString(d.mujoco->outcome)) : std::string()));
  }
  robust::OutcomeEngine outcome_engine;
  if (engine) outcome_engine = [&engine](const Scenario& s) { return engine(s).outcome; };
  for (ComparedDesign& d : out) {
    if (robustness.enabled()) note(fmt::format("{}: P(climbed) on {} samples ...", d.name, robustness.samples));
    AddRobustness(std::span(&d, 1), robustness, outcome_engine, "MuJoCo");
    if (d.robust) note(fmt::format("{}: P(climbed) {}", d.name, ProbabilityText(*d.robust)));
    if (gap_sweep.enabled()) note(fmt::format("{}: outcome at each start gap ...", d.name));
    AddGapSweeps(std::span(&d, 1), gap_sweep);
    if (d.gap_sweep) note(fmt::format("{}: climbs at {} of {} start gaps", d.name, d.gap_sweep->climbed, d.gap_sweep->gaps_m.size()));
  }
  return out;
}

std::string CompareTable(const std::vector<ComparedDesign>& designs, UnitSystem units) {
  const std::string length = fmt::format("[{}]", LengthUnit(units));
  const bool inches = units == UnitSystem::kImperial;  // margins: 0.01 mm or 0.001 in
  std::string out = fmt::format("{:34s} {:>16s} {:>16s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>6s}\n", "design",
                                "outcome", "MuJoCo", fmt::format("b_y{}", length), fmt::format("m[{}]", MassUnit(units)), "k[N/m]",
                                "|a|max", "climb", "tip", "nose", "travel", "traction", "sims");
  out += fmt::format("{:34s} {:>16s} {:>16s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>7s} {:>7s} {:>8s} {:>8s} {:>6s}\n", "", "", "", "", "", "",
                     "[m/s^2]", length, "[deg]", "[deg]", length, "", "");
  for (const ComparedDesign& d : designs) {
    const Margins& m = d.result.margins;
    out += fmt::format("{:34.34s} {:>16s} {:>16s} {:8.{}f} {:7.2f} {:7.1f} {:8.2f} {:8.{}f} {:7.1f} {:7.1f} {:8.{}f} {:8.2f} {:>6s}\n",
                       d.name, ToString(d.result.outcome), d.mujoco ? ToString(d.mujoco->outcome) : "-",
                       LengthIn(d.scenario.slider.height_m, units), inches ? 2 : 1,
                       MassIn(d.scenario.slider.mass_kg, units), d.scenario.slider.stiffness_npm,
                       PeakDriveAccel(d.scenario), LengthIn(m.climb_margin_m, units), inches ? 3 : 2, m.tip_margin_rad * 180 / M_PI,
                       m.nose_margin_rad * 180 / M_PI, LengthIn(m.travel_margin_m, units), inches ? 2 : 1, m.traction_margin,
                       d.simulations > 0 ? std::to_string(d.simulations) : "-");
  }
  bool any_robust = false;
  for (const ComparedDesign& d : designs) any_robust = any_robust || d.robust.has_value();
  if (!any_robust) return out + GapSweepTable(designs);
  out += "\nprobability of climbing under scatter (the same samples for every design; 95 % Wilson interval):\n";
  for (const ComparedDesign& d : designs)
    if (d.robust)
      out += fmt::format("{:34.34s} b_y {}  P(climbed) rigid {}  ({} of {}){}\n", d.name,
                         ShowLength(d.scenario.slider.height_m, units), ProbabilityText(*d.robust), d.robust->climbed, d.robust->samples,
                         d.robust_engine ? fmt::format("  MuJoCo {:.3f} [{:.3f}, {:.3f}] ({} of the first {})",
                                                       d.robust_engine->engine_probability(),
                                                       d.robust_engine->engine_wilson95().first,
                                                       d.robust_engine->engine_wilson95().second,
                                                       d.robust_engine->engine_climbed(), d.robust_engine->samples)
                                         : std::string());
  return out + GapSweepTable(designs);
}

nlohmann::json RobustToJson(const std::optional<robust::RobustMargin>& m) {
  if (!m) return nullptr;
  return {{"probability", m->probability}, {"wilson95", {m->wilson95.first, m->wilson95.second}},
          {"samples", m->samples}, {"climbed", m->climbed}, {"invalid", m->invalid}};
}

nlohmann::json CompareToJson(const std::vector<ComparedDesign>& designs) {
  nlohmann::json arr = nlohmann::json::array();
  for (const ComparedDesign& d : designs) {
    arr.push_back({{"name", d.name},
                   {"source", d.source},
                   {"slider_height", d.scenario.slider.height_m},
                   {"slider_mass", d.scenario.slider.mass_kg},
                   {"stiffness", d.scenario.slider.stiffness_npm},
                   {"peak_accel", PeakDriveAccel(d.scenario)},
                   {"simulations", d.simulations},
                   {"robust", RobustToJson(d.robust)},
                   {"success_probability",
                    {{"rigid", d.robust ? nlohmann::json{{"p", d.robust->probability},
                                                         {"low", d.robust->wilson95.first},
                                                         {"high", d.robust->wilson95.second},
                                                         {"samples", d.robust->samples},
                                                         {"climbed", d.robust->climbed}}
                                        : nlohmann::json(nullptr)},
                     {"mujoco", d.robust_engine ? nlohmann::json{{"p", d.robust_engine->engine_probability()},
                                                                 {"low", d.robust_engine->engine_wilson95().first},
                                                                 {"high", d.robust_engine->engine_wilson95().second},
                                                                 {"samples", d.robust_engine->samples},
                                                                 {"climbed", d.robust_engine->engine_climbed()}}
                                                : nlohmann::json(nullptr)}}},
                   {"gap_sweep", d.gap_sweep ? GapSweepToJson(*d.gap_sweep) : nlohmann::json(nullptr)},
                   {"mujoco_check", SecondOpinionToJson(d.mujoco)},
                   {"method_verified", d.method_verified ? nlohmann::json(*d.method_verified) : nlohmann::json(nullptr)},
                   {"result", ResultToJson(d.result, d.scenario)}});
  }
  return {{"kind", "compare"}, {"designs", arr}};
}

}  // namespace stepsynth::problems
