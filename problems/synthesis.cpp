#include "problems/synthesis.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/local_polish.hpp"
#include "optimize/sobol.hpp"
#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"
#include "problems/design_gradients.hpp"
#include "problems/gap_parametrisation.hpp"
#include "problems/progress.hpp"
#include "problems/questions.hpp"
#include "problems/synthesis_phases.hpp"

namespace stepsynth::problems {

const char* ToString(PolishMethod m) { return stepsynth::ToString(m); }

std::optional<PolishMethod> PolishMethodNamed(std::string_view name) {
  const auto& names = EnumNames(PolishMethod{});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return static_cast<PolishMethod>(i);
  return std::nullopt;
}

std::string PolishMethodChoices() {
  std::string out;
  const auto& names = EnumNames(PolishMethod{});
  for (std::size_t i = 0; i < names.size(); ++i)
    out += fmt::format("{}\"{}\"", i == 0 ? "" : i + 1 == names.size() ? " or " : ", ", names[i]);
  return out;
}

const char* GradientAlgorithm(PolishMethod m) {
  switch (m) {
    case PolishMethod::kGradient: return "LD_SLSQP";
    case PolishMethod::kIpopt: return "ipopt";
    case PolishMethod::kMma: return "LD_MMA";
    case PolishMethod::kCobyla: return nullptr;
  }
  return nullptr;
}

SynthesisProblem::SynthesisProblem(const ClimbProblem& climb, std::pair<double, double> landing_m)
    : climb_(climb), landing_m_(landing_m) {
  if (!(landing_m.first < landing_m.second)) return;
  const auto& free = climb_.space().free();
  for (std::size_t j = 0; j < free.size(); ++j)
    if (free[j].key == "step.gap") gap_index_ = static_cast<int>(j);
  if (gap_index_ < 0) throw std::invalid_argument("solver.landing: needs step.gap among the free variables");
}

std::vector<optimize::Variable> SynthesisProblem::Variables() const {
  std::vector<optimize::Variable> vars = climb_.Variables();
  if (gap_index_ >= 0) {
    optimize::Variable& v = vars[static_cast<std::size_t>(gap_index_)];
    v.name = "front_landing_past_riser";
    v.lower = landing_m_.first;
    v.upper = landing_m_.second;
    v.initial = 0.5 * (v.lower + v.upper);
    v.scale = v.upper - v.lower;
  }
  return vars;
}

std::vector<double> SynthesisProblem::ToDesign(const std::vector<double>& x) const {
  if (gap_index_ < 0) return x;
  std::vector<double> d = x;
  const auto j = static_cast<std::size_t>(gap_index_);
  const DesignParameter& gap = climb_.space().free()[j];
  d[j] = std::clamp(GapForLanding(climb_.space().Apply(d), x[j]), gap.lower, gap.upper);
  return d;
}

optimize::Evaluation SynthesisProblem::Evaluate(const std::vector<double>& x_in) const {
  std::vector<double> x = x_in;
  try {
    x = ToDesign(x_in);
    const Scenario sc = climb_.SearchScenario(x);
    const Result r = Simulate(sc);  // validates sc (once per evaluation)
    optimize::Evaluation e = climb_.Assess(x, r);
    // A climb over the corner has a negative climb margin that still moves
    // with the design (StepGeometry::TouchMargin), so no plateau needs
    // patching here. A robust requirement replaces the margin constraint by
    // its quantile.
    climb_.ApplyRobust(sc, r, &e);
    if (e.ok && !e.constraints.empty()) e.constraints[0] = ClimbProgress(r, sc) - kClimbStages;
    if (e.ok) e.message += fmt::format(" (progress {:.3f})", ClimbProgress(r, sc));
    return e;
  } catch (const std::exception& ex) {
    optimize::Evaluation e;
    e.ok = false;
    e.objective = climb_.ObjectiveAt(x);
    e.message = ex.what();
    return e;
  }
}

namespace {

using optimize::PointPtr;
using namespace synthesis_phases;

/// Phase 4: the best feasible candidate that survives tighter tolerances.
PointPtr ChooseVerified(Run& run, const SynthesisProblem& synthesis, const ClimbProblem& problem, std::vector<PointPtr> candidates,
                        bool* verified) {
  candidates.push_back(run.ev.best());
  std::sort(candidates.begin(), candidates.end(), ByMerit);
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  // MuJoCo refuses near-copies of a refused design alike: with a second opinion
  // required, the candidates tried are at least 2 % of the box apart.
  if (run.tuning.confirm.required) candidates = Distinct(candidates, run.ev.variables(), static_cast<int>(candidates.size()), 0.02);
  *verified = false;
  int tried = 0;  // this round's
  for (const PointPtr& c : candidates) {
    if (!c || !c->feasible || tried >= run.tuning.verify_candidates || optimize::StopRequested()) break;
    Result verification;
    std::string why;
    ++tried;
    ++run.trace.verifications;
    std::optional<SecondOpinion> opinion;
    Unverified reason = Unverified::kNone;
    const bool ok = VerifyAndConfirm(problem.space().Apply(synthesis.ToDesign(c->x)), problem.requirements(),
                                     run.tuning.confirm, &verification, &opinion, &reason, &why);
    run.trace.confirmations += opinion.has_value();
    if (ok) {
      run.trace.confirmed += opinion.has_value();
      *verified = true;
      return c;
    }
    Phase(run.trace, run.options, fmt::format("candidate objective {} does not verify ({}): {}", run.options.ShowObjective(c->evaluation.objective),
                                              ToString(reason), why));
    if (reason == Unverified::kNoEngine) break;  // the same for every candidate
  }
  return candidates.empty() ? nullptr : candidates.front();
}

/// The synthesis problem with one more constraint, objective <= bound, for
/// the later rounds (SynthesisOptions::max_rounds): designs as good as the
/// best verified one so far become infeasible by a margin, so a new search
/// has to find a better basin instead of collapsing onto the known one.
class ObjectiveBoundProblem final : public optimize::Problem {
 public:
  ObjectiveBoundProblem(const SynthesisProblem& inner, double bound) : inner_(inner), bound_(bound) {}
  std::vector<optimize::Variable> Variables() const override { return inner_.Variables(); }
  std::vector<std::string> ConstraintNames() const override {
    std::vector<std::string> names = inner_.ConstraintNames();
    names.push_back("objective_bound");
    return names;
  }
  optimize::Evaluation Evaluate(const std::vector<double>& x) const override {
    optimize::Evaluation e = inner_.Evaluate(x);
    // 10 % above the bound scores -1, as 1 cm of climb margin does.
    e.constraints.push_back((bound_ - e.objective) / (0.1 * std::abs(bound_)));
    return e;
  }

