// The files one command reads and writes, checked together before anything is
// written: no two outputs may be the same file, no output may overwrite an
// input, and at most one output may be standard output ("-").
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace stepsynth::cli {

/// A file a command reads or writes, with the option or argument naming it.
struct NamedPath {
  std::string option;  ///< e.g. "--json", or "the scenario file" for a positional
  std::string path;    ///< as given; "-" is standard output
};

/// Appends {name, path} when the option was given on the command line.
void AddIfGiven(std::vector<NamedPath>& paths, const CLI::Option* option, const std::string& name,
                const std::string& path);

/// Throws InputError, naming both options and the file, when two outputs are
/// the same file or an output is an input. Paths are compared after following
/// symbolic links (std::filesystem::weakly_canonical) and, for existing files,
/// by identity (hard links); "-", /dev/stdout and /dev/fd/1 are all standard
/// output, which at most one output may be. Several outputs may name one
/// character device (/dev/null): nothing is overwritten there.
void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

/// Where the human-readable report and the "wrote FILE" lines go: std::cerr
/// when an output is standard output (it carries that file alone, e.g.
/// `stepsynth simulate x.toml --json - | jq`), else std::cout.
std::ostream& MessageStream(const std::vector<NamedPath>& outputs);

}  // namespace stepsynth::cli
