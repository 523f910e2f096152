// The robustness result: from the header of a run (what was sampled) and the
// records of every sample, in index order, the summary JSON that
// `stepsynth robustness --json` writes and `stepsynth merge` reproduces bit for
// bit (it holds nothing that depends on threads, shards or time). Keys:
//   kind ("robustness"), scenario, seed, samples, interrupted,
//   parameters[] {name, key, unit, mode, nominal, distribution{kind, ...}},
//   nominal {outcome, climbed, margins},
//   climbed (count), probability, wilson95 [lower, upper],
//   outcomes {outcome: count}, invalid_samples, invalid_examples[] {sample,
//     message} (the first 5 samples the scenario's Validate rejected),
//   margins {margin: {count, mean, min, q05, q25, q50, q75, q95, max}} (finite values),
//   sensitivity[] {parameter, spearman_climb_margin, spearman_climbed}, by
//     decreasing |spearman_climb_margin|,
//   map {x, y, x_edges[], y_edges[], samples[ix][iy], climbed[ix][iy]}
//     (outcome over two inputs: the --map pair, else the two most sensitive;
//     map_bins equal cells, or one cell per value of a discrete input),
//   worst[] {sample, outcome, climbed, climb_margin, values{name: value}, scenario_toml},
//   stepsynth_version.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"
#include "io/units.hpp"
#include "robust/evaluation.hpp"
#include "robust/uncertainty.hpp"

namespace stepsynth::robust {

struct SummaryOptions {
  long worst_count = 5;                ///< worst samples kept (with their scenarios)
  std::vector<std::string> map_inputs; ///< two parameter names, or empty: the two most sensitive
  int map_bins = 12;                   ///< cells per axis of the map
};

/// A double as JSON: finite numbers as numbers, the rest as "inf", "-inf",
/// "nan" (so that a round trip through JSON Lines is exact).
nlohmann::json NumberToJson(double v);
/// The inverse of NumberToJson (null reads as NaN).
double NumberFromJson(const nlohmann::json& j);

/// Margins as a JSON object of NumberToJson values, and back.
nlohmann::json MarginsToJson(const Margins& m);
Margins MarginsFromJson(const nlohmann::json& j);

/// What every shard of a run shares: the nominal scenario's name and the
/// digest of the whole scenario and uncertainty set ("digest"), its result,
/// the parameters, seed, requested sample count and summary options.
nlohmann::json MakeRunHeader(const SampleSpace& space, const Scenario& nominal,
                             const Result& nominal_result, std::uint64_t seed, long samples,
                             const SummaryOptions& options);

/// Indices of the `count` worst valid records: failures before climbs, each by
/// increasing climb margin, ties by index.
std::vector<long> WorstIndices(std::span<const SampleRecord> records, long count);

/// The summary of `records` (sorted by index). `worst_toml` maps the index of
/// each worst sample to its scenario TOML.
nlohmann::json Summarize(const nlohmann::json& header, std::span<const SampleRecord> records,
                         const std::map<long, std::string>& worst_toml, bool interrupted);

/// The summary as text for the terminal, the climb margins in `units`'
/// length (io/unit_system.hpp).
std::string SummaryText(const nlohmann::json& summary, UnitSystem units);

}  // namespace stepsynth::robust
