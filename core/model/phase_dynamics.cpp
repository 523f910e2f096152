// SolveDynamics (declared in core/model/rigid_model.hpp): a contact phase's
// equations of motion solved for the accelerations and the contact forces.
// The known accelerations of the phase (a contact fixes Z, two fix theta, a
// prescribed drive fixes X, an end stop fixes delta) leave one equation per
// free coordinate: a combination of the dynamics rows in which the unknown
// contact forces cancel (docs/model.md §2-§4).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/model/compliant_corner.hpp"
#include "core/model/drivetrain.hpp"
#include "core/model/phase_equations.hpp"
#include "core/model/pitch_trig.hpp"
#include "core/model/rigid_model.hpp"
#include "core/model/small_linear_solve.hpp"

// The contact solve is one body, its pieces inlined (docs/performance.md:
// the inliner's choices here move a run's instruction count by 1 % - 4 %).
#define STEPSYNTH_ALWAYS_INLINE [[gnu::always_inline]] inline

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector4d;
using Equations = PhaseEquations;

enum Coordinate { kX = 0, kZ = 1, kTheta = 2, kDelta = 3 };

bool SliderFixed(const Phase& phase) { return phase.slider != SliderState::kFree; }

/// Generalised directions of the contact forces of a phase whose driven
/// tyres slip: per wheel in contact its normal plus -sigma mu times its
/// traction direction (if driven), then the end stop's. Columns; rear-pivot
/// order: pivot wheel, other wheel, stop.
Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> SlipForceDirections(const RigidModel& model, const Phase& phase,
                                                                      Pivot pivot, const double* y) {
  double c, s;
  PitchCosSin(y[kTheta], c, s);
  const double sigma = phase.slip == Slip::kForward ? 1.0 : -1.0;
  const double Lo = model.OtherOffset(pivot), rt = model.traction_arm;
  const bool pivot_is_rear = pivot == Pivot::kRear;
  const bool touches[2] = {pivot_is_rear ? phase.RearTouches() : phase.FrontTouches(),
                           pivot_is_rear ? phase.FrontTouches() : phase.RearTouches()};
  const bool driven[2] = {model.Driven(pivot_is_rear), model.Driven(!pivot_is_rear)};
  const double lever[2] = {0.0, Lo};
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> W(4, 0);
  for (int k = 0; k < 2; ++k) {
    if (!touches[k]) continue;
    Vector4d w(0.0, 1.0, lever[k] * c, 0.0);
    if (driven[k]) w -= sigma * model.tire_friction * Vector4d(1.0, 0.0, rt - lever[k] * s, 0.0);
    W.conservativeResize(4, W.cols() + 1);
    W.col(W.cols() - 1) = w;
  }
  if (SliderFixed(phase)) {
    W.conservativeResize(4, W.cols() + 1);
    W.col(W.cols() - 1) = Vector4d(0.0, 0.0, 0.0, 1.0);
  }
  return W;
}

STEPSYNTH_ALWAYS_INLINE
PhaseCase Classify(const RigidModel& model, const Phase& phase, Pivot pivot) {
  PhaseCase pc;
  pc.contacts = phase.ContactCount();
  pc.pivot_is_rear = pivot == Pivot::kRear;
  pc.pivot_touches = pc.pivot_is_rear ? phase.RearTouches() : phase.FrontTouches();
  pc.pivot_driven = model.Driven(pc.pivot_is_rear);
  pc.two = pc.contacts == 2;
  pc.skid = phase.skid != Skid::kNone;
  pc.slipping = !pc.skid && phase.slip != Slip::kNone && pc.contacts > 0;
  // A driven wheel in contact whose axle follows the profile (not skidding or slipping).
  pc.prescribed = !pc.skid && !pc.slipping && (pc.two || (pc.contacts == 1 && pc.pivot_touches && pc.pivot_driven));
  // The motors at their limit (SaturationApplies holds where the run sets it):
  // the axle that would be prescribed moves under the limit torque instead.
  pc.saturated = pc.prescribed && phase.saturation != Saturation::kNone && model.drivetrain.torque_limited;
  if (pc.saturated) pc.prescribed = false;
  // The speed servo: likewise X is free under the servo's torque.
  pc.servo = pc.prescribed && model.drivetrain.servo && FlatDrivePhase(model, phase);
  if (pc.servo) pc.prescribed = false;
  pc.slider_fixed = SliderFixed(phase);
  return pc;
}

