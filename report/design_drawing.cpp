#include "report/design_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "io/unit_system.hpp"
#include "report/xml_escape.hpp"

namespace stepsynth {

namespace {

using nlohmann::json;

double Number(const json& scenario, const char* table, const char* key, int index = -1) {
  const json* v = nullptr;
  if (scenario.is_object() && scenario.contains(table) && scenario[table].is_object() && scenario[table].contains(key)) {
    v = &scenario[table][key];
    if (index >= 0) v = v->is_array() && v->size() > static_cast<std::size_t>(index) ? &(*v)[index] : nullptr;
  }
  if (!v || !v->is_number() || !std::isfinite(v->get<double>())) {
    throw std::invalid_argument(fmt::format("drawing: scenario.{}.{}{} is not a number", table, key,
                                            index >= 0 ? fmt::format("[{}]", index) : ""));
  }
  return v->get<double>();
}

/// Body-frame metres to pixels: x to the right, z up; `scale` px per metre.
struct Canvas {
  double x0 = 0, z_top = 0, scale = 1;
  std::string out;
  double X(double x) const { return (x - x0) * scale; }
  double Y(double z) const { return (z_top - z) * scale; }
  void Line(double x1, double z1, double x2, double z2, const char* cls, const char* extra = "") {
    out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" class=\"{}\" {}/>\n", X(x1), Y(z1), X(x2),
                       Y(z2), cls, extra);
  }
  void Text(double x, double z, const std::string& s, const char* cls, const char* anchor = "middle", double dx = 0,
            double dy = 0) {
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\" class=\"{}\">{}</text>\n", X(x) + dx, Y(z) + dy,
                       anchor, cls, XmlEscape(s));
  }
  /// A dimension line with arrows at both ends and its label above (or below).
  void HDim(double x1, double x2, double z, const std::string& label, bool below = false) {
    Line(x1, z, x2, z, "dim", "marker-start=\"url(#a)\" marker-end=\"url(#a)\"");
    Text((x1 + x2) / 2, z, label, "key", "middle", 0, below ? 15 : -5);
  }
  void VDim(double x, double z1, double z2, const std::string& label, bool left = false) {
    Line(x, z1, x, z2, "dim", "marker-start=\"url(#a)\" marker-end=\"url(#a)\"");
    Text(x, (z1 + z2) / 2, label, "key", left ? "end" : "start", left ? -5 : 5, 4);
  }
  void Witness(double x1, double z1, double x2, double z2) { Line(x1, z1, x2, z2, "dim", "stroke-dasharray=\"2 3\""); }
};

}  // namespace

