// A dimensioned drawing of a design, as standalone SVG: the robot at t = 0
// (wheels, body box, mast, rail with its end stops, the slider at rest, the
// base COG), the ground and the step, with the dimensions of every geometric
// key (wheelbase, wheel radius, cog, slider rest and height, rail, step
// height and gap) in the printed unit system (io/unit_system.hpp). The body
// frame is the scenario's: origin at the rear axle's centre, x along the
// axle line, z up (README "Your first robot", docs/figures/geometry.svg).
// `stepsynth draw` writes it; the HTML report embeds one per result.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/units.hpp"

namespace stepsynth {

/// The drawing of the scenario a result JSON echoes (its "scenario": SI
/// numbers, core/scenario/scenario_json.hpp). Drawn to scale, except a start
/// gap longer than 1.5 wheelbases, which is drawn shortened behind a break
/// and says so. Throws std::invalid_argument when a geometric key is missing
/// or not a finite number.
std::string DesignDrawingSvg(const nlohmann::json& scenario, UnitSystem units);

}  // namespace stepsynth