 private:
  const SynthesisProblem& inner_;
  double bound_;
};

/// The gradient polish's oracle for a round's evaluator (its constraints:
/// the synthesis problem's, plus the objective bound of a later round).
void SetGradients(Run& run, const ClimbProblem& problem, const SynthesisOptions& tuning,
                  std::optional<double> objective_bound) {
  if (tuning.landing_m.first < tuning.landing_m.second) {
    run.no_gradients_reason = "solver.landing: the landing parametrisation's gap follows from a probe run, which has no gradient";
    return;
  }
  run.gradients = MakeGradientOracle(problem, run.ev.constraint_names(), objective_bound);
}

/// One round: phases 1 to 4 on `p` (the synthesis problem, or it with an
/// objective bound) within `o`'s budget.
struct Round {
  PointPtr chosen;
  bool verified = false;
  bool bounded = false;  ///< chosen's constraints end with the objective bound
  optimize::StopReason stop = optimize::StopReason::kNone;
  int evaluations = 0;
  int evaluation_offset = 0;  ///< evaluations of the rounds before: chosen's index + this is the run's
  std::vector<optimize::HistoryEntry> history;
};

Round RunRound(const optimize::Problem& p, const SynthesisProblem& synthesis, const ClimbProblem& problem,
               const optimize::Options& o, const SynthesisOptions& tuning, const std::vector<std::vector<double>>& seeds,
               SynthesisTrace& trace, optimize::ThreadPool* pool, int evaluation_offset, double time_offset_s,
               std::optional<double> objective_bound = std::nullopt) {
  optimize::Evaluator ev(p, o, pool);
  Run run{ev, o, tuning, trace};
  SetGradients(run, problem, tuning, objective_bound);
  const int global_budget = std::max(8, static_cast<int>(tuning.global_fraction * o.max_evaluations));
  const int first_before = trace.first_feasible_evaluation;
  std::vector<PointPtr> candidates = GlobalPhase(run, seeds, global_budget);
  if (run.stop == optimize::StopReason::kNone) {
    // The polish's share of the round (what a stalled evolution leaves is the later rounds').
    const int polish_budget = std::min(o.max_evaluations - ev.evaluations(),
                                       std::max(8, o.max_evaluations - global_budget));
    const std::vector<PointPtr> polished = PolishPhase(run, candidates, polish_budget);
    candidates.insert(candidates.end(), polished.begin(), polished.end());
  }
  Round r;
  r.chosen = ChooseVerified(run, synthesis, problem, candidates, &r.verified);
  r.stop = run.stop;
  r.evaluations = ev.evaluations();
  r.evaluation_offset = evaluation_offset;
  r.history = ev.history();
  for (auto& h : r.history) h.evaluation += evaluation_offset;
  if (first_before == 0 && trace.first_feasible_evaluation > 0) {
    trace.first_feasible_evaluation += evaluation_offset;  // counted and timed from the run's start
    trace.first_feasible_time_s += time_offset_s;
  }
  return r;
}

}  // namespace

optimize::Summary Synthesise(const ClimbProblem& problem, const optimize::Options& options, const SynthesisOptions& tuning,
                             const std::vector<std::vector<double>>& seeds, SynthesisTrace* trace_out) {
  const auto t0 = std::chrono::steady_clock::now();
  optimize::Summary s;
  const char* local = options.local_algorithm == "LN_BOBYQA" ? "LN_BOBYQA" : "LN_COBYLA";
  s.backend = fmt::format("synthesis (scrambled Sobol, differential evolution on progress then objective, {} polish)",
                          GradientAlgorithm(tuning.polish)
                              ? fmt::format("{} on exact gradients (else {})", GradientAlgorithm(tuning.polish), local)
                              : std::string(local));
  if (tuning.landing_m.first < tuning.landing_m.second)
    s.backend += fmt::format("; searching the front wheel's landing past the riser in [{:.3g}, {:.3g}] m, the gap follows",
                             tuning.landing_m.first, tuning.landing_m.second);
  std::unique_ptr<SynthesisProblem> owned;
  try {
    owned = std::make_unique<SynthesisProblem>(problem, tuning.landing_m);
  } catch (const std::invalid_argument& e) {
    s.status = optimize::Status::kInvalidOptions;
    s.message = e.what();
    return s;
  }
  const SynthesisProblem& synthesis = *owned;
  s.variables = problem.Variables();  // the answer is reported in the problem's own variables
  for (const auto& v : s.variables) s.variable_names.push_back(v.name);
  s.constraint_names = synthesis.ConstraintNames();
  std::string error;
  if (!options.IsValid(&error)) {
    s.status = optimize::Status::kInvalidOptions;
    s.message = error;
    return s;
  }
  SynthesisTrace trace;
  const int threads = options.threads == 0 ? optimize::ThreadPool::HardwareThreads() : options.threads;
  optimize::ThreadPool pool(threads - 1);
  Round best = RunRound(synthesis, synthesis, problem, options, tuning, seeds, trace, &pool, 0, 0.0);
  int evaluations = best.evaluations;
  std::vector<optimize::HistoryEntry> history = best.history;
  optimize::StopReason stop = best.stop;
  // Later rounds, with what is left of the budget. After a verified design:
  // search again for one at least ratchet_step better (ObjectiveBoundProblem)
  // from a fresh Sobol sample (the next seed) and the best design so far; the
  // first round that finds none ends the run. Before one (every candidate
  // refused, e.g. by MuJoCo): search again from a fresh sample with the next seed.
  for (int k = 1; k < tuning.max_rounds && stop == optimize::StopReason::kNone; ++k) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    optimize::Options o = options;
    o.max_evaluations = options.max_evaluations - evaluations;
    o.max_time_s = options.max_time_s - elapsed;
    o.seed = RoundSeed(options.seed, k);
    if (o.max_evaluations < 100 || optimize::StopRequested()) break;
    if (o.max_time_s < 1.0) {  // the cap, not the count, ends the rounds
      stop = optimize::StopReason::kMaxTime;
      break;
    }
    Round r;
    if (best.verified) {
      const double objective = best.chosen->evaluation.objective;
      if (!(std::abs(objective) > 0.0)) break;
      const double bound = objective - tuning.ratchet_step * std::abs(objective);
      Phase(trace, options, fmt::format("round {}: searching for a design with objective <= {:.6g} ({} evaluations, "
                                        "{:.1f} s left)", k + 1, bound, o.max_evaluations, o.max_time_s));
      const ObjectiveBoundProblem bounded(synthesis, bound);
      r = RunRound(bounded, synthesis, problem, o, tuning, {best.chosen->x}, trace, &pool, evaluations, elapsed, bound);
    } else {
      Phase(trace, options, fmt::format("round {}: no verified design yet; searching again from a fresh sample (seed {}, "
                                        "{} evaluations, {:.1f} s left)", k + 1, o.seed, o.max_evaluations, o.max_time_s));
      r = RunRound(synthesis, synthesis, problem, o, tuning, {}, trace, &pool, evaluations, elapsed);
    }
    ++trace.rounds;
    evaluations += r.evaluations;
    history.insert(history.end(), r.history.begin(), r.history.end());
    stop = r.stop;
    if (best.verified) {
      if (!(r.verified && r.chosen->feasible && r.chosen->evaluation.objective < best.chosen->evaluation.objective)) {
        Phase(trace, options, fmt::format("round {}: no better verified design; the answer stays at {:.6g}", k + 1,
                                          best.chosen->evaluation.objective));
        break;
      }
      r.bounded = true;
      best = r;
    } else if (r.verified || (r.chosen && r.chosen->feasible && !(best.chosen && best.chosen->feasible))) {
      best = r;  // verified at last, or at least feasible where the answer so far was not
    }
  }
  const PointPtr chosen = best.chosen;
  const bool verified = best.verified;

