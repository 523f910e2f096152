// Evaluations shared by every back-end and every start of one Solve: a
// thread-safe cache keyed on x, the history, the best point by merit,
// progress lines and the stop checks (interrupt, wall time, evaluations).
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "optimize/problem.hpp"
#include "optimize/solver.hpp"

namespace stepsynth::optimize {

class ThreadPool;

/// One evaluated point, immutable once made.
struct Point {
  std::vector<double> x;     ///< SI, inside the bounds
  Evaluation evaluation;     ///< as the problem returned it; constraints has ConstraintNames().size() entries even when !ok
  bool ok = false;           ///< evaluated, finite objective and constraints of the right count
  bool feasible = false;     ///< ok and every g_i >= -constraint_tolerance
  double worst_constraint = 0.0;  ///< min_i g_i (0 without constraints)
  int worst_index = -1;           ///< its index, -1 without constraints
  double violation = 0.0;    ///< sum_i max(0, -g_i), the infeasibility measure
  int evaluation_index = 0;  ///< 1-based, in order of completion
};
using PointPtr = std::shared_ptr<const Point>;

/// The merit ordering: an ok point beats a failed one, a feasible one an
/// infeasible one; feasible points by objective, infeasible ones by total
/// violation (then objective). Ties go to the lexicographically smaller x,
/// so that the best point does not depend on the order of evaluation.
bool Better(const Point& a, const Point& b);

enum class StopReason { kNone, kInterrupted, kMaxTime, kMaxEvaluations };
Status ToStatus(StopReason r);

struct VectorHash {
  std::size_t operator()(const std::vector<double>& v) const noexcept;
};

/// The budget and best point of one start (or one phase of it); owned and
/// used by one thread only.
struct StartContext {
  int index = 0;       ///< 0-based start number
  int limit = 0;       ///< evaluations this start may request in all
  int used = 0;        ///< distinct points requested so far (cache hits of other starts included)
  StopReason stop = StopReason::kNone;  ///< why the last request was refused
  PointPtr best;       ///< best by merit among the points this start requested
  std::unordered_set<std::vector<double>, VectorHash> seen;
};

class Evaluator {
 public:
  /// problem, options and pool must outlive the evaluator; pool may be null.
  Evaluator(const Problem& problem, const Options& options, ThreadPool* pool);

  int n() const { return static_cast<int>(variables_.size()); }
  int m() const { return static_cast<int>(constraint_names_.size()); }
  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }
  const Options& options() const { return options_; }
  /// Each variable's scale (Variable::scale, or upper - lower when <= 0).
  const std::vector<double>& scales() const { return scales_; }
  /// Scaled bounds u = x / scale.
  std::vector<double> ScaledLower() const;
  std::vector<double> ScaledUpper() const;
  /// u -> x (SI), clamped into the bounds.
  std::vector<double> ToSi(const double* u) const;
  std::vector<double> Clamp(std::vector<double> x) const;
  std::vector<double> ToScaled(const std::vector<double>& x) const;

  /// The evaluation at x (SI; clamped into the bounds), from the cache when
  /// any start has seen it. nullptr when refused: ctx.stop says why (stop
  /// requested, wall time or ctx's evaluation budget used up).
  PointPtr Evaluate(const std::vector<double>& x, StartContext& ctx);
  /// The same for independent points, evaluated in parallel on the pool;
  /// the refused ones are nullptr.
  std::vector<PointPtr> EvaluateMany(const std::vector<std::vector<double>>& xs, StartContext& ctx);

  /// Whether ctx should stop now (and sets ctx.stop): stop requested, wall
  /// time over, or ctx's budget used up.
  StopReason CheckStop(StartContext& ctx) const;

  double ElapsedSeconds() const;
  double RemainingSeconds() const;
  PointPtr best() const;
  /// Every point evaluated so far, best first by merit (Better): an order
  /// that does not depend on the threads or the order of completion.
  std::vector<PointPtr> Points() const;
  int evaluations() const;
  std::vector<HistoryEntry> history() const;
  /// One progress line now (if options.progress), e.g. at the end.
  void PrintProgress(const char* tag) const;

 private:
  PointPtr Compute(const std::vector<double>& x) const;
  PointPtr Record(PointPtr p);  // cache, history, best; returns the cached one
  bool Admit(const std::vector<double>& x, StartContext& ctx, PointPtr* cached);
  void Account(const PointPtr& p, StartContext& ctx) const;
  void PrintLocked(const char* tag) const;

  const Problem& problem_;
  const Options& options_;
  ThreadPool* pool_;
  std::vector<Variable> variables_;
  std::vector<std::string> constraint_names_;
  std::vector<double> scales_;
  std::chrono::steady_clock::time_point start_;

  mutable std::mutex mutex_;
  std::unordered_map<std::vector<double>, PointPtr, VectorHash> cache_;
  std::vector<HistoryEntry> history_;
  PointPtr best_;
  mutable std::chrono::steady_clock::time_point last_print_;
};

}  // namespace stepsynth::optimize
