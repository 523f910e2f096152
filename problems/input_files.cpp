#include "problems/input_files.hpp"

#include <exception>
#include <optional>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/toml_reader.hpp"

namespace stepsynth::problems {

namespace {

namespace fs = std::filesystem;

std::optional<toml::table> TryParse(const fs::path& path) {
  try {
    return ParseTomlText(ReadInputFile(path, "input file"), path.string());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> StringAt(const toml::table& t, std::string_view key) {
  if (const toml::node* n = t.get(key)) {
    if (const auto* s = n->as_string()) return s->get();
  }
  return std::nullopt;
}

}  // namespace

std::vector<InputFile> ProblemFileInputs(const fs::path& problem) {
  std::vector<InputFile> out = {{"the problem file", problem}};
  const std::optional<toml::table> root = TryParse(problem);
  if (!root) return out;
  if (const auto base = StringAt(*root, "base")) {
    out.push_back({fmt::format("the base scenario of '{}'", problem.string()), problem.parent_path() / *base});
  }
  return out;
}

std::vector<InputFile> DesignsFileInputs(const fs::path& designs) {
  std::vector<InputFile> out = {{"the designs file", designs}};
  const std::optional<toml::table> root = TryParse(designs);
  if (!root) return out;
  const fs::path dir = designs.parent_path();
  if (const toml::table* common = (*root)["common"].as_table()) {
    if (const auto file = StringAt(*common, "uncertainty")) out.push_back({"common.uncertainty", dir / *file});
  }
  const toml::array* list = (*root)["design"].as_array();
  if (!list) return out;
  int index = 0;
  for (const toml::node& node : *list) {
    ++index;
    const toml::table* t = node.as_table();
    if (!t) continue;
    for (const char* key : {"scenario", "hand_tuned"}) {
      if (const auto file = StringAt(*t, key)) out.push_back({fmt::format("design[{}].{}", index, key), dir / *file});
    }
    for (const char* key : {"thesis_procedure", "synthesis"}) {
      const auto file = StringAt(*t, key);
      if (!file) continue;
      for (InputFile& in : ProblemFileInputs(dir / *file)) {
        in.role = fmt::format("design[{}].{}: {}", index, key, in.role);
        out.push_back(std::move(in));
      }
    }
  }
  return out;
}

}  // namespace stepsynth::problems
