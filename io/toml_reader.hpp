// The one TOML reader layer of every input file (scenarios, problems, designs):
// bounded file reading (regular files only, at most kMaxInputFileBytes),
// parsing with file:line:column errors, and typed reads of one table's keys
// that reject unknown keys, wrong types, out-of-range integers and
// non-finite numbers, each message starting "<file>:<line>:<column>: <key>".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "io/units.hpp"

namespace stepsynth {

/// Largest input file read, bytes (16 MiB: far beyond any real scenario).
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u << 20;

/// A piece of the user's input as a message quotes it: whole up to `limit`
/// characters, else its first `limit` and "... (N characters)", so that a
/// 100,000-character key is not echoed whole.
std::string ShownText(std::string_view text, std::size_t limit = 64);

/// The text of an input file. Throws std::runtime_error naming the path if it
/// is not a regular file (a device, a FIFO, a directory), is larger than
/// kMaxInputFileBytes, or cannot be read; `what` ("scenario file") names it.
std::string ReadInputFile(const std::filesystem::path& path, std::string_view what);

/// Parses TOML text; a syntax error is a std::runtime_error "<source>:<line>:<column>: not valid TOML: ...".
toml::table ParseTomlText(std::string_view text, std::string_view source);

/// Prefixes messages with the source and, when known, the line and column.
class Locator {
 public:
  explicit Locator(std::string_view source) : source_(source) {}
  const std::string& source() const { return source_; }
  std::string Where(const toml::source_region* region) const;
  std::string Where(const toml::node* node) const;
  [[noreturn]] void Fail(const toml::node* at, std::string_view message) const;
  [[noreturn]] void Fail(const toml::source_region& at, std::string_view message) const;

 private:
  std::string source_;
};

/// "a string", "an integer", ... (for messages).
std::string TypeName(const toml::node& n);

/// A quantity from a number (SI) or a string with a unit; errors at the node.
double QuantityOf(const Locator& loc, const toml::node& n, Dimension dim, const std::string& key);

/// One table of a file: knows its allowed keys, rejects unknown ones on
/// construction, and reads typed values (absent: the fallback).
class Section {
 public:
  /// `table` may be null (absent: every read gives the fallback).
  Section(const Locator& loc, const toml::table* table, std::string name,
          const std::vector<std::string_view>& allowed);

  bool present() const { return table_ != nullptr; }
  const toml::table* table() const { return table_; }
  const Locator& locator() const { return loc_; }
  /// "section.key" (or "key" for the top level).
  std::string Key(std::string_view key) const;
  const toml::node* Find(std::string_view key) const;
  bool Has(std::string_view key) const { return Find(key) != nullptr; }
  const toml::node& Require(std::string_view key, std::string_view what) const;

  std::optional<double> OptionalQuantity(std::string_view key, Dimension dim) const;
  double Quantity(std::string_view key, Dimension dim, double fallback) const;
  double RequiredQuantity(std::string_view key, Dimension dim) const;
  /// A plain number (integer or float; no unit strings), finite.
  double Number(std::string_view key, double fallback) const;
  bool Bool(std::string_view key, bool fallback) const;
  std::optional<std::string> String(std::string_view key) const;
  /// An integer in [min, max] (no wrapping: 4294967297 for an int is an error).
  long long Integer(std::string_view key, long long fallback, long long min, long long max) const;
  /// One of `names` (returns its index).
  int Choice(std::string_view key, const std::vector<std::string>& names, int fallback) const;
  /// The sub-table `key` (null if absent); anything else there is an error.
  const toml::table* SubTable(std::string_view key) const;

 private:
  const Locator& loc_;
  const toml::table* table_;
  std::string name_;
};

/// The shortest text that reads back to exactly `v`, always a TOML float
/// ("2.0", not "2"): how the writers of TOML files (scenarios, drive phases)
/// spell a number.
std::string TomlFloat(double v);

}  // namespace stepsynth
