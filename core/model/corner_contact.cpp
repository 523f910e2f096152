#include "core/model/corner_contact.hpp"

#include "core/model/foot_contact.hpp"
#include "core/model/pitch_trig.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector4d;

enum Coordinate { kX = 0, kZ = 1, kTheta = 2, kDelta = 3 };

Surface SurfaceOfWheel(const Phase& p, int wheel) { return wheel == 0 ? p.rear : p.front; }

bool OnStep(Surface s) { return s == Surface::kCorner || s == Surface::kFace; }

/// Rows of one touching wheel: its geometry in the contact frame.
struct WheelContact {
  AxlePoint axle;
  StepContactFrame frame;
  Vector2d n, t;
  Vector4d normal_row;    // J^T n
  Vector4d tangent_row;   // J^T t: the axle's velocity along the tangent
  Vector4d force_dir;     // J^T t + r e_theta: a tangential force at the contact point
  double normal_speed, tangent_speed;
};

WheelContact MakeWheelContact(const RigidModel& model, Pivot pivot, int wheel, Surface surface, const double* y) {
  WheelContact c;
  c.axle = ComputeAxlePoint(model, pivot, wheel, y);
  c.frame = SurfaceFrame(model.step, surface, c.axle.position.x(), c.axle.position.y());
  c.n = Vector2d(c.frame.normal_x, c.frame.normal_z);
  c.t = Vector2d(c.frame.tangent_x, c.frame.tangent_z);
  c.normal_row = c.axle.jacobian.transpose() * c.n;
  c.tangent_row = c.axle.jacobian.transpose() * c.t;
  // The massless wheel passes a force at its contact point to the body as the
  // same force at the axle plus the torque (-r n) x (F t) = r F: the motor's
  // reaction (model.traction_arm is r, or 0 for the thesis's simple torque).
  c.force_dir = c.tangent_row;
  c.force_dir(kTheta) += model.traction_arm;
  c.normal_speed = c.n.dot(c.axle.velocity);
  c.tangent_speed = c.t.dot(c.axle.velocity);
  return c;
}

/// gap'' = n . (J q'' + J' q') + kappa (t . v)^2 for a contact whose normal
/// turns with curvature kappa (the corner); the row asks gap'' = -2 beta gap'
/// - beta^2 gap (Baumgarte), which is gap'' = 0 on an exact contact.
ConstraintRow NormalAccelRow(const WheelContact& c, double radius, double beta) {
  ConstraintRow row;
  row.jacobian = row.direction = c.normal_row;
  const double gap = c.frame.distance_m - radius;
  row.target = -c.n.dot(c.axle.velocity_product) - c.frame.curvature_per_m * c.tangent_speed * c.tangent_speed -
               2.0 * beta * c.normal_speed - beta * beta * gap;
  return row;
}

/// d/dt (t . v) = accel: t . (J q'' + J' q') + (dt/dt) . v = accel, with
/// dt/dt = -kappa (t . v) n for the corner (the tangent turns with the normal).
ConstraintRow DriveAccelRow(const WheelContact& c, double accel) {
  ConstraintRow row;
  row.jacobian = c.tangent_row;
  row.direction = c.force_dir;
  const double tdot_v = -c.frame.curvature_per_m * c.tangent_speed * c.normal_speed;
  row.target = accel - c.t.dot(c.axle.velocity_product) - tdot_v;
  return row;
}

double SlideSign(CornerSlip slip) {
  if (slip == CornerSlip::kSlideForward) return 1.0;
  if (slip == CornerSlip::kSlideBackward) return -1.0;
  return 0.0;
}

ConstraintRow StopRow(double target) {
  ConstraintRow row;
  row.jacobian = row.direction = Vector4d(0, 0, 0, 1);
  row.target = target;
  return row;
}

using KktMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4 + kMaxConstraintRows, 4 + kMaxConstraintRows>;

/// The last few KKT matrices factorised on this thread and their
/// factorisations: a system whose matrix is a slot's bit for bit reuses its
/// factorisation, which gives the bits a new one would (the sensitivities'
/// nominal evaluations repeat the run's states; the simulation's own calls
/// rarely hit, and a miss compares a few entries per slot). Inside a
/// PerturbedSolveScope the system is first solved through its Schur
/// complement (SolveBySchurComplement), without a slot; a slot serves there
/// only the systems that elimination hands on.
using KktVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4 + kMaxConstraintRows, 1>;

