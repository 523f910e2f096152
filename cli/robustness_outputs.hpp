// What `stepsynth robustness` and `stepsynth merge` both write from a summary
// (robust/summary.hpp): the JSON, the HTML report and the worst samples'
// scenarios (cli/robustness_command.cpp).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace stepsynth::cli {

struct RobustnessOutputs {
  std::string json_path;    ///< empty: none
  std::string report_path;  ///< empty: none
  std::string worst_dir;    ///< empty: none; else worst_<rank>_sample_<index>_<outcome>.toml in it
};

/// Prints the summary to stdout and writes the outputs (atomically, creating
/// directories); every output is rendered before any is written. `extra_text`
/// is printed after the summary (the MuJoCo check of `robustness --mujoco`).
void WriteRobustnessOutputs(const nlohmann::json& summary, const RobustnessOutputs& outputs,
                            const std::string& extra_text = "");

}  // namespace stepsynth::cli
