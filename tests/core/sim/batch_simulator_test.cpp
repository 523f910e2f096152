// SimulateBatch: the same results as Simulate one by one, in order, on any
// number of threads; invalid input named by its index.
#include "core/sim/batch_simulator.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "tests/core/test_scenarios.hpp"

namespace stepsynth {
namespace {

std::vector<Scenario> Designs() {
  std::vector<Scenario> v;
  for (double brake : {0.19, 0.21, 0.23, 0.25}) v.push_back(testing::Climber(brake));
  v.push_back(testing::ThesisFinal());
  Scenario d = testing::ThesisFinal();
  d.simulation.integrator = IntegratorKind::kDopri5;
  v.push_back(d);
  d.simulation.integrator = IntegratorKind::kTsit5;
  v.push_back(d);
  return v;
}

void ExpectSame(const Result& a, const Result& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.end_time_s, b.end_time_s);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
  EXPECT_EQ(a.margins.climb_margin_m, b.margins.climb_margin_m);
}

TEST(SimulateBatch, MatchesSimulateOneByOneOnEveryThreadCount) {
  const std::vector<Scenario> designs = Designs();
  std::vector<Result> serial;
  for (const Scenario& s : designs) serial.push_back(Simulate(s));
  for (int threads : {1, 2, 3, 0}) {
    const std::vector<Result> batch = SimulateBatch(designs, BatchOptions{threads});
    ASSERT_EQ(batch.size(), designs.size());
    for (size_t i = 0; i < designs.size(); ++i) ExpectSame(batch[i], serial[i]);
  }
  EXPECT_TRUE(SimulateBatch({}, BatchOptions{2}).empty());
}

TEST(SimulateBatch, NamesTheInvalidScenario) {
  std::vector<Scenario> designs = Designs();
  designs[3].simulation.rtol = -1.0;
  try {
    SimulateBatch(designs, BatchOptions{2});
    FAIL() << "an invalid scenario must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SimulateBatch(designs, BatchOptions{-1}), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
