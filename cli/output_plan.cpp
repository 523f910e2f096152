#include "cli/output_plan.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "cli/command.hpp"

namespace stepsynth::cli {

namespace fs = std::filesystem;

OutputPlan::OutputPlan(std::vector<NamedPath> inputs, std::vector<NamedPath> outputs,
                       std::vector<OutputDirectory> directories)
    : inputs_(std::move(inputs)), outputs_(std::move(outputs)), directories_(std::move(directories)) {
  CheckOutputPaths(inputs_, outputs_);
  for (const NamedPath& out : outputs_) pending_.push_back(Open(out));
  for (const OutputDirectory& dir : directories_) {
    if (dir.path.empty()) throw InputError(fmt::format("{}: the directory name is empty", dir.option));
    if (dir.path == "-") throw InputError(fmt::format("{} names a directory; '-' (standard output) cannot hold files", dir.option));
    std::error_code ec;
    if (fs::exists(dir.path, ec) && !fs::is_directory(dir.path, ec)) {
      throw InputError(fmt::format("{} '{}': exists and is not a directory", dir.option, dir.path));
    }
    // The directory (or the nearest ancestor it will be created in) takes files.
    Open({dir.option, (fs::path(dir.path) / ".stepsynth-probe").string()});
    for (const std::vector<NamedPath>* list : {&inputs_, &outputs_}) {
      for (const NamedPath& file : *list) {
        const fs::path p(file.path);
        if (file.path == "-" || !dir.writes(p.filename().string())) continue;
        const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
        if (fs::equivalent(parent, dir.path, ec) && !ec) {
          throw InputError(fmt::format("{} '{}' may write {} '{}' (a name it uses): it would be overwritten; "
                                       "write elsewhere",
                                       dir.option, dir.path, file.option, file.path));
        }
      }
    }
  }
}

OutputPlan::Pending OutputPlan::Open(const NamedPath& named) const {
  Pending p;
  p.named = named;
  try {
    p.output = std::make_unique<PendingOutput>(named.path);
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    throw InputError(why.find(named.path) == 0 ? fmt::format("{} {}", named.option, why)
                                               : fmt::format("{} '{}': {}", named.option, named.path, why));
  }
  return p;
}

bool OutputPlan::Has(std::string_view option) const {
  for (const Pending& p : pending_) {
    if (p.named.option == option) return true;
  }
  return false;
}

void OutputPlan::Set(std::string_view option, std::string content, std::string note) {
  for (Pending& p : pending_) {
    if (p.named.option != option) continue;
    p.content = std::move(content);
    p.note = std::move(note);
    p.set = true;
    return;
  }
  throw std::logic_error(fmt::format("OutputPlan::Set: no output {}", option));
}

void OutputPlan::AddToDirectory(std::string_view option, const std::string& name, std::string content) {
  for (const OutputDirectory& dir : directories_) {
    if (dir.option != option) continue;
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
      throw InputError(fmt::format("{}: '{}' is not a plain file name", dir.option, name.substr(0, 200)));
    }
    const NamedPath named{dir.option, (fs::path(dir.path) / name).string()};
    std::vector<NamedPath> all = outputs_;
    for (const Pending& p : pending_) {
      if (p.named.option == dir.option) all.push_back(p.named);
    }
    all.push_back(named);
    CheckOutputPaths(inputs_, all);
    Pending p = Open(named);
    p.content = std::move(content);
    p.set = true;
    pending_.push_back(std::move(p));
    return;
  }
  throw std::logic_error(fmt::format("OutputPlan::AddToDirectory: no directory {}", option));
}

void OutputPlan::Commit() {
  auto named_failure = [](const Pending& p, const std::exception& e) {
    const std::string why = e.what();
    return std::runtime_error(why.find(p.named.path) == 0 ? fmt::format("{} {}", p.named.option, why)
                                                          : fmt::format("{} '{}': {}", p.named.option, p.named.path, why));
  };
  // Regular files first into their temporaries, then the streams and devices,
  // then the renames: nothing regular is replaced unless every write worked.
  for (bool in_place : {false, true}) {
    for (Pending& p : pending_) {
      if (!p.set || p.output->in_place() != in_place) continue;
      try {
        p.output->Stage(p.content);
        if (in_place) p.output->Commit();
      } catch (const std::runtime_error& e) {
        throw named_failure(p, e);
      }
    }
  }
  for (Pending& p : pending_) {
    if (!p.set || p.output->in_place()) continue;
    try {
      p.output->Commit();
    } catch (const std::runtime_error& e) {
      throw named_failure(p, e);
    }
  }
  std::ostream& out = messages();
  for (const Pending& p : pending_) {
    if (p.set) out << "wrote " << p.named.path << p.note << '\n';
  }
  out.flush();
}

}  // namespace stepsynth::cli
