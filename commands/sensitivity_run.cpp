#include "commands/sensitivity_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "commands/input_error.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/scenario/scenario_schema.hpp"
#include "core/sim/result_io.hpp"
#include "core/version.hpp"
#include "io/suggest.hpp"
#include "problems/design_space.hpp"
#include "problems/phase_parameters.hpp"
#include "io/json_number.hpp"

namespace stepsynth::commands {
namespace {

/// The template of a profile (FromTemplate's arguments), if its knots are one.
struct TemplateShape {
  double accel = 0, accel_time = 0, brake = 0, brake_time = 0, after = 0;
  double after_time = std::numeric_limits<double>::infinity();
  double ramp = 0;
  AccelerationProfile ToProfile() const {
    return AccelerationProfile::FromTemplate(accel, accel_time, -brake, brake_time, after, ramp, after_time);
  }
  double* Field(const std::string& key) {
    if (key == "profile.accel") return &accel;
    if (key == "profile.accel_time") return &accel_time;
    if (key == "profile.brake") return &brake;
    if (key == "profile.brake_time") return &brake_time;
    if (key == "profile.after") return &after;
    if (key == "profile.after_time") return std::isfinite(after_time) ? &after_time : nullptr;
    return nullptr;
  }
};

std::optional<TemplateShape> TemplateOf(const AccelerationProfile& p) {
  const auto& k = p.knots();
  if (k.size() != 5 && k.size() != 7) return std::nullopt;
  TemplateShape t;
  t.accel = k[0].accel_mps2, t.accel_time = k[1].time_s;
  t.ramp = k[2].time_s - k[1].time_s;
  t.brake = -k[2].accel_mps2, t.brake_time = k[3].time_s - k[1].time_s;
  t.after = k[4].accel_mps2;
  if (k.size() == 7) t.after_time = k[5].time_s - k[3].time_s;
  try {
    const AccelerationProfile built = t.ToProfile();
    const auto& q = built.knots();
    if (q.size() != k.size()) return std::nullopt;
    for (std::size_t i = 0; i < k.size(); ++i)
      if (std::abs(q[i].time_s - k[i].time_s) > 1e-12 || std::abs(q[i].accel_mps2 - k[i].accel_mps2) > 1e-12)
        return std::nullopt;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  return t;
}

double ScaleOf(double v) { return std::abs(v) > 1e-9 ? std::abs(v) : 1e-2; }

/// The least value of a key of the field table (its range's lower end), else none.
double LowerOf(std::string_view key) {
  const FieldSpec* f = FindField(key);
  return f != nullptr && f->range.min > -1e299 ? f->range.min : -std::numeric_limits<double>::infinity();
}

SensitivityKey MakeKey(std::string key, double value, Dimension dim, std::function<void(Scenario&, double)> set,
                       bool by_default, double lower) {
  SensitivityKey k;
  k.parameter = {std::move(key), value, ScaleOf(value), std::move(set), lower};
  k.unit = SiUnit(dim);
  k.range = 0.2 * k.parameter.scale;
  k.by_default = by_default;
  return k;
}

}  // namespace

std::vector<SensitivityKey> SensitivityKeysFor(const Scenario& sc) {
  std::vector<SensitivityKey> keys;
  auto has = [&](const std::string& key) {
    return std::any_of(keys.begin(), keys.end(), [&](const SensitivityKey& k) { return k.parameter.key == key; });
  };
  // The keys a problem can free (problems/design_space.hpp), in its order.
  const std::optional<TemplateShape> shape = TemplateOf(sc.profile);
  for (const problems::ParameterInfo& info : problems::KnownParameters()) {
    if (info.field != nullptr) {
      Scenario copy = sc;
      auto field = info.field;
      // The rail's inclination is a default key of an inclined rail only: a
      // horizontal rail's default keys stay the thesis design's (the
      // accuracy tables of docs/sensitivities.md count them); --wrt
      // slider.inclination asks for it at 0.
      const bool by_default = std::string_view(info.key) != "slider.inclination" || sc.slider.inclination_rad != 0.0;
      keys.push_back(MakeKey(info.key, *field(copy), info.dimension, [field](Scenario& s, double v) { *field(s) = v; },
                             by_default, LowerOf(info.key)));
    } else if (info.level != nullptr && shape) {
      TemplateShape t = *shape;
      const std::string key = info.key;
      if (double* f = t.Field(key)) {
        keys.push_back(MakeKey(key, *f, info.dimension,
                               [t, key](Scenario& s, double v) mutable {
                                 *t.Field(key) = v;
                                 s.profile = t.ToProfile();
                               },
                               true, LowerOf(key)));
      }
    }
  }
  // A phased profile's levels, thresholds and delays (problems/phase_parameters.hpp).
  for (const DrivePhase& ph : sc.drive_phases) {
    std::vector<std::string> forms = {"phases." + ph.name + ".accel"};
    if (ph.until) {
      forms.push_back("phases." + ph.name + "." + ToString(ph.until->kind));
      forms.push_back("phases." + ph.name + ".delay");
    }
    for (const std::string& key : forms) {
      const problems::ParameterInfo* info = problems::FindPhaseParameter(key);
      if (info == nullptr) continue;
      int index = -1;
      try {
        index = problems::ResolvePhase(sc.drive_phases, key, info->phase);
      } catch (const std::invalid_argument&) {
        continue;  // e.g. a contact trigger has no threshold
      }
      const problems::PhaseMember member = info->phase;
      keys.push_back(MakeKey(key, problems::PhaseValue(sc.drive_phases[index], member), info->dimension,
                             [index, member](Scenario& s, double v) {
                               problems::SetPhaseValue(s.drive_phases, index, member, v);
                             },
                             true, member == problems::PhaseMember::kDelay ? 0.0 : -std::numeric_limits<double>::infinity()));
    }
  }
  // Any other numeric key of the robot, slider, step and initial state, on request.
  for (const FieldSpec& f : ScenarioFields()) {
    const std::string section(f.Section());
    if (f.kind != FieldKind::kQuantity || has(std::string(f.key))) continue;
    if (section != "robot" && section != "slider" && section != "step" && section != "initial" && section != "profile")
      continue;
    Scenario copy = sc;
    auto field = f.number;
    keys.push_back(MakeKey(std::string(f.key), *field(copy), f.dimension,
                           [field](Scenario& s, double v) { *field(s) = v; }, false, LowerOf(f.key)));
  }
  return keys;
}

std::vector<SensitivityKey> SelectSensitivityKeys(const Scenario& sc, const std::vector<std::string>& wrt,
                                                  const std::map<std::string, std::pair<double, double>>& bounds) {
  const std::vector<SensitivityKey> all = SensitivityKeysFor(sc);
  std::vector<SensitivityKey> chosen;
  if (wrt.empty()) {
    for (const SensitivityKey& k : all)
      if (k.by_default) chosen.push_back(k);
  } else {
    std::vector<std::string_view> names;
    for (const SensitivityKey& k : all) names.push_back(k.parameter.key);
    for (const std::string& w : wrt) {
      auto it = std::find_if(all.begin(), all.end(), [&](const SensitivityKey& k) { return k.parameter.key == w; });
      if (it == all.end()) {
        std::string known;
        for (std::string_view n : names) known += (known.empty() ? "" : ", ") + std::string(n);
        throw InputError(fmt::format("--wrt: unknown key `{}`{}; this scenario's keys: {}", w, DidYouMean(w, names),
                                     known));
      }
      if (std::none_of(chosen.begin(), chosen.end(), [&](const SensitivityKey& k) { return k.parameter.key == w; }))
        chosen.push_back(*it);
    }
  }
  for (SensitivityKey& k : chosen) {
    if (auto b = bounds.find(k.parameter.key); b != bounds.end() && b->second.second > b->second.first)
      k.range = b->second.second - b->second.first;
  }
  return chosen;
}

SensitivityRun RunSensitivities(const Scenario& scenario, std::vector<SensitivityKey> keys, bool check,
                                double check_step, const SensitivityOptions& options) {
  SensitivityRun run;
  run.keys = std::move(keys);
  run.options = options;
  std::vector<SensitivityParameter> params;
  for (const SensitivityKey& k : run.keys) params.push_back(k.parameter);
  const auto start = std::chrono::steady_clock::now();
  run.result = ComputeSensitivities(scenario, params, options);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (check) run.checks = CheckAgainstDifferences(scenario, params, run.result, check_step);
  return run;
}

namespace {

const char* OutputUnit(const std::string& name) {
  if (name == "tip_margin" || name == "nose_margin" || name == "end.theta") return "rad";
  if (name == "traction_margin") return "1";
  if (name == "end_time" || name.rfind("event.", 0) == 0) return "s";
  if (name == "end.theta_dot") return "rad/s";
  if (name == "end.x_dot" || name == "end.z_dot" || name == "end.delta_dot") return "m/s";
  if (name == "end.drive_work" || name == "end.dissipated") return "J";
  return "m";
}


nlohmann::json OutputJson(const OutputSensitivity& o, const std::vector<SensitivityKey>& keys) {
  nlohmann::json g = nlohmann::json::object();
  for (std::size_t k = 0; k < keys.size(); ++k) g[keys[k].parameter.key] = o.known ? FiniteOrNull(o.gradient[k]) : nullptr;
  nlohmann::json j = {{"value", FiniteOrNull(o.value)}, {"unit", OutputUnit(o.name)}, {"gradient", g}};
  if (!o.known) j["unknown"] = true;
  if (!o.note.empty()) j["note"] = o.note;
  return j;
}

/// Every field of SensitivityOptions, by its name there.
nlohmann::json OptionsJson(const SensitivityOptions& o) {
  return {{"relative_step", o.relative_step},
          {"time_step_s", o.time_step_s},
          {"central", o.central},
          {"replay_rtol", o.replay_rtol},
          {"route", o.route == VariationalRoute::kStepJacobians ? "step-jacobians" : "stages"},
          {"interpolation_points", o.interpolation_points},
          {"jacobian_stride", o.jacobian_stride},
          {"min_jacobian_steps", o.min_jacobian_steps},
          {"segment_scheme", o.segment_scheme == SegmentScheme::kRungeKutta4 ? "rk4" : "dormand-prince"},
          {"accel_chain_rule", o.accel_chain_rule},
          {"spring_chain_rule", o.spring_chain_rule},
          {"skip_pinned_columns", o.skip_pinned_columns},
          {"skip_unread_keys", o.skip_unread_keys},
          {"state_relative_step", o.state_relative_step}};
}

}  // namespace

nlohmann::json SensitivityRunToJson(const SensitivityRun& run, const Scenario& scenario) {
  const SensitivityResult& r = run.result;
  nlohmann::json outputs = nlohmann::json::object();
  for (const auto* list : {&r.margins, &r.events, &r.end_state})
    for (const OutputSensitivity& o : *list) outputs[o.name] = OutputJson(o, run.keys);
  nlohmann::json sequence = nlohmann::json::array();
  for (std::size_t i = 0; i < r.run.events.size(); ++i) {
    const std::string name = ToString(r.run.events[i]);
    sequence.push_back({{"index", i}, {"name", name}, {"t", r.run.events[i].t_s},
                        {"output", fmt::format("event.{}.{}", i, name)}});
  }
  nlohmann::json keys = nlohmann::json::array();
  for (const SensitivityKey& k : run.keys)
    keys.push_back({{"key", k.parameter.key}, {"value", k.parameter.value}, {"unit", k.unit}, {"range", k.range}});
  nlohmann::json j = {{"kind", "sensitivities"},
                      {"stepsynth_version", kVersion},
                      {"outcome", ToString(r.run.outcome)},
                      {"message", r.run.message},
                      {"keys", keys},
                      {"outputs", outputs},
                      {"event_sequence", sequence},
                      {"warnings", r.warnings},
                      {"seconds", run.seconds},
                      {"options", OptionsJson(run.options)},
                      {"scenario", ScenarioToJson(scenario)}};
  if (!run.checks.empty()) {
    nlohmann::json c = nlohmann::json::array();
    for (const DifferenceCheck& d : run.checks)
      c.push_back({{"output", d.output}, {"key", d.key}, {"gradient", FiniteOrNull(d.gradient)},
                   {"difference", d.difference ? FiniteOrNull(*d.difference) : nullptr}, {"spread", d.spread},
                   {"stable", d.stable}, {"relative_error", d.difference ? FiniteOrNull(d.RelativeError()) : nullptr}});
    j["check"] = c;
  }
  return j;
}

std::string SensitivityRunText(const SensitivityRun& run, const std::string& source) {
  const SensitivityResult& r = run.result;
  std::ostringstream out;
  out << fmt::format("{}: {} ({}); {} events; gradients w.r.t. {} keys in {:.3f} s\n", source,
                     ToString(r.run.outcome), r.run.message, r.run.events.size(), run.keys.size(), run.seconds);
  out << "Which key moves each margin most (per unit of the key, and across its range):\n";
  for (const OutputSensitivity& o : r.margins) {
    out << fmt::format("  {:<16} {:>11}", o.name,
                       std::isfinite(o.value) ? fmt::format("{:.5g} {}", o.value, OutputUnit(o.name)) : "none");
    if (!o.known) {
      out << "  no gradient: " << o.note << "\n";
      continue;
    }
    std::vector<std::size_t> order(run.keys.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    auto moved = [&](std::size_t k) {
      return std::isfinite(o.gradient[k]) ? std::abs(o.gradient[k] * run.keys[k].range) : -1.0;
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return moved(a) > moved(b); });
    for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()); ++i) {
      const std::size_t k = order[i];
      out << fmt::format("  {}{} {:+.3g} {}/{} ({:+.3g} over {:.3g} {})", i == 0 ? "" : "; ", run.keys[k].parameter.key,
                         o.gradient[k], OutputUnit(o.name), run.keys[k].unit, o.gradient[k] * run.keys[k].range,
                         run.keys[k].range, run.keys[k].unit);
    }
    out << "\n";
  }
  for (const std::string& w : r.warnings) out << "  warning: " << w << "\n";
  if (!run.checks.empty()) {
    std::vector<double> errs;
    long unstable = 0, absolute = 0, disagree = 0;
    for (const DifferenceCheck& c : run.checks) {
      if (!c.stable) {
        ++unstable;
        continue;
      }
      if (std::isfinite(c.RelativeError())) errs.push_back(c.RelativeError());
      else ++absolute;
      if (!c.Agrees(2e-3)) ++disagree;
    }
    std::sort(errs.begin(), errs.end());
    if (errs.empty() && absolute == 0) {
      out << fmt::format("Check against central differences: no stable difference ({} unstable)\n", unstable);
    } else {
      out << fmt::format("Check against central differences: {} stable with |d| >= {:g}: relative error median {:.2g}, "
                         "worst {:.2g}; {} near 0 (absolute); {} disagree beyond 2e-3 + {:g}; {} not stable (the "
                         "sequence changes or the two steps disagree)\n",
                         errs.size(), 100 * kAbsoluteFloor, errs.empty() ? 0.0 : errs[errs.size() / 2], errs.empty() ? 0.0 : errs.back(), absolute, disagree,
                         kAbsoluteFloor, unstable);
      std::vector<const DifferenceCheck*> worst;
      for (const DifferenceCheck& c : run.checks)
        if (c.stable && std::isfinite(c.RelativeError())) worst.push_back(&c);
      std::sort(worst.begin(), worst.end(),
                [](auto* a, auto* b) { return a->RelativeError() > b->RelativeError(); });
      for (std::size_t i = 0; i < std::min<std::size_t>(5, worst.size()); ++i)
        out << fmt::format("  {:<28} by {:<20} gradient {:+.6e}  difference {:+.6e} (+- {:.1e})\n",
                           worst[i]->output, worst[i]->key, worst[i]->gradient, *worst[i]->difference,
                           worst[i]->spread);
    }
  }
  return out.str();
}

}  // namespace stepsynth::commands
