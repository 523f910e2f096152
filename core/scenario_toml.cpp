// Scenario files in TOML.
//
// Every key of a scenario file, its dimension and its default (the README's
// "Scenario reference" is copied from this table). A quantity is a plain number
// in SI units or a string "<number> <unit>"; the units allowed for each
// dimension are listed in core/units.cpp (e.g. length: m, cm, mm, in, ft).
// "required" keys have no default. Unknown keys and tables are errors.
//
// | key                           | dimension / type              | default                         |
// |-------------------------------|-------------------------------|---------------------------------|
// | name                          | string                        | "unnamed"                       |
// | [robot]                       | table, required               |                                 |
// | robot.mass                    | mass (M)                      | required                        |
// | robot.wheelbase               | length (L)                    | required                        |
// | robot.wheel_radius            | length (r)                    | required                        |
// | robot.cog                     | [length, length] (a_x, a_y)   | required                        |
// | robot.height                  | length (h, body box)          | 2 * a_y                         |
// | robot.inertia                 | inertia about own COG         | box M (L^2 + h^2) / 12          |
// | robot.drive                   | "rear" / "front" / "all"      | "rear"                          |
// | robot.tire_friction           | number (mu tire/ground)       | 0.8                             |
// | [slider]                      | table, required               |                                 |
// | slider.mass                   | mass (m)                      | required                        |
// | slider.stiffness              | stiffness (k)                 | required                        |
// | slider.damping                | damping (b)                   | 1 N s/m                         |
// | slider.rail_friction          | number (mu slider/rail)       | 0.005                           |
// | slider.rest                   | length (b_x0)                 | required                        |
// | slider.height                 | length (b_y)                  | required                        |
// | slider.rail                   | [length, length] (stops, b_x) | [-wheelbase, 2 * wheelbase]     |
// | slider.inertia                | inertia about own centre      | 0 kg m^2                        |
// | slider.locked                 | boolean                       | false                           |
// | slider.stop_restitution       | number in [0, 1]              | 0 (plastic)                     |
// | [step]                        | table, optional               |                                 |
// | step.height                   | length (H; 0 = flat ground)   | 1.625 in (0.041275 m)           |
// | step.gap                      | length (front wheel to riser) | 0.6 m                           |
// | [profile]                     | table, required               |                                 |
// | profile.start_speed           | speed                         | 0.2 m/s                         |
// | profile.knots                 | [[time, acceleration], ...]   | (knots or the template)         |
// | profile.accel                 | acceleration (template)       | required with the template      |
// | profile.accel_time            | time (template)               | required with the template      |
// | profile.brake                 | acceleration (template)       | required with the template      |
// | profile.brake_time            | time (template)               | required with the template      |
// | profile.after                 | acceleration (template)       | 0 m/s^2                         |
// | profile.ramp_time             | time (template)               | 0.001 s                         |
// | [initial]                     | table, optional               |                                 |
// | initial.theta                 | angle                         | 0 rad                           |
// | initial.delta                 | length (b_x = rest - delta)   | 0 m                             |
// | initial.theta_dot             | angular speed                 | 0 rad/s                         |
// | initial.delta_dot             | speed                         | 0 m/s                           |
// | [simulation]                  | table, optional               |                                 |
// | simulation.model              | "rigid" / "thesis"            | "rigid"                         |
// | simulation.integrator         | "cvode" / "euler"             | "cvode"                         |
// | simulation.method             | "adams" / "bdf"               | "adams"                         |
// | simulation.rtol               | number in (0, 1)              | 1e-8                            |
// | simulation.atol               | number in (0, 1)              | 1e-10                           |
// | simulation.max_step           | time                          | 0.05 s                          |
// | simulation.dt                 | time (Euler step)             | 0.001 s                         |
// | simulation.duration           | time                          | 3 s                             |
// | simulation.settle_time        | time                          | 0.5 s                           |
// | simulation.tip_limit          | angle in (0, 90 deg]          | 80 deg                          |
// | simulation.nose_limit         | angle in (0, 90 deg]          | 80 deg                          |
// | simulation.sample_rate        | number, Hz (0: events only)   | 200                             |
// | simulation.impact             | "complementarity" / "simple" / "frictional" | "complementarity" |
// | simulation.traction_torque    | "exact" / "simple"            | "exact"                         |
// | simulation.friction_smoothing | speed                         | 1e-4 m/s                        |
// | simulation.max_events         | integer >= 1                  | 1000                            |
// | simulation.zeno_velocity      | speed >= 0                    | 0.01 m/s                        |
// | simulation.rest_pitch         | angle >= 0 (at rest: |theta|) | 1 deg                           |
// | simulation.rest_pitch_rate    | angular speed >= 0            | 0.05 rad/s                      |
// | simulation.rest_slider_speed  | speed >= 0 (|delta_dot|)      | 0.01 m/s                        |
// | simulation.rest_slider_swing  | length >= 0 (slider swing)    | 0.005 m                         |
// | [thesis]                      | table, optional (model thesis)|                                 |
// | thesis.tire_stiffness         | stiffness (K_tire)            | 2500 N/m                        |
// | thesis.tire_damping           | damping (B_tire)              | 50 N s/m                        |
// | thesis.inertia                | "by7" / "box" / "given"       | "by7"                           |
// | thesis.inertia_rear           | inertia (I_M1, rear axle)     | required with "given"           |
// | thesis.inertia_front          | inertia (I_M2, front axle)    | required with "given"           |
// | thesis.pop_theta              | angle (track_pop_theta)       | asin(step.height / wheelbase)   |
// | thesis.pop_tolerance          | angle                         | 0.01 rad                        |
// | thesis.pop_rate               | angular speed                 | 0.001 rad/s                     |
// | thesis.sign_deadband          | speed                         | 0.001 m/s                       |
// | thesis.slider_in_inertia      | boolean                       | true (as published)             |
// | thesis.extra_inertia_term     | boolean                       | true (as published)             |
// | thesis.coriolis               | boolean                       | false (as published)            |
// | thesis.tire_compliance        | boolean                       | true (as published)             |
// | thesis.step_geometry          | boolean                       | false (as published)            |
//
// The profile is either `knots` (piecewise linear, times strictly increasing,
// constant before the first and after the last knot) or the template keys
// (accelerate `accel` for `accel_time`, ramp to `brake` over `ramp_time`, brake
// until accel_time + brake_time, ramp to `after`); giving both or neither is an
// error. Messages start with "<source>:<line>:<column>: " where the key is known.
#include "core/scenario_toml.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/units.hpp"

