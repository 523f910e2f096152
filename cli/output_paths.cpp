#include "cli/output_paths.hpp"

#include <filesystem>
#include <iostream>
#include <system_error>

#include <fmt/format.h>

#include "cli/command.hpp"

namespace stepsynth::cli {
namespace {

namespace fs = std::filesystem;

bool IsStandardOutput(const std::string& path) {
  return path == "-" || path == "/dev/stdout" || path == "/dev/fd/1" || path == "/proc/self/fd/1";
}

/// The absolute, symlink-free spelling of a path. The last component's links
/// are followed by hand first: weakly_canonical leaves a dangling one as it
/// is, yet writing through it creates (or, once the first output exists,
/// replaces) its target.
fs::path Canonical(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  for (int hops = 0; hops < 40 && fs::is_symlink(p, ec); ++hops) {
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  const fs::path canonical = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : canonical;
}

bool SameFile(const std::string& a, const std::string& b) {
  if (Canonical(a) == Canonical(b)) return true;
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;  // hard links, bind mounts
}

}  // namespace

void AddIfGiven(std::vector<NamedPath>& paths, const CLI::Option* option, const std::string& name,
                const std::string& path) {
  if (option != nullptr && option->count() > 0) paths.push_back({name, path});
}

void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) throw InputError(fmt::format("{}: the file name is empty", out.option));
    for (const NamedPath& in : inputs) {
      if (!IsStandardOutput(out.path) && SameFile(out.path, in.path)) {
        throw InputError(fmt::format("{} '{}' is {} '{}': it would be overwritten; write elsewhere",
                                     out.option, out.path, in.option, in.path));
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const NamedPath& other = outputs[j];
      const bool both_stdout = IsStandardOutput(out.path) && IsStandardOutput(other.path);
      std::error_code ec;
      if (both_stdout) {
        throw InputError(fmt::format("{} and {} both write to standard output; only one may be '-'",
                                     other.option, out.option));
      }
      if (IsStandardOutput(out.path) || IsStandardOutput(other.path)) continue;
      if (fs::is_character_file(out.path, ec)) continue;  // /dev/null: nothing to overwrite
      if (SameFile(out.path, other.path)) {
        throw InputError(fmt::format("{} '{}' and {} '{}' name the same file", other.option,
                                     other.path, out.option, out.path));
      }
    }
  }
}

std::ostream& MessageStream(const std::vector<NamedPath>& outputs) {
  for (const NamedPath& out : outputs) {
    if (IsStandardOutput(out.path)) return std::cerr;
  }
  return std::cout;
}

}  // namespace stepsynth::cli
