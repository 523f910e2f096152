#include "problems/design_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/scenario/scenario_schema.hpp"

namespace stepsynth::problems {

namespace {

/// A parameter that is a scenario-file key: its member from the field table.
ParameterInfo ScenarioParameter(const char* key, const char* meaning) {
  const FieldSpec* f = FindField(key);
  if (f == nullptr || f->kind != FieldKind::kQuantity) {
    throw std::logic_error(std::string("design parameter without a scenario quantity: ") + key);
  }
  return {key, f->dimension, meaning, f->number, nullptr};
}

/// A level of the four-level profile: a scenario template key, its dimension from the field table.
ParameterInfo ProfileParameter(const char* key, const char* meaning, double FourLevelProfile::*level) {
  const FieldSpec* f = FindField(key);
  if (f == nullptr || f->kind != FieldKind::kTemplate) {
    throw std::logic_error(std::string("profile parameter without a template key: ") + key);
  }
  return {key, f->dimension, meaning, nullptr, level};
}

}  // namespace

const std::vector<ParameterInfo>& KnownParameters() {
  static const std::vector<ParameterInfo> kParams = {
      ScenarioParameter("slider.mass", "slider mass m"),
      ScenarioParameter("slider.stiffness", "spring stiffness k"),
      ScenarioParameter("slider.damping", "damper b"),
      ScenarioParameter("slider.rest", "rest position b_x0 ahead of the rear axle"),
      ScenarioParameter("slider.height", "slider height b_y above the axles"),
      ScenarioParameter("slider.inclination", "rail inclination phi to the body's x axis, + rising toward the front"),
      ScenarioParameter("profile.start_speed", "speed at t = 0"),
      ProfileParameter("profile.accel", "first level: acceleration (>= 0)", &FourLevelProfile::accel),
      ProfileParameter("profile.accel_time", "duration of the acceleration", &FourLevelProfile::accel_time),
      ProfileParameter("profile.brake", "second level: braking deceleration, a magnitude (>= 0)", &FourLevelProfile::brake),
      ProfileParameter("profile.brake_time", "duration of the braking", &FourLevelProfile::brake_time),
      ProfileParameter("profile.after", "third level: acceleration after braking (signed)", &FourLevelProfile::after),
      ProfileParameter("profile.after_time", "duration of the third level, then coast", &FourLevelProfile::after_time),
      ScenarioParameter("step.gap", "front wheel to riser at t = 0"),
      ScenarioParameter("step.height", "step height H (tallest-step maximises it)"),
  };
  return kParams;
}

const std::vector<std::string>& ProfileParameterKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (std::string_view name : ProfileTemplateKeys())
      if (name != "ramp_time") k.push_back("profile." + std::string(name));
    return k;
  }();
  return keys;
}

const char* RenamedParameter(const std::string& key) {
  if (key == "profile.reaccel") return "profile.after";
  if (key == "profile.reaccel_time") return "profile.after_time";
  return nullptr;
}

const ParameterInfo* FindParameter(const std::string& key) {
  for (const ParameterInfo& p : KnownParameters())
    if (key == p.key) return &p;
  return FindPhaseParameter(key);
}

AccelerationProfile FourLevelProfile::ToProfile() const {
  // Levels never shorter than their ramps, so that an optimiser may push a time to 0.
  constexpr double kRamp = 1e-3;
  const double t1 = std::max(accel_time, kRamp);
  const double t2 = t1 + std::max(brake_time, 2 * kRamp);
  const double t3 = t2 + std::max(after_time, 2 * kRamp);
  return AccelerationProfile::FromLevels({{accel, t1}, {-brake, t2}, {after, t3}}, 0.0, kRamp);
}

double FourLevelProfile::PeakAbs() const {
  double peak = std::abs(accel);
  if (brake_time > 0) peak = std::max(peak, std::abs(brake));
  if (after_time > 0) peak = std::max(peak, std::abs(after));
  return peak;
}

double FourLevelProfile::IntegralOfSquare() const {
  return accel * accel * accel_time + brake * brake * brake_time + after * after * after_time;
}

DesignSpace::DesignSpace(Scenario base, std::vector<DesignParameter> parameters, RailRule rail)
    : base_(std::move(base)), all_(std::move(parameters)), rail_(rail) {
  for (const DesignParameter& p : all_) {
    const ParameterInfo* info = FindParameter(p.key);
    if (!info) throw std::invalid_argument("unknown design parameter \"" + p.key + "\"");
    Slot slot;
    slot.info = info;
    slot.fixed = p.initial;
    if (info->phase != PhaseMember::kNone) {
      if (!base_.profile.knots().empty() || base_.drive_phases.empty())
        throw std::invalid_argument(p.key + ": the base scenario has no phased profile (profile.phases)");
      slot.phase_index = ResolvePhase(base_.drive_phases, p.key, info->phase);
      has_phases_ = true;
    }
    if (p.free()) {
      slot.x_index = static_cast<int>(free_.size());
      free_.push_back(p);
    }
    has_profile_ = has_profile_ || info->level != nullptr;
    slots_.push_back(slot);
  }
}

std::vector<double> DesignSpace::InitialPoint() const {
  std::vector<double> x;
  for (const DesignParameter& p : free_) x.push_back(std::clamp(p.initial, p.lower, p.upper));
  return x;
}

FourLevelProfile DesignSpace::ProfileAt(const std::vector<double>& x) const {
  FourLevelProfile f;
  for (const Slot& s : slots_) {
    if (s.info->level != nullptr) f.*(s.info->level) = s.At(x);
  }
  return f;
}

Scenario DesignSpace::Apply(const std::vector<double>& x) const {
  Scenario sc = base_;
  for (const Slot& s : slots_) {
    if (s.info->field != nullptr) *s.info->field(sc) = s.At(x);
    if (s.phase_index >= 0) SetPhaseValue(sc.drive_phases, s.phase_index, s.info->phase, s.At(x));
  }
  if (has_profile_) sc.profile = ProfileAt(x).ToProfile();
  if (rail_.length_m > 0.0) {
    sc.slider.rail_min_m = sc.slider.rest_m - 0.5 * rail_.length_m;
    sc.slider.rail_max_m = sc.slider.rest_m + 0.5 * rail_.length_m;
  }
  return sc;
}

}  // namespace stepsynth::problems
