#include "core/model/impact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/model/pitch_trig.hpp"

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector4d;
// The unknowns of one case: a normal impulse per closed contact and a
// tangential one per sticking contact, at most two per contact. The rigid
// model has at most four contacts (a wheel wedged in the step's foot has two,
// foot_contact.cpp; the other wheel; the slider's end stop): up to 7 impulses;
// fixed-capacity types keep the enumeration free of heap allocation.
constexpr int kMaxUnknowns = 8;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;
using ColumnMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxUnknowns>;  // 4 x m
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxUnknowns, 4>;     // m x 4

/// Absolute tolerances from the problem's own scales, so that the checks do
/// not depend on units or on the size of the robot.
struct Tolerances {
  double velocity;  // m/s
  double impulse;   // N s
  double energy;    // J
};

Tolerances ScalesOf(const Matrix4d& mass, const Vector4d& qd, const std::vector<ImpactContact>& contacts) {
  double v = 1e-6;
  for (const ImpactContact& c : contacts) {
    v = std::max(v, std::abs(c.normal.dot(qd)));
    if (c.frictional) v = std::max({v, std::abs(c.tangent_velocity.dot(qd)), std::abs(c.rim_speed_mps)});
  }
  const double m = mass(0, 0) > 0.0 ? mass(0, 0) : mass.diagonal().maxCoeff();
  return Tolerances{1e-9 * v, 1e-9 * v * m, 1e-9 * (v * v * m + qd.dot(mass * qd))};
}

int ModeCount(const ImpactContact& c) { return c.bilateral ? 1 : (c.frictional ? 4 : 2); }

ContactMode ModeOf(const ImpactContact& c, int index) {
  if (c.bilateral) return ContactMode::kClosed;
  if (!c.frictional) return index == 0 ? ContactMode::kOpen : ContactMode::kClosed;
  static constexpr ContactMode kModes[4] = {ContactMode::kOpen, ContactMode::kStick, ContactMode::kSlipForward,
                                            ContactMode::kSlipBackward};
  return kModes[index];
}

/// Sign of the slip a sliding mode declares (+1 forward, -1 backward, 0 none).
double SlipSign(ContactMode m) {
  return m == ContactMode::kSlipForward ? 1.0 : (m == ContactMode::kSlipBackward ? -1.0 : 0.0);
}

/// The unknowns of one case: a normal impulse per closed contact (a sliding
/// one's tangential impulse rides on it as -sign(slip) mu lambda_n) and a
/// tangential impulse per sticking contact, each with its generalised
/// direction (column of W) and the velocity row it makes zero (row of C).
struct CaseSystem {
  ColumnMatrix W;  // 4 x m
  RowMatrix C;     // m x 4
  Vector target;   // m
  std::array<int, kMaxUnknowns> contact_of{};    // unknown -> contact index
  std::array<bool, kMaxUnknowns> is_tangent{};   // unknown is a stick contact's tangential impulse
};

CaseSystem BuildCase(const std::vector<ImpactContact>& contacts, const std::vector<ContactMode>& modes) {
  int n = 0;
  for (size_t k = 0; k < contacts.size(); ++k)
    n += modes[k] == ContactMode::kOpen ? 0 : (modes[k] == ContactMode::kStick ? 2 : 1);
  CaseSystem cs;
  cs.W.resize(4, n);
  cs.C.resize(n, 4);
  cs.target.resize(n);
  int i = 0;
  auto add = [&](int k, bool tangent, const Vector4d& col, const Vector4d& row, double target) {
    cs.W.col(i) = col;
    cs.C.row(i) = row.transpose();
    cs.target(i) = target;
    cs.contact_of[i] = k;
    cs.is_tangent[i] = tangent;
    ++i;
  };
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ImpactContact& c = contacts[k];
    const ContactMode m = modes[k];
    if (m == ContactMode::kOpen) continue;
    add(static_cast<int>(k), false, c.normal - SlipSign(m) * c.mu * c.tangent_impulse, c.normal, 0.0);
    if (m == ContactMode::kStick) add(static_cast<int>(k), true, c.tangent_impulse, c.tangent_velocity, c.rim_speed_mps);
  }
  return cs;
}

