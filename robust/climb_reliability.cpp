#include "robust/climb_reliability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/failure_margins.hpp"
#include "core/sim/hybrid_simulator.hpp"
#include "robust/evaluation.hpp"
#include "robust/standard_space.hpp"
#include "robust/statistics.hpp"
#include "robust/summary.hpp"

namespace stepsynth::robust {

namespace {

using Clock = std::chrono::steady_clock;

bool Finite(double bound) { return bound != -std::numeric_limits<double>::infinity(); }

/// d(applied value)/d(draw) of a parameter: the Mode's factor (the clamps
/// that keep a delay >= 0 or a duration > 0 are not differentiated: they act
/// only at a physical limit the distributions' checks keep away from).
double AppliedPerDraw(const Parameter& p) {
  if (p.target == Target::kTriggerNoise) return p.noise;
  return p.mode == Mode::kFraction ? p.nominal : 1.0;
}

/// The value a SensitivityParameter may not go below (a difference step
/// there is taken forward only).
double LowerLimitOf(Target t) {
  switch (t) {
    case Target::kStepGap:
    case Target::kStepHeight:
    case Target::kSliderMass:
    case Target::kSliderStiffness:
    case Target::kSliderDamping:
    case Target::kTireFriction:
    case Target::kTriggerDelay: return 0.0;
    default: return -std::numeric_limits<double>::infinity();
  }
}

/// g of a run's margins under `counting`, and the term that sets it.
struct LimitStateOfRun {
  bool known = false;
  double g = 0.0;
  std::string term;
  bool counted = false;
  bool replaced = false;
};

LimitStateOfRun LimitStateOf(const ClimbCounting& counting, bool climbed, bool margins_known, const Margins& m) {
  LimitStateOfRun s;
  if (!margins_known) return s;
  s.g = std::numeric_limits<double>::infinity();
  if (Finite(counting.min_climb_margin_m)) s.g = m.climb_margin_m - counting.min_climb_margin_m, s.term = "climb_margin";
  if (Finite(counting.min_front_clearance_m) && m.front_clearance_m - counting.min_front_clearance_m < s.g)
    s.g = m.front_clearance_m - counting.min_front_clearance_m, s.term = "front_clearance";
  if (!std::isfinite(s.g)) return s;  // NaN margins (flat ground): nothing to clear
  s.known = true;
  s.counted = counting.Counts(climbed, m);
  if (!s.counted && s.g >= 0.0) {
    s.g = -kUnmeasuredViolation;
    s.replaced = true;
  }
  return s;
}

std::vector<std::string> SequenceOf(const Result& r) {
  std::vector<std::string> seq;
  for (const Event& e : r.events) seq.push_back(ToString(e));
  return seq;
}

/// The space's continuous parameters (the coordinates of u) and the map from u.
class StandardSpace {
 public:
  StandardSpace(const Scenario& nominal, const SampleSpace& space)
      : nominal_(nominal), space_(space), coordinates_(StandardCoordinates(space.parameters())) {}
  int dimension() const { return static_cast<int>(coordinates_.size()); }
  std::size_t parameter(int i) const { return coordinates_[static_cast<std::size_t>(i)]; }

  /// The applied values (SampleSpace::AppliedValues) at u; a discrete input at its nominal.
  std::vector<double> Applied(std::span<const double> u) const {
    const auto& ps = space_.parameters();
    std::vector<double> draws(ps.size());
    for (std::size_t p = 0; p < ps.size(); ++p) draws[p] = ps[p].nominal;  // discrete: the nominal index
    for (int i = 0; i < dimension(); ++i) draws[parameter(i)] = DrawOfStandard(ps[parameter(i)].distribution, u[i]);
    std::vector<double> applied;
    space_.AppliedValues(nominal_, draws, applied);
    return applied;
  }
  /// d applied / d u_i at u.
  double AppliedPerStandard(int i, double u) const {
    const Parameter& p = space_.parameters()[parameter(i)];
    return AppliedPerDraw(p) * DrawDerivative(p.distribution, u);
  }
  Scenario ScenarioAt(std::span<const double> applied) const {
    Scenario s;
    space_.Apply(nominal_, applied, s);
    s.simulation.sample_rate_hz = 0.0;
    return s;
  }

