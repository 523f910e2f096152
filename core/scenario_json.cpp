#include "core/scenario_json.hpp"

namespace stepsynth {

// Same tables and keys as the TOML file (core/scenario_toml.cpp), SI numbers.
// robot.inertia is null when unset (the default box applies); the value used
// is robot.inertia_used. The profile is always written as knots.
nlohmann::json ScenarioToJson(const Scenario& s) {
  using nlohmann::json;
  const Robot& r = s.robot;
  const Slider& sl = s.slider;
  const SimulationOptions& o = s.simulation;

  json knots = json::array();
  for (const AccelerationProfile::Knot& k : s.profile.knots()) {
    knots.push_back(json::array({k.time_s, k.accel_mps2}));
  }

  json j;
  j["name"] = s.name;
  j["robot"] = {
      {"mass", r.mass_kg},
      {"wheelbase", r.wheelbase_m},
      {"wheel_radius", r.wheel_radius_m},
      {"cog", json::array({r.cog_x_m, r.cog_y_m})},
      {"height", r.body_height_m},
      {"inertia", r.inertia_kgm2 ? json(*r.inertia_kgm2) : json(nullptr)},
      {"inertia_used", r.InertiaAboutCog()},
      {"drive", ToString(r.drive)},
      {"tire_friction", r.tire_friction},
  };
  j["slider"] = {
      {"mass", sl.mass_kg},
      {"stiffness", sl.stiffness_npm},
      {"damping", sl.damping_nspm},
      {"rail_friction", sl.rail_friction},
      {"rest", sl.rest_m},
      {"height", sl.height_m},
      {"rail", json::array({sl.rail_min_m, sl.rail_max_m})},
      {"inertia", sl.inertia_kgm2},
      {"locked", sl.locked},
      {"stop_restitution", sl.stop_restitution},
  };
  j["step"] = {
      {"height", s.step.height_m},
      {"gap", s.step.gap_m},
  };
  j["profile"] = {
      {"start_speed", s.start_speed_mps},
      {"knots", knots},
  };
  j["initial"] = {
      {"theta", s.initial.theta_rad},
      {"delta", s.initial.delta_m},
      {"theta_dot", s.initial.theta_dot_radps},
      {"delta_dot", s.initial.delta_dot_mps},
  };
  j["simulation"] = {
      {"model", ToString(o.model)},
      {"integrator", ToString(o.integrator)},
      {"method", ToString(o.method)},
      {"rtol", o.rtol},
      {"atol", o.atol},
      {"max_step", o.max_step_s},
      {"dt", o.dt_s},
      {"duration", o.duration_s},
      {"settle_time", o.settle_time_s},
      {"tip_limit", o.tip_limit_rad},
      {"nose_limit", o.nose_limit_rad},
      {"sample_rate", o.sample_rate_hz},
      {"impact", ToString(o.impact)},
      {"traction_torque", ToString(o.traction_torque)},
      {"friction_smoothing", o.friction_smoothing_mps},
      {"max_events", o.max_events},
      {"zeno_velocity", o.zeno_velocity_mps},
      {"rest_pitch", o.rest_pitch_rad},
      {"rest_pitch_rate", o.rest_pitch_rate_radps},
      {"rest_slider_speed", o.rest_slider_speed_mps},
      {"rest_slider_swing", o.rest_slider_swing_m},
  };
  const ThesisOptions& th = s.thesis;
  j["thesis"] = {
      {"tire_stiffness", th.tire_stiffness_npm},
      {"tire_damping", th.tire_damping_nspm},
      {"inertia", ToString(th.inertia)},
      {"inertia_rear", th.inertia_rear_kgm2 ? json(*th.inertia_rear_kgm2) : json(nullptr)},
      {"inertia_front", th.inertia_front_kgm2 ? json(*th.inertia_front_kgm2) : json(nullptr)},
      {"pop_theta", th.pop_theta_rad ? json(*th.pop_theta_rad) : json(nullptr)},
      {"pop_tolerance", th.pop_tolerance_rad},
      {"pop_rate", th.pop_rate_radps},
      {"sign_deadband", th.sign_deadband_mps},
      {"slider_in_inertia", th.slider_in_inertia},
      {"extra_inertia_term", th.extra_inertia_term},
      {"coriolis", th.coriolis},
      {"tire_compliance", th.tire_compliance},
      {"step_geometry", th.step_geometry},
  };
  return j;
}

}  // namespace stepsynth