/// Normal and tangential impulse of every contact for the unknowns lambda.
void SplitImpulses(const std::vector<ImpactContact>& contacts, const std::vector<ContactMode>& modes,
                   const CaseSystem& cs, const Vector& lambda, std::vector<ContactImpulse>& out) {
  out.assign(contacts.size(), ContactImpulse{});
  for (size_t k = 0; k < contacts.size(); ++k) out[k].mode = modes[k];
  for (int i = 0; i < lambda.size(); ++i) {
    ContactImpulse& ci = out[cs.contact_of[i]];
    if (cs.is_tangent[i]) ci.tangent_impulse_ns = lambda(i);
    else ci.normal_impulse_ns = lambda(i);
  }
  for (size_t k = 0; k < contacts.size(); ++k)
    if (SlipSign(modes[k]) != 0.0) out[k].tangent_impulse_ns = -SlipSign(modes[k]) * contacts[k].mu * out[k].normal_impulse_ns;
}

/// The unknowns of each sticking contact (its normal and tangential
/// impulse), in the order of the contacts.
struct StickUnknowns {
  std::array<int, kMaxUnknowns> normal{}, tangent{};
  int count = 0;
};

StickUnknowns SticksOf(const std::vector<ContactMode>& modes, const CaseSystem& cs, int unknowns) {
  StickUnknowns st;
  for (size_t k = 0; k < modes.size(); ++k) {
    if (modes[k] != ContactMode::kStick) continue;
    for (int i = 0; i < unknowns; ++i) {
      if (cs.contact_of[i] != static_cast<int>(k)) continue;
      (cs.is_tangent[i] ? st.tangent : st.normal)[st.count] = i;
    }
    ++st.count;
  }
  return st;
}

/// Largest friction utilisation |tangential| / normal among the sticking
/// contacts at the impulses lambda + alpha v (infinity when a sticking
/// contact would need a negative normal impulse).
double WorstUtilisation(const StickUnknowns& st, const Vector& lambda, const Vector& v, double alpha) {
  double worst = 0.0;
  for (int j = 0; j < st.count; ++j) {
    const double normal = lambda(st.normal[j]) + alpha * v(st.normal[j]);
    const double tangent = lambda(st.tangent[j]) + alpha * v(st.tangent[j]);
    if (normal <= 0.0) return std::abs(tangent) > 0.0 ? HUGE_VAL : worst;
    worst = std::max(worst, std::abs(tangent) / normal);
  }
  return worst;
}

/// Solves one case's G lambda = e. Two sticking wheels on one rigid body make
/// the split of the tangential impulse between them statically indeterminate
/// (a null direction of G that leaves the motion unchanged): the split taken
/// is the one with the least worst friction utilisation, found on that line.
bool SolveCase(const std::vector<ImpactContact>& contacts, const std::vector<ContactMode>& modes, const CaseSystem& cs,
               const Matrix& G, const Vector& e, const Tolerances& tol, Vector& lambda) {
  const Eigen::FullPivLU<Matrix> lu(G);
  lambda = lu.solve(e);
  if (!lambda.allFinite() || (G * lambda - e).norm() > 1e3 * tol.velocity) return false;
  if (lu.rank() == G.rows()) return true;
  const Matrix kernel = lu.kernel();
  if (kernel.cols() != 1) return false;
  const Vector v = kernel.col(0);
  // A null direction that changes the motion would be a free mechanism: not a
  // case this model has; refuse it rather than pick an arbitrary motion.
  if ((cs.W * v).norm() > 1e-9 * (cs.W.norm() * v.norm())) return false;
  const StickUnknowns sticks = SticksOf(modes, cs, static_cast<int>(lambda.size()));
  auto worst_at = [&](double alpha) { return WorstUtilisation(sticks, lambda, v, alpha); };
  // Along the line the normal impulses are linear in alpha: keep them all
  // non-negative (a wide bracket where they do not change), then minimise the
  // worst utilisation, quasi-convex there (a maximum of linear-fractional
  // functions), by golden-section search.
  const double span = 1e3 * (lambda.norm() + tol.impulse) / v.norm();
  double lo = -span, hi = span;
  for (int i = 0; i < v.size(); ++i) {
    if (cs.is_tangent[i] || contacts[cs.contact_of[i]].bilateral || std::abs(v(i)) < 1e-12 * v.norm()) continue;
    const double root = -lambda(i) / v(i);  // the normal impulse is zero there
    if (v(i) > 0.0) lo = std::max(lo, root);
    else hi = std::min(hi, root);
  }
  if (lo > hi) return true;  // no split keeps every normal push: the checks reject it
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
  double fa = worst_at(a), fb = worst_at(b);
  for (int it = 0; it < 200 && hi - lo > 1e-14 * span; ++it) {
    if (fa <= fb) {
      hi = b, b = a, fb = fa;
      a = hi - phi * (hi - lo), fa = worst_at(a);
    } else {
      lo = a, a = b, fa = fb;
      b = lo + phi * (hi - lo), fb = worst_at(b);
    }
  }
  lambda += 0.5 * (lo + hi) * v;
  return true;
}

