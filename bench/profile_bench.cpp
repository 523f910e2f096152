// AccelerationProfile::Acceleration on a long profile (10^4 knots): a binary
// search over the knots, so the time per evaluation grows with log(knots).
// Moved here from tests/core/scenario/profile_test.cpp (timing is not a unit test).
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/scenario/profile.hpp"

namespace {

using stepsynth::AccelerationProfile;

void BM_AccelerationLongProfile(benchmark::State& state) {
  std::vector<AccelerationProfile::Knot> knots;
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i) knots.push_back({i * 1e-3, std::sin(i * 1e-2)});
  const AccelerationProfile p(std::move(knots));
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.Acceleration(t));
    t += 1e-5;
    if (t > n * 1e-3) t = 0.0;
  }
}
BENCHMARK(BM_AccelerationLongProfile)->Arg(100)->Arg(10000);

}  // namespace
