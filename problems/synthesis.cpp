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
#include "problems/gap_parametrisation.hpp"
#include "problems/progress.hpp"
#include "problems/questions.hpp"

namespace stepsynth::problems {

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

bool ByMerit(const PointPtr& a, const PointPtr& b) { return a && (!b || optimize::Better(*a, *b)); }

int AutoSobolPoints(const SynthesisOptions& o, int n) {
  if (o.sobol_points > 0) return o.sobol_points;
  return static_cast<int>(std::bit_ceil(static_cast<unsigned>(std::clamp(32 * n, 128, 1024))));
}
int AutoPopulation(const SynthesisOptions& o, int n) { return o.population > 0 ? o.population : std::clamp(5 * n, 20, 60); }

/// Sobol points mapped into the box, after the seeds.
std::vector<std::vector<double>> DesignOfExperiments(const std::vector<optimize::Variable>& vars, int count,
                                                     unsigned seed, std::vector<std::vector<double>> points) {
  const int n = static_cast<int>(vars.size());
  optimize::ScrambledSobol sobol(std::min(n, optimize::ScrambledSobol::kMaxDimensions), seed + 1);
  std::mt19937 extra(seed);  // dimensions beyond the Sobol table: plain uniform draws
  for (int k = 0; k < count; ++k) {
    const std::vector<double> u = sobol.Next();
    std::vector<double> x(vars.size());
    for (int j = 0; j < n; ++j) {
      const double t = j < sobol.dimensions() ? u[static_cast<std::size_t>(j)]
                                              : std::uniform_real_distribution<double>(0.0, 1.0)(extra);
      x[static_cast<std::size_t>(j)] = vars[j].lower + t * (vars[j].upper - vars[j].lower);
    }
    points.push_back(std::move(x));
  }
  return points;
}

/// Up to `count` points from `ranked` (best first) at least `spacing` apart
/// in the unit cube.
std::vector<PointPtr> Distinct(const std::vector<PointPtr>& ranked, const std::vector<optimize::Variable>& vars,
                               int count, double spacing) {
  std::vector<PointPtr> out;
  for (const PointPtr& p : ranked) {
    if (!p || !p->ok || static_cast<int>(out.size()) >= count) continue;
    bool far = true;
    for (const PointPtr& q : out) {
      double d2 = 0.0;
      for (std::size_t j = 0; j < vars.size(); ++j) {
        const double d = (p->x[j] - q->x[j]) / (vars[j].upper - vars[j].lower);
        d2 += d * d;
      }
      far = far && std::sqrt(d2) > spacing;
    }
    if (far) out.push_back(p);
  }
  return out;
}

/// Notes the first feasible point of the run.
void NoteFeasible(const optimize::Evaluator& ev, SynthesisTrace& trace, const optimize::Options& o) {
  const PointPtr best = ev.best();
  if (trace.first_feasible_evaluation > 0 || !best || !best->feasible) return;
  trace.first_feasible_evaluation = best->evaluation_index;
  trace.first_feasible_time_s = ev.ElapsedSeconds();
  if (o.progress)
    std::fputs(fmt::format("[synthesis] first feasible design at evaluation {} ({:.2f} s)\n", best->evaluation_index,
                           trace.first_feasible_time_s).c_str(), stderr);
}

void Phase(SynthesisTrace& trace, const optimize::Options& o, const std::string& line) {
  trace.phases += line + "\n";
  if (o.progress) std::fputs(("[synthesis] " + line + "\n").c_str(), stderr);
}

}  // namespace

