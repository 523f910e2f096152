// The variational equation dS/dt = A(t) S + B(t) over one smooth segment of a
// run (between two nodes of the event loop), from its Jacobians at some of the
// segment's step points only: A = f_y and B = f_p (plus the dynamics' reading
// of the discrete values along their sensitivities) are known at those
// points, and A(t), B(t) at a Runge-Kutta stage in between are their Lagrange
// interpolant through the nearest `interpolation_points` of them
// (docs/sensitivities.md, "Method"). Within a segment the right-hand side is
// smooth in t (events and profile knots are nodes), so the interpolant's error
// is O(H^P) for P points H apart; the integration itself is Dormand-Prince's
// 5th-order solution weights over each step [t_j, t_{j+1}] of the segment, or
// the classic 4th-order Runge-Kutta (SegmentScheme).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The Jacobians of the right-hand side at one step point of a segment.
struct JacobianPoint {
  double t = 0.0;  ///< s
  /// d f / d y (kStateSize x kStateSize; 1/s and the state's units).
  Eigen::Matrix<double, kStateSize, kStateSize> a = Eigen::Matrix<double, kStateSize, kStateSize>::Zero();
  /// d f / d p_k per parameter k (kStateSize x parameters; SI per SI).
  Eigen::Matrix<double, kStateSize, Eigen::Dynamic> b;
};

/// How S is integrated over each step of the segment.
enum class SegmentScheme {
  /// Dormand-Prince's six stages and 5th-order weights: four stages between
  /// the step's ends take the interpolant.
  kDormandPrince,
  /// The classic 4th-order Runge-Kutta (1/6, 1/3, 1/3, 1/6): its stages lie
  /// at the step's ends and its midpoint, so one interpolation per step and
  /// four products A S instead of six. 4th order, as the cubic interpolant's
  /// error (O(H^4) per unit time) already is (docs/sensitivities.md, "Cost").
  kRungeKutta4,
};

/// S at times[0] is `s` (kStateSize x parameters); S is integrated over each
/// step [times[j], times[j+1]] and on return `s_at[j]` is S at times[j]
/// (s_at[0] the initial S) and `s` is S at times.back(). `points` hold the
/// Jacobians at some of the step times, in order, the first and the last
/// among them (a point every `stride` steps: see SensitivityOptions). A(t) and
/// B(t) at a stage are the Lagrange interpolant through `interpolation_points`
/// of them (2 to 8; at most the points there are): the two that bracket the
/// step, then the nearest others outwards, each skipped if closer than a
/// quarter of the bracket's length to the last one taken on its side (two
/// close points would amplify the Jacobians' difference noise by the ratio of
/// the spacings). Columns of A beyond the last one that is nonzero at some
/// point are not multiplied (the rigid model's energy columns).
/// Throws std::invalid_argument for interpolation points outside [2, 8],
/// times out of order, or points that are not among the times or do not
/// include both ends.
using SensitivityMatrix = Eigen::Matrix<double, kStateSize, Eigen::Dynamic>;
void IntegrateVariationalSegment(const std::vector<JacobianPoint>& points, const std::vector<double>& times,
                                 int interpolation_points, SensitivityMatrix& s, std::vector<SensitivityMatrix>& s_at,
                                 SegmentScheme scheme = SegmentScheme::kDormandPrince);

}  // namespace stepsynth
