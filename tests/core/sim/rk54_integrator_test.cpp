// The Runge-Kutta 5(4) integrator with each of its pairs (Dormand-Prince,
// Tsitouras): the order conditions of the coefficients, accuracy and order
// on exponential decay, dense output, root location on the interpolant,
// direction filtering, continuing past a root, restarts, stop times and the
// harmonic oscillator's energy.
#include "core/sim/rk54_integrator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/rk54_pairs.hpp"
#include "tests/core/sim/integrator_test_systems.hpp"

namespace stepsynth {
namespace {

using testing::StepUntilEvent;

/// A pair's Butcher tableau as arrays: nodes c, weights a (row 7 = the
/// 5th-order solution b, FSAL), and the embedded 4th-order weights b - e.
struct Tableau {
  std::array<double, 7> c{};
  std::array<std::array<double, 7>, 7> a{};
  std::array<double, 7> b{}, embedded{};
};
template <class P>
Tableau TableauOf() {
  Tableau t;
  t.c = {0.0, P::c2, P::c3, P::c4, P::c5, 1.0, 1.0};
  t.a[1] = {P::a21};
  t.a[2] = {P::a31, P::a32};
  t.a[3] = {P::a41, P::a42, P::a43};
  t.a[4] = {P::a51, P::a52, P::a53, P::a54};
  t.a[5] = {P::a61, P::a62, P::a63, P::a64, P::a65};
  t.a[6] = {P::a71, P::a72, P::a73, P::a74, P::a75, P::a76};
  t.b = t.a[6];
  const std::array<double, 7> e = {P::e1, P::e2, P::e3, P::e4, P::e5, P::e6, P::e7};
  for (int i = 0; i < 7; ++i) t.embedded[i] = t.b[i] - e[i];
  return t;
}

/// The residuals of the order conditions up to `order` (the 1, 1, 2, 4, 9
/// rooted trees of orders 1 to 5) for weights w of the tableau's stages,
/// integrated over [0, s]: sum w_i Phi_i(tree) - s^order(tree) / gamma(tree).
/// s = 1 gives the conditions of a step's solution, s < 1 those of an
/// interpolant b(s).
std::vector<double> OrderResiduals(const Tableau& t, const std::array<double, 7>& w, int order, double s = 1.0) {
  using V = std::array<double, 7>;
  auto times = [](const V& x, const V& y) { V z{}; for (int i = 0; i < 7; ++i) z[i] = x[i] * y[i]; return z; };
  auto A = [&](const V& x) { V z{}; for (int i = 0; i < 7; ++i) for (int j = 0; j < 7; ++j) z[i] += t.a[i][j] * x[j]; return z; };
  auto dot = [&](const V& x) { double d = 0.0; for (int i = 0; i < 7; ++i) d += w[i] * x[i]; return d; };
  const V one = {1, 1, 1, 1, 1, 1, 1}, c = t.c;
  const V c2 = times(c, c), c3 = times(c2, c), Ac = A(c), Ac2 = A(c2), AAc = A(Ac);
  std::vector<double> r = {dot(one) - s};
  if (order >= 2) r.push_back(dot(c) - s * s / 2);
  if (order >= 3) r.insert(r.end(), {dot(c2) - std::pow(s, 3) / 3, dot(Ac) - std::pow(s, 3) / 6});
  if (order >= 4)
    r.insert(r.end(), {dot(c3) - std::pow(s, 4) / 4, dot(times(c, Ac)) - std::pow(s, 4) / 8,
                       dot(Ac2) - std::pow(s, 4) / 12, dot(AAc) - std::pow(s, 4) / 24});
  if (order >= 5)
    r.insert(r.end(), {dot(times(c3, c)) - 1.0 / 5, dot(times(c2, Ac)) - 1.0 / 10, dot(times(Ac, Ac)) - 1.0 / 20,
                       dot(times(c, Ac2)) - 1.0 / 15, dot(times(c, AAc)) - 1.0 / 30, dot(A(c3)) - 1.0 / 20,
                       dot(A(times(c, Ac))) - 1.0 / 40, dot(A(Ac2)) - 1.0 / 60, dot(A(AAc)) - 1.0 / 120});
  return r;
}

double MaxAbs(const std::vector<double>& r) {
  double m = 0.0;
  for (double x : r) m = std::max(m, std::abs(x));
  return m;
}

template <class P>
void ExpectPairOrders(const char* name) {
  const Tableau t = TableauOf<P>();
  for (int i = 1; i < 7; ++i) {
    double row = 0.0;
    for (double a : t.a[i]) row += a;
    EXPECT_NEAR(row, t.c[i], 1e-15) << name << " row " << i << ": c_i = sum_j a_ij";
  }
  EXPECT_LT(MaxAbs(OrderResiduals(t, t.b, 5)), 2e-15) << name << ": the solution is of order 5";
  EXPECT_LT(MaxAbs(OrderResiduals(t, t.embedded, 4)), 2e-15) << name << ": the embedded solution of order 4";
  EXPECT_GT(MaxAbs(OrderResiduals(t, t.embedded, 5)), 1e-5) << name << ": ... and not of order 5 (else no estimate)";
}

TEST(Rk54Pairs, DormandPrinceSatisfiesTheOrderConditions) { ExpectPairOrders<rk54::DormandPrince>("DOPRI5"); }

TEST(Rk54Pairs, TsitourasSatisfiesTheOrderConditionsAndItsInterpolantIsOfOrderFour) {
  ExpectPairOrders<rk54::Tsitouras>("TSIT5");
  const Tableau t = TableauOf<rk54::Tsitouras>();
  for (double s : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    std::array<double, 7> w{};
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 4; ++j) w[i] += rk54::kTsitourasDense[i][j] * std::pow(s, j + 1);
    // The interpolant's coefficients reach 88 in magnitude: 16 digits of them
    // leave residuals of ~1e-14.
    EXPECT_LT(MaxAbs(OrderResiduals(t, w, 4, s)), 5e-14) << "b(s) at s = " << s;
    if (s == 1.0) {
      for (int i = 0; i < 7; ++i) EXPECT_NEAR(w[i], t.b[i], 5e-14) << "b_" << i + 1 << "(1) = b_" << i + 1;
    }
  }
}

/// Every behaviour below holds for both pairs.
class EachPair : public ::testing::TestWithParam<Rk54Pair> {
 protected:
  Rk54Options Options(double rtol = 1e-8, double atol = 1e-10, double max_step = 0.05) const {
    return Rk54Options{rtol, atol, max_step, GetParam()};
  }
};

/// x'' = -x as (x, v); guard g0 = x (both directions).
class Oscillator final : public OdeSystem {
 public:
  int Rhs(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -y[0];
    return 0;
  }
  int Guards(double, const double* y, double* g) override {
    g[0] = y[0];
    return 0;
  }
};

TEST_P(EachPair, IntegratesExponentialDecayToTolerance) {
  testing::Decay sys;
  Rk54Integrator dp(1, 3, &sys, Options());
  // No guard crosses before 0.2 (g1 does at 0.25): none fires.
  ASSERT_NO_FATAL_FAILURE(testing::ExpectDecayAndDenseOutput(dp, 0.2, 1e-9));
  EXPECT_EQ(sys.rhs, dp.Stats().rhs_evals);
}

TEST_P(EachPair, ErrorShrinksWithTheTolerance) {
  double previous = 1.0;
  for (double rtol : {1e-4, 1e-7, 1e-10}) {
    testing::Decay sys;
    Rk54Integrator dp(1, 3, &sys, Options(rtol, rtol * 1e-2, 0.05));
    double y = 1.0, t = 0.0;
    dp.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.2);
    ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
    const double err = std::abs(y - std::exp(-0.2));
    EXPECT_LT(err, 10.0 * rtol) << "rtol " << rtol;
    EXPECT_LE(err, previous);
    previous = err;
  }
}