 private:
  const Scenario& nominal_;
  const SampleSpace& space_;
  std::vector<std::size_t> coordinates_;
};

ClimbPoint PointOf(std::span<const double> u, const ClimbCounting& counting, const Result& run) {
  ClimbPoint pt;
  pt.u.assign(u.begin(), u.end());
  pt.outcome = ToString(run.outcome);
  const LimitStateOfRun s = LimitStateOf(counting, run.Climbed(), run.margins_known, run.margins);
  pt.counted = s.counted;
  pt.g = s.g;
  pt.term = s.term;
  pt.g_replaced = s.replaced;
  pt.event_sequence = SequenceOf(run);
  if (!s.known) pt.valid = false, pt.message = "the margins are unknown (" + run.message + ")";
  return pt;
}

/// A plain run at u (the design point's check): no gradient.
ClimbPoint SimulatePoint(const StandardSpace& ss, std::span<const double> u, const ClimbCounting& counting) {
  const std::vector<double> applied = ss.Applied(u);
  Scenario s = ss.ScenarioAt(applied);
  try {
    Validate(s);
  } catch (const std::invalid_argument& e) {
    ClimbPoint pt;
    pt.u.assign(u.begin(), u.end());
    pt.valid = false;
    pt.outcome = kInvalidSample;
    pt.message = e.what();
    return pt;
  }
  return PointOf(u, counting, Simulate(s));
}

std::string Describe(const ClimbPoint& p, UnitSystem units) {
  if (!p.valid) return fmt::format("{} ({})", p.outcome, p.message);
  return fmt::format("{}, g = {} ({}){}{}, {} events", p.outcome, ShowLength(p.g, units, true), p.term,
                     p.counted ? ", counted" : ", not counted", p.g_replaced ? ", g replaced" : "",
                     p.event_sequence.size());
}

}  // namespace

ClimbCounting ClearClimbCounting() {
  ClimbCounting c;
  c.min_climb_margin_m = 0.0;
  return c;
}

bool ClimbReliabilityOptions::IsValid(std::string* error) const {
  std::string e;
  if (!form.IsValid(&e)) {
    if (error) *error = "form." + e;
    return false;
  }
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!Finite(counting.min_climb_margin_m) && !Finite(counting.min_front_clearance_m))
    return fail("counting: no bound on climb_margin or front_clearance: the limit state needs at least one margin");
  if (!(check_step > 0.0) || !std::isfinite(check_step))
    return fail(fmt::format("check_step = {:g}: must be > 0 (finite)", check_step));
  if (!(jump_factor >= 1.0) || !std::isfinite(jump_factor))
    return fail(fmt::format("jump_factor = {:g}: must be >= 1 (finite)", jump_factor));
  return true;
}