struct Candidate {
  FrictionalImpactResult r;
  int closed = 0, sticking = 0;
};

/// This thread's open ImpactCaseScope: its mode, trace and the next call's rank.
struct CaseScopeState {
  ImpactCaseScope::Mode mode = ImpactCaseScope::Mode::kRecord;
  ImpactCaseTrace* trace = nullptr;
  std::size_t next = 0;
};
thread_local CaseScopeState g_case_scope;

unsigned SignatureOf(const std::vector<ImpactContact>& contacts) {
  unsigned s = static_cast<unsigned>(contacts.size());
  for (const ImpactContact& c : contacts) s = s * 4u + (c.frictional ? 1u : 0u) + (c.bilateral ? 2u : 0u);
  return s;
}

/// True if the case's solution satisfies every complementarity condition.
bool Consistent(const std::vector<ImpactContact>& contacts, const FrictionalImpactResult& r, const Tolerances& tol) {
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ImpactContact& c = contacts[k];
    const ContactImpulse& ci = r.contacts[k];
    switch (ci.mode) {
      case ContactMode::kOpen:
        if (ci.normal_velocity_after < -tol.velocity) return false;
        break;
      case ContactMode::kClosed:
        if (!c.bilateral && ci.normal_impulse_ns < -tol.impulse) return false;
        break;
      case ContactMode::kStick:
        if (ci.normal_impulse_ns < -tol.impulse) return false;
        if (std::abs(ci.tangent_impulse_ns) > c.mu * ci.normal_impulse_ns + tol.impulse) return false;
        break;
      case ContactMode::kSlipForward:
      case ContactMode::kSlipBackward:
        if (ci.normal_impulse_ns < -tol.impulse) return false;
        if (SlipSign(ci.mode) * ci.slip_after < -tol.velocity) return false;
        break;
    }
  }
  return r.loss_j >= -tol.energy;
}

}  // namespace