TEST_P(EachPair, LocatesRootsAccuratelyAndFiltersDirections) {
  testing::Decay sys;
  Rk54Integrator dp(1, 3, &sys, Options());
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kFalling, GuardDirection::kFalling, GuardDirection::kFalling}, 2.0);  // g1 increases at 0.25: hidden
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, std::log(2.0), 1e-9);
  EXPECT_NEAR(y, 0.5, 1e-9);
  EXPECT_EQ(dp.FiredGuards()[0], -1);
  EXPECT_EQ(dp.FiredGuards()[1], 0);
  // Continues from the root without a restart; the fired guard does not refire.
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], 0);
  EXPECT_EQ(dp.FiredGuards()[2], -1);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 2.0);
  EXPECT_NEAR(y, std::exp(-2.0), 1e-9);
}

TEST_P(EachPair, ReportsIncreasingRootsWhenAllowed) {
  testing::Decay sys;
  Rk54Integrator dp(1, 3, &sys, Options());
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kRising, GuardDirection::kBoth}, 2.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.25, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[1], +1);
}

// A guard whose direction is GuardDirection::kNone is left out of the scans until
// the next restart. The system promises such a guard stays constant; Decay's
// do not, which shows they are not looked at. A restart that marks them
// active scans them again.
TEST_P(EachPair, LeavesOutAGuardMarkedInactiveUntilTheNextRestart) {
  testing::Decay sys;
  Rk54Integrator dp(1, 3, &sys, Options());
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kNone, GuardDirection::kNone, GuardDirection::kFalling}, 2.0);  // g0 (at ln 2) and g1 (0.25) left out
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.75, 1e-12);
  EXPECT_EQ(dp.FiredGuards(), (std::vector<int>{0, 0, -1}));
  y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kFalling, GuardDirection::kNone, GuardDirection::kNone}, 2.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, std::log(2.0), 1e-9);
  EXPECT_EQ(dp.FiredGuards(), (std::vector<int>{-1, 0, 0}));
}

