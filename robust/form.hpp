// First-order reliability (FORM): the reliability index beta, the distance
// from the origin of the standard normal space to the most probable failure
// point u* (the "design point", nearest point of g(u) = 0), and P_f ~
// Phi(-beta). Found with the improved Hasofer-Lind-Rackwitz-Fiessler
// iteration (iHL-RF, Zhang and Der Kiureghian 1995): the HL-RF step to the
// linearised surface, u' = [(grad g . u - g) / |grad g|^2] grad g, taken
// along d = u' - u with a backtracking line search on the merit function
// m(u) = |u|^2 / 2 + c |g(u)|, c > |u| / |grad g| (which makes d a descent
// direction of m). Failure is g < 0. The limit state is a callback: any g
// with a gradient (a crafted linear one in the tests, the climb's margin
// through the trajectory sensitivities in robust/climb_reliability.hpp).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace stepsynth::robust {

/// One evaluation of the limit state at u.
struct LimitStateValue {
  bool ok = false;                ///< false: no value at u (the point is rejected; the line search backs off)
  double g = 0.0;                 ///< the limit state, failure when < 0 (any unit; the tolerances are relative)
  std::vector<double> gradient;   ///< dg/du, one per dimension
  std::string message;            ///< why not ok
};

/// g and dg/du at u. Called once per point (never twice at the same u).
using LimitState = std::function<LimitStateValue(std::span<const double> u)>;

struct FormOptions {
  int max_iterations = 40;          ///< HL-RF steps (accepted points), >= 1
  /// Converged when |g(u)| <= g_tolerance * |g(0)| (g's scale is the start's;
  /// an exact 0 at the start uses 1) ...
  double g_tolerance = 1e-3;
  /// ... and u is parallel to -grad g: |u - (alpha . u) alpha| <= alignment_tolerance * max(1, |u|).
  double alignment_tolerance = 1e-3;
  bool line_search = true;          ///< iHL-RF; false: the plain HL-RF step (may cycle on a curved g)
  int max_halvings = 8;             ///< line-search halvings of the step before giving up, >= 0
  /// c = merit_factor * max(|u|, 1) / |grad g|: > 1 keeps the HL-RF step a
  /// descent direction of the merit function (the theory needs c > |u| / |grad g|).
  double merit_factor = 2.0;
  /// Longest step in u, > 0 (a nearly flat g would otherwise send the
  /// linearisation's root far outside any sampled region).
  double max_step = 3.0;

  /// True if every option is in range; else false with the option named in `error`.
  bool IsValid(std::string* error) const;
};

enum class FormTermination {
  kConverged,          ///< both tolerances met
  kMaxIterations,      ///< max_iterations accepted points without convergence
  kZeroGradient,       ///< |grad g| = 0 at a point: no direction (a flat margin, a run whose margin the failure rule set)
  kEvaluationFailed,   ///< the limit state had no value at the start
  kLineSearchFailed,   ///< no step that lowers the merit function within max_halvings
  kInvalidOptions,
};
const char* ToString(FormTermination t);

/// A point the iteration accepted.
struct FormIterate {
  std::vector<double> u;
  double g = 0.0;
  double gradient_norm = 0.0;
  double step = 1.0;             ///< the line search's factor of the HL-RF step that led here (1 at the start)
  int evaluation = 0;            ///< index of the limit-state call that produced it (0: the start)
};

struct FormSummary {
  FormTermination termination = FormTermination::kInvalidOptions;
  std::string message;
  bool converged() const { return termination == FormTermination::kConverged; }
  /// alpha . u at the last point, alpha = -grad g / |grad g| (the signed
  /// distance: negative when the origin itself fails, g(0) < 0); NaN when
  /// the start had no limit state or the options were invalid.
  double beta = 0.0;
  double failure_probability = 0.0;  ///< Phi(-beta), NaN with beta
  std::vector<double> design_point;  ///< u*, the last accepted point
  std::vector<double> alpha;         ///< -grad g / |grad g| at u*: alpha_i^2 are the importance factors (sum 1)
  double g_start = 0.0;              ///< g at the start (0 unless another start was given)
  double g_design = 0.0;             ///< g(u*)
  std::vector<FormIterate> iterates; ///< the start and every accepted point
  int evaluations = 0;               ///< limit-state calls (accepted and rejected points)
  std::string BriefReport() const;
};

/// Runs iHL-RF from u = 0 in `dimension` standard normal variables.
void SolveForm(const FormOptions& options, int dimension, const LimitState& limit_state, FormSummary* summary);
/// Runs it from `start` (its size is the dimension): a search for another
/// design point than the origin's nearest, e.g. behind the first one
/// (robust/climb_reliability.hpp). g_start is then g(start), and the
/// tolerance on g is relative to it.
void SolveForm(const FormOptions& options, std::span<const double> start, const LimitState& limit_state,
               FormSummary* summary);

}  // namespace stepsynth::robust