struct Factorisation {
  KktMatrix K;
  Eigen::FullPivLU<KktMatrix> lu;
  long used = -1;  ///< when last used (-1: empty)
};
constexpr int kFactorisationSlots = 4;
thread_local std::array<Factorisation, kFactorisationSlots> tl_slots;
thread_local long tl_clock = 0;
thread_local bool tl_perturbed_scope = false;

/// The slot holding K bit for bit, or null.
Factorisation* FactorisedSlot(const KktMatrix& K) {
  for (Factorisation& f : tl_slots)
    if (f.used >= 0 && f.K.rows() == K.rows() &&
        std::memcmp(f.K.data(), K.data(), sizeof(double) * static_cast<std::size_t>(K.size())) == 0) {
      f.used = ++tl_clock;
      return &f;
    }
  return nullptr;
}

/// The least recently used slot, refactorised with K.
Factorisation& Refactorise(const KktMatrix& K) {
  Factorisation* oldest = &tl_slots[0];
  for (Factorisation& f : tl_slots)
    if (f.used < oldest->used) oldest = &f;
  oldest->K = K;
  oldest->lu.compute(K);
  oldest->used = ++tl_clock;
  return *oldest;
}

/// Gaussian elimination with partial pivoting of the n x n row-major `a` in
/// place (L unit lower below the diagonal, U on and above it; rows swapped
/// as `pivot` records). False if a pivot is not finite or within 1e-10 of
/// the matrix's largest entry: a nearly singular matrix, left to the full
/// pivoting's rank decision.
template <int N>
bool FactoriseInPlace(double (&a)[N][N], int n, int (&pivot)[N]) {
  double largest = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) largest = std::max(largest, std::abs(a[i][j]));
  const double floor = 1e-10 * largest;
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(a[i][k]) > std::abs(a[p][k])) p = i;
    pivot[k] = p;
    if (!(std::abs(a[p][k]) > floor) || !std::isfinite(a[p][k])) return false;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(a[k][j], a[p][j]);
    const double inv = 1.0 / a[k][k];
    for (int i = k + 1; i < n; ++i) {
      const double l = a[i][k] *= inv;
      for (int j = k + 1; j < n; ++j) a[i][j] -= l * a[k][j];
    }
  }
  return true;
}

/// x = a^-1 x in place, with a's factors from FactoriseInPlace.
template <int N>
void SolveInPlace(const double (&a)[N][N], int n, const int (&pivot)[N], double* x) {
  for (int k = 0; k < n; ++k) std::swap(x[k], x[pivot[k]]);
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < i; ++j) x[i] -= a[i][j] * x[j];
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) x[i] -= a[i][j] * x[j];
    x[i] /= a[i][i];
  }
}

