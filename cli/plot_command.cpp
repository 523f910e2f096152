// `stepsynth plot RESULT.json --svg DIR`: static SVG figures for documents
// (theta.svg, delta.svg; frontier.svg for a sweep; convergence.svg for an
// optimisation), drawn by report/svg_plot.cpp with no dependency.
// `stepsynth plot SWEEP.json SWEEP.json ... --svg DIR`: one frontier.svg, a
// curve per sweep (problems/frontier_curves.hpp).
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
#include "problems/frontier_curves.hpp"
#include "problems/report_payloads.hpp"
#include "report/svg_plot.hpp"

namespace stepsynth::cli {

namespace {

struct PlotArgs {
  std::vector<std::string> input_paths;  ///< one result or payload; or several sweeps
  std::string svg_dir;
};

/// The figures of one file, or the one frontier figure of several sweeps;
/// `files` holds (path, contents).
std::vector<std::pair<std::string, std::string>> FiguresOf(const std::vector<std::pair<std::string, nlohmann::json>>& files) {
  if (files.size() == 1) return ResultFigures(problems::ReportPayloadOf(files[0].second, files[0].first));
  return ResultFigures(problems::FrontierCurvesPayload(files));
}

}  // namespace

Command AddPlotCommand(CLI::App& parent) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = parent.add_subcommand(
      "plot",
      "Write static SVG figures of a result (theta.svg, delta.svg) or report payload "
      "(frontier.svg for a sweep, convergence.svg for an optimisation) to DIR; of several sweeps, "
      "one frontier.svg with a curve per sweep.");
  sub->add_option("result", args->input_paths,
                  "Result or payload JSON file; or several sweep JSONs (optimise --sweep, merge) of one question, "
                  "drawn as one frontier, a curve per file labelled by its acceleration limit")
      ->required();
  sub->add_option("-o,--svg", args->svg_dir, "Directory for the SVG files (created)")
      ->required()
      ->type_name("DIR");
  return Command{sub, [args] {
                   if (args->svg_dir == "-") throw InputError("--svg names a directory; '-' (standard output) cannot hold several figures");
                   auto figure_name = [](std::string_view n) { return n.ends_with(".svg"); };
                   std::vector<NamedPath> inputs;
                   for (const std::string& path : args->input_paths) inputs.push_back({"the result file", path});
                   OutputPlan plan(inputs, {}, {{"--svg", args->svg_dir, figure_name}});
                   std::vector<std::pair<std::string, nlohmann::json>> files;
                   for (const std::string& path : args->input_paths)
                     files.emplace_back(path, ReadJsonFile(path));  // depth- and size-bounded
                   std::vector<std::pair<std::string, std::string>> figures;
                   const std::string named = args->input_paths.size() == 1 ? args->input_paths[0] + ": " : "";
                   try {
                     figures = FiguresOf(files);
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}{}", named, e.what()));
                   } catch (const nlohmann::json::exception& e) {
                     throw InputError(fmt::format("{}{}", named, e.what()));
                   }
                   for (auto& [name, svg] : figures) plan.AddToDirectory("--svg", name, std::move(svg));
                   plan.Commit();
                   return kExitOk;
                 },
                 "the result file's size (trajectory samples)"};
}

}  // namespace stepsynth::cli
