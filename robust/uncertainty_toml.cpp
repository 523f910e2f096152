#include "robust/uncertainty_toml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/suggest.hpp"
#include "io/toml_reader.hpp"
#include "io/units.hpp"

namespace stepsynth::robust {

namespace {

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void Fail(const toml::source_region& at, std::string_view key,
                         std::string_view message) const {
    const std::string where = at.begin.line == 0
                                  ? fmt::format("{}: ", source_)
                                  : fmt::format("{}:{}:{}: ", source_, at.begin.line, at.begin.column);
    throw std::invalid_argument(fmt::format("{}{}: {}", where, key, message));
  }

  /// A number (SI) or a string with a unit, of dimension `dim`.
  double Quantity(const toml::node& n, Dimension dim, const std::string& key) const {
    try {
      if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
      if (const auto* f = n.as_floating_point()) return CheckFinite(f->get(), key);
      if (const auto* s = n.as_string()) return ParseQuantity(s->get(), dim, key);
    } catch (const std::invalid_argument& e) {
      Fail(n.source(), key, e.what());
    }
    Fail(n.source(), key,
         fmt::format("expected a {} (a number in {} or a string with a unit)", ToString(dim),
                     dim == Dimension::kDimensionless ? "plain numbers" : SiUnit(dim)));
  }

  std::vector<double> Quantities(const toml::node& n, Dimension dim, const std::string& key,
                                 std::size_t count) const {
    const toml::array* a = n.as_array();
    if (a == nullptr || (count != 0 && a->size() != count) || a->empty()) {
      Fail(n.source(), key,
           count == 0 ? std::string("expected a non-empty array")
                      : fmt::format("expected an array of {} values", count));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(Quantity(*a->get(i), dim, fmt::format("{}[{}]", key, i)));
    }
    return out;
  }

  UncertainInput Input(Target target, const toml::table& t, const std::string& key) const;
  void Inputs(const toml::table& t, const std::string& prefix, UncertaintyModel& model) const;

