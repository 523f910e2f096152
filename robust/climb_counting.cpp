#include "robust/climb_counting.hpp"

#include <cmath>

#include <fmt/format.h>

#include "io/json_number.hpp"

namespace stepsynth::robust {

std::string ClimbCounting::Describe(UnitSystem units) const {
  std::string out;
  if (std::isfinite(min_climb_margin_m)) out = "climb margin >= " + ShowLength(min_climb_margin_m, units, true);
  if (std::isfinite(min_front_clearance_m)) {
    if (!out.empty()) out += " and ";
    out += "front clearance >= " + ShowLength(min_front_clearance_m, units, true);
  }
  return out.empty() ? "every climb" : out;
}

nlohmann::json ClimbCountingToJson(const ClimbCounting& counting) {
  return {{"rule", counting.Describe()},
          {"min_climb_margin", FiniteOrNull(counting.min_climb_margin_m)},
          {"min_front_clearance", FiniteOrNull(counting.min_front_clearance_m)}};
}

ClimbCounting ClimbCountingFromJson(const nlohmann::json& j) {
  ClimbCounting c;
  auto bound = [&j](const char* key, double& out) {
    if (j.contains(key) && j[key].is_number()) out = j[key].get<double>();
  };
  bound("min_climb_margin", c.min_climb_margin_m);
  bound("min_front_clearance", c.min_front_clearance_m);
  return c;
}

}  // namespace stepsynth::robust