/// Fills eq.rows and eq.sparse from eq.weights.
STEPSYNTH_ALWAYS_INLINE
void FindSparseRows(Equations& eq) {
  eq.sparse = true;
  for (int k = 0; k < eq.n; ++k) {
    Equations::SparseRow& row = eq.rows[k];
    row.count = 0;
    for (int j = 0; j < 4; ++j) {
      if (eq.weights(k, j) == 0.0) continue;
      if (row.count == 2) {
        eq.sparse = false;
        return;
      }
      row.column[row.count] = j, row.weight[row.count] = eq.weights(k, j), ++row.count;
    }
  }
}

STEPSYNTH_ALWAYS_INLINE
Equations BuildEquations(const RigidModel& model, const Phase& phase, Pivot pivot, const PhaseCase& pc,
                         double accel, const double* y, double c, double s) {
  const double L = model.wheelbase;
  const double rt = model.traction_arm;
  std::array<bool, 4> known{};
  Equations eq;
  known[kZ] = pc.contacts > 0;
  known[kTheta] = pc.two;
  known[kX] = pc.prescribed;
  eq.qdd_known(kX) = pc.prescribed ? accel : 0.0;
  known[kDelta] = pc.slider_fixed;
  int& n = eq.n;
  Matrix4d& weights = eq.weights;
  for (int i = 0; i < 4; ++i)
    if (!known[i]) eq.free_index[n++] = i;
  for (int k = 0; k < n; ++k) weights(k, eq.free_index[k]) = 1.0;
  if (pc.contacts == 1 && pc.prescribed) {
    // theta row minus r times X row: moment balance about the contact point.
    for (int k = 0; k < n; ++k)
      if (eq.free_index[k] == kTheta) weights(k, kX) = -rt;
  }
  if (pc.contacts == 1 && pc.skid) {
    // The only (driven) wheel skids at zero load: X is free and the Z row,
    // with no normal force left in it, becomes an equation.
    for (int k = 0; k < n; ++k) {
      if (eq.free_index[k] == kX) {
        weights.row(k).setZero();
        weights(k, kZ) = 1.0;
      }
      if (eq.free_index[k] == kTheta) weights(k, kX) = -rt;
    }
  }
  if (pc.two && pc.skid) {
    // X is free; its row defines the traction. Replace it by the moment
    // balance that makes the skidding wheel's load zero.
    for (int k = 0; k < n; ++k) {
      if (eq.free_index[k] != kX) continue;
      weights.row(k).setZero();
      weights(k, kTheta) = 1.0;
      if (phase.skid == Skid::kRear) {  // rear (pivot) load zero: all load on the front
        weights(k, kZ) = -L * c;
        weights(k, kX) = -rt;
      } else {  // front load zero: the front's traction acts a height L s above the rear contact
        weights(k, kX) = -(rt - L * s);
      }
    }
  }
  // Tyre slip: X is free and every driven contact passes -sigma mu N with its
  // normal force N. The equations are the combinations of rows orthogonal to
  // every contact force's generalised direction (the complement of their span).
  if (pc.slipping) {
    eq.slip_dirs = SlipForceDirections(model, phase, pivot, y);
    const Matrix4d Q =
        Eigen::HouseholderQR<Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3>>(eq.slip_dirs).householderQ();
    for (int k = 0; k < n; ++k) weights.row(k) = Q.col(eq.slip_dirs.cols() + k).transpose();
  }
  FindSparseRows(eq);
  return eq;
}

/// The set-up for (phase, pivot) at this state and drive acceleration: the
/// workspace's, if it holds one for them (phase_equations.hpp), else made anew
/// there. Valid until the workspace's next use.
STEPSYNTH_ALWAYS_INLINE
const SolveWorkspace& PhaseSetUp(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                                 const double* y, double c, double s, SolveWorkspace& ws) {
  if (!(ws.valid && ws.pivot == pivot && ws.rear_driven == model.rear_driven &&
        ws.front_driven == model.front_driven && ws.traction_arm == model.traction_arm && ws.phase == phase)) {
    ws.pc = Classify(model, phase, pivot);
    ws.eq = BuildEquations(model, phase, pivot, ws.pc, accel, y, c, s);
    ws.phase = phase, ws.pivot = pivot;
    ws.rear_driven = model.rear_driven, ws.front_driven = model.front_driven;
    ws.traction_arm = model.traction_arm;
    ws.valid = !ws.pc.skid && !ws.pc.slipping;  // theta enters those set-ups
  }
  ws.eq.qdd_known(kX) = ws.pc.prescribed ? accel : 0.0;
  return ws;
}

