#include "mujoco/mujoco_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/model/rest_criterion.hpp"
#include "core/model/rigid_model.hpp"
#include "core/model/step_geometry.hpp"
#include "core/sim/failure_margins.hpp"
#include "mujoco/mujoco_model.hpp"

namespace stepsynth::mujoco {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Addresses of what the runner reads and writes in the exported model.
struct Ids {
  int x_q, x_v, z_v, pitch_q, pitch_v, rear_spin_v, front_spin_v;
  int slider_q = -1, slider_v = -1;
  int rear_body, front_body, rear_tyre, front_tyre, floor, step = -1;
  int rear_act = -1, front_act = -1;
};

Ids FindIds(const MujocoModel& mj, const Scenario& s) {
  const mjModel* m = mj.model();
  auto qpos = [&](const char* j) { return m->jnt_qposadr[mj.Id(mjOBJ_JOINT, j)]; };
  auto dof = [&](const char* j) { return m->jnt_dofadr[mj.Id(mjOBJ_JOINT, j)]; };
  Ids ids{};
  ids.x_q = qpos(names::kJointX);
  ids.x_v = dof(names::kJointX);
  ids.z_v = dof(names::kJointZ);
  ids.pitch_q = qpos(names::kJointPitch);
  ids.pitch_v = dof(names::kJointPitch);
  ids.rear_spin_v = dof(names::kJointRearSpin);
  ids.front_spin_v = dof(names::kJointFrontSpin);
  if (!s.slider.locked) {
    ids.slider_q = qpos(names::kJointSlider);
    ids.slider_v = dof(names::kJointSlider);
  }
  ids.rear_body = mj.Id(mjOBJ_BODY, "rear_wheel");
  ids.front_body = mj.Id(mjOBJ_BODY, "front_wheel");
  ids.rear_tyre = mj.Id(mjOBJ_GEOM, names::kRearTyre);
  ids.front_tyre = mj.Id(mjOBJ_GEOM, names::kFrontTyre);
  ids.floor = mj.Id(mjOBJ_GEOM, names::kFloor);
  if (s.step.height_m > 0.0) ids.step = mj.Id(mjOBJ_GEOM, names::kStep);
  if (s.robot.drive != DriveLayout::kFront) ids.rear_act = mj.Id(mjOBJ_ACTUATOR, names::kRearDrive);
  if (s.robot.drive != DriveLayout::kRear) ids.front_act = mj.Id(mjOBJ_ACTUATOR, names::kFrontDrive);
  return ids;
}

/// What one tyre touches now, with a normal force above the threshold.
struct TyreTouch {
  bool floor = false, top = false, riser = false;
  double penetration_m = 0.0, normal_n = 0.0, tangential_n = 0.0;
  bool Any() const { return floor || top || riser; }
};

/// Calls visit(contact, other geom, force in the contact frame) for every
/// contact of geom `tyre` this step (the force from mj_contactForce: normal,
/// two tangents, then torques).
template <class Visit>
void ForEachContactOf(const mjModel* m, const mjData* d, int tyre, Visit&& visit) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != tyre && c.geom2 != tyre) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    visit(c, c.geom1 == tyre ? c.geom2 : c.geom1, f);
  }
}

TyreTouch ReadTyre(const mjModel* m, const mjData* d, const Ids& ids, int tyre, double centre_z, double step_h,
                   double threshold_n) {
  TyreTouch out;
  ForEachContactOf(m, d, tyre, [&](const mjContact& c, int other, const mjtNum* f) {
    if (f[0] <= threshold_n) return;
    out.penetration_m = std::max(out.penetration_m, -c.dist);
    out.normal_n += f[0];
    out.tangential_n += std::hypot(f[1], f[2]);
    if (other == ids.floor) out.floor = true;
    if (other == ids.step) (centre_z >= step_h ? out.top : out.riser) = true;
  });
  return out;
}