 private:
  std::string source_;
};

constexpr std::string_view kSpecKeys[] = {"uniform", "normal", "values", "truncate", "mode"};

bool IsSpec(const toml::table& t) {
  for (auto&& [k, v] : t) {
    for (std::string_view s : kSpecKeys) {
      if (k.str() == s) return true;
    }
  }
  return false;
}

std::string AllowedTargets() {
  std::string out;
  for (Target t : AllTargets()) out += (out.empty() ? "" : ", ") + std::string(KeyOf(t));
  return out;
}

double ImpactIndex(const Reader& r, const toml::node& n, const std::string& key) {
  std::string names;
  if (const auto* s = n.as_string()) {
    const auto laws = ImpactLaws();
    for (std::size_t i = 0; i < laws.size(); ++i) {
      if (s->get() == ToString(laws[i])) return static_cast<double>(i);
    }
  }
  for (ImpactModel m : ImpactLaws()) names += (names.empty() ? "" : ", ") + std::string(ToString(m));
  r.Fail(n.source(), key, fmt::format("unknown impact law; allowed: {}", names));
}

UncertainInput Reader::Input(Target target, const toml::table& t, const std::string& key) const {
  UncertainInput in;
  in.target = target;
  for (auto&& [k, v] : t) {
    bool known = false;
    for (std::string_view s : kSpecKeys) known = known || k.str() == s;
    if (!known) {
      Fail(k.source(), key + "." + ShownText(k.str()),
           fmt::format("unknown key{}; allowed: uniform, normal, values, truncate, mode",
                       DidYouMean(k.str(), {std::begin(kSpecKeys), std::end(kSpecKeys)})));
    }
  }
  if (const auto* m = t.get("mode")) {
    const auto* s = m->as_string();
    const std::string mode = s != nullptr ? s->get() : "";
    if (mode == "offset") in.mode = Mode::kOffset;
    else if (mode == "absolute") in.mode = Mode::kAbsolute;
    else if (mode == "fraction") in.mode = Mode::kFraction;
    else Fail(m->source(), key + ".mode", "expected \"offset\", \"absolute\" or \"fraction\"");
    if (target == Target::kImpactLaw && in.mode != Mode::kAbsolute) {
      Fail(m->source(), key + ".mode", "an impact law is a set of names: only \"absolute\"");
    }
  }
  if (target == Target::kImpactLaw) in.mode = Mode::kAbsolute;
  const Dimension dim = in.mode == Mode::kFraction ? Dimension::kDimensionless : DimensionOf(target);
  const int kinds = (t.contains("uniform") ? 1 : 0) + (t.contains("normal") ? 1 : 0) + (t.contains("values") ? 1 : 0);
  if (kinds != 1) Fail(t.source(), key, "give exactly one of uniform = [lower, upper], normal = [mean, sd], values = [...]");
  Distribution& d = in.distribution;
  if (target == Target::kImpactLaw && !t.contains("values")) {
    Fail(t.source(), key, "an impact law takes values = [\"complementarity\", ...]");
  }
  if (const auto* u = t.get("uniform")) {
    const auto b = Quantities(*u, dim, key + ".uniform", 2);
    if (!(b[0] <= b[1])) Fail(u->source(), key + ".uniform", fmt::format("lower {:g} > upper {:g}", b[0], b[1]));
    d.kind = Distribution::Kind::kUniform;
    d.lower = b[0];
    d.upper = b[1];
  } else if (const auto* nrm = t.get("normal")) {
    const auto ms = Quantities(*nrm, dim, key + ".normal", 2);
    if (!(ms[1] > 0.0)) Fail(nrm->source(), key + ".normal", fmt::format("sd = {:g}: must be > 0", ms[1]));
    d.kind = Distribution::Kind::kNormal;
    d.mean = ms[0];
    d.sd = ms[1];
    d.lower = -std::numeric_limits<double>::infinity();
    d.upper = std::numeric_limits<double>::infinity();
    if (const auto* tr = t.get("truncate")) {
      const auto b = Quantities(*tr, dim, key + ".truncate", 2);
      // Below about 1e-12 of probability mass the inverse CDF is meaningless.
      if (!(b[0] < b[1]) || (std::erfc(-(b[1] - d.mean) / d.sd / std::sqrt(2.0)) -
                             std::erfc(-(b[0] - d.mean) / d.sd / std::sqrt(2.0))) < 2e-12) {
        Fail(tr->source(), key + ".truncate", "needs lower < upper around the mean, within a few sd");
      }
      d.lower = b[0];
      d.upper = b[1];
    }
  } else {
    const toml::node& vals = *t.get("values");
    d.kind = Distribution::Kind::kDiscrete;
    if (target == Target::kImpactLaw) {
      const toml::array* a = vals.as_array();
      if (a == nullptr || a->empty()) Fail(vals.source(), key + ".values", "expected a non-empty array of names");
      for (std::size_t i = 0; i < a->size(); ++i) {
        d.values.push_back(ImpactIndex(*this, *a->get(i), fmt::format("{}.values[{}]", key, i)));
      }
    } else {
      d.values = Quantities(vals, dim, key + ".values", 0);
    }
  }
  if (t.contains("truncate") && d.kind != Distribution::Kind::kNormal) {
    Fail(t.get("truncate")->source(), key + ".truncate", "only with normal = [mean, sd]");
  }
  return in;
}

void Reader::Inputs(const toml::table& t, const std::string& prefix, UncertaintyModel& model) const {
  for (auto&& [k, v] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const std::string key = "uncertainty." + (name.find('.') != std::string::npos && prefix.empty()
                                                  ? "\"" + ShownText(name) + "\"" : ShownText(name));
    if (prefix.empty() && (name == "samples" || name == "seed" || name == "knot_group")) {
      if (name == "knot_group") {
        model.knot_group_s = Quantity(v, Dimension::kTime, key);
        if (!(model.knot_group_s >= 0.0)) Fail(v.source(), key, "must be >= 0");
        continue;
      }
      const auto* i = v.as_integer();
      if (i == nullptr || i->get() < (name == "seed" ? 0 : 1)) {
        Fail(v.source(), key, name == "seed" ? "expected an integer >= 0" : "expected an integer >= 1");
      }
      if (name == "samples") model.samples = i->get();
      else model.seed = static_cast<std::uint64_t>(i->get());
      continue;
    }
    const toml::table* sub = v.as_table();
    if (sub == nullptr) Fail(v.source(), key, "expected a table such as { uniform = [lower, upper] }");
    Target target{};
    bool found = false;
    for (Target c : AllTargets()) {
      if (name == KeyOf(c)) target = c, found = true;
    }
    if (!found) {
      if (!IsSpec(*sub)) {
        Inputs(*sub, name, model);
        continue;
      }
      Fail(k.source(), key, fmt::format("unknown uncertain input; allowed: {}, and samples, seed, knot_group", AllowedTargets()));
    }
    for (const UncertainInput& other : model.inputs) {
      if (other.target == target) Fail(k.source(), key, "declared twice");
    }
    model.inputs.push_back(Input(target, *sub, key));
  }
}

std::optional<UncertaintyModel> Read(const toml::table& root, std::string_view source) {
  const toml::node* node = root.get("uncertainty");
  if (node == nullptr) return std::nullopt;
  const Reader reader(source);
  const toml::table* table = node->as_table();
  if (table == nullptr) reader.Fail(node->source(), "uncertainty", "expected a table [uncertainty]");
  UncertaintyModel model;
  model.inputs.clear();
  reader.Inputs(*table, "", model);
  // A table with only samples / seed / knot_group scatters the default set.
  if (model.inputs.empty()) model.inputs = DefaultUncertainty().inputs;
  // toml++ iterates keys in sorted order; the enum's order is the canonical one.
  std::stable_sort(model.inputs.begin(), model.inputs.end(),
                   [](const UncertainInput& a, const UncertainInput& b) { return a.target < b.target; });
  return model;
}

}  // namespace

std::optional<UncertaintyModel> ParseUncertaintyToml(std::string_view text, std::string_view source) {
  try {
    const toml::table root = toml::parse(text, source);
    return Read(root, source);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: not valid TOML: {}", source, e.source().begin.line,
                                         e.source().begin.column, e.description()));
  }
}

std::optional<UncertaintyModel> LoadUncertaintyToml(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read '{}'", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseUncertaintyToml(text.str(), path.string());
}

}  // namespace stepsynth::robust