TEST_P(EachPair, OscillatorZeroCrossingsAndEnergy) {
  Oscillator sys;
  Rk54Integrator dp(2, 1, &sys, Options(1e-10, 1e-12, 0.05));
  double y[2] = {1.0, 0.0}, t = 0.0;
  dp.Restart(0.0, y, {GuardDirection::kBoth}, 10.0);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(StepUntilEvent(dp, &t, y), StepStatus::kRoot);
    EXPECT_NEAR(t, pi / 2 + k * pi, 1e-8);
    EXPECT_EQ(dp.FiredGuards()[0], k % 2 == 0 ? -1 : +1);
  }
  EXPECT_NEAR(y[0] * y[0] + y[1] * y[1], 1.0, 1e-8);
}

TEST_P(EachPair, SumsCountersOverRestarts) {
  testing::Decay sys;
  Rk54Integrator dp(1, 3, &sys, Options());
  double y = 1.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.1);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  const long first = dp.Stats().steps;
  y = 2.0 * y;  // a reset: the restart starts from the new state
  dp.Restart(t, &y, {GuardDirection::kBoth, GuardDirection::kBoth, GuardDirection::kBoth}, 0.2);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kReachedStop);
  EXPECT_EQ(dp.Stats().restarts, 1);
  EXPECT_GT(dp.Stats().steps, first);
  EXPECT_GE(dp.Stats().rhs_evals, 6 * dp.Stats().steps);
  EXPECT_NEAR(y, 2.0 * std::exp(-0.2), 1e-9);
}

TEST_P(EachPair, NeverStepsPastTheStopOrTheMaxStep) {
  Oscillator sys;
  Rk54Integrator dp(2, 1, &sys, Options(1e-6, 1e-8, 0.01));
  double y[2] = {1.0, 0.0}, t = 0.0;
  dp.Restart(0.0, y, {GuardDirection::kRising}, 0.37);
  double t_prev = 0.0;
  StepStatus s = StepStatus::kStepped;
  while (s == StepStatus::kStepped) {
    s = dp.Step(&t, y);
    EXPECT_LE(t - t_prev, 0.01 + 1e-15);
    t_prev = t;
  }
  EXPECT_EQ(s, StepStatus::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 0.37);
}

TEST_P(EachPair, DenseOutputOfEveryKindOfStepAndAfterARestart) {
  // The dense output is built on first use: after a plain step (from the
  // buffers the FSAL swap left), after a root (by the root search) and, before
  // any step, it is the restart state.
  Oscillator sys;
  Rk54Integrator dp(2, 1, &sys, Options(1e-10, 1e-12, 0.05));
  double y[2] = {1.0, 0.0}, t = 0.0, yi[2];
  dp.Restart(0.0, y, {GuardDirection::kBoth}, 10.0);
  dp.Interpolate(0.0, yi);
  EXPECT_EQ(yi[0], 1.0);
  EXPECT_EQ(yi[1], 0.0);
  const double pi = std::acos(-1.0);
  int roots = 0, steps = 0;
  while (roots < 2) {
    const double t_before = t;
    const StepStatus s = dp.Step(&t, y);
    ASSERT_NE(s, StepStatus::kFailed);
    roots += s == StepStatus::kRoot;
    ++steps;
    for (double f : {0.25, 0.5, 0.9, 1.0}) {
      const double ts = t_before + f * (t - t_before);
      dp.Interpolate(ts, yi);
      EXPECT_NEAR(yi[0], std::cos(ts), 1e-8) << "t = " << ts;
      EXPECT_NEAR(yi[1], -std::sin(ts), 1e-8) << "t = " << ts;
    }
  }
  EXPECT_NEAR(t, 1.5 * pi, 1e-8);
  EXPECT_GT(steps, 2 * roots);  // plain steps were checked, too
  dp.Restart(t, y, {GuardDirection::kBoth}, 10.0);
  dp.Interpolate(t, yi);
  EXPECT_EQ(yi[0], y[0]);
  EXPECT_EQ(yi[1], y[1]);
}