/// Lift-off of one tyre: contact lost for at least `hold` after having had it.
struct LiftoffDetector {
  bool had_contact = false;
  double off_since = -1.0;
  void Update(bool touching, double t, double hold, std::optional<double>& liftoff) {
    if (touching) {
      had_contact = true;
      off_since = -1.0;
      return;
    }
    if (off_since < 0.0) off_since = t;
    if (had_contact && !liftoff && t - off_since >= hold) liftoff = off_since;
  }
};

/// Everything the run accumulates step by step.
struct Tracker {
  ClimbEventTimes events;
  Peaks peaks{-kInf, 0.0, kInf, 0.0, -kInf, kInf, 0.0};
  double front_clearance = kInf, rear_clearance = kInf, travel = kInf;
  double drive_speed_mps = std::numeric_limits<double>::quiet_NaN();  ///< the drive's speed reference (Command)
  double drive_time_s = 0.0;                                          ///< when it was last advanced
  bool front_hit_riser = false, rear_hit_riser = false;
  /// The previous step's wheel centres (for the touch margin's velocity) and
  /// whether each wheel was touching the step then.
  double previous_t = std::numeric_limits<double>::quiet_NaN();
  double previous_rear_x = 0.0, previous_rear_z = 0.0, previous_front_x = 0.0, previous_front_z = 0.0;
  bool rear_touching = false, front_touching = false;
  LiftoffDetector rear_lift, front_lift;
  TyreTouch rear_now, front_now;
};

struct State {
  double t, x, z, theta, theta_dot, delta, delta_dot, speed;
  double rear_x, rear_z, front_x, front_z;
};

State ReadState(const mjData* d, const Ids& ids) {
  State s{};
  s.t = d->time;
  s.x = d->qpos[ids.x_q];
  s.theta = d->qpos[ids.pitch_q];
  s.theta_dot = d->qvel[ids.pitch_v];
  s.speed = d->qvel[ids.x_v];
  if (ids.slider_q >= 0) {
    s.delta = -d->qpos[ids.slider_q];
    s.delta_dot = -d->qvel[ids.slider_v];
  }
  s.rear_x = d->xpos[3 * ids.rear_body];
  s.rear_z = d->xpos[3 * ids.rear_body + 2];
  s.front_x = d->xpos[3 * ids.front_body];
  s.front_z = d->xpos[3 * ids.front_body + 2];
  s.z = s.rear_z;
  return s;
}

/// Drive command of one wheel: the profile's speed over the loaded radius,
/// plus the body's pitch rate (the hinge turns relative to the body).
/// The speed follows the profile's acceleration, but braking only brings it
/// to 0, never below: the rigid model's brake hold (a braking driven axle
/// stops and is held, never driven backwards; docs/model.md). Tracking
/// start + integral of a instead reversed the wheels after a hard brake and
/// pulled the body over its front wheel.
/// The drivetrain's motor at the wheel (docs/physics-crosscheck.md,
/// "Drivetrain"): a DC motor at full voltage either way gives at most
/// T_s (1 - omega / W_f) forward and -T_s (1 + omega / W_f) backward, within
/// +-T_c of a current limit (T_s, W_f, T_c through the gear, omega the
/// hinge's speed relative to the body). The velocity actuator's force
/// kv (ctrl - omega) is kept in that window by limiting its command; the
/// constant envelope is also the actuator's forcerange (mjcf_export.cpp).
void LimitToMotor(const Drivetrain& dt, const mjModel* m, mjData* d, int actuator, int spin_dof) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const double G = dt.gear_ratio;
  const double stall = dt.stall_torque_nm ? G * *dt.stall_torque_nm : kNone;
  const double free = dt.free_speed_radps ? *dt.free_speed_radps / G : kNone;
  const double current = dt.current_limit_a ? G * *dt.torque_constant_nmpa * *dt.current_limit_a : kNone;
  const double omega = d->qvel[spin_dof];
  const double hi = std::min(stall * (1.0 - omega / free), current);
  const double lo = std::max(-stall * (1.0 + omega / free), -current);
  const double kv = m->actuator_gainprm[actuator * mjNGAIN];
  const double force = kv * (d->ctrl[actuator] - omega);
  d->ctrl[actuator] = omega + std::clamp(force, lo, hi) / kv;
}

