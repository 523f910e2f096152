#include "optimize/finite_difference.hpp"

#include <cstddef>

namespace stepsynth::optimize {

Derivatives FiniteDifferences(Evaluator& evaluator, StartContext& ctx, const double* u,
                              const std::function<double(const Point&)>& value) {
  const auto n = static_cast<std::size_t>(evaluator.n());
  const auto m = static_cast<std::size_t>(evaluator.m());
  const Options& options = evaluator.options();
  const double h = options.fd_relative_step;
  const std::vector<double> lower = evaluator.ScaledLower();
  const std::vector<double> upper = evaluator.ScaledUpper();
  const std::vector<double> scale = evaluator.scales();

  // Stencil: [0] the center, then for each j an optional +h and -h point.
  std::vector<std::vector<double>> xs;
  xs.reserve(2 * n + 1);
  std::vector<double> uc(u, u + n);
  xs.push_back(evaluator.ToSi(uc.data()));
  std::vector<int> plus(n, -1), minus(n, -1);
  for (std::size_t j = 0; j < n; ++j) {
    const bool up_fits = uc[j] + h <= upper[j];
    const bool down_fits = uc[j] - h >= lower[j];
    const bool want_up = up_fits;
    const bool want_down = down_fits && (options.fd_central || !up_fits);
    if (want_up) {
      std::vector<double> up = uc;
      up[j] += h;
      plus[j] = static_cast<int>(xs.size());
      xs.push_back(evaluator.ToSi(up.data()));
    }
    if (want_down) {
      std::vector<double> down = uc;
      down[j] -= h;
      minus[j] = static_cast<int>(xs.size());
      xs.push_back(evaluator.ToSi(down.data()));
    }
  }
  const std::vector<PointPtr> points = evaluator.EvaluateMany(xs, ctx);

  Derivatives d;
  d.center = points[0];
  d.grad.assign(n, 0.0);
  d.jac.assign(m * n, 0.0);
  if (!d.center || !d.center->ok) return d;
  for (const auto& p : points) {
    if (!p) return d;  // refused: the caller stops (ctx.stop says why)
  }
  const Point& c = *d.center;
  const double fc = value(c);
  for (std::size_t j = 0; j < n; ++j) {
    const Point* a = plus[j] >= 0 ? points[static_cast<std::size_t>(plus[j])].get() : nullptr;
    const Point* b = minus[j] >= 0 ? points[static_cast<std::size_t>(minus[j])].get() : nullptr;
    if (a && !a->ok) a = nullptr;
    if (b && !b->ok) b = nullptr;
    // Actual steps in u, after the clamping into the bounds.
    const double da = a ? (a->x[j] - c.x[j]) / scale[j] : 0.0;
    const double db = b ? (b->x[j] - c.x[j]) / scale[j] : 0.0;
    if (a && b && da != db) {
      d.grad[j] = (value(*a) - value(*b)) / (da - db);
      for (std::size_t i = 0; i < m; ++i)
        d.jac[i * n + j] = (a->evaluation.constraints[i] - b->evaluation.constraints[i]) / (da - db);
    } else if (const Point* s = a ? a : b; s && (a ? da : db) != 0.0) {
      const double ds = a ? da : db;
      d.grad[j] = (value(*s) - fc) / ds;
      for (std::size_t i = 0; i < m; ++i)
        d.jac[i * n + j] = (s->evaluation.constraints[i] - c.evaluation.constraints[i]) / ds;
    }
  }
  d.ok = true;
  return d;
}

}  // namespace stepsynth::optimize