/// The reduced system of N equations (eq.sparse) summed over the nonzero
/// weights only and solved in closed form: the dense sums of
/// SolveAccelerations without their zero terms, which add nothing (qdd_known
/// is zero but for X), so the same values. Writes the free accelerations.
template <int N>
STEPSYNTH_ALWAYS_INLINE
void SolveSparseReduced(const Equations& eq, const Matrix4d& A, const Vector4d& hh, Vector4d& qdd,
                        Dynamics& d) {
  Matrix4d Ar;
  Vector4d br, sol = Vector4d::Zero();  // zero: SolveSmallSystem writes the first N only
  const double known_x = eq.qdd_known(kX);
  for (int i = 0; i < N; ++i) {
    const Equations::SparseRow& row = eq.rows[i];
    const int c0 = row.column[0], c1 = row.column[1];
    const double w0 = row.weight[0], w1 = row.weight[1];
    if (row.count == 1) {
      br(i) = w0 * (hh(c0) - A(c0, kX) * known_x);
      for (int j = 0; j < N; ++j) Ar(i, j) = w0 * A(c0, eq.free_index[j]);
    } else {
      br(i) = w0 * (hh(c0) - A(c0, kX) * known_x) + w1 * (hh(c1) - A(c1, kX) * known_x);
      for (int j = 0; j < N; ++j) Ar(i, j) = w0 * A(c0, eq.free_index[j]) + w1 * A(c1, eq.free_index[j]);
    }
  }
  SolveSmallSystem(N, Ar, br, sol);
  for (int j = 0; j < N; ++j) qdd(eq.free_index[j]) = sol(j);
  if (!sol.template head<N>().allFinite()) d.ok = false;
}

/// Solves the reduced system for the accelerations, with the Coulomb rail
/// friction -mu |N| sign(delta') (sign smoothed by tanh, `fric_t`): N depends
/// on the accelerations, so it enters the delta row, and a second pass flips
/// the sign when N comes out negative. Returns the residual A qdd - h: the
/// generalised contact forces. Summed over the nonzero weights where the rows
/// allow (eq.sparse), in full otherwise (a tyre slip).
STEPSYNTH_ALWAYS_INLINE
Vector4d SolveAccelerations(const RigidModel& model, const MassMatrixAndBias& mb, const Equations& eq,
                            const Vector4d& h, double fric_t, Dynamics& d) {
  const int n = eq.n;
  double sigma = 1.0;
  Vector4d residual;
  for (int pass = 0; pass < 2; ++pass) {
    Matrix4d A = mb.mass;
    Vector4d hh = h;
    if (fric_t != 0.0) {
      const double f = model.rail_friction * sigma * fric_t;
      A.row(kDelta) += f * mb.rail_normal_row.transpose();
      hh(kDelta) -= f * mb.rail_normal_offset;
    }
    Vector4d qdd = eq.qdd_known;
    if (eq.sparse && n > 0) {
      switch (n) {
        case 1: SolveSparseReduced<1>(eq, A, hh, qdd, d); break;
        case 2: SolveSparseReduced<2>(eq, A, hh, qdd, d); break;
        case 3: SolveSparseReduced<3>(eq, A, hh, qdd, d); break;
        default: SolveSparseReduced<4>(eq, A, hh, qdd, d); break;
      }
    } else if (n > 0) {
      Matrix4d Ar;
      Vector4d br, sol = Vector4d::Zero();  // zero: SolveSmallSystem writes the first n only
      const Vector4d rhs_full = hh - A * eq.qdd_known;
      for (int i = 0; i < n; ++i) {
        br(i) = eq.weights.row(i).dot(rhs_full);
        for (int j = 0; j < n; ++j) Ar(i, j) = eq.weights.row(i).dot(A.col(eq.free_index[j]));
      }
      SolveSmallSystem(n, Ar, br, sol);
      for (int j = 0; j < n; ++j) qdd(eq.free_index[j]) = sol(j);
      if (!sol.head(n).allFinite()) d.ok = false;
    }
    d.qdd = qdd;
    residual = A * qdd - hh;
    d.rail_normal = mb.rail_normal_row.dot(qdd) + mb.rail_normal_offset;
    if (fric_t == 0.0 || sigma * d.rail_normal >= 0.0) break;
    sigma = -1.0;
  }
  return residual;
}

