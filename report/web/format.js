// stepsynth report: units and number formatting (shared by the other files).
// Every scenario key of the result JSON's "scenario" echo (core/scenario/scenario_json.cpp)
// has its SI unit here, the one the field table gives (core/scenario/scenario_schema.cpp,
// DisplayUnit); tests/core/scenario/scenario_schema_test.cpp checks every entry against it. A display conversion (to mm, deg, g) is shown next to the SI value.
window.SS = window.SS || {};
(function (SS) {
"use strict";

SS.SCENARIO_UNITS = {
  "name": "",
  "robot.mass": "kg",
  "robot.wheelbase": "m",
  "robot.wheel_radius": "m",
  "robot.cog": "m",
  "robot.height": "m",
  "robot.inertia": "kg m^2",
  "robot.inertia_used": "kg m^2",
  "robot.drive": "",
  "robot.tire_friction": "1",
  "robot.traction": "",
  "slider.mass": "kg",
  "slider.stiffness": "N/m",
  "slider.damping": "N s/m",
  "slider.rail_friction": "1",
  "slider.rest": "m",
  "slider.height": "m",
  "slider.rail": "m",
  "slider.inclination": "rad",
  "slider.inertia": "kg m^2",
  "slider.locked": "",
  "slider.stop_restitution": "1",
  "step.height": "m",
  "step.gap": "m",
  "profile.start_speed": "m/s",
  "profile.knots": "[s, m/s^2]",
  "profile.phases": "",
  "initial.theta": "rad",
  "initial.delta": "m",
  "initial.theta_dot": "rad/s",
  "initial.delta_dot": "m/s",
  "simulation.model": "",
  "simulation.integrator": "",
  "simulation.method": "",
  "simulation.rtol": "1",
  "simulation.atol": "1",
  "simulation.max_step": "s",
  "simulation.dt": "s",
  "simulation.duration": "s",
  "simulation.settle_time": "s",
  "simulation.tip_limit": "rad",
  "simulation.nose_limit": "rad",
  "simulation.sample_rate": "Hz",
  "simulation.impact": "",
  "simulation.corner_restitution": "1",
  "simulation.corner_landing_drive": "",
  "simulation.corner_landing": "",
  "simulation.corner_tyre_stiffness": "N/m",
  "simulation.corner_tyre_damping_ratio": "1",
  "simulation.corner_tyre_slip_smoothing": "m/s",
  "simulation.traction_torque": "",
  "simulation.friction_smoothing": "m/s",
  "simulation.rail_friction_model": "",
  "simulation.max_events": "",
  "simulation.zeno_velocity": "m/s",
  "simulation.rest_pitch": "rad",
  "simulation.rest_pitch_rate": "rad/s",
  "simulation.rest_slider_speed": "m/s",
  "simulation.rest_slider_swing": "m",
  "simulation.max_steps": "",
  "simulation.max_wall_time": "s",
  "simulation.max_samples": "",
  "thesis.tire_stiffness": "N/m",
  "thesis.tire_damping": "N s/m",
  "thesis.inertia": "",
  "thesis.inertia_rear": "kg m^2",
  "thesis.inertia_front": "kg m^2",
  "thesis.pop_theta": "rad",
  "thesis.pop_tolerance": "rad",
  "thesis.pop_rate": "rad/s",
  "thesis.sign_deadband": "m/s",
  "thesis.slider_in_inertia": "",
  "thesis.extra_inertia_term": "",
  "thesis.coriolis": "",
  "thesis.tire_compliance": "",
  "thesis.step_geometry": "",
  "drivetrain.wheel_mass": "kg",
  "drivetrain.wheel_inertia": "kg m^2",
  "drivetrain.gear_ratio": "1",
  "drivetrain.rotor_inertia": "kg m^2",
  "drivetrain.stall_torque": "N m",
  "drivetrain.free_speed": "rad/s",
  "drivetrain.current_limit": "A",
  "drivetrain.torque_constant": "N m/A",
  "drivetrain.servo_time_constant": "s",
};

// Margins: label, SI unit, display scale and unit.
SS.MARGINS = [
  ["climb_margin", "climb margin", 1000, "mm"],
  ["front_clearance", "front clearance", 1000, "mm"],
  ["rear_clearance", "rear clearance", 1000, "mm"],
  ["tip_margin", "tip margin", 180 / Math.PI, "deg"],
  ["nose_margin", "nose margin", 180 / Math.PI, "deg"],
  ["travel_margin", "travel margin", 1000, "mm"],
  ["traction_margin", "traction margin", 1, ""],
];

SS.fmt = function (v, digits) {
  if (v === null || v === undefined || (typeof v === "number" && !isFinite(v))) return "n/a";
  if (typeof v === "boolean") return v ? "true" : "false";
  if (typeof v === "string") return v;
  if (Array.isArray(v)) return "[" + v.map((x) => SS.fmt(x, digits)).join(", ") + "]";
  if (typeof v !== "number") return JSON.stringify(v);
  const d = digits || 4;
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(d - 1);
  return String(Number(v.toPrecision(d)));
};

// A friendlier reading of an SI value, or "" (lengths in mm, angles in deg).
SS.display = function (v, unit) {
  const conv = { m: [1000, "mm"], rad: [180 / Math.PI, "deg"], "rad/s": [180 / Math.PI, "deg/s"] }[unit];
  if (!conv) return "";
  if (typeof v === "number" && isFinite(v)) return SS.fmt(v * conv[0]) + " " + conv[1];
  if (Array.isArray(v) && v.every((x) => typeof x === "number")) {
    return "[" + v.map((x) => SS.fmt(x * conv[0])).join(", ") + "] " + conv[1];
  }
  return "";
};

// The scenario echo flattened to [key, value] rows, in its own order.
SS.flattenScenario = function (scenario) {
  const rows = [];
  for (const [k, v] of Object.entries(scenario || {})) {
    if (v !== null && typeof v === "object" && !Array.isArray(v)) {
      for (const [k2, v2] of Object.entries(v)) rows.push([k + "." + k2, v2]);
    } else {
      rows.push([k, v]);
    }
  }
  return rows;
};

SS.el = function (tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null) continue;
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) {
    if (c === null || c === undefined) continue;
    e.appendChild(typeof c === "string" ? document.createTextNode(c) : c);
  }
  return e;
};

SS.COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];

SS.PHASE_COLORS = {
  BOTH_DOWN: "rgba(150,150,150,0.16)",
  REAR_PIVOT: "rgba(245,160,60,0.20)",
  STRADDLE: "rgba(80,170,70,0.18)",
  FRONT_PIVOT: "rgba(70,120,210,0.18)",
  AIRBORNE: "rgba(210,70,150,0.18)",
  TOP: "rgba(140,100,200,0.18)",
};
SS.phaseBase = (name) => String(name || "").split("+")[0];
SS.phaseColor = (name) => SS.PHASE_COLORS[SS.phaseBase(name)] || "rgba(120,120,120,0.10)";

SS.resultLabel = function (r, i) {
  if (r.label) return r.label;
  const name = (r.scenario && r.scenario.name) || "design " + (i + 1);
  return name;
};
})(window.SS);
