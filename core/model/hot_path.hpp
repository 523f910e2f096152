// Benchmark-only switches that put back the simulator's hot path as it was
// before issue 13, so that bench/simulate_bench.cpp can time the baseline and
// the optimised paths in one run of one binary. Process-wide: set them before
// simulating, never while simulations run on other threads. Users never need
// them; the defaults are the optimised path.
#pragma once

namespace stepsynth {

struct HotPathOptions {
  /// Share the contact solve between the right-hand side and the guards at the
  /// same state (core/model/dynamics_cache.hpp). false: solve at every call.
  bool share_dynamics = true;
  /// CVODE's fused vector operations (N_VEnableFusedOps_Serial). false: off,
  /// SUNDIALS' default.
  bool cvode_fused_ops = true;
  /// SolveDynamics' reduced system in closed form (core/model/small_linear_solve.hpp).
  /// false: a general pivoted LU of a dynamic-size matrix. Read when a RigidModel is built.
  bool closed_form_solve = true;
  /// SolveDynamics keeps the set-up of the phase it solved last (its case and
  /// reduced equations, core/model/phase_dynamics.cpp) for the next call, and
  /// the model's kinematics keep cos and sin of the last theta (rigid_model.cpp),
  /// and (with closed_form_solve) the reduced system is summed over its
  /// nonzero weights only. false: set up and computed at every call, summed
  /// in full. Read when a RigidModel is built.
  bool memo_phase_equations = true;
  /// The guards are evaluated, and scanned for sign changes, only where they
  /// apply in the current mode (GuardSpec::applies, core/sim/rigid_guards.hpp).
  /// false: every guard at every evaluation.
  bool active_guards = true;

  /// Every switch off: the hot path of before issue 13.
  static HotPathOptions Baseline() { return HotPathOptions{false, false, false, false, false}; }
};

/// The process-wide switches (defaults: the optimised path).
HotPathOptions& HotPath();

}  // namespace stepsynth