/// Inside a PerturbedSolveScope: mass x = rhs + D lambda, J x = target (D
/// the rows' directions, J their Jacobians) through the Schur complement of
/// the mass block: x = mass^-1 (rhs + D lambda), so (J mass^-1 D) lambda =
/// target - J mass^-1 rhs, a 4 x 4 and an m x m elimination instead of the
/// (4 + m) x (4 + m) full-pivoting one. The mass block is the mass matrix,
/// positive definite (with the rail friction's row added to the slider's
/// row, nearly so), so partial pivoting serves. The solution is kept only
/// if the bordered system's residual is within 64 eps (|K| |x| + |b|) (max
/// norms), a direct solve's backward error; false (the caller factorises
/// the bordered system) if an elimination meets a pivot near 0 (a singular
/// or rank-deficient system: the caller's factorisation reports it) or the
/// residual is larger. The sensitivities' difference columns call it at
/// states moved by 1e-7, where the rounding it differs from the direct
/// solve by is 1e-9 of a column.
bool SolveBySchurComplement(const Matrix4d& mass, const Vector4d& rhs, const ConstraintSet& rows,
                            ConstrainedSolution& out) {
  const int m = rows.count;
  double a[4][4];
  int pa[4];
  double k_max = 0.0, b_max = 0.0;
  for (int i = 0; i < 4; ++i) {
    b_max = std::max(b_max, std::abs(rhs(i)));
    for (int j = 0; j < 4; ++j) a[i][j] = mass(i, j), k_max = std::max(k_max, std::abs(a[i][j]));
  }
  for (int k = 0; k < m; ++k) {
    b_max = std::max(b_max, std::abs(rows.rows[k].target));
    for (int i = 0; i < 4; ++i)
      k_max = std::max({k_max, std::abs(rows.rows[k].direction(i)), std::abs(rows.rows[k].jacobian(i))});
  }
  if (!FactoriseInPlace(a, 4, pa)) return false;
  // y[0] = mass^-1 rhs, y[1 + k] = mass^-1 direction_k.
  double y[1 + kMaxConstraintRows][4];
  for (int i = 0; i < 4; ++i) y[0][i] = rhs(i);
  SolveInPlace(a, 4, pa, y[0]);
  for (int k = 0; k < m; ++k) {
    for (int i = 0; i < 4; ++i) y[1 + k][i] = rows.rows[k].direction(i);
    SolveInPlace(a, 4, pa, y[1 + k]);
  }
  double s[kMaxConstraintRows][kMaxConstraintRows], lambda[kMaxConstraintRows];
  int ps[kMaxConstraintRows];
  for (int r = 0; r < m; ++r) {
    const Vector4d& j = rows.rows[r].jacobian;
    lambda[r] = rows.rows[r].target - (j(0) * y[0][0] + j(1) * y[0][1] + j(2) * y[0][2] + j(3) * y[0][3]);
    for (int c = 0; c < m; ++c)
      s[r][c] = j(0) * y[1 + c][0] + j(1) * y[1 + c][1] + j(2) * y[1 + c][2] + j(3) * y[1 + c][3];
  }
  if (m > 0) {
    if (!FactoriseInPlace(s, m, ps)) return false;
    SolveInPlace(s, m, ps, lambda);
  }
  double x[4];
  double sol_max = 0.0;
  for (int i = 0; i < 4; ++i) {
    x[i] = y[0][i];
    for (int c = 0; c < m; ++c) x[i] += y[1 + c][i] * lambda[c];
    sol_max = std::max(sol_max, std::abs(x[i]));
  }
  for (int c = 0; c < m; ++c) sol_max = std::max(sol_max, std::abs(lambda[c]));
  // The bordered system's residual: rhs + D lambda - mass x, and target - J x.
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) {
    double r = rhs(i);
    for (int j = 0; j < 4; ++j) r -= mass(i, j) * x[j];
    for (int c = 0; c < m; ++c) r += rows.rows[c].direction(i) * lambda[c];
    worst = std::max(worst, std::abs(r));
  }
  for (int c = 0; c < m; ++c) {
    const Vector4d& j = rows.rows[c].jacobian;
    const double r = rows.rows[c].target - (j(0) * x[0] + j(1) * x[1] + j(2) * x[2] + j(3) * x[3]);
    worst = std::max(worst, std::abs(r));
  }
  if (!(worst <= 64 * std::numeric_limits<double>::epsilon() * (k_max * sol_max + b_max))) return false;
  out.ok = true;
  out.x = Vector4d(x[0], x[1], x[2], x[3]);
  for (int c = 0; c < m; ++c) out.multipliers[c] = lambda[c];
  return true;
}

}  // namespace

ConstrainedSolution SolveConstrained(const Matrix4d& mass, const Vector4d& rhs, const ConstraintSet& rows) {
  ConstrainedSolution out;
  if (tl_perturbed_scope && SolveBySchurComplement(mass, rhs, rows, out)) return out;
  const int n = rows.count;
  const int size = 4 + n;
  KktMatrix K(size, size);
  KktVector b(size);
  K.setZero();
  K.topLeftCorner<4, 4>() = mass;
  b.head<4>() = rhs;
  for (int k = 0; k < n; ++k) {
    K.block<4, 1>(0, 4 + k) = -rows.rows[k].direction;
    K.block<1, 4>(4 + k, 0) = rows.rows[k].jacobian.transpose();
    b(4 + k) = rows.rows[k].target;
  }
  Factorisation* same = FactorisedSlot(K);
  Factorisation& f = same != nullptr ? *same : Refactorise(K);
  // A rank-deficient system (contradicting or redundant constraints, e.g. a
  // wheel on the ground and against the face with the axle driven into it)
  // has no unique solution: report it rather than return one of many.
  if (!f.lu.isInvertible()) {
    out.ok = false;
    return out;
  }
  const KktVector sol = f.lu.solve(b);
  out.ok = sol.allFinite();
  out.x = sol.head<4>();
  for (int k = 0; k < n; ++k) out.multipliers[k] = sol(4 + k);
  return out;
}

