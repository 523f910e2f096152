// Hand-written SVG line plots (see svg_plot.hpp).
#include "report/svg_plot.hpp"
#include "report/xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "report/report_html.hpp"

namespace stepsynth {

namespace {

using nlohmann::json;

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b"};


std::string PhaseColor(const std::string& name) {
  const std::string base = name.substr(0, name.find('+'));
  static const std::map<std::string, std::string> colors = {
      {"BOTH_DOWN", "#e8e8e8"}, {"REAR_PIVOT", "#fde2c4"}, {"STRADDLE", "#d6ecd2"},
      {"FRONT_PIVOT", "#d9e4f5"}, {"AIRBORNE", "#f6d4e6"}, {"TOP", "#e6ddf3"}};
  const auto it = colors.find(base);
  return it == colors.end() ? "#f0f0f0" : it->second;
}

/// "Nice" tick positions covering [lo, hi].
std::vector<double> Ticks(double lo, double hi, int target = 6) {
  std::vector<double> out;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) { step = m * mag; break; }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return out;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v) { if (std::isfinite(v)) { lo = std::min(lo, v); hi = std::max(hi, v); } }
  void Finish() {
    if (!std::isfinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
    const double pad = 0.05 * (hi - lo);
    lo -= pad; hi += pad;
  }
};

std::string Num(double v) { return fmt::format("{:.5g}", v); }

/// The plot area (pixels) and the maps from data to it.
struct Frame {
  double left = 0, top = 0, w = 0, h = 0;
  Range xr, yr, y2r;
  double X(double v) const { return left + (v - xr.lo) / (xr.hi - xr.lo) * w; }
  double Y(double v, bool right_axis) const {
    const Range& q = right_axis ? y2r : yr;
    return top + h - (v - q.lo) / (q.hi - q.lo) * h;
  }
};

Frame MakeFrame(const SvgPlot& p) {
  Frame f;
  f.left = 70, f.top = 52;
  const double right = p.y2_label.empty() ? 20 : 70, bottom = 48;
  f.w = p.width - f.left - right, f.h = p.height - f.top - bottom;
  for (const SvgSeries& s : p.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      f.xr.Add(s.x[i]);
      (s.right_axis ? f.y2r : f.yr).Add(s.y[i]);
    }
  }
  f.xr.Finish(); f.yr.Finish(); f.y2r.Finish();
  return f;
}

/// Phase shading; returns the phase names shown, for the legend.
std::vector<std::string> AppendPhaseSpans(std::string& o, const Frame& f, const SvgPlot& p) {
  std::vector<std::string> phase_names;
  for (const SvgSpan& s : p.spans) {
    const double x0 = std::max(f.X(s.x0), f.left), x1 = std::min(f.X(s.x1), f.left + f.w);
    if (x1 <= x0) continue;
    o += fmt::format("<rect x=\"{:.2f}\" y=\"{}\" width=\"{:.2f}\" height=\"{}\" fill=\"{}\"/>\n", x0, f.top,
                     x1 - x0, f.h, PhaseColor(s.name));
    const std::string base = s.name.substr(0, s.name.find('+'));
    if (std::find(phase_names.begin(), phase_names.end(), base) == phase_names.end()) phase_names.push_back(base);
  }
  return phase_names;
}

