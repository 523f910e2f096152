#include "core/sensitivity/trajectory_sensitivity.hpp"

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <limits>
#include <functional>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "core/model/corner_contact.hpp"
#include "core/model/impact.hpp"
#include "core/sensitivity/margin_functions.hpp"
#include "core/sensitivity/rhs_structure.hpp"
#include "core/sensitivity/run_family.hpp"
#include "core/sensitivity/run_recording.hpp"
#include "core/sensitivity/variational_segment.hpp"
#include "core/sim/failure_margins.hpp"
#include "core/sim/rk54_pairs.hpp"

namespace stepsynth {
namespace {

using Columns = std::vector<SensitivityColumn>;
using Kind = RecordedNode::Kind;
/// The guards of a point that is no guard root.
const std::vector<int> kNoRoot;

/// The mode a reset must end in on every moved run for its difference to be
/// one branch's derivative.
bool SameMode(const SimState& a, const SimState& b) {
  return a.mode.phase == b.mode.phase && a.mode.pivot == b.mode.pivot && a.held == b.held &&
         a.drive.index == b.drive.index && a.finished == b.finished;
}

/// True if a node's resets changed nothing the dynamics read.
bool Unchanged(const RecordedNode& n) {
  return n.y_pre == n.y_post && SameMode(n.pre, n.post) && DiscreteValuesOf(n.pre) == DiscreteValuesOf(n.post) &&
         n.pre.drive.switch_at.has_value() == n.post.drive.switch_at.has_value() &&
         n.pre.drive.armed == n.post.drive.armed;
}

/// Where a margin's least value lies: the replay's point, its sensitivities
/// and, at an event, the event time's sensitivity.
struct Argument {
  double value = std::numeric_limits<double>::infinity();
  double t = 0.0;
  StateVector y{};
  Columns columns;
  const SimState* snapshot = nullptr;
  std::vector<double> dt;  ///< empty: an interior point (the envelope rule: no time term)
  const std::vector<int>* fired = nullptr;  ///< at a guard root: its guards (MarginExpression)
  bool found = false;
};

/// Where a margin's least value lies on the exact run, as its tracker takes
/// it: node `node` after its resets (kPost), before them (kPre), or the
/// accepted step end at time t in the segment after node `node` (kStep).
struct ArgumentPlace {
  enum class At { kNone, kPost, kStep, kPre };
  At at = At::kNone;
  std::size_t node = 0;
  double t = 0.0;
  double value = std::numeric_limits<double>::infinity();
};

/// Empty if `grid` (the replay grid's run) has the exact run's event
/// sequence: the same nodes (kind, fired guards, restart, modes before and
/// after, events logged) and the same events; else what differs.
std::string SequenceMismatch(const RunRecording& exact, const Result& er, const RunRecording& grid,
                             const Result& gr) {
  if (er.outcome != gr.outcome) return "another outcome";
  if (exact.nodes.size() != grid.nodes.size())
    return fmt::format("{} nodes against {}", grid.nodes.size(), exact.nodes.size());
  if (er.events.size() != gr.events.size()) return fmt::format("{} events against {}", gr.events.size(), er.events.size());
  for (std::size_t e = 0; e < er.events.size(); ++e)
    if (ToString(er.events[e]) != ToString(gr.events[e]) || !(er.events[e].to == gr.events[e].to))
      return fmt::format("event {} is {} against {}", e, ToString(gr.events[e]), ToString(er.events[e]));
  for (std::size_t i = 0; i < exact.nodes.size(); ++i) {
    const RecordedNode &a = exact.nodes[i], &b = grid.nodes[i];
    if (a.kind != b.kind || a.fired != b.fired || a.restarted != b.restarted || !SameMode(a.pre, b.pre) ||
        !SameMode(a.post, b.post) || a.events_begin != b.events_begin || a.events_end != b.events_end ||
        a.steps.empty() != b.steps.empty())
      return fmt::format("node {} (t = {:.6g} s) differs", i, a.t);
  }
  return {};
}

class Replay {
 public:
  /// `exact`: the reported run's record; `grid`: the record whose steps the
  /// replay integrates over (the same, or a looser run of the same event sequence).
  Replay(const Scenario& sc, const std::vector<SensitivityParameter>& params, const SensitivityOptions& o,
         const RunRecording& exact, const RunRecording& grid, const Margins& raw, SensitivityResult& out)
      : opt_(o), exact_(exact), rec_(grid), raw_(raw), out_(out), fam_(sc, params, o.relative_step, o.central,
             /*backward_runs=*/o.route == VariationalRoute::kStepJacobians),
        n_(fam_.size()) {
    // The keys whose every run has the nominal's constants but the step's
    // geometry (a profile level or time, the start speed, the gap) and the
    // tyre friction: their f_p columns go through the drive acceleration
    // (JacobianAt) where the rhs reads neither (rhs_structure.hpp).
    accel_keys_.assign(n_, false);
    const RigidModel& m = fam_.nominal().model();
    for (int k = 0; k < n_; ++k)
      accel_keys_[k] = SameRhsConstantsWithoutSlip(m, fam_.moved(k, +1).model()) &&
                       SameRhsConstantsWithoutSlip(m, fam_.moved(k, -1).model()) &&
                       (!fam_.has_backward(k) || SameRhsConstantsWithoutSlip(m, fam_.backward(k).model()));
    // The keys whose every run differs from the nominal's scenario only in
    // the body's geometry (skip_unread_keys, RhsReadsBodyGeometry).
    geometry_keys_.assign(n_, false);
    if (o.route == VariationalRoute::kStepJacobians && o.skip_unread_keys) {
      const Scenario& base = fam_.nominal().scenario();
      const auto only_geometry = [&base](Scenario s) {
        s.robot.cog_x_m = base.robot.cog_x_m, s.robot.cog_y_m = base.robot.cog_y_m;
        s.robot.wheelbase_m = base.robot.wheelbase_m;
        s.slider.rest_m = base.slider.rest_m, s.slider.height_m = base.slider.height_m;
        return s == base;
      };
      for (int k = 0; k < n_; ++k)
        geometry_keys_[k] = only_geometry(fam_.moved(k, +1).scenario()) && only_geometry(fam_.moved(k, -1).scenario()) &&
                            (!fam_.has_backward(k) || only_geometry(fam_.backward(k).scenario()));
    }
    // The slider's stiffness and damping keys (spring_chain_rule): the + run's
    // whole scenario is the nominal's but for that one value.
    if (o.route == VariationalRoute::kStepJacobians && !o.central && o.spring_chain_rule) {
      const Scenario& base = fam_.nominal().scenario();
      for (int k = 0; k < n_; ++k) {
        Scenario moved = fam_.moved(k, +1).scenario();
        if (moved.slider.stiffness_npm != base.slider.stiffness_npm) {
          moved.slider.stiffness_npm = base.slider.stiffness_npm;
          if (moved == base && spring_key_ < 0) spring_key_ = k;
        } else if (moved.slider.damping_nspm != base.slider.damping_nspm) {
          moved.slider.damping_nspm = base.slider.damping_nspm;
          if (moved == base && damper_key_ < 0) damper_key_ = k;
        }
      }
      if (spring_key_ < 0 || damper_key_ < 0) spring_key_ = damper_key_ = -1;
      if (spring_key_ >= 0) {
        spring_step_ = fam_.moved(spring_key_, +1).model().stiffness - m.stiffness;
        damper_step_ = fam_.moved(damper_key_, +1).model().damping - m.damping;
      }
    }
  }

