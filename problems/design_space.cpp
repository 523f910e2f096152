#include "problems/design_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stepsynth::problems {

const std::vector<ParameterInfo>& KnownParameters() {
  static const std::vector<ParameterInfo> kParams = {
      {"slider.mass", Dimension::kMass, "slider mass m"},
      {"slider.stiffness", Dimension::kStiffness, "spring stiffness k"},
      {"slider.damping", Dimension::kDamping, "damper b"},
      {"slider.rest", Dimension::kLength, "rest position b_x0 ahead of the rear axle"},
      {"slider.height", Dimension::kLength, "slider height b_y above the axles"},
      {"profile.start_speed", Dimension::kSpeed, "speed at t = 0"},
      {"profile.accel", Dimension::kAcceleration, "first level: acceleration (>= 0)"},
      {"profile.accel_time", Dimension::kTime, "duration of the acceleration"},
      {"profile.brake", Dimension::kAcceleration, "second level: braking deceleration, a magnitude (>= 0)"},
      {"profile.brake_time", Dimension::kTime, "duration of the braking"},
      {"profile.reaccel", Dimension::kAcceleration, "third level: acceleration after braking (signed)"},
      {"profile.reaccel_time", Dimension::kTime, "duration of the third level, then coast"},
      {"step.gap", Dimension::kLength, "front wheel to riser at t = 0"},
  };
  return kParams;
}

const ParameterInfo* FindParameter(const std::string& key) {
  for (const ParameterInfo& p : KnownParameters())
    if (key == p.key) return &p;
  return nullptr;
}

AccelerationProfile FourLevelProfile::ToProfile() const {
  constexpr double kRamp = 1e-3;
  std::vector<AccelerationProfile::Knot> k;
  double t = 0.0;
  k.push_back({t, accel});
  t += std::max(accel_time, kRamp);
  k.push_back({t, accel});
  k.push_back({t + kRamp, -brake});
  t += std::max(brake_time, 2 * kRamp);
  k.push_back({t, -brake});
  k.push_back({t + kRamp, reaccel});
  t += std::max(reaccel_time, 2 * kRamp);
  k.push_back({t, reaccel});
  k.push_back({t + kRamp, 0.0});
  return AccelerationProfile(std::move(k));
}

double FourLevelProfile::PeakAbs() const {
  double peak = std::abs(accel);
  if (brake_time > 0) peak = std::max(peak, std::abs(brake));
  if (reaccel_time > 0) peak = std::max(peak, std::abs(reaccel));
  return peak;
}

double FourLevelProfile::IntegralOfSquare() const {
  return accel * accel * accel_time + brake * brake * brake_time + reaccel * reaccel * reaccel_time;
}

DesignSpace::DesignSpace(Scenario base, std::vector<DesignParameter> parameters, RailRule rail)
    : base_(std::move(base)), all_(std::move(parameters)), rail_(rail) {
  for (const DesignParameter& p : all_) {
    if (!FindParameter(p.key)) throw std::invalid_argument("unknown design parameter \"" + p.key + "\"");
    if (p.free()) free_.push_back(p);
  }
}

std::vector<double> DesignSpace::InitialPoint() const {
  std::vector<double> x;
  for (const DesignParameter& p : free_) x.push_back(std::clamp(p.initial, p.lower, p.upper));
  return x;
}

namespace {
double ValueOf(const std::vector<DesignParameter>& all, const std::vector<DesignParameter>& free,
               const std::vector<double>& x, const std::string& key, double fallback) {
  for (size_t i = 0; i < free.size(); ++i)
    if (free[i].key == key) return x.at(i);
  for (const DesignParameter& p : all)
    if (p.key == key) return p.initial;
  return fallback;
}
}  // namespace

FourLevelProfile DesignSpace::ProfileAt(const std::vector<double>& x) const {
  FourLevelProfile f;
  f.accel = ValueOf(all_, free_, x, "profile.accel", 0.0);
  f.accel_time = ValueOf(all_, free_, x, "profile.accel_time", 0.0);
  f.brake = ValueOf(all_, free_, x, "profile.brake", 0.0);
  f.brake_time = ValueOf(all_, free_, x, "profile.brake_time", 0.0);
  f.reaccel = ValueOf(all_, free_, x, "profile.reaccel", 0.0);
  f.reaccel_time = ValueOf(all_, free_, x, "profile.reaccel_time", 0.0);
  return f;
}

Scenario DesignSpace::Apply(const std::vector<double>& x) const {
  Scenario sc = base_;
  auto get = [&](const char* key, double fallback) { return ValueOf(all_, free_, x, key, fallback); };
  sc.slider.mass_kg = get("slider.mass", sc.slider.mass_kg);
  sc.slider.stiffness_npm = get("slider.stiffness", sc.slider.stiffness_npm);
  sc.slider.damping_nspm = get("slider.damping", sc.slider.damping_nspm);
  sc.slider.rest_m = get("slider.rest", sc.slider.rest_m);
  sc.slider.height_m = get("slider.height", sc.slider.height_m);
  sc.start_speed_mps = get("profile.start_speed", sc.start_speed_mps);
  sc.step.gap_m = get("step.gap", sc.step.gap_m);
  bool has_profile = false;
  for (const DesignParameter& p : all_) has_profile |= p.key.rfind("profile.", 0) == 0 && p.key != "profile.start_speed";
  if (has_profile) sc.profile = ProfileAt(x).ToProfile();
  if (rail_.length_m > 0.0) {
    sc.slider.rail_min_m = sc.slider.rest_m - 0.5 * rail_.length_m;
    sc.slider.rail_max_m = sc.slider.rest_m + 0.5 * rail_.length_m;
  }
  return sc;
}

}  // namespace stepsynth::problems
