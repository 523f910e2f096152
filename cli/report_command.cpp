// `stepsynth report FILE.json -o FILE.html`: renders any JSON stepsynth writes
// (simulate, optimise, optimise --sweep, compare, robustness, merge,
// crosscheck; problems/report_payloads.hpp ReportPayloadOf) or a report
// payload made by a script (report/report_html.hpp) as a self-contained HTML
// page, the same page the command's own --report writes.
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
  std::string input_path;
  std::string output_path;
};

}  // namespace

Command AddReportCommand(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = parent.add_subcommand(
      "report",
      "Render any JSON stepsynth writes (simulate, optimise, sweep, compare, robustness, merge, "
      "crosscheck) or a report payload (report/report_html.hpp) as one self-contained HTML file.");
  sub->add_option("payload", args->input_path, "A JSON file stepsynth wrote, or a report payload")->required();
  sub->add_option("-o,--output", args->output_path, "The HTML file to write")
      ->required()
      ->type_name("FILE.html");
  return Command{sub, [args] {
                   OutputPlan plan({{"the payload", args->input_path}}, {{"-o/--output", args->output_path}});
                   const nlohmann::json payload = ReadJsonFile(args->input_path);  // depth- and size-bounded
                   std::string html;
                   try {
                     html = RenderReportHtml(problems::ReportPayloadOf(payload, args->input_path));
                   } catch (const std::invalid_argument& e) {
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   } catch (const nlohmann::json::exception& e) {  // a key of the wrong type
                     throw InputError(fmt::format("{}: {}", args->input_path, e.what()));
                   }
                   const std::size_t bytes = html.size();
                   plan.Set("-o/--output", std::move(html), fmt::format(" ({} bytes)", bytes));
                   plan.Commit();
                   return kExitOk;
                 },
                 "the payload's size (trajectory samples)"};
}

}  // namespace stepsynth::cli
