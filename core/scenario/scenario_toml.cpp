// Scenario files in TOML: read and written field by field from the field
// table (core/scenario/scenario_schema.hpp), which holds every key, its dimension, its
// default and its range; the README's "Scenario reference" is checked against
// it by tests/core/scenario/scenario_schema_test.cpp. A quantity is a plain number in
// SI units or a string "<number> <unit>" (io/units.cpp). Unknown keys and
// tables are errors; messages start with "<source>:<line>:<column>: <key>".
//
// The profile is either `knots` (piecewise linear, times strictly increasing,
// constant before the first and after the last knot) or the template keys
// (accelerate `accel` for `accel_time`, ramp to -`brake` over `ramp_time`
// (brake is a magnitude), brake until accel_time + brake_time, ramp to
// `after`, held to the end or for `after_time` and then 0); giving both or
// neither is an error.
#include "core/scenario/scenario_toml.hpp"

#include "core/scenario/drive_phases_toml.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "core/scenario/scenario_schema.hpp"
#include "io/suggest.hpp"
#include "io/toml_reader.hpp"
#include "io/units.hpp"

namespace stepsynth {
namespace {

/// The keys of one table of the file, from the field table.
std::vector<std::string_view> KeysOf(std::string_view section) {
  std::vector<std::string_view> keys;
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.Section() == section) keys.push_back(f.Name());
  }
  return keys;
}

std::pair<double, double> ReadPair(const Section& sec, const FieldSpec& f, const toml::node& n) {
  const toml::array* a = n.as_array();
  const std::string key(f.key);
  if (a == nullptr || a->size() != 2) {
    sec.locator().Fail(&n, fmt::format("{}: expected an array of two {}s [{}], got {}", key,
                                       ToString(f.dimension), f.doc,
                                       a == nullptr ? TypeName(n) : fmt::format("{} elements", a->size())));
  }
  return {QuantityOf(sec.locator(), *a->get(0), f.dimension, key + "[0]"),
          QuantityOf(sec.locator(), *a->get(1), f.dimension, key + "[1]")};
}

/// Reads one table entry into the scenario (absent: the member keeps its default).
void ReadField(const Section& sec, const FieldSpec& f, Scenario& s) {
  const std::string_view name = f.Name();
  const toml::node* n = sec.Find(name);
  if (n == nullptr && f.required) sec.Require(name, f.kind == FieldKind::kPair ? f.doc : ToString(f.dimension));
  if (n == nullptr) return;
  switch (f.kind) {
    case FieldKind::kString: *f.text(s) = *sec.String(name); break;
    case FieldKind::kQuantity:
      // A non-finite number of a field with a stated range says the range too.
      if (const auto* fp = n->as_floating_point(); fp != nullptr && !std::isfinite(fp->get()) && f.range.text)
        sec.locator().Fail(n, fmt::format("{} = {}: must be a finite number; {}", f.key, fp->get(), f.range.text));
      *f.number(s) = sec.RequiredQuantity(name, f.dimension);
      break;
    case FieldKind::kOptionalQuantity: *f.optional(s) = sec.OptionalQuantity(name, f.dimension); break;
    case FieldKind::kPair: {
      const auto [first, second] = ReadPair(sec, f, *n);
      *f.number(s) = first;
      *f.second(s) = second;
      break;
    }
    case FieldKind::kBool: *f.flag(s) = sec.Bool(name, false); break;
    case FieldKind::kInteger:
      f.set_integer(s, sec.Integer(name, 0, static_cast<long long>(f.range.min),
                                   static_cast<long long>(f.range.max)));
      break;
    case FieldKind::kEnum: f.set_enum(s, sec.Choice(name, f.enum_names, f.get_enum(s))); break;
    case FieldKind::kKnots:
    case FieldKind::kTemplate:
    case FieldKind::kPhases: break;  // ReadProfile
  }
}

AccelerationProfile ReadKnots(const Locator& loc, const toml::node& knots) {
  const toml::array* a = knots.as_array();
  if (a == nullptr) {
    loc.Fail(&knots, fmt::format("profile.knots: expected an array of [time, acceleration] pairs, got {}",
                                 TypeName(knots)));
  }
  std::vector<AccelerationProfile::Knot> out;
  for (size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const toml::array* pair = e.as_array();
    const std::string key = fmt::format("profile.knots[{}]", i);
    if (pair == nullptr || pair->size() != 2) {
      loc.Fail(&e, fmt::format("{}: expected a pair [time, acceleration], got {}", key,
                               pair == nullptr ? TypeName(e) : fmt::format("{} elements", pair->size())));
    }
    out.push_back({QuantityOf(loc, *pair->get(0), Dimension::kTime, key + "[0]"),
                   QuantityOf(loc, *pair->get(1), Dimension::kAcceleration, key + "[1]")});
  }
  try {
    return AccelerationProfile(std::move(out));
  } catch (const std::invalid_argument& e) {
    // The constructor names the offending knot; point at it.
    const std::string_view msg = e.what();
    const toml::node* at = &knots;
    for (size_t i = 0; i < a->size(); ++i) {
      if (msg.starts_with(fmt::format("profile.knots[{}]", i))) at = a->get(i);
    }
    loc.Fail(at, msg);
  }
}

