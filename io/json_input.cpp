#include "io/json_input.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

namespace stepsynth {
namespace {

/// Throws if brackets outside strings nest deeper than `max_depth`. Only the
/// depth is judged here; the parser judges everything else.
void CheckDepth(std::string_view text, std::string_view source, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  std::size_t line = 1, column = 0;
  for (const char ch : text) {
    ++column;
    if (ch == '\n') ++line, column = 0;
    if (in_string) {
      if (escaped) escaped = false;
      else if (ch == '\\') escaped = true;
      else if (ch == '"') in_string = false;
      continue;
    }
    if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > max_depth) {
        throw std::invalid_argument(fmt::format(
            "{}:{}:{}: JSON nested deeper than {} levels (arrays and objects); refused",
            source, line, column, max_depth));
      }
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

nlohmann::json ParseJsonInput(std::string_view text, std::string_view source, int max_depth) {
  CheckDepth(text, source, max_depth);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: not JSON: {}", source, e.what()));
  }
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::invalid_argument(fmt::format("cannot read '{}': no such file", name));
  if (!fs::is_regular_file(status)) {
    throw std::invalid_argument(fmt::format(
        "cannot read '{}': not a regular file (a directory, device or FIFO)", name));
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxJsonFileBytes) {
    throw std::invalid_argument(fmt::format("cannot read '{}': {} bytes, more than the {} allowed",
                                            name, size, kMaxJsonFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("cannot read '{}'", name));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(fmt::format("cannot read '{}': read error", name));
  return ParseJsonInput(text.str(), name);
}

}  // namespace stepsynth
