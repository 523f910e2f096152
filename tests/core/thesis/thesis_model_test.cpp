// The thesis model family: the Appendix B program's first step by hand, the
// Euler reproduction deterministic, stable and pinned, CVODE as its converged
// limit, the pop-up trigger "wherever the robot is", and the CLI command of
// the issue.
#include "core/thesis/thesis_model.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/thesis/thesis_equations.hpp"

namespace stepsynth {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

Scenario Final(IntegratorKind i = IntegratorKind::kEuler, double dt = 1e-3) {
  Scenario s = LoadScenarioToml(STEPSYNTH_SOURCE_DIR "/examples/thesis_final.toml");
  s.simulation.model = ModelFamily::kThesis;
  s.simulation.integrator = i;
  s.simulation.dt_s = dt;
  s.simulation.sample_rate_hz = 1000;
  return s;
}

double EventTime(const Result& r, const std::string& kind) {
  for (const Event& e : r.events) {
    if (ToString(e) == kind) return e.t_s;
  }
  return NAN;
}

TEST(ThesisModel, InitialDataAndFirstTickByHand) {
  const Scenario s = Final();
  const thesis::Params p = thesis::Params::From(s);
  const thesis::Data d0 = thesis::InitialData(p, s);
  // main(): R2 = (M g a_x + b_x m g) / L, R1 = (m + M) g - R2, d_T = R / K_tire.
  const double g = thesis::kG;
  const double R2 = (p.M * g * p.a_x + p.b_x0 * p.m * g) / p.L;
  const double R1 = (p.m + p.M) * g - R2;
  EXPECT_NEAR(d0.d_T2, R2 / 2500, 1e-15);
  EXPECT_NEAR(d0.d_T1, R1 / 2500, 1e-15);
  EXPECT_NEAR(d0.theta, std::asin((R1 - R2) / 2500 / p.L), 1e-15);
  thesis::RunState rs;
  const thesis::Data d1 = thesis::Tick(p, s.profile.knots(), 1e-3, d0, rs);
  // At rest (sign 0, alpha 0, omega 0): mass_acc = g sin(theta0) + a cos(theta0).
  EXPECT_NEAR(d1.mass_acc, g * std::sin(d0.theta) + 3.65 * std::cos(d0.theta), 1e-12);
  EXPECT_NEAR(d1.mass_vel, d1.mass_acc * 1e-3, 1e-15);
  EXPECT_NEAR(d1.deflect, d1.mass_vel * 1e-3, 1e-18);  // semi-implicit: uses the new mass_vel
  EXPECT_DOUBLE_EQ(d1.v, 0.2 + 3.65 * 1e-3);            // from last step's a
  EXPECT_DOUBLE_EQ(d1.x, 0.2 * 1e-3);                   // from last step's v
  EXPECT_DOUBLE_EQ(d1.thetadot, 0.0);                   // from last step's thetadotdot = 0
  EXPECT_FALSE(rs.pop_up);
}

TEST(ThesisModel, EulerIsDeterministic) {
  const Result a = Simulate(Final()), b = Simulate(Final());
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].theta_rad, b.trajectory[i].theta_rad);
    EXPECT_EQ(a.trajectory[i].delta_m, b.trajectory[i].delta_m);
  }
  EXPECT_EQ(a.events.size(), b.events.size());
}

// The Appendix B program's trajectory for thesis_final (1 ms Euler). Pinned:
// any change to the reproduction must be deliberate (docs/thesis-reproduction.md).
TEST(ThesisModel, EulerReproductionPinned) {
  const Result r = Simulate(Final());
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_NEAR(EventTime(r, "front_liftoff"), 0.341, 1e-9);
  EXPECT_NEAR(EventTime(r, "pop_up_start"), 1.048, 1e-9);
  EXPECT_NEAR(r.peaks.theta_max_rad * kDeg, 41.3333, 1e-3);
  EXPECT_NEAR(r.peaks.theta_max_time_s, 0.810, 1e-9);
  ASSERT_GT(r.trajectory.size(), 500u);
  EXPECT_NEAR(r.trajectory[500].t_s, 0.5, 1e-9);
  EXPECT_NEAR(r.trajectory[500].theta_rad * kDeg, 8.65, 0.01);
}