  s.history = history;
  s.evaluations = evaluations;
  s.starts_completed = 1;
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (chosen) trace.answer_evaluation = chosen->evaluation_index + best.evaluation_offset;
  if (trace_out) *trace_out = trace;
  if (!chosen || !chosen->ok) {
    for (const auto& v : s.variables) s.x.push_back(v.initial);
    s.objective = NAN;
    s.status = optimize::StopRequested() ? optimize::Status::kInterrupted : optimize::Status::kFailed;
    s.message = "no point could be evaluated" + (chosen ? ": " + chosen->evaluation.message : std::string());
    return s;
  }
  s.x = synthesis.ToDesign(chosen->x);
  s.objective = chosen->evaluation.objective;
  s.constraints = chosen->evaluation.constraints;
  if (best.bounded) s.constraints.pop_back();  // the round's objective bound: not a constraint of the problem
  s.feasible = chosen->feasible;
  if (chosen->worst_index >= 0 && chosen->worst_index < static_cast<int>(s.constraint_names.size()))
    s.worst_constraint_name = s.constraint_names[static_cast<std::size_t>(chosen->worst_index)];
  const std::string first = trace.first_feasible_evaluation > 0
                                ? fmt::format("first feasible design at evaluation {} ({:.1f} s)",
                                              trace.first_feasible_evaluation, trace.first_feasible_time_s)
                                : "no feasible design";
  const std::string counts = fmt::format("{}; {} round(s), {} Sobol points, {} generations, {} polishes ({} on gradients, "
                                         "{} of them fell back to {}), {} verifications",
                                         first, 1 + trace.rounds, trace.sobol_points, trace.generations, trace.polishes,
                                         trace.gradient_polishes - trace.polish_fallbacks, trace.polish_fallbacks, local,
                                         trace.verifications);
  const std::string answer_at = fmt::format("; the answer is evaluation {}", trace.answer_evaluation);
  Conclude(s, options, stop, evaluations >= options.max_evaluations, verified, "feasible", chosen->worst_constraint);
  s.message += "; " + counts + PolishEnds(trace) + answer_at;
  return s;
}

}  // namespace stepsynth::problems
