#include "problems/problem_spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "core/scenario/scenario_schema.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "io/suggest.hpp"
#include "io/toml_reader.hpp"
#include "io/unit_system.hpp"
#include "io/units.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::problems {

const char* ToString(Question q) {
  switch (q) {
    case Question::kShortestSlider: return "shortest-slider";
    case Question::kMinAccel: return "min-accel";
    case Question::kTallestStep: return "tallest-step";
  }
  return "?";
}
const char* ToString(Strategy s) { return s == Strategy::kSynthesis ? "synthesis" : "backend"; }

namespace {

/// A quantity of `sec` within [min, max] (closed), else an error at its node.
void Bounded(const Section& sec, std::string_view key, Dimension dim, double min, double max, double* out,
             std::string_view why = "") {
  const toml::node* n = sec.Find(key);
  if (n == nullptr) return;
  const double v = QuantityOf(sec.locator(), *n, dim, sec.Key(key));
  if (!(v >= min && v <= max)) {
    sec.locator().Fail(n, fmt::format("{} = {:.6g} {}: must be in [{:.6g}, {:.6g}] {}{}", sec.Key(key), v,
                                      SiUnit(dim), min, max, SiUnit(dim), why));
  }
  *out = v;
}

void ReadRobust(const Section& t, RobustRequirement& robust) {
  if (const toml::node* n = t.Find("success_probability")) {
    robust.success_probability = t.Number("success_probability", robust.success_probability);
    if (!(robust.success_probability >= 0.0 && robust.success_probability < 1.0))
      t.locator().Fail(n, fmt::format("requirements.success_probability = {:.6g}: must be in [0, 1) (0: the nominal design only)",
                                      robust.success_probability));
  }
  robust.search_samples = t.Integer("robust_samples", robust.search_samples, 8, 100000);
  robust.verification_samples = t.Integer("verification_samples", robust.verification_samples, 100, 10000000);
  robust.engine_samples = t.Integer("mujoco_samples", robust.engine_samples, 0, 100000);
  Bounded(t, "robust_climb_margin", Dimension::kLength, -1.0, 1.0, &robust.counting.min_climb_margin_m,
          " (-1 m: no condition on it)");
  Bounded(t, "robust_front_clearance", Dimension::kLength, -1.0, 1.0, &robust.counting.min_front_clearance_m,
          " (-1 m: every sampled climb counts)");
  if (const toml::node* n = t.Find("mujoco_allowance")) {
    robust.engine_allowance = t.Number("mujoco_allowance", robust.engine_allowance);
    if (!(robust.engine_allowance >= 0.0 && robust.engine_allowance <= 1.0))
      t.locator().Fail(n, fmt::format("requirements.mujoco_allowance = {:.6g}: must be in [0, 1]", robust.engine_allowance));
  }
}

void ReadRequirements(const Section& top, Requirements& req, RobustRequirement& robust) {
  const Section t(top.locator(), top.SubTable("requirements"), "requirements",
                  {"climb_margin", "accel_limit", "brake_limit", "rail_length", "traction", "success_probability",
                   "robust_samples", "verification_samples", "mujoco_samples", "mujoco_allowance",
                   "robust_climb_margin", "robust_front_clearance"});
  // Ranges: a requirement beyond these would overflow the normalised constraints.
  Bounded(t, "climb_margin", Dimension::kLength, 0.0, 1.0, &req.climb_margin_m);
  const double g = kStandardGravity;
  for (auto [key, out] : {std::pair{"accel_limit", &req.accel_limit_mps2}, std::pair{"brake_limit", &req.brake_limit_mps2}}) {
    Bounded(t, key, Dimension::kAcceleration, 0.0, 100.0 * g, out);
    if (!(*out > 0.0)) t.locator().Fail(t.Find(key), fmt::format("requirements.{}: must be > 0", key));
  }
  Bounded(t, "rail_length", Dimension::kLength, 0.0, 100.0, &req.rail_length_m, " (0: keep the base scenario's rail)");
  req.traction = t.Bool("traction", req.traction);
  ReadRobust(t, robust);
}

/// The value of a parameter in the base scenario (NaN for a profile level:
/// a general base profile has none). A phase parameter is checked against
/// the base scenario's phases here, so that a wrong one is an error at its key.
double CurrentValue(const Locator& loc, const toml::node& node, const Scenario& base, const std::string& key,
                    const ParameterInfo& info) {
  if (info.phase != PhaseMember::kNone) {
    if (base.drive_phases.empty())
      loc.Fail(&node, "variables." + key + ": the base scenario has no phased profile (profile.phases)");
    try {
      return PhaseValue(base.drive_phases[ResolvePhase(base.drive_phases, key, info.phase)], info.phase);
    } catch (const std::invalid_argument& e) {
      loc.Fail(&node, std::string("variables.") + e.what());
    }
  }
  if (info.field == nullptr) return NAN;
  return *info.field(const_cast<Scenario&>(base));
}

std::vector<DesignParameter> ReadVariables(const Section& top, const Scenario& base) {
  const toml::table* vars = top.SubTable("variables");
  if (!vars || vars->empty()) top.locator().Fail(vars, "variables: missing: at least one free design parameter");
  const Locator& loc = top.locator();
  std::vector<DesignParameter> out;
  for (const auto& [k, node] : *vars) {
    const std::string key(k.str());
    const std::string full = "variables." + key;
    if (const char* renamed = RenamedParameter(key))
      loc.Fail(k.source(), fmt::format("{}: renamed {}, the name scenario files use; write \"{}\"", full, renamed,
                                       renamed));
    const ParameterInfo* info = FindParameter(key);
    if (!info) {
      std::string list;
      std::vector<std::string_view> keys;
      for (const ParameterInfo& p : KnownParameters()) {
        list += (list.empty() ? "" : ", ") + std::string(p.key);
        keys.push_back(p.key);
      }
      list += std::string(", ") + PhaseParameterForms();
      loc.Fail(k.source(), full + ": unknown design parameter" + DidYouMean(key, keys) + "; allowed: " + list);
    }
    DesignParameter p;
    p.key = key;
    const double current = CurrentValue(loc, node, base, key, *info);
    if (const toml::array* a = node.as_array()) {
      if (a->size() < 2 || a->size() > 3)
        loc.Fail(&node, full + ": expected [lower, upper] or [lower, upper, initial], or a single value (fixed)");
      p.lower = QuantityOf(loc, *a->get(0), info->dimension, full + "[0]");
      p.upper = QuantityOf(loc, *a->get(1), info->dimension, full + "[1]");
      if (!(p.lower < p.upper))
        loc.Fail(&node, fmt::format("{}: lower bound {} must be below the upper bound {}", full, p.lower, p.upper));
      if (a->size() == 3) {
        p.initial = QuantityOf(loc, *a->get(2), info->dimension, full + "[2]");
      } else {
        p.initial = current;
        if (std::isnan(p.initial)) loc.Fail(&node, full + ": a profile level needs an initial value: [lower, upper, initial]");
      }
      if (p.initial < p.lower || p.initial > p.upper)
        loc.Fail(&node, fmt::format("{}: initial value {} outside [{}, {}]", full, p.initial, p.lower, p.upper));
    } else {
      p.initial = p.lower = p.upper = QuantityOf(loc, node, info->dimension, full);
    }
    out.push_back(p);
  }
  return out;
}

void CheckVariables(const Section& top, const ProblemSpec& spec) {
  const Locator& loc = top.locator();
  const toml::table* vars = top.SubTable("variables");
  const Requirements& req = spec.requirements;
  // The acceleration limits bound the profile's levels (brake: a magnitude, as in scenario files).
  for (const DesignParameter& p : spec.parameters) {
    const toml::node* at = vars->get(p.key);
    auto clip = [&](double lo, double hi) {
      if (p.lower < lo - 1e-12 || p.upper > hi + 1e-12)
        loc.Fail(at, fmt::format("variables.{}: [{:.4g}, {:.4g}] m/s^2 exceeds the requirements' limits [{:.4g}, "
                                 "{:.4g}] m/s^2{}",
                                 p.key, p.lower, p.upper, lo, hi,
                                 p.key == "profile.brake" ? " (brake is a magnitude, >= 0)" : ""));
    };
    if (p.key == "profile.accel") clip(0.0, req.accel_limit_mps2);
    if (p.key == "profile.brake") clip(0.0, req.brake_limit_mps2);
    if (p.key == "profile.after") clip(-req.brake_limit_mps2, req.accel_limit_mps2);
    if (const ParameterInfo* info = FindParameter(p.key); info && info->phase == PhaseMember::kLevel)
      clip(-req.brake_limit_mps2, req.accel_limit_mps2);
    // A scenario-file key's bounds lie in its range in the schema (the one
    // source of it); the template's and the phases' times are durations.
    if (const FieldSpec* f = FindField(p.key); f != nullptr && f->kind == FieldKind::kQuantity) {
      for (double v : {p.lower, p.upper})
        if (!f->range.Contains(v))
          loc.Fail(at, fmt::format("variables.{}: bound {:.6g} {}: {}", p.key, v, SiUnit(f->dimension),
                                   RangeRequirement(f->range, v, SiUnit(f->dimension))));
    } else if (p.key.find("_time") != std::string::npos && p.lower < 0) {
      loc.Fail(at, "variables." + p.key + ": must be >= 0");
    }
  }
  bool any_profile = false, all_profile = true;
  for (const std::string& key : ProfileParameterKeys()) {
    const bool has = std::any_of(spec.parameters.begin(), spec.parameters.end(), [&](auto& p) { return p.key == key; });
    any_profile |= has;
    all_profile &= has;
  }
  if (any_profile && !all_profile)
    loc.Fail(vars, fmt::format("variables: the profile template needs all six of {} (fixed or free)",
                               fmt::join(ProfileParameterKeys(), ", ")));
  const bool any_phase_level = std::any_of(spec.parameters.begin(), spec.parameters.end(), [](auto& p) {
    const ParameterInfo* info = FindParameter(p.key);
    return info && info->phase == PhaseMember::kLevel && p.free();
  });
  if (spec.question == Question::kMinAccel && !any_profile && !any_phase_level)
    loc.Fail(vars, "variables: min-accel moves the profile: give the six profile.* parameters, or free "
                   "phases.<name>.accel levels of a phased base profile");
  if (any_profile && !spec.base.drive_phases.empty())
    loc.Fail(vars, "variables: the profile.* template parameters replace the profile: the base scenario's "
                   "profile.phases would be lost; move phases.<name>.* parameters instead");
  if (spec.question == Question::kTallestStep &&
      std::none_of(spec.parameters.begin(), spec.parameters.end(), [](auto& p) { return p.key == "step.height" && p.free(); }))
    loc.Fail(vars, "variables: tallest-step maximises the step height: give \"step.height\" a range [lower, upper] "
                   "(from robot.wheel_radius up)");
  if (std::none_of(spec.parameters.begin(), spec.parameters.end(), [](auto& p) { return p.free(); }))
    loc.Fail(vars, "variables: every design parameter is fixed; give at least one a range [lower, upper]");
}

void ReadObjective(const Section& top, ProblemSpec& spec) {
  const toml::table* table = top.SubTable("objective");
  if (table == nullptr) return;
  const Section t(top.locator(), table, "objective", {"kind"});
  if (spec.question != Question::kMinAccel) top.locator().Fail(table, "objective: only min-accel has a choice of objective");
  const int kind = t.Choice("kind", {"peak", "squared"}, 0);
  spec.objective = kind == 0 ? Objective::kPeakAccel : Objective::kAccelSquared;
}

/// solver.landing = [lower, upper]: where the front wheel lands past the riser
/// (problems/gap_parametrisation.hpp); the gap follows from it.
void ReadLanding(const Section& t, ProblemSpec& spec) {
  const toml::node* n = t.Find("landing");
  if (n == nullptr) return;
  const toml::array* l = n->as_array();
  if (l == nullptr || l->size() != 2)
    t.locator().Fail(n, "solver.landing: expected [lower, upper] (lengths): where the front wheel lands past the riser");
  spec.synthesis.landing_m = {QuantityOf(t.locator(), *l->get(0), Dimension::kLength, "solver.landing[0]"),
                              QuantityOf(t.locator(), *l->get(1), Dimension::kLength, "solver.landing[1]")};
  if (!(spec.synthesis.landing_m.first < spec.synthesis.landing_m.second))
    t.locator().Fail(n, "solver.landing: lower must be below upper");
  if (std::none_of(spec.parameters.begin(), spec.parameters.end(), [](auto& p) { return p.key == "step.gap" && p.free(); }))
    t.locator().Fail(n, "solver.landing: needs step.gap free in [variables] (its bounds bound the gap that follows)");
}

/// solver.polish: "gradient" | "ipopt" | "mma" | "cobyla", the synthesis's
/// local polish (SynthesisOptions::polish, default "gradient"); or true |
/// false, the backend strategy's polish after a global NLopt method (Options::polish).
void ReadPolish(const Section& t, ProblemSpec& spec) {
  const toml::node* n = t.Find("polish");
  if (n == nullptr) return;
  if (const auto* b = n->as_boolean()) {
    spec.solver.polish = b->get();
    return;
  }
  const auto* str = n->as_string();
  const std::optional<PolishMethod> method = str ? PolishMethodNamed(str->get()) : std::nullopt;
  if (!method)
    t.locator().Fail(n, fmt::format("solver.polish = {}: must be {} (the synthesis's polish: \"gradient\", the default, "
                                    "is SLSQP on the climb's exact gradients, \"ipopt\" Ipopt and \"mma\" MMA on them, "
                                    "\"cobyla\" COBYLA), or true / false (the backend strategy's polish after a global method)",
                                    str ? "\"" + str->get() + "\"" : std::string("a non-string value"),
                                    PolishMethodChoices()));
  spec.synthesis.polish = *method;
}

/// solver.max_evaluations when the file gives none, for a nominal question
/// (success_probability = 0): the synthesis's evaluations in all, chosen so
/// that the default 0.5 g problem takes about the 120 s of the former time
/// budget on an idle 2-core machine (docs/robustness.md, "A budget of counts"). A
/// robust question has no cap in all (kUnboundedEvaluations): its stages end
/// by their own counts (ProblemSpec::robust_synthesis).
constexpr long kDefaultNominalEvaluations = 250000;
/// solver.max_time when the file gives none, s: a safety cap, not the budget,
/// 16 times what the counts take on an idle machine (about 450 s robust): the
/// project's shared 2 cores run at load 10-15 (a robust run there took six
/// times its idle time, so 1800 s cut stage 3 short: docs/robustness.md, "A
/// budget of counts"). A search it ends says so and is not reproducible.
constexpr double kDefaultMaxTimeCap = 7200.0;

void ReadSolver(const Section& top, ProblemSpec& spec) {
  optimize::Options& o = spec.solver;
  const Section t(top.locator(), top.SubTable("solver"), "solver",
                  {"backend", "algorithm", "local_algorithm", "polish", "max_evaluations", "max_time", "starts", "seed",
                   "threads", "xtol_rel", "ipopt_max_iterations", "strategy", "landing", "search_integrator",
                   "search_rail_friction", "search_rtol", "confirm_with_mujoco"});
  const int strategy = t.Choice("strategy", {"synthesis", "backend"}, spec.strategy == Strategy::kSynthesis ? 0 : 1);
  spec.strategy = strategy == 0 ? Strategy::kSynthesis : Strategy::kBackend;
  ReadLanding(t, spec);
  const int search = t.Choice("search_integrator", {"tsit5", "dopri5", "cvode", "scenario"}, 0);
  spec.search_integrator = search == 0   ? std::optional(IntegratorKind::kTsit5)
                           : search == 1 ? std::optional(IntegratorKind::kDopri5)
                           : search == 2 ? std::optional(IntegratorKind::kCvode)
                                         : std::nullopt;
  const int friction = t.Choice("search_rail_friction", {"coulomb", "smooth", "scenario"}, 0);
  spec.search_rail_friction = friction == 0   ? std::optional(RailFriction::kCoulomb)
                              : friction == 1 ? std::optional(RailFriction::kSmooth)
                                              : std::nullopt;
  if (const toml::node* n = t.Find("search_rtol")) {
    const double rtol = t.Number("search_rtol", 0.0);
    if (!(rtol == 0.0 || (rtol >= 1e-12 && rtol <= 1e-3)))
      t.locator().Fail(n, fmt::format("solver.search_rtol = {:.6g}: must be 0 (the design's own) or in [1e-12, 1e-3]", rtol));
    spec.search_rtol = rtol == 0.0 ? std::nullopt : std::optional(rtol);
  }
  const int backend = t.Choice("backend", {"nlopt", "ipopt"}, o.backend == optimize::Backend::kNlopt ? 0 : 1);
  o.backend = backend == 0 ? optimize::Backend::kNlopt : optimize::Backend::kIpopt;
  o.algorithm = t.String("algorithm").value_or(o.algorithm);
  o.local_algorithm = t.String("local_algorithm").value_or(o.local_algorithm);
  ReadPolish(t, spec);
  // Integers are range-checked before narrowing (no wrap-around).
  // The budget is counted (a default answer depends on the seed, not on the
  // machine's load): a nominal question's in evaluations, a robust one's in
  // its stages' counts; max_time is only the cap above them.
  o.max_evaluations = static_cast<int>(t.Integer(
      "max_evaluations", spec.robust.enabled() ? kUnboundedEvaluations : kDefaultNominalEvaluations, 1, kUnboundedEvaluations));
  o.starts = static_cast<int>(t.Integer("starts", o.starts, 1, 10000));
  o.seed = static_cast<unsigned>(t.Integer("seed", o.seed, 0, std::numeric_limits<unsigned>::max()));
  o.threads = static_cast<int>(t.Integer("threads", o.threads, 0, 256));
  o.ipopt_max_iterations = static_cast<int>(t.Integer("ipopt_max_iterations", o.ipopt_max_iterations, 1, 1000000));
  o.max_time_s = t.Number("max_time", kDefaultMaxTimeCap);
  if (!(o.max_time_s >= 1e-3 && o.max_time_s <= 1e7))
    t.locator().Fail(t.Find("max_time"), fmt::format("solver.max_time = {:.6g} s: must be in [0.001, 1e7] s", o.max_time_s));
  o.xtol_rel = t.Number("xtol_rel", o.xtol_rel);
  if (!(o.xtol_rel >= 0.0 && o.xtol_rel <= 1.0))
    t.locator().Fail(t.Find("xtol_rel"), fmt::format("solver.xtol_rel = {:.6g}: must be in [0, 1]", o.xtol_rel));
  spec.confirm.required = t.Bool("confirm_with_mujoco", spec.confirm.required);
  std::string error;
  if (!o.IsValid(&error)) t.locator().Fail(t.table(), "solver: " + error);
}

}  // namespace