FrictionalImpactResult SolveFrictionalImpact(const Matrix4d& mass, const Vector4d& qd_before,
                                             const std::vector<ImpactContact>& contacts) {
  const Tolerances tol = ScalesOf(mass, qd_before, contacts);
  const Eigen::LLT<Matrix4d> llt(mass);
  const Matrix4d Minv = llt.solve(Matrix4d::Identity());
  const double t_before = 0.5 * qd_before.dot(mass * qd_before);

  int total = 1, max_unknowns = 0;
  for (const ImpactContact& c : contacts) total *= ModeCount(c), max_unknowns += c.frictional ? 2 : 1;
  if (max_unknowns > kMaxUnknowns) {
    throw std::invalid_argument(fmt::format("SolveFrictionalImpact: {} contacts need up to {} impulses, more than "
                                            "the {} it supports (a wedged wheel's two contacts, the other wheel's and the slider's end stop)",
                                            contacts.size(), max_unknowns, kMaxUnknowns));
  }
  std::vector<ContactMode> modes(contacts.size());
  Candidate best, cand;  // reused across the cases: no allocation per case
  bool have_best = false;
  int best_code = -1;
  int consistent_cases = 0;
  // An open ImpactCaseScope: the case to replay (-1: none) and this call's rank.
  CaseScopeState& scope = g_case_scope;
  const unsigned signature = scope.trace ? SignatureOf(contacts) : 0u;
  int replayed = -1;
  if (scope.trace && scope.mode == ImpactCaseScope::Mode::kReplay) {
    const std::size_t rank = scope.next++;
    const std::vector<ImpactCaseTrace::Entry>& entries = scope.trace->entries;
    if (rank < entries.size() && entries[rank].signature == signature && entries[rank].code >= 0 &&
        entries[rank].code < total)
      replayed = entries[rank].code;
  }
  // One case of the enumeration, solved and checked; kept if the best so far
  // (inlined at both calls: a call per case cost the simulation 18 % here).
  auto consider = [&](int code) __attribute__((always_inline)) {
    int rest = code;
    for (size_t k = 0; k < contacts.size(); ++k) {
      modes[k] = ModeOf(contacts[k], rest % ModeCount(contacts[k]));
      rest /= ModeCount(contacts[k]);
    }
    const CaseSystem cs = BuildCase(contacts, modes);
    Vector lambda(cs.W.cols());
    if (cs.W.cols() > 0) {
      const Matrix G = cs.C * Minv * cs.W;
      const Vector e = cs.target - cs.C * qd_before;
      if (!SolveCase(contacts, modes, cs, G, e, tol, lambda)) return;
    }
    cand.closed = cand.sticking = 0;
    FrictionalImpactResult& r = cand.r;
    r.drive_work_j = r.loss_j = 0.0;
    r.qd_after = qd_before + (cs.W.cols() > 0 ? Vector4d(Minv * cs.W * lambda) : Vector4d::Zero());
    SplitImpulses(contacts, modes, cs, lambda, r.contacts);
    const Vector4d mean = 0.5 * (qd_before + r.qd_after);
    for (size_t k = 0; k < contacts.size(); ++k) {
      const ImpactContact& c = contacts[k];
      ContactImpulse& ci = r.contacts[k];
      ci.normal_velocity_after = c.normal.dot(r.qd_after);
      if (c.frictional) {
        ci.slip_after = c.tangent_velocity.dot(r.qd_after) - c.rim_speed_mps;
        // The motor's share of the tangential impulse's work: all of it but
        // the work on the slip of the contact point.
        r.drive_work_j += ci.tangent_impulse_ns * (c.rim_speed_mps + (c.tangent_impulse - c.tangent_velocity).dot(mean));
      }
      if (ci.mode != ContactMode::kOpen) ++cand.closed;
      if (ci.mode == ContactMode::kStick) ++cand.sticking;
    }
    r.loss_j = t_before + r.drive_work_j - 0.5 * r.qd_after.dot(mass * r.qd_after);
    if (!Consistent(contacts, r, tol)) return;
    ++consistent_cases;
    const bool better =
        !have_best || r.loss_j > best.r.loss_j + tol.energy ||
        (r.loss_j >= best.r.loss_j - tol.energy &&
         (cand.closed > best.closed || (cand.closed == best.closed && cand.sticking > best.sticking)));
    if (better) best = cand, have_best = true, best_code = code;
  };
  // The replayed case alone first; the whole enumeration if it is not
  // consistent here, or with no case to replay.
  if (replayed >= 0) consider(replayed);
  const bool kept_replayed = have_best;
  if (!have_best)
    for (int code = 0; code < total; ++code) consider(code);
  FrictionalImpactResult out;
  if (have_best) {
    out = best.r;
    out.consistent = true;
  } else {
    out.qd_after = qd_before;
    out.contacts.assign(contacts.size(), ContactImpulse{});
  }
  out.consistent_cases = consistent_cases;
  out.cases_tried = kept_replayed ? 1 : total;
  if (scope.trace && scope.mode == ImpactCaseScope::Mode::kRecord)
    scope.trace->entries.push_back({signature, have_best ? best_code : -1});
  return out;
}

ImpactCaseScope::ImpactCaseScope(Mode mode, ImpactCaseTrace* trace) {
  g_case_scope = CaseScopeState{mode, trace, 0};
}

ImpactCaseScope::~ImpactCaseScope() { g_case_scope = CaseScopeState{}; }

