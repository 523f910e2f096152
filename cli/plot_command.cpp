// `stepsynth plot RESULT.json --svg DIR`: static SVG figures for documents
// (theta.svg, delta.svg; frontier.svg for a sweep; convergence.svg for an
// optimisation), drawn by report/svg_plot.cpp with no dependency.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "core/atomic_file.hpp"
#include "report/svg_plot.hpp"

namespace stepsynth::cli {

nlohmann::json ReadJsonFile(const std::string& path);  // cli/report_command.cpp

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
                   const nlohmann::json payload = ReadJsonFile(args->input_path);
                   std::vector<std::pair<std::string, std::string>> figures;
                   try {
                     figures = ResultFigures(payload);
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   } catch (const nlohmann::json::exception& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   }
                   const std::filesystem::path dir(args->svg_dir);
                   std::filesystem::create_directories(dir);
                   for (const auto& [name, svg] : figures) {
                     WriteFileAtomically(dir / name, svg);
                     std::cout << "wrote " << (dir / name).string() << '\n';
                   }
                   return kExitOk;
                 }};
}

}  // namespace stepsynth::cli
