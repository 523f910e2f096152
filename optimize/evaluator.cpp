#include "optimize/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>

#include <fmt/format.h>

#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"

namespace stepsynth::optimize {

bool Better(const Point& a, const Point& b) {
  if (a.ok != b.ok) return a.ok;
  if (!a.ok) return a.x < b.x;
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) {
    if (a.evaluation.objective != b.evaluation.objective)
      return a.evaluation.objective < b.evaluation.objective;
  } else {
    if (a.violation != b.violation) return a.violation < b.violation;
    if (a.evaluation.objective != b.evaluation.objective)
      return a.evaluation.objective < b.evaluation.objective;
  }
  return a.x < b.x;
}

Status ToStatus(StopReason r) {
  switch (r) {
    case StopReason::kInterrupted: return Status::kInterrupted;
    case StopReason::kMaxTime: return Status::kMaxTime;
    case StopReason::kMaxEvaluations: return Status::kMaxEvaluations;
    case StopReason::kNone: break;
  }
  return Status::kConverged;
}

std::size_t VectorHash::operator()(const std::vector<double>& v) const noexcept {
  std::size_t h = 1469598103934665603ull;  // FNV-1a over the bit patterns
  for (double d : v) {
    if (d == 0.0) d = 0.0;  // -0.0 == 0.0 must hash alike
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    h ^= static_cast<std::size_t>(bits);
    h *= 1099511628211ull;
  }
  return h;
}

Evaluator::Evaluator(const Problem& problem, const Options& options, ThreadPool* pool)
    : problem_(problem),
      options_(options),
      pool_(pool),
      variables_(problem.Variables()),
      constraint_names_(problem.ConstraintNames()),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  scales_.reserve(variables_.size());
  for (const auto& v : variables_) scales_.push_back(v.scale > 0.0 ? v.scale : v.upper - v.lower);
}

std::vector<double> Evaluator::ScaledLower() const {
  std::vector<double> u(variables_.size());
  for (std::size_t j = 0; j < u.size(); ++j) u[j] = variables_[j].lower / scales_[j];
  return u;
}

std::vector<double> Evaluator::ScaledUpper() const {
  std::vector<double> u(variables_.size());
  for (std::size_t j = 0; j < u.size(); ++j) u[j] = variables_[j].upper / scales_[j];
  return u;
}

std::vector<double> Evaluator::ToSi(const double* u) const {
  std::vector<double> x(variables_.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] = std::clamp(u[j] * scales_[j], variables_[j].lower, variables_[j].upper);
  return x;
}

std::vector<double> Evaluator::Clamp(std::vector<double> x) const {
  for (std::size_t j = 0; j < x.size() && j < variables_.size(); ++j)
    x[j] = std::clamp(x[j], variables_[j].lower, variables_[j].upper);
  return x;
}

std::vector<double> Evaluator::ToScaled(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) u[j] = x[j] / scales_[j];
  return u;
}

double Evaluator::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Evaluator::RemainingSeconds() const { return options_.max_time_s - ElapsedSeconds(); }

StopReason Evaluator::CheckStop(StartContext& ctx) const {
  if (StopRequested()) ctx.stop = StopReason::kInterrupted;
  else if (RemainingSeconds() <= 0.0) ctx.stop = StopReason::kMaxTime;
  else if (ctx.used >= ctx.limit) ctx.stop = StopReason::kMaxEvaluations;
  else return StopReason::kNone;
  return ctx.stop;
}

PointPtr Evaluator::Compute(const std::vector<double>& x) const {
  auto p = std::make_shared<Point>();
  p->x = x;
  try {
    p->evaluation = problem_.Evaluate(x);
  } catch (const std::exception& e) {  // the contract says it must not throw
    p->evaluation = Evaluation{};
    p->evaluation.ok = false;
    p->evaluation.message = fmt::format("Evaluate threw: {}", e.what());
  } catch (...) {
    p->evaluation = Evaluation{};
    p->evaluation.ok = false;
    p->evaluation.message = "Evaluate threw a non-standard exception";
  }
  Evaluation& e = p->evaluation;
  p->ok = e.ok;
  const std::size_t m = constraint_names_.size();
  if (p->ok && e.constraints.size() != m) {
    p->ok = false;
    e.message = fmt::format("Evaluate returned {} constraint values for {} constraint names",
                            e.constraints.size(), m);
  }
  if (p->ok && !std::isfinite(e.objective)) {
    p->ok = false;
    e.message = fmt::format("non-finite objective {}", e.objective);
  }
  for (std::size_t i = 0; p->ok && i < m; ++i) {
    if (!std::isfinite(e.constraints[i])) {
      p->ok = false;
      e.message = fmt::format("non-finite constraint '{}' = {}", constraint_names_[i], e.constraints[i]);
    }
  }
  e.ok = p->ok;
  e.constraints.resize(m, -HUGE_VAL);
  if (p->ok) {
    p->worst_constraint = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double g = e.constraints[i];
      if (p->worst_index < 0 || g < p->worst_constraint) {
        p->worst_constraint = g;
        p->worst_index = static_cast<int>(i);
      }
      p->violation += std::max(0.0, -g);
    }
    p->feasible = m == 0 || p->worst_constraint >= -options_.constraint_tolerance;
  } else {
    p->worst_constraint = -HUGE_VAL;
    p->violation = HUGE_VAL;
  }
  return p;
}

