// The readers of hostile input, one function each, as the fuzz targets
// (fuzz/fuzz_main.cpp) and the corpus replay test
// (tests/fuzz/corpus_replay_test.cpp) call them. Each returns normally when the
// reader accepts the input or rejects it cleanly (std::invalid_argument or
// std::runtime_error with a message; for the payload also a nlohmann::json
// type error, which the commands report as bad input too). Anything else
// (another exception, a crash, a sanitizer report, a leak, a hang) is a bug.
#pragma once

#include <string_view>

namespace stepsynth::fuzz {

/// A scenario TOML text through ParseScenarioToml.
void ReadScenario(std::string_view data);
/// A problem TOML text through LoadProblemToml (both questions), written to a
/// file beside copies of examples/ so that `base = "../climbing.toml"` resolves.
void ReadProblem(std::string_view data);
/// A designs TOML text through LoadAndCompare (which also simulates the
/// designs), written to a file as above.
void ReadDesigns(std::string_view data);
/// A report payload through the depth-limited JSON reader, PrepareReportPayload
/// and the SVG figures (what `stepsynth report` and `stepsynth plot` do).
void ReadReportPayload(std::string_view data);

/// Robustness shard texts through MergeShards and the summary of what merged
/// (what `stepsynth merge` does): the header and every record. The input is
/// one shard, or several separated by a line holding only "---".
void ReadShards(std::string_view data);
/// The input as the scenario name of examples/climbing.toml through
/// ExportMjcf, which compiles the written model in MuJoCo: any name must write
/// well-formed XML that loads and includes nothing (a failure aborts).
void ExportMjcfNamed(std::string_view data);

using EntryPoint = void (*)(std::string_view);
/// The entry point of a target: "scenario", "problem", "designs", "payload",
/// "merge" or "mjcf" (the names of fuzz/corpus/*); nullptr for another name.
EntryPoint EntryPointNamed(std::string_view target);

}  // namespace stepsynth::fuzz
