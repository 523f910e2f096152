// Results on disk: JSON (with the scenario echoed) and the trajectory as CSV.
// Files are written atomically (temp file + rename): never a half file.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace stepsynth {

nlohmann::json ResultToJson(const Result& result, const Scenario& scenario);
std::string TrajectoryCsv(const Result& result);
void WriteResultJson(const std::filesystem::path& path, const Result& result, const Scenario& scenario);
void WriteTrajectoryCsv(const std::filesystem::path& path, const Result& result);

}  // namespace stepsynth
