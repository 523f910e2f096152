#include "core/sim/integrator_factory.hpp"

#include "core/sim/cvode_integrator.hpp"
#include "core/sim/euler_integrator.hpp"
#include "core/sim/rk54_integrator.hpp"

namespace stepsynth {

std::unique_ptr<Integrator> MakeIntegrator(const SimulationOptions& o, int state_size, int guard_count,
                                           OdeSystem* system) {
  switch (o.integrator) {
    case IntegratorKind::kCvode: {
      CvodeOptions opt;
      opt.method = o.method;
      opt.rtol = o.rtol;
      opt.atol = o.atol;
      opt.max_step = o.max_step_s;
      return std::make_unique<CvodeIntegrator>(state_size, guard_count, system, opt);
    }
    case IntegratorKind::kDopri5:
    case IntegratorKind::kTsit5: {
      const Rk54Pair pair = o.integrator == IntegratorKind::kTsit5 ? Rk54Pair::kTsitouras : Rk54Pair::kDormandPrince;
      return std::make_unique<Rk54Integrator>(state_size, guard_count, system,
                                              Rk54Options{o.rtol, o.atol, o.max_step_s, pair});
    }
    case IntegratorKind::kEuler: break;
  }
  return std::make_unique<EulerIntegrator>(state_size, guard_count, system, o.dt_s);
}

}  // namespace stepsynth