ClimbReliability AnalyseClimbReliability(const Scenario& nominal, const SampleSpace& space,
                                         const ClimbReliabilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("reliability: " + error);
  if (nominal.simulation.model != ModelFamily::kRigid)
    throw std::invalid_argument("reliability: simulation.model must be \"rigid\" (the thesis model has no sensitivities)");
  const StandardSpace ss(nominal, space);
  if (ss.dimension() == 0)
    throw std::invalid_argument("reliability: the uncertainty set has no continuous input (a discrete one is held at "
                                "its nominal value)");
  const auto start = Clock::now();
  ClimbReliability out;
  out.counting = options.counting;
  out.check_step = options.check_step;
  const auto& ps = space.parameters();
  const int n = ss.dimension();

  // One evaluation: the run at u and the gradient of g's term through the
  // run's events, chained to u.
  std::vector<std::vector<double>> gradients_x;  // dg/d applied value of each evaluation, per coordinate
  auto limit_state = [&](std::span<const double> u) -> LimitStateValue {
    LimitStateValue v;
    const std::vector<double> applied = ss.Applied(u);
    const Scenario at = ss.ScenarioAt(applied);
    std::vector<SensitivityParameter> keys;
    for (int i = 0; i < n; ++i) {
      const std::size_t p = ss.parameter(i);
      SensitivityParameter k;
      k.key = ps[p].name;
      k.value = applied[p];
      k.scale = std::max({std::fabs(applied[p]), std::fabs(ss.AppliedPerStandard(i, 0.0)), 1e-9});
      k.lower = LowerLimitOf(ps[p].target);
      k.set = [&ss, applied, p](Scenario& s, double value) {
        std::vector<double> moved = applied;
        moved[p] = value;
        s = ss.ScenarioAt(moved);
      };
      keys.push_back(std::move(k));
    }
    ClimbPoint pt;
    SensitivityResult sens;
    try {
      sens = ComputeSensitivities(at, keys, options.sensitivity);
      pt = PointOf(u, options.counting, sens.run);
    } catch (const std::invalid_argument& e) {
      pt.u.assign(u.begin(), u.end());
      pt.valid = false;
      pt.outcome = kInvalidSample;
      pt.message = e.what();
    }
    ++out.simulations;
    out.rhs_evaluations += sens.rhs_evaluations;
    pt.warnings = sens.warnings;
    std::vector<double> gx(static_cast<std::size_t>(n), 0.0);
    if (pt.valid) {
      const auto it = std::find_if(sens.margins.begin(), sens.margins.end(),
                                   [&](const OutputSensitivity& o) { return o.name == pt.term; });
      if (it == sens.margins.end() || !it->known) {
        v.message = fmt::format("{} has no gradient at this point ({})", pt.term,
                                it == sens.margins.end() ? "not an output" : it->note);
      } else {
        v.ok = true;
        v.g = pt.g;
        v.gradient.resize(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
          gx[static_cast<std::size_t>(i)] = it->gradient[static_cast<std::size_t>(i)];
          v.gradient[static_cast<std::size_t>(i)] = gx[static_cast<std::size_t>(i)] * ss.AppliedPerStandard(i, u[i]);
        }
      }
    } else {
      v.message = pt.outcome + ": " + pt.message;
    }
    out.points.push_back(std::move(pt));
    gradients_x.push_back(std::move(gx));
    return v;
  };
  SolveForm(options.form, n, limit_state, &out.form);

  const FormSummary& f = out.form;
  out.design_index = f.iterates.empty() ? 0 : static_cast<std::size_t>(f.iterates.back().evaluation);
  for (std::size_t k = 1; k < f.iterates.size(); ++k) {
    const auto& a = out.points[static_cast<std::size_t>(f.iterates[k - 1].evaluation)].event_sequence;
    const auto& b = out.points[static_cast<std::size_t>(f.iterates[k].evaluation)].event_sequence;
    if (a != b) ++out.sequence_changes;
  }
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    if (out.points[k].g_replaced) {
      out.notes.push_back(fmt::format("evaluation {}: {} without a bounded margin below its bound: g set to {:g} m "
                                      "(the failure surface is discontinuous there)",
                                      k, out.points[k].outcome, -kUnmeasuredViolation));
    }
  }
  if (out.sequence_changes > 0)
    out.notes.push_back(fmt::format("the event sequence changed {} time(s) between accepted iterates: each gradient "
                                    "holds within its own point's sequence",
                                    out.sequence_changes));

  // The inputs at the design point.
  const std::vector<double> u_star = f.design_point.empty() ? std::vector<double>(static_cast<std::size_t>(n), 0.0)
                                                            : f.design_point;
  const std::vector<double> zero(static_cast<std::size_t>(n), 0.0);
  const std::vector<double> applied_star = ss.Applied(u_star), applied_median = ss.Applied(zero);
  std::vector<int> coordinate_of(ps.size(), -1);
  for (int i = 0; i < n; ++i) coordinate_of[ss.parameter(i)] = i;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    ReliabilityInput in;
    in.name = ps[p].name;
    in.unit = ps[p].target == Target::kImpactLaw ? "index" : SiUnit(DimensionOf(ps[p].target));
    if (ps[p].target == Target::kTriggerNoise) in.unit = "threshold unit";
    if (in.unit.empty()) in.unit = "1";
    in.nominal = ps[p].nominal;
    in.median = applied_median[p];
    in.design_value = applied_star[p];
    const int i = coordinate_of[p];
    in.held = i < 0;
    if (!in.held) {
      const auto ui = static_cast<std::size_t>(i);
      in.u = u_star[ui];
      in.alpha = f.alpha.size() == u_star.size() ? f.alpha[ui] : 0.0;
      in.importance = in.alpha * in.alpha;
      if (out.design_index < gradients_x.size()) in.dg_dx = gradients_x[out.design_index][ui];
    }
    out.inputs.push_back(std::move(in));
  }

  // Both sides of the design point along alpha.
  double gn = 0.0;
  for (double a : f.alpha) gn += a * a;
  if (gn > 0.0 && !out.points.empty()) {
    const double grad_norm = f.iterates.back().gradient_norm;
    std::vector<double> safe = u_star, fail = u_star;
    for (std::size_t i = 0; i < safe.size(); ++i) {
      safe[i] -= options.check_step * f.alpha[i];
      fail[i] += options.check_step * f.alpha[i];
    }
    out.safe_side = SimulatePoint(ss, safe, options.counting);
    out.failure_side = SimulatePoint(ss, fail, options.counting);
    out.simulations += 2;
    const ClimbPoint& d = out.points[out.design_index];
    out.design_point_on_sequence_border =
        out.safe_side->event_sequence != d.event_sequence || out.failure_side->event_sequence != d.event_sequence;
    out.predicted_jump_m = 2.0 * options.check_step * grad_norm;
    out.jump_m = out.safe_side->g - out.failure_side->g;
    out.continuous_at_design_point = out.safe_side->valid && out.failure_side->valid &&
                                     std::fabs(out.jump_m) <= options.jump_factor * out.predicted_jump_m + 1e-6;
    if (out.design_point_on_sequence_border)
      out.notes.push_back(fmt::format("the design point lies on a border of event sequences ({} events on the safe "
                                      "side, {} at u*, {} on the failure side): its gradient is of one side only",
                                      out.safe_side->event_sequence.size(), d.event_sequence.size(),
                                      out.failure_side->event_sequence.size()));
    if (!out.continuous_at_design_point)
      out.notes.push_back(fmt::format("g is not continuous at the design point: it jumps by {:.3g} m across "
                                      "+-{:g} of alpha where the gradient predicts {:.3g} m ({} -> {})",
                                      out.jump_m, options.check_step, out.predicted_jump_m, out.safe_side->outcome,
                                      out.failure_side->outcome));
  }
  // The second failure mode, behind the first design point.
  out.series_failure_probability = f.failure_probability;
  const bool has_direction = gn > 0.0;
  if (options.second_mode && has_direction && !out.points.empty() && out.points.front().valid && f.g_start > 0.0) {
    // From -alpha; a start without a limit state (a failed run whose margin
    // has no gradient) is moved halfway back to the origin, up to four times.
    FormSummary second;
    std::size_t offset = 0;
    for (double distance = 1.0; distance >= 0.125; distance *= 0.5) {
      offset = out.points.size();
      std::vector<double> behind(f.alpha.size());
      for (std::size_t i = 0; i < behind.size(); ++i) behind[i] = -distance * f.alpha[i];
      SolveForm(options.form, behind, limit_state, &second);
      if (second.termination != FormTermination::kEvaluationFailed) break;
    }
    out.second_design_index = offset + (second.iterates.empty() ? 0 : static_cast<std::size_t>(second.iterates.back().evaluation));
    for (std::size_t i = 0; i < second.alpha.size(); ++i) out.mode_correlation += second.alpha[i] * f.alpha[i];
    out.second_mode_distinct = second.converged() && out.mode_correlation < 0.99;
    double p = 0.0;
    bool any = false;
    if (f.converged()) p += f.failure_probability, any = true;
    if (out.second_mode_distinct) p += second.failure_probability, any = true;
    out.series_failure_probability = any ? std::min(1.0, p) : f.failure_probability;
    out.second_mode = std::move(second);
  }
  out.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

