#include "optimize/local_polish.hpp"

#include <fmt/format.h>

#include "optimize/nlopt_call.hpp"

namespace stepsynth::optimize {

PolishOutcome Polish(Evaluator& ev, StartContext& ctx, const std::vector<double>& x0, const PolishOptions& o) {
  PolishOutcome out;
  const StartContext before = ctx;
  ctx.best = nullptr;
  NloptCall call;
  call.algorithm = o.algorithm == "LN_BOBYQA" ? "LN_BOBYQA" : "LN_COBYLA";
  call.penalty = ev.m() > 0 && o.algorithm == "LN_BOBYQA";
  // A failed simulation is a fixed large value here (the back-end's is
  // relative to the worst point seen).
  call.failed_value = 1e30;
  call.initial_step_share = o.initial_step;
  call.xtol_rel = o.xtol_rel;
  const NloptCallResult run = RunNlopt(ev, ctx, call, x0);
  const std::string& why = !run.callback_error.empty() ? run.callback_error : run.setup_error;
  out.message = fmt::format("{}: {}{}", o.algorithm, NloptResultName(run.code), why.empty() ? "" : " (" + why + ")");
  out.best = ctx.best;
  if (before.best && (!ctx.best || Better(*before.best, *ctx.best))) ctx.best = before.best;
  return out;
}

}  // namespace stepsynth::optimize