/// y' = 1 from y(0) = 0 (so y = t, which every step gets exactly and the
/// steps grow to max_step). Guard 0 = y - 0.3. Guard 1 = 1 or, if `hide`,
/// from the end of the step that holds t = 0.3 on, (t - a)(t - b) with a
/// before 0.3 and b after it, both inside that step: it changes sign inside
/// the step but not over it (its values before are positive either way).
/// Counts the evaluations of every guard and those of some only.
class HiddenCrossing final : public OdeSystem {
 public:
  explicit HiddenCrossing(bool hide) : hide_(hide) {}
  int Rhs(double, const double*, double* ydot) override {
    ydot[0] = 1.0;
    return 0;
  }
  int Guards(double t, const double* y, double* g) override {
    ++every;
    if (hide_ && !placed_ && t > 0.3) {
      a = last_ + 0.5 * (0.3 - last_), b = 0.3 + 0.5 * (t - 0.3);
      placed_ = true;
    }
    if (!placed_) last_ = t;
    g[0] = y[0] - 0.3;
    g[1] = placed_ ? (t - a) * (t - b) : 1.0;
    return 0;
  }
  int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) override {
    ++some;
    for (int i : which) {
      if (i != 0) return Guards(t, y, g);
      g[0] = y[0] - 0.3;
    }
    return 0;
  }
  long every = 0, some = 0;
  double a = 0.0, b = 0.0;

 private:
  bool hide_;
  bool placed_ = false;
  double last_ = 0.0;
};

TEST_P(EachPair, SearchesARootOverTheGuardsThatChangeSignAndEvaluatesEveryGuardAtIt) {
  HiddenCrossing sys(false);
  Rk54Integrator dp(1, 2, &sys, Options(1e-8, 1e-10, 0.5));
  double y = 0.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kRising, GuardDirection::kFalling}, 1.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], +1);
  EXPECT_EQ(dp.FiredGuards()[1], 0);
  EXPECT_GE(sys.some, 1);  // the search's inner points: guard 0 only
  // Every guard at the restart, at each step's end and once at the root.
  EXPECT_EQ(sys.every, dp.Stats().steps + 2);
  EXPECT_EQ(dp.Stats().root_evals, sys.every + sys.some);
}

TEST_P(EachPair, FindsAnEarlierRootOfAGuardThatCrossesAndReturnsWithinTheStep) {
  HiddenCrossing sys(true);
  Rk54Integrator dp(1, 2, &sys, Options(1e-8, 1e-10, 0.5));
  double y = 0.0, t = 0.0;
  dp.Restart(0.0, &y, {GuardDirection::kRising, GuardDirection::kFalling}, 1.0);
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  ASSERT_GT(sys.a, 0.0);  // the step that holds 0.3 also held a and b
  ASSERT_LT(sys.a, 0.3);
  EXPECT_NEAR(t, sys.a, 1e-12);
  EXPECT_NEAR(y, sys.a, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], 0);
  EXPECT_EQ(dp.FiredGuards()[1], -1);
  // Continuing, guard 0's root at 0.3 comes next.
  ASSERT_EQ(StepUntilEvent(dp, &t, &y), StepStatus::kRoot);
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_EQ(dp.FiredGuards()[0], +1);
}

INSTANTIATE_TEST_SUITE_P(Rk54Integrator, EachPair,
                         ::testing::Values(Rk54Pair::kDormandPrince, Rk54Pair::kTsitouras),
                         [](const ::testing::TestParamInfo<Rk54Pair>& info) {
                           return info.param == Rk54Pair::kTsitouras ? "Tsitouras" : "DormandPrince";
                         });

}  // namespace
}  // namespace stepsynth
