#include "core/sim/euler_integrator.hpp"

#include <algorithm>

namespace stepsynth {

EulerIntegrator::EulerIntegrator(int state_size, int guard_count, OdeSystem* system, double dt_s)
    : n_(state_size), guards_(guard_count), system_(system), dt_(dt_s),
      y_(state_size), y_prev_(state_size), f_(state_size), g_old_(guard_count),
      g_new_(guard_count), directions_(guard_count, GuardDirection::kBoth), fired_(guard_count, 0) {}

void EulerIntegrator::EvaluateGuards(double t, const double* y, std::vector<double>& g) {
  system_->Guards(t, y, g.data());
  ++stats_.root_evals;
}

void EulerIntegrator::Restart(double t, const double* y, const GuardDirections& directions,
                              double t_stop) {
  t_ = t_prev_ = t;
  std::copy(y, y + n_, y_.begin());
  y_prev_ = y_;
  directions_ = directions;
  t_stop_ = t_stop;
  at_root_ = false;
  std::fill(fired_.begin(), fired_.end(), 0);
  EvaluateGuards(t_, y_.data(), g_old_);
  if (stats_.steps > 0) ++stats_.restarts;
}

double EulerIntegrator::LocateRoot(const std::vector<double>& g_new) {
  auto counted = [&](int i, bool* up) {
    const double a = g_old_[i], b = g_new[i];
    if (!Crosses(directions_[i], a, b)) return false;
    *up = a < 0.0;
    return true;
  };
  double first = 2.0;
  bool up = false;
  for (int i = 0; i < guards_; ++i)
    if (counted(i, &up)) first = std::min(first, g_old_[i] / (g_old_[i] - g_new[i]));
  std::fill(fired_.begin(), fired_.end(), 0);
  if (first > 1.0) return first;
  for (int i = 0; i < guards_; ++i)
    if (counted(i, &up) && g_old_[i] / (g_old_[i] - g_new[i]) <= first + 1e-9) fired_[i] = up ? 1 : -1;
  return first;
}

StepStatus EulerIntegrator::Step(double* t, double* y) {
  if (at_root_) {
    // Continue from the root without a restart: like CVODE, a guard that
    // fired sits at zero and is not reported again until it has moved away.
    EvaluateGuards(t_, y_.data(), g_old_);
    for (int i = 0; i < guards_; ++i)
      if (fired_[i]) g_old_[i] = 0.0;
    at_root_ = false;
  }
  const double h = std::min(dt_, t_stop_ - t_);
  if (system_->Rhs(t_, y_.data(), f_.data()) != 0) {
    ++stats_.rhs_evals;
    error_ = "singular dynamics in the Euler step";
    return StepStatus::kFailed;
  }
  ++stats_.rhs_evals;
  ++stats_.steps;
  y_prev_ = y_;
  t_prev_ = t_;
  const bool reaches_stop = t_stop_ - t_ <= dt_;
  double t_new = reaches_stop ? t_stop_ : t_ + h;
  for (int i = 0; i < n_; ++i) y_[i] = y_prev_[i] + h * f_[i];
  EvaluateGuards(t_new, y_.data(), g_new_);
  const double first = LocateRoot(g_new_);
  StepStatus status = reaches_stop ? StepStatus::kReachedStop : StepStatus::kStepped;
  if (first <= 1.0) {
    t_new = t_prev_ + first * h;
    for (int i = 0; i < n_; ++i) y_[i] = y_prev_[i] + first * h * f_[i];
    at_root_ = true;
    status = StepStatus::kRoot;
  } else {
    g_old_.swap(g_new_);
  }
  t_ = t_new;
  *t = t_;
  std::copy(y_.begin(), y_.end(), y);
  return status;
}

void EulerIntegrator::Interpolate(double t, double* y) const {
  const double frac = t_ > t_prev_ ? (t - t_prev_) / (t_ - t_prev_) : 1.0;
  for (int i = 0; i < n_; ++i) y[i] = y_prev_[i] + frac * (y_[i] - y_prev_[i]);
}

}  // namespace stepsynth