void Command(const Scenario& s, const MujocoRunOptions& o, const mjModel* m, mjData* d, const Ids& ids,
             const State& st, Tracker& tr) {
  if (std::isnan(tr.drive_speed_mps)) tr.drive_speed_mps = s.start_speed_mps, tr.drive_time_s = st.t;
  tr.drive_speed_mps += s.profile.VelocityChange(st.t) - s.profile.VelocityChange(tr.drive_time_s);
  tr.drive_time_s = st.t;
  const bool held = tr.drive_speed_mps <= 0.0;  // braked to rest: held there, nothing fed forward
  tr.drive_speed_mps = std::max(tr.drive_speed_mps, 0.0);
  // The servo's lead: the speed it would lag by at this acceleration (MjcfOptions::drive_feedforward).
  const double lead_mps = held ? 0.0 : o.mjcf.drive_feedforward * s.profile.Acceleration(st.t) * DriveTimeConstant(s, o.mjcf);
  const double v_cmd = tr.drive_speed_mps + lead_mps;
  const double r = s.robot.wheel_radius_m;
  if (ids.rear_act >= 0) d->ctrl[ids.rear_act] = v_cmd / (r - 0.5 * tr.rear_now.penetration_m) + st.theta_dot;
  if (ids.front_act >= 0) d->ctrl[ids.front_act] = v_cmd / (r - 0.5 * tr.front_now.penetration_m) + st.theta_dot;
  if (!s.drivetrain.TorqueLimited()) return;
  if (ids.rear_act >= 0) LimitToMotor(s.drivetrain, m, d, ids.rear_act, ids.rear_spin_v);
  if (ids.front_act >= 0) LimitToMotor(s.drivetrain, m, d, ids.front_act, ids.front_spin_v);
}

void Track(const Scenario& s, const MujocoRunOptions& o, const mjModel* m, const mjData* d, const Ids& ids,
           const State& st, Tracker& tr) {
  const double h = s.step.height_m;
  const double threshold = o.contact_force_fraction * (s.robot.mass_kg + s.slider.mass_kg) * kGravity;
  tr.rear_now = ReadTyre(m, d, ids, ids.rear_tyre, st.rear_z, h, threshold);
  tr.front_now = ReadTyre(m, d, ids, ids.front_tyre, st.front_z, h, threshold);
  tr.rear_lift.Update(tr.rear_now.Any(), st.t, o.liftoff_hold_s, tr.events.rear_liftoff_s);
  tr.front_lift.Update(tr.front_now.Any(), st.t, o.liftoff_hold_s, tr.events.front_liftoff_s);
  if (tr.front_now.top && !tr.events.front_on_top_s) tr.events.front_on_top_s = st.t;
  if (tr.rear_now.top && !tr.events.rear_on_top_s) tr.events.rear_on_top_s = st.t;
  tr.front_hit_riser = tr.front_hit_riser || tr.front_now.riser;
  tr.rear_hit_riser = tr.rear_hit_riser || tr.rear_now.riser;

  Peaks& p = tr.peaks;
  if (st.theta > p.theta_max_rad) p.theta_max_rad = st.theta, p.theta_max_time_s = st.t;
  if (st.theta < p.theta_min_rad) p.theta_min_rad = st.theta, p.theta_min_time_s = st.t;
  p.delta_max_m = std::max(p.delta_max_m, st.delta);
  p.delta_min_m = std::min(p.delta_min_m, st.delta);
  double driven_normal = 0.0, driven_tangential = 0.0;
  if (ids.rear_act >= 0) driven_normal += tr.rear_now.normal_n, driven_tangential += tr.rear_now.tangential_n;
  if (ids.front_act >= 0) driven_normal += tr.front_now.normal_n, driven_tangential += tr.front_now.tangential_n;
  if (driven_normal > threshold) p.friction_required_max = std::max(p.friction_required_max, driven_tangential / driven_normal);

  if (h > 0.0) {
    const StepGeometry g{s.RiserX(), h, s.robot.wheel_radius_m};
    // As in the rigid model (docs/model.md, section 5): the least clearance
    // before the riser line, and where a wheel first touches the corner or
    // riser, its touch margin from the centre's velocity over the last step.
    const double dt = st.t - tr.previous_t;
    auto wheel = [&](double x, double z, double previous_x, double previous_z, bool& touching, double& clearance) {
      if (x > g.riser_x_m) {
        touching = false;
        return;
      }
      const double c = g.Clearance(x, z);
      clearance = std::min(clearance, c);
      const bool touch = c <= 0.0;
      if (touch && !touching && dt > 0.0)
        clearance = std::min(clearance, g.TouchMargin(x, z, (x - previous_x) / dt, (z - previous_z) / dt));
      touching = touch;
    };
    wheel(st.front_x, st.front_z, tr.previous_front_x, tr.previous_front_z, tr.front_touching, tr.front_clearance);
    wheel(st.rear_x, st.rear_z, tr.previous_rear_x, tr.previous_rear_z, tr.rear_touching, tr.rear_clearance);
  }
  tr.previous_t = st.t;
  tr.previous_rear_x = st.rear_x, tr.previous_rear_z = st.rear_z;
  tr.previous_front_x = st.front_x, tr.previous_front_z = st.front_z;
  const double b_x = s.slider.rest_m - st.delta;
  tr.travel = std::min({tr.travel, b_x - s.slider.rail_min_m, s.slider.rail_max_m - b_x});
}

