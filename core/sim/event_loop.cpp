#include "core/sim/event_loop.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth {
namespace {

/// The sample times k / rate, taken from the dense output of each step.
class Sampler {
 public:
  explicit Sampler(double rate_hz) : rate_(rate_hz) {}
  template <class At>
  void Take(double t_from, double t_to, At&& at) {
    if (rate_ <= 0.0) return;
    while (next_ <= t_to + 1e-12) {
      if (next_ >= t_from - 1e-12) at(next_);
      next_ = (std::floor(next_ * rate_ + 0.5) + 1.0) / rate_;
    }
  }

 private:
  double rate_;
  double next_ = 0.0;
};

}  // namespace

RunBudget::RunBudget(const LoopLimits& limits)
    : limits_(limits), start_(std::chrono::steady_clock::now()) {}

std::string RunBudget::Spend(double t) {
  ++steps_;
  if (steps_ > limits_.max_steps) {
    return fmt::format("simulation.max_steps = {} integrator steps exhausted at t = {:.6g} s{}",
                       limits_.max_steps, t, Hint());
  }
  if (limits_.max_wall_time_s > 0.0 && steps_ % 64 == 0) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed > limits_.max_wall_time_s) {
      // Wall-clock time says nothing of stiffness: the budget itself is the advice.
      return fmt::format("simulation.max_wall_time = {} s of wall-clock time exhausted at t = {:.6g} s after {} "
                         "steps: try a larger simulation.max_wall_time (0: no limit)",
                         limits_.max_wall_time_s, t, steps_);
    }
  }
  return {};
}

std::string RunBudget::Hint() const {
  return limits_.stiff_hint
             ? ": the steps became tiny; try simulation.method = \"bdf\" (a stiff slider), a larger "
               "simulation.max_step or simulation.atol, or raise the budget"
             : ": try a larger simulation.dt, or raise the budget";
}

void CheckSampleBudget(const SimulationOptions& o) {
  if (o.sample_rate_hz <= 0.0) return;
  const double samples = o.duration_s * o.sample_rate_hz;
  if (!(samples <= static_cast<double>(o.max_samples))) {
    throw std::invalid_argument(fmt::format(
        "simulation.sample_rate = {} Hz times simulation.duration = {} s is {:.4g} samples, more "
        "than simulation.max_samples = {}: lower the sample rate or the duration",
        o.sample_rate_hz, o.duration_s, samples, o.max_samples));
  }
}

void RunEventLoop(HybridSystem& system, Integrator& integrator, const LoopLimits& limits,
                  double& t, std::vector<double>& y) {
  auto restart = [&]() {
    system.BeforeRestart(t, y.data());
    integrator.Restart(t, y.data(), system.Directions(), system.NextStop(t));
  };
  Sampler sampler(limits.sample_rate_hz);
  RunBudget budget(limits);
  std::vector<double> y_new(y.size()), y_sample(y.size());
  restart();
  while (!system.Done()) {
    double t_new = t;
    const StepStatus status = integrator.Step(&t_new, y_new.data());
    if (status == StepStatus::kFailed) {
      system.result().Fail(integrator.error());
      break;
    }
    if (const std::string why = budget.Spend(t_new); !why.empty()) {
      system.result().AddWarning(WarningKind::kBudgetExhausted, t_new, why);
      system.result().Fail(why);
      break;
    }
    sampler.Take(t, t_new, [&](double ts) {
      if (ts >= t_new) y_sample = y_new;
      else integrator.Interpolate(ts, y_sample.data());
      system.Sample(ts, y_sample.data());
    });
    t = t_new;
    y = y_new;
    system.AfterStep(t, y.data(), status);
    bool reset = false;
    if (status == StepStatus::kRoot) {
      reset = system.HandleRoots(t, y.data(), integrator.FiredGuards());
      // The Zeno guard counts the events the run logged (impacts, lift-offs,
      // switches), not the roots of the guards that only measure (peaks,
      // clearance minima), which a fast-varying profile has many of.
      const std::size_t events = system.result().events.size();
      const bool zeno = events > static_cast<std::size_t>(limits.max_events);
      if (zeno) {
        const std::string why = fmt::format("more than simulation.max_events = {} events ({} logged by t = {:.6g} s): "
                                            "chattering contact (Zeno) suspected",
                                            limits.max_events, events, t);
        system.result().AddWarning(WarningKind::kEventLimit, t, why);
        system.result().Fail(why);
      }
      if (reset) system.AfterReset(t, y.data());
      if (zeno) break;
    }
    if (system.Done()) break;
    if (status == StepStatus::kReachedStop) reset = system.HandleStop(t, y.data()) || reset;
    if (system.Done()) break;
    if (reset) restart();
  }
}

}  // namespace stepsynth