AccelerationProfile ReadTemplate(const Locator& loc, const Section& p, const toml::node* first_template) {
  const double accel = p.RequiredQuantity("accel", Dimension::kAcceleration);
  const double accel_time = p.RequiredQuantity("accel_time", Dimension::kTime);
  const double brake = p.RequiredQuantity("brake", Dimension::kAcceleration);
  const double brake_time = p.RequiredQuantity("brake_time", Dimension::kTime);
  const double after = p.Quantity("after", Dimension::kAcceleration, 0.0);
  const double ramp_time = p.Quantity("ramp_time", Dimension::kTime, 1e-3);
  const double after_time =
      p.Quantity("after_time", Dimension::kTime, std::numeric_limits<double>::infinity());
  // One sign convention in every file: `brake` is the braking deceleration, a magnitude.
  if (brake < 0.0) {
    loc.Fail(p.Find("brake"), fmt::format("profile.brake = {:.6g} m/s^2: is the braking deceleration, a "
                                          "magnitude >= 0 (the template brakes at -brake); write {:.6g}",
                                          brake, -brake));
  }
  for (std::string_view k : ProfileTemplateKeys()) {
    const FieldSpec* f = FindField(fmt::format("profile.{}", k));
    if (!p.Has(k)) continue;
    const double v = p.Quantity(k, f->dimension, 0.0);
    if (!f->range.Contains(v)) {
      loc.Fail(p.Find(k), fmt::format("profile.{} = {:.6g} {}: {}", k, v, SiUnit(f->dimension),
                                      RangeRequirement(f->range, v, SiUnit(f->dimension))));
    }
  }
  try {
    return AccelerationProfile::FromTemplate(accel, accel_time, -brake, brake_time, after, ramp_time, after_time);
  } catch (const std::invalid_argument& e) {
    const toml::node* at = first_template;
    for (std::string_view k : ProfileTemplateKeys()) {
      if (std::string_view(e.what()).starts_with(fmt::format("profile.{} ", k)) && p.Has(k)) at = p.Find(k);
    }
    loc.Fail(at, e.what());
  }
}

AccelerationProfile ReadProfile(const Locator& loc, const Section& p) {
  const toml::node* knots = p.Find("knots");
  const toml::node* first_template = nullptr;
  for (std::string_view k : ProfileTemplateKeys()) {
    if (first_template == nullptr) first_template = p.Find(k);
  }
  if (p.Has("phases")) {
    if (knots != nullptr || first_template != nullptr)
      loc.Fail(knots != nullptr ? knots : first_template, "profile: give `phases` or `knots` or the template keys, not two of them");
    return AccelerationProfile();  // the drive is in s.drive_phases
  }
  if (knots != nullptr && first_template != nullptr) {
    loc.Fail(first_template,
             fmt::format("profile: give either `knots` or the template keys ({}), not both",
                         fmt::join(ProfileTemplateKeys(), ", ")));
  }
  if (knots == nullptr && first_template == nullptr) {
    loc.Fail(p.table(),
             "profile: missing the drive profile; give `knots = [[t, a], ...]` or the template "
             "keys accel, accel_time, brake, brake_time (and optionally after, after_time, ramp_time)");
  }
  return knots != nullptr ? ReadKnots(loc, *knots) : ReadTemplate(loc, p, first_template);
}

void CheckTopLevel(const Locator& loc, const toml::table& root) {
  const auto& tables = ScenarioSections();
  std::string list;
  for (std::string_view t : tables) list += (list.empty() ? "" : ", ") + std::string(t);
  for (auto&& [k, v] : root) {
    // [uncertainty] belongs to the robustness analysis (robust/uncertainty_toml.hpp).
    if (k.str() == "name" || k.str() == "uncertainty") continue;
    bool is_known_table = false;
    for (std::string_view t : tables) is_known_table = is_known_table || k.str() == t;
    if (is_known_table) {
      if (!v.is_table()) {
        loc.Fail(&v, fmt::format("{}: expected a table [{}], got {}", k.str(), k.str(), TypeName(v)));
      }
      continue;
    }
    std::vector<std::string_view> names = tables;
    names.push_back("name");
    names.push_back("uncertainty");
    if (v.is_table()) {
      loc.Fail(k.source(), fmt::format("[{}]: unknown table{}; allowed tables: {}", ShownText(k.str()),
                                       DidYouMean(k.str(), names), list));
    }
    // A table's key written at the top level (`tire_friction = 1` for robot.tire_friction).
    std::string hint = DidYouMean(k.str(), names);
    if (hint.empty()) {
      std::vector<std::string_view> members;
      for (const FieldSpec& f : ScenarioFields()) {
        if (!f.Section().empty()) members.push_back(f.Name());
      }
      const std::string member = Nearest(k.str(), members);
      for (const FieldSpec& f : ScenarioFields()) {
        if (!member.empty() && !f.Section().empty() && f.Name() == member) {
          hint = fmt::format(" (did you mean `{}`, in [{}]?)", f.key, f.Section());
          break;
        }
      }
    }
    loc.Fail(k.source(), fmt::format("{}: unknown key{}; allowed at the top level: name and the tables {}",
                                     ShownText(k.str()), hint, list));
  }
}