/// Both axles on the step top (within on_top_tolerance of H + r, past the riser).
bool BothOnTop(const Scenario& s, const MujocoRunOptions& o, const State& st) {
  const double top_z = s.step.height_m + s.robot.wheel_radius_m;
  auto on_top = [&](double x, double z) {
    return s.step.height_m > 0.0 && x > s.RiserX() && std::abs(z - top_z) <= o.on_top_tolerance_m;
  };
  return on_top(st.front_x, st.front_z) && on_top(st.rear_x, st.rear_z);
}

/// At rest in pitch and slider (the robot may still roll on): the rigid
/// model's conditions on theta, theta_dot, delta_dot and the slider's swing
/// (CheckAtRest with both wheels on the top and the drive finished: the
/// caller checks those itself), or with kLoose the options' own thresholds.
bool AtRest(const Scenario& s, const MujocoRunOptions& o, const State& st) {
  if (o.rest_test == MujocoRestTest::kScenario) {
    RestQuery q;
    q.phase.rear = q.phase.front = Surface::kTop;
    q.drive_finished = true;
    q.theta = st.theta, q.theta_dot = st.theta_dot, q.delta = st.delta, q.delta_dot = st.delta_dot;
    return CheckAtRest(s, q, /*describe=*/false).at_rest;
  }
  return std::abs(st.theta) < o.rest_theta_rad && std::abs(st.theta_dot) < o.rest_theta_dot_radps &&
         std::abs(st.delta_dot) < o.rest_delta_dot_mps;
}

/// No acceleration left in a clock-timed profile at t (a phased one is
/// replayed by RunCrosscheck: decided at the end of the run).
bool DriveDone(const Scenario& s, double t) {
  if (!s.drive_phases.empty()) return false;
  const auto& k = s.profile.knots();
  return k.empty() || (t >= k.back().time_s && k.back().accel_mps2 == 0.0);
}