/// Decodes the wheels' loads and tractions, the end stop's force and the
/// friction requirement from the residuals (generalised constraint forces).
STEPSYNTH_ALWAYS_INLINE
void DecodeContactForces(const RigidModel& model, const Phase& phase, const PhaseCase& pc, const Equations& eq,
                         const Vector4d& residual, double c, double s, Dynamics& d,
                         double other_traction_given = std::numeric_limits<double>::quiet_NaN()) {
  const double L = model.wheelbase;
  const double rt = model.traction_arm;
  double pivot_load = 0.0, other_load = 0.0, pivot_traction = 0.0, other_traction = 0.0;
  double F = (pc.prescribed || pc.skid || pc.saturated || pc.servo) ? residual(kX) : 0.0;
  if (pc.slipping) {
    // residual = W N: the normal forces, and each driven tyre's friction.
    const Eigen::VectorXd N = eq.slip_dirs.colPivHouseholderQr().solve(residual);
    const double sigma = phase.slip == Slip::kForward ? 1.0 : -1.0;
    const bool other_touches = pc.pivot_is_rear ? phase.FrontTouches() : phase.RearTouches();
    int col = 0;
    if (pc.pivot_touches) pivot_load = N(col++);
    if (other_touches) other_load = N(col++);
    if (pc.slider_fixed) d.stop_force = N(col);
    pivot_traction = pc.pivot_driven ? -sigma * model.tire_friction * pivot_load : 0.0;
    other_traction = model.Driven(!pc.pivot_is_rear) ? -sigma * model.tire_friction * other_load : 0.0;
    F = pivot_traction + other_traction;
  } else if (pc.contacts == 1) {
    if (pc.pivot_touches) {
      pivot_load = pc.skid ? 0.0 : residual(kZ);
      pivot_traction = F;
    }
  } else if (pc.two) {
    const double n_total = residual(kZ);
    const double res_theta = residual(kTheta);
    const bool rear_only = model.drive == DriveLayout::kRear || phase.skid == Skid::kRear;
    const bool front_only = model.drive == DriveLayout::kFront || phase.skid == Skid::kFront;
    if (rear_only) {
      other_load = (res_theta - rt * F) / (L * c);
      pivot_traction = F;
    } else if (front_only) {
      other_load = (res_theta - (rt - L * s) * F) / (L * c);
      other_traction = F;
    } else if (!std::isnan(other_traction_given)) {
      // All-wheel drive with each axle's force given (the speed servo's):
      // the moment balance L c N_o = res_theta - r F + L s F_o.
      other_traction = other_traction_given;
      other_load = (res_theta - rt * F + L * s * other_traction) / (L * c);
      pivot_traction = F - other_traction;
    } else {
      // All-wheel drive: the split between the axles is statically
      // indeterminate for rigid wheels; take equal friction utilisation.
      const double u = n_total != 0.0 ? F / n_total : 0.0;
      other_load = (res_theta - rt * F) / (L * (c - s * u));
      other_traction = u * other_load;
      pivot_traction = F - other_traction;
    }
    pivot_load = n_total - other_load;
    if (phase.skid == Skid::kRear) pivot_load = 0.0;   // exact by construction; kill round-off
    if (phase.skid == Skid::kFront) other_load = 0.0;
  }
  if (pc.slider_fixed && !pc.slipping) d.stop_force = residual(kDelta);

  if (pc.pivot_is_rear) {
    d.rear_load = pivot_load, d.front_load = other_load;
    d.rear_traction = pivot_traction, d.front_traction = other_traction;
  } else {
    d.front_load = pivot_load, d.rear_load = other_load;
    d.front_traction = pivot_traction, d.rear_traction = other_traction;
  }
  d.traction = F;
  double driven_load = 0.0;
  if (model.rear_driven && phase.RearTouches()) driven_load += d.rear_load;
  if (model.front_driven && phase.FrontTouches()) driven_load += d.front_load;
  if (F == 0.0) d.friction_required = 0.0;
  else d.friction_required = driven_load > 0.0 ? std::abs(F) / driven_load : std::numeric_limits<double>::infinity();
}

