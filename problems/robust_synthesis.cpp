#include "problems/robust_synthesis.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "optimize/differential_evolution.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"
#include "problems/design_gradients.hpp"
#include "problems/questions.hpp"
#include "problems/robust_requirement.hpp"
#include "problems/synthesis_phases.hpp"

namespace stepsynth::problems {

using optimize::PointPtr;
using namespace synthesis_phases;

RobustCheck CheckRobustDesign(const ProblemSpec& spec, const Scenario& design) {
  RobustCheck c;
  c.ran = true;
  if (!VerifyAndConfirm(design, spec.requirements, spec.confirm, &c.verification, &c.mujoco, &c.reason, &c.why)) return c;
  c.rigid = VerifyRobust(spec.robust, design);
  if (optimize::StopRequested()) {
    c.reason = Unverified::kInterrupted;
    c.why = "stop requested during the verification on fresh samples";
    return c;
  }
  if (const std::string why = RigidShortfall(spec.robust, *c.rigid); !why.empty()) {
    c.reason = Unverified::kRobustProbability;
    c.why = why;
    return c;
  }
  if (spec.confirm.required && spec.robust.engine_samples > 0) {
    if (!spec.confirm.engine) {
      c.reason = Unverified::kNoEngine;
      c.why = "MuJoCo's P(climbed) is required but no engine is attached";
      return c;
    }
    const SecondOpinionEngine& engine = spec.confirm.engine;
    // Ends early once MuJoCo has failed too often for its lower bound to reach the requirement.
    c.engine = CheckRobustWithEngine(spec.robust, design, c.mujoco ? c.mujoco->engine : "the second engine",
                                     [&engine](const Scenario& s) { return engine(s).outcome; },
                                     MaxEngineFailures(spec.robust, spec.robust.engine_samples));
    if (optimize::StopRequested()) {
      c.reason = Unverified::kInterrupted;
      c.why = fmt::format("stop requested after {} of {} MuJoCo samples", c.engine->samples, spec.robust.engine_samples);
      return c;
    }
    if (const std::string why = EngineShortfall(spec.robust, *c.engine); !why.empty()) {
      c.reason = Unverified::kEngineProbability;
      c.why = why;
      return c;
    }
  }
  c.passed = true;
  return c;
}

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The least normalised nominal margin of an evaluated design, the progress
/// constraint left out: how far its nominal climb is from each failure. The
/// screen ranks nominal climbers by it (a design with room on every side
/// is the likelier to keep climbing under scatter).
double LeastMargin(const optimize::Point& p) {
  const auto& g = p.evaluation.constraints;
  double least = INFINITY;
  for (std::size_t i = 1; i < g.size(); ++i) least = std::min(least, g[i]);
  return least;
}

/// The designs of `points` that climb nominally with every requirement met,
/// most room first, at least `spacing` apart.
std::vector<PointPtr> NominalClimbers(const std::vector<PointPtr>& points, const std::vector<optimize::Variable>& vars,
                                      double spacing) {
  std::vector<PointPtr> climbers;
  for (const PointPtr& p : points)
    if (p->feasible) climbers.push_back(p);
  std::stable_sort(climbers.begin(), climbers.end(), [](const PointPtr& a, const PointPtr& b) {
    const double ma = LeastMargin(*a), mb = LeastMargin(*b);
    return ma != mb ? ma > mb : optimize::Better(*a, *b);
  });
  return Distinct(climbers, vars, INT_MAX, spacing);
}

/// "P(climbed) 0.965 on 256 samples" of a point evaluated on the robust problem.
std::string ProbabilityOf(const PointPtr& p) {
  if (!p) return "none";
  const auto at = p->evaluation.message.find("P(climbed)");
  return at == std::string::npos ? p->evaluation.message : p->evaluation.message.substr(at);
}

/// The free variable that is the objective (minimised as it is, or as its
/// negative for a maximised one), or -1.
int ObjectiveVariable(const std::vector<optimize::Variable>& vars, Objective objective) {
  const char* key = objective == Objective::kSliderHeight ? "slider.height"
                    : objective == Objective::kStepHeight ? "step.height"
                                                          : nullptr;
  if (key == nullptr) return -1;
  for (std::size_t i = 0; i < vars.size(); ++i)
    if (vars[i].name == key) return static_cast<int>(i);
  return -1;
}

/// Stage 3b (RobustSynthesisOptions::objective_line_rounds): from the best
/// robust-feasible point, the objective's own variable alone, towards its
/// better bound: each round evaluates two points evenly inside the interval
/// between the best feasible value and the nearest infeasible one (first the
/// bound), and keeps the farthest feasible. The evolution moves every
/// variable at once and stalls a few per cent above the edge of the
/// constraint; along the objective's variable the edge is one-dimensional.
/// `from`: the evolution's points; `ev`: an evaluator of the same robust
/// problem with a budget of its own (the evolution's may be used up).
/// Returns what refused an evaluation (kNone: the rounds ran).
optimize::StopReason ObjectiveLineSearch(const std::vector<PointPtr>& from, optimize::Evaluator& ev, Objective objective,
                                         int rounds, SynthesisTrace& trace, const optimize::Options& o) {
  const int k = ObjectiveVariable(ev.variables(), objective);
  if (k < 0 || rounds <= 0) return optimize::StopReason::kNone;
  PointPtr best;
  for (const PointPtr& p : from)
    if (p->feasible && (!best || p->evaluation.objective < best->evaluation.objective)) best = p;
  if (!best) return optimize::StopReason::kNone;
  optimize::StartContext ctx;
  ctx.limit = 2 * rounds;
  const optimize::Variable& v = ev.variables()[static_cast<std::size_t>(k)];
  const double start = best->x[static_cast<std::size_t>(k)];
  double feasible = start, infeasible = Maximised(objective) ? v.upper : v.lower;
  int evaluated = 0;
  for (int round = 0; round < rounds && std::abs(infeasible - feasible) > 1e-6 * (v.upper - v.lower); ++round) {
    std::vector<std::vector<double>> xs;
    for (int j = 1; j <= 2; ++j) {
      std::vector<double> x = best->x;
      x[static_cast<std::size_t>(k)] = feasible + (infeasible - feasible) * (round == 0 ? j / 2.0 : j / 3.0);
      xs.push_back(x);
    }
    const std::vector<PointPtr> got = ev.EvaluateMany(xs, ctx);
    evaluated += static_cast<int>(xs.size());
    if (got.size() != 2 || !got[0] || !got[1]) break;  // the cap, or a stop request (ctx.stop says which)
    // In order from the current feasible value towards the bound: the
    // farthest feasible one moves `feasible`, the first infeasible beyond it `infeasible`.
    if (got[1]->feasible) {
      feasible = xs[1][static_cast<std::size_t>(k)];
    } else if (got[0]->feasible) {
      feasible = xs[0][static_cast<std::size_t>(k)];
      infeasible = xs[1][static_cast<std::size_t>(k)];
    } else {
      infeasible = xs[0][static_cast<std::size_t>(k)];
    }
  }
  Phase(trace, o, fmt::format("stage 3b (line search along {}): {} evaluations, {:.6g} -> {:.6g} {}", v.name, evaluated, start,
                              feasible, v.unit));
  return ctx.stop;
}

/// Notes in `capped` that the wall-clock cap ended `stage` when `stop` says so.
void NoteCap(optimize::StopReason stop, const char* stage, std::string& capped) {
  if (stop != optimize::StopReason::kMaxTime || capped.find(stage) != std::string::npos) return;
  capped += (capped.empty() ? "" : ", ") + std::string(stage);
}

}  // namespace

