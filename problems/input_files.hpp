// The files a problem file or a designs file makes a command read, found
// without running anything, so that the command can protect every one of them
// from its outputs before any work (cli/output_plan.hpp):
//  - a problem file: itself and its `base` scenario (relative to it);
//  - a designs file: itself, `common.uncertainty`, each design's `scenario` or
//    `hand_tuned` file, and each `thesis_procedure` / `synthesis` problem file
//    with its base.
// A file that cannot be read or parsed adds only itself: the loaders report
// what is wrong with it. The keys are those of problem_spec.cpp and
// questions.cpp ReadDesign (tests/problems/input_files_test.cpp reads the
// examples' designs files).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stepsynth::problems {

struct InputFile {
  std::string role;  ///< e.g. "the base scenario of problem 'p.toml'"
  std::filesystem::path path;
};

std::vector<InputFile> ProblemFileInputs(const std::filesystem::path& problem);
std::vector<InputFile> DesignsFileInputs(const std::filesystem::path& designs);

}  // namespace stepsynth::problems