/// The drive's and the dissipative forces' powers, and both axles' vertical
/// accelerations (for the separation checks).
STEPSYNTH_ALWAYS_INLINE
void PowersAndAxleAccelerations(const RigidModel& model, const PhaseCase& pc, Pivot pivot, double accel,
                                const double* y, double rim_speed_mps, double fric_t, double c, double s,
                                Dynamics& d) {
  const double rt = model.traction_arm;
  const double F = d.traction;
  // Power of the drive forces: the generalised force of the traction dotted
  // with the velocities (theta' = 0 whenever both wheels touch).
  const double* qd = y + 4;
  d.drive_power = F * (qd[kX] + rt * qd[kTheta]);
  if (pc.slipping) {
    // The motor turns the rims at rim_speed: it does F (rim + r theta'); the
    // rest of F's power, F (axle speed - rim), is lost in the slip.
    d.drive_power = F * (rim_speed_mps + rt * qd[kTheta]);
    d.slip_power = -F * (qd[kX] - rim_speed_mps);
  }
  if (model.simple_torque && pc.prescribed) d.drive_power += model.wheel_radius * model.total_mass * accel * qd[kTheta];
  d.dissipation_power = model.damping * qd[kDelta] * qd[kDelta] +
                        model.rail_friction * std::abs(d.rail_normal) * fric_t * qd[kDelta] + d.slip_power;

  const double Lo = model.OtherOffset(pivot);
  const double zdd_pivot = d.qdd(kZ);
  const double zdd_other = d.qdd(kZ) + Lo * (c * d.qdd(kTheta) - s * qd[kTheta] * qd[kTheta]);
  d.rear_vertical_accel = pc.pivot_is_rear ? zdd_pivot : zdd_other;
  d.front_vertical_accel = pc.pivot_is_rear ? zdd_other : zdd_pivot;
}

/// The generalised forces (contact plus drive) of a phase whose X is free
/// under a known drive force F (at the rims, along (1, 0, r, 0): a saturated
/// motor, the speed servo): solved with it as a known generalised force in
/// the rows that are equations (theta's only with one wheel down); the
/// residual is then the contact forces plus that force, as in a prescribed
/// phase. Writes the accelerations into d.
STEPSYNTH_ALWAYS_INLINE
Vector4d ResidualWithDriveForce(const RigidModel& model, const PhaseCase& pc, const Equations& eq,
                                const MassMatrixAndBias& mb, const Vector4d& h, double fric_t, double F, Dynamics& d) {
  Vector4d added = Vector4d::Zero();
  added(kX) = F;
  if (!pc.two) added(kTheta) = model.traction_arm * F;
  return SolveAccelerations(model, mb, eq, h + added, fric_t, d) + added;
}