PerturbedSolveScope::PerturbedSolveScope() : enclosing_(tl_perturbed_scope) { tl_perturbed_scope = true; }
PerturbedSolveScope::~PerturbedSolveScope() { tl_perturbed_scope = enclosing_; }

AxlePoint ComputeAxlePoint(const RigidModel& model, Pivot pivot, int wheel, const double* y) {
  const bool is_pivot = (wheel == 0) == (pivot == Pivot::kRear);
  const double lo = is_pivot ? 0.0 : model.OtherOffset(pivot);
  double c, s;
  PitchCosSin(y[kTheta], c, s);
  const double w = y[4 + kTheta];
  AxlePoint a;
  a.position = Vector2d(y[kX] + lo * c, y[kZ] + lo * s);
  a.velocity = Vector2d(y[4 + kX] - lo * s * w, y[4 + kZ] + lo * c * w);
  a.velocity_product = Vector2d(-lo * c * w * w, -lo * s * w * w);
  a.jacobian << 1, 0, -lo * s, 0, 0, 1, lo * c, 0;
  return a;
}

StepContactFrame SurfaceFrame(const StepGeometry& step, Surface surface, double x, double z) {
  switch (surface) {
    case Surface::kCorner: return step.CornerFrame(x, z);
    case Surface::kFace: return step.FaceFrame(x, z);
    case Surface::kTop: {
      StepContactFrame f;
      f.distance_m = z - step.height_m;
      return f;
    }
    case Surface::kGround:
    case Surface::kFoot:  // its ground contact; the face one is FaceFrame (foot_contact.cpp)
    case Surface::kNone: break;
  }
  StepContactFrame f;
  f.distance_m = z;
  return f;
}

int ProfileWheel(const RigidModel& model, const Phase& phase) {
  if (phase.FootWheel() >= 0) return -1;  // wedged: every axle is at rest, the tyres slide (foot_contact.hpp)
  for (int pass = 0; pass < 2; ++pass) {
    for (int w = 0; w < 2; ++w) {
      const Surface s = SurfaceOfWheel(phase, w);
      if (s == Surface::kNone || !model.Driven(w == 0)) continue;
      if (pass == 0 && OnStep(s)) continue;  // flat surfaces first
      // A slipping flat tyre (robot.traction = "slip") passes mu N, not the profile's force.
      if (!OnStep(s) && phase.slip != Slip::kNone) continue;
      if (OnStep(s) && phase.corner_slip != CornerSlip::kStick) continue;  // sliding: no speed held
      return w;
    }
  }
  return -1;
}

