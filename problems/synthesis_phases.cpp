#include "problems/synthesis_phases.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include <fmt/format.h>

#include "optimize/differential_evolution.hpp"
#include "optimize/gradient_polish.hpp"
#include "optimize/local_polish.hpp"
#include "optimize/sobol.hpp"
#include "optimize/stop.hpp"

namespace stepsynth::problems::synthesis_phases {

namespace {

int AutoSobolPoints(const SynthesisOptions& o, int n) {
  if (o.sobol_points > 0) return o.sobol_points;
  return static_cast<int>(std::bit_ceil(static_cast<unsigned>(std::clamp(32 * n, 128, 1024))));
}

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

}  // namespace

int AutoPopulation(const SynthesisOptions& o, int n) { return o.population > 0 ? o.population : std::clamp(5 * n, 20, 60); }

bool ByMerit(const PointPtr& a, const PointPtr& b) { return a && (!b || optimize::Better(*a, *b)); }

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
        fmt::format("differential evolution: population {}, {} generations ({} partial restarts), {}; best {} objective {} "
                    "(worst constraint {:.4g})", population, r.generations, r.restarts,
                    r.stop == optimize::StopReason::kNone ? "stalled" : "budget reached",
                    best->feasible ? "feasible" : "infeasible", run.options.ShowObjective(best->evaluation.objective),
                    best->worst_constraint));
  return r.population;
}

/// Phase 3: the polish from several distinct points of the population.
std::vector<PointPtr> PolishPhase(Run& run, const std::vector<PointPtr>& population, int budget) {
  std::vector<PointPtr> ranked = population;
  std::sort(ranked.begin(), ranked.end(), ByMerit);
  const std::vector<PointPtr> from = Distinct(ranked, run.ev.variables(), run.tuning.polish_starts, 0.02);
  std::vector<PointPtr> out;
  optimize::PolishOptions po;
  po.algorithm = run.options.local_algorithm == "LN_BOBYQA" ? "LN_BOBYQA" : "LN_COBYLA";
  po.initial_step = run.tuning.polish_step;
  const char* algorithm = GradientAlgorithm(run.tuning.polish);
  const bool gradient = algorithm != nullptr;
  optimize::GradientPolishOptions gradient_options = run.tuning.gradient_polish;
  if (gradient) gradient_options.algorithm = algorithm;
  int left = budget;
  for (std::size_t k = 0; k < from.size() && left > 0 && run.stop == optimize::StopReason::kNone; ++k) {
    optimize::StartContext ctx;
    ctx.index = static_cast<int>(k) + 1;
    ctx.limit = left / static_cast<int>(from.size() - k);
    ctx.best = from[k];
    std::string how;
    bool done = false;
    const auto started = std::chrono::steady_clock::now();
    if (gradient && run.gradients) {
      ++run.trace.gradient_polishes;
      const optimize::GradientPolishOutcome g =
          optimize::GradientPolish(run.ev, ctx, from[k]->x, run.gradients, gradient_options);
      done = g.proceeded;
      if (done) run.trace.polish_ends.push_back(g.solver_status);
      how = g.message;
      if (!done) {
        ++run.trace.polish_fallbacks;
        how = fmt::format("gradient polish cannot proceed ({}), fell back to {}", g.message, po.algorithm);
      }
    } else if (gradient) {
      ++run.trace.gradient_polishes;
      ++run.trace.polish_fallbacks;
      how = fmt::format("gradient polish cannot proceed ({}), fell back to {}", run.no_gradients_reason, po.algorithm);
    }
    if (!done) {
      const optimize::PolishOutcome p = optimize::Polish(run.ev, ctx, from[k]->x, po);
      how = how.empty() ? p.message : how + ": " + p.message;
    }
    left -= ctx.used;
    ++run.trace.polishes;
    if (ctx.stop == optimize::StopReason::kInterrupted || ctx.stop == optimize::StopReason::kMaxTime) run.stop = ctx.stop;
    if (ctx.best) out.push_back(ctx.best);
    NoteFeasible(run.ev, run.trace, run.options);
    Phase(run.trace, run.options,
          fmt::format("polish {} of {} ({} evaluations, {:.2f} s): {}; objective {} -> {} ({})", k + 1, from.size(),
                      ctx.used, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), how, run.options.ShowObjective(from[k]->evaluation.objective),
                      ctx.best ? run.options.ShowObjective(ctx.best->evaluation.objective) : std::string("-"),
                      ctx.best && ctx.best->feasible ? "feasible" : "infeasible"));
  }
  return out;
}

std::string PolishEnds(const SynthesisTrace& trace) {
  std::vector<std::pair<std::string, int>> counts;
  for (const std::string& end : trace.polish_ends) {
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == end; });
    if (it == counts.end()) counts.emplace_back(end, 1);
    else ++it->second;
  }
  if (counts.empty()) return "";
  std::string out = "; the gradient polishes' solvers ended: ";
  for (std::size_t i = 0; i < counts.size(); ++i)
    out += (i ? ", " : "") + counts[i].first + (counts[i].second > 1 ? fmt::format(" x {}", counts[i].second) : "");
  return out;
}

unsigned RoundSeed(unsigned seed, int k) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + static_cast<std::uint64_t>(k) + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return static_cast<unsigned>((z ^ (z >> 31)) >> 32);
}


std::string CapClause(const optimize::Options& o, const std::string& where) {
  return fmt::format("ended by the wall-clock cap (solver.max_time = {:g} s{}): not reproducible", o.max_time_s,
                     where.empty() ? "" : ", in " + where);
}

void Conclude(optimize::Summary& s, const optimize::Options& o, optimize::StopReason stop, bool evaluations_used_up,
              bool verified, const char* feasible, double worst_constraint, const std::string& where) {
  const bool interrupted = optimize::StopRequested();
  if (interrupted) {
    s.status = optimize::Status::kInterrupted;
    s.message = fmt::format("stop requested after {} evaluations; best {} design so far returned", s.evaluations,
                            verified ? "verified" : s.feasible ? fmt::format("{} (not verified)", feasible) : "infeasible");
  } else if (!s.feasible) {
    s.status = optimize::Status::kInfeasible;
    s.message = fmt::format("no evaluated design met every requirement; the best violates '{}' by {:.6g}",
                            s.worst_constraint_name, -worst_constraint);
    if (stop == optimize::StopReason::kMaxTime) s.message += "; " + CapClause(o, where);
  } else if (stop == optimize::StopReason::kMaxTime) {
    s.status = optimize::Status::kMaxTime;
    s.message = fmt::format("{}; best {} design returned", CapClause(o, where), verified ? "verified" : feasible);
  } else {
    s.status = evaluations_used_up ? optimize::Status::kMaxEvaluations : optimize::Status::kConverged;
    s.message = fmt::format("{} design returned", verified ? "best verified" : fmt::format("best {} (none verified)", feasible));
  }
  s.stopped_by = interrupted                               ? "interrupt"
                 : stop == optimize::StopReason::kMaxTime ? "time"
                 : evaluations_used_up                     ? "evaluations"
                                                           : "convergence";
  if (o.progress)
    std::fputs(fmt::format("[optimize] {:5d} evaluations {:8.2f} s  done objective {} ({})\n", s.evaluations, s.wall_time_s,
                           o.objective_text ? o.objective_text(s.objective) : fmt::format("{:.10g}", s.objective),
                           s.feasible ? "feasible" : "infeasible").c_str(), stderr);
}

}  // namespace stepsynth::problems::synthesis_phases