Scenario ReadScenario(const Locator& loc, const toml::table& root) {
  CheckTopLevel(loc, root);
  Scenario s;
  std::vector<std::string_view> top_keys = ScenarioSections();
  top_keys.push_back("name");
  top_keys.push_back("uncertainty");
  const Section top(loc, &root, "", top_keys);  // its keys were checked above
  ReadField(top, *FindField("name"), s);
  for (std::string_view name : ScenarioSections()) {
    const toml::table* table = root.get_as<toml::table>(name);
    if (table == nullptr && (name == "robot" || name == "slider")) {
      loc.Fail(&root, fmt::format("{}: missing required table [{}]", name, name));
    }
    if (table == nullptr && name == "profile") {
      loc.Fail(&root, "profile: missing required table [profile] (knots = [[t, a], ...] or the "
                      "template keys accel, accel_time, brake, brake_time)");
    }
    const Section sec(loc, table, std::string(name), KeysOf(name));
    for (const FieldSpec& f : ScenarioFields()) {
      if (f.Section() == name) ReadField(sec, f, s);
    }
    // Defaults that depend on other keys.
    if (name == "robot" && !sec.Has("height")) s.robot.body_height_m = 2.0 * s.robot.cog_y_m;
    if (name == "slider" && !sec.Has("rail")) {
      s.slider.rail_min_m = -s.robot.wheelbase_m;
      s.slider.rail_max_m = 2.0 * s.robot.wheelbase_m;
    }
    if (name == "profile") s.profile = ReadProfile(loc, sec);
    if (name == "profile" && sec.Has("phases")) s.drive_phases = ReadDrivePhases(loc, *sec.Find("phases"));
  }
  // Physical checks, pointing at the node of the key the error is about.
  FieldError error;
  if (!IsValid(s, &error)) {
    throw std::invalid_argument(loc.Where(toml::at_path(root, error.key).node()) + error.message);
  }
  return s;
}


std::string Quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

Scenario ParseScenarioToml(std::string_view text, std::string_view source) {
  const Locator loc(source);
  const toml::table root = ParseTomlText(text, source);
  return ReadScenario(loc, root);
}

Scenario ReadScenarioTable(const toml::table& root, std::string_view source) {
  return ReadScenario(Locator(source), root);
}

Scenario LoadScenarioToml(const std::filesystem::path& path) {
  return ParseScenarioToml(ReadInputFile(path, "scenario file"), path.string());
}

namespace {
/// The value of one table entry as TOML text, or "" if the file omits it.
std::string ValueText(const FieldSpec& f, const Scenario& s) {
  switch (f.kind) {
    case FieldKind::kString: return Quoted(*f.read_text(s));
    case FieldKind::kQuantity: return TomlFloat(*f.read_number(s));
    case FieldKind::kOptionalQuantity: return *f.read_optional(s) ? TomlFloat(**f.read_optional(s)) : "";
    case FieldKind::kPair: return fmt::format("[{}, {}]", TomlFloat(*f.read_number(s)), TomlFloat(*f.read_second(s)));
    case FieldKind::kBool: return *f.read_flag(s) ? "true" : "false";
    case FieldKind::kInteger: return fmt::format("{}", f.get_integer(s));
    case FieldKind::kEnum: return Quoted(f.enum_names.at(static_cast<size_t>(f.get_enum(s))));
    case FieldKind::kKnots: {
      std::string knots = "[\n";
      // A default-constructed profile (no knots, a = 0) has no file form with
      // zero knots; one knot at a = 0 drives identically.
      if (s.profile.knots().empty() && !s.drive_phases.empty()) return "";  // written as phases
      if (s.profile.knots().empty()) knots += "  [0.0, 0.0],\n";
      for (const AccelerationProfile::Knot& k : s.profile.knots()) {
        knots += fmt::format("  [{}, {}],\n", TomlFloat(k.time_s), TomlFloat(k.accel_mps2));
      }
      return knots + "]";
    }
    case FieldKind::kTemplate: return "";  // the profile is written as knots
    case FieldKind::kPhases: return DrivePhasesToToml(s.drive_phases);
  }
  return "";
}
}  // namespace

std::string ScenarioToToml(const Scenario& s) {
  std::string out = "# stepsynth scenario, every number in SI units (m, kg, s, rad, N).\n";
  std::string_view section;
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.Section() != section) {
      section = f.Section();
      out += fmt::format("\n[{}]\n", section);
    }
    const std::string value = ValueText(f, s);
    if (!value.empty()) {
      out += fmt::format("{} = {}\n", f.Name(), value);
    } else if (f.key == "robot.inertia") {
      out += fmt::format("# inertia: default uniform box M (L^2 + h^2) / 12 = {}\n", TomlFloat(s.robot.InertiaAboutCog()));
    } else if (f.key == "thesis.pop_theta") {
      out += "# pop_theta: default asin(step.height / robot.wheelbase)\n";
    }
  }
  return out;
}

}  // namespace stepsynth
