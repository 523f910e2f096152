// Explicit embedded Runge-Kutta 5(4) pairs with a 4th-order continuous
// extension, behind the Integrator interface, for small non-stiff states such
// as the rigid model's 10 entries. Two sets of coefficients (Rk54Pair):
// Dormand-Prince (Hairer, Norsett & Wanner, "Solving ODEs I", DOPRI5 / CONTD5)
// and Tsitouras (Ch. Tsitouras, "Runge-Kutta pairs of order 5(4) satisfying
// only the first column simplifying assumption", Comput. Math. Appl. 62
// (2011) 770-775, with its interpolant). Both have 7 stages, the last one
// the next step's first (FSAL). Tsitouras's pair has smaller error
// coefficients: at rtol 1e-8 it is 2x to 8x more accurate on thesis_final
// than Dormand-Prince, and with the exact Coulomb rail friction it takes about
// 10 % fewer steps (with the smoothed one about as many; docs/performance.md).
// Everything but the coefficients is shared. Guard roots are
// located on the dense output of each accepted step by the Illinois method
// over all counted sign changes at once (CVODE's rootfinding scheme; the
// inner points evaluate only the guards that changed sign, every guard is
// evaluated at the root), with CVODE's direction filtering: a guard that
// fired sits at zero and is not reported again until it has moved away.
// Guards whose direction is GuardDirection::kNone are left out of every scan until
// the next restart.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/sim/integrator.hpp"

namespace stepsynth {

/// The coefficients of an Rk54Integrator.
enum class Rk54Pair {
  kDormandPrince,  ///< DOPRI5 (simulation.integrator = "dopri5")
  kTsitouras,      ///< TSIT5 (simulation.integrator = "tsit5")
};

struct Rk54Options {
  double rtol = 1e-8;      ///< relative tolerance (per component, mixed with atol)
  double atol = 1e-10;     ///< absolute tolerance, SI units of each state
  double max_step = 0.05;  ///< s, largest step
  Rk54Pair pair = Rk54Pair::kDormandPrince;  ///< the method's coefficients
};

class Rk54Integrator final : public Integrator {
 public:
  /// The system must outlive the integrator. All storage is allocated here,
  /// none per step or per restart.
  Rk54Integrator(int state_size, int guard_count, OdeSystem* system, const Rk54Options& options);

  void Restart(double t, const double* y, const GuardDirections& directions, double t_stop) override;
  StepStatus Step(double* t, double* y) override;
  /// The continuous extension of the last accepted step (4th order).
  void Interpolate(double t, double* y) const override;
  std::vector<int> FiredGuards() const override { return fired_; }
  const std::string& error() const override { return error_; }
  SolverStats Stats() const override { return stats_; }
  /// "DOPRI5" or "TSIT5", as error messages name the method.
  const char* MethodName() const;

 private:
  /// Hairer's starting-step heuristic from f(t0, y0) (one extra rhs).
  double InitialStep();
  /// One trial step of size h from (t_, y_) into y_trial_; returns the scaled
  /// error norm (<= 1 accepts), or a negative value if the rhs failed.
  double TrialStep(double h, int* rhs_flag);
  /// TrialStep with the coefficients `Pair` (rk54_integrator.cpp) for a state
  /// of kSize entries (0: n_, known at run time only).
  template <class Pair, int kSize>
  double TrialStepOf(double h, int* rhs_flag);
  /// Fills the dense-output coefficients of the last accepted step (size
  /// h_old_) from its start y0, end y1, first and last stages k1, k7 and the
  /// inner stages k_[1..5].
  void BuildDenseOutput(const std::vector<double>& y0, const std::vector<double>& y1,
                        const std::vector<double>& k1, const std::vector<double>& k7) const;
  int EvaluateGuards(double t, const double* y, std::vector<double>& g);
  /// True if guard i changes sign from a to b in a direction it counts.
  bool Counted(int i, double a, double b) const;
  /// The earliest counted root in (t_old_, t_new_]: writes its time to *t_root
  /// and its state into y_root_, fills fired_ and leaves every guard's value
  /// at the root in g_new_; false if there is none.
  bool LocateRoot(double* t_root);
  /// The Illinois search over the guards in `which` only (those that change
  /// sign over the step: the others are evaluated at the root alone, which
  /// spares the contact solves of most searches). False if another guard
  /// changed sign before the root found (the caller then searches again
  /// over every active guard). `every_guard`: evaluate the inner points with
  /// the system's Guards (every guard) rather than GuardsOf(which).
  bool Bracket(const std::vector<int>& which, bool every_guard, double* t_root);

  int n_, guards_;
  OdeSystem* system_;
  Rk54Options options_;
  double t_ = 0.0, t_stop_ = 0.0;
  double h_ = 0.0;              ///< proposed next step (0: none yet)
  double t_old_ = 0.0, h_old_ = 0.0;  ///< the last accepted step (dense output)
  std::vector<double> y_, y_trial_, y_stage_, y_root_;
  std::array<std::vector<double>, 7> k_;      ///< stage derivatives; k_[0] = f(t_, y_) (FSAL)
  /// Continuous-extension coefficients of the last accepted step, built on
  /// first use (LocateRoot, Interpolate): a cache, hence mutable. Dormand-
  /// Prince: Hairer's CONTD5 form; Tsitouras: dense_[0] = y0 and dense_[j] the
  /// coefficient of s^j, s = (t - t_old) / h_old.
  mutable std::array<std::vector<double>, 5> dense_;
  mutable bool dense_ready_ = false;
  std::vector<double> g_old_, g_new_, g_mid_, g_lo_;
  std::vector<double> g_step_end_;  ///< the guards at the step's end (a second search starts there)
  GuardDirections directions_;
  std::vector<int> fired_;
  std::vector<int> bracketing_;  ///< the guards with a counted sign change over the step
  /// The guards whose direction is not kNone (set at Restart): the
  /// only ones the scans for sign changes visit.
  std::vector<int> active_guards_;
  /// log of the previous accepted error norm, at least log(1e-4) (step-size controller)
  double log_error_old_ = -9.210340371976184;
  std::string error_;
  SolverStats stats_;
  bool started_ = false;
  /// At a located root the FSAL stage f(t_root, y_root) is not evaluated: a
  /// reset usually follows (Restart evaluates f in the new mode); only a step
  /// without one needs it, and fails if it cannot be evaluated.
  bool root_stage_missing_ = false;
};

}  // namespace stepsynth