namespace {

nlohmann::json PointJson(const ClimbPoint& p) {
  return {{"u", p.u},
          {"valid", p.valid},
          {"message", p.message},
          {"outcome", p.outcome},
          {"counted", p.counted},
          {"g", NumberToJson(p.g)},
          {"term", p.term},
          {"g_replaced", p.g_replaced},
          {"event_sequence", p.event_sequence},
          {"warnings", p.warnings}};
}

std::vector<std::size_t> ByImportance(const std::vector<ReliabilityInput>& inputs) {
  std::vector<std::size_t> order(inputs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return inputs[a].importance > inputs[b].importance; });
  return order;
}

}  // namespace

nlohmann::json ClimbReliabilityToJson(const ClimbReliability& r) {
  const FormSummary& f = r.form;
  nlohmann::json inputs = nlohmann::json::array();
  for (std::size_t k : ByImportance(r.inputs)) {
    const ReliabilityInput& in = r.inputs[k];
    inputs.push_back({{"name", in.name},   {"unit", in.unit}, {"held", in.held},
                      {"nominal", in.nominal}, {"median", in.median}, {"design_value", in.design_value},
                      {"u", in.u},         {"alpha", in.alpha}, {"importance", in.importance}, {"dg_dx", in.dg_dx}});
  }
  nlohmann::json iterates = nlohmann::json::array();
  for (const FormIterate& it : f.iterates)
    iterates.push_back({{"u", it.u}, {"g", it.g}, {"gradient_norm", it.gradient_norm}, {"step", it.step}});
  nlohmann::json j = {{"kind", "reliability"},
                      {"method", "FORM (iHL-RF, exact trajectory sensitivities)"},
                      {"termination", ToString(f.termination)},
                      {"converged", f.converged()},
                      {"message", f.message},
                      {"beta", NumberToJson(f.beta)},
                      {"failure_probability", NumberToJson(f.failure_probability)},
                      {"counting", ClimbCountingToJson(r.counting)},
                      {"iterations", f.iterates.empty() ? 0 : f.iterates.size() - 1},
                      {"evaluations", f.evaluations},
                      {"simulations", r.simulations},
                      {"rhs_evaluations", r.rhs_evaluations},
                      {"wall_time_s", r.wall_time_s},
                      {"inputs", inputs},
                      {"start", r.points.empty() ? nlohmann::json(nullptr) : PointJson(r.points.front())},
                      {"design_point", r.points.empty() ? nlohmann::json(nullptr) : PointJson(r.points[r.design_index])},
                      {"safe_side", r.safe_side ? PointJson(*r.safe_side) : nlohmann::json(nullptr)},
                      {"failure_side", r.failure_side ? PointJson(*r.failure_side) : nlohmann::json(nullptr)},
                      {"sequence_changes", r.sequence_changes},
                      {"design_point_on_sequence_border", r.design_point_on_sequence_border},
                      {"continuous_at_design_point", r.continuous_at_design_point},
                      {"jump", r.jump_m},
                      {"predicted_jump", r.predicted_jump_m},
                      {"check_step", r.check_step},
                      {"iterates", iterates},
                      {"notes", r.notes},
                      {"series_failure_probability", NumberToJson(r.series_failure_probability)}};
  if (r.second_mode) {
    const FormSummary& m = *r.second_mode;
    j["second_mode"] = {{"termination", ToString(m.termination)},
                        {"message", m.message},
                        {"beta", NumberToJson(m.beta)},
                        {"failure_probability", NumberToJson(m.failure_probability)},
                        {"distinct", r.second_mode_distinct},
                        {"correlation", r.mode_correlation},
                        {"alpha", m.alpha},
                        {"iterations", m.iterates.empty() ? 0 : m.iterates.size() - 1},
                        {"evaluations", m.evaluations},
                        {"design_point", r.second_design_index < r.points.size() ? PointJson(r.points[r.second_design_index])
                                                                                 : nlohmann::json(nullptr)}};
  } else {
    j["second_mode"] = nullptr;
  }
  return j;
}

