// `stepsynth draw SCENARIO.toml -o FILE.svg`: a dimensioned drawing of the
// design (report/design_drawing.hpp) in the scenario's unit system or the
// one --units names, written atomically.
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/output_plan.hpp"
#include "cli/scenario_input.hpp"
#include "cli/units_option.hpp"
#include "commands/output_units.hpp"
#include "core/scenario/scenario_json.hpp"
#include "report/design_drawing.hpp"

namespace stepsynth::cli {

namespace {

struct DrawArgs {
  std::string scenario_path;
  std::string output_path;
  UnitsFlag units;
};

int RunDraw(const DrawArgs& a) {
  OutputPlan plan({{"the scenario file", a.scenario_path}}, {{"-o/--output", a.output_path}});
  const Scenario scenario = LoadScenarioInput(a.scenario_path);
  const UnitSystem units = commands::OutputUnits(a.units.Given(), {a.scenario_path});
  plan.Set("-o/--output", DesignDrawingSvg(ScenarioToJson(scenario), units),
           fmt::format(" (dimensions in {})", units == UnitSystem::kImperial ? "inches" : "mm"));
  plan.Commit();
  return kExitOk;
}

}  // namespace

Command AddDrawCommand(CLI::App& parent) {
  auto args = std::make_shared<DrawArgs>();
  CLI::App* sub = parent.add_subcommand(
      "draw",
      "Write a dimensioned SVG drawing of a scenario's design: wheelbase, wheel radius, COG, slider rest and "
      "height, rail, step height and gap.");
  sub->add_option("scenario", args->scenario_path, "Scenario file (TOML)")->required();
  sub->add_option("-o,--output", args->output_path, "SVG file to write")->required()->type_name("FILE.svg");
  AddUnitsOption(sub, args->units);
  return {sub, [args] { return RunDraw(*args); }, "the scenario"};
}

}  // namespace stepsynth::cli