/// Grid and ticks, the right axis, the zero line and the event markers.
void AppendGridAndAxes(std::string& o, const Frame& f, const SvgPlot& p) {
  const double left = f.left, top = f.top, w = f.w, h = f.h;
  for (double v : Ticks(f.xr.lo, f.xr.hi)) {
    o += fmt::format("<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#000\" stroke-opacity=\"0.08\"/>"
                     "<text x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
                     f.X(v), top, top + h, top + h + 16, Num(v));
  }
  for (double v : Ticks(f.yr.lo, f.yr.hi)) {
    o += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#000\" stroke-opacity=\"0.08\"/>"
                     "<text x=\"{3}\" y=\"{4:.2f}\" text-anchor=\"end\">{5}</text>\n",
                     left, left + w, f.Y(v, false), left - 6, f.Y(v, false) + 4, Num(v));
  }
  if (!p.y2_label.empty()) {
    for (double v : Ticks(f.y2r.lo, f.y2r.hi)) {
      o += fmt::format("<text x=\"{}\" y=\"{:.2f}\" text-anchor=\"start\">{}</text>\n", left + w + 6,
                       f.Y(v, true) + 4, Num(v));
    }
    o += fmt::format("<text transform=\"translate({},{}) rotate(90)\" text-anchor=\"middle\">{}</text>\n",
                     p.width - 14, top + h / 2, XmlEscape(p.y2_label));
  }
  if (f.yr.lo < 0 && f.yr.hi > 0) {
    o += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#555\" stroke-width=\"0.8\"/>\n",
                     left, left + w, f.Y(0, false), f.Y(0, false));
  }
  for (double m : p.markers) {
    if (m < f.xr.lo || m > f.xr.hi) continue;
    o += fmt::format("<line class=\"event\" x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#444\" "
                     "stroke-dasharray=\"4 3\" stroke-width=\"0.8\"/>\n",
                     f.X(m), top, top + h);
  }
}

void AppendSeries(std::string& o, const Frame& f, const SvgPlot& p) {
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const SvgSeries& s = p.series[k];
    const char* color = kColors[k % std::size(kColors)];
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.x[i])) { pen = false; continue; }
      d += fmt::format("{}{:.2f},{:.2f} ", pen ? "L" : "M", f.X(s.x[i]), f.Y(s.y[i], s.right_axis));
      pen = true;
    }
    o += fmt::format("<path class=\"series\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{} clip-path=\"url(#area)\"/>\n",
                     d, color, s.right_axis ? " stroke-dasharray=\"6 3\"" : "");
    if (s.points) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        if (i < s.hollow.size() && s.hollow[i]) {
          o += fmt::format("<circle class=\"hollow\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3.5\" fill=\"white\" stroke=\"{}\" "
                           "stroke-width=\"1.5\"/>\n",
                           f.X(s.x[i]), f.Y(s.y[i], s.right_axis), color);
          continue;
        }
        o += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"{}\"/>\n", f.X(s.x[i]),
                         f.Y(s.y[i], s.right_axis), color);
      }
    }
  }
}

/// Legend above the plot, right-aligned: the series, then the phases.
void AppendLegend(std::string& o, const Frame& f, const SvgPlot& p, const std::vector<std::string>& phase_names) {
  double lx = f.left + f.w;
  std::string legend;
  auto item = [&](const std::string& swatch, const std::string& label) {
    const double width = 18 + 7.2 * static_cast<double>(label.size()) + 12;
    lx -= width;
    legend += fmt::format("<g transform=\"translate({:.1f},{})\">{}<text x=\"18\" y=\"4\">{}</text></g>\n", lx,
                          f.top - 12, swatch, XmlEscape(label));
  };
  if (!p.hollow_note.empty()) {
    item("<circle class=\"legend-open\" cx=\"7\" cy=\"0\" r=\"3.5\" fill=\"white\" stroke=\"#333\" stroke-width=\"1.5\"/>", p.hollow_note);
  }
  for (auto it = phase_names.rbegin(); it != phase_names.rend(); ++it) {
    item(fmt::format("<rect x=\"0\" y=\"-5\" width=\"14\" height=\"10\" fill=\"{}\" stroke=\"#999\"/>", PhaseColor(*it)), *it);
  }
  if (p.series.size() > 1 || (!p.series.empty() && !p.series[0].label.empty())) {
    for (std::size_t k = p.series.size(); k-- > 0;) {
      item(fmt::format("<line x1=\"0\" x2=\"14\" y1=\"0\" y2=\"0\" stroke=\"{}\" stroke-width=\"2\"/>",
                       kColors[k % std::size(kColors)]),
           p.series[k].label);
    }
  }
  o += legend;
}

}  // namespace

