#include "core/scenario/scenario_json.hpp"

#include <string>

#include "core/scenario/drive_phases_toml.hpp"
#include "core/scenario/scenario_schema.hpp"

namespace stepsynth {

// Same tables and keys as the TOML file, from the field table
// (core/scenario/scenario_schema.hpp), SI numbers. An unset optional (robot.inertia:
// the default box applies) is null; the inertia used is robot.inertia_used.
// The profile is always written as knots.
nlohmann::json ScenarioToJson(const Scenario& s) {
  using nlohmann::json;
  json j;
  for (const FieldSpec& f : ScenarioFields()) {
    json value;
    switch (f.kind) {
      case FieldKind::kString: value = *f.read_text(s); break;
      case FieldKind::kQuantity: value = *f.read_number(s); break;
      case FieldKind::kOptionalQuantity: value = *f.read_optional(s) ? json(**f.read_optional(s)) : json(nullptr); break;
      case FieldKind::kPair: value = json::array({*f.read_number(s), *f.read_second(s)}); break;
      case FieldKind::kBool: value = *f.read_flag(s); break;
      case FieldKind::kInteger: value = f.get_integer(s); break;
      case FieldKind::kEnum: value = f.enum_names.at(static_cast<size_t>(f.get_enum(s))); break;
      case FieldKind::kKnots:
        value = json::array();
        for (const AccelerationProfile::Knot& k : s.profile.knots()) value.push_back(json::array({k.time_s, k.accel_mps2}));
        break;
      case FieldKind::kTemplate: continue;  // written as knots
      case FieldKind::kPhases:
        if (s.drive_phases.empty()) continue;
        value = DrivePhasesToJson(s.drive_phases);
        break;
    }
    if (f.Section().empty()) {
      j[std::string(f.key)] = value;
    } else {
      j[std::string(f.Section())][std::string(f.Name())] = value;
    }
  }
  j["robot"]["inertia_used"] = s.robot.InertiaAboutCog();
  return j;
}

}  // namespace stepsynth
