// What `stepsynth robustness` and `stepsynth merge` both write from a summary
// (robust/summary.hpp): the JSON, the HTML report and the worst samples'
// scenarios (cli/robustness_command.cpp), through one OutputPlan.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/output_plan.hpp"
#include "cli/units_option.hpp"
#include "io/units.hpp"

namespace stepsynth::cli {

struct RobustnessOutputs {
  std::string json_path;    ///< empty: none
  std::string report_path;  ///< empty: none
  std::string worst_dir;    ///< empty: none; else worst_<rank>_sample_<index>_<outcome>.toml in it
  UnitsFlag units;          ///< --units si|imperial for the printed summary
};

/// True for a name the worst-sample files may have: worst_*_sample_*_*.toml.
bool IsWorstSampleName(std::string_view name);

/// The plan of these outputs against the command's `inputs`, checked now
/// (before any work): throws InputError naming the option.
OutputPlan PlanRobustnessOutputs(const std::vector<NamedPath>& inputs, const RobustnessOutputs& outputs);

/// Prints the summary to stdout (or stderr when an output is "-") in `units`
/// and writes the outputs of `plan`; every output is rendered before any is
/// written. `extra_text` is printed after the summary (the MuJoCo check of
/// `robustness --mujoco`).
void WriteRobustnessOutputs(const nlohmann::json& summary, const RobustnessOutputs& outputs, OutputPlan& plan,
                            UnitSystem units, const std::string& extra_text = "");

}  // namespace stepsynth::cli
