// The margins of MODEL.md as functions of (run, t, y): each margin is the
// least value over the run of one expression, evaluated where the run's
// tracker evaluates it (RunTracker, the friction peak of RigidRun). The
// replay evaluates them at its own points and differentiates the least one
// at its argument.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/sim/rigid_run.hpp"

namespace stepsynth {

enum class MarginId { kFrontClearance, kRearClearance, kTip, kNose, kTravel, kTraction, kCount };
inline constexpr int kMarginFunctionCount = static_cast<int>(MarginId::kCount);

/// The name of the margin in results ("front_clearance", ...).
const char* MarginName(MarginId id);

/// The margin's expression at (t, y) in the run's current mode (SI), or
/// nullopt where the tracker does not take it (a wheel past the riser line,
/// no step; no contact solve for the friction). `fired`: at a guard root, its
/// guards (Integrator::FiredGuards), whose resets record values of their own:
/// a clearance minimum or riser crossing records the wheel's clearance
/// wherever the wheel is (RecordClearance); a slider hitting an end stop
/// records its overtravel -|delta'| sqrt(m / k) (RigidRun::HitStop).
std::optional<double> MarginExpression(MarginId id, const RigidRun& run, double t, const double* y,
                                       const std::vector<int>* fired = nullptr);

/// The margin's value in a Result.
double MarginOf(MarginId id, const Margins& m);

}  // namespace stepsynth
