#include "problems/design_gradients.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <fmt/format.h>

#include "core/scenario/scenario_schema.hpp"
#include "core/sensitivity/trajectory_sensitivity.hpp"
#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth::problems {

namespace {

/// The least value a key may take (the field table's, a delay's 0), else -inf:
/// a value within a difference step of it is differenced forward only.
double LeastValue(const std::string& key) {
  const ParameterInfo* info = FindParameter(key);
  if (info != nullptr && info->phase == PhaseMember::kDelay) return 0.0;
  const FieldSpec* f = FindField(key);
  return f != nullptr && f->range.min > -1e299 ? f->range.min : -std::numeric_limits<double>::infinity();
}

const OutputSensitivity* FindMargin(const SensitivityResult& r, const char* name) {
  for (const OutputSensitivity& o : r.margins)
    if (o.name == name) return &o;
  return nullptr;
}

/// Where a feasible answer with a KKT residual stands: a step of
/// kDescentProbe of the ranges down its first-order feasible descent
/// direction either leaves the event sequence (the answer sits where the
/// sequence changes: the gradients cannot reach further) or not (a better
/// point exists within the sequence: not converged). One simulation.
constexpr double kDescentProbe = 1e-3;
std::string SequenceNote(const ClimbProblem& problem, const std::vector<double>& x, const optimize::KktCheck& k,
                         const std::string& sequence);

}  // namespace

std::string EventSequence(const Result& run) {
  std::string s;
  for (const Event& e : run.events) s += (s.empty() ? "" : ", ") + ToString(e);
  return s;
}

DesignGradients ComputeDesignGradients(const ClimbProblem& problem, const std::vector<double>& x) {
  DesignGradients out;
  const std::vector<optimize::Variable> vars = problem.Variables();
  const std::size_t n = vars.size();
  try {
    std::vector<SensitivityParameter> params;
    for (std::size_t j = 0; j < n; ++j) {
      SensitivityParameter p;
      p.key = vars[j].name;
      p.value = x.at(j);
      p.scale = std::abs(x[j]) > 1e-9 ? std::abs(x[j]) : vars[j].upper - vars[j].lower;
      p.lower = LeastValue(vars[j].name);
      p.set = [&problem, x, j](Scenario& s, double v) {
        std::vector<double> y = x;
        y[j] = v;
        s = problem.SearchScenario(y);
      };
      params.push_back(std::move(p));
    }
    const SensitivityResult r = ComputeSensitivities(problem.SearchScenario(x), params);
    out.run = r.run;
    out.warnings = r.warnings;
    out.sequence = EventSequence(r.run);
    out.evaluation = problem.Assess(x, r.run);
    if (!out.evaluation.ok) {
      out.why = out.evaluation.message;
      return out;
    }
    // The objective is a closed-form function of x (no simulation): central differences.
    out.objective.assign(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const double h = 1e-7 * (vars[j].upper - vars[j].lower);
      std::vector<double> a = x, b = x;
      a[j] += h;
      b[j] -= h;
      out.objective[j] = (problem.ObjectiveAt(a) - problem.ObjectiveAt(b)) / (2 * h);
    }
    const std::vector<std::string> names = problem.ConstraintNames();
    out.constraints.assign(names.size(), std::vector<double>(n, 0.0));
    out.known.assign(names.size(), false);
    out.ok = true;
    auto fail = [&out](std::string why) {  // the first reason is the one said
      if (out.ok) out.why = std::move(why);
      out.ok = false;
    };
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& name = names[i];
      const double value = out.evaluation.constraints.at(i);
      if (name == "climbed") {
        // 0 along the whole climbing sequence (progress is complete), a
        // staircase off it: known (zero) only for a climb.
        out.known[i] = r.run.Climbed();
        if (!out.known[i]) fail(fmt::format("the run does not climb ({}): its progress has no gradient", ToString(r.run.outcome)));
        continue;
      }
      if (name == "success_probability") {
        fail("the robust requirement (success_probability) has no gradient");
        continue;
      }
      // The margin behind the constraint and the constraint's normalisation (climb_problem.cpp's Assess).
      const double per = name == "climb_margin" || name == "travel_margin" ? 1.0 / 0.01 : 1.0;
      const OutputSensitivity* m = FindMargin(r, name.c_str());
      if (m != nullptr && m->known && std::isfinite(m->value)) {
        bool finite = true;
        for (std::size_t j = 0; j < n; ++j) {
          out.constraints[i][j] = per * m->gradient.at(j);
          finite = finite && std::isfinite(out.constraints[i][j]);
        }
        out.known[i] = finite;
      }
      if (!out.known[i] && !(value >= kUnknownGradientSlack)) {
        fail(fmt::format("{} = {:.3g} has no gradient{}", name, value, m && !m->note.empty() ? " (" + m->note + ")" : ""));
      }
    }
  } catch (const std::exception& e) {
    out.ok = false;
    out.why = std::string("sensitivities: ") + e.what();
  }
  return out;
}

