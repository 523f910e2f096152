#include "problems/problem_spec.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/scenario_toml.hpp"
#include "core/units.hpp"

namespace stepsynth::problems {

const char* ToString(Question q) { return q == Question::kShortestSlider ? "shortest-slider" : "min-accel"; }
const char* ToString(Strategy s) { return s == Strategy::kSynthesis ? "synthesis" : "backend"; }

namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: {}: {}", source, key, what));
}

double Quantity(const toml::node& n, Dimension dim, const std::string& key, const std::string& source) {
  try {
    if (const auto* s = n.as_string()) return ParseQuantity(s->get(), dim, key);
    if (const auto* f = n.as_floating_point()) return CheckFinite(f->get(), key);
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source, e.what()));
  }
  Fail(source, key, fmt::format("expected a number or a string with a {} unit", ToString(dim)));
}

void CheckKeys(const toml::table& t, const std::string& section, const std::set<std::string>& allowed,
               const std::string& source) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(source, section.empty() ? key : section + "." + key, "unknown key; allowed: " + list);
    }
  }
}

double CurrentValue(const Scenario& base, const std::string& key) {
  if (key == "slider.mass") return base.slider.mass_kg;
  if (key == "slider.stiffness") return base.slider.stiffness_npm;
  if (key == "slider.damping") return base.slider.damping_nspm;
  if (key == "slider.rest") return base.slider.rest_m;
  if (key == "slider.height") return base.slider.height_m;
  if (key == "profile.start_speed") return base.start_speed_mps;
  if (key == "step.gap") return base.step.gap_m;
  return NAN;  // profile levels: no value in a general base profile
}

}  // namespace