/// The speed servo's drive (docs/model.md section 10, "The speed servo"):
/// each driven axle touching asks g (v_ref - v_x) (ServoAxleForces) and
/// passes it as far as its tyre's friction allows, |F_w| <= mu N_w (as
/// MuJoCo's Coulomb tyres do: with all-wheel drive a front tyre unloading
/// towards its lift-off passes less and less, so the drive is continuous
/// through the lift-off, where its axle's servo drops out). Each axle passes
/// its own force (the loads are decoded with that split, not the equal
/// friction utilisation of the prescribed drive). The loads are linear in
/// the forces (the residual is linear in the total; a second solve gives
/// the line), so the capped forces follow in closed form, case by case;
/// then the motors' window clips the total.
STEPSYNTH_ALWAYS_INLINE
void SolveServo(const RigidModel& model, const Phase& phase, Pivot pivot, const PhaseCase& pc, const Equations& eq,
                const MassMatrixAndBias& mb, const Vector4d& h, double fric_t, const double* y, double v_ref,
                double c, double s, Dynamics& d) {
  double want[2];
  ServoAxleForces(model, phase, pivot, y, v_ref, want);
  const bool on[2] = {model.rear_driven && phase.RearTouches(), model.front_driven && phase.FrontTouches()};
  const bool split = on[0] && on[1] && pc.two;  // two driven axles on the ground: each passes its own
  const int other = pc.pivot_is_rear ? 1 : 0;   // the non-pivot wheel, whose traction the decode is given
  const double mu = model.tire_friction;
  const double tol = 1e-12 * model.total_mass * kGravity;
  const auto loads_of = [&](const Vector4d& residual, const double f[2], Dynamics& out) {
    DecodeContactForces(model, phase, pc, eq, residual, c, s, out,
                        split ? f[other] : std::numeric_limits<double>::quiet_NaN());
  };
  const auto load = [](const Dynamics& x, int w) { return w == 0 ? x.rear_load : x.front_load; };
  const auto capped = [&](const Dynamics& x, int w) {
    const double cap = mu * std::max(load(x, w), 0.0);
    return on[w] ? std::clamp(want[w], -cap, cap) : 0.0;
  };
  double f[2] = {want[0], want[1]};
  const double F_want = f[0] + f[1];
  const Vector4d r_want = ResidualWithDriveForce(model, pc, eq, mb, h, fric_t, F_want, d);
  loads_of(r_want, f, d);
  bool at_limit = false;
  if ((std::abs(capped(d, 0) - f[0]) > tol || std::abs(capped(d, 1) - f[1]) > tol) && F_want != 0.0) {
    at_limit = true;
    // The loads as N_w = n0_w + n1_w[0] f_0 + n1_w[1] f_1 (the residual is
    // linear in the total, the decode in the given split), from the solves
    // at 0 and at F_want; then each axle's case: free (its want), at +mu N,
    // at -mu N, or unloaded (N < 0: nothing), a 2 x 2 linear system each;
    // the first consistent one (free first) is the answer.
    Dynamics zero;
    const Vector4d r_zero = ResidualWithDriveForce(model, pc, eq, mb, h, fric_t, 0.0, zero);
    const auto loads_at = [&](double f0, double f1, double n[2]) {
      const double fs[2] = {f0, f1};
      Dynamics x;
      loads_of(r_zero + (r_want - r_zero) * ((f0 + f1) / F_want), fs, x);
      n[0] = load(x, 0), n[1] = load(x, 1);
    };
    double n0[2], na[2], nb[2], n1[2][2];
    loads_at(0.0, 0.0, n0);
    loads_at(F_want, 0.0, na);
    loads_at(0.0, F_want, nb);
    for (int w = 0; w < 2; ++w) n1[w][0] = (na[w] - n0[w]) / F_want, n1[w][1] = (nb[w] - n0[w]) / F_want;
    bool found = false;
    for (int k0 = 0; k0 < 4 && !found; ++k0)
      for (int k1 = 0; k1 < 4 && !found; ++k1) {
        const int kind[2] = {k0, k1};
        if ((!on[0] && k0 != 3) || (!on[1] && k1 != 3)) continue;  // an axle off its surface passes nothing
        Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
        Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
        for (int w = 0; w < 2; ++w) {
          if (kind[w] == 0) rhs(w) = want[w];
          if (kind[w] == 1 || kind[w] == 2) {
            const double sigma = kind[w] == 1 ? 1.0 : -1.0;
            A(w, 0) -= sigma * mu * n1[w][0];
            A(w, 1) -= sigma * mu * n1[w][1];
            rhs(w) = sigma * mu * n0[w];
          }
        }
        if (std::abs(A.determinant()) < 1e-12) continue;
        const Eigen::Vector2d fc = A.partialPivLu().solve(rhs);
        bool ok = true;
        for (int w = 0; w < 2 && ok; ++w) {
          if (!on[w]) continue;
          const double N = n0[w] + n1[w][0] * fc(0) + n1[w][1] * fc(1), cap = mu * N;
          switch (kind[w]) {
            case 0: ok = N >= -tol && std::abs(want[w]) <= cap + tol; break;
            case 1: ok = N >= -tol && want[w] >= cap - tol; break;
            case 2: ok = N >= -tol && want[w] <= -cap + tol; break;
            default: ok = N < 0.0; break;
          }
        }
        if (ok) f[0] = fc(0), f[1] = fc(1), found = true;
      }
    if (!found) d.ok = false;  // no consistent split at the tyres' limits: a failed solve, never silent
  }
  double F = f[0] + f[1];
  if (model.drivetrain.torque_limited) {
    const TorqueWindow win = MotorWindow(model, phase, pivot, y);
    const double clipped = std::clamp(F, win.backward_nm / model.wheel_radius, win.forward_nm / model.wheel_radius);
    if (clipped != F) {
      const double k = F != 0.0 ? clipped / F : 0.0;
      f[0] *= k, f[1] *= k, F = clipped;
    }
  }
  if (F != F_want) {
    const bool ok = d.ok;
    d = Dynamics{};
    loads_of(ResidualWithDriveForce(model, pc, eq, mb, h, fric_t, F, d), f, d);
    d.ok = d.ok && ok;
  }
  // At the tyres' limit the need is mu exactly (not mu plus the round-off of the split).
  if (at_limit) d.friction_required = std::min(d.friction_required, mu);
}