namespace {

struct Run {
  const SynthesisProblem& problem;
  optimize::Evaluator& ev;
  const optimize::Options& options;
  const SynthesisOptions& tuning;
  SynthesisTrace& trace;
  optimize::StopReason stop = optimize::StopReason::kNone;
};

/// Phases 1 and 2: the design of experiments, then differential evolution.
std::vector<PointPtr> GlobalPhase(Run& run, const std::vector<std::vector<double>>& seeds, int budget) {
  optimize::Evaluator& ev = run.ev;
  optimize::StartContext ctx;
  ctx.limit = budget;
  const int n = ev.n();
  std::vector<std::vector<double>> starts = seeds;
  std::vector<double> x0;
  for (const auto& v : ev.variables()) x0.push_back(v.initial);
  starts.push_back(x0);
  const int sobol = std::min(AutoSobolPoints(run.tuning, n), std::max(4, budget / 3));
  run.trace.sobol_points += sobol;
  const std::vector<PointPtr> sample = ev.EvaluateMany(DesignOfExperiments(ev.variables(), sobol, run.options.seed, starts), ctx);
  NoteFeasible(ev, run.trace, run.options);
  std::vector<PointPtr> ranked = sample;
  ranked.erase(std::remove(ranked.begin(), ranked.end(), nullptr), ranked.end());
  std::sort(ranked.begin(), ranked.end(), ByMerit);
  ranked.erase(std::unique(ranked.begin(), ranked.end()), ranked.end());
  const PointPtr sbest = ranked.empty() ? nullptr : ranked.front();
  Phase(run.trace, run.options,
        fmt::format("design of experiments: {} scrambled Sobol points + {} seed(s); best {} (worst constraint {:.4g})",
                    sobol, starts.size(), sbest && sbest->feasible ? "feasible" : "infeasible",
                    sbest ? sbest->worst_constraint : NAN));
  const int population = std::min<int>(AutoPopulation(run.tuning, n), static_cast<int>(ranked.size()));
  if (population < 4 || ctx.stop != optimize::StopReason::kNone) {
    run.stop = ctx.stop;
    return ranked;
  }
  ranked.resize(static_cast<std::size_t>(population));
  optimize::DeOptions de = run.tuning.de;
  de.seed = run.options.seed;
  de.on_generation = [&run] { NoteFeasible(run.ev, run.trace, run.options); };
  const optimize::DeResult r = optimize::RunDifferentialEvolution(ev, ctx, ranked, de);
  run.trace.generations += r.generations;
  run.stop = r.stop == optimize::StopReason::kMaxEvaluations ? optimize::StopReason::kNone : r.stop;
  NoteFeasible(ev, run.trace, run.options);
  const PointPtr best = r.population.front();
  Phase(run.trace, run.options,
        fmt::format("differential evolution: population {}, {} generations ({} partial restarts), {}; best {} objective {:.6g} "
                    "(worst constraint {:.4g})", population, r.generations, r.restarts,
                    r.stop == optimize::StopReason::kNone ? "stalled" : "budget reached",
                    best->feasible ? "feasible" : "infeasible", best->evaluation.objective, best->worst_constraint));
  return r.population;
}

/// Phase 3: COBYLA from several distinct points of the population.
std::vector<PointPtr> PolishPhase(Run& run, const std::vector<PointPtr>& population, int budget) {
  std::vector<PointPtr> ranked = population;
  std::sort(ranked.begin(), ranked.end(), ByMerit);
  const std::vector<PointPtr> from = Distinct(ranked, run.ev.variables(), run.tuning.polish_starts, 0.02);
  std::vector<PointPtr> out;
  optimize::PolishOptions po;
  po.algorithm = run.options.local_algorithm == "LN_BOBYQA" ? "LN_BOBYQA" : "LN_COBYLA";
  po.initial_step = run.tuning.polish_step;
  int left = budget;
  for (std::size_t k = 0; k < from.size() && left > 0 && run.stop == optimize::StopReason::kNone; ++k) {
    optimize::StartContext ctx;
    ctx.index = static_cast<int>(k) + 1;
    ctx.limit = left / static_cast<int>(from.size() - k);
    ctx.best = from[k];
    const optimize::PolishOutcome p = optimize::Polish(run.ev, ctx, from[k]->x, po);
    left -= ctx.used;
    ++run.trace.polishes;
    if (ctx.stop == optimize::StopReason::kInterrupted || ctx.stop == optimize::StopReason::kMaxTime) run.stop = ctx.stop;
    if (ctx.best) out.push_back(ctx.best);
    NoteFeasible(run.ev, run.trace, run.options);
    Phase(run.trace, run.options,
          fmt::format("polish {} of {} ({} evaluations): {}; objective {:.6g} -> {:.6g} ({})", k + 1, from.size(),
                      ctx.used, p.message, from[k]->evaluation.objective,
                      ctx.best ? ctx.best->evaluation.objective : NAN,
                      ctx.best && ctx.best->feasible ? "feasible" : "infeasible"));
  }
  return out;
}

/// Phase 4: the best feasible candidate that survives tighter tolerances.
PointPtr ChooseVerified(Run& run, const ClimbProblem& problem, std::vector<PointPtr> candidates, bool* verified) {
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
    const bool ok = VerifyAndConfirm(problem.space().Apply(run.problem.ToDesign(c->x)), problem.requirements(),
                                     run.tuning.confirm, &verification, &opinion, &reason, &why);
    run.trace.confirmations += opinion.has_value();
    if (ok) {
      run.trace.confirmed += opinion.has_value();
      *verified = true;
      return c;
    }
    Phase(run.trace, run.options, fmt::format("candidate objective {:.6g} does not verify ({}): {}", c->evaluation.objective,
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

/// The seed of round k (k >= 1) of a run seeded `seed`: a SplitMix64 mix, so
/// that no round of one seed's run repeats a round of another seed's (with
/// seed + k, seed 1's second round was seed 2's first, and the runs shared answers).
unsigned RoundSeed(unsigned seed, int k) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + static_cast<std::uint64_t>(k) + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return static_cast<unsigned>((z ^ (z >> 31)) >> 32);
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
               SynthesisTrace& trace, optimize::ThreadPool* pool, int evaluation_offset, double time_offset_s) {
  optimize::Evaluator ev(p, o, pool);
  Run run{synthesis, ev, o, tuning, trace};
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
  r.chosen = ChooseVerified(run, problem, candidates, &r.verified);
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
  s.backend = fmt::format("synthesis (scrambled Sobol, differential evolution on progress then objective, {} polish)",
                          options.local_algorithm == "LN_BOBYQA" ? "LN_BOBYQA" : "LN_COBYLA");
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
    if (o.max_evaluations < 100 || o.max_time_s < 1.0 || optimize::StopRequested()) break;
    Round r;
    if (best.verified) {
      const double objective = best.chosen->evaluation.objective;
      if (!(std::abs(objective) > 0.0)) break;
      const double bound = objective - tuning.ratchet_step * std::abs(objective);
      Phase(trace, options, fmt::format("round {}: searching for a design with objective <= {:.6g} ({} evaluations, "
                                        "{:.1f} s left)", k + 1, bound, o.max_evaluations, o.max_time_s));
      const ObjectiveBoundProblem bounded(synthesis, bound);
      r = RunRound(bounded, synthesis, problem, o, tuning, {best.chosen->x}, trace, &pool, evaluations, elapsed);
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
  const std::string counts = fmt::format("{}; {} round(s), {} Sobol points, {} generations, {} polishes, {} verifications",
                                         first, 1 + trace.rounds, trace.sobol_points, trace.generations, trace.polishes,
                                         trace.verifications);
  const std::string answer_at = fmt::format("; the answer is evaluation {}", trace.answer_evaluation);
  if (optimize::StopRequested()) {
    s.status = optimize::Status::kInterrupted;
    s.message = fmt::format("stop requested after {} evaluations; best {} design so far returned", s.evaluations,
                            verified ? "verified" : s.feasible ? "feasible (not verified)" : "infeasible");
  } else if (!s.feasible) {
    s.status = optimize::Status::kInfeasible;
    s.message = fmt::format("no evaluated design met every requirement; the best violates '{}' by {:.6g}",
                            s.worst_constraint_name, -chosen->worst_constraint);
  } else if (stop == optimize::StopReason::kMaxTime) {
    s.status = optimize::Status::kMaxTime;
    s.message = fmt::format("wall-time budget of {:g} s used up; best {} design returned", options.max_time_s,
                            verified ? "verified" : "feasible");
  } else {
    s.status = evaluations >= options.max_evaluations ? optimize::Status::kMaxEvaluations : optimize::Status::kConverged;
    s.message = fmt::format("{} design returned", verified ? "best verified" : "best feasible (none verified)");
  }
  s.message += "; " + counts + answer_at;
  if (options.progress)
    std::fputs(fmt::format("[optimize] {:5d} evaluations {:8.2f} s  done objective {:.10g} ({})\n", s.evaluations,
                           s.wall_time_s, s.objective, s.feasible ? "feasible" : "infeasible").c_str(), stderr);
  return s;
}

}  // namespace stepsynth::problems
