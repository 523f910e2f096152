#include "robust/form.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "robust/sampling.hpp"
#include "robust/standard_space.hpp"

namespace stepsynth::robust {

namespace {

double Norm(std::span<const double> a) { return std::sqrt(Dot(a, a)); }

}  // namespace

bool FormOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (max_iterations < 1) return fail(fmt::format("max_iterations = {}: must be >= 1", max_iterations));
  if (!(g_tolerance > 0.0 && g_tolerance < 1.0))
    return fail(fmt::format("g_tolerance = {:g}: must be in (0, 1)", g_tolerance));
  if (!(alignment_tolerance > 0.0 && alignment_tolerance < 1.0))
    return fail(fmt::format("alignment_tolerance = {:g}: must be in (0, 1)", alignment_tolerance));
  if (max_halvings < 0) return fail(fmt::format("max_halvings = {}: must be >= 0", max_halvings));
  if (!(merit_factor > 1.0) || !std::isfinite(merit_factor))
    return fail(fmt::format("merit_factor = {:g}: must be > 1 (finite)", merit_factor));
  if (!(max_step > 0.0) || !std::isfinite(max_step))
    return fail(fmt::format("max_step = {:g}: must be > 0 (finite)", max_step));
  return true;
}

const char* ToString(FormTermination t) {
  switch (t) {
    case FormTermination::kConverged: return "converged";
    case FormTermination::kMaxIterations: return "max_iterations";
    case FormTermination::kZeroGradient: return "zero_gradient";
    case FormTermination::kEvaluationFailed: return "evaluation_failed";
    case FormTermination::kLineSearchFailed: return "line_search_failed";
    case FormTermination::kInvalidOptions: return "invalid_options";
  }
  return "?";
}

std::string FormSummary::BriefReport() const {
  return fmt::format("FORM {}: beta {:+.4f}, P_f {:.4g}, {} iterations, {} evaluations{}{}", ToString(termination), beta,
                     failure_probability, iterates.empty() ? 0 : iterates.size() - 1, evaluations,
                     message.empty() ? "" : ": ", message);
}

void SolveForm(const FormOptions& options, int dimension, const LimitState& limit_state, FormSummary* summary) {
  const std::vector<double> origin(static_cast<std::size_t>(std::max(dimension, 0)), 0.0);
  SolveForm(options, origin, limit_state, summary);
}

void SolveForm(const FormOptions& options, std::span<const double> start, const LimitState& limit_state,
               FormSummary* summary) {
  FormSummary& s = *summary;
  s = FormSummary{};
  // No index until the iteration has a point with a direction: a start
  // without a limit state is not "beta 0, P_f 1/2".
  s.beta = s.failure_probability = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  if (!options.IsValid(&error)) {
    s.termination = FormTermination::kInvalidOptions;
    s.message = error;
    return;
  }
  const std::size_t n = start.size();
  auto evaluate = [&](const std::vector<double>& u) {
    ++s.evaluations;
    LimitStateValue v = limit_state(u);
    if (v.ok && (v.gradient.size() != n || !std::isfinite(v.g))) {
      v.ok = false;
      v.message = v.gradient.size() != n ? "the gradient has the wrong size" : "g is not finite";
    }
    return v;
  };

  std::vector<double> u(start.begin(), start.end());
  LimitStateValue v = evaluate(u);
  if (!v.ok) {
    s.termination = FormTermination::kEvaluationFailed;
    s.message = "no limit state at the start: " + v.message;
    s.design_point = u;
    return;
  }
  s.g_start = v.g;
  const double g_scale = v.g != 0.0 ? std::fabs(v.g) : 1.0;
  s.iterates.push_back({u, v.g, Norm(v.gradient), 1.0, 0});

  std::vector<double> alpha(n, 0.0);
  for (int accepted = 0;; ++accepted) {
    const double gn = Norm(v.gradient);
    if (!(gn > 0.0) || !std::isfinite(gn)) {
      s.termination = FormTermination::kZeroGradient;
      s.message = fmt::format("|grad g| = {:g} at iteration {}: no direction to the failure surface", gn, accepted);
      break;
    }
    for (std::size_t i = 0; i < n; ++i) alpha[i] = -v.gradient[i] / gn;
    const double along = Dot(alpha, u);
    double off = 0.0;
    for (std::size_t i = 0; i < n; ++i) off += (u[i] - along * alpha[i]) * (u[i] - along * alpha[i]);
    if (std::fabs(v.g) <= options.g_tolerance * g_scale &&
        std::sqrt(off) <= options.alignment_tolerance * std::max(1.0, Norm(u))) {
      s.termination = FormTermination::kConverged;
      break;
    }
    if (accepted == options.max_iterations) {
      s.termination = FormTermination::kMaxIterations;
      s.message = fmt::format("not converged: |g| = {:.3g} (tolerance {:.3g}), off the gradient's line by {:.3g}",
                              std::fabs(v.g), options.g_tolerance * g_scale, std::sqrt(off));
      break;
    }
    // The HL-RF point: the linearised surface's point nearest the origin.
    const double scale = (Dot(v.gradient, u) - v.g) / (gn * gn);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = scale * v.gradient[i] - u[i];
    const double dn = Norm(d);
    if (dn > options.max_step) for (double& x : d) x *= options.max_step / dn;
    const double c = options.merit_factor * std::max(Norm(u), 1.0) / gn;
    auto merit = [c](const std::vector<double>& x, double g) { return 0.5 * Dot(x, x) + c * std::fabs(g); };
    const double m0 = merit(u, v.g);
    double lambda = 1.0;
    bool moved = false;
    std::string last_reason;
    for (int h = 0; h <= options.max_halvings; ++h, lambda *= 0.5) {
      std::vector<double> trial(n);
      for (std::size_t i = 0; i < n; ++i) trial[i] = u[i] + lambda * d[i];
      LimitStateValue tv = evaluate(trial);
      if (!tv.ok) {
        last_reason = tv.message;
        continue;
      }
      if (options.line_search && !(merit(trial, tv.g) < m0)) {
        last_reason = "the merit function did not decrease";
        continue;
      }
      u = std::move(trial);
      v = std::move(tv);
      s.iterates.push_back({u, v.g, Norm(v.gradient), lambda, s.evaluations - 1});
      moved = true;
      break;
    }
    if (!moved) {
      s.termination = FormTermination::kLineSearchFailed;
      s.message = fmt::format("no step within {} halvings at iteration {} ({})", options.max_halvings, accepted + 1,
                              last_reason);
      break;
    }
  }
  s.design_point = u;
  s.g_design = v.g;
  s.alpha = alpha;
  s.beta = Dot(alpha, u);
  s.failure_probability = NormalCdf(-s.beta);
}

}  // namespace stepsynth::robust