namespace stepsynth {
namespace {

constexpr std::string_view kTemplateKeys[] = {"accel",      "accel_time", "brake",
                                              "brake_time", "after",      "ramp_time"};

template <class Range>
std::string JoinNames(const Range& names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

/// Prefixes messages with the source and, when known, the line and column.
class Locator {
 public:
  explicit Locator(std::string_view source) : source_(source) {}

  std::string Where(const toml::source_region* region) const {
    if (region == nullptr || region->begin.line == 0) return fmt::format("{}: ", source_);
    return fmt::format("{}:{}:{}: ", source_, region->begin.line, region->begin.column);
  }
  std::string Where(const toml::node* node) const {
    return node == nullptr ? Where(static_cast<const toml::source_region*>(nullptr))
                           : Where(&node->source());
  }
  [[noreturn]] void Fail(const toml::node* at, std::string_view message) const {
    throw std::invalid_argument(Where(at) + std::string(message));
  }
  [[noreturn]] void Fail(const toml::source_region& at, std::string_view message) const {
    throw std::invalid_argument(Where(&at) + std::string(message));
  }

 private:
  std::string source_;
};

/// Runs `fn`, prefixing any std::invalid_argument with the node's location.
template <class Fn>
auto Located(const Locator& loc, const toml::node* at, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    loc.Fail(at, e.what());
  }
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

/// A quantity from a number (SI) or a string with a unit.
double QuantityOf(const Locator& loc, const toml::node& n, Dimension dim, const std::string& key) {
  return Located(loc, &n, [&]() -> double {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return CheckFinite(f->get(), key);
    if (const auto* s = n.as_string()) return ParseQuantity(s->get(), dim, key);
    if (dim == Dimension::kDimensionless) {
      throw std::invalid_argument(fmt::format("{}: expected a number, got {}", key, TypeName(n)));
    }
    throw std::invalid_argument(fmt::format(
        "{}: expected a {} (a number in {} or a string such as \"1 {}\"), got {}", key,
        ToString(dim), SiUnit(dim), AllowedUnits(dim).back(), TypeName(n)));
  });
}

/// One table of the file: knows its allowed keys, rejects unknown ones on
/// construction, and reads typed values with the file's defaults.
class Section {
 public:
  /// `table` may be null (the table is absent: every read gives the default).
  Section(const Locator& loc, const toml::table* table, std::string name,
          std::initializer_list<std::string_view> allowed)
      : loc_(loc), table_(table), name_(std::move(name)) {
    if (table_ == nullptr) return;
    for (auto&& [k, v] : *table_) {
      bool known = false;
      for (std::string_view a : allowed) known = known || (k.str() == a);
      if (!known) {
        loc_.Fail(k.source(), fmt::format("{}: unknown key; allowed: {}", Key(k.str()),
                                          JoinNames(allowed)));
      }
    }
  }

  bool present() const { return table_ != nullptr; }
  const toml::table* table() const { return table_; }
  const std::string& name() const { return name_; }

  std::string Key(std::string_view key) const {
    return name_.empty() ? std::string(key) : fmt::format("{}.{}", name_, key);
  }

  const toml::node* Find(std::string_view key) const {
    return table_ == nullptr ? nullptr : table_->get(key);
  }
  bool Has(std::string_view key) const { return Find(key) != nullptr; }

  const toml::node& Require(std::string_view key, std::string_view what) const {
    const toml::node* n = Find(key);
    if (n == nullptr) {
      loc_.Fail(table_, fmt::format("{}: missing required key ({})", Key(key), what));
    }
    return *n;
  }

  std::optional<double> OptionalQuantity(std::string_view key, Dimension dim) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    return QuantityOf(loc_, *n, dim, Key(key));
  }
  double Quantity(std::string_view key, Dimension dim, double fallback) const {
    return OptionalQuantity(key, dim).value_or(fallback);
  }
  double RequiredQuantity(std::string_view key, Dimension dim) const {
    return QuantityOf(loc_, Require(key, ToString(dim)), dim, Key(key));
  }

  /// A [x, y] pair of quantities.
  std::optional<std::pair<double, double>> OptionalPair(std::string_view key, Dimension dim,
                                                        std::string_view what) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 2) {
      loc_.Fail(n, fmt::format("{}: expected an array of two {}s {}, got {}", Key(key),
                               ToString(dim), what,
                               a == nullptr ? TypeName(*n)
                                            : fmt::format("{} elements", a->size())));
    }
    return std::pair{QuantityOf(loc_, *a->get(0), dim, fmt::format("{}[0]", Key(key))),
                     QuantityOf(loc_, *a->get(1), dim, fmt::format("{}[1]", Key(key)))};
  }