/// The outcome of a run that reached its duration without tipping over.
void Classify(const Scenario& s, const MujocoRunOptions& o, const State& st, const Tracker& tr, MujocoRun& run) {
  const double top_z = s.step.height_m + s.robot.wheel_radius_m;
  auto on_top = [&](double x, double z) {
    return s.step.height_m > 0.0 && x > s.RiserX() && std::abs(z - top_z) <= o.on_top_tolerance_m;
  };
  const bool front_top = on_top(st.front_x, st.front_z);
  const bool rear_top = on_top(st.rear_x, st.rear_z);
  const bool at_rest = AtRest(s, o, st);
  if (!(s.step.height_m > 0.0)) {
    run.outcome = Outcome::kTimeout;  // as the rigid model: nothing to climb, nothing failed
    run.message = "flat ground: the run ended without climbing or failing";
  } else if (front_top && rear_top) {
    run.outcome = at_rest ? Outcome::kClimbed : Outcome::kTimeout;
    run.message = at_rest ? "both axles on the top and at rest at the end"
                          : fmt::format("both axles on the top but still moving at the end (theta {:.2f} deg, "
                                        "theta_dot {:.3f} rad/s, delta_dot {:.3f} m/s)",
                                        st.theta * 180.0 / M_PI, st.theta_dot, st.delta_dot);
  } else if (!front_top) {
    if (tr.events.front_on_top_s) {
      run.outcome = Outcome::kFellBack;
      run.message = fmt::format("the front reached the top at {:.3f} s but is off it at the end", *tr.events.front_on_top_s);
    } else if (tr.front_hit_riser) {
      run.outcome = Outcome::kFrontBlocked;
      run.message = "the front tyre met the riser or corner from below and never got onto the top";
    } else {
      run.outcome = Outcome::kStalled;
      run.message = "the front never reached the step";
    }
  } else if (tr.rear_hit_riser) {
    run.outcome = Outcome::kRearBlocked;
    run.message = "the front is on the top; the rear tyre met the riser or corner from below and stays down";
  } else if (tr.events.rear_liftoff_s) {
    run.outcome = Outcome::kFellBack;
    run.message = "the front is on the top; the rear lifted but is back below the top at the end";
  } else {
    run.outcome = Outcome::kStalled;
    run.message = "the front is on the top; the rear never lifted";
  }
}

/// The step box's force on one tyre, world x and z (N), the floor's normal
/// force on it and its deepest sinkage into the box: every contact counts.
struct StepForce {
  double fx = 0.0, fz = 0.0, floor_n = 0.0, penetration_m = 0.0;
  bool touching = false;
};

StepForce ReadStepForce(const mjModel* m, const mjData* d, const Ids& ids, int tyre) {
  StepForce out;
  ForEachContactOf(m, d, tyre, [&](const mjContact& c, int other, const mjtNum* f) {
    if (other == ids.floor) {
      out.floor_n += f[0];
      return;
    }
    if (other != ids.step) return;
    // f is in the contact frame (rows of c.frame: normal, two tangents) and
    // acts on geom2 (the normal points from geom1 to geom2).
    const double sign = c.geom2 == tyre ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) {
      out.fx += sign * f[k] * c.frame[3 * k + 0];
      out.fz += sign * f[k] * c.frame[3 * k + 2];
    }
    out.penetration_m = std::max(out.penetration_m, -c.dist);
    out.touching = out.touching || c.dist < 0.0 || f[0] > 0.0;
  });
  return out;
}

/// One step of the contact log, if a tyre touches the step box or touched it
/// within the tail.
void LogContacts(const MujocoRunOptions& o, const mjModel* m, const mjData* d, const Ids& ids, const State& st,
                 double riser_x, double& last_touch_s, std::vector<ContactLogSample>& log) {
  if (ids.step < 0) return;
  const StepForce rear = ReadStepForce(m, d, ids, ids.rear_tyre);
  const StepForce front = ReadStepForce(m, d, ids, ids.front_tyre);
  if ((rear.touching && st.rear_x < riser_x) || (front.touching && st.front_x < riser_x)) last_touch_s = st.t;
  if (!(st.t - last_touch_s <= o.contact_log_tail_s)) return;
  log.push_back({st.t, st.x, st.z, st.theta, st.speed, d->qvel[ids.z_v], st.theta_dot, st.delta_dot,
                 d->qvel[ids.rear_spin_v], d->qvel[ids.front_spin_v], rear.fx, rear.fz, rear.floor_n,
                 rear.penetration_m, front.fx, front.fz, front.floor_n, front.penetration_m});
}

bool BadState(const mjData* d) {
  return d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
         d->warning[mjWARN_BADQVEL].number > 0;
}

}  // namespace