optimize::GradientOracle MakeGradientOracle(const ClimbProblem& problem, const std::vector<std::string>& names,
                                            std::optional<double> objective_bound) {
  const std::vector<std::string> own = problem.ConstraintNames();
  return [&problem, names, own, objective_bound](const std::vector<double>& x, const optimize::Point&) {
    optimize::PointGradients g;
    const DesignGradients d = ComputeDesignGradients(problem, x);
    g.sequence = d.sequence;
    if (!d.ok) {
      g.why = d.why;
      return g;
    }
    g.objective = d.objective;
    for (const std::string& name : names) {
      std::vector<double> row(x.size(), 0.0);
      bool known = false;
      if (name == "objective_bound" && objective_bound && *objective_bound != 0.0) {
        for (std::size_t j = 0; j < x.size(); ++j) row[j] = -d.objective[j] / (0.1 * std::abs(*objective_bound));
        known = true;
      } else {
        for (std::size_t i = 0; i < own.size(); ++i)
          if (own[i] == name) row = d.constraints[i], known = d.known[i];
        if (!known && std::find(own.begin(), own.end(), name) == own.end()) {
          g.why = "no gradient for the constraint " + name;
          return g;
        }
      }
      g.constraints.push_back(std::move(row));
      g.known.push_back(known);
    }
    g.ok = true;
    return g;
  };
}

optimize::KktCheck CheckDesignOptimality(const ClimbProblem& problem, const std::vector<double>& x,
                                         double robust_probability, const optimize::KktOptions& options) {
  const DesignGradients d = ComputeDesignGradients(problem, x);
  optimize::KktCheck k;
  k.tolerance = options.tolerance;
  if (d.objective.empty()) {
    k.why = d.why.empty() ? "no gradients at the answer" : d.why;
    return k;
  }
  optimize::KktInput in;
  in.variables = problem.Variables();
  in.x = x;
  in.objective_gradient = d.objective;
  in.constraint_names = problem.ConstraintNames();
  in.constraints = d.evaluation.constraints;
  in.constraint_gradients = d.constraints;
  in.gradient_known = d.known;
  k = optimize::CheckKkt(in, options);
  if (k.checked && k.feasible && !k.local_optimum) k.why += SequenceNote(problem, x, k, d.sequence);
  if (!d.ok && k.why.empty()) {
    k.local_optimum = false;
    k.why = d.why;
  }
  if (robust_probability > 0.0) {
    const std::string r = k.checked ? fmt::format("KKT residual {:.2g} of the nominal constraints", k.residual) : k.why;
    k.local_optimum = false;
    k.why = fmt::format("{}; the robust requirement P(climbed) >= {:.3g} has no gradient, so the answer's optimality "
                        "under it is not checked", r, robust_probability);
  }
  return k;
}

namespace {

std::string SequenceNote(const ClimbProblem& problem, const std::vector<double>& x, const optimize::KktCheck& k,
                         const std::string& sequence) {
  const std::vector<optimize::Variable> vars = problem.Variables();
  double largest = 0.0;
  for (double r : k.residual_vector) largest = std::max(largest, std::abs(r));
  if (!(largest > 0.0) || k.residual_vector.size() != x.size()) return "";
  std::vector<double> y = x;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double range = vars[j].upper - vars[j].lower;
    y[j] = std::clamp(x[j] - kDescentProbe * range * k.residual_vector[j] / largest, vars[j].lower, vars[j].upper);
  }
  try {
    const Result r = Simulate(problem.SearchScenario(y));
    if (EventSequence(r) != sequence)
      return fmt::format("; a step of {:g} of the ranges down the feasible descent direction changes the event sequence: "
                         "the answer sits where the sequence changes, beyond the gradients' reach", kDescentProbe);
    const optimize::Evaluation e = problem.Assess(y, r);
    double worst = 0.0;
    for (double g : e.constraints) worst = std::min(worst, g);
    if (worst >= -1e-7)
      return fmt::format("; a step of {:g} of the ranges down the feasible descent direction keeps the sequence and is "
                         "feasible, objective {:+.3g}: not converged", kDescentProbe, e.objective - problem.ObjectiveAt(x));
    return fmt::format("; a step of {:g} of the ranges down the feasible descent direction keeps the sequence but "
                       "violates a constraint by {:.3g} (curvature or a constraint near active)", kDescentProbe, -worst);
  } catch (const std::exception& e) {
    return std::string("; the descent probe failed: ") + e.what();
  }
}

}  // namespace

}  // namespace stepsynth::problems