  bool Bool(std::string_view key, bool fallback) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return fallback;
    if (const auto* b = n->as_boolean()) return b->get();
    loc_.Fail(n, fmt::format("{}: expected a boolean (true or false), got {}", Key(key),
                             TypeName(*n)));
  }

  std::optional<std::string> String(std::string_view key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    loc_.Fail(n, fmt::format("{}: expected a string, got {}", Key(key), TypeName(*n)));
  }

  int Int(std::string_view key, int fallback) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return fallback;
    const auto* i = n->as_integer();
    if (i == nullptr) {
      loc_.Fail(n, fmt::format("{}: expected an integer, got {}", Key(key), TypeName(*n)));
    }
    if (i->get() < std::numeric_limits<int>::min() || i->get() > std::numeric_limits<int>::max()) {
      loc_.Fail(n, fmt::format("{} = {}: out of range", Key(key), i->get()));
    }
    return static_cast<int>(i->get());
  }

  /// An enumeration written as its ToString() name.
  template <class E>
  E Enum(std::string_view key, std::initializer_list<E> values, E fallback) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return fallback;
    std::string names;
    for (E e : values) names += fmt::format("{}\"{}\"", names.empty() ? "" : ", ", ToString(e));
    const auto* s = n->as_string();
    if (s == nullptr) {
      loc_.Fail(n, fmt::format("{}: expected a string, one of {}; got {}", Key(key), names,
                               TypeName(*n)));
    }
    for (E e : values) {
      if (s->get() == ToString(e)) return e;
    }
    loc_.Fail(n, fmt::format("{} = \"{}\": unknown value; allowed: {}", Key(key), s->get(), names));
  }

 private:
  const Locator& loc_;
  const toml::table* table_;
  std::string name_;
};

