// Test-only reference for SolveDynamics' solve (core/model/phase_dynamics.cpp):
// the phase's set-up (SetUpPhaseEquations), the reduced system summed in full
// over every weight and solved by Eigen's pivoted LU of a dynamic-size
// matrix, with the rail friction's second pass when the rail's normal force
// comes out of the wrong sign. The production solve sums over the nonzero
// weights and solves in closed form (small_linear_solve.hpp); it must agree
// to round-off (small_linear_solve_test.cpp).
#pragma once

#include <Eigen/Dense>

#include "core/model/phase_equations.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth::testing {

struct ReferenceSolve {
  Eigen::Vector4d qdd = Eigen::Vector4d::Zero();  ///< accelerations of (X, Z, theta, delta)
  double rail_normal = 0.0;                      ///< the rail's normal force on the slider, N
  bool ok = true;                                ///< false: a singular reduced system
};

inline ReferenceSolve SolveDynamicsReference(const RigidModel& model, const Phase& phase, Pivot pivot,
                                             double accel, const double* y) {
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  constexpr int kTheta = 2, kDelta = 3;
  PhaseCase pc;
  PhaseEquations eq;
  SetUpPhaseEquations(model, phase, pivot, accel, y, &pc, &eq);
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  Eigen::Vector4d h = mb.bias;
  if (model.simple_torque && pc.prescribed) h(kTheta) += model.wheel_radius * model.total_mass * accel;
  const double fric_t = RailFrictionFactor(model, phase, y[4 + kDelta]);
  ReferenceSolve out;
  double sigma = 1.0;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix4d A = mb.mass;
    Eigen::Vector4d hh = h;
    if (fric_t != 0.0) {
      const double f = model.rail_friction * sigma * fric_t;
      A.row(kDelta) += f * mb.rail_normal_row.transpose();
      hh(kDelta) -= f * mb.rail_normal_offset;
    }
    Eigen::Vector4d qdd = eq.qdd_known;
    const int n = eq.n;
    if (n > 0) {
      SmallMatrix Ar(n, n);
      SmallVector br(n);
      const Eigen::Vector4d rhs = hh - A * eq.qdd_known;
      for (int i = 0; i < n; ++i) {
        br(i) = eq.weights.row(i).dot(rhs);
        for (int j = 0; j < n; ++j) Ar(i, j) = eq.weights.row(i).dot(A.col(eq.free_index[j]));
      }
      const SmallVector sol = Ar.partialPivLu().solve(br);
      for (int j = 0; j < n; ++j) qdd(eq.free_index[j]) = sol(j);
      out.ok = sol.allFinite();
    }
    out.qdd = qdd;
    out.rail_normal = mb.rail_normal_row.dot(qdd) + mb.rail_normal_offset;
    if (fric_t == 0.0 || sigma * out.rail_normal >= 0.0) break;
    sigma = -1.0;
  }
  return out;
}

}  // namespace stepsynth::testing
