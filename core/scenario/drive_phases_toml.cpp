#include "core/scenario/drive_phases_toml.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth {
namespace {

struct KindKey {
  TriggerKind kind;
  Dimension dimension;  ///< of the threshold and the noise
};
/// The trigger keys of `until`, by their ToString(TriggerKind) names.
const std::vector<KindKey>& ContinuousKinds() {
  static const std::vector<KindKey> k = {
      {TriggerKind::kElapsed, Dimension::kTime},           {TriggerKind::kPitchAbove, Dimension::kAngle},
      {TriggerKind::kPitchBelow, Dimension::kAngle},       {TriggerKind::kPitchRateAbove, Dimension::kAngularSpeed},
      {TriggerKind::kPitchRateBelow, Dimension::kAngularSpeed}, {TriggerKind::kRangeBelow, Dimension::kLength},
      {TriggerKind::kEncoderDistance, Dimension::kLength}};
  return k;
}
const std::vector<TriggerKind> kContactKinds = {TriggerKind::kFrontTouchdown, TriggerKind::kRearTouchdown,
                                                TriggerKind::kFrontLiftoff, TriggerKind::kRearLiftoff};


Trigger ReadTrigger(const Locator& loc, const toml::table& t, const std::string& name) {
  std::vector<std::string_view> allowed = {"delay", "noise", "contact"};
  for (const KindKey& k : ContinuousKinds()) allowed.push_back(ToString(k.kind));
  const Section sec(loc, &t, name, allowed);
  Trigger tr;
  int given = 0;
  Dimension noise_dim = Dimension::kTime;
  for (const KindKey& k : ContinuousKinds()) {
    if (!sec.Has(ToString(k.kind))) continue;
    ++given;
    tr.kind = k.kind;
    tr.threshold = sec.RequiredQuantity(ToString(k.kind), k.dimension);
    noise_dim = k.dimension;
  }
  if (sec.Has("contact")) {
    ++given;
    std::vector<std::string> names;
    for (TriggerKind k : kContactKinds) names.emplace_back(ToString(k));
    tr.kind = kContactKinds.at(static_cast<size_t>(sec.Choice("contact", names, 0)));
  }
  if (given != 1) {
    std::string list;
    for (std::string_view a : allowed)
      if (a != "delay" && a != "noise") list += (list.empty() ? "" : ", ") + std::string(a);
    loc.Fail(&t, fmt::format("{}: give exactly one trigger ({}), got {}", name, list, given));
  }
  tr.delay_s = sec.Quantity("delay", Dimension::kTime, 0.0);
  tr.noise = sec.Quantity("noise", noise_dim, 0.0);
  return tr;
}

AccelerationProfile ReadLevel(const Locator& loc, const Section& sec) {
  if (sec.Has("accel") == sec.Has("knots"))
    loc.Fail(sec.table(), fmt::format("{}: give accel (a level) or knots ([[t, a], ...] from the phase start), "
                                      "exactly one", sec.Key("accel")));
  if (sec.Has("accel")) return AccelerationProfile({{0.0, sec.RequiredQuantity("accel", Dimension::kAcceleration)}});
  const toml::array* a = sec.Find("knots")->as_array();
  if (a == nullptr) loc.Fail(sec.Find("knots"), fmt::format("{}: expected [[t, a], ...]", sec.Key("knots")));
  std::vector<AccelerationProfile::Knot> knots;
  for (size_t i = 0; i < a->size(); ++i) {
    const toml::array* pair = a->get(i)->as_array();
    const std::string key = fmt::format("{}[{}]", sec.Key("knots"), i);
    if (pair == nullptr || pair->size() != 2) loc.Fail(a->get(i), key + ": expected a pair [time, acceleration]");
    knots.push_back({QuantityOf(loc, *pair->get(0), Dimension::kTime, key + "[0]"),
                     QuantityOf(loc, *pair->get(1), Dimension::kAcceleration, key + "[1]")});
  }
  try {
    return AccelerationProfile(std::move(knots));
  } catch (const std::invalid_argument& e) {
    loc.Fail(sec.Find("knots"), fmt::format("{}: {}", sec.Key("knots"), e.what()));
  }
}

}  // namespace

std::vector<DrivePhase> ReadDrivePhases(const Locator& loc, const toml::node& node) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->empty())
    loc.Fail(&node, "profile.phases: expected a non-empty array of tables ([[profile.phases]])");
  std::vector<DrivePhase> out;
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string name = fmt::format("profile.phases[{}]", i);
    const toml::table* t = a->get(i)->as_table();
    if (t == nullptr) loc.Fail(a->get(i), name + ": expected a table {name = ..., accel = ..., until = {...}}");
    const Section sec(loc, t, name, {"name", "accel", "knots", "until", "timeout"});
    DrivePhase p;
    p.name = sec.String("name").value_or("");
    p.level = ReadLevel(loc, sec);
    if (sec.Has("until")) {
      const toml::table* u = sec.Find("until")->as_table();
      if (u == nullptr) loc.Fail(sec.Find("until"), name + ".until: expected a table {pitch_above = \"10 deg\", ...}");
      p.until = ReadTrigger(loc, *u, name + ".until");
    }
    p.timeout_s = sec.Quantity("timeout", Dimension::kTime, std::numeric_limits<double>::infinity());
    out.push_back(std::move(p));
  }
  return out;
}

std::string DrivePhasesToToml(const std::vector<DrivePhase>& phases) {
  if (phases.empty()) return "";
  std::string out = "[\n";
  for (const DrivePhase& p : phases) {
    std::string knots;
    for (const auto& k : p.level.knots()) knots += fmt::format("{}[{}, {}]", knots.empty() ? "" : ", ", TomlFloat(k.time_s), TomlFloat(k.accel_mps2));
    std::string name;
    for (char c : p.name) name += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    std::string line = fmt::format("  {{name = \"{}\", knots = [{}]", name, knots);
    if (p.until) {
      const Trigger& tr = *p.until;
      const std::string what = IsContactTrigger(tr.kind) ? fmt::format("contact = \"{}\"", ToString(tr.kind))
                                                         : fmt::format("{} = {}", ToString(tr.kind), TomlFloat(tr.threshold));
      line += fmt::format(", until = {{{}, delay = {}, noise = {}}}", what, TomlFloat(tr.delay_s), TomlFloat(tr.noise));
    }
    if (std::isfinite(p.timeout_s)) line += fmt::format(", timeout = {}", TomlFloat(p.timeout_s));
    out += line + "},\n";
  }
  return out + "]";
}

nlohmann::json DrivePhasesToJson(const std::vector<DrivePhase>& phases) {
  nlohmann::json out = nlohmann::json::array();
  for (const DrivePhase& p : phases) {
    nlohmann::json j = {{"name", p.name}};
    j["knots"] = nlohmann::json::array();
    for (const auto& k : p.level.knots()) j["knots"].push_back({k.time_s, k.accel_mps2});
    if (p.until) {
      const Trigger& tr = *p.until;
      j["until"] = {{"kind", ToString(tr.kind)}, {"delay", tr.delay_s}, {"noise", tr.noise}};
      if (!IsContactTrigger(tr.kind)) j["until"]["threshold"] = tr.threshold;
    }
    j["timeout"] = std::isfinite(p.timeout_s) ? nlohmann::json(p.timeout_s) : nlohmann::json(nullptr);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace stepsynth
