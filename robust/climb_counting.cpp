#include "robust/climb_counting.hpp"

#include <cmath>

#include <fmt/format.h>

namespace stepsynth::robust {

bool ClimbCounting::CountsEveryClimb() const {
  return !std::isfinite(min_climb_margin_m) && !std::isfinite(min_front_clearance_m);
}

std::string ClimbCounting::Describe() const {
  std::string out;
  if (std::isfinite(min_climb_margin_m)) out = fmt::format("climb margin >= {:+.1f} mm", 1e3 * min_climb_margin_m);
  if (std::isfinite(min_front_clearance_m)) {
    if (!out.empty()) out += " and ";
    out += fmt::format("front clearance >= {:+.1f} mm", 1e3 * min_front_clearance_m);
  }
  return out.empty() ? "every climb" : out;
}

nlohmann::json ClimbCountingToJson(const ClimbCounting& counting) {
  auto bound = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"rule", counting.Describe()},
          {"min_climb_margin", bound(counting.min_climb_margin_m)},
          {"min_front_clearance", bound(counting.min_front_clearance_m)}};
}

}  // namespace stepsynth::robust
