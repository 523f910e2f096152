// Many simulations at once: SimulateBatch runs Simulate (hybrid_simulator.hpp)
// over a list of scenarios on threads it starts for the batch (each takes the
// next scenario), for robust sampling and global search. Each scenario is independent; the results come
// back in the scenarios' order and are exactly those of Simulate one by one.
#pragma once

#include <vector>

#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

struct BatchOptions {
  /// Worker threads; 0 = std::thread::hardware_concurrency() (at least 1).
  /// Never more threads than scenarios.
  int threads = 0;
};

/// Simulate(scenarios[i]) for every i, on BatchOptions::threads threads.
/// Throws std::invalid_argument (the first one, after all workers stopped) if
/// a scenario is invalid, naming its index; and for threads < 0.
std::vector<Result> SimulateBatch(const std::vector<Scenario>& scenarios, const BatchOptions& options = {});

}  // namespace stepsynth
