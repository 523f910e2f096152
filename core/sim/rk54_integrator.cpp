#include "core/sim/rk54_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/sim/rk54_pairs.hpp"

namespace stepsynth {
namespace {

using rk54::DormandPrince;
using rk54::Tsitouras;
using rk54::kTsitourasDense;
using namespace rk54::contd5;

// Step-size controller (Hairer's PI controller and its default constants).
constexpr double kSafety = 0.9, kBeta = 0.04, kExpo1 = 0.2 - kBeta * 0.75;
constexpr double kShrinkMax = 5.0;   // h_new >= h / 5
constexpr double kGrowMax = 10.0;    // h_new <= 10 h
constexpr double kEps = std::numeric_limits<double>::epsilon();
// The previous error enters the PI controller as at least 1e-4 (Hairer's facold).
const double kLogErrorFloor = std::log(1e-4);

// The state size of the rigid and of the thesis model (kStateSize, thesis
// kN): their stage loops are compiled for it; any other size takes the same
// code with the size at run time.
constexpr int kCompiledSize = 10;

}  // namespace

const char* Rk54Integrator::MethodName() const {
  return options_.pair == Rk54Pair::kTsitouras ? "TSIT5" : "DOPRI5";
}

Rk54Integrator::Rk54Integrator(int state_size, int guard_count, OdeSystem* system,
                               const Rk54Options& options)
    : n_(state_size), guards_(guard_count), system_(system), options_(options),
      y_(state_size), y_trial_(state_size), y_stage_(state_size), y_root_(state_size),
      g_old_(guard_count), g_new_(guard_count), g_mid_(guard_count), g_lo_(guard_count),
      g_step_end_(guard_count), directions_(guard_count, GuardDirection::kBoth), fired_(guard_count, 0) {
  active_guards_.reserve(guard_count);
  bracketing_.reserve(guard_count);
  for (auto& k : k_) k.assign(state_size, 0.0);
  for (auto& d : dense_) d.assign(state_size, 0.0);
}

int Rk54Integrator::EvaluateGuards(double t, const double* y, std::vector<double>& g) {
  ++stats_.root_evals;
  return system_->Guards(t, y, g.data());
}

void Rk54Integrator::Restart(double t, const double* y, const GuardDirections& directions,
                             double t_stop) {
  t_ = t_old_ = t;
  h_old_ = 0.0;
  std::copy(y, y + n_, y_.begin());
  // Until the first step: the dense output is the restart state.
  for (int j = 0; j < 5; ++j) std::fill(dense_[j].begin(), dense_[j].end(), 0.0);
  std::copy(y, y + n_, dense_[0].begin());
  dense_ready_ = true;
  directions_ = directions;
  active_guards_.clear();
  for (int i = 0; i < guards_; ++i)
    if (directions_[i] != GuardDirection::kNone) active_guards_.push_back(i);
  t_stop_ = t_stop;
  std::fill(fired_.begin(), fired_.end(), 0);
  root_stage_missing_ = false;
  if (started_) ++stats_.restarts;
  else h_ = 0.0;  // the first start: the starting-step heuristic
  started_ = true;
  ++stats_.rhs_evals;
  if (system_->Rhs(t_, y_.data(), k_[0].data()) != 0) {
    error_ = fmt::format("{}: the right-hand side fails at the restart, t = {:.9g} s", MethodName(), t);
    h_ = -1.0;  // Step reports the failure
    return;
  }
  EvaluateGuards(t_, y_.data(), g_old_);
  // After an event the step size the controller last proposed is kept: the
  // dynamics rarely change their time scale at a reset (docs/performance.md).
  // The starting-step heuristic runs only at the first start. A step that is
  // too large is rejected and cut like any other.
  if (!(h_ > 0.0)) h_ = InitialStep();
}

double Rk54Integrator::InitialStep() {
  const std::vector<double>& f0 = k_[0];
  double dnf = 0.0, dny = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = options_.atol + options_.rtol * std::abs(y_[i]);
    dnf += (f0[i] / sk) * (f0[i] / sk);
    dny += (y_[i] / sk) * (y_[i] / sk);
  }
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * std::sqrt(dny / dnf);
  h = std::min(h, options_.max_step);
  for (int i = 0; i < n_; ++i) y_stage_[i] = y_[i] + h * f0[i];
  std::vector<double>& f1 = k_[1];
  ++stats_.rhs_evals;
  if (system_->Rhs(t_ + h, y_stage_.data(), f1.data()) != 0) return h * 0.01;
  double der2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = options_.atol + options_.rtol * std::abs(y_[i]);
    der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
  }
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(der2, std::sqrt(dnf));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
  return std::min({100.0 * h, h1, options_.max_step});
}