namespace {
/// SolveStepContactDynamics at one state, without the retry at a singular one.
StepContactDynamics SolveStepContactDynamicsAt(const RigidModel& model, const Phase& phase, Pivot pivot,
                                               double accel, const double* y, const StepContactOptions& options) {
  StepContactDynamics d;
  if (phase.skid != Skid::kNone) {  // the zero-load skid is SolveDynamics's
    d.ok = false;
    return d;
  }
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const double r = model.wheel_radius;
  const Eigen::Map<const Vector4d> qd(y + 4);
  const int step_wheel = phase.StepContactWheel();
  const double slide = SlideSign(phase.corner_slip);
  d.drive_wheel = ProfileWheel(model, phase);
  // The flat driven tyre's slip (robot.traction = "slip", tyre_slip.hpp):
  // friction mu N against it rides on that wheel's normal multiplier.
  const double flat_slip = phase.slip == Slip::kForward ? 1.0 : phase.slip == Slip::kBackward ? -1.0 : 0.0;
  auto slips = [&](int w) {
    const Surface s = SurfaceOfWheel(phase, w);
    if (!model.Driven(w == 0) || s == Surface::kNone) return 0.0;
    if (w == step_wheel) return slide;
    return OnStep(s) ? 0.0 : flat_slip;
  };

  std::array<WheelContact, 2> wc;
  std::array<int, 2> normal_index{-1, -1};
  int drive_index = -1;
  ConstraintSet rows;
  for (int w = 0; w < 2; ++w) {
    const Surface s = SurfaceOfWheel(phase, w);
    wc[w] = MakeWheelContact(model, pivot, w, s == Surface::kNone ? Surface::kGround : s, y);
    if (s == Surface::kNone) continue;
    ConstraintRow row = NormalAccelRow(wc[w], r, options.stabilisation_rate);
    // A sliding driven wheel on the step (or a slipping flat one): friction
    // mu N against the slip rides on the normal multiplier.
    if (slips(w) != 0.0) row.direction -= slips(w) * options.tire_friction * wc[w].force_dir;
    normal_index[w] = rows.Add(row);
  }
  if (d.drive_wheel >= 0) drive_index = rows.Add(DriveAccelRow(wc[d.drive_wheel], accel));
  int stop_index = -1;
  if (phase.slider != SliderState::kFree) stop_index = rows.Add(StopRow(0.0));

  // Coulomb rail friction, as in SolveDynamics: the rail's normal force
  // depends on the accelerations, so it enters the delta row.
  const double fric_t = RailFrictionFactor(model, phase, y[4 + kDelta]);
  ConstrainedSolution sol;
  double sigma = 1.0;
  for (int pass = 0; pass < 2; ++pass) {
    Matrix4d A = mb.mass;
    Vector4d h = mb.bias;
    if (fric_t != 0.0) {
      const double f = model.rail_friction * sigma * fric_t;
      A.row(kDelta) += f * mb.rail_normal_row.transpose();
      h(kDelta) -= f * mb.rail_normal_offset;
    }
    sol = SolveConstrained(A, h, rows);
    d.rail_normal = mb.rail_normal_row.dot(sol.x) + mb.rail_normal_offset;
    if (fric_t == 0.0 || sigma * d.rail_normal >= 0.0 || !sol.ok) break;
    sigma = -1.0;
  }
  d.ok = sol.ok;
  if (!d.ok) return d;
  d.qdd = sol.x;

  for (int w = 0; w < 2; ++w) {
    const WheelContact& c = wc[w];
    const Vector2d a = c.axle.jacobian * d.qdd + c.axle.velocity_product;
    if (normal_index[w] < 0) {
      d.normal_accel[w] = a.y();
      continue;
    }
    d.load[w] = sol.multipliers[normal_index[w]];
    d.normal_accel[w] = c.n.dot(a) + c.frame.curvature_per_m * c.tangent_speed * c.tangent_speed;
    if (slips(w) == 0.0) continue;
    d.tangential[w] = -slips(w) * options.tire_friction * d.load[w];
    if (model.tyre_slip) {
      // The speed servo turns the rims at options.rim_speed_mps: the motor
      // does F (v_rim + r theta'), of which F (v_rim - t . v_axle) >= 0 is
      // lost in the slip (as on flat ground, phase_dynamics.cpp).
      const double motor = d.tangential[w] * (options.rim_speed_mps + model.traction_arm * qd(kTheta));
      const double loss = d.tangential[w] * (options.rim_speed_mps - c.tangent_speed);
      d.contact_power += motor;
      d.slip_power += loss;
    } else {
      d.contact_power += d.tangential[w] * c.force_dir.dot(qd);
    }
  }
  if (drive_index >= 0) {
    const int w = d.drive_wheel;
    d.tangential[w] = sol.multipliers[drive_index];
    d.contact_power += d.tangential[w] * wc[w].force_dir.dot(qd);
  }
  if (step_wheel >= 0) {
    const double n = d.load[step_wheel], f = std::abs(d.tangential[step_wheel]);
    d.friction_required = f == 0.0 ? 0.0 : (n > 0.0 ? f / n : std::numeric_limits<double>::infinity());
    d.arc_speed = wc[step_wheel].tangent_speed;
  }
  if (stop_index >= 0) d.stop_force = sol.multipliers[stop_index];
  d.dissipation_power = model.damping * qd(kDelta) * qd(kDelta) +
                        model.rail_friction * std::abs(d.rail_normal) * fric_t * qd(kDelta) + d.slip_power;
  if (!d.qdd.allFinite()) d.ok = false;
  return d;
}
}  // namespace