TEST(ThesisModel, EulerIsStableAndConvergesToCvode) {
  const Result e1 = Simulate(Final(IntegratorKind::kEuler, 1e-3));
  const Result e01 = Simulate(Final(IntegratorKind::kEuler, 1e-4));
  const Result cv = Simulate(Final(IntegratorKind::kCvode));
  ASSERT_EQ(cv.outcome, Outcome::kTimeout) << cv.message;
  double gap1 = 0, gap01 = 0;
  const size_t n = std::min({e1.trajectory.size(), e01.trajectory.size(), cv.trajectory.size()});
  ASSERT_GT(n, 2000u);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(e1.trajectory[i].theta_rad));
    // The sample at index i is the same instant in all three runs.
    if (e1.trajectory[i].t_s < 0.9) {  // before the pop-up: smooth dynamics, first-order convergence
      gap1 = std::max(gap1, std::fabs(e1.trajectory[i].theta_rad - cv.trajectory[i].theta_rad));
      gap01 = std::max(gap01, std::fabs(e01.trajectory[i].theta_rad - cv.trajectory[i].theta_rad));
    }
  }
  EXPECT_LT(gap1 * kDeg, 1.0);
  EXPECT_LT(gap01, 0.25 * gap1);  // ten times smaller steps, about ten times closer
  EXPECT_NEAR(EventTime(cv, "pop_up_start"), EventTime(e1, "pop_up_start"), 0.01);
}

TEST(ThesisModel, PopUpStartsWhereverTheRobotIs) {
  for (IntegratorKind i : {IntegratorKind::kEuler, IntegratorKind::kCvode}) {
    Scenario s = Final(i);
    s.step.gap_m = 20.0;  // the step is far away: the thesis lands on it anyway
    const Result r = Simulate(s);
    EXPECT_FALSE(std::isnan(EventTime(r, "pop_up_start")));
    EXPECT_NE(r.message.find("not over the step"), std::string::npos) << r.message;
    s.thesis.step_geometry = true;  // with the step's geometry there is no pop-up
    const Result g = Simulate(s);
    EXPECT_TRUE(std::isnan(EventTime(g, "pop_up_start"))) << g.message;
  }
}

TEST(ThesisModel, DispatchedBySimulateAndFillsTheResult) {
  Scenario s = Final(IntegratorKind::kCvode);
  const Result r = Simulate(s);
  EXPECT_FALSE(r.trajectory.empty());
  EXPECT_GT(r.solver.steps, 0);
  EXPECT_TRUE(std::isfinite(r.margins.tip_margin_rad));
  EXPECT_TRUE(std::isnan(r.margins.traction_margin));  // not defined for the thesis model
  EXPECT_EQ(r.trajectory.front().phase.Name(), "BOTH_DOWN");
}

TEST(ThesisModel, IssueCommandWritesTheProgramsTrajectory) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stepsynth_thesis_cli";
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "out.csv").string();
  const std::string cmd = std::string(STEPSYNTH_CLI) + " simulate " + STEPSYNTH_SOURCE_DIR +
                          "/examples/thesis_final.toml --model thesis --integrator euler --dt 0.001 --csv " +
                          csv + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  double theta_at_half = NAN;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (rows > 0 && f.size() > 3 && std::fabs(std::stod(f[0]) - 0.5) < 1e-9) theta_at_half = std::stod(f[3]);
    ++rows;
  }
  EXPECT_EQ(rows, 1 + 601);  // header + 200 Hz over 3 s
  const Result r = Simulate(Final());
  EXPECT_NEAR(theta_at_half, r.trajectory[500].theta_rad, 1e-12);
}

// On flat ground there is nothing to climb: the pop-up completing (theta back
// to 0) is not a climb, and the run says why (as the rigid model does there).
TEST(ThesisModel, FlatGroundIsNeverClimbed) {
  Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  s.step.height_m = 0.0;
  s.simulation.model = ModelFamily::kThesis;
  const Result r = Simulate(s);
  EXPECT_NE(r.outcome, Outcome::kClimbed) << r.message;
  EXPECT_NE(r.message.find("flat ground"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace stepsynth