std::string DesignDrawingSvg(const json& s, UnitSystem u) {
  const double L = Number(s, "robot", "wheelbase"), r = Number(s, "robot", "wheel_radius");
  const double ax = Number(s, "robot", "cog", 0), ay = Number(s, "robot", "cog", 1);
  const double h = s["robot"].contains("height") && s["robot"]["height"].is_number() ? s["robot"]["height"].get<double>() : 2 * ay;
  const double rest = Number(s, "slider", "rest"), by = Number(s, "slider", "height");
  const double rail0 = Number(s, "slider", "rail", 0), rail1 = Number(s, "slider", "rail", 1);
  // The rail through (rest, by) at its inclination phi (0 when the echo has
  // none): its stops at rail positions rail0, rail1 along (cos phi, sin phi).
  const double phi = s["slider"].contains("inclination") && s["slider"]["inclination"].is_number()
                         ? s["slider"]["inclination"].get<double>()
                         : 0.0;
  const double cp = std::cos(phi), sp = std::sin(phi);
  // rail * cos + rest * (1 - cos): exactly rail0 and by for a horizontal rail.
  const double rail0_x = rail0 * cp + rest * (1.0 - cp), rail0_z = by + (rail0 - rest) * sp;
  const double rail1_x = rail1 * cp + rest * (1.0 - cp), rail1_z = by + (rail1 - rest) * sp;
  const double H = Number(s, "step", "height"), gap = Number(s, "step", "gap");
  const std::string name = s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>() : "design";
  auto len = [u](double m) { return ShowLength(m, u); };

  // A long approach would shrink the robot to a dot: past 1.5 wheelbases the
  // gap is drawn shortened, behind a break in the ground.
  const double drawn_gap = std::min(gap, 1.5 * L);
  const bool shortened = drawn_gap < gap;
  const double riser = L + r + drawn_gap;
  const double ground = -r;
  const double left = std::min({rail0_x, -r, 0.0}) - 0.55 * L;  // room for the height dimension and labels
  const double right = std::max({rail1_x, riser + 1.1 * L, L + r}) + 0.15 * L;
  const double top = std::max({by, rail0_z, rail1_z, h, ay, H + ground}) + 0.6 * L;  // the rail dimension and the title
  const double bottom = ground - 0.35 * L;
  const double width_px = 960;
  Canvas c;
  c.x0 = left;
  c.z_top = top;
  c.scale = width_px / (right - left);
  const double height_px = (top - bottom) * c.scale + 24;

  c.out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n"
      "<title>{2}: dimensions of the design</title>\n"
      "<defs><marker id=\"a\" viewBox=\"0 0 10 10\" refX=\"5\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
      "orient=\"auto-start-reverse\"><path d=\"M0,2 L5,5 L0,8\" fill=\"none\" stroke=\"#b03030\"/></marker></defs>\n"
      "<style>.g{{stroke:#555;stroke-width:2;fill:none}}.body{{stroke:#333;stroke-width:1.5;fill:#dfe8f3}}"
      ".wheel{{stroke:#222;stroke-width:2;fill:#f4f4f4}}.axis{{stroke:#2a6;stroke-width:1;stroke-dasharray:6 4}}"
      ".rail{{stroke:#555;stroke-width:4}}.dim{{stroke:#b03030;stroke-width:1.1;fill:none}}.key{{fill:#b03030}}"
      ".note{{fill:#333;font-size:11px}}.step{{fill:#d9d2c3;stroke:#555;stroke-width:1.5}}</style>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width_px, height_px, XmlEscape(name));
  c.Text(left, top, fmt::format("{}: the design at t = 0 (body frame: origin at the rear axle, x along the axle line)", name),
         "note", "start", 8, 16);

  // Ground, step, break.
  c.Line(left + 0.05 * L, ground, riser, ground, "g");
  c.out += fmt::format("<path d=\"M{0:.1f},{1:.1f} L{0:.1f},{2:.1f} L{3:.1f},{2:.1f} L{3:.1f},{1:.1f} Z\" class=\"step\"/>\n",
                       c.X(riser), c.Y(ground), c.Y(ground + H), c.X(right - 0.05 * L));
  if (shortened) {  // two slanted strokes across the ground
    const double xb = c.X(L + r + 0.5 * drawn_gap), yb = c.Y(ground);
    c.out += fmt::format("<path d=\"M{:.1f},{:.1f} l8,-16 M{:.1f},{:.1f} l8,-16\" class=\"g\"/>\n", xb - 9, yb + 8, xb + 1, yb + 8);
  }
  // Body box, mast, rail and its stops, slider at rest.
  c.out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" class=\"body\" opacity=\"0.8\"/>\n",
                       c.X(0), c.Y(h), L * c.scale, h * c.scale);
  c.Line(L / 2, std::min(h, by), L / 2, by, "g");
  c.Line(rail0_x, rail0_z, rail1_x, rail1_z, "rail");
  for (auto [x, z] : {std::pair{rail0_x, rail0_z}, std::pair{rail1_x, rail1_z}})  // stops across the rail
    c.Line(x + 0.04 * L * sp, z - 0.04 * L * cp, x - 0.04 * L * sp, z + 0.04 * L * cp, "g");
  const double block = 0.09 * L;
  c.out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f0c040\" stroke=\"#222\"/>\n",
                       c.X(rest - block), c.Y(by + 0.6 * block), 2 * block * c.scale, 1.2 * block * c.scale);
  // Wheels, axle line, COG.
  for (double x : {0.0, L}) {
    c.out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" class=\"wheel\"/><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"#222\"/>\n",
                         c.X(x), c.Y(0), r * c.scale, c.X(x), c.Y(0));
  }
  c.Line(-r - 0.1 * L, 0, L + r + 0.1 * L, 0, "axis");
  c.out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"white\" stroke=\"#222\"/>"
                       "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2\" fill=\"#222\"/>\n",
                       c.X(ax), c.Y(ay), c.X(ax), c.Y(ay));

  // Dimensions.
  c.HDim(0, L, ground - 0.12 * L, "wheelbase " + len(L), true);
  c.Line(0, 0, -r * 0.707, -r * 0.707, "dim", "marker-end=\"url(#a)\"");
  c.Text(-r * 0.75, -r * 0.75, "wheel radius " + len(r), "key", "end", -4, 4);
  c.HDim(0, ax, ay, "a_x " + len(ax));
  c.VDim(ax, 0, ay, "a_y " + len(ay));
  c.Text(ax, ay, "base COG", "note", "start", 8, 14);
  c.VDim(-r - 0.2 * L, 0, h, "height " + len(h), true);
  c.HDim(0, rest, by + 0.14 * L, "slider rest " + len(rest));
  c.Witness(rest, by + 0.14 * L, rest, by);
  c.Witness(0, by + 0.14 * L, 0, 0);
  c.VDim(rest + block + 0.12 * L, 0, by, "slider height " + len(by));
  const double rail_dim_z = std::max({by, rail0_z, rail1_z}) + 0.3 * L;
  c.HDim(rail0_x, rail1_x, rail_dim_z,
         phi == 0.0 ? fmt::format("rail {} to {}", len(rail0), len(rail1))
                    : fmt::format("rail {} to {} along it, inclined {:.3g} deg", len(rail0), len(rail1),
                                  phi * 180.0 / std::numbers::pi));
  c.Witness(rail0_x, rail_dim_z, rail0_x, rail0_z);
  c.Witness(rail1_x, rail_dim_z, rail1_x, rail1_z);
  c.HDim(L + r, riser, ground + 0.08 * L, "step gap " + len(gap) + (shortened ? " (not to scale)" : ""));
  c.Witness(L + r, 0, L + r, ground + 0.08 * L);
  if (H > 0) c.VDim(riser + 0.25 * L, ground, ground + H, "step height " + len(H));
  c.out += "</svg>\n";
  return c.out;
}

}  // namespace stepsynth