ProblemSpec LoadProblemToml(const std::filesystem::path& path, Question question) {
  const std::string source = path.string();
  const toml::table root = ParseTomlText(ReadInputFile(path, "problem file"), source);
  const Locator loc(source);
  const Section top(loc, &root, "",
                    {"name", "base", "step_height", "requirements", "variables", "solver", "objective", "uncertainty"});
  ProblemSpec spec;
  spec.question = question;
  spec.objective = question == Question::kShortestSlider ? Objective::kSliderHeight
                   : question == Question::kTallestStep  ? Objective::kStepHeight
                                                          : Objective::kPeakAccel;
  spec.name = top.String("name").value_or(path.stem().string());
  const auto base = top.String("base");
  if (!base) loc.Fail(&root, "base: missing: the scenario file with the robot and the step (a path relative to this file)");
  spec.base_path = *base;
  spec.base = LoadScenarioToml(path.parent_path() / *base);
  spec.units = DetectUnitSystem({path, path.parent_path() / *base});
  if (const toml::node* n = top.Find("step_height")) {
    spec.base.step.height_m = QuantityOf(loc, *n, Dimension::kLength, "step_height");
    FieldError error;
    if (!IsValid(spec.base, &error)) loc.Fail(n, "step_height: " + error.message);
  }
  ReadRequirements(top, spec.requirements, spec.robust);
  // The scatter: this file's [uncertainty], else the base scenario's, else the
  // default set. Read even for a nominal problem, so that a bad table is an
  // error whatever success_probability says.
  std::optional<robust::UncertaintyModel> model = robust::LoadUncertaintyToml(path);
  if (!model) model = robust::LoadUncertaintyToml(path.parent_path() / *base);
  if (model) {
    spec.robust.uncertainty = *model;
    spec.robust.uncertainty_from_file = true;
  }
  if (!spec.robust.enabled() && top.Has("uncertainty"))
    loc.Fail(top.Find("uncertainty"), "uncertainty: has no effect with requirements.success_probability = 0 (the nominal "
                                      "design); remove the table or require a probability");
  spec.parameters = ReadVariables(top, spec.base);
  CheckVariables(top, spec);
  ReadObjective(top, spec);
  ReadSolver(top, spec);
  spec.robust.seed = spec.solver.seed;  // the search samples follow the problem's seed
  return spec;
}

}  // namespace stepsynth::problems
