// The nominal run's record for the sensitivity replay: every node of the
// event loop (the start, each guard root, each stop time) with the run state
// and state vector just before and just after its resets, the accepted step
// times after it, and the events it logged. Recorded by a HybridSystem that
// forwards every call to the RigidRun (as tests/core/sim/every_guard_oracle.hpp
// does), so the run itself is not changed.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/sim/rigid_run.hpp"

namespace stepsynth {

struct RecordedNode {
  enum class Kind {
    kStart,  ///< t = 0: the initial state and the first restart
    kRoot,   ///< a guard root (HandleRoots), and the restart after it if any
    kStop,   ///< a stop time: profile knot, drive switch, end of the run (HandleStop)
  };
  Kind kind = Kind::kStart;
  double t = 0.0;                 ///< s
  std::vector<int> fired;         ///< kRoot: per guard +1 / -1 / 0 (Integrator::FiredGuards)
  SimState pre, post;             ///< the run state before the node's resets and after its restart
  StateVector y_pre{}, y_post{};  ///< the state vector likewise (pivot frame of pre / post)
  bool restarted = false;         ///< the integrator restarted after the node (BeforeRestart ran)
  std::size_t events_begin = 0;   ///< Result::events [events_begin, events_end) were logged by this node
  std::size_t events_end = 0;
  /// The accepted step ends after this node, in order; the last is the next
  /// node's time (when there is a next node).
  std::vector<double> steps;
  std::vector<StateVector> step_y;  ///< the state vector at each of `steps` (pivot frame of post)
  /// The run's right-hand side at each of `steps`, where the integrator's
  /// last evaluation before accepting the step was at exactly (t, y) (a
  /// first-same-as-last pair's last stage: TSIT5, Dormand-Prince) and
  /// succeeded; else none. Rhs in the node's mode there, as the replay's
  /// nominal run computes it (tests/core/sensitivity/rhs_structure_test.cpp).
  std::vector<std::optional<StateVector>> step_f;
};

struct RunRecording {
  std::vector<RecordedNode> nodes;  ///< nodes[0] is the start
};

/// Runs `run` (a fresh RigidRun) through the event loop and records it.
Result RecordRun(RigidRun& run, RunRecording& recording);

}  // namespace stepsynth