ProblemSpec LoadProblemToml(const std::filesystem::path& path, Question question) {
  const std::string source = path.string();
  toml::table root;
  try {
    root = toml::parse_file(source);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not a valid TOML file: {}", source, e.description()));
  }
  CheckKeys(root, "", {"name", "base", "step_height", "requirements", "variables", "solver", "objective"}, source);
  ProblemSpec spec;
  spec.question = question;
  spec.objective = question == Question::kShortestSlider ? Objective::kSliderHeight : Objective::kPeakAccel;
  spec.name = root["name"].value_or(std::string(path.stem().string()));
  const auto base = root["base"].value<std::string>();
  if (!base) Fail(source, "base", "missing: the scenario file with the robot and the step (a path relative to this file)");
  spec.base_path = *base;
  spec.base = LoadScenarioToml(path.parent_path() / *base);
  if (const toml::node* n = root.get("step_height")) {
    spec.base.step.height_m = Quantity(*n, Dimension::kLength, "step_height", source);
    try {
      Validate(spec.base);
    } catch (const std::invalid_argument& e) {
      Fail(source, "step_height", e.what());
    }
  }

  // Requirements.
  Requirements& req = spec.requirements;
  if (const toml::table* t = root["requirements"].as_table()) {
    CheckKeys(*t, "requirements", {"climb_margin", "accel_limit", "brake_limit", "rail_length", "traction"}, source);
    if (auto* n = t->get("climb_margin")) req.climb_margin_m = Quantity(*n, Dimension::kLength, "requirements.climb_margin", source);
    if (auto* n = t->get("accel_limit")) req.accel_limit_mps2 = Quantity(*n, Dimension::kAcceleration, "requirements.accel_limit", source);
    if (auto* n = t->get("brake_limit")) req.brake_limit_mps2 = Quantity(*n, Dimension::kAcceleration, "requirements.brake_limit", source);
    if (auto* n = t->get("rail_length")) req.rail_length_m = Quantity(*n, Dimension::kLength, "requirements.rail_length", source);
    if (auto* n = t->get("traction")) {
      if (!n->is_boolean()) Fail(source, "requirements.traction", "expected true or false");
      req.traction = n->as_boolean()->get();
    }
  }
  if (req.climb_margin_m < 0) Fail(source, "requirements.climb_margin", "must be >= 0");
  if (!(req.accel_limit_mps2 > 0)) Fail(source, "requirements.accel_limit", "must be > 0");
  if (!(req.brake_limit_mps2 > 0)) Fail(source, "requirements.brake_limit", "must be > 0");
  if (req.rail_length_m < 0) Fail(source, "requirements.rail_length", "must be >= 0 (0: keep the base scenario's rail)");

  // Design parameters.
  const toml::table* vars = root["variables"].as_table();
  if (!vars || vars->empty()) Fail(source, "variables", "missing: at least one free design parameter");
  for (const auto& [k, node] : *vars) {
    const std::string key(k.str());
    const ParameterInfo* info = FindParameter(key);
    if (!info) {
      std::string list;
      for (const ParameterInfo& p : KnownParameters()) list += (list.empty() ? "" : ", ") + std::string(p.key);
      Fail(source, "variables." + key, "unknown design parameter; allowed: " + list);
    }
    const std::string full = "variables." + key;
    DesignParameter p;
    p.key = key;
    if (const toml::array* a = node.as_array()) {
      if (a->size() < 2 || a->size() > 3) Fail(source, full, "expected [lower, upper] or [lower, upper, initial], or a single value (fixed)");
      p.lower = Quantity(*a->get(0), info->dimension, full, source);
      p.upper = Quantity(*a->get(1), info->dimension, full, source);
      if (!(p.lower < p.upper)) Fail(source, full, fmt::format("lower bound {} must be below the upper bound {}", p.lower, p.upper));
      if (a->size() == 3) {
        p.initial = Quantity(*a->get(2), info->dimension, full, source);
      } else {
        p.initial = CurrentValue(spec.base, key);
        if (std::isnan(p.initial)) Fail(source, full, "a profile level needs an initial value: [lower, upper, initial]");
      }
      if (p.initial < p.lower || p.initial > p.upper)
        Fail(source, full, fmt::format("initial value {} outside [{}, {}]", p.initial, p.lower, p.upper));
    } else {
      p.initial = p.lower = p.upper = Quantity(node, info->dimension, full, source);
    }
    spec.parameters.push_back(p);
  }
  // The acceleration limits bound the profile's levels.
  for (DesignParameter& p : spec.parameters) {
    auto clip = [&](double lo, double hi) {
      if (p.lower < lo - 1e-12 || p.upper > hi + 1e-12)
        Fail(source, "variables." + p.key,
             fmt::format("[{:.4g}, {:.4g}] m/s^2 exceeds the requirements' limits [{:.4g}, {:.4g}] m/s^2", p.lower,
                         p.upper, lo, hi));
    };
    if (p.key == "profile.accel") clip(0.0, req.accel_limit_mps2);
    if (p.key == "profile.brake") clip(0.0, req.brake_limit_mps2);
    if (p.key == "profile.reaccel") clip(-req.brake_limit_mps2, req.accel_limit_mps2);
    if ((p.key.find("_time") != std::string::npos || p.key == "slider.mass" || p.key == "slider.height") && p.lower < 0)
      Fail(source, "variables." + p.key, "must be >= 0");
  }
  bool any_profile = false, all_profile = true;
  for (const char* key : {"profile.accel", "profile.accel_time", "profile.brake", "profile.brake_time",
                          "profile.reaccel", "profile.reaccel_time"}) {
    const bool has = std::any_of(spec.parameters.begin(), spec.parameters.end(), [&](auto& p) { return p.key == key; });
    any_profile |= has;
    all_profile &= has;
  }
  if (any_profile && !all_profile)
    Fail(source, "variables", "the profile template needs all six of profile.accel, accel_time, brake, brake_time, reaccel, reaccel_time (fixed or free)");
  if (question == Question::kMinAccel && !any_profile)
    Fail(source, "variables", "min-accel moves the profile: give the six profile.* parameters");

  if (const toml::table* t = root["objective"].as_table()) {
    CheckKeys(*t, "objective", {"kind"}, source);
    const std::string kind = (*t)["kind"].value_or(std::string("peak"));
    if (question != Question::kMinAccel) Fail(source, "objective", "only min-accel has a choice of objective");
    if (kind == "peak") spec.objective = Objective::kPeakAccel;
    else if (kind == "squared") spec.objective = Objective::kAccelSquared;
    else Fail(source, "objective.kind", "\"" + kind + "\": allowed: peak, squared");
  }

  // Solver options.
  optimize::Options& o = spec.solver;
  if (const toml::table* t = root["solver"].as_table()) {
    CheckKeys(*t, "solver", {"backend", "algorithm", "local_algorithm", "polish", "max_evaluations", "max_time", "starts",
                             "seed", "threads", "xtol_rel", "ipopt_max_iterations", "strategy", "landing"}, source);
    if (const toml::array* l = (*t)["landing"].as_array()) {
      if (l->size() != 2) Fail(source, "solver.landing", "expected [lower, upper]: where the front wheel lands past the riser");
      spec.synthesis.landing_m = {Quantity(*l->get(0), Dimension::kLength, "solver.landing", source),
                                  Quantity(*l->get(1), Dimension::kLength, "solver.landing", source)};
      if (!(spec.synthesis.landing_m.first < spec.synthesis.landing_m.second))
        Fail(source, "solver.landing", "lower must be below upper");
      if (std::none_of(spec.parameters.begin(), spec.parameters.end(), [](auto& p) { return p.key == "step.gap" && p.free(); }))
        Fail(source, "solver.landing", "needs step.gap free in [variables] (its bounds bound the gap that follows)");
    } else if (t->contains("landing")) {
      Fail(source, "solver.landing", "expected [lower, upper] (lengths)");
    }
    const std::string strategy = (*t)["strategy"].value_or(std::string("synthesis"));
    if (strategy == "synthesis") spec.strategy = Strategy::kSynthesis;
    else if (strategy == "backend") spec.strategy = Strategy::kBackend;
    else Fail(source, "solver.strategy", "\"" + strategy + "\": allowed: synthesis, backend");
    const std::string backend = (*t)["backend"].value_or(std::string("nlopt"));
    if (backend == "nlopt") o.backend = optimize::Backend::kNlopt;
    else if (backend == "ipopt") o.backend = optimize::Backend::kIpopt;
    else Fail(source, "solver.backend", "\"" + backend + "\": allowed: nlopt, ipopt");
    o.algorithm = (*t)["algorithm"].value_or(o.algorithm);
    o.local_algorithm = (*t)["local_algorithm"].value_or(o.local_algorithm);
    o.polish = (*t)["polish"].value_or(o.polish);
    o.max_evaluations = static_cast<int>((*t)["max_evaluations"].value_or<int64_t>(o.max_evaluations));
    o.max_time_s = (*t)["max_time"].value_or(o.max_time_s);
    o.starts = static_cast<int>((*t)["starts"].value_or<int64_t>(o.starts));
    o.seed = static_cast<unsigned>((*t)["seed"].value_or<int64_t>(o.seed));
    o.threads = static_cast<int>((*t)["threads"].value_or<int64_t>(o.threads));
    o.xtol_rel = (*t)["xtol_rel"].value_or(o.xtol_rel);
    o.ipopt_max_iterations = static_cast<int>((*t)["ipopt_max_iterations"].value_or<int64_t>(o.ipopt_max_iterations));
  }
  std::string error;
  if (!o.IsValid(&error)) Fail(source, "solver", error);
  return spec;
}

}  // namespace stepsynth::problems