/// SolveDynamics into d, which must be as a default Dynamics has it.
STEPSYNTH_ALWAYS_INLINE
void SolveDynamicsWith(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                       double rim_speed_mps, SolveWorkspace& ws, Dynamics& d) {
  double c, s;
  ws.CosSin(y[kTheta], c, s);
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y, c, s);
  const SolveWorkspace& setup = PhaseSetUp(model, phase, pivot, accel, y, c, s, ws);
  const PhaseCase& pc = setup.pc;
  const Equations& eq = setup.eq;

  Vector4d h = mb.bias;
  if (model.simple_torque && pc.prescribed) h(kTheta) += model.wheel_radius * model.total_mass * accel;
  const double fric_t = RailFrictionFactor(model, phase, y[4 + kDelta]);
  // A tyre pressed against the step's corner (simulation.corner_landing =
  // "compliant"): its force is known from the state, a generalised force
  // like gravity's, so the residuals stay the rigid contacts' forces.
  CompliantCornerForce tyre;
  if (phase.compliant != CompliantCorner::kNone) {
    tyre = CompliantCornerContact(model, phase, pivot, y, rim_speed_mps);
    h += tyre.generalized;
  }
  if (pc.servo) {
    // The speed servo: X free under its force, its reference v_ref given as `rim_speed_mps`.
    SolveServo(model, phase, pivot, pc, eq, mb, h, fric_t, y, rim_speed_mps, c, s, d);
  } else if (pc.saturated) {
    // Saturated motors: their limit torque is a known generalised force along
    // the drive's direction (1, 0, r, 0) (docs/model.md section 10).
    const Vector4d residual = ResidualWithDriveForce(model, pc, eq, mb, h, fric_t,
                                                     SaturatedTorque(model, phase, pivot, y) / model.wheel_radius, d);
    DecodeContactForces(model, phase, pc, eq, residual, c, s, d);
  } else {
    const Vector4d residual = SolveAccelerations(model, mb, eq, h, fric_t, d);
    DecodeContactForces(model, phase, pc, eq, residual, c, s, d);
  }
  PowersAndAxleAccelerations(model, pc, pivot, accel, y, rim_speed_mps, fric_t, c, s, d);
  if (phase.compliant != CompliantCorner::kNone) {
    d.dissipation_power += tyre.dissipation_w;
    d.drive_power += tyre.drive_power_w;  // the servo's motor through the tyre (0 without the servo)
  }
  if (!d.ok || !d.qdd.allFinite()) d.ok = false;
}

}  // namespace

void SetUpPhaseEquations(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                         PhaseCase* pc, PhaseEquations* eq) {
  double c, s;
  PitchCosSin(y[kTheta], c, s);  // as ComputeMassMatrixAndBias
  *pc = Classify(model, phase, pivot);
  *eq = BuildEquations(model, phase, pivot, *pc, accel, y, c, s);
}

Dynamics SolveDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                       const double* y, double rim_speed_mps) {
  Dynamics d;
  SolveWorkspace fresh;
  SolveDynamicsWith(model, phase, pivot, accel, y, rim_speed_mps, fresh, d);
  return d;
}

void SolveDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                   double rim_speed_mps, SolveWorkspace& workspace, Dynamics& out) {
  out = Dynamics{};
  SolveDynamicsWith(model, phase, pivot, accel, y, rim_speed_mps, workspace, out);
}

}  // namespace stepsynth
