#include "robust/climb_reliability.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "robust/sampling.hpp"
#include "robust/standard_space.hpp"
#include "test_support.hpp"

namespace stepsynth::robust {
namespace {

using testing::ClimbingExample;

/// The start gap alone, -10 mm to +4 mm about climbing.toml's: over this
/// range the rear wheel's clearance sets climb_margin at the median (the
/// front wheel's takes over above +1 mm, where nothing fails within +4 mm).
constexpr double kGapLow = -0.010, kGapHigh = 0.004;
/// Whether `s` with its start gap set to `gap_m` climbs clear of the corner
/// (the `clear` rule FORM's limit state follows).
bool ClimbsClearAtGap(const Scenario& s, double gap_m) {
  Scenario t = s;
  t.step.gap_m = gap_m;
  t.simulation.sample_rate_hz = 0.0;
  const Result r = Simulate(t);
  return ClearClimbCounting().Counts(r.Climbed(), r.margins);
}

UncertaintyModel GapOnly() {
  UncertaintyModel m;
  m.inputs = {testing::Uniform(Target::kStepGap, kGapLow, kGapHigh)};
  return m;
}

TEST(ClimbReliability, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ClimbReliabilityOptions{}.IsValid(&error)) << error;
}

TEST(ClimbReliability, InvalidOptionsNameTheField) {
  const Scenario s = ClimbingExample();
  const SampleSpace space(s, GapOnly());
  ClimbReliabilityOptions o;
  o.form.g_tolerance = 2.0;
  try {
    AnalyseClimbReliability(s, space, o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("form.g_tolerance"), std::string::npos) << e.what();
  }
  o = {};
  o.counting = ClimbCounting{};  // every climb counts: no margin to make g of
  try {
    AnalyseClimbReliability(s, space, o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("counting"), std::string::npos) << e.what();
  }
}

// One input: FORM is exact when the failure set is one side of a single
// border (P_f = F(border)). climbing.toml flips forward below a start gap
// near 0.3774 m (its rear wheel meets the corner: climb_margin crosses 0
// there, docs/robustness.md); the border is found here by bisection of whole
// runs and FORM must land on it.
TEST(ClimbReliability, OneInputLandsOnTheBisectedBorder) {
  const Scenario s = ClimbingExample();
  const SampleSpace space(s, GapOnly());
  auto clear = [&](double gap) { return ClimbsClearAtGap(s, gap); };
  double lo = s.step.gap_m + kGapLow, hi = s.step.gap_m;  // fails at lo, climbs clear at the nominal gap
  ASSERT_FALSE(clear(lo));
  ASSERT_TRUE(clear(hi));
  while (hi - lo > 1e-7) (clear(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  const double border = 0.5 * (lo + hi);
  ASSERT_TRUE(clear(s.step.gap_m + kGapHigh));  // one border only
  const double pf_exact = (border - (s.step.gap_m + kGapLow)) / (kGapHigh - kGapLow);

  const ClimbReliability r = AnalyseClimbReliability(s, space);
  ASSERT_TRUE(r.form.converged()) << r.form.BriefReport();
  ASSERT_EQ(r.inputs.size(), 1u);
  EXPECT_NEAR(r.inputs[0].design_value, border, 2e-6);  // g_tolerance 1e-3 of |g(0)| ~ 2 mm at ~0.5 mm/mm
  EXPECT_NEAR(r.form.failure_probability, pf_exact, 2e-4);
  EXPECT_LT(r.inputs[0].alpha, 0.0);  // a shorter gap leads to failure
  EXPECT_NEAR(r.inputs[0].importance, 1.0, 1e-12);
  EXPECT_TRUE(r.continuous_at_design_point) << r.jump_m << " vs " << r.predicted_jump_m;
  EXPECT_TRUE(r.safe_side->counted);
  EXPECT_FALSE(r.failure_side->counted);
  // Just past the border the rear wheel touches the corner (a touch is an
  // event): the sequence changes there, and that is reported.
  EXPECT_TRUE(r.design_point_on_sequence_border);
  EXPECT_EQ(r.simulations, static_cast<long>(r.points.size()) + 2);
  // Nothing fails above the median within +4 mm: no second design point counts.
  EXPECT_FALSE(r.second_mode_distinct);
  EXPECT_DOUBLE_EQ(r.series_failure_probability, r.form.failure_probability);

  const MonteCarloFailure mc = EstimateFailureByMonteCarlo(s, space, ClearClimbCounting(), 400, 1, 2);
  EXPECT_GE(r.form.failure_probability, mc.wilson95.first);
  EXPECT_LE(r.form.failure_probability, mc.wilson95.second);
}

// The gap -10 to +10 mm: at the median the front wheel's clearance sets
// climb_margin (it falls with the gap), so the first search runs towards
// longer gaps, where nothing fails within the support, and does not converge;
// the flip lies behind it, below the median. The second search, from -alpha,
// finds that border: the series estimate is then the exact P_f.
TEST(ClimbReliability, SecondModeFindsTheBorderBehindTheGradient) {
  const Scenario s = ClimbingExample();
  UncertaintyModel m;
  m.inputs = {testing::Uniform(Target::kStepGap, -0.010, 0.010)};
  const SampleSpace space(s, m);
  auto clear = [&](double gap) { return ClimbsClearAtGap(s, gap); };
  ASSERT_TRUE(clear(s.step.gap_m + 0.010));  // the long side climbs clear
  double lo = s.step.gap_m - 0.010, hi = s.step.gap_m;
  while (hi - lo > 1e-7) (clear(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  const double pf_exact = (0.5 * (lo + hi) - (s.step.gap_m - 0.010)) / 0.020;

  const ClimbReliability r = AnalyseClimbReliability(s, space);
  EXPECT_FALSE(r.form.converged());
  EXPECT_GT(r.inputs[0].alpha, 0.0);  // the first search went to longer gaps
  ASSERT_TRUE(r.second_mode.has_value());
  ASSERT_TRUE(r.second_mode->converged()) << r.second_mode->BriefReport();
  EXPECT_TRUE(r.second_mode_distinct);
  EXPECT_NEAR(r.mode_correlation, -1.0, 1e-12);
  EXPECT_NEAR(r.second_mode->failure_probability, pf_exact, 2e-4);
  EXPECT_NEAR(r.series_failure_probability, pf_exact, 2e-4);  // the first, unconverged, does not count
  ClimbReliabilityOptions one;
  one.second_mode = false;
  EXPECT_FALSE(AnalyseClimbReliability(s, space, one).second_mode.has_value());
}

// A discrete input is held at its nominal value and reported as held.
TEST(ClimbReliability, DiscreteInputIsHeldAtNominal) {
  const Scenario s = ClimbingExample();
  UncertaintyModel m = GapOnly();
  UncertainInput impact;
  impact.target = Target::kImpactLaw;
  impact.distribution.kind = Distribution::Kind::kDiscrete;
  impact.distribution.values = {0, 1};
  m.inputs.push_back(impact);
  const SampleSpace space(s, m);
  ClimbReliabilityOptions o;
  o.form.max_iterations = 3;
  const ClimbReliability r = AnalyseClimbReliability(s, space, o);
  ASSERT_EQ(r.inputs.size(), 2u);
  EXPECT_FALSE(r.inputs[0].held);
  EXPECT_TRUE(r.inputs[1].held);
  EXPECT_EQ(r.inputs[1].design_value, r.inputs[1].nominal);
  EXPECT_EQ(r.points.front().u.size(), 1u);  // one coordinate of u
}

}  // namespace
}  // namespace stepsynth::robust
