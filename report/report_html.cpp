// The HTML report writer (schema and embedding rules in report_html.hpp).
#include "report/report_html.hpp"
#include "report/xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/json_input.hpp"
#include "report/design_drawing.hpp"
#include "report/report_assets.hpp"

namespace stepsynth {

namespace {

using nlohmann::json;

[[noreturn]] void Bad(const std::string& what) {
  throw std::invalid_argument("report payload: " + what);
}

/// Checks that `r` (at `where`) is a result object the page can draw.
void CheckResult(const json& r, const std::string& where) {
  if (!r.is_object()) Bad(where + " is not an object");
  for (const char* key : {"outcome", "margins", "events", "scenario", "trajectory"}) {
    if (!r.contains(key)) Bad(fmt::format("{} has no \"{}\"", where, key));
  }
  if (!r["events"].is_array()) Bad(where + ".events is not an array");
  const json& traj = r["trajectory"];
  if (!traj.is_object() || !traj.contains("t") || !traj["t"].is_array()) {
    Bad(where + ".trajectory has no \"t\" column");
  }
  const std::size_t n = traj["t"].size();
  for (const auto& [name, column] : traj.items()) {
    if (!column.is_array() || column.size() != n) {
      Bad(fmt::format("{}.trajectory.{} is not an array of {} values", where, name, n));
    }
  }
}

double Round(double v, int digits) {
  if (digits <= 0 || !std::isfinite(v) || v == 0.0) return v;
  return std::strtod(fmt::format("{:.{}g}", v, digits).c_str(), nullptr);
}

/// Thins and rounds one result's trajectory in place.
void ShrinkResult(json& r, std::size_t max_samples, int digits) {
  json& traj = r["trajectory"];
  const std::size_t n = traj["t"].size();
  const std::vector<std::size_t> keep = ThinTrajectoryIndices(traj, r["events"], max_samples);
  const bool thinned = keep.size() != n;
  for (auto& [name, column] : traj.items()) {
    const bool exact = name == "t" || name == "phase";
    json out = json::array();
    for (std::size_t i : keep) {
      const json& v = column[i];
      out.push_back(!exact && v.is_number() ? json(Round(v.get<double>(), digits)) : v);
    }
    column = std::move(out);
  }
  if (thinned) r["report_samples"] = {{"original", n}, {"embedded", keep.size()}};
}

/// Every result a payload holds, as pointers into it.
std::vector<json*> Results(json& p, const std::string& kind) {
  std::vector<json*> out;
  if (kind == "simulate") {
    out.push_back(&p);
  } else if (kind == "compare") {
    for (json& r : p["results"]) out.push_back(&r);
  } else if (kind == "sweep") {
    auto points_of = [&](json& frontier) {
      for (json& point : frontier) {
        if (point.contains("result") && !point["result"].is_null()) out.push_back(&point["result"]);
      }
    };
    if (p.contains("curves")) {
      for (json& c : p["curves"]) points_of(c["frontier"]);
    } else {
      points_of(p["frontier"]);
    }
  } else if (kind == "optimise") {
    for (json& d : p["designs"]) {
      if (d.contains("result") && !d["result"].is_null()) out.push_back(&d["result"]);
    }
  }
  return out;
}

void CheckPayload(const json& p, const std::string& kind) {
  auto array_of = [&](const char* key) -> const json& {
    if (!p.contains(key) || !p[key].is_array() || p[key].empty()) {
      Bad(fmt::format("kind \"{}\" needs a non-empty array \"{}\"", kind, key));
    }
    return p[key];
  };
  if (kind == "simulate") {
    CheckResult(p, "the result");
  } else if (kind == "compare") {
    const json& results = array_of("results");
    for (std::size_t i = 0; i < results.size(); ++i) CheckResult(results[i], fmt::format("results[{}]", i));
  } else if (kind == "sweep") {
    auto check_points = [](const json& frontier, const std::string& where) {
      for (std::size_t i = 0; i < frontier.size(); ++i) {
        const json& pt = frontier[i];
        if (!pt.is_object() || !pt.contains("step_height") || !pt["step_height"].is_number()) {
          Bad(fmt::format("{}[{}] has no numeric \"step_height\"", where, i));
        }
        if (pt.contains("result") && !pt["result"].is_null()) {
          CheckResult(pt["result"], fmt::format("{}[{}].result", where, i));
        }
      }
    };
    if (p.contains("curves")) {  // several sweeps (problems/frontier_curves.hpp)
      const json& curves = array_of("curves");
      for (std::size_t c = 0; c < curves.size(); ++c) {
        const json& curve = curves[c];
        if (!curve.is_object() || !curve.contains("label") || !curve["label"].is_string() || !curve.contains("frontier") ||
            !curve["frontier"].is_array() || curve["frontier"].empty()) {
          Bad(fmt::format("curves[{}] needs a string \"label\" and a non-empty array \"frontier\"", c));
        }
        check_points(curve["frontier"], fmt::format("curves[{}].frontier", c));
      }
    } else {
      check_points(array_of("frontier"), "frontier");
    }
  } else if (kind == "crosscheck") {
    // mujoco/crosscheck.hpp: both verdicts side by side.
    for (const char* side : {"rigid", "mujoco"}) {
      if (!p.contains(side) || !p[side].is_object() || !p[side].contains("outcome")) {
        Bad(fmt::format("kind \"crosscheck\" needs an object \"{}\" with an \"outcome\"", side));
      }
    }
  } else if (kind == "robustness") {
    // robust/summary.hpp: the page needs the probability and the outcomes.
    for (const char* key : {"probability", "wilson95", "outcomes", "samples"}) {
      if (!p.contains(key)) Bad(fmt::format("kind \"robustness\" needs \"{}\"", key));
    }
  } else if (kind == "sensitivities") {
    // commands/sensitivity_run.hpp: the keys and each output's gradient by them.
    if (!p.contains("keys") || !p["keys"].is_array()) Bad("kind \"sensitivities\" needs an array \"keys\"");
    for (std::size_t i = 0; i < p["keys"].size(); ++i) {
      const json& k = p["keys"][i];
      if (!k.is_object() || !k.contains("key") || !k["key"].is_string() || !k.contains("range") || !k["range"].is_number())
        Bad(fmt::format("keys[{}] needs a string \"key\" and a numeric \"range\"", i));
    }
    if (!p.contains("outputs") || !p["outputs"].is_object()) Bad("kind \"sensitivities\" needs an object \"outputs\"");
    for (const auto& [name, o] : p["outputs"].items()) {
      if (!o.is_object() || !o.contains("gradient") || !o["gradient"].is_object())
        Bad(fmt::format("outputs.{} needs an object \"gradient\"", name));
    }
  } else if (kind == "reliability") {
    // commands/reliability_run.hpp: the index and the design point's inputs.
    for (const char* key : {"beta", "failure_probability", "inputs"}) {
      if (!p.contains(key)) Bad(fmt::format("kind \"reliability\" needs \"{}\"", key));
    }
    if (!p["inputs"].is_array()) Bad("kind \"reliability\" needs an array \"inputs\"");
    for (std::size_t i = 0; i < p["inputs"].size(); ++i) {
      const json& x = p["inputs"][i];
      if (!x.is_object() || !x.contains("name") || !x["name"].is_string())
        Bad(fmt::format("inputs[{}] needs a string \"name\"", i));
    }
  } else if (kind == "optimise") {
    const json& history = array_of("history");
    for (std::size_t i = 0; i < history.size(); ++i) {
      if (!history[i].is_object()) Bad(fmt::format("history[{}] is not an object", i));
    }
    if (p.contains("designs")) {
      if (!p["designs"].is_array()) Bad("\"designs\" is not an array");
      for (std::size_t i = 0; i < p["designs"].size(); ++i) {
        const json& d = p["designs"][i];
        if (!d.is_object()) Bad(fmt::format("designs[{}] is not an object", i));
        if (d.contains("result") && !d["result"].is_null()) {
          CheckResult(d["result"], fmt::format("designs[{}].result", i));
        }
        for (const char* key : {"variables", "constraints"}) {
          if (d.contains(key) && !d[key].is_array()) Bad(fmt::format("designs[{}].{} is not an array", i, key));
        }
      }
    }
  }
}

/// JSON text that is safe inside a <script> element: '<' only occurs inside
/// JSON strings, where \u003c means the same.
std::string ScriptSafeJson(const json& j) {
  const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (char ch : text) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

/// Inlined script text must not close its element early.
std::string ScriptSafe(std::string_view js) {
  std::string out(js);
  for (std::size_t pos = 0; (pos = out.find("</", pos)) != std::string::npos; pos += 3) {
    out.replace(pos, 2, "<\\/");
  }
  return out;
}

std::string DefaultTitle(const json& p, const std::string& kind) {
  if (p.contains("title") && p["title"].is_string()) return p["title"].get<std::string>();
  std::string name;
  if (kind == "simulate" && p.contains("scenario") && p["scenario"].contains("name")) {
    name = p["scenario"]["name"].get<std::string>();
  }
  return name.empty() ? fmt::format("stepsynth {} report", kind) : fmt::format("stepsynth: {}", name);
}

/// The template with each marker replaced once, in one pass over the template
/// (so a marker inside the replacement text is left alone).
std::string FillTemplate(std::string_view tpl,
                         const std::vector<std::pair<std::string_view, std::string>>& fills) {
  std::string out;
  std::size_t pos = 0;
  std::vector<bool> used(fills.size(), false);
  while (pos < tpl.size()) {
    const std::size_t at = tpl.find("@@", pos);
    if (at == std::string_view::npos) break;
    bool matched = false;
    for (std::size_t i = 0; i < fills.size(); ++i) {
      if (tpl.substr(at).starts_with(fills[i].first)) {
        out.append(tpl.substr(pos, at - pos)).append(fills[i].second);
        pos = at + fills[i].first.size();
        used[i] = matched = true;
        break;
      }
    }
    if (!matched) {
      out.append(tpl.substr(pos, at + 2 - pos));
      pos = at + 2;
    }
  }
  out.append(tpl.substr(std::min(pos, tpl.size())));
  for (std::size_t i = 0; i < fills.size(); ++i) {
    if (!used[i]) throw std::logic_error(fmt::format("report template lacks {}", fills[i].first));
  }
  return out;
}

constexpr std::string_view kPayloadOpen = "<script id=\"stepsynth-payload\" type=\"application/json\">";

}  // namespace

std::string ReportKind(const json& payload) {
  if (!payload.is_object()) Bad("not a JSON object");
  if (!payload.contains("kind")) {
    if (payload.contains("outcome")) return "simulate";
    Bad("no \"kind\" (one of simulate, compare, sweep, optimise, robustness, crosscheck, sensitivities, reliability)");
  }
  if (!payload["kind"].is_string()) Bad("\"kind\" is not a string");
  const std::string kind = payload["kind"].get<std::string>();
  if (kind == "optimize") return "optimise";
  if (kind != "simulate" && kind != "compare" && kind != "sweep" && kind != "optimise" &&
      kind != "robustness" && kind != "crosscheck" && kind != "sensitivities" && kind != "reliability") {
    Bad(fmt::format("unknown kind \"{}\" (one of simulate, compare, sweep, optimise, robustness, crosscheck, "
                    "sensitivities, reliability)",
                    kind));
  }
  return kind;
}

std::vector<std::size_t> ThinTrajectoryIndices(const json& trajectory, const json& events,
                                               std::size_t max_samples) {
  const json& t = trajectory.at("t");
  const std::size_t n = t.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  if (n <= max_samples || n <= 2) return all;

  std::set<std::size_t> keep = {0, n - 1};
  if (trajectory.contains("phase")) {
    const json& phase = trajectory["phase"];
    for (std::size_t i = 1; i < n; ++i) {
      if (phase[i] != phase[i - 1]) {
        keep.insert(i - 1);
        keep.insert(i);
      }
    }
  }
  // The samples at (or nearest before and after) each event time.
  for (const json& e : events) {
    if (!e.contains("t") || !e["t"].is_number()) continue;
    const double te = e["t"].get<double>();
    std::size_t lo = 0, hi = n;  // first sample with t >= te
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      const bool before = t[mid].is_number() && t[mid].get<double>() < te;
      if (before) lo = mid + 1; else hi = mid;
    }
    if (lo < n) keep.insert(lo);
    if (lo > 0) keep.insert(lo - 1);
  }
  if (keep.size() < max_samples) {
    const std::size_t budget = max_samples - keep.size();
    const double stride = static_cast<double>(n - 1) / static_cast<double>(budget + 1);
    for (std::size_t k = 1; k <= budget; ++k) {
      keep.insert(static_cast<std::size_t>(std::llround(static_cast<double>(k) * stride)));
    }
  }
  return {keep.begin(), keep.end()};
}

json PrepareReportPayload(const json& payload, const ReportOptions& options) {
  const std::string kind = ReportKind(payload);
  CheckPayload(payload, kind);
  json p = payload;
  p["kind"] = kind;
  std::vector<json*> results = Results(p, kind);
  const std::size_t share = results.empty() ? options.max_samples
                                            : std::max<std::size_t>(300, options.total_samples / results.size());
  const std::size_t cap = std::min(options.max_samples, share);
  for (json* r : results) {
    ShrinkResult(*r, cap, options.digits);
    try {
      (*r)["drawing"] = DesignDrawingSvg((*r)["scenario"], UnitSystem::kSi);
    } catch (const std::invalid_argument&) {
      // A hand-made result without the robot's geometry: the page shows no drawing.
    }
  }
  return p;
}

std::string RenderReportHtml(const json& payload, const ReportOptions& options) {
  const json p = PrepareReportPayload(payload, options);
  const std::string kind = p["kind"].get<std::string>();
  namespace a = report_assets;

  std::string style;
  style.append(a::kUplotCss).append("\n").append(a::kStyleCss);
  std::string script;
  for (std::string_view part : {a::kUplotJs, a::kFormatJs, a::kAnimationJs, a::kPlotsJs, a::kCompareJs, a::kAppJs}) {
    script.append(part).append("\n;\n");
  }

  std::string html = FillTemplate(a::kTemplateHtml, {{"@@TITLE@@", XmlEscape(DefaultTitle(p, kind))},
                                                     {"@@STYLE@@", ScriptSafe(style)},
                                                     {"@@PAYLOAD@@", ScriptSafeJson(p)},
                                                     {"@@SCRIPT@@", ScriptSafe(script)}});
  return html;
}

void WriteReportHtml(const std::filesystem::path& path, const json& payload, const ReportOptions& options) {
  const std::string html = RenderReportHtml(payload, options);
  const std::filesystem::path parent = path.parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  WriteFileAtomically(path, html);
}

json ExtractReportPayload(std::string_view html) {
  const std::size_t open = html.find(kPayloadOpen);
  if (open == std::string_view::npos) Bad("the page embeds no payload");
  const std::size_t begin = open + kPayloadOpen.size();
  const std::size_t end = html.find("</script>", begin);
  if (end == std::string_view::npos) Bad("the payload element is not closed");
  return ParseJsonInput(html.substr(begin, end - begin), "the report's payload");
}

}  // namespace stepsynth
