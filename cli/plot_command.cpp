// `stepsynth plot RESULT.json --svg DIR`: static SVG figures for documents
// (theta.svg, delta.svg; frontier.svg for a sweep; convergence.svg for an
// optimisation), drawn by report/svg_plot.cpp with no dependency.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/output_plan.hpp"
#include "io/atomic_file.hpp"
#include "io/json_input.hpp"
#include "problems/report_payloads.hpp"
#include "report/svg_plot.hpp"

namespace stepsynth::cli {

namespace {

struct PlotArgs {
  std::string input_path;
  std::string svg_dir;
};

}  // namespace

Command AddPlotCommand(CLI::App& parent) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = parent.add_subcommand(
      "plot",
      "Write static SVG figures of a result (theta.svg, delta.svg) or report payload "
      "(frontier.svg for a sweep, convergence.svg for an optimisation) to DIR.");
  sub->add_option("result", args->input_path, "Result or payload JSON file")->required();
  sub->add_option("--svg", args->svg_dir, "Directory for the SVG files (created)")
      ->required()
      ->type_name("DIR");
  return Command{sub, [args] {
                   if (args->svg_dir == "-") throw InputError("--svg names a directory; '-' (standard output) cannot hold several figures");
                   auto figure_name = [](std::string_view n) { return n.ends_with(".svg"); };
                   OutputPlan plan({{"the result file", args->input_path}}, {}, {{"--svg", args->svg_dir, figure_name}});
                   const nlohmann::json payload = ReadJsonFile(args->input_path);  // depth- and size-bounded
                   std::vector<std::pair<std::string, std::string>> figures;
                   try {
                     figures = ResultFigures(problems::ReportPayloadOf(payload, args->input_path));
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   } catch (const nlohmann::json::exception& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   }
                   for (auto& [name, svg] : figures) plan.AddToDirectory("--svg", name, std::move(svg));
                   plan.Commit();
                   return kExitOk;
                 },
                 "the result file's size (trajectory samples)"};
}

}  // namespace stepsynth::cli
