#include "io/toml_reader.hpp"

#include "io/suggest.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace stepsynth {
namespace {

std::string JoinNames(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

std::string ReadInputFile(const std::filesystem::path& path, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw std::runtime_error(fmt::format("{}: cannot open the {}", path.string(), what));
  }
  if (!fs::is_regular_file(status)) {
    throw std::runtime_error(fmt::format("{}: the {} is not a regular file (a device, FIFO or directory "
                                         "is not read)",
                                         path.string(), what));
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > kMaxInputFileBytes) {
    throw std::runtime_error(fmt::format("{}: the {} is larger than {} MiB", path.string(), what,
                                         kMaxInputFileBytes >> 20));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the {}", path.string(), what));
  // Read in chunks up to the cap: the size check above may be stale (a file
  // that grows while read), and a special file reports no size.
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxInputFileBytes) {
      throw std::runtime_error(fmt::format("{}: the {} is larger than {} MiB", path.string(), what,
                                           kMaxInputFileBytes >> 20));
    }
  }
  if (in.bad()) throw std::runtime_error(fmt::format("{}: cannot read the {}", path.string(), what));
  return text;
}

toml::table ParseTomlText(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: not valid TOML: {}", source, e.source().begin.line,
                                         e.source().begin.column, e.description()));
  }
}

std::string Locator::Where(const toml::source_region* region) const {
  if (region == nullptr || region->begin.line == 0) return fmt::format("{}: ", source_);
  return fmt::format("{}:{}:{}: ", source_, region->begin.line, region->begin.column);
}
std::string Locator::Where(const toml::node* node) const {
  return node == nullptr ? Where(static_cast<const toml::source_region*>(nullptr)) : Where(&node->source());
}
std::string ShownText(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return std::string(text);
  // Cut at a UTF-8 character boundary.
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return fmt::format("{}... ({} characters)", text.substr(0, cut), text.size());
}

void Locator::Fail(const toml::node* at, std::string_view message) const {
  throw std::invalid_argument(Where(at) + std::string(message));
}
void Locator::Fail(const toml::source_region& at, std::string_view message) const {
  throw std::invalid_argument(Where(&at) + std::string(message));
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

double QuantityOf(const Locator& loc, const toml::node& n, Dimension dim, const std::string& key) {
  try {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return CheckFinite(f->get(), key);
    if (const auto* s = n.as_string()) return ParseQuantity(s->get(), dim, key);
  } catch (const std::invalid_argument& e) {
    loc.Fail(&n, e.what());
  }
  if (dim == Dimension::kDimensionless) {
    loc.Fail(&n, fmt::format("{}: expected a number, got {}", key, TypeName(n)));
  }
  loc.Fail(&n, fmt::format("{}: expected a {} (a number in {} or a string such as \"1 {}\"), got {}", key,
                           ToString(dim), SiUnit(dim), AllowedUnits(dim).back(), TypeName(n)));
}

Section::Section(const Locator& loc, const toml::table* table, std::string name,
                 const std::vector<std::string_view>& allowed)
    : loc_(loc), table_(table), name_(std::move(name)) {
  if (table_ == nullptr) return;
  for (auto&& [k, v] : *table_) {
    bool known = false;
    for (std::string_view a : allowed) known = known || (k.str() == a);
    if (!known) {
      loc_.Fail(k.source(), fmt::format("{}: unknown key{}; allowed: {}", Key(ShownText(k.str())),
                                        DidYouMean(k.str(), allowed, name_.empty() ? "" : name_ + "."),
                                        JoinNames(allowed)));
    }
  }
}

std::string Section::Key(std::string_view key) const {
  return name_.empty() ? std::string(key) : fmt::format("{}.{}", name_, key);
}

const toml::node* Section::Find(std::string_view key) const {
  return table_ == nullptr ? nullptr : table_->get(key);
}

const toml::node& Section::Require(std::string_view key, std::string_view what) const {
  const toml::node* n = Find(key);
  if (n == nullptr) loc_.Fail(table_, fmt::format("{}: missing required key ({})", Key(key), what));
  return *n;
}

std::optional<double> Section::OptionalQuantity(std::string_view key, Dimension dim) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  return QuantityOf(loc_, *n, dim, Key(key));
}
double Section::Quantity(std::string_view key, Dimension dim, double fallback) const {
  return OptionalQuantity(key, dim).value_or(fallback);
}
double Section::RequiredQuantity(std::string_view key, Dimension dim) const {
  return QuantityOf(loc_, Require(key, ToString(dim)), dim, Key(key));
}

double Section::Number(std::string_view key, double fallback) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return fallback;
  if (n->is_string()) {
    loc_.Fail(n, fmt::format("{}: expected a number, got a string (write it without quotes or units)",
                             Key(key)));
  }
  return QuantityOf(loc_, *n, Dimension::kDimensionless, Key(key));
}

bool Section::Bool(std::string_view key, bool fallback) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return fallback;
  if (const auto* b = n->as_boolean()) return b->get();
  loc_.Fail(n, fmt::format("{}: expected a boolean (true or false), got {}", Key(key), TypeName(*n)));
}

std::optional<std::string> Section::String(std::string_view key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  loc_.Fail(n, fmt::format("{}: expected a string, got {}", Key(key), TypeName(*n)));
}

long long Section::Integer(std::string_view key, long long fallback, long long min, long long max) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr) loc_.Fail(n, fmt::format("{}: expected an integer, got {}", Key(key), TypeName(*n)));
  if (i->get() < min || i->get() > max) {
    loc_.Fail(n, fmt::format("{} = {}: out of range; must be in [{}, {}]", Key(key), i->get(), min, max));
  }
  return i->get();
}

int Section::Choice(std::string_view key, const std::vector<std::string>& names, int fallback) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return fallback;
  std::string list;
  for (const std::string& e : names) list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", e);
  const auto* s = n->as_string();
  if (s == nullptr) {
    loc_.Fail(n, fmt::format("{}: expected a string, one of {}; got {}", Key(key), list, TypeName(*n)));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (s->get() == names[i]) return static_cast<int>(i);
  }
  loc_.Fail(n, fmt::format("{} = \"{}\": unknown value; allowed: {}", Key(key), ShownText(s->get()), list));
}

const toml::table* Section::SubTable(std::string_view key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  loc_.Fail(n, fmt::format("{}: expected a table [{}], got {}", Key(key), Key(key), TypeName(*n)));
}

std::string TomlFloat(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace stepsynth
