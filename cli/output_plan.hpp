// Every output of one command, checked before the command does any work and
// written together after it (the README's output rules):
//  - at construction: the outputs against each other and against every input
//    (CheckOutputPaths), then each target opened or probed without writing
//    (io/atomic_file.hpp PendingOutput: not a directory, a directory where a
//    file can be created, a FIFO with a reader, a device that takes a write);
//    an output directory (--worst-dir, --svg) is checked as a directory, and
//    no input may sit in it under a name it may write;
//  - Set() gives an output its rendered content, AddToDirectory() a file of
//    an output directory (checked again against every input and output);
//  - Commit() stages every regular file's temporary, then writes the streams
//    and devices, then renames the temporaries: a failure before the renames
//    leaves every regular target as it was.
// Every refusal is an InputError (exit 2) naming the option and the file.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/output_paths.hpp"
#include "io/atomic_file.hpp"

namespace stepsynth::cli {

/// A directory a command writes files into, with the names it may write.
struct OutputDirectory {
  std::string option;                            ///< e.g. "--worst-dir"
  std::string path;
  std::function<bool(std::string_view)> writes;  ///< true for a file name it may write
};

class OutputPlan {
 public:
  OutputPlan(std::vector<NamedPath> inputs, std::vector<NamedPath> outputs,
             std::vector<OutputDirectory> directories = {});

  /// Where the report and the "wrote" lines go (MessageStream).
  std::ostream& messages() const { return MessageStream(outputs_); }
  /// Whether the option names an output of this plan.
  bool Has(std::string_view option) const;
  /// The content of output `option`; `note` follows "wrote PATH" (e.g. " (12 bytes)").
  void Set(std::string_view option, std::string content, std::string note = "");
  /// A file `name` of output directory `option`, known only after the work.
  void AddToDirectory(std::string_view option, const std::string& name, std::string content);
  /// Writes everything that was Set or added; prints "wrote PATH" for each.
  void Commit();

 private:
  struct Pending {
    NamedPath named;
    std::unique_ptr<PendingOutput> output;
    std::string content, note;
    bool set = false;
  };
  Pending Open(const NamedPath& named) const;

  std::vector<NamedPath> inputs_, outputs_;
  std::vector<OutputDirectory> directories_;
  std::vector<Pending> pending_;
};

}  // namespace stepsynth::cli
