// The design parameters an optimiser may move, by name, and how a point x maps
// onto a Scenario (a pure function: base scenario + x -> scenario).
#pragma once

#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "io/units.hpp"
#include "problems/phase_parameters.hpp"

namespace stepsynth::problems {

struct FourLevelProfile;

/// A design parameter the problems know: a scenario-file key of the field
/// table (core/scenario/scenario_schema.hpp; its member resolved once, here) or a level
/// of the four-level drive profile: accelerate `profile.accel` for
/// `profile.accel_time`, brake `profile.brake` (a magnitude, as in scenario
/// files) for `profile.brake_time`, accelerate `profile.after` (signed) for
/// `profile.after_time`, then coast; 1 ms ramps between levels, as in the thesis
/// (the scenario template's keys but ramp_time: ProfileTemplateKeys, their
/// dimensions from the field table); or a member of a drive phase
/// (problems/phase_parameters.hpp).
struct ParameterInfo {
  const char* key;        ///< "slider.height"
  Dimension dimension;
  const char* meaning;
  double* (*field)(Scenario&) = nullptr;          ///< a scenario member, or
  double FourLevelProfile::*level = nullptr;      ///< a profile level, or
  PhaseMember phase = PhaseMember::kNone;          ///< a member of the phase the key names
};
const std::vector<ParameterInfo>& KnownParameters();
/// The known parameter `key`, or a phase parameter ("phases.<name>.<suffix>"), or null.
const ParameterInfo* FindParameter(const std::string& key);
/// The four-level profile's keys ("profile.accel", ..., "profile.after_time"):
/// the scenario template's keys but ramp_time.
const std::vector<std::string>& ProfileParameterKeys();
/// The key that replaced a former spelling of a design parameter
/// ("profile.reaccel" -> "profile.after"), or null.
const char* RenamedParameter(const std::string& key);

/// One design parameter in a problem: free within [lower, upper] from
/// `initial`, or fixed at `initial` (lower = upper = initial).
struct DesignParameter {
  std::string key;
  double lower = 0.0, upper = 0.0, initial = 0.0;  ///< SI
  bool free() const { return upper > lower; }
};

/// The four-level drive profile (see ParameterInfo).
struct FourLevelProfile {
  double accel = 0.0, accel_time = 0.0, brake = 0.0, brake_time = 0.0, after = 0.0, after_time = 0.0;
  AccelerationProfile ToProfile() const;
  double PeakAbs() const;
  double IntegralOfSquare() const;  ///< integral of a^2 dt, m^2/s^3
};

/// How the rail follows the slider: end stops at rest -/+ half the rail
/// length (the rail length is a requirement of the problem, not a variable).
struct RailRule {
  double length_m = 0.0;  ///< 0: keep the base scenario's rail
};

class DesignSpace {
  /// Where one parameter's value goes, resolved from its key at construction.
  struct Slot {
    const ParameterInfo* info = nullptr;
    int x_index = -1;      ///< index into x if free, else -1
    int phase_index = -1;  ///< a phase parameter: the phase in base().drive_phases
    double fixed = 0.0;    ///< the value if fixed
    double At(const std::vector<double>& x) const { return x_index >= 0 ? x.at(x_index) : fixed; }
  };

 public:
  DesignSpace(Scenario base, std::vector<DesignParameter> parameters, RailRule rail);
  /// The free parameters, in the order of x.
  const std::vector<DesignParameter>& free() const { return free_; }
  const std::vector<DesignParameter>& all() const { return all_; }
  const Scenario& base() const { return base_; }
  /// The scenario at x (free parameters in order). Does not validate. No key
  /// lookup: every parameter writes through its resolved member.
  Scenario Apply(const std::vector<double>& x) const;
  /// The profile parameters at x.
  FourLevelProfile ProfileAt(const std::vector<double>& x) const;
  std::vector<double> InitialPoint() const;
  /// True if any parameter moves a drive phase (the objectives then read the phases).
  bool has_phases() const { return has_phases_; }

 private:
  Scenario base_;
  std::vector<DesignParameter> all_, free_;
  RailRule rail_;
  std::vector<Slot> slots_;
  bool has_profile_ = false;  ///< any profile level given: the profile is the four-level template
  bool has_phases_ = false;   ///< any phase parameter given
};

}  // namespace stepsynth::problems