const toml::table* SubTable(const Locator& loc, const toml::table& root, std::string_view name) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  loc.Fail(n, fmt::format("{}: expected a table [{}], got {}", name, name, TypeName(*n)));
}

AccelerationProfile ReadProfile(const Locator& loc, const Section& p) {
  const toml::node* knots = p.Find("knots");
  const toml::node* first_template = nullptr;
  for (std::string_view k : kTemplateKeys) {
    if (first_template == nullptr) first_template = p.Find(k);
  }
  if (knots != nullptr && first_template != nullptr) {
    loc.Fail(first_template,
             "profile: give either `knots` or the template keys (accel, accel_time, brake, "
             "brake_time, after, ramp_time), not both");
  }
  if (knots == nullptr && first_template == nullptr) {
    loc.Fail(p.table(),
             "profile: missing the drive profile; give `knots = [[t, a], ...]` or the template "
             "keys accel, accel_time, brake, brake_time (and optionally after, ramp_time)");
  }
  if (knots != nullptr) {
    const toml::array* a = knots->as_array();
    if (a == nullptr) {
      loc.Fail(knots, fmt::format("profile.knots: expected an array of [time, acceleration] "
                                  "pairs, got {}",
                                  TypeName(*knots)));
    }
    std::vector<AccelerationProfile::Knot> out;
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const toml::array* pair = e.as_array();
      const std::string key = fmt::format("profile.knots[{}]", i);
      if (pair == nullptr || pair->size() != 2) {
        loc.Fail(&e, fmt::format("{}: expected a pair [time, acceleration], got {}", key,
                                 pair == nullptr ? TypeName(e)
                                                 : fmt::format("{} elements", pair->size())));
      }
      out.push_back({QuantityOf(loc, *pair->get(0), Dimension::kTime, key + "[0]"),
                     QuantityOf(loc, *pair->get(1), Dimension::kAcceleration, key + "[1]")});
    }
    // The constructor names the offending knot; point at it.
    try {
      return AccelerationProfile(std::move(out));
    } catch (const std::invalid_argument& e) {
      const std::string_view msg = e.what();
      const toml::node* at = knots;
      for (size_t i = 0; i < a->size(); ++i) {
        if (msg.starts_with(fmt::format("profile.knots[{}]", i))) at = a->get(i);
      }
      loc.Fail(at, msg);
    }
  }
  const double accel = p.RequiredQuantity("accel", Dimension::kAcceleration);
  const double accel_time = p.RequiredQuantity("accel_time", Dimension::kTime);
  const double brake = p.RequiredQuantity("brake", Dimension::kAcceleration);
  const double brake_time = p.RequiredQuantity("brake_time", Dimension::kTime);
  const double after = p.Quantity("after", Dimension::kAcceleration, 0.0);
  const double ramp_time = p.Quantity("ramp_time", Dimension::kTime, 1e-3);
  try {
    return AccelerationProfile::FromTemplate(accel, accel_time, brake, brake_time, after,
                                             ramp_time);
  } catch (const std::invalid_argument& e) {
    const toml::node* at = first_template;
    for (std::string_view k : kTemplateKeys) {
      if (std::string_view(e.what()).starts_with(fmt::format("profile.{} ", k)) && p.Has(k)) {
        at = p.Find(k);
      }
    }
    loc.Fail(at, e.what());
  }
}