MonteCarloFailure EstimateFailureByMonteCarlo(const Scenario& nominal, const SampleSpace& space,
                                              const ClimbCounting& counting, long samples, std::uint64_t seed,
                                              int threads) {
  EvaluationOptions eo;
  eo.seed = seed;
  eo.first = 0;
  eo.end = samples;
  eo.threads = threads;
  const Evaluation ev = EvaluateSamples(space, nominal, eo);
  MonteCarloFailure mc;
  mc.samples = static_cast<long>(ev.records.size());
  for (const SampleRecord& rec : ev.records)
    if (!(rec.valid && counting.Counts(rec.climbed, rec.margins))) ++mc.failures;
  mc.probability = mc.samples > 0 ? static_cast<double>(mc.failures) / static_cast<double>(mc.samples) : 0.0;
  mc.wilson95 = WilsonInterval(mc.failures, mc.samples);
  mc.wall_time_s = ev.wall_time_s;
  mc.seed = seed;
  mc.threads = threads;
  return mc;
}

nlohmann::json MonteCarloFailureToJson(const MonteCarloFailure& mc) {
  return {{"samples", mc.samples},
          {"failures", mc.failures},
          {"probability", mc.probability},
          {"wilson95", {mc.wilson95.first, mc.wilson95.second}},
          {"seed", mc.seed},
          {"threads", mc.threads},
          {"wall_time_s", mc.wall_time_s}};
}