double Rk54Integrator::TrialStep(double h, int* rhs_flag) {
  if (options_.pair == Rk54Pair::kTsitouras)
    return n_ == kCompiledSize ? TrialStepOf<Tsitouras, kCompiledSize>(h, rhs_flag)
                               : TrialStepOf<Tsitouras, 0>(h, rhs_flag);
  return n_ == kCompiledSize ? TrialStepOf<DormandPrince, kCompiledSize>(h, rhs_flag)
                             : TrialStepOf<DormandPrince, 0>(h, rhs_flag);
}

template <class P, int kSize>
double Rk54Integrator::TrialStepOf(double h, int* rhs_flag) {
  const int n = kSize > 0 ? kSize : n_;
  const double* y = y_.data();
  double* ys = y_stage_.data();
  const double *k1 = k_[0].data();
  double *k2 = k_[1].data(), *k3 = k_[2].data(), *k4 = k_[3].data(), *k5 = k_[4].data(),
         *k6 = k_[5].data(), *k7 = k_[6].data();
  auto rhs = [&](double t, const double* yy, double* k) {
    ++stats_.rhs_evals;
    *rhs_flag = system_->Rhs(t, yy, k);
    return *rhs_flag == 0;
  };
  for (int i = 0; i < n; ++i) ys[i] = y[i] + h * P::a21 * k1[i];
  if (!rhs(t_ + P::c2 * h, ys, k2)) return -1.0;
  for (int i = 0; i < n; ++i) ys[i] = y[i] + h * (P::a31 * k1[i] + P::a32 * k2[i]);
  if (!rhs(t_ + P::c3 * h, ys, k3)) return -1.0;
  for (int i = 0; i < n; ++i) ys[i] = y[i] + h * (P::a41 * k1[i] + P::a42 * k2[i] + P::a43 * k3[i]);
  if (!rhs(t_ + P::c4 * h, ys, k4)) return -1.0;
  for (int i = 0; i < n; ++i)
    ys[i] = y[i] + h * (P::a51 * k1[i] + P::a52 * k2[i] + P::a53 * k3[i] + P::a54 * k4[i]);
  if (!rhs(t_ + P::c5 * h, ys, k5)) return -1.0;
  for (int i = 0; i < n; ++i)
    ys[i] = y[i] + h * (P::a61 * k1[i] + P::a62 * k2[i] + P::a63 * k3[i] + P::a64 * k4[i] + P::a65 * k5[i]);
  if (!rhs(t_ + h, ys, k6)) return -1.0;
  double* y1 = y_trial_.data();
  for (int i = 0; i < n; ++i) {
    double sum = P::a71 * k1[i] + P::a73 * k3[i] + P::a74 * k4[i] + P::a75 * k5[i] + P::a76 * k6[i];
    if constexpr (P::a72 != 0.0) sum += P::a72 * k2[i];
    y1[i] = y[i] + h * sum;
  }
  if (!rhs(t_ + h, y1, k7)) return -1.0;
  double err = 0.0;
  for (int i = 0; i < n; ++i) {
    double sum = P::e1 * k1[i] + P::e3 * k3[i] + P::e4 * k4[i] + P::e5 * k5[i] + P::e6 * k6[i] + P::e7 * k7[i];
    if constexpr (P::e2 != 0.0) sum += P::e2 * k2[i];
    const double e = h * sum;
    const double sk = options_.atol + options_.rtol * std::max(std::abs(y[i]), std::abs(y1[i]));
    err += (e / sk) * (e / sk);
  }
  return std::sqrt(err / n);
}