MujocoRun RunMujoco(const Scenario& s, const MujocoRunOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const MjcfExport exported = ExportMjcf(s, o.mjcf);
  if (o.mjcf.pin_rear_axle) throw std::invalid_argument("RunMujoco: the pinned-axle fixture is for mj_forward only");
  const MujocoModel mj = MujocoModel::FromXml(exported.xml);
  mj.ResetToKey(names::kInitialKey);
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  const Ids ids = FindIds(mj, s);

  MujocoRun run;
  run.rear_contact = exported.rear;
  run.front_contact = exported.front;
  run.drive_gain = exported.drive_gain;
  Tracker tr;
  const double sample_period = o.sample_rate_hz > 0.0 ? 1.0 / o.sample_rate_hz : kInf;
  double next_sample = 0.0;
  State st = ReadState(d, ids);
  Track(s, o, m, d, ids, st, tr);
  bool finished = false;
  std::optional<double> rest_since;  // at rest on the top since
  double last_step_touch_s = -kInf;  // the contact log's last step-box touch
  while (!finished && d->time < s.simulation.duration_s - 0.5 * m->opt.timestep) {
    Command(s, o, m, d, ids, st, tr);
    mj_step(m, d);
    ++run.steps;
    st = ReadState(d, ids);
    if (BadState(d) || !std::isfinite(st.theta)) {
      run.outcome = Outcome::kSolverFailure;
      run.message = fmt::format("MuJoCo's state went bad at {:.4f} s ({})", st.t, mj.WarningSummary());
      finished = true;
      break;
    }
    Track(s, o, m, d, ids, st, tr);
    if (o.contact_log) LogContacts(o, m, d, ids, st, s.RiserX(), last_step_touch_s, run.contact_log);
    if (st.t >= next_sample) {
      run.trajectory.push_back({st.t, st.x, st.z, st.theta, st.theta_dot, st.delta, st.delta_dot, st.speed});
      next_sample += sample_period;
    }
    if (st.theta > s.simulation.tip_limit_rad || st.theta < -s.simulation.nose_limit_rad) {
      const bool backward = st.theta > 0.0;
      run.outcome = backward ? Outcome::kFlippedBackward : Outcome::kFlippedForward;
      run.message = fmt::format("theta {:.1f} deg passed the {} limit at {:.3f} s", st.theta * 180.0 / M_PI,
                                backward ? "tip" : "nose", st.t);
      finished = true;
    }
    // `climbed` is decided where it happens, as in the rigid model: both
    // axles on the top, at rest in pitch and slider, the drive done, held
    // for simulation.settle_time. The run stops there (what follows, the
    // robot rolling on along the top, is not the climb being judged).
    if (!finished && BothOnTop(s, o, st) && AtRest(s, o, st) && DriveDone(s, st.t)) {
      if (!rest_since) rest_since = st.t;
      if (st.t >= *rest_since + s.simulation.settle_time_s - 1e-9) {
        run.outcome = Outcome::kClimbed;
        run.message = fmt::format("both axles on the top and at rest from {:.3f} s", *rest_since);
        finished = true;
      }
    } else {
      rest_since.reset();
    }
  }
  if (!finished) Classify(s, o, st, tr, run);
  run.end_time_s = st.t;
  run.events = tr.events;
  run.peaks = tr.peaks;
  Margins& mg = run.margins;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mg.front_clearance_m = std::isfinite(tr.front_clearance) ? tr.front_clearance : nan;
  mg.rear_clearance_m = std::isfinite(tr.rear_clearance) ? tr.rear_clearance : nan;
  mg.climb_margin_m = std::min(mg.front_clearance_m, mg.rear_clearance_m);
  if (std::isnan(mg.front_clearance_m) || std::isnan(mg.rear_clearance_m)) mg.climb_margin_m = nan;
  mg.tip_margin_rad = s.simulation.tip_limit_rad - tr.peaks.theta_max_rad;
  mg.nose_margin_rad = s.simulation.nose_limit_rad + tr.peaks.theta_min_rad;
  mg.travel_margin_m = tr.travel;
  mg.traction_margin = s.robot.tire_friction - tr.peaks.friction_required_max;
  MarkFailedMargins(run.outcome, run.events.front_on_top_s.has_value(), mg);  // as the rigid model's
  run.warnings = mj.WarningCount();
  run.warning_summary = mj.WarningSummary();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace stepsynth::mujoco