Scenario ReadScenario(const Locator& loc, const toml::table& root) {
  // Root: `name` and the tables.
  static constexpr std::string_view kTables[] = {"robot",   "slider",  "step",      "profile",
                                                 "initial", "simulation", "thesis"};
  for (auto&& [k, v] : root) {
    if (k.str() == "name") continue;
    bool is_known_table = false;
    for (std::string_view t : kTables) is_known_table = is_known_table || k.str() == t;
    if (is_known_table) continue;
    if (v.is_table()) {
      loc.Fail(k.source(), fmt::format("[{}]: unknown table; allowed tables: {}", k.str(),
                                       JoinNames(kTables)));
    }
    loc.Fail(k.source(), fmt::format("{}: unknown key; allowed at the top level: name and the "
                                     "tables {}",
                                     k.str(), JoinNames(kTables)));
  }
  Section top(loc, &root, "", {"name", "robot", "slider", "step", "profile", "initial",
                               "simulation", "thesis"});

  Scenario s;
  if (auto name = top.String("name")) s.name = *name;

  // [robot]
  const toml::table* robot_table = SubTable(loc, root, "robot");
  if (robot_table == nullptr) loc.Fail(&root, "robot: missing required table [robot]");
  Section robot(loc, robot_table, "robot",
                {"mass", "wheelbase", "wheel_radius", "cog", "height", "inertia", "drive",
                 "tire_friction"});
  Robot& r = s.robot;
  r.mass_kg = robot.RequiredQuantity("mass", Dimension::kMass);
  r.wheelbase_m = robot.RequiredQuantity("wheelbase", Dimension::kLength);
  r.wheel_radius_m = robot.RequiredQuantity("wheel_radius", Dimension::kLength);
  robot.Require("cog", "[a_x, a_y], lengths");
  const auto cog = robot.OptionalPair("cog", Dimension::kLength, "[a_x, a_y]");
  r.cog_x_m = cog->first;
  r.cog_y_m = cog->second;
  r.body_height_m = robot.Quantity("height", Dimension::kLength, 2.0 * r.cog_y_m);
  r.inertia_kgm2 = robot.OptionalQuantity("inertia", Dimension::kInertia);
  r.drive = robot.Enum("drive", {DriveLayout::kRear, DriveLayout::kFront, DriveLayout::kAll},
                       r.drive);
  r.tire_friction = robot.Quantity("tire_friction", Dimension::kDimensionless, r.tire_friction);

  // [slider]
  const toml::table* slider_table = SubTable(loc, root, "slider");
  if (slider_table == nullptr) loc.Fail(&root, "slider: missing required table [slider]");
  Section slider(loc, slider_table, "slider",
                 {"mass", "stiffness", "damping", "rail_friction", "rest", "height", "rail",
                  "inertia", "locked", "stop_restitution"});
  Slider& sl = s.slider;
  sl.mass_kg = slider.RequiredQuantity("mass", Dimension::kMass);
  sl.stiffness_npm = slider.RequiredQuantity("stiffness", Dimension::kStiffness);
  sl.damping_nspm = slider.Quantity("damping", Dimension::kDamping, sl.damping_nspm);
  sl.rail_friction = slider.Quantity("rail_friction", Dimension::kDimensionless, sl.rail_friction);
  sl.rest_m = slider.RequiredQuantity("rest", Dimension::kLength);
  sl.height_m = slider.RequiredQuantity("height", Dimension::kLength);
  const auto rail = slider.OptionalPair("rail", Dimension::kLength, "[rear stop, front stop]");
  sl.rail_min_m = rail ? rail->first : -r.wheelbase_m;
  sl.rail_max_m = rail ? rail->second : 2.0 * r.wheelbase_m;
  sl.inertia_kgm2 = slider.Quantity("inertia", Dimension::kInertia, sl.inertia_kgm2);
  sl.locked = slider.Bool("locked", sl.locked);
  sl.stop_restitution =
      slider.Quantity("stop_restitution", Dimension::kDimensionless, sl.stop_restitution);

  // [step]
  Section step(loc, SubTable(loc, root, "step"), "step", {"height", "gap"});
  s.step.height_m = step.Quantity("height", Dimension::kLength, s.step.height_m);
  s.step.gap_m = step.Quantity("gap", Dimension::kLength, s.step.gap_m);

  // [profile]
  const toml::table* profile_table = SubTable(loc, root, "profile");
  if (profile_table == nullptr) {
    loc.Fail(&root,
             "profile: missing required table [profile] (knots = [[t, a], ...] or the "
             "template keys accel, accel_time, brake, brake_time)");
  }
  Section profile(loc, profile_table, "profile",
                  {"start_speed", "knots", "accel", "accel_time", "brake", "brake_time", "after",
                   "ramp_time"});
  s.start_speed_mps = profile.Quantity("start_speed", Dimension::kSpeed, s.start_speed_mps);
  s.profile = ReadProfile(loc, profile);

  // [initial]
  Section initial(loc, SubTable(loc, root, "initial"), "initial",
                  {"theta", "delta", "theta_dot", "delta_dot"});
  InitialState& in = s.initial;
  in.theta_rad = initial.Quantity("theta", Dimension::kAngle, in.theta_rad);
  in.delta_m = initial.Quantity("delta", Dimension::kLength, in.delta_m);
  in.theta_dot_radps = initial.Quantity("theta_dot", Dimension::kAngularSpeed, in.theta_dot_radps);
  in.delta_dot_mps = initial.Quantity("delta_dot", Dimension::kSpeed, in.delta_dot_mps);

  // [simulation]
  Section sim(loc, SubTable(loc, root, "simulation"), "simulation",
              {"model", "integrator", "method", "rtol", "atol", "max_step", "dt", "duration",
               "settle_time", "tip_limit", "nose_limit", "sample_rate", "impact",
               "traction_torque", "friction_smoothing", "max_events", "zeno_velocity", "rest_pitch",
               "rest_pitch_rate", "rest_slider_speed", "rest_slider_swing"});
  SimulationOptions& o = s.simulation;
  o.model = sim.Enum("model", {ModelFamily::kRigid, ModelFamily::kThesis}, o.model);
  o.integrator =
      sim.Enum("integrator", {IntegratorKind::kCvode, IntegratorKind::kEuler}, o.integrator);
  o.method = sim.Enum("method", {CvodeMethod::kAdams, CvodeMethod::kBdf}, o.method);
  o.rtol = sim.Quantity("rtol", Dimension::kDimensionless, o.rtol);
  o.atol = sim.Quantity("atol", Dimension::kDimensionless, o.atol);
  o.max_step_s = sim.Quantity("max_step", Dimension::kTime, o.max_step_s);
  o.dt_s = sim.Quantity("dt", Dimension::kTime, o.dt_s);
  o.duration_s = sim.Quantity("duration", Dimension::kTime, o.duration_s);
  o.settle_time_s = sim.Quantity("settle_time", Dimension::kTime, o.settle_time_s);
  o.tip_limit_rad = sim.Quantity("tip_limit", Dimension::kAngle, o.tip_limit_rad);
  o.nose_limit_rad = sim.Quantity("nose_limit", Dimension::kAngle, o.nose_limit_rad);
  o.sample_rate_hz = sim.Quantity("sample_rate", Dimension::kDimensionless, o.sample_rate_hz);
  o.impact = sim.Enum("impact", {ImpactModel::kComplementarity, ImpactModel::kSimple, ImpactModel::kFrictional}, o.impact);
  o.traction_torque = sim.Enum("traction_torque", {TractionTorque::kExact, TractionTorque::kSimple},
                               o.traction_torque);
  o.friction_smoothing_mps =
      sim.Quantity("friction_smoothing", Dimension::kSpeed, o.friction_smoothing_mps);
  o.max_events = sim.Int("max_events", o.max_events);
  o.zeno_velocity_mps = sim.Quantity("zeno_velocity", Dimension::kSpeed, o.zeno_velocity_mps);
  o.rest_pitch_rad = sim.Quantity("rest_pitch", Dimension::kAngle, o.rest_pitch_rad);
  o.rest_pitch_rate_radps = sim.Quantity("rest_pitch_rate", Dimension::kAngularSpeed, o.rest_pitch_rate_radps);
  o.rest_slider_speed_mps = sim.Quantity("rest_slider_speed", Dimension::kSpeed, o.rest_slider_speed_mps);
  o.rest_slider_swing_m = sim.Quantity("rest_slider_swing", Dimension::kLength, o.rest_slider_swing_m);

  // [thesis]: the thesis model family's own parameters (core/thesis_model.hpp).
  Section thesis(loc, SubTable(loc, root, "thesis"), "thesis",
                 {"tire_stiffness", "tire_damping", "inertia", "inertia_rear", "inertia_front",
                  "pop_theta", "pop_tolerance", "pop_rate", "sign_deadband", "slider_in_inertia",
                  "extra_inertia_term", "coriolis", "tire_compliance", "step_geometry"});
  ThesisOptions& th = s.thesis;
  th.tire_stiffness_npm =
      thesis.Quantity("tire_stiffness", Dimension::kStiffness, th.tire_stiffness_npm);
  th.tire_damping_nspm = thesis.Quantity("tire_damping", Dimension::kDamping, th.tire_damping_nspm);
  th.inertia = thesis.Enum("inertia", {ThesisInertia::kBy7, ThesisInertia::kBox,
                                       ThesisInertia::kGiven}, th.inertia);
  th.inertia_rear_kgm2 = thesis.OptionalQuantity("inertia_rear", Dimension::kInertia);
  th.inertia_front_kgm2 = thesis.OptionalQuantity("inertia_front", Dimension::kInertia);
  th.pop_theta_rad = thesis.OptionalQuantity("pop_theta", Dimension::kAngle);
  th.pop_tolerance_rad = thesis.Quantity("pop_tolerance", Dimension::kAngle, th.pop_tolerance_rad);
  th.pop_rate_radps = thesis.Quantity("pop_rate", Dimension::kAngularSpeed, th.pop_rate_radps);
  th.sign_deadband_mps = thesis.Quantity("sign_deadband", Dimension::kSpeed, th.sign_deadband_mps);
  th.slider_in_inertia = thesis.Bool("slider_in_inertia", th.slider_in_inertia);
  th.extra_inertia_term = thesis.Bool("extra_inertia_term", th.extra_inertia_term);
  th.coriolis = thesis.Bool("coriolis", th.coriolis);
  th.tire_compliance = thesis.Bool("tire_compliance", th.tire_compliance);
  th.step_geometry = thesis.Bool("step_geometry", th.step_geometry);

  // Physical checks; point at the key the message names when the file has it.
  try {
    Validate(s);
  } catch (const std::invalid_argument& e) {
    const std::string_view msg = e.what();
    const size_t end = msg.find_first_of(" :=");
    const std::string path(msg.substr(0, end));
    const toml::node* at = toml::at_path(root, path).node();
    throw std::invalid_argument(loc.Where(at) + std::string(msg));
  }
  return s;
}