  void Run();

 private:
  // ---- evaluations ---------------------------------------------------------
  StateVector Rhs(RigidRun& run, double t, const StateVector& y) {
    StateVector f{};
    ++out_.rhs_evaluations;
    if (run.Rhs(t, y.data(), f.data()) != 0) failed_rhs_ = true;
    return f;
  }
  StateVector RhsAtAccel(RigidRun& run, double t, double accel, const StateVector& y) {
    StateVector f{};
    ++out_.rhs_evaluations;
    if (run.RhsAtAccel(t, accel, y.data(), f.data()) != 0) failed_rhs_ = true;
    return f;
  }
  double Guard(RigidRun& run, int i, double t, const StateVector& y) { return run.GuardValue(i, t, y.data()); }
  /// The derivative from values at +step, 0 and -step: central, or one-sided
  /// where one side reads the guard's inactive constant (a guard gated by
  /// the very condition whose root it is: a wheel's riser crossing is
  /// x - riser_x only before the riser).
  static double Derivative(double plus, double mid, double minus, double step, bool forward = false) {
    if (forward) return (plus - mid) / step;  // minus is mid
    const bool p_off = plus == kInactiveGuard, m_off = minus == kInactiveGuard;
    if (p_off && !m_off) return (mid - minus) / step;
    if (m_off && !p_off) return (plus - mid) / step;
    return (plus - minus) / (2 * step);
  }
  /// y + s h_k (v): a moved state along one column.
  static StateVector Along(const StateVector& y, double step, const StateVector& v) {
    StateVector r = y;
    for (int i = 0; i < kStateSize; ++i) r[i] += step * v[i];
    return r;
  }
  /// dS_k/dt at a stage: f_y S_k + f_p e_k, the directional difference of the
  /// moved runs' right-hand sides. `sides[k]`: 0 central, +1 / -1 one-sided
  /// (a stage at a profile knot that the moved run has on the other side).
  void SensitivityRhs(double t, const StateVector& y, const StateVector& f, const Columns& s,
                      const std::vector<int>& sides, Columns& ds) {
    // Each key's system is the nominal's moved by h S_k: solved through its
    // Schur complement (PerturbedSolveScope, SolveConstrained).
    const PerturbedSolveScope near_solves;
    for (int k = 0; k < n_; ++k) {
      const double h = fam_.step(k);
      if (sides[k] == 0) {
        const StateVector fp = Rhs(fam_.moved(k, +1), t, Along(y, fam_.offset(k, +1) * h, s[k].y));
        const StateVector fm = fam_.offset(k, -1) == 0.0 ? f : Rhs(fam_.moved(k, -1), t, Along(y, -h, s[k].y));
        for (int i = 0; i < kStateSize; ++i) ds[k].y[i] = (fp[i] - fm[i]) / fam_.span(k);
      } else {
        const double sh = sides[k] * h;
        RigidRun& run = sides[k] > 0 ? fam_.moved(k, +1) : fam_.backward(k);
        const StateVector fs = Rhs(run, t, Along(y, sh, s[k].y));
        for (int i = 0; i < kStateSize; ++i) ds[k].y[i] = (fs[i] - f[i]) / sh;
      }
      ds[k].d.fill(0.0);  // the discrete values are constant between events
    }
  }
  /// Which difference each parameter takes at stage time ts of the segment
  /// [ta, tb]: a moved run whose profile knot at a segment end is moved past
  /// ts would evaluate the neighbouring piece of a(t).
  std::vector<int> Sides(double ts) const {
    std::vector<int> sides;
    Sides(ts, sides);
    return sides;
  }
  /// The same into `sides` (no allocation once it has n_ entries).
  void Sides(double ts, std::vector<int>& sides) const {
    sides.assign(n_, 0);
    for (int k = 0; k < n_; ++k) {
      bool ok[2] = {true, true};  // + and -
      if (!fam_.has_backward(k)) continue;  // forward differences without a -h run: the + side
      for (int j = 0; j < 2; ++j) {
        const double s = j == 0 ? 1.0 : -1.0, h = fam_.step(k);
        if (seg_start_is_stop_ && seg_t0_ + s * h * seg_dt0_[k] > ts) ok[j] = false;
        if (seg_end_is_stop_ && seg_t1_ + s * h * seg_dt1_[k] < ts) ok[j] = false;
      }
      if (ok[0] && !ok[1]) sides[k] = +1;
      if (!ok[0] && ok[1]) sides[k] = -1;
    }
  }
  /// One Dormand-Prince 5th-order step of (y, S) from t to t + dt (its
  /// solution weights, no error control: the nominal run chose the steps).
  void Step(double t, double dt, StateVector& y, Columns& s);
  /// VariationalRoute::kStepJacobians: [f_y | f_p] at (t, y) in the current
  /// segment (the runs restored to its start, the moved runs' discrete
  /// values moved along S: B's column k is f_p e_k + f_d S_k.d).
  /// Into p (its storage reused from one point to the next); `f_known`, if
  /// not null, is the nominal f at (t, y) (the recording's: RecordedNode::step_f).
  void JacobianAt(double t, const StateVector& y, JacobianPoint& p, const StateVector* f_known = nullptr);
  /// The recorded state at step time ts of the segment after node i: the
  /// grid's, else (an argument's or the end's step time) the exact run's.
  const StateVector& RecordedStateAt(std::size_t i, double ts) const;
  /// The recorded right-hand side there, from the record RecordedStateAt
  /// reads, or null (RecordedNode::step_f).
  const StateVector* RecordedRhsAt(std::size_t i, double ts) const;
  /// VariationalRoute::kStepJacobians: S over the segment after node i from
  /// (t, s) at its start to its last step time, the arguments taken at each
  /// step point; t, y and s are left at the last step time.
  void JacobianSegment(std::size_t i, const std::vector<double>& times, double& t, StateVector& y, Columns& s);

  // ---- events --------------------------------------------------------------
  /// dt_e/dp_k at root node b (the nominal and moved runs in b.pre).
  std::vector<double> RootTimeSensitivity(const RecordedNode& b, const Columns& s, const StateVector& f_minus);
  /// The stop time NextStop(t0) of the moved runs, differenced.
  std::vector<double> StopTimeSensitivity(double t0, const std::vector<double>& dt0);
  /// The jump through node b's resets: s is S- on entry, S+ on exit.
  void Jump(const RecordedNode& b, const std::vector<double>& dt, const StateVector& f_minus, Columns& s);
  /// The node's resets on `run` at (t, y): y and the discrete values after.
  std::pair<StateVector, DiscreteValues> ApplyReset(RigidRun& run, const RecordedNode& b, double t, StateVector y);