StepContactDynamics SolveStepContactDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                                             const double* y, const StepContactOptions& options) {
  if (phase.FootWheel() >= 0 && phase.skid == Skid::kNone) return SolveFootDynamics(model, phase, pivot, y, options);
  StepContactDynamics d = SolveStepContactDynamicsAt(model, phase, pivot, accel, y, options);
  if (d.ok || phase.skid != Skid::kNone || phase.StepContactWheel() < 0) return d;
  // A wheel on the step's corner or face with its centre exactly at the
  // corner's height, the other on the top following the profile: the step's
  // normal force (horizontal, through the corner) and the flat tyre's drive
  // force (horizontal, at the top's height) are collinear, so the bordered
  // system is singular there. Near it the two multipliers grow as 1/(z - H)
  // in opposite senses while their resultant, and so the accelerations, stay
  // finite and continuous (tested). The integrator lands exactly on that
  // configuration at a face-to-corner switch and when the wheel falls back
  // below the corner: take the accelerations there from the solve 1 nm
  // above it (their error is of that order; the multipliers are ~1e9 N).
  constexpr double kSingularNudge_m = 1e-9;
  std::array<double, kStateSize> nudged;
  std::copy(y, y + kStateSize, nudged.begin());
  nudged[kZ] += kSingularNudge_m;
  return SolveStepContactDynamicsAt(model, phase, pivot, accel, nudged.data(), options);
}