std::vector<ImpactContact> WheelContacts(const RigidModel& model, Pivot pivot, const double* y,
                                         const WheelAtImpact& rear, const WheelAtImpact& front,
                                         SliderState slider, double mu) {
  double c, s;
  PitchCosSin(y[2], c, s);
  const double rt = model.traction_arm;
  const bool pivot_is_rear = pivot == Pivot::kRear;
  std::vector<ImpactContact> out;
  for (int w = 0; w < 2; ++w) {
    const WheelAtImpact& wheel = w == 0 ? rear : front;
    if (!wheel.in_contact) continue;
    // Offset of this wheel's axle from the pivot axle along the body's x.
    const double lo = (w == 0) == pivot_is_rear ? 0.0 : model.OtherOffset(pivot);
    ImpactContact ct;
    ct.name = w == 0 ? "rear" : "front";
    ct.normal = Vector4d(0.0, 1.0, lo * c, 0.0);
    ct.frictional = wheel.driven;
    if (wheel.driven) {
      ct.tangent_velocity = Vector4d(1.0, 0.0, -lo * s, 0.0);
      ct.tangent_impulse = Vector4d(1.0, 0.0, rt - lo * s, 0.0);
      ct.rim_speed_mps = wheel.rim_speed_mps;
      ct.mu = mu;
    }
    out.push_back(ct);
  }
  if (HeldByStopOrLock(slider)) {
    ImpactContact ct;
    ct.name = "slider_stop";
    // delta grows towards the rear stop: leaving it means delta' < 0.
    ct.normal = Vector4d(0.0, 0.0, 0.0, slider == SliderState::kAtRearStop ? -1.0 : 1.0);
    ct.bilateral = slider == SliderState::kLocked;
    out.push_back(ct);
  }
  return out;
}

FrictionalLanding SolveFrictionalLanding(const RigidModel& model, const Phase& touching, Pivot pivot,
                                         const StateVector& y, double rim_speed_mps, double zeno_velocity_mps) {
  const WheelAtImpact rear{touching.RearTouches(), model.rear_driven, rim_speed_mps};
  const WheelAtImpact front{touching.FrontTouches(), model.front_driven, rim_speed_mps};
  std::vector<ImpactContact> contacts = WheelContacts(model, pivot, y.data(), rear, front, touching.slider,
                                                      model.tire_friction);
  const Eigen::Matrix4d mass = ComputeMassMatrixAndBias(model, pivot, y.data()).mass;
  const Eigen::Vector4d qd(y[4], y[5], y[6], y[7]);
  FrictionalLanding out;
  out.detail = SolveFrictionalImpact(mass, qd, contacts);
  if (out.detail.consistent) {
    bool slow_opening = false;
    const bool two_wheels = touching.ContactCount() == 2;
    for (size_t k = 0; k < contacts.size(); ++k) {
      const ContactImpulse& c = out.detail.contacts[k];
      if (two_wheels && contacts[k].name != "slider_stop" && c.mode == ContactMode::kOpen &&
          c.normal_velocity_after < zeno_velocity_mps) {
        contacts[k].bilateral = true;
        slow_opening = true;
      }
    }
    if (slow_opening) {
      const FrictionalImpactResult kept = SolveFrictionalImpact(mass, qd, contacts);
      if (kept.consistent) out.detail = kept, out.zeno_closed = true;
    }
  }
  out.consistent = out.detail.consistent;
  out.y = y;
  out.closed = touching;
  if (!out.consistent) return out;
  for (int i = 0; i < 4; ++i) out.y[4 + i] = out.detail.qd_after(i);
  out.drive_work_j = out.detail.drive_work_j;
  out.loss_j = out.detail.loss_j;
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ContactMode m = out.detail.contacts[k].mode;
    if (m == ContactMode::kSlipForward) out.slip = Slip::kForward;
    if (m == ContactMode::kSlipBackward) out.slip = Slip::kBackward;
    if (m != ContactMode::kOpen) continue;
    if (contacts[k].name == "rear") out.closed.rear = Surface::kNone;
    if (contacts[k].name == "front") out.closed.front = Surface::kNone;
    if (contacts[k].name == "slider_stop") out.closed.slider = SliderState::kFree;
  }
  out.closed.skid = Skid::kNone;
  out.closed.slip = Slip::kNone;
  return out;
}

}  // namespace stepsynth
