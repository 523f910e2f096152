// Simulate(): validation, the sample budget, and the dispatch to the model
// family. The rigid model's run is core/sim/rigid_run.hpp (its events are the
// guard table of core/sim/rigid_guards.hpp), the thesis model's is
// core/thesis/thesis_model.hpp; both go through the one event loop of
// core/sim/event_loop.hpp.
#include "core/sim/hybrid_simulator.hpp"

#include <new>
#include <stdexcept>

#include "core/sim/event_loop.hpp"
#include "core/sim/failure_margins.hpp"
#include "core/sim/rigid_run.hpp"
#include "core/thesis/thesis_model.hpp"
#include <fmt/format.h>

namespace stepsynth {
namespace {

/// The rigid model drives the axle as the profile prescribes and reports the
/// friction that takes (traction_margin) without limiting the traction by it.
/// A `climbed` that needs more than robot.tire_friction relies on grip the
/// tyres do not have: the verdict stays the model's, with a warning saying
/// so. (The optimiser's requirements.traction rejects such designs.)
void WarnIfTheClimbNeedsMoreFriction(const Scenario& s, Result& r) {
  if (!r.Climbed() || !r.margins_known || !(r.margins.traction_margin < 0.0)) return;
  r.AddWarning(WarningKind::kTractionExceeded, r.end_time_s,
               fmt::format("the climb needs a friction coefficient of {:.4g} at its peak but robot.tire_friction "
                           "= {:.4g} (traction_margin {:.4g}): the tyres would slip under this drive profile, "
                           "which the rigid model does not simulate",
                           r.peaks.friction_required_max, s.robot.tire_friction, r.margins.traction_margin));
}

}  // namespace

Result Simulate(const Scenario& scenario) {
  Validate(scenario);
  CheckSampleBudget(scenario.simulation);
  // The thesis family (Appendix B's equations) lives in core/thesis/thesis_model.cpp.
  if (scenario.simulation.model == ModelFamily::kThesis) {
    Result r = SimulateThesis(scenario);
    MarkFailedMargins(r);
    return r;
  }
  RigidRun run(scenario);
  Result r = ResultOrFailure([&] { return run.Execute(); });
  WarnIfTheClimbNeedsMoreFriction(scenario, r);
  MarkFailedMargins(r);  // a failed run's margin of its failure is negative
  return r;
}

}  // namespace stepsynth
