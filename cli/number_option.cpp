#include "cli/number_option.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "io/toml_reader.hpp"

namespace stepsynth::cli {

namespace {

std::optional<double> ReadDouble(std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string ParseError(const std::string& text, const char* kind, const std::string& expected) {
  return fmt::format("parse error: '{}' is not {}; expected {}", ShownText(text, 40), kind, expected);
}

}  // namespace

CLI::Validator NumberIn(double min, double max, const std::string& expected) {
  return CLI::Validator(
      [min, max, expected](std::string& text) -> std::string {
        const std::optional<double> v = ReadDouble(text);
        if (!v) return ParseError(text, "a number", expected);
        if (!std::isfinite(*v)) return fmt::format("{}: must be a finite number", text);
        if (*v < min || *v > max) return fmt::format("{}: must be in [{}, {}]", text, min, max);
        return "";
      },
      "NUMBER");
}

CLI::Validator Number(const std::string& expected) { return NumberIn(-HUGE_VAL, HUGE_VAL, expected); }

CLI::Validator IntegerIn(long long min, long long max, const std::string& expected) {
  return CLI::Validator(
      [min, max, expected](std::string& text) -> std::string {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || end != text.data() + text.size() || ec == std::errc::invalid_argument)
          return ParseError(text, "an integer", expected);
        if (ec == std::errc::result_out_of_range || v < min || v > max)
          return fmt::format("{}: must be an integer in [{}, {}]", ShownText(text, 40), min, max);
        return "";
      },
      "INTEGER");
}

}  // namespace stepsynth::cli