/// Shortest text that reads back to exactly `v`, always a TOML float.
std::string Num(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string Quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

Scenario ParseScenarioToml(std::string_view text, std::string_view source) {
  const Locator loc(source);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: not valid TOML: {}", source,
                                         e.source().begin.line, e.source().begin.column,
                                         e.description()));
  }
  return ReadScenario(loc, root);
}

Scenario LoadScenarioToml(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format("{}: cannot open the scenario file", path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw std::runtime_error(fmt::format("{}: cannot read the scenario file", path.string()));
  }
  return ParseScenarioToml(text.str(), path.string());
}

std::string ScenarioToToml(const Scenario& s) {
  std::string out;
  auto line = [&out](std::string_view key, const std::string& value) {
    out += fmt::format("{} = {}\n", key, value);
  };
  out += "# stepsynth scenario, every number in SI units (m, kg, s, rad, N).\n";
  line("name", Quoted(s.name));

  const Robot& r = s.robot;
  out += "\n[robot]\n";
  line("mass", Num(r.mass_kg));
  line("wheelbase", Num(r.wheelbase_m));
  line("wheel_radius", Num(r.wheel_radius_m));
  line("cog", fmt::format("[{}, {}]", Num(r.cog_x_m), Num(r.cog_y_m)));
  line("height", Num(r.body_height_m));
  if (r.inertia_kgm2) {
    line("inertia", Num(*r.inertia_kgm2));
  } else {
    out += fmt::format("# inertia: default uniform box M (L^2 + h^2) / 12 = {}\n",
                       Num(r.InertiaAboutCog()));
  }
  line("drive", Quoted(ToString(r.drive)));
  line("tire_friction", Num(r.tire_friction));

  const Slider& sl = s.slider;
  out += "\n[slider]\n";
  line("mass", Num(sl.mass_kg));
  line("stiffness", Num(sl.stiffness_npm));
  line("damping", Num(sl.damping_nspm));
  line("rail_friction", Num(sl.rail_friction));
  line("rest", Num(sl.rest_m));
  line("height", Num(sl.height_m));
  line("rail", fmt::format("[{}, {}]", Num(sl.rail_min_m), Num(sl.rail_max_m)));
  line("inertia", Num(sl.inertia_kgm2));
  line("locked", sl.locked ? "true" : "false");
  line("stop_restitution", Num(sl.stop_restitution));

  out += "\n[step]\n";
  line("height", Num(s.step.height_m));
  line("gap", Num(s.step.gap_m));

  out += "\n[profile]\n";
  line("start_speed", Num(s.start_speed_mps));
  std::string knots = "[\n";
  if (s.profile.knots().empty()) {
    // A default-constructed profile (no knots, a = 0) has no file form with
    // zero knots; one knot at a = 0 drives identically.
    knots += "  [0.0, 0.0],\n";
  }
  for (const AccelerationProfile::Knot& k : s.profile.knots()) {
    knots += fmt::format("  [{}, {}],\n", Num(k.time_s), Num(k.accel_mps2));
  }
  line("knots", knots + "]");

  const InitialState& in = s.initial;
  out += "\n[initial]\n";
  line("theta", Num(in.theta_rad));
  line("delta", Num(in.delta_m));
  line("theta_dot", Num(in.theta_dot_radps));
  line("delta_dot", Num(in.delta_dot_mps));

  const SimulationOptions& o = s.simulation;
  out += "\n[simulation]\n";
  line("model", Quoted(ToString(o.model)));
  line("integrator", Quoted(ToString(o.integrator)));
  line("method", Quoted(ToString(o.method)));
  line("rtol", Num(o.rtol));
  line("atol", Num(o.atol));
  line("max_step", Num(o.max_step_s));
  line("dt", Num(o.dt_s));
  line("duration", Num(o.duration_s));
  line("settle_time", Num(o.settle_time_s));
  line("tip_limit", Num(o.tip_limit_rad));
  line("nose_limit", Num(o.nose_limit_rad));
  line("sample_rate", Num(o.sample_rate_hz));
  line("impact", Quoted(ToString(o.impact)));
  line("traction_torque", Quoted(ToString(o.traction_torque)));
  line("friction_smoothing", Num(o.friction_smoothing_mps));
  line("max_events", fmt::format("{}", o.max_events));
  line("zeno_velocity", Num(o.zeno_velocity_mps));
  line("rest_pitch", Num(o.rest_pitch_rad));
  line("rest_pitch_rate", Num(o.rest_pitch_rate_radps));
  line("rest_slider_speed", Num(o.rest_slider_speed_mps));
  line("rest_slider_swing", Num(o.rest_slider_swing_m));

  const ThesisOptions& th = s.thesis;
  out += "\n[thesis]\n";
  line("tire_stiffness", Num(th.tire_stiffness_npm));
  line("tire_damping", Num(th.tire_damping_nspm));
  line("inertia", Quoted(ToString(th.inertia)));
  if (th.inertia_rear_kgm2) line("inertia_rear", Num(*th.inertia_rear_kgm2));
  if (th.inertia_front_kgm2) line("inertia_front", Num(*th.inertia_front_kgm2));
  if (th.pop_theta_rad) {
    line("pop_theta", Num(*th.pop_theta_rad));
  } else {
    out += "# pop_theta: default asin(step.height / robot.wheelbase)\n";
  }
  line("pop_tolerance", Num(th.pop_tolerance_rad));
  line("pop_rate", Num(th.pop_rate_radps));
  line("sign_deadband", Num(th.sign_deadband_mps));
  line("slider_in_inertia", th.slider_in_inertia ? "true" : "false");
  line("extra_inertia_term", th.extra_inertia_term ? "true" : "false");
  line("coriolis", th.coriolis ? "true" : "false");
  line("tire_compliance", th.tire_compliance ? "true" : "false");
  line("step_geometry", th.step_geometry ? "true" : "false");
  return out;
}

}  // namespace stepsynth
