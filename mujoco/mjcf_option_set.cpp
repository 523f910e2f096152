#include "mujoco/mjcf_option_set.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace stepsynth::mujoco {

namespace {

struct NamedOption {
  const char* name;
  const char* unit;
  double MjcfOptions::*real;    ///< the field, when it is a real number
  int MjcfOptions::*integer;    ///< the field, when it is a count
};

// The one table of settable options: adding one is one row.
constexpr NamedOption kOptions[] = {
    {"tyre_stiffness", "N/m", &MjcfOptions::tyre_stiffness_npm, nullptr},
    {"tyre_damping_ratio", "1", &MjcfOptions::tyre_damping_ratio, nullptr},
    {"contact_impedance", "1", &MjcfOptions::contact_impedance, nullptr},
    {"timestep", "s", &MjcfOptions::timestep_s, nullptr},
    {"noslip_iterations", "count", nullptr, &MjcfOptions::noslip_iterations},
    {"impratio", "1", &MjcfOptions::impratio, nullptr},
    {"drive_time_constant", "s", &MjcfOptions::drive_time_constant_s, nullptr},
    {"drive_feedforward", "1", &MjcfOptions::drive_feedforward, nullptr},
    {"wheel_mass_fraction", "1", &MjcfOptions::wheel_mass_fraction, nullptr},
};

std::string KnownNames() {
  std::string out;
  for (const NamedOption& o : kOptions) out += (out.empty() ? "" : ", ") + std::string(o.name);
  return out;
}

}  // namespace

std::vector<std::string> MjcfOptionNames() {
  std::vector<std::string> out;
  for (const NamedOption& o : kOptions) out.push_back(fmt::format("{} ({})", o.name, o.unit));
  return out;
}

void SetMjcfOption(MjcfOptions& options, std::string_view name, double value) {
  for (const NamedOption& o : kOptions) {
    if (name != o.name) continue;
    MjcfOptions trial = options;
    if (o.real) {
      trial.*o.real = value;
    } else {
      if (!(std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e9))
        throw std::invalid_argument(fmt::format("mujoco option {} = {}: must be a whole number", name, value));
      trial.*o.integer = static_cast<int>(value);
    }
    std::string error;
    if (!trial.IsValid(&error)) throw std::invalid_argument("mujoco option " + error);
    options = trial;
    return;
  }
  throw std::invalid_argument(fmt::format("unknown mujoco option '{}' (known: {})", name, KnownNames()));
}

void SetMjcfOption(MjcfOptions& options, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw std::invalid_argument(fmt::format("mujoco option '{}': expected NAME=VALUE (known names: {})", assignment, KnownNames()));
  const std::string name(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
    throw std::invalid_argument(fmt::format("mujoco option {} = '{}': not a finite plain number", name, text));
  SetMjcfOption(options, name, value);
}

nlohmann::json MjcfOptionsToJson(const MjcfOptions& options) {
  nlohmann::json out = nlohmann::json::object();
  for (const NamedOption& o : kOptions) {
    if (o.real)
      out[o.name] = options.*o.real;
    else
      out[o.name] = options.*o.integer;
  }
  return out;
}

}  // namespace stepsynth::mujoco