std::string RenderSvgPlot(const SvgPlot& p) {
  const Frame f = MakeFrame(p);
  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"20\" font-size=\"14\" font-weight=\"bold\">{3}</text>\n",
      p.width, p.height, f.left, XmlEscape(p.title));
  o += fmt::format("<defs><clipPath id=\"area\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
                   f.left, f.top, f.w, f.h);
  const std::vector<std::string> phase_names = AppendPhaseSpans(o, f, p);
  AppendGridAndAxes(o, f, p);
  AppendSeries(o, f, p);
  o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n", f.left,
                   f.top, f.w, f.h);
  o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", f.left + f.w / 2, p.height - 10,
                   XmlEscape(p.x_label));
  o += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                   f.top + f.h / 2, XmlEscape(p.y_label));
  AppendLegend(o, f, p, phase_names);
  o += "</svg>\n";
  return o;
}


std::string RenderSvgBars(const SvgBars& c) {
  // Rows of 22 px under a title; labels in a left column sized to the longest.
  std::size_t longest = 4;
  for (const auto& [label, value] : c.bars) longest = std::max(longest, label.size());
  const double row = 22, top = 52, left = 16 + 7.0 * static_cast<double>(longest), right = 70;
  const double height = top + row * static_cast<double>(std::max<std::size_t>(1, c.bars.size())) + 44;
  const double w = c.width - left - right;
  double lo = 0, hi = 0;
  for (const auto& [label, value] : c.bars) {
    if (std::isfinite(value)) { lo = std::min(lo, value); hi = std::max(hi, value); }
  }
  if (hi - lo < 1e-12) hi = lo + 1;
  auto X = [&](double v) { return left + (v - lo) / (hi - lo) * w; };
  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"16\" y=\"20\" font-size=\"14\" font-weight=\"bold\">{2}</text>\n",
      c.width, height, XmlEscape(c.title));
  for (std::size_t i = 0; i < c.bars.size(); ++i) {
    const auto& [label, value] = c.bars[i];
    const double y = top + row * static_cast<double>(i);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 6, y + 15, XmlEscape(label));
    if (!std::isfinite(value)) continue;
    const double x0 = X(std::min(0.0, value)), x1 = X(std::max(0.0, value));
    o += fmt::format("<rect class=\"bar\" x=\"{:.2f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{:.1f}\" fill=\"{}\"/>"
                     "<text x=\"{:.2f}\" y=\"{:.1f}\">{}</text>\n",
                     x0, y + 3, std::max(x1 - x0, 0.5), row - 6, kColors[0], x1 + 4, y + 15, Num(value));
  }
  const double bottom = top + row * static_cast<double>(std::max<std::size_t>(1, c.bars.size()));
  o += fmt::format("<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#333\"/>\n", X(0), top - 4, bottom);
  for (double v : Ticks(lo, hi)) {
    o += fmt::format("<text x=\"{:.2f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", X(v), bottom + 16, Num(v));
  }
  o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n</svg>\n", left + w / 2,
                   height - 8, XmlEscape(c.value_label));
  return o;
}