  // ---- margins -------------------------------------------------------------
  /// Each margin's argument on the exact run's own points (its nodes and
  /// accepted step ends, where its tracker takes the margins).
  void FindArguments();
  /// The replay's point at place (at, node, t): the arguments that lie there.
  void Take(ArgumentPlace::At at, std::size_t node, double t, const SimState* snapshot, const StateVector& y,
            const Columns& s, const std::vector<double>* dt, const std::vector<int>& fired = kNoRoot);
  /// The times the replay steps to in the segment after grid node i: the
  /// grid's steps, the exact run's step ends that are arguments, and at the
  /// end of a run ended at a step end, up to the exact run's end time.
  std::vector<double> SegmentTimes(std::size_t i) const;
  /// d(expression)/dp at an argument (or at any point with its sensitivities).
  std::vector<double> ExpressionGradient(const std::function<std::optional<double>(const RigidRun&, double,
                                                                                   const StateVector&)>& e,
                                         const Argument& a);
  void WriteOutputs(const StateVector& y_end, const Columns& s_end, const SimState& end_snapshot,
                    const std::vector<double>& dt_end, double t_end);

  const SensitivityOptions opt_;
  const RunRecording& exact_;
  const RunRecording& rec_;  ///< the replay grid's
  const Margins raw_;  ///< the tracker's margins, before the failure rule (failure_margins.hpp)
  SensitivityResult& out_;
  RunFamily fam_;
  int n_;
  std::vector<std::vector<double>> node_dt_;
  std::vector<bool> accel_keys_;  ///< key k's runs differ from the nominal only in u(t), the step and mu (JacobianAt)
  /// spring_chain_rule: the stiffness and the damping key (-1 and -1: not both
  /// there), and whether the current segment's moved runs of both keep the
  /// nominal's discrete values (S_k.d = 0: their f_p columns are f_p e_k alone).
  int spring_key_ = -1, damper_key_ = -1;
  /// The + runs' changes of k (N/m) and b (N s/m).
  double spring_step_ = 0.0, damper_step_ = 0.0;
  bool spring_pair_in_segment_ = false;
  /// Per state coordinate: its column of f_y is not taken in the current
  /// segment (JacobianSegment): a pinned pair whose S rows are 0 there.
  std::array<bool, kStateSize> unread_column_{};
  /// Per key: its runs differ from the nominal's scenario only in the body's
  /// geometry; and, in the current segment, its column of f_p is 0 without a
  /// right-hand side (the mode reads no body geometry, its discrete values
  /// not moved: skip_unread_keys).
  std::vector<bool> geometry_keys_, unread_key_;
  Argument args_[kMarginFunctionCount];
  ArgumentPlace places_[kMarginFunctionCount];
  bool failed_rhs_ = false;
  // the current segment
  double seg_t0_ = 0.0, seg_t1_ = 0.0;
  bool seg_start_is_stop_ = false, seg_end_is_stop_ = false;
  std::vector<double> seg_dt0_, seg_dt1_;
  // scratch of JacobianSegment, kept from one segment to the next (no allocation per point or step)
  std::vector<JacobianPoint> points_;
  std::vector<SensitivityMatrix> s_at_;
  std::vector<int> sides_;
};

void Replay::Step(double t, double dt, StateVector& y, Columns& s) {
  // Dormand-Prince's six stages, or with SegmentScheme::kRungeKutta4 (the
  // step-Jacobian route's S integration) the classic RK4's four: a segment of
  // a single step takes 4 (1 + n) right-hand sides instead of 6 (1 + n).
  static constexpr double kRk4C[6] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kRk4A[6][5] = {{}, {0.5}, {0.0, 0.5}, {0.0, 0.0, 1.0}};
  static constexpr double kRk4B[6] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  const bool rk4 = opt_.route == VariationalRoute::kStepJacobians && opt_.segment_scheme == SegmentScheme::kRungeKutta4;
  const int stages = rk4 ? 4 : 6;
  const auto& c = rk4 ? kRk4C : rk54::DormandPrinceStages::c;
  const auto& a = rk4 ? kRk4A : rk54::DormandPrinceStages::a;
  const auto& b = rk4 ? kRk4B : rk54::DormandPrinceStages::b;
  StateVector ky[6];
  std::vector<Columns> ks(stages, Columns(n_));
  RigidRun& nominal = fam_.nominal();
  for (int st = 0; st < stages; ++st) {
    StateVector ys = y;
    Columns ss = s;
    for (int j = 0; j < st; ++j) {
      if (a[st][j] == 0.0) continue;
      for (int i = 0; i < kStateSize; ++i) ys[i] += dt * a[st][j] * ky[j][i];
      for (int k = 0; k < n_; ++k)
        for (int i = 0; i < kStateSize; ++i) ss[k].y[i] += dt * a[st][j] * ks[j][k].y[i];
    }
    const double ts = st == stages - 1 ? t + dt : t + c[st] * dt;
    ky[st] = Rhs(nominal, ts, ys);
    SensitivityRhs(ts, ys, ky[st], ss, Sides(ts), ks[st]);
  }
  for (int st = 0; st < stages; ++st) {
    for (int i = 0; i < kStateSize; ++i) y[i] += dt * b[st] * ky[st][i];
    for (int k = 0; k < n_; ++k)
      for (int i = 0; i < kStateSize; ++i) s[k].y[i] += dt * b[st] * ks[st][k].y[i];
  }
}

void Replay::JacobianAt(double t, const StateVector& y, JacobianPoint& p, const StateVector* f_known) {
  p.t = t;
  p.a.setZero();
  p.b.resize(kStateSize, n_);
  RigidRun& nominal = fam_.nominal();
  const bool central = opt_.central;
  const StateVector f = central ? StateVector{} : f_known ? *f_known : Rhs(nominal, t, y);
  // The columns' systems are the nominal's moved by 1e-7: solved through
  // their Schur complement (PerturbedSolveScope, SolveConstrained).
  const PerturbedSolveScope near_solves;
  // f_y: the right-hand side reads y[0..7] only (RigidRun::Rhs: the drive work
  // and the dissipated energy never feed back), so their columns stay 0; and
  // with no wheel on the step's corner, face or foot not the position (x, z)
  // either (RhsReadsPosition): those columns are exactly 0 (the difference
  // would give 0 bit for bit); the vertical velocity's column is then its
  // kinematic row's alone (z' = Zd, or 0 where the pivot stands on flat
  // ground), taken as the difference takes it (the same bits).
  constexpr int kReadCoordinates = 8;
  const bool reads_position = RhsReadsPosition(nominal.state().mode);
  const bool z_pinned = PivotOnFlat(nominal.state().mode);
  for (int c = 0; c < kReadCoordinates; ++c) {
    if (!reads_position && (c == kIx || c == kIz)) continue;
    if (unread_column_[c]) continue;  // multiplies S rows that are 0 through the segment
    const double h = opt_.state_relative_step * std::max(1.0, std::abs(y[c]));
    if (!reads_position && c == kIzDot) {
      if (!z_pinned) p.a(kIz, c) = central ? ((y[c] + h) - (y[c] - h)) / (2 * h) : ((y[c] + h) - y[c]) / h;
      continue;
    }
    StateVector yp = y;
    yp[c] += h;
    const StateVector fp = Rhs(nominal, t, yp);
    if (central) {
      StateVector ym = y;
      ym[c] -= h;
      const StateVector fm = Rhs(nominal, t, ym);
      for (int i = 0; i < kStateSize; ++i) p.a(i, c) = (fp[i] - fm[i]) / (2 * h);
    } else {
      for (int i = 0; i < kStateSize; ++i) p.a(i, c) = (fp[i] - f[i]) / h;
    }
  }
  // f_p: the moved runs at the nominal state; a side whose moved profile
  // knot lies past t is not used (Sides).
  Sides(t, sides_);
  const std::vector<int>& sides = sides_;
  // A key whose runs have the nominal's constants (the step's geometry and
  // the tyre friction aside: SameRhsConstantsWithoutSlip) reaches f here only
  // through the drive acceleration u(t), where f reads time and the profile
  // only through it: f_p e_k = f_u du_k/dp (0 for mu), with
  // du_k/dp the runs' own u(t) differenced (no right-hand side) and one
  // column f_u for every such key.
  const bool through_accel = opt_.accel_chain_rule && nominal.RhsReadsTimeOnlyThroughAccel();
  std::optional<StateVector> f_u;
  const auto accel_column = [&]() -> const StateVector& {
    if (f_u) return *f_u;
    const double u = nominal.DriveAccelAt(t), h = opt_.state_relative_step * std::max(1.0, std::abs(u));
    const StateVector fp = RhsAtAccel(nominal, t, u + h, y);
    const StateVector fm = central ? RhsAtAccel(nominal, t, u - h, y) : f;
    f_u.emplace();
    for (int i = 0; i < kStateSize; ++i) (*f_u)[i] = (fp[i] - fm[i]) / (central ? 2 * h : h);
    return *f_u;
  };
  // spring_chain_rule: the key whose column follows from the other's run
  // (`derived`), and that run's f.
  int derived = -1, source = -1;
  StateVector source_f{};
  const double dk = spring_step_, db = damper_step_;
  if (!central && spring_pair_in_segment_ && sides[spring_key_] == 0 && sides[damper_key_] == 0) {
    // Each run moves Q by -dk delta or -db delta': the larger one's
    // difference divided by it is f_Q with a forward difference's error.
    const bool from_spring = std::abs(dk * y[kIdelta]) >= std::abs(db * y[kIdeltaDot]);
    source = from_spring ? spring_key_ : damper_key_;
    derived = from_spring ? damper_key_ : spring_key_;
  }
  for (int k = 0; k < n_; ++k) {
    if (k == derived) continue;
    if (unread_key_[k]) {  // the moved runs' f is the nominal's bit for bit (RhsReadsBodyGeometry)
      p.b.col(k).setZero();
      continue;
    }
    if (through_accel && accel_keys_[k]) {
      double du = 0.0;
      if (central && sides[k] == 0) {
        const bool lower = fam_.offset(k, -1) == 0.0;
        const double um = lower ? nominal.DriveAccelAt(t) : fam_.moved(k, -1).DriveAccelAt(t);
        du = (fam_.moved(k, +1).DriveAccelAt(t) - um) / fam_.span(k);
      } else {
        const int side = sides[k] == -1 ? -1 : +1;
        RigidRun& run = side > 0 ? fam_.moved(k, +1) : fam_.backward(k);
        du = (run.DriveAccelAt(t) - nominal.DriveAccelAt(t)) / (side * fam_.step(k));
      }
      if (du == 0.0) {
        p.b.col(k).setZero();
      } else {
        const StateVector& fu = accel_column();
        for (int i = 0; i < kStateSize; ++i) p.b(i, k) = fu[i] * du;
      }
      continue;
    }
    if (central && sides[k] == 0) {
      const StateVector fp = Rhs(fam_.moved(k, +1), t, y);
      const bool lower = fam_.offset(k, -1) == 0.0;  // at its lower bound: the - side is the nominal
      const StateVector fm = lower ? Rhs(nominal, t, y) : Rhs(fam_.moved(k, -1), t, y);
      for (int i = 0; i < kStateSize; ++i) p.b(i, k) = (fp[i] - fm[i]) / fam_.span(k);
    } else {
      const int side = sides[k] == -1 ? -1 : +1;
      const StateVector base = central ? Rhs(nominal, t, y) : f;
      const StateVector fs = Rhs(side > 0 ? fam_.moved(k, +1) : fam_.backward(k), t, y);
      const double sh = side * fam_.step(k);
      for (int i = 0; i < kStateSize; ++i) p.b(i, k) = (fs[i] - base[i]) / sh;
      if (k == source) source_f = fs;
    }
  }
  if (derived >= 0) {
    // f_Q = (f_source - f - the damper's own power) / dQ; the derived column
    // is -delta f_Q (stiffness) or -delta' f_Q + delta'^2 e_dissipated
    // (damping). dQ = 0 only with delta = delta' = 0, where both columns
    // are 0 (Q and the power do not move with either key).
    const double delta = y[kIdelta], rate = y[kIdeltaDot];
    const bool from_spring = source == spring_key_;
    const double dq = from_spring ? -dk * delta : -db * rate;
    for (int i = 0; i < kStateSize; ++i) {
      double df = source_f[i] - f[i];
      if (!from_spring && i == kIdissipated) df -= db * rate * rate;
      const double fq = dq == 0.0 ? 0.0 : df / dq;
      p.b(i, derived) = from_spring ? -rate * fq + (i == kIdissipated ? rate * rate : 0.0) : -delta * fq;
    }
  }
}

const StateVector& Replay::RecordedStateAt(std::size_t i, double ts) const {
  for (const RunRecording* r : {&rec_, &exact_}) {
    const RecordedNode& nd = r->nodes[i];
    const auto it = std::lower_bound(nd.steps.begin(), nd.steps.end(), ts);
    if (it != nd.steps.end() && *it == ts) return nd.step_y[static_cast<std::size_t>(it - nd.steps.begin())];
  }
  throw std::logic_error(fmt::format("sensitivities: no recorded state at t = {:.17g} s", ts));
}

const StateVector* Replay::RecordedRhsAt(std::size_t i, double ts) const {
  for (const RunRecording* r : {&rec_, &exact_}) {
    const RecordedNode& nd = r->nodes[i];
    const auto it = std::lower_bound(nd.steps.begin(), nd.steps.end(), ts);
    if (it == nd.steps.end() || *it != ts) continue;
    const std::size_t j = static_cast<std::size_t>(it - nd.steps.begin());
    if (j >= nd.step_f.size()) return nullptr;
    const std::optional<StateVector>& f = nd.step_f[j];
    return f ? &*f : nullptr;
  }
  return nullptr;
}

void Replay::JacobianSegment(std::size_t i, const std::vector<double>& times, double& t, StateVector& y,
                             Columns& s) {
  if (times.empty()) return;
  // A coordinate pair the mode pins (f's rows 0: RhsPinsPitch, RhsPinsSlider)
  // whose S rows are exactly 0 at the segment's start keeps them 0 through it
  // (their rows of A and B are 0): A's columns of the pair multiply only those
  // zeros, so they are not taken (two right-hand sides fewer per point).
  unread_column_.fill(false);
  {
    const Mode& mode = fam_.nominal().state().mode;
    for (const auto& [pinned, position, rate] : {std::tuple{RhsPinsPitch(mode), kItheta, kIthetaDot},
                                                 std::tuple{RhsPinsSlider(mode), kIdelta, kIdeltaDot}}) {
      if (!pinned || !opt_.skip_pinned_columns) continue;
      bool zero = true;
      for (int k = 0; k < n_ && zero; ++k) zero = s[k].y[position] == 0.0 && s[k].y[rate] == 0.0;
      unread_column_[position] = unread_column_[rate] = zero;
    }
  }
  unread_key_.assign(n_, false);
  if (!RhsReadsBodyGeometry(fam_.nominal().model(), fam_.nominal().state().mode))
    for (int k = 0; k < n_; ++k) {
      if (!geometry_keys_[k]) continue;
      bool moved_d = false;
      for (int i = 0; i < kDiscreteValueCount; ++i) moved_d = moved_d || s[k].d[i] != 0.0;
      unread_key_[k] = !moved_d;
    }
  spring_pair_in_segment_ = false;
  if (spring_key_ >= 0) {
    bool moved_d = false;
    for (const int k : {spring_key_, damper_key_})
      for (int i = 0; i < kDiscreteValueCount; ++i) moved_d = moved_d || s[k].d[i] != 0.0;
    spring_pair_in_segment_ = !moved_d;
  }
  std::vector<double> all;  // the segment's start and its step times
  all.reserve(times.size() + 1);
  all.push_back(t);
  all.insert(all.end(), times.begin(), times.end());
  const std::size_t last = all.size() - 1;
  std::vector<JacobianPoint>& points = points_;
  std::size_t count = 0;
  for (std::size_t j = 0; j <= last; ++j)
    if (j % static_cast<std::size_t>(opt_.jacobian_stride) == 0 || j == last) {
      if (points.size() <= count) points.emplace_back();
      JacobianAt(all[j], j == 0 ? y : RecordedStateAt(i, all[j]), points[count++],
                 j == 0 ? nullptr : RecordedRhsAt(i, all[j]));
    }
  points.resize(count);  // the first `count` keep their storage for the next segment
  SensitivityMatrix sm(kStateSize, n_);
  for (int k = 0; k < n_; ++k)
    for (int r = 0; r < kStateSize; ++r) sm(r, k) = s[k].y[r];
  std::vector<SensitivityMatrix>& s_at = s_at_;
  IntegrateVariationalSegment(points, all, opt_.interpolation_points, sm, s_at, opt_.segment_scheme);
  const RecordedNode& a = rec_.nodes[i];
  for (std::size_t j = 1; j <= last; ++j) {
    for (int k = 0; k < n_; ++k)
      for (int r = 0; r < kStateSize; ++r) s[k].y[r] = s_at[j](r, k);
    t = all[j];
    y = RecordedStateAt(i, t);
    Take(ArgumentPlace::At::kStep, i, t, &a.post, y, s, nullptr);
  }
}

std::vector<double> Replay::RootTimeSensitivity(const RecordedNode& b, const Columns& s, const StateVector& f) {
  RigidRun& nominal = fam_.nominal();
  const double tau = opt_.time_step_s;
  // The guard that located the root: of those that fired, the one whose own
  // crossing, by its value and rate, lies nearest.
  int guard = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kGuardCount; ++i) {
    if (b.fired[i] == 0) continue;
    // A guard that reads its inactive constant at the root (gated, below) is
    // judged from a point just before it.
    double t0 = b.t;
    StateVector y0 = b.y_pre;
    if (Guard(nominal, i, t0, y0) == kInactiveGuard) t0 -= tau, y0 = Along(b.y_pre, -tau, f);
    const double g0 = Guard(nominal, i, t0, y0);
    const double gp = Guard(nominal, i, t0 + tau, Along(y0, tau, f));
    const double gm = Guard(nominal, i, t0 - tau, Along(y0, -tau, f));
    const double gdot = Derivative(gp, g0, gm, tau);
    const double offset = g0 != kInactiveGuard && gdot != 0.0 ? std::abs(g0 / gdot) + (b.t - t0)
                                                              : std::numeric_limits<double>::infinity();
    if (guard < 0 || offset < best) guard = i, best = offset;
  }
  std::vector<double> dt(n_, 0.0);
  if (guard < 0) return dt;
  // The guards' contact solves at states moved by tau f or h S_k: through
  // their Schur complement (PerturbedSolveScope, SolveConstrained).
  const PerturbedSolveScope near_solves;
  // The guard's derivatives at the root, or, for a guard that reads its
  // inactive constant there (gated by the very condition whose root it is:
  // a wheel's riser crossing is x - riser_x only before the riser), at a
  // point on the trajectory just before it, moved back until no difference
  // reads the constant (an O(offset) error, offset <= 1e-3 s).
  for (double back = 0.0; back <= 1e-3; back = back == 0.0 ? tau : 2 * back) {
    const double t0 = b.t - back;
    const StateVector y0 = Along(b.y_pre, -back, f);
    const double g0 = Guard(nominal, guard, t0, y0);
    const double gp = Guard(nominal, guard, t0 + tau, Along(y0, tau, f));
    const double gm = Guard(nominal, guard, t0 - tau, Along(y0, -tau, f));
    if (g0 == kInactiveGuard || gm == kInactiveGuard) continue;
    const double rate = Derivative(gp, g0, gm, tau);
    bool gated = false;
    for (int k = 0; k < n_ && !gated; ++k) {
      const double h = fam_.step(k);
      const bool forward = fam_.offset(k, -1) == 0.0;
      const double vp = Guard(fam_.moved(k, +1), guard, t0, Along(y0, h, s[k].y));
      const double vm = forward ? g0 : Guard(fam_.moved(k, -1), guard, t0, Along(y0, -h, s[k].y));
      if (back > 0.0 && (vp == kInactiveGuard || vm == kInactiveGuard)) gated = true;
      dt[k] = -Derivative(vp, g0, vm, h, forward) / rate;
    }
    if (gated) continue;
    if (rate == 0.0 || !std::isfinite(rate)) break;
    return dt;
  }
  out_.warnings.push_back(fmt::format("t = {:.6g} s: the root of {} has no usable rate; its time is taken as fixed",
                                      b.t, RigidGuardTable()[guard].name));
  std::fill(dt.begin(), dt.end(), 0.0);
  return dt;
}

std::vector<double> Replay::StopTimeSensitivity(double t0, const std::vector<double>& dt0) {
  const double stop = fam_.nominal().NextStop(t0);
  std::vector<double> dt(n_, 0.0);
  for (int k = 0; k < n_; ++k) {
    const double h = fam_.step(k);
    const double tp = fam_.moved(k, +1).NextStop(t0 + h * dt0[k]);
    const double tm = fam_.moved(k, -1).NextStop(t0 + fam_.offset(k, -1) * h * dt0[k]);
    dt[k] = (tp - tm) / fam_.span(k);
    // A moved stop that is another stop (a knot past the next one) is no derivative.
    if (!std::isfinite(dt[k]) || std::abs(tp - stop) > 1e3 * h * (1.0 + std::abs(stop))) {
      out_.warnings.push_back(fmt::format("t = {:.6g} s: the stop time moves onto another stop with {}; "
                                          "taken as fixed",
                                          stop, out_.keys[k]));
      dt[k] = 0.0;
    }
  }
  return dt;
}

std::pair<StateVector, DiscreteValues> Replay::ApplyReset(RigidRun& run, const RecordedNode& b, double t,
                                                          StateVector y) {
  if (b.kind == Kind::kRoot) run.HandleRoots(t, y.data(), b.fired);
  else if (b.kind == Kind::kStop) run.HandleStop(t, y.data());
  if (b.restarted) run.BeforeRestart(t, y.data());
  return {y, DiscreteValuesOf(run.state())};
}

void Replay::Jump(const RecordedNode& b, const std::vector<double>& dt, const StateVector& f_minus, Columns& s) {
  if (Unchanged(b)) return;  // S+ = S-: nothing moved and f+ = f-
  fam_.Restore(b.post, s);
  const StateVector f_plus = Rhs(fam_.nominal(), b.t, b.y_post);
  // The nominal run's own reset, taken once, with the case each of its
  // frictional impacts picks recorded: a forward key's - side, and the
  // branch every moved run's impacts solve first (ImpactCaseScope: the
  // derivative is the active branch's, and the moved resets need not
  // enumerate every case again).
  ImpactCaseTrace cases;
  std::pair<StateVector, DiscreteValues> nominal_reset;
  bool nominal_same = false;
  {
    const ImpactCaseScope record(ImpactCaseScope::Mode::kRecord, &cases);
    RigidRun& run = fam_.nominal();
    run.RestoreState(b.pre);
    nominal_reset = ApplyReset(run, b, b.t, b.y_pre);
    nominal_same = SameMode(run.state(), b.post);
  }
  // The moved resets' contact solves (a corner or foot impact, the contact
  // set after it): through their Schur complement (PerturbedSolveScope).
  const PerturbedSolveScope near_solves;
  for (int k = 0; k < n_; ++k) {
    const double h = fam_.step(k);
    StateVector v = s[k].y;
    for (int i = 0; i < kStateSize; ++i) v[i] += f_minus[i] * dt[k];
    std::pair<StateVector, DiscreteValues> r[2];
    bool same[2];
    for (int j = 0; j < 2; ++j) {
      const int sign = j == 0 ? +1 : -1;
      const double o = fam_.offset(k, sign);
      if (o == 0.0) {
        r[j] = nominal_reset;
        same[j] = nominal_same;
        continue;
      }
      // The moved run restored to b.pre with its discrete values moved.
      DiscreteValues d = DiscreteValuesOf(b.pre);
      for (int i = 0; i < kDiscreteValueCount; ++i) d[i] += o * h * s[k].d[i];
      RigidRun& run = fam_.Detached(k, sign);  // put into b.pre here, not into b.post first
      run.RestoreState(b.pre, [&](SimState& pre) { SetDiscreteValues(pre, d); });
      const ImpactCaseScope replay(ImpactCaseScope::Mode::kReplay, &cases);
      r[j] = ApplyReset(run, b, b.t + o * h * dt[k], Along(b.y_pre, o * h, v));
      same[j] = SameMode(run.state(), b.post);
    }
    double denom = fam_.span(k);
    std::pair<StateVector, DiscreteValues> lo = r[1], hi = r[0];
    if (!(same[0] && same[1]) && fam_.offset(k, -1) != 0.0) {
      // One side takes another branch: the one-sided difference of the side that keeps it.
      const auto& mid = nominal_reset;
      out_.warnings.push_back(fmt::format("t = {:.6g} s: the reset takes another branch when {} moves by {}h: {}",
                                          b.t, out_.keys[k], same[0] ? "-" : "+",
                                          same[0] || same[1] ? "one-sided difference" : "no derivative"));
      if (same[0]) lo = mid, denom = h;
      else if (same[1]) hi = mid, denom = h;
    }
    for (int i = 0; i < kStateSize; ++i) s[k].y[i] = (hi.first[i] - lo.first[i]) / denom - f_plus[i] * dt[k];
    for (int i = 0; i < kDiscreteValueCount; ++i) s[k].d[i] = (hi.second[i] - lo.second[i]) / denom;
  }
}

void Replay::FindArguments() {
  using At = ArgumentPlace::At;
  RigidRun& run = fam_.nominal();
  auto consider = [&](At at, std::size_t node, double t, const StateVector& y, const std::vector<int>& fired) {
    for (int m = 0; m < kMarginFunctionCount; ++m) {
      const std::optional<double> v = MarginExpression(static_cast<MarginId>(m), run, t, y.data(), &fired);
      if (v && *v < places_[m].value) places_[m] = {at, node, t, *v};
    }
  };
  const std::vector<RecordedNode>& nodes = exact_.nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const RecordedNode& a = nodes[i];
    const bool last = i + 1 == nodes.size();
    run.RestoreState(a.post);
    consider(At::kPost, i, a.t, a.y_post, kNoRoot);
    // The last step end of a segment is the next node's time: taken there, before its resets.
    for (std::size_t j = 0; j < a.steps.size(); ++j)
      if (!(j + 1 == a.steps.size() && !last)) consider(At::kStep, i, a.steps[j], a.step_y[j], kNoRoot);
    if (last) break;
    const RecordedNode& b = nodes[i + 1];
    run.RestoreState(b.pre);
    consider(At::kPre, i + 1, b.t, b.y_pre, b.fired);
  }
}