RobustSynthesisResult RobustSynthesise(const ProblemSpec& spec, const std::vector<std::vector<double>>& seeds) {
  const RobustSynthesisOptions& tuning = spec.robust_synthesis;
  const auto t0 = std::chrono::steady_clock::now();
  RobustSynthesisResult out;
  optimize::Summary& s = out.summary;
  SynthesisTrace& trace = out.trace;
  const optimize::Options& o = spec.solver;
  const RobustRequirement& req = spec.robust;
  s.backend = fmt::format("robust synthesis (nominal climbing region, screen, differential evolution on P(climbed) >= {:.3g} "
                          "over {} search samples with racing, then verification on {} fresh samples and {} in MuJoCo)",
                          req.search_probability(), req.search_samples, req.verification_samples,
                          spec.confirm.required ? req.engine_samples : 0);
  ClimbProblem nominal(spec.Space(), spec.objective, spec.requirements);
  nominal.SetSearchIntegrator(spec.search_integrator);
  nominal.SetSearchRailFriction(spec.search_rail_friction);
  nominal.SetSearchTolerance(spec.search_rtol);
  ClimbProblem robust_problem(spec.Space(), spec.objective, spec.requirements);
  robust_problem.SetSearchIntegrator(spec.search_integrator);
  robust_problem.SetSearchRailFriction(spec.search_rail_friction);
  robust_problem.SetSearchTolerance(spec.search_rtol);
  robust_problem.SetRobustSamples(MakeSearchSamples(req, robust_problem.space()), req.search_probability(), req.race,
                                  req.counting);
  std::unique_ptr<SynthesisProblem> nominal_synthesis, robust_synthesis;
  try {
    nominal_synthesis = std::make_unique<SynthesisProblem>(nominal, spec.synthesis.landing_m);
    robust_synthesis = std::make_unique<SynthesisProblem>(robust_problem, spec.synthesis.landing_m);
  } catch (const std::invalid_argument& e) {
    s.status = optimize::Status::kInvalidOptions;
    s.message = e.what();
    return out;
  }
  s.variables = nominal.Variables();
  for (const auto& v : s.variables) s.variable_names.push_back(v.name);
  s.constraint_names = robust_synthesis->ConstraintNames();
  std::string error;
  if (!o.IsValid(&error)) {
    s.status = optimize::Status::kInvalidOptions;
    s.message = error;
    return out;
  }
  const int threads = o.threads == 0 ? optimize::ThreadPool::HardwareThreads() : o.threads;
  optimize::ThreadPool pool(threads - 1);
  const SynthesisOptions& synth = spec.synthesis;

  // Stage 1: the climbing region, nominally. Rounds of a bounded budget
  // (Sobol sample, evolution, polish of the best), each from a fresh sample
  // with the next seed, gather climbers of several basins until there are
  // enough to screen or stage 1's count is used; while none has been found
  // the count is nominal_evaluations_without_climbers (the later stages have
  // nothing to work on without one). The cap's share is a safety net only.
  const int population = AutoPopulation(synth, static_cast<int>(s.variables.size()));
  const int screen_count = tuning.screen_points > 0 ? tuning.screen_points : population;
  const bool counted = o.max_evaluations >= kUnboundedEvaluations;  // no explicit solver.max_evaluations: the counts
  const int stage1_given = std::max(100, static_cast<int>(tuning.nominal_evaluation_share * o.max_evaluations));
  std::vector<PointPtr> nominal_points, population1;
  std::vector<optimize::Variable> variables = s.variables;
  int found = 0;
  for (int round = 0; !optimize::StopRequested(); ++round) {
    const double share = found > 0 ? tuning.nominal_time_share : tuning.nominal_time_share_without_climbers;
    const int stage1_evaluations = !counted          ? stage1_given
                                   : found > 0       ? tuning.nominal_evaluations
                                                     : tuning.nominal_evaluations_without_climbers;
    optimize::Options o1 = o;
    o1.max_time_s = share * o.max_time_s - Seconds(t0);
    o1.max_evaluations = std::min(tuning.nominal_round_evaluations, stage1_evaluations - out.stage_evaluations[0]);
    o1.seed = round == 0 ? o.seed : RoundSeed(o.seed, round);
    if (round > 0 && o1.max_evaluations < 100) break;
    if (round > 0 && o1.max_time_s < 0.5) {
      NoteCap(optimize::StopReason::kMaxTime, "stage 1 (nominal climbing region)", out.time_capped);
      break;
    }
    optimize::Evaluator ev1(*nominal_synthesis, o1, &pool);
    Run run1{ev1, o1, synth, trace};
    if (synth.landing_m.first < synth.landing_m.second)
      run1.no_gradients_reason = "solver.landing: the landing parametrisation's gap follows from a probe run, which has no gradient";
    else
      run1.gradients = MakeGradientOracle(nominal, ev1.constraint_names());
    const int global = std::max(8, static_cast<int>(synth.global_fraction * o1.max_evaluations));
    const std::vector<PointPtr> final_population =
        GlobalPhase(run1, round == 0 ? seeds : std::vector<std::vector<double>>{}, global);
    if (run1.stop == optimize::StopReason::kNone && !optimize::StopRequested())
      PolishPhase(run1, final_population, std::max(8, o1.max_evaluations - ev1.evaluations()));
    if (round == 0) population1 = final_population;
    NoteCap(run1.stop, "stage 1 (nominal climbing region)", out.time_capped);
    const std::vector<PointPtr> points = ev1.Points();
    nominal_points.insert(nominal_points.end(), points.begin(), points.end());
    out.stage_evaluations[0] += ev1.evaluations();
    ++trace.rounds;
    found = static_cast<int>(NominalClimbers(nominal_points, variables, tuning.screen_spacing).size());
    Phase(trace, o, fmt::format("stage 1 round {}: {} evaluations, {} distinct nominal climbers so far ({:.1f} s)", round + 1,
                                ev1.evaluations(), found, Seconds(t0)));
    if (run1.stop == optimize::StopReason::kInterrupted || found >= screen_count) break;
  }
  std::sort(nominal_points.begin(), nominal_points.end(), ByMerit);
  const std::vector<PointPtr> climbers = NominalClimbers(nominal_points, variables, tuning.screen_spacing);
  out.nominal_climbers = static_cast<int>(climbers.size());
  out.stage_seconds[0] = Seconds(t0);
  Phase(trace, o, fmt::format("stage 1 (nominal climbing region): {} round(s), {} evaluations in {:.1f} s, {} distinct designs "
                              "climb nominally", trace.rounds, out.stage_evaluations[0], out.stage_seconds[0], climbers.size()));

  // Stages 2 and 3 share one evaluator on the robust problem and its count
  // (robust_evaluations), under the cap up to the verification's share.
  const auto t1 = std::chrono::steady_clock::now();
  optimize::Options o2 = o;
  o2.max_time_s = std::max(1.0, (1.0 - tuning.verify_time_share) * o.max_time_s - Seconds(t0));
  o2.max_evaluations = counted ? tuning.robust_evaluations : std::max(8, o.max_evaluations - out.stage_evaluations[0]);
  optimize::Evaluator ev2(*robust_synthesis, o2, &pool);
  optimize::StartContext ctx;
  ctx.limit = o2.max_evaluations;
  std::vector<std::vector<double>> screen_x;
  for (int k = 0; k < static_cast<int>(climbers.size()) && k < screen_count; ++k) screen_x.push_back(climbers[k]->x);
  // Fill the population from stage 1's best (the evolution needs at least 4).
  for (const PointPtr& p : population1)
    if (static_cast<int>(screen_x.size()) < population && p && p->ok &&
        std::find(screen_x.begin(), screen_x.end(), p->x) == screen_x.end())
      screen_x.push_back(p->x);
  std::vector<PointPtr> initial;
  if (!optimize::StopRequested()) initial = ev2.EvaluateMany(screen_x, ctx);
  initial.erase(std::remove(initial.begin(), initial.end(), nullptr), initial.end());
  std::sort(initial.begin(), initial.end(), ByMerit);
  out.screened = static_cast<int>(std::min<std::size_t>(climbers.size(), static_cast<std::size_t>(screen_count)));
  for (const PointPtr& p : initial) out.screened_feasible += p->feasible ? 1 : 0;
  out.stage_seconds[1] = Seconds(t1);
  out.stage_samples[1] = robust_problem.SampleRuns();
  Phase(trace, o, fmt::format("stage 2 (screen): {} nominal climbers run on up to {} search samples in {:.1f} s ({} sampled runs); "
                              "{} meet P >= {:.3g}; best {}",
                              out.screened, req.search_samples, out.stage_seconds[1], out.stage_samples[1],
                              out.screened_feasible, req.search_probability(),
                              initial.empty() ? "none" : ProbabilityOf(initial.front())));

  // Stage 3: the evolution on the robust problem.
  const auto t2 = std::chrono::steady_clock::now();
  optimize::StopReason stop = ctx.stop;
  NoteCap(stop, "stage 2 (screen)", out.time_capped);
  if (static_cast<int>(initial.size()) >= 4 && stop == optimize::StopReason::kNone) {
    optimize::DeOptions de = synth.de;
    de.seed = o.seed;
    de.on_generation = [&] { NoteFeasible(ev2, trace, o); };
    const optimize::DeResult r = optimize::RunDifferentialEvolution(ev2, ctx, initial, de);
    trace.generations += r.generations;
    stop = r.stop;
    NoteCap(stop, "stage 3 (robust evolution)", out.time_capped);
    const PointPtr best = r.population.front();
    Phase(trace, o, fmt::format("stage 3 (robust evolution): population {}, {} generations ({} partial restarts) in {:.1f} s, {}; "
                                "best {} objective {}, {}",
                                initial.size(), r.generations, r.restarts, Seconds(t2),
                                r.stop == optimize::StopReason::kNone ? "stalled" : "budget reached",
                                best->feasible ? "feasible" : "infeasible", o.ShowObjective(best->evaluation.objective),
                                ProbabilityOf(best)));
  } else {
    Phase(trace, o, fmt::format("stage 3 (robust evolution): skipped ({} designs to evolve)", initial.size()));
  }
  // Stage 3b on its own small, fixed budget (the evolution's may be used
  // up), under what is left of the cap.
  optimize::Options o3 = o2;
  o3.max_time_s = std::max(1.0, o.max_time_s - Seconds(t0));
  o3.max_evaluations = 2 * tuning.objective_line_rounds + 2;
  optimize::Evaluator ev3(*robust_synthesis, o3, &pool);
  if (!optimize::StopRequested())
    NoteCap(ObjectiveLineSearch(ev2.Points(), ev3, spec.objective, tuning.objective_line_rounds, trace, o),
            "stage 3b (line search)", out.time_capped);
  NoteFeasible(ev2, trace, o);
  out.stage_seconds[2] = Seconds(t2);
  out.stage_evaluations[1] = static_cast<int>(screen_x.size());
  out.stage_evaluations[2] = ev2.evaluations() - out.stage_evaluations[1];
  out.stage_samples[2] = robust_problem.SampleRuns() - out.stage_samples[1];

  // Stage 4: the candidates, best objective first, until one passes.
  const auto t3 = std::chrono::steady_clock::now();
  std::vector<PointPtr> ranked = ev2.Points();
  for (const PointPtr& p : ev3.Points()) ranked.push_back(p);
  std::stable_sort(ranked.begin(), ranked.end(), ByMerit);
  if (!ranked.empty()) out.search_best = robust_synthesis->ToDesign(ranked.front()->x);
  std::vector<PointPtr> feasible;
  for (const PointPtr& p : ranked)
    if (p->feasible) feasible.push_back(p);
  const std::vector<PointPtr> candidates = Distinct(feasible, ev2.variables(), tuning.verify_candidates, 0.02);
  PointPtr chosen;
  RobustCheck check;
  double last_check_s = 0.0;
  int tried = 0;
  for (const PointPtr& c : candidates) {
    if (optimize::StopRequested()) break;
    if (tried > 0 && Seconds(t0) + last_check_s > o.max_time_s) {  // the first candidate is always verified
      NoteCap(optimize::StopReason::kMaxTime, "stage 4 (verification: later candidates not tried)", out.time_capped);
      break;
    }
    const auto tc = std::chrono::steady_clock::now();
    ++tried;
    ++trace.verifications;
    RobustCheck k = CheckRobustDesign(spec, nominal.space().Apply(robust_synthesis->ToDesign(c->x)));
    last_check_s = Seconds(tc);
    trace.confirmations += k.mujoco.has_value();
    trace.confirmed += k.mujoco && k.mujoco->confirmed();
    Phase(trace, o, fmt::format("stage 4 (verification): candidate objective {} ({}) {} in {:.1f} s{}", o.ShowObjective(c->evaluation.objective),
                                ProbabilityOf(c), k.passed ? "passes" : fmt::format("fails ({})", ToString(k.reason)),
                                last_check_s, k.passed ? "" : ": " + k.why));
    if (!chosen || k.passed) chosen = c, check = k;
    if (k.passed) break;
    if (k.reason == Unverified::kNoEngine) break;  // the same for every candidate
  }
  if (!chosen) {
    chosen = ranked.empty() ? nullptr : ranked.front();
    if (chosen && chosen->ok && !optimize::StopRequested()) {
      // No robust-feasible design: the best one still says how far it is.
      check = CheckRobustDesign(spec, nominal.space().Apply(robust_synthesis->ToDesign(chosen->x)));
      ++trace.verifications;
    }
  }
  out.check = check;
  out.stage_seconds[3] = Seconds(t3);

  s.evaluations = out.stage_evaluations[0] + ev2.evaluations() + ev3.evaluations();
  s.starts_completed = 1;
  s.wall_time_s = Seconds(t0);
  for (auto h : ev2.history()) {  // the robust problem's (stage 1's points are of another problem)
    h.evaluation += out.stage_evaluations[0];
    s.history.push_back(h);
  }
  for (auto h : ev3.history()) {
    h.evaluation += out.stage_evaluations[0] + ev2.evaluations();
    s.history.push_back(h);
  }
  if (!chosen || !chosen->ok) {
    for (const auto& v : s.variables) s.x.push_back(v.initial);
    s.objective = NAN;
    s.status = optimize::StopRequested() ? optimize::Status::kInterrupted : optimize::Status::kFailed;
    s.stopped_by = optimize::StopRequested() ? "interrupt" : "";
    s.message = (optimize::StopRequested() ? "stop requested before any design was run on the samples; the initial point returned"
                                           : "no design could be evaluated on the samples") +
                (chosen ? ": " + chosen->evaluation.message : std::string());
    return out;
  }
  trace.answer_evaluation = chosen->evaluation_index + out.stage_evaluations[0];
  s.x = robust_synthesis->ToDesign(chosen->x);
  s.objective = chosen->evaluation.objective;
  s.constraints = chosen->evaluation.constraints;
  s.feasible = chosen->feasible;
  if (chosen->worst_index >= 0 && chosen->worst_index < static_cast<int>(s.constraint_names.size()))
    s.worst_constraint_name = s.constraint_names[static_cast<std::size_t>(chosen->worst_index)];
  const std::string counts = fmt::format(
      "stage 1 {} evaluations ({:.1f} s, {} nominal climbers), screen {} ({:.1f} s), evolution {} evaluations ({:.1f} s), "
      "{} sampled runs, {} candidate(s) verified ({:.1f} s)",
      out.stage_evaluations[0], out.stage_seconds[0], out.nominal_climbers, out.screened, out.stage_seconds[1],
      out.stage_evaluations[2], out.stage_seconds[2], out.stage_samples[1] + out.stage_samples[2], trace.verifications,
      out.stage_seconds[3]);
  Conclude(s, o, out.time_capped.empty() ? stop : optimize::StopReason::kMaxTime, stop == optimize::StopReason::kMaxEvaluations,
           check.passed, "robust-feasible", chosen->worst_constraint, out.time_capped);
  s.message += "; " + counts + PolishEnds(trace);
  return out;
}

}  // namespace stepsynth::problems
