#include "optimize/ipopt_application.hpp"

#include <fmt/format.h>

namespace stepsynth::optimize {

std::mutex& IpoptSolveLock() {
  static std::mutex lock;
  return lock;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeIpoptApplication(const IpoptSettings& s, std::string* error) {
  // Without a console journal nothing is printed (no banner either); the
  // options go in before Initialize, which reads print_level.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  auto opts = app->Options();
  bool ok = opts->SetIntegerValue("print_level", 0) &&
            opts->SetStringValue("hessian_approximation", "limited-memory") &&
            opts->SetNumericValue("tol", s.tol) && opts->SetNumericValue("constr_viol_tol", s.constr_viol_tol) &&
            opts->SetIntegerValue("max_iter", s.max_iter) &&
            // CPU time counts every thread's; the wall-time budget is the caller's.
            opts->SetNumericValue("max_cpu_time", 1e7);
  if (ok && s.bound_push > 0.0)
    ok = opts->SetNumericValue("bound_push", s.bound_push) && opts->SetNumericValue("bound_frac", s.bound_push);
  if (!ok) {
    if (error) *error = "ipopt: an option was rejected";
    return nullptr;
  }
  const Ipopt::ApplicationReturnStatus init = app->Initialize("");  // "": no ipopt.opt from the cwd
  if (init != Ipopt::Solve_Succeeded) {
    if (error) *error = fmt::format("ipopt: Initialize returned {}", IpoptStatusName(init));
    return nullptr;
  }
  return app;
}

const char* IpoptStatusName(int s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown ApplicationReturnStatus";
}

}  // namespace stepsynth::optimize
