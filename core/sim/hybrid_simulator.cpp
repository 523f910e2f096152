// Simulate(): validation, the sample budget, and the dispatch to the model
// family. The rigid model's run is core/sim/rigid_run.hpp (its events are the
// guard table of core/sim/rigid_guards.hpp), the thesis model's is
// core/thesis/thesis_model.hpp; both go through the one event loop of
// core/sim/event_loop.hpp.
#include "core/sim/hybrid_simulator.hpp"

#include <new>
#include <stdexcept>

#include "core/sim/event_loop.hpp"
#include "core/sim/rigid_run.hpp"
#include "core/thesis/thesis_model.hpp"

namespace stepsynth {

Result Simulate(const Scenario& scenario) {
  Validate(scenario);
  CheckSampleBudget(scenario.simulation);
  // The thesis family (Appendix B's equations) lives in core/thesis/thesis_model.cpp.
  if (scenario.simulation.model == ModelFamily::kThesis) return SimulateThesis(scenario);
  RigidRun run(scenario);
  try {
    return run.Execute();
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is not a result (the CLI exits 1)
  } catch (const std::exception& e) {
    Result r;
    r.Fail(e.what());
    return r;
  }
}

}  // namespace stepsynth
