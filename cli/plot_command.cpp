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
#include "cli/output_paths.hpp"
#include "io/atomic_file.hpp"
#include "io/json_input.hpp"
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
                   const nlohmann::json payload = ReadJsonFile(args->input_path);  // depth- and size-bounded
                   std::vector<std::pair<std::string, std::string>> figures;
                   try {
                     figures = ResultFigures(payload);
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   } catch (const nlohmann::json::exception& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   }
                   const std::filesystem::path dir(args->svg_dir);
                   std::vector<NamedPath> outputs;
                   for (const auto& figure : figures) outputs.push_back({"--svg", (dir / figure.first).string()});
                   CheckOutputPaths({{"the result file", args->input_path}}, outputs);
                   std::filesystem::create_directories(dir);
                   for (const auto& [name, svg] : figures) {
                     WriteFileAtomically(dir / name, svg);
                     std::cout << "wrote " << (dir / name).string() << '\n';
                   }
                   return kExitOk;
                 }};
}

}  // namespace stepsynth::cli
