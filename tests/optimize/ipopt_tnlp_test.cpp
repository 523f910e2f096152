// The Ipopt problem shared by the back-end and the polish
// (optimize/ipopt_tnlp.hpp): a derived class's four evaluations solve a
// bounded problem; an evaluation that refuses a point (false) or throws makes
// Ipopt back off, never crash; Continue() = false stops it.
#include "optimize/ipopt_tnlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "optimize/ipopt_application.hpp"

namespace stepsynth::optimize {
namespace {

/// min (u0 - 1)^2 + (u1 - 2)^2 s.t. 2 - u0 - u1 >= 0 on [-1, 3]^2; refuses
/// (or throws at) u0 > refuse_above.
class Quadratic : public ScaledTnlp {
 public:
  Quadratic(double refuse_above, bool throws, int stop_after)
      : ScaledTnlp({-1.0, -1.0}, {3.0, 3.0}, {-0.5, -0.5}, 1),
        refuse_above_(refuse_above), throws_(throws), stop_after_(stop_after) {}
  int refused = 0;

 protected:
  bool Good(const double* u) {
    if (u[0] <= refuse_above_) return true;
    ++refused;
    if (throws_) throw std::runtime_error("simulation diverged");
    return false;
  }
  bool Objective(const double* u, double* f) override {
    if (!Good(u)) return false;
    *f = std::pow(u[0] - 1.0, 2) + std::pow(u[1] - 2.0, 2);
    return true;
  }
  bool Constraints(const double* u, double* g) override {
    if (!Good(u)) return false;
    g[0] = 2.0 - u[0] - u[1];
    return true;
  }
  bool ObjectiveGradient(const double* u, double* grad) override {
    grad[0] = 2 * (u[0] - 1.0);
    grad[1] = 2 * (u[1] - 2.0);
    return true;
  }
  bool Jacobian(const double*, double* values) override {
    values[0] = values[1] = -1.0;
    return true;
  }
  bool Continue() override { return ++iterations_seen_ <= stop_after_; }

 private:
  double refuse_above_;
  bool throws_;
  int stop_after_;
  int iterations_seen_ = 0;
};

Ipopt::ApplicationReturnStatus Solve(Quadratic* raw) {
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = raw;
  std::string error;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication(IpoptSettings{}, &error);
  EXPECT_TRUE(Ipopt::IsValid(app)) << error;
  return app->OptimizeTNLP(tnlp);
}

TEST(ScaledTnlp, SolvesABoundedConstrainedProblem) {
  auto* q = new Quadratic(10.0, false, 1000);
  Ipopt::SmartPtr<Ipopt::TNLP> keep = q;
  EXPECT_EQ(Solve(q), Ipopt::Solve_Succeeded);
  ASSERT_EQ(q->solution().size(), 2u);
  EXPECT_NEAR(q->solution()[0], 0.5, 1e-6);
  EXPECT_NEAR(q->solution()[1], 1.5, 1e-6);
}

TEST(ScaledTnlp, ARefusedOrThrowingEvaluationMakesIpoptBackOff) {
  for (bool throws : {false, true}) {
    auto* q = new Quadratic(0.3, throws, 1000);  // the optimum's x = 0.5 is refused
    Ipopt::SmartPtr<Ipopt::TNLP> keep = q;
    Solve(q);
    EXPECT_GT(q->refused, 0) << throws;
    ASSERT_EQ(q->solution().size(), 2u);
    EXPECT_LE(q->solution()[0], 0.3) << throws;  // every iterate is an accepted point
  }
}

TEST(ScaledTnlp, ContinueFalseStopsIpopt) {
  auto* q = new Quadratic(10.0, false, 2);
  Ipopt::SmartPtr<Ipopt::TNLP> keep = q;
  EXPECT_EQ(Solve(q), Ipopt::User_Requested_Stop);
  EXPECT_LE(q->iterations(), 2);
}

}  // namespace
}  // namespace stepsynth::optimize