namespace {

std::vector<double> Column(const json& traj, const char* name, double scale) {
  std::vector<double> out;
  if (!traj.contains(name)) return out;
  for (const json& v : traj[name]) {
    out.push_back(v.is_number() ? v.get<double>() * scale : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

std::string Label(const json& r, std::size_t i) {
  if (r.contains("label") && r["label"].is_string()) return r["label"].get<std::string>();
  if (r.contains("scenario") && r["scenario"].contains("name")) {
    return fmt::format("{} ({})", r["scenario"]["name"].get<std::string>(), r.value("outcome", "?"));
  }
  return fmt::format("design {}", i + 1);
}

/// theta.svg and delta.svg over one or more results (phases and events of the first).
void TimeFigures(const std::vector<const json*>& results, const std::string& what,
                 std::vector<std::pair<std::string, std::string>>& out) {
  struct Spec { const char* file; const char* column; const char* title; const char* unit; double scale; };
  const double kDeg = 180.0 / 3.14159265358979323846;
  for (const Spec& spec : {Spec{"theta.svg", "theta", "pitch theta", "theta, deg (positive nose-up)", kDeg},
                           Spec{"delta.svg", "delta", "slider deflection delta", "delta, mm (positive backwards)", 1000.0}}) {
    SvgPlot plot;
    plot.title = fmt::format("{}: {}", what, spec.title);
    plot.x_label = "t, s";
    plot.y_label = spec.unit;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const json& traj = (*results[i])["trajectory"];
      plot.series.push_back({results.size() > 1 ? Label(*results[i], i) : "", Column(traj, "t", 1.0),
                             Column(traj, spec.column, spec.scale), false, false, {}});
    }
    const json& first = *results.front();
    const json& traj = first["trajectory"];
    if (results.size() == 1 && traj.contains("phase")) {
      const std::vector<double> t = Column(traj, "t", 1.0);
      std::size_t start = 0;
      for (std::size_t i = 1; i <= t.size(); ++i) {
        if (i == t.size() || traj["phase"][i] != traj["phase"][start]) {
          plot.spans.push_back({t[start], t[std::min(i, t.size() - 1)], traj["phase"][start].get<std::string>()});
          start = i;
        }
      }
    }
    for (const json* r : results) {
      for (const json& e : (*r)["events"]) {
        if (e.contains("t") && e["t"].is_number()) plot.markers.push_back(e["t"].get<double>());
      }
    }
    out.emplace_back(spec.file, RenderSvgPlot(plot));
  }
}

double NumberAt(const json& pt, const char* key, double scale) {
  return pt.contains(key) && pt[key].is_number() ? pt[key].get<double>() * scale
                                                 : std::numeric_limits<double>::quiet_NaN();
}

/// frontier.svg of several sweeps (problems/frontier_curves.hpp): one curve
/// per sweep, its points in increasing step height; a point not verified, or
/// not confirmed by MuJoCo, drawn open.
std::string FrontierCurvesFigure(const json& payload) {
  const bool height = payload.value("objective", std::string("slider_height")) == "slider_height";
  SvgPlot plot;
  plot.title = payload.value("title", std::string("frontier"));
  plot.x_label = "step height H, mm";
  plot.y_label = height ? "lowest slider height b_y, mm" : "least peak acceleration, m/s^2";
  const json& curves = payload.at("curves");
  if (!curves.is_array() || curves.empty()) throw std::invalid_argument("plot: a sweep payload with no curves");
  bool any_hollow = false;
  for (const json& c : curves) {
    std::vector<json> points(c.at("frontier").begin(), c.at("frontier").end());
    std::stable_sort(points.begin(), points.end(), [](const json& a, const json& b) {
      return a.at("step_height").get<double>() < b.at("step_height").get<double>();
    });
    SvgSeries s{c.value("label", std::string("sweep")), {}, {}, true, false, {}};
    for (const json& pt : points) {
      s.x.push_back(NumberAt(pt, "step_height", 1000.0));
      s.y.push_back(height ? NumberAt(pt, "slider_height", 1000.0) : NumberAt(pt, "peak_accel", 1.0));
      const bool confirmed = pt.value("verified", false) && pt.contains("mujoco_confirmed") &&
                             pt["mujoco_confirmed"].is_boolean() && pt["mujoco_confirmed"].get<bool>();
      s.hollow.push_back(!confirmed);
      any_hollow = any_hollow || (!confirmed && std::isfinite(s.y.back()));
    }
    if (std::none_of(s.y.begin(), s.y.end(), [](double y) { return std::isfinite(y); })) s.label += ": none found";
    plot.series.push_back(std::move(s));
  }
  if (any_hollow) plot.hollow_note = "open: not verified or not confirmed by MuJoCo";
  return RenderSvgPlot(plot);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ResultFigures(const json& payload) {
  const std::string kind = ReportKind(payload);
  std::vector<std::pair<std::string, std::string>> out;
  auto need = [&](const json& r) {
    if (!r.is_object() || !r.contains("trajectory") || !r["trajectory"].contains("t") || !r.contains("events")) {
      throw std::invalid_argument("plot: a result without trajectory or events");
    }
    return &r;
  };
  if (kind == "simulate") {
    const std::string name = payload.contains("scenario") ? payload["scenario"].value("name", "result") : "result";
    TimeFigures({need(payload)}, fmt::format("{} ({})", name, payload.value("outcome", "?")), out);
  } else if (kind == "compare") {
    std::vector<const json*> results;
    for (const json& r : payload.at("results")) results.push_back(need(r));
    if (results.empty()) throw std::invalid_argument("plot: compare payload with no results");
    TimeFigures(results, "compare", out);
  } else if (kind == "sweep" && payload.contains("curves")) {
    out.emplace_back("frontier.svg", FrontierCurvesFigure(payload));
  } else if (kind == "sweep") {
    SvgPlot plot;
    plot.title = "frontier: what it takes to climb a step";
    plot.x_label = "step height H, mm";
    plot.y_label = "lowest slider height b_y, mm";
    plot.y2_label = "least peak acceleration, m/s^2";
    SvgSeries height{"lowest slider height", {}, {}, true, false, {}};
    SvgSeries accel{"least peak acceleration", {}, {}, true, true, {}};
    std::vector<json> points(payload.at("frontier").begin(), payload.at("frontier").end());
    std::stable_sort(points.begin(), points.end(), [](const json& a, const json& b) {
      return a.at("step_height").get<double>() < b.at("step_height").get<double>();
    });
    auto num = [](const json& pt, const char* key, double scale) {
      return pt.contains(key) && pt[key].is_number() ? pt[key].get<double>() * scale
                                                     : std::numeric_limits<double>::quiet_NaN();
    };
    for (const json& pt : points) {
      const double h = num(pt, "step_height", 1000.0);
      height.x.push_back(h); height.y.push_back(num(pt, "slider_height", 1000.0));
      accel.x.push_back(h); accel.y.push_back(num(pt, "peak_accel", 1.0));
    }
    plot.series = {height, accel};
    out.emplace_back("frontier.svg", RenderSvgPlot(plot));
  } else if (kind == "robustness") {
    // The summary holds no per-sample margins, only counts and quantiles:
    // the histogram is of outcomes.
    SvgBars outcomes;
    const long samples = payload.value("samples", 0L);
    outcomes.title = fmt::format("{}: outcomes of {} samples, P(climbed) = {:.3f}", payload.value("scenario", std::string("robustness")),
                                 samples, payload.value("probability", 0.0));
    outcomes.value_label = "samples";
    for (const auto& [name, count] : payload.at("outcomes").items()) {
      outcomes.bars.emplace_back(name, count.is_number() ? count.get<double>() : std::numeric_limits<double>::quiet_NaN());
    }
    out.emplace_back("outcomes.svg", RenderSvgBars(outcomes));
    if (payload.contains("sensitivity") && payload["sensitivity"].is_array() && !payload["sensitivity"].empty()) {
      SvgBars sens;
      sens.title = "sensitivity: Spearman rank correlation with the climb margin";
      sens.value_label = "rank correlation (1: a larger input, a larger margin)";
      for (const json& e : payload["sensitivity"]) {
        const json& v = e.contains("spearman_climb_margin") ? e["spearman_climb_margin"] : json(nullptr);
        sens.bars.emplace_back(e.value("parameter", std::string("?")),
                               v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
      }
      out.emplace_back("sensitivity.svg", RenderSvgBars(sens));
    }
  } else if (kind == "sensitivities") {
    // One bar chart per margin with a gradient: how far each key moves it
    // across the key's range (|d margin / d key| x range ranks the keys).
    for (const auto& [margin, o] : payload.at("outputs").items()) {
      if (margin.rfind("event.", 0) == 0 || margin.rfind("end", 0) == 0 || o.value("unknown", false)) continue;
      SvgBars bars;
      bars.title = fmt::format("{} = {:.4g} {}: change across each key's range", margin, o.value("value", 0.0),
                               o.value("unit", std::string()));
      bars.value_label = fmt::format("d {} / d key x range, {}", margin, o.value("unit", std::string()));
      for (const json& k : payload.at("keys")) {
        const json& g = o.at("gradient").contains(k.at("key").get<std::string>()) ? o.at("gradient")[k.at("key").get<std::string>()] : json(nullptr);
        bars.bars.emplace_back(k.at("key").get<std::string>(), g.is_number() ? g.get<double>() * k.at("range").get<double>()
                                                                              : std::numeric_limits<double>::quiet_NaN());
      }
      out.emplace_back(fmt::format("sensitivity_{}.svg", margin), RenderSvgBars(bars));
    }
  } else if (kind == "reliability") {
    // FORM's design point: each input's alpha, signed (alpha^2 is its share of beta^2).
    SvgBars bars;
    bars.title = fmt::format("{}: FORM design point, beta = {:.4g}", payload.value("scenario", std::string("scenario")),
                             payload.at("beta").is_number() ? payload["beta"].get<double>() : std::numeric_limits<double>::quiet_NaN());
    bars.value_label = "alpha (> 0: raising the input leads to failure; alpha^2 its share of beta^2)";
    for (const json& x : payload.at("inputs")) {
      const json& a = x.contains("alpha") ? x["alpha"] : json(nullptr);
      bars.bars.emplace_back(x.at("name").get<std::string>(), a.is_number() ? a.get<double>() : std::numeric_limits<double>::quiet_NaN());
    }
    out.emplace_back("reliability.svg", RenderSvgBars(bars));
  } else if (kind == "crosscheck") {
    const json& m = payload.at("mujoco");
    const json& r = payload.at("rigid");
    if (!m.contains("trajectory") || !m["trajectory"].is_object() || !m["trajectory"].contains("t")) {
      throw std::invalid_argument("plot: a crosscheck without MuJoCo's trajectory");
    }
    json run = {{"trajectory", m["trajectory"]}, {"events", json::array()}};
    // The rigid model's event times (an object of named times) as markers.
    if (r.contains("events") && r["events"].is_object()) {
      for (const auto& [name, t] : r["events"].items()) {
        if (t.is_number()) run["events"].push_back({{"t", t}, {"kind", name}});
      }
    }
    TimeFigures({&run}, fmt::format("{}: MuJoCo {} (stepsynth {}; its events dashed)", payload.value("scenario_name", std::string("crosscheck")),
                                    m.value("outcome", "?"), r.value("outcome", "?")), out);
  } else {  // optimise
    SvgPlot plot;
    const std::string objective = payload.value("objective_name", std::string("objective"));
    plot.title = "convergence";
    plot.x_label = "evaluation";
    plot.y_label = objective;
    plot.y2_label = "worst constraint (>= 0 feasible)";
    // An answer's history carries the best so far (optimize/history.hpp):
    // convergence is drawn as best so far against evaluations; an older
    // history without it is drawn point by point.
    const json& history = payload.at("history");
    const bool best_so_far = !history.empty() && history[0].is_object() && history[0].contains("best_worst_constraint");
    SvgSeries obj{best_so_far ? "best feasible " + objective : objective, {}, {}, true, false, {}};
    SvgSeries worst{best_so_far ? "best worst constraint" : "worst constraint", {}, {}, true, true, {}};
    std::size_t i = 0;
    for (const json& h : history) {
      const double e = h.contains("evaluation") && h["evaluation"].is_number() ? h["evaluation"].get<double>()
                                                                              : static_cast<double>(i);
      auto num = [&](const char* key) {
        return h.contains(key) && h[key].is_number() ? h[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
      };
      obj.x.push_back(e); obj.y.push_back(num(best_so_far ? "best_objective" : "objective"));
      worst.x.push_back(e); worst.y.push_back(num(best_so_far ? "best_worst_constraint" : "worst_constraint"));
      ++i;
    }
    plot.series = {obj, worst};
    out.emplace_back("convergence.svg", RenderSvgPlot(plot));
    std::vector<const json*> results;
    if (payload.contains("designs")) {
      for (const json& d : payload["designs"]) {
        if (d.contains("result") && d["result"].is_object()) {
          json const* r = need(d["result"]);
          results.push_back(r);
        }
      }
    }
    if (!results.empty()) TimeFigures(results, "designs", out);
  }
  return out;
}

}  // namespace stepsynth
