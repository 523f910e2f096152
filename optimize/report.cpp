// Summary::BriefReport and FullReport.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "optimize/solver.hpp"

namespace stepsynth::optimize {

std::string Summary::BriefReport() const {
  std::string r = fmt::format("{}: ", ToString(status));
  if (status == Status::kInvalidOptions) return r + message;
  if (x.empty()) {
    r += "no point evaluated";
  } else {
    r += fmt::format("objective {:.10g} at {} point", objective, feasible ? "a feasible" : "an infeasible");
    if (!worst_constraint_name.empty()) {
      double g = 0.0;
      for (std::size_t i = 0; i < constraint_names.size() && i < constraints.size(); ++i)
        if (constraint_names[i] == worst_constraint_name) g = constraints[i];
      r += fmt::format(" (worst constraint {} = {:.4g})", worst_constraint_name, g);
    }
  }
  r += fmt::format("; {} evaluations, {} start{}, {:.3f} s wall. {}", evaluations, starts_completed,
                   starts_completed == 1 ? "" : "s", wall_time_s, message);
  return r;
}

std::string Summary::FullReport() const {
  std::string r = "stepsynth optimisation report\n";
  r += fmt::format("  status        {}\n", ToString(status));
  r += fmt::format("  message       {}\n", message);
  r += fmt::format("  back-end      {}\n", backend.empty() ? "(none)" : backend);
  r += fmt::format("  objective     {:.12g}\n", objective);
  r += fmt::format("  feasible      {}\n", feasible ? "yes" : "no");
  r += fmt::format("  evaluations   {} (history of {})\n", evaluations, history.size());
  r += fmt::format("  starts        {}\n", starts_completed);
  r += fmt::format("  wall time     {:.3f} s\n", wall_time_s);
  if (!x.empty()) {
    r += "\n  variables\n";
    std::size_t width = 4;
    for (const auto& n : variable_names) width = std::max(width, n.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const std::string name = j < variable_names.size() ? variable_names[j] : fmt::format("x{}", j);
      std::string line = fmt::format("    {:<{}}  {:>14.8g}", name, width, x[j]);
      if (j < variables.size()) {
        const Variable& v = variables[j];
        line += fmt::format(" {:<6} [{:.6g}, {:.6g}]", v.unit, v.lower, v.upper);
        const double scale = v.scale > 0.0 ? v.scale : v.upper - v.lower;
        const double tol = 1e-6 * scale;
        if (std::abs(x[j] - v.lower) <= tol) line += "  at lower bound";
        else if (std::abs(x[j] - v.upper) <= tol) line += "  at upper bound";
      }
      r += line + "\n";
    }
  }
  if (!constraint_names.empty() && !constraints.empty()) {
    r += "\n  constraints (g >= 0; slack = g)\n";
    std::size_t width = 4;
    for (const auto& n : constraint_names) width = std::max(width, n.size());
    for (std::size_t i = 0; i < constraint_names.size() && i < constraints.size(); ++i) {
      const double g = constraints[i];
      std::string flag = g < 0.0 ? (feasible ? "  violated within tolerance" : "  VIOLATED") : "";
      if (constraint_names[i] == worst_constraint_name) flag += "  (worst)";
      r += fmt::format("    {:<{}}  {:>14.6g}{}\n", constraint_names[i], width, g, flag);
    }
  }
  return r;
}

}  // namespace stepsynth::optimize
