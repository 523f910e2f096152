// `stepsynth report FILE.json -o FILE.html`: renders any JSON stepsynth writes
// (simulate, optimise, optimise --sweep, compare, robustness, merge,
// crosscheck; problems/report_payloads.hpp ReportPayloadOf) or a report
// payload made by a script (report/report_html.hpp) as a self-contained HTML
// page, the same page the command's own --report writes.
// `stepsynth report SWEEP.json SWEEP.json ... -o FILE.html`: several sweeps
// (or merged sweeps) of one question as one page, a frontier curve per file
// (problems/report_payloads.hpp ReportPayloadOfFiles).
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
#include "report/report_html.hpp"

namespace stepsynth::cli {

namespace {

struct ReportArgs {
  std::vector<std::string> input_paths;  ///< one JSON or payload; or several sweeps
  std::string output_path;
};

}  // namespace

Command AddReportCommand(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = parent.add_subcommand(
      "report",
      "Render any JSON stepsynth writes (simulate, optimise, sweep, compare, robustness, merge, "
      "crosscheck) or a report payload (report/report_html.hpp) as one self-contained HTML file; of several "
      "sweeps, one page whose frontier has a curve per sweep.");
  sub->add_option("payload", args->input_paths,
                  "A JSON file stepsynth wrote, or a report payload; or several sweep JSONs (optimise --sweep, merge) "
                  "of one question, drawn as one frontier, a curve per file labelled by its acceleration limit")
      ->required();
  sub->add_option("-o,--output", args->output_path, "The HTML file to write")
      ->required()
      ->type_name("FILE.html");
  return Command{sub, [args] {
                   std::vector<NamedPath> inputs;
                   for (const std::string& path : args->input_paths) inputs.push_back({"the payload", path});
                   OutputPlan plan(inputs, {{"-o/--output", args->output_path}});
                   std::vector<std::pair<std::string, nlohmann::json>> files;
                   for (const std::string& path : args->input_paths)
                     files.emplace_back(path, ReadJsonFile(path));  // depth- and size-bounded
                   // One file: its errors carry its name here; several: the
                   // payload's errors name the file (ReportPayloadOfFiles).
                   const std::string named = files.size() == 1 ? files[0].first + ": " : "";
                   std::string html;
                   try {
                     html = RenderReportHtml(problems::ReportPayloadOfFiles(files));
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}{}", named, e.what()));
                   } catch (const nlohmann::json::exception& e) {  // a key of the wrong type
                     throw InputError(fmt::format("{}{}", named, e.what()));
                   }
                   const std::size_t bytes = html.size();
                   plan.Set("-o/--output", std::move(html), fmt::format(" ({} bytes)", bytes));
                   plan.Commit();
                   return kExitOk;
                 },
                 "the payload's size (trajectory samples)"};
}

}  // namespace stepsynth::cli
