#include "optimize/differential_evolution.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace stepsynth::optimize {
namespace {

bool ByMerit(const PointPtr& a, const PointPtr& b) {
  if (!a || !b) return static_cast<bool>(a);
  return Better(*a, *b);
}

/// Whether `now` improves on `before` by more than the relative tolerance.
bool Improved(const Point& now, const Point& before, double tol) {
  if (now.feasible != before.feasible) return now.feasible;
  if (now.feasible) {
    const double f0 = before.evaluation.objective, f1 = now.evaluation.objective;
    return f1 < f0 - tol * std::max(1e-12, std::abs(f0));
  }
  return now.violation < before.violation - tol * std::max(1e-12, before.violation);
}

/// A trial in the unit cube: current-to-pbest/1 mutation, binomial crossover,
/// and a coordinate that leaves the cube goes halfway back to its parent.
std::vector<double> Trial(const std::vector<std::vector<double>>& pop, std::size_t i, std::size_t pbest,
                          const DeOptions& o, std::mt19937& rng) {
  const std::size_t np = pop.size(), n = pop[i].size();
  std::uniform_int_distribution<std::size_t> any(0, np - 1), best(0, pbest - 1), dim(0, n - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t b = best(rng), r1 = any(rng), r2 = any(rng);
  while (r1 == i) r1 = any(rng);
  while (r2 == i || r2 == r1) r2 = any(rng);
  const std::size_t forced = dim(rng);
  std::vector<double> t = pop[i];
  for (std::size_t j = 0; j < n; ++j) {
    const bool take = j == forced || unit(rng) < o.crossover;
    if (!take) continue;
    double v = pop[i][j] + o.weight * (pop[b][j] - pop[i][j]) + o.weight * (pop[r1][j] - pop[r2][j]);
    if (v < 0.0) v = 0.5 * pop[i][j];
    if (v > 1.0) v = 0.5 * (1.0 + pop[i][j]);
    t[j] = v;
  }
  return t;
}

}  // namespace

DeResult RunDifferentialEvolution(Evaluator& ev, StartContext& ctx, std::vector<PointPtr> initial,
                                  const DeOptions& o) {
  initial.erase(std::remove(initial.begin(), initial.end(), nullptr), initial.end());
  if (initial.size() < 4) throw std::invalid_argument("differential evolution needs at least 4 evaluated points");
  const auto& vars = ev.variables();
  auto to_unit = [&](const std::vector<double>& x) {
    std::vector<double> u(x.size());
    for (std::size_t j = 0; j < x.size(); ++j) u[j] = (x[j] - vars[j].lower) / (vars[j].upper - vars[j].lower);
    return u;
  };
  auto to_si = [&](const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t j = 0; j < u.size(); ++j) x[j] = vars[j].lower + u[j] * (vars[j].upper - vars[j].lower);
    return x;
  };
  DeResult out;
  std::vector<PointPtr>& pop = out.population;
  pop = std::move(initial);
  std::mt19937 rng(o.seed);
  const std::size_t pbest = std::max<std::size_t>(2, static_cast<std::size_t>(o.pbest_share * pop.size()));
  PointPtr reference = *std::min_element(pop.begin(), pop.end(), ByMerit);
  int stalled = 0;
  for (;;) {
    std::sort(pop.begin(), pop.end(), ByMerit);  // a total order: no dependence on evaluation order
    if (stalled >= o.stall_generations) {
      if (pop.front()->feasible) break;  // converged on a feasible design: the polish takes over
      // Stalled short of feasibility: keep the better half, draw the rest afresh.
      std::vector<std::vector<double>> fresh;
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (std::size_t i = pop.size() / 2; i < pop.size(); ++i) {
        std::vector<double> u(vars.size());
        for (double& v : u) v = unit(rng);
        fresh.push_back(to_si(u));
      }
      const std::vector<PointPtr> got = ev.EvaluateMany(fresh, ctx);
      for (std::size_t k = 0; k < got.size(); ++k)
        if (got[k]) pop[pop.size() / 2 + k] = got[k];
      ++out.restarts;
      stalled = 0;
      std::sort(pop.begin(), pop.end(), ByMerit);
      if (ev.CheckStop(ctx) != StopReason::kNone) {
        out.stop = ctx.stop;
        break;
      }
    }
    std::vector<std::vector<double>> units;
    for (const PointPtr& p : pop) units.push_back(to_unit(p->x));
    std::vector<std::vector<double>> trials;
    for (std::size_t i = 0; i < pop.size(); ++i) trials.push_back(to_si(Trial(units, i, pbest, o, rng)));
    const std::vector<PointPtr> got = ev.EvaluateMany(trials, ctx);
    bool refused = false;
    for (std::size_t i = 0; i < pop.size(); ++i) {
      if (!got[i]) {
        refused = true;
        continue;
      }
      if (!Better(*pop[i], *got[i])) pop[i] = got[i];  // ties go to the trial: keeps the population moving
    }
    ++out.generations;
    if (o.on_generation) o.on_generation();
    const PointPtr best = *std::min_element(pop.begin(), pop.end(), ByMerit);
    if (Improved(*best, *reference, o.stall_tolerance)) {
      reference = best;
      stalled = 0;
    } else {
      ++stalled;
    }
    if (refused || ev.CheckStop(ctx) != StopReason::kNone) {
      out.stop = ctx.stop == StopReason::kNone ? StopReason::kMaxEvaluations : ctx.stop;
      break;
    }
  }
  std::sort(pop.begin(), pop.end(), ByMerit);
  return out;
}

}  // namespace stepsynth::optimize
