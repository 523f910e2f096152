// `stepsynth report PAYLOAD.json -o FILE.html`: renders a result file or any
// report payload (report/report_html.hpp) as a self-contained HTML page. The
// commands write their own reports with --report; this one serves payloads
// made by scripts (and the browser test's hand-made compare/sweep/optimise pages).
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
      "Render a result JSON file or a report payload (kind simulate, compare, sweep or "
      "optimise; see report/report_html.hpp) as one self-contained HTML file.");
  sub->add_option("payload", args->input_path, "Result or payload JSON file")->required();
  sub->add_option("-o,--output", args->output_path, "The HTML file to write")
      ->required()
      ->type_name("FILE.html");
  return Command{sub, [args] {
                   OutputPlan plan({{"the payload", args->input_path}}, {{"-o/--output", args->output_path}});
                   const nlohmann::json payload = ReadJsonFile(args->input_path);  // depth- and size-bounded
                   std::string html;
                   try {
                     html = RenderReportHtml(payload);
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