PointPtr Evaluator::Record(PointPtr p) {
  std::lock_guard lock(mutex_);
  if (auto it = cache_.find(p->x); it != cache_.end()) return it->second;  // evaluated twice at once
  auto mutable_point = std::const_pointer_cast<Point>(p);
  mutable_point->evaluation_index = static_cast<int>(history_.size()) + 1;
  history_.push_back(HistoryEntry{mutable_point->evaluation_index, p->evaluation.objective,
                                  p->worst_constraint, p->ok});
  cache_.emplace(p->x, p);
  if (!best_ || Better(*p, *best_)) {
    best_ = p;
    const auto now = std::chrono::steady_clock::now();
    if (options_.progress &&
        (history_.size() == 1 || now - last_print_ >= std::chrono::milliseconds(500))) {
      last_print_ = now;
      PrintLocked("best");
    }
  }
  return p;
}

bool Evaluator::Admit(const std::vector<double>& x, StartContext& ctx, PointPtr* cached) {
  const bool seen = ctx.seen.count(x) > 0;
  if (!seen) {
    if (CheckStop(ctx) != StopReason::kNone) return false;
  }
  {
    std::lock_guard lock(mutex_);
    if (auto it = cache_.find(x); it != cache_.end()) *cached = it->second;
  }
  if (seen && !*cached) {
    // Requested twice within one batch: evaluate again only if allowed.
    if (CheckStop(ctx) != StopReason::kNone) return false;
  }
  if (!seen) {
    ++ctx.used;
    ctx.seen.insert(x);
  }
  return true;
}

void Evaluator::Account(const PointPtr& p, StartContext& ctx) const {
  if (p && (!ctx.best || Better(*p, *ctx.best))) ctx.best = p;
}

PointPtr Evaluator::Evaluate(const std::vector<double>& x_in, StartContext& ctx) {
  const std::vector<double> x = Clamp(x_in);
  PointPtr p;
  if (!Admit(x, ctx, &p)) return nullptr;
  if (!p) p = Record(Compute(x));
  Account(p, ctx);
  return p;
}

std::vector<PointPtr> Evaluator::EvaluateMany(const std::vector<std::vector<double>>& xs_in,
                                              StartContext& ctx) {
  std::vector<PointPtr> out(xs_in.size());
  std::vector<std::vector<double>> xs;
  xs.reserve(xs_in.size());
  for (const auto& x : xs_in) xs.push_back(Clamp(x));

  std::vector<int> todo;  // indices to compute, first occurrence of each x
  std::unordered_map<std::vector<double>, int, VectorHash> first;
  std::vector<int> alias(xs.size(), -1);
  std::vector<bool> admitted(xs.size(), false);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (auto it = first.find(xs[k]); it != first.end()) {
      alias[k] = it->second;
      admitted[k] = admitted[static_cast<std::size_t>(it->second)];
      continue;
    }
    first.emplace(xs[k], static_cast<int>(k));
    PointPtr cached;
    admitted[k] = Admit(xs[k], ctx, &cached);
    if (!admitted[k]) continue;
    if (cached) out[k] = cached;
    else todo.push_back(static_cast<int>(k));
  }
  auto work = [&](int t) {
    const auto k = static_cast<std::size_t>(todo[static_cast<std::size_t>(t)]);
    out[k] = Record(Compute(xs[k]));
  };
  if (pool_) pool_->ParallelFor(static_cast<int>(todo.size()), work);
  else for (int t = 0; t < static_cast<int>(todo.size()); ++t) work(t);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (alias[k] >= 0) out[k] = out[static_cast<std::size_t>(alias[k])];
    Account(out[k], ctx);
  }
  return out;
}

std::vector<PointPtr> Evaluator::Points() const {
  std::vector<PointPtr> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out.reserve(cache_.size());
    for (const auto& [x, p] : cache_) out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const PointPtr& a, const PointPtr& b) { return Better(*a, *b); });
  return out;
}

PointPtr Evaluator::best() const {
  std::lock_guard lock(mutex_);
  return best_;
}

int Evaluator::evaluations() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(history_.size());
}

std::vector<HistoryEntry> Evaluator::history() const {
  std::lock_guard lock(mutex_);
  return history_;
}

void Evaluator::PrintProgress(const char* tag) const {
  if (!options_.progress) return;
  std::lock_guard lock(mutex_);
  PrintLocked(tag);
}

void Evaluator::PrintLocked(const char* tag) const {
  std::string line = fmt::format("[optimize] {:>5} evaluations  {:8.2f} s  {}", history_.size(),
                                 ElapsedSeconds(), tag);
  if (!best_ || !best_->ok) {
    line += " (no point evaluated yet)";
  } else {
    const double v = best_->evaluation.objective;
    line += fmt::format(" objective {} ({})", options_.objective_text ? options_.objective_text(v) : fmt::format("{:.10g}", v),
                        best_->feasible ? "feasible" : "infeasible");  // 10 digits when bare: the CLI's tests read it
    if (best_->worst_index >= 0)
      line += fmt::format("  worst constraint {} = {:.4g}",
                          constraint_names_[static_cast<std::size_t>(best_->worst_index)],
                          best_->worst_constraint);
  }
  line += '\n';
  std::fputs(line.c_str(), stderr);
}

}  // namespace stepsynth::optimize