void Rk54Integrator::BuildDenseOutput(const std::vector<double>& y0, const std::vector<double>& y1,
                                      const std::vector<double>& k1, const std::vector<double>& k7) const {
  const double h = h_old_;
  const auto &k2 = k_[1], &k3 = k_[2], &k4 = k_[3], &k5 = k_[4], &k6 = k_[5];
  if (options_.pair == Rk54Pair::kTsitouras) {
    const double* k[7] = {k1.data(), k2.data(), k3.data(), k4.data(), k5.data(), k6.data(), k7.data()};
    for (int i = 0; i < n_; ++i) {
      dense_[0][i] = y0[i];
      for (int j = 0; j < 4; ++j) {
        double sum = 0.0;
        for (int stage = 0; stage < 7; ++stage) sum += kTsitourasDense[stage][j] * k[stage][i];
        dense_[j + 1][i] = h * sum;
      }
    }
    return;
  }
  for (int i = 0; i < n_; ++i) {
    const double ydiff = y1[i] - y0[i];
    const double bspl = h * k1[i] - ydiff;
    dense_[0][i] = y0[i];
    dense_[1][i] = ydiff;
    dense_[2][i] = bspl;
    dense_[3][i] = ydiff - h * k7[i] - bspl;
    dense_[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
  }
}

void Rk54Integrator::Interpolate(double t, double* y) const {
  if (!dense_ready_) {
    // The last step was accepted without a root: its start is in y_trial_ and
    // its first stage in k_[6] since the FSAL swap (Step).
    BuildDenseOutput(y_trial_, y_, k_[6], k_[0]);
    dense_ready_ = true;
  }
  const double s = h_old_ > 0.0 ? (t - t_old_) / h_old_ : 1.0;
  if (options_.pair == Rk54Pair::kTsitouras) {
    for (int i = 0; i < n_; ++i)
      y[i] = dense_[0][i] + s * (dense_[1][i] + s * (dense_[2][i] + s * (dense_[3][i] + s * dense_[4][i])));
    return;
  }
  const double s1 = 1.0 - s;
  for (int i = 0; i < n_; ++i)
    y[i] = dense_[0][i] +
           s * (dense_[1][i] + s1 * (dense_[2][i] + s * (dense_[3][i] + s1 * dense_[4][i])));
}

bool Rk54Integrator::Counted(int i, double a, double b) const { return Crosses(directions_[i], a, b); }

bool Rk54Integrator::LocateRoot(double* t_root) {
  std::fill(fired_.begin(), fired_.end(), 0);
  bracketing_.clear();
  for (int i : active_guards_)
    if (Counted(i, g_old_[i], g_new_[i])) bracketing_.push_back(i);
  if (bracketing_.empty()) return false;
  BuildDenseOutput(y_, y_trial_, k_[0], k_[6]);  // the step as TrialStep left it
  dense_ready_ = true;
  g_step_end_ = g_new_;
  if (Bracket(bracketing_, /*every_guard=*/false, t_root)) return true;
  // A guard that did not change sign over the step did inside it (it crossed
  // and, before the step's end, crossed back): search again over every
  // active guard, evaluating all of them at the inner points.
  g_new_ = g_step_end_;
  Bracket(active_guards_, /*every_guard=*/true, t_root);
  return true;
}

bool Rk54Integrator::Bracket(const std::vector<int>& which, bool every_guard, double* t_root) {
  auto counted_in = [&](const std::vector<double>& lo, const std::vector<double>& hi) {
    for (int i : which)
      if (Counted(i, lo[i], hi[i])) return true;
    return false;
  };
  // Illinois on the dense output, bracketing the earliest counted root of the
  // guards in `which` at once (CVODE's cvRootfind): the secant point of the
  // guard whose root looks earliest, the weight of an endpoint kept twice halved.
  double t_lo = t_old_, t_hi = t_;
  g_lo_ = g_old_;
  std::vector<double>& g_hi = g_new_;
  const double ttol = 100.0 * kEps * (std::abs(t_hi) + std::abs(h_old_));
  double alpha = 1.0;
  int side = 0, side_prev = -1, clamps = 0;
  for (int iteration = 0; iteration < 200 && t_hi - t_lo > ttol; ++iteration) {
    if (side == side_prev) alpha = side == 2 ? alpha * 2.0 : alpha * 0.5;
    else alpha = 1.0;
    int imax = -1;
    double best = -1.0;
    for (int i : which) {
      if (!Counted(i, g_lo_[i], g_hi[i])) continue;
      const double denom = std::abs(g_hi[i] - alpha * g_lo_[i]);
      const double ratio = denom > 0.0 ? std::abs(g_hi[i]) / denom : 0.0;
      if (ratio > best) best = ratio, imax = i;
    }
    double t_mid = t_hi - (t_hi - t_lo) * g_hi[imax] / (g_hi[imax] - alpha * g_lo_[imax]);
    // A secant point within ttol / 2 of an end moves to ttol / 2 from it: if
    // the root is there, the bracket is then below ttol at once. Two such
    // moves in a row without closing the bracket: bisect.
    const double width = t_hi - t_lo;
    const bool near_lo = !(t_mid - t_lo >= 0.5 * ttol), near_hi = !(t_hi - t_mid >= 0.5 * ttol);
    clamps = (near_lo || near_hi) ? clamps + 1 : 0;
    if (clamps > 2) t_mid = t_lo + 0.5 * width;
    else if (near_lo) t_mid = t_lo + 0.5 * ttol;
    else if (near_hi) t_mid = t_hi - 0.5 * ttol;
    Interpolate(t_mid, y_root_.data());
    ++stats_.root_evals;
    if (every_guard) system_->Guards(t_mid, y_root_.data(), g_mid_.data());
    else system_->GuardsOf(t_mid, y_root_.data(), which, g_mid_.data());
    side_prev = side;
    if (counted_in(g_lo_, g_mid_)) {
      t_hi = t_mid, g_hi.swap(g_mid_), side = 1;
    } else {
      t_lo = t_mid, g_lo_.swap(g_mid_), side = 2;
    }
  }
  if (t_hi == t_) y_root_ = y_trial_;
  else Interpolate(t_hi, y_root_.data());
  if (!every_guard && t_hi != t_) {
    // Every guard at the root (the next step starts from these values), and
    // none of the others may have changed sign before it.
    EvaluateGuards(t_hi, y_root_.data(), g_hi);
    for (int i : active_guards_)
      if (Counted(i, g_old_[i], g_hi[i]) && std::find(which.begin(), which.end(), i) == which.end()) return false;
  }
  for (int i : which)
    if (Counted(i, g_lo_[i], g_hi[i])) fired_[i] = g_hi[i] >= g_lo_[i] ? 1 : -1;
  *t_root = t_hi;
  return true;
}

StepStatus Rk54Integrator::Step(double* t, double* y) {
  if (h_ < 0.0) return StepStatus::kFailed;  // the restart failed
  if (root_stage_missing_) {  // continuing through a root without a reset
    ++stats_.rhs_evals;
    if (system_->Rhs(t_, y_.data(), k_[0].data()) != 0) {
      error_ = fmt::format("{}: the right-hand side fails at the root, t = {:.9g} s", MethodName(), t_);
      return StepStatus::kFailed;
    }
    root_stage_missing_ = false;
  }
  double h = std::min(h_, options_.max_step);
  const double h_planned = h;
  bool rejected_before = false;
  for (;;) {
    // Stretch a step by up to 1 % onto the stop rather than leave a sliver,
    // but never beyond max_step.
    const bool reaches_stop = t_ + 1.01 * h >= t_stop_ && t_stop_ - t_ <= options_.max_step;
    if (reaches_stop) h = t_stop_ - t_;
    const double h_min = 16.0 * kEps * std::max(1.0, std::abs(t_));
    if (reaches_stop && h <= h_min) {
      // A root located on the stop (or within round-off of it) and handled
      // without a restart leaves no step to take: the stop is reached here.
      t_ = t_stop_;
      *t = t_;
      std::copy(y_.begin(), y_.end(), y);
      return StepStatus::kReachedStop;
    }
    if (h <= h_min) {
      error_ = fmt::format("{}: step size {:.3g} s too small at t = {:.9g} s", MethodName(), h, t_);
      return StepStatus::kFailed;
    }
    int rhs_flag = 0;
    const double err = TrialStep(h, &rhs_flag);
    if (rhs_flag < 0) {
      error_ = fmt::format("{}: the right-hand side failed at t = {:.9g} s", MethodName(), t_);
      return StepStatus::kFailed;
    }
    if (rhs_flag > 0 || !(err <= 1.0)) {  // a recoverable rhs failure or a too-large error
      ++(rhs_flag > 0 ? stats_.nonlinear_failures : stats_.error_test_failures);
      const double fac = rhs_flag > 0 ? kShrinkMax : std::min(kShrinkMax, std::pow(err, kExpo1) / kSafety);
      h /= std::isfinite(fac) ? fac : kShrinkMax;
      rejected_before = true;
      continue;
    }
    ++stats_.steps;
    // Next step from the PI controller; no growth right after a rejection.
    // err^kExpo1 / err_old^kBeta as one exp, with log(err_old) kept from the
    // last accepted step: one log and one exp per step instead of two pows.
    const double log_err = std::log(std::max(err, 1e-16));
    double fac = std::exp(kExpo1 * log_err - kBeta * log_error_old_) / kSafety;
    fac = std::clamp(fac, 1.0 / kGrowMax, kShrinkMax);
    double h_next = h / fac;
    if (rejected_before) h_next = std::min(h_next, h);
    // A step cut short to land on a stop (a profile knot) says nothing of the
    // dynamics: the next one, often a restart's first, may take the planned size.
    else if (reaches_stop) h_next = std::max(h_next, h_planned);
    log_error_old_ = std::max(log_err, kLogErrorFloor);
    // The dense output is built when it is needed: by LocateRoot on a sign
    // change, or by Interpolate (most steps need neither).
    dense_ready_ = false;
    t_old_ = t_, h_old_ = h;
    t_ = reaches_stop ? t_stop_ : t_ + h;
    if (h_next > 0.0) h_ = h_next;
    if (EvaluateGuards(t_, y_trial_.data(), g_new_) != 0) {
      error_ = fmt::format("{}: the guards failed at t = {:.9g} s", MethodName(), t_);
      return StepStatus::kFailed;
    }
    double t_root = t_;
    if (LocateRoot(&t_root)) {
      // Continue from the root: f and the guards there, fired ones held at zero.
      t_ = t_root;
      y_ = y_root_;
      // f at the root is left to the next step: a reset usually follows, and
      // the restart evaluates f in the new mode. The old mode's right-hand
      // side can also be singular exactly at its guard (a wheel on the riser
      // face reaching the corner's height: the face's and the drive's
      // horizontal forces fall on one line).
      root_stage_missing_ = true;
      g_old_ = g_new_;
      for (int i = 0; i < guards_; ++i)
        if (fired_[i]) g_old_[i] = 0.0;
      *t = t_;
      std::copy(y_.begin(), y_.end(), y);
      return StepStatus::kRoot;
    }
    y_.swap(y_trial_);
    k_[0].swap(k_[6]);  // FSAL: f(t_new, y_new) is the next step's first stage
    g_old_.swap(g_new_);
    *t = t_;
    std::copy(y_.begin(), y_.end(), y);
    return reaches_stop ? StepStatus::kReachedStop : StepStatus::kStepped;
  }
}

}  // namespace stepsynth