StepImpactSolution SolveStepImpact(const RigidModel& model, const Phase& after, Pivot pivot, const double* y,
                                   int drive_wheel, double tire_friction, double rim_speed_mps,
                                   const std::array<double, 2>& separation_mps) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const Eigen::Map<const Vector4d> qd(y + 4);
  std::array<WheelContact, 2> wc;
  for (int w = 0; w < 2; ++w) {
    const Surface s = SurfaceOfWheel(after, w);
    wc[w] = MakeWheelContact(model, pivot, w, s == Surface::kNone ? Surface::kGround : s, y);
  }
  const bool holds = drive_wheel >= 0 && after.skid == Skid::kNone && model.Driven(drive_wheel == 0) &&
                     SurfaceOfWheel(after, drive_wheel) != Surface::kNone;
  const double rim = !holds ? 0.0 : std::isnan(rim_speed_mps) ? wc[drive_wheel].tangent_speed : rim_speed_mps;

  // The impulse problem with the drive wheel holding its rim speed, or (slide
  // != 0) with the step wheel sliding: its tangential impulse slide * mu *
  // (normal impulse) rides on the normal multiplier.
  struct Problem {
    ConstraintSet rows;
    std::array<int, 2> normal{-1, -1};
    int drive = -1, stop = -1;
  };
  auto build = [&](bool hold, double slide) {
    Problem p;
    for (int w = 0; w < 2; ++w) {
      if (SurfaceOfWheel(after, w) == Surface::kNone) continue;
      ConstraintRow row;
      row.jacobian = row.direction = wc[w].normal_row;  // plastic: normal velocity 0 after
      row.target = separation_mps[w];                   // or the restitution's rebound
      if (w == drive_wheel && slide != 0.0) row.direction += slide * tire_friction * wc[w].force_dir;
      p.normal[w] = p.rows.Add(row);
    }
    if (hold) {
      ConstraintRow row;
      row.jacobian = wc[drive_wheel].tangent_row;
      row.direction = wc[drive_wheel].force_dir;
      row.target = rim;  // the motor holds the rim speed
      p.drive = p.rows.Add(row);
    }
    if (HeldByStopOrLock(after.slider)) p.stop = p.rows.Add(StopRow(0.0));
    return p;
  };

  StepImpactSolution out;
  Problem prob = build(holds, 0.0);
  ConstrainedSolution sol = SolveConstrained(mb.mass, mb.mass * qd, prob.rows);
  double slide = 0.0;
  // Coulomb at the held wheel: a sticking impulse outside the cone (or one
  // that needs the surface to pull) becomes sliding on the cone's edge. The
  // friction impulse must oppose the slip left after the impact (slip = axle
  // speed minus the held rim speed along the tangent); the direction the
  // sticking impulse had is tried first, then the other. If neither is
  // consistent (a Painleve-like jam), the sticking solution is returned and
  // flagged.
  if (sol.ok && holds) {
    const double pn = sol.multipliers[prob.normal[drive_wheel]], pt = sol.multipliers[prob.drive];
    if (std::abs(pt) > tire_friction * std::max(pn, 0.0)) {
      const double first = pt > 0.0 ? 1.0 : -1.0;
      bool found = false;
      for (double sign : {first, -first}) {
        const Problem trial = build(false, sign);
        const ConstrainedSolution ts = SolveConstrained(mb.mass, mb.mass * qd, trial.rows);
        if (!ts.ok) continue;
        const Vector2d v = wc[drive_wheel].axle.jacobian * ts.x;
        const double slip = wc[drive_wheel].t.dot(v) - rim;
        const double tol = 1e-12 * (1.0 + std::abs(rim));
        if (sign * slip > tol || ts.multipliers[trial.normal[drive_wheel]] < 0.0) continue;
        prob = trial, sol = ts, slide = sign, found = true;
        break;
      }
      if (found) {
        out.slid = true;
        out.slid_wheel = drive_wheel;
      } else {
        out.consistent = false;
      }
    }
  }
  out.ok = sol.ok;
  if (!sol.ok) return out;
  out.qd_after = sol.x;
  for (int w = 0; w < 2; ++w) {
    if (prob.normal[w] >= 0) out.normal_impulse[w] = sol.multipliers[prob.normal[w]];
    const Vector2d v = wc[w].axle.jacobian * out.qd_after;
    out.normal_velocity[w] = prob.normal[w] >= 0 ? wc[w].n.dot(v) : v.y();
  }
  if (out.slid) out.tangential_impulse[drive_wheel] = slide * tire_friction * out.normal_impulse[drive_wheel];
  if (prob.drive >= 0) {
    out.drive_impulse = sol.multipliers[prob.drive];
    out.tangential_impulse[drive_wheel] = out.drive_impulse;
    out.drive_direction = wc[drive_wheel].force_dir;
    out.drive_work = out.drive_impulse * out.drive_direction.dot(0.5 * (qd + out.qd_after));
  }
  if (prob.stop >= 0) out.stop_impulse = sol.multipliers[prob.stop];
  return out;
}

PolarCornerDynamics SolvePolarCornerDynamics(const RigidModel& model, Pivot pivot, const double* y) {
  const MassMatrixAndBias mb = ComputeMassMatrixAndBias(model, pivot, y);
  const StepContactFrame f = model.step.CornerFrame(y[kX], y[kZ]);
  const double d = f.distance_m, psi = f.corner_angle_rad;
  const double cp = std::cos(psi), sp = std::sin(psi);
  // p' = (psi', theta', delta'): X' = -d cos psi psi', Z' = -d sin psi psi'.
  const double tangent_speed = f.tangent_x * y[4 + kX] + f.tangent_z * y[4 + kZ];
  const double psid = -tangent_speed / d;
  Eigen::Matrix<double, 4, 3> T = Eigen::Matrix<double, 4, 3>::Zero();
  T(kX, 0) = -d * cp;
  T(kZ, 0) = -d * sp;
  T(kTheta, 1) = 1.0;
  T(kDelta, 2) = 1.0;
  const Vector4d tdot_pdot(d * sp * psid * psid, -d * cp * psid * psid, 0.0, 0.0);
  PolarCornerDynamics out;
  out.mass = T.transpose() * mb.mass * T;
  out.bias = T.transpose() * (mb.bias - mb.mass * tdot_pdot);
  out.pdd = out.mass.ldlt().solve(out.bias);
  out.qdd = T * out.pdd + tdot_pdot;
  // The residual of the full equations is the corner's force on the axle.
  const Vector4d residual = mb.mass * out.qdd - mb.bias;
  out.normal_force = f.normal_x * residual(kX) + f.normal_z * residual(kZ);
  return out;
}

}  // namespace stepsynth