std::string ClimbReliabilityText(const ClimbReliability& r, UnitSystem units, const std::optional<MonteCarloFailure>& mc) {
  const FormSummary& f = r.form;
  std::ostringstream out;
  out << fmt::format("FORM (first-order reliability), failure = not counted by the rule: {}\n",
                     r.counting.Describe(units));
  out << fmt::format("  beta {:+.4f}   P_f(FORM) = Phi(-beta) = {:.4g}   ({}{}{})\n", f.beta, f.failure_probability,
                     ToString(f.termination), f.message.empty() ? "" : ": ", f.message);
  if (r.second_mode) {
    const FormSummary& m = *r.second_mode;
    out << fmt::format("  second mode (searched from -alpha): beta {:+.4f}, P_f {:.4g} ({}{}{}), alpha1 . alpha2 = {:+.3f}: {}\n",
                       m.beta, m.failure_probability, ToString(m.termination), m.message.empty() ? "" : ": ", m.message,
                       r.mode_correlation, r.second_mode_distinct ? "a distinct design point" : "not counted (not converged or the same point)");
    out << fmt::format("  P_f(FORM, series of the converged modes, P1 + P2) = {:.4g}\n", r.series_failure_probability);
  }
  if (mc) {
    out << fmt::format("  Monte Carlo, same rule: {} of {} failed = {:.4f} (95 % {:.4f} .. {:.4f}) in {:.2f} s\n",
                       mc->failures, mc->samples, mc->probability, mc->wilson95.first, mc->wilson95.second,
                       mc->wall_time_s);
  }
  out << fmt::format("  {} iterations, {} limit-state evaluations, {} simulations ({} right-hand sides in the "
                     "sensitivity replays), {:.3f} s\n",
                     f.iterates.empty() ? 0 : f.iterates.size() - 1, r.points.size(), r.simulations, r.rhs_evaluations,
                     r.wall_time_s);
  if (!r.points.empty()) {
    out << "  start (u = 0, every input at its median): " << Describe(r.points.front(), units) << "\n";
    out << "  design point u*: " << Describe(r.points[r.design_index], units) << "\n";
  }
  out << "  The design point by importance (alpha^2; alpha > 0: raising the input leads to failure):\n";
  out << fmt::format("    {:<28} {:>10} {:>8} {:>14} {:>14} {:>14}  {}\n", "input", "alpha^2", "alpha", "median",
                     "at u*", "u*", "unit");
  for (std::size_t k : ByImportance(r.inputs)) {
    const ReliabilityInput& in = r.inputs[k];
    if (in.held) {
      out << fmt::format("    {:<28} {:>10} {:>8} {:>14.6g} {:>14} {:>14}  {} (discrete: held at its nominal)\n",
                         in.name, "-", "-", in.nominal, "-", "-", in.unit);
      continue;
    }
    out << fmt::format("    {:<28} {:>10.4f} {:>+8.3f} {:>14.6g} {:>14.6g} {:>+14.3f}  {}\n", in.name, in.importance,
                       in.alpha, in.median, in.design_value, in.u, in.unit);
  }
  if (r.safe_side && r.failure_side) {
    out << fmt::format("  Check across u* (+-{:g} along alpha): safe side {}; failure side {}\n", r.check_step,
                       Describe(*r.safe_side, units), Describe(*r.failure_side, units));
    out << fmt::format("    g jumps by {} where the gradient predicts {}: {}; event sequence {}\n",
                       ShowLength(r.jump_m, units, true), ShowLength(r.predicted_jump_m, units),
                       r.continuous_at_design_point ? "continuous" : "NOT continuous (FORM's linearisation does not hold)",
                       r.design_point_on_sequence_border ? "CHANGES across u* (the gradient is one side's)" : "the same on both sides");
  }
  for (const std::string& n : r.notes) out << "  note: " << n << "\n";
  return out.str();
}

}  // namespace stepsynth::robust