void Replay::Take(ArgumentPlace::At at, std::size_t node, double t, const SimState* snapshot, const StateVector& y,
                  const Columns& s, const std::vector<double>* dt, const std::vector<int>& fired) {
  for (int m = 0; m < kMarginFunctionCount; ++m) {
    const ArgumentPlace& p = places_[m];
    if (p.at != at || p.node != node || (at == ArgumentPlace::At::kStep && p.t != t)) continue;
    Argument& a = args_[m];
    a.value = p.value, a.t = p.t, a.y = y, a.columns = s, a.snapshot = snapshot, a.found = true;
    a.fired = &fired;
    a.dt = dt ? *dt : std::vector<double>{};
  }
}

std::vector<double> Replay::SegmentTimes(std::size_t i) const {
  const RecordedNode& g = rec_.nodes[i];
  const RecordedNode& e = exact_.nodes[i];
  const bool last = i + 1 == rec_.nodes.size();
  std::vector<double> times;
  if (last && !e.steps.empty()) {
    // Ended by the at-rest test at the exact run's step end t_end, which the
    // grid's run need not share: the grid's steps before it, then the exact
    // run's from there to t_end.
    const double t_end = e.steps.back();
    for (double t : g.steps)
      if (t < t_end) times.push_back(t);
    const double from = times.empty() ? g.t : times.back();
    for (double t : e.steps)
      if (t > from) times.push_back(t);
  } else {
    times = g.steps;
  }
  // The exact run's step ends where a margin's argument lies (the same times on the exact grid).
  for (const ArgumentPlace& p : places_)
    if (p.at == ArgumentPlace::At::kStep && p.node == i && p.t > g.t && (times.empty() || p.t < times.back()))
      times.push_back(p.t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

std::vector<double> Replay::ExpressionGradient(
    const std::function<std::optional<double>(const RigidRun&, double, const StateVector&)>& e, const Argument& a) {
  fam_.Restore(*a.snapshot, a.columns);
  std::vector<double> grad(n_, std::numeric_limits<double>::quiet_NaN());
  double rate = 0.0;
  if (!a.dt.empty()) {
    const StateVector f = Rhs(fam_.nominal(), a.t, a.y);
    const double tau = opt_.time_step_s;
    const auto ep = e(fam_.nominal(), a.t + tau, Along(a.y, tau, f));
    const auto em = e(fam_.nominal(), a.t - tau, Along(a.y, -tau, f));
    if (ep && em) rate = (*ep - *em) / (2 * tau);
  }
  const PerturbedSolveScope near_solves;  // the moved runs' solves: SolveConstrained
  for (int k = 0; k < n_; ++k) {
    const double h = fam_.step(k);
    const double o = fam_.offset(k, -1);
    const auto vp = e(fam_.moved(k, +1), a.t, Along(a.y, h, a.columns[k].y));
    const auto vm = e(fam_.moved(k, -1), a.t, Along(a.y, o * h, a.columns[k].y));
    if (!vp || !vm) continue;
    grad[k] = (*vp - *vm) / fam_.span(k) + (a.dt.empty() ? 0.0 : rate * a.dt[k]);
  }
  return grad;
}

void Replay::Run() {
  const std::vector<RecordedNode>& nodes = rec_.nodes;
  Columns s(n_);
  // The start: the initial state and the first restart as functions of the parameters.
  {
    const RecordedNode& a = nodes.front();
    for (int k = 0; k < n_; ++k) {
      std::pair<StateVector, DiscreteValues> r[2];
      for (int j = 0; j < 2; ++j) {
        RigidRun& run = fam_.moved(k, j == 0 ? +1 : -1);
        run.RestoreState(SimState{});
        run.Initialise();
        StateVector y = run.state().y;
        run.BeforeRestart(0.0, y.data());
        r[j] = {y, DiscreteValuesOf(run.state())};
        if (!SameMode(run.state(), a.post))
          out_.warnings.push_back(fmt::format("t = 0: the initial contact set changes when {} moves", out_.keys[k]));
      }
      for (int i = 0; i < kStateSize; ++i) s[k].y[i] = (r[0].first[i] - r[1].first[i]) / fam_.span(k);
      for (int i = 0; i < kDiscreteValueCount; ++i) s[k].d[i] = (r[0].second[i] - r[1].second[i]) / fam_.span(k);
    }
  }
  node_dt_.assign(nodes.size(), std::vector<double>(n_, 0.0));
  FindArguments();
  using At = ArgumentPlace::At;
  StateVector y{};
  double t = 0.0;
  std::size_t i = 0;
  for (;; ++i) {
    const RecordedNode& a = nodes[i];
    y = a.y_post;
    t = a.t;
    fam_.Restore(a.post, s);
    Take(At::kPost, i, t, &a.post, y, s, &node_dt_[i]);
    const bool last = i + 1 == nodes.size();
    seg_t0_ = t;
    seg_dt0_ = node_dt_[i];
    seg_start_is_stop_ = a.kind == Kind::kStop;
    seg_end_is_stop_ = !last && nodes[i + 1].kind == Kind::kStop;
    seg_t1_ = last ? t : nodes[i + 1].t;
    seg_dt1_ = seg_end_is_stop_ ? StopTimeSensitivity(t, node_dt_[i]) : std::vector<double>(n_, 0.0);
    const std::vector<double> times = SegmentTimes(i);
    // A segment of fewer steps than min_jacobian_steps (a 1 ms profile ramp)
    // has too few points for the interpolant: the stage differences.
    if (opt_.route == VariationalRoute::kStepJacobians && static_cast<int>(times.size()) >= opt_.min_jacobian_steps) {
      JacobianSegment(i, times, t, y, s);
    } else {
      for (double ts : times) {
        Step(t, ts - t, y, s);
        t = ts;
        Take(At::kStep, i, t, &a.post, y, s, nullptr);
      }
    }
    if (last) break;
    const RecordedNode& b = nodes[i + 1];
    // The recorded state at the node (the replay's y differs from it by the
    // nominal integration's error): the reset is applied where the run applied it.
    y = b.y_pre;
    fam_.Restore(b.pre, s);
    const StateVector f_minus = Rhs(fam_.nominal(), b.t, y);
    node_dt_[i + 1] = b.kind == Kind::kRoot ? RootTimeSensitivity(b, s, f_minus) : seg_dt1_;
    Take(At::kPre, i + 1, b.t, &b.pre, y, s, &node_dt_[i + 1], b.fired);
    Jump(b, node_dt_[i + 1], f_minus, s);
  }
  // The end: at the last node (a terminal event or the duration) or at the
  // step that found the robot at rest (a fixed time: the rest criterion is no guard).
  const RecordedNode& last = nodes.back();
  const bool at_node = exact_.nodes.back().steps.empty();
  const std::vector<double> dt_end = at_node ? node_dt_.back() : std::vector<double>(n_, 0.0);
  WriteOutputs(y, s, last.post, dt_end, t);
  if (failed_rhs_) out_.warnings.push_back("a right-hand side of the replay failed (no contact solution)");
}

void Replay::WriteOutputs(const StateVector& y_end, const Columns& s_end, const SimState& end_snapshot,
                          const std::vector<double>& dt_end, double t_end) {
  const Result& r = out_.run;
  // Margins: the tracker's least value (before the failure rule) against the replay's.
  std::vector<OutputSensitivity> m(kMarginFunctionCount);
  for (int j = 0; j < kMarginFunctionCount; ++j) {
    const auto id = static_cast<MarginId>(j);
    OutputSensitivity& o = m[j];
    o.name = MarginName(id);
    o.value = MarginOf(id, r.margins);
    o.gradient.assign(n_, std::numeric_limits<double>::quiet_NaN());
    const Argument& a = args_[j];
    if (!std::isfinite(o.value) || !a.found) {
      o.known = false;
      o.note = "no value (nothing to clear: flat ground, or never evaluated)";
      continue;
    }
    if (id == MarginId::kTraction && a.value == MarginOf(id, raw_) && r.peaks.friction_required_max >= kFrictionCap) {
      o.note = "the friction requirement is capped at its argument";
    }
    o.gradient = ExpressionGradient(
        [id, &a](const RigidRun& run, double t, const StateVector& y) {
          return MarginExpression(id, run, t, y.data(), a.fired);
        },
        a);
    o.note += fmt::format("{}argument at t = {:.6g} s{}", o.note.empty() ? "" : "; ", a.t,
                          a.dt.empty() ? "" : " (an event)");
    const double tol = 1e-6 + 1e-4 * std::abs(o.value);
    if (std::abs(a.value - o.value) > tol) {
      // The failure rule (failure_margins.hpp) set it, or the replay's least value is elsewhere.
      o.known = false;
      o.note = fmt::format("the run's value {:.6g} is not the replay's least value {:.6g} (t = {:.6g} s){}", o.value,
                           a.value, a.t,
                           MarginOf(id, r.margins) != MarginOf(id, raw_) ? ": set by the failure rule" : "");
    }
  }
  // climb_margin: the smaller clearance's.
  const OutputSensitivity& front = m[static_cast<int>(MarginId::kFrontClearance)];
  const OutputSensitivity& rear = m[static_cast<int>(MarginId::kRearClearance)];
  OutputSensitivity climb = r.margins.climb_margin_m == front.value ? front : rear;
  climb.name = "climb_margin";
  climb.value = r.margins.climb_margin_m;
  if (climb.value != front.value && climb.value != rear.value) {
    climb.known = false;
    climb.note = "neither clearance's value";
  }
  out_.margins.push_back(climb);
  for (auto& o : m) out_.margins.push_back(o);

  // Event times (the grid's nodes are the exact run's, one for one).
  for (std::size_t i = 0; i < exact_.nodes.size(); ++i) {
    const RecordedNode& nd = exact_.nodes[i];
    for (std::size_t e = nd.events_begin; e < nd.events_end && e < r.events.size(); ++e) {
      OutputSensitivity o;
      o.name = fmt::format("event.{}.{}", e, ToString(r.events[e]));
      o.value = r.events[e].t_s;
      o.gradient = node_dt_[i];
      out_.events.push_back(std::move(o));
    }
  }

  // The end time and state (rear-axle frame, as the trajectory's samples).
  OutputSensitivity end_time;
  end_time.name = "end_time";
  // The values are the exact run's (its end time and state); the gradients the replay's.
  const RecordedNode& exact_end = exact_.nodes.back();
  end_time.value = exact_end.steps.empty() ? exact_end.t : exact_end.steps.back();
  (void)t_end;
  end_time.gradient = dt_end;
  if (!exact_end.steps.empty()) {
    // Ended by the at-rest test (or the halt test) at an accepted step: a
    // step of the nominal integration, not an event; the end state is at that fixed time.
    end_time.known = false;
    end_time.note = "decided by the at-rest test at a step end, not by an event: no derivative";
  }
  out_.end_state.push_back(end_time);
  Argument a;
  a.t = t_end, a.y = y_end, a.columns = s_end, a.snapshot = &end_snapshot, a.dt = dt_end;
  static constexpr const char* kNames[kStateSize] = {"x", "z", "theta", "delta", "x_dot", "z_dot", "theta_dot",
                                                     "delta_dot", "drive_work", "dissipated"};
  for (int c = 0; c < kStateSize; ++c) {
    OutputSensitivity o;
    o.name = std::string("end.") + kNames[c];
    if (!end_time.known) o.note = "at the fixed end time (the end time itself has no derivative)";
    StateVector yr = exact_end.steps.empty() ? exact_end.y_post : exact_end.step_y.back();
    ChangePivot(fam_.nominal().model(), exact_end.post.mode.pivot, Pivot::kRear, yr.data());
    o.value = yr[c];
    o.gradient = ExpressionGradient(
        [c](const RigidRun& run, double, const StateVector& y) -> std::optional<double> {
          StateVector v = y;
          ChangePivot(run.model(), run.state().mode.pivot, Pivot::kRear, v.data());
          return v[c];
        },
        a);
    out_.end_state.push_back(std::move(o));
  }
}

}  // namespace

SensitivityResult ComputeSensitivities(const Scenario& scenario, const std::vector<SensitivityParameter>& parameters,
                                       const SensitivityOptions& options) {
  Validate(scenario);
  if (options.interpolation_points < 2 || options.interpolation_points > 8)
    throw std::invalid_argument(fmt::format("sensitivities: interpolation_points must be in [2, 8], got {}",
                                            options.interpolation_points));
  if (!(options.state_relative_step > 0.0 && options.state_relative_step < 1e-2))
    throw std::invalid_argument(fmt::format("sensitivities: state_relative_step must be in (0, 1e-2), got {:g}",
                                            options.state_relative_step));
  if (options.jacobian_stride < 1 || options.jacobian_stride > 8)
    throw std::invalid_argument(
        fmt::format("sensitivities: jacobian_stride must be in [1, 8], got {}", options.jacobian_stride));
  if (options.min_jacobian_steps < 1)
    throw std::invalid_argument(
        fmt::format("sensitivities: min_jacobian_steps must be >= 1, got {}", options.min_jacobian_steps));
  if (scenario.simulation.model != ModelFamily::kRigid)
    throw std::invalid_argument("sensitivities: simulation.model must be \"rigid\" (the thesis model has none)");
  // The corner landing's options change its reset (a rebound, a held rim),
  // whose Jacobian and event-time sensitivity are derived for the plastic,
  // free landing only: refused rather than differentiated wrongly.
  if (scenario.simulation.corner_restitution != 0.0)
    throw std::invalid_argument(fmt::format(
        "sensitivities: simulation.corner_restitution must be 0 (got {:g}): a rebounding corner landing's reset is "
        "not differentiated",
        scenario.simulation.corner_restitution));
  if (scenario.simulation.corner_landing_drive != CornerLandingDrive::kFree)
    throw std::invalid_argument(
        "sensitivities: simulation.corner_landing_drive must be \"free\": a held corner landing's reset is not "
        "differentiated");
  if (scenario.simulation.corner_landing != CornerLandingLaw::kImpact)
    throw std::invalid_argument(
        "sensitivities: simulation.corner_landing must be \"impact\": the compliant tyre's force is not "
        "differentiated");
  SensitivityResult out;
  for (const SensitivityParameter& p : parameters) out.keys.push_back(p.key);
  RigidRun run(scenario);
  RunRecording rec;
  out.run = ResultOrFailure([&] { return RecordRun(run, rec); });
  const Margins raw = out.run.margins;
  MarkFailedMargins(out.run);
  if (!out.run.margins_known || rec.nodes.empty()) {
    out.warnings.push_back("the run failed (" + out.run.message + "): no sensitivities");
    return out;
  }
  // The replay grid: a looser run of the same event sequence, or the exact run's own.
  out.replay_rtol = scenario.simulation.rtol;
  RunRecording grid_rec;
  const RunRecording* grid = &rec;
  const IntegratorKind kind = scenario.simulation.integrator;
  if (options.replay_rtol > scenario.simulation.rtol && kind != IntegratorKind::kEuler) {
    Scenario loose = scenario;
    loose.simulation.atol *= options.replay_rtol / scenario.simulation.rtol;
    loose.simulation.rtol = options.replay_rtol;
    // The replay's steps are Dormand-Prince's: an explicit 5(4) pair sizes
    // them (CVODE's BDF steps are many and cheap: 1.6 right-hand sides each
    // on optimum_0.5g_seed2.toml, against the replay's 6 stages).
    loose.simulation.integrator = IntegratorKind::kTsit5;
    RigidRun grid_run(loose);
    const Result gr = ResultOrFailure([&] { return RecordRun(grid_run, grid_rec); });
    out.grid_rhs_evaluations = gr.solver.rhs_evals;
    const std::string mismatch = grid_rec.nodes.empty() ? std::string("no record")
                                                        : SequenceMismatch(rec, out.run, grid_rec, gr);
    if (mismatch.empty()) {
      grid = &grid_rec;
      out.replay_rtol = options.replay_rtol;
    } else {
      out.warnings.push_back(fmt::format("the replay grid's run (rtol {:g}) has another event sequence ({}): "
                                         "the exact run's steps are used",
                                         options.replay_rtol, mismatch));
    }
  }
  Replay replay(scenario, parameters, options, rec, *grid, raw, out);
  replay.Run();
  return out;
}

}  // namespace stepsynth
