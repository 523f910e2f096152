// The data a report embeds, checked against the result JSON it was made from
// (trajectory, events, margins, peaks, scenario), the thinning rules, the
// payload kinds and their validation, script safety and self-containment.
#include "report/report_html.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace stepsynth {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The result JSON of an example, simulated once per test binary.
const json& ExampleResult(const std::string& name) {
  static std::map<std::string, json> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scenario s = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name + ".toml");
    it = cache.emplace(name, ResultToJson(Simulate(s), s)).first;
  }
  return it->second;
}

json SimulatePayload(const std::string& name) {
  json p = ExampleResult(name);
  p["kind"] = "simulate";
  return p;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

/// Embedded vs original result: exact where the header promises exactness,
/// 6 significant digits elsewhere.
void ExpectEmbeddedMatches(const json& embedded, const json& original) {
  for (const char* key : {"outcome", "message", "end_time", "margins", "peaks", "events", "solver", "scenario",
                          "stepsynth_version"}) {
    EXPECT_EQ(embedded.at(key), original.at(key)) << key;
  }
  const json& te = embedded.at("trajectory");
  const json& to = original.at("trajectory");
  ASSERT_EQ(te.size(), to.size());
  const std::size_t n = to.at("t").size();
  for (const auto& [name, column] : to.items()) {
    ASSERT_EQ(te.at(name).size(), n) << name;
    if (name == "t" || name == "phase") {
      EXPECT_EQ(te.at(name), column) << name;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const json& a = te[name][i];
      const json& b = column[i];
      if (b.is_null()) {
        EXPECT_TRUE(a.is_null()) << name << "[" << i << "]";
        continue;
      }
      const double x = a.get<double>(), y = b.get<double>();
      EXPECT_LE(std::abs(x - y), 5e-6 * std::abs(y) + 1e-300) << name << "[" << i << "]: " << x << " vs " << y;
    }
  }
}

TEST(ReportHtml, SimulateReportEmbedsTheResult) {
  for (const char* name : {"climbing", "thesis_final"}) {
    SCOPED_TRACE(name);
    const json payload = SimulatePayload(name);
    const std::string html = RenderReportHtml(payload);
    const json embedded = ExtractReportPayload(html);
    EXPECT_EQ(embedded.at("kind"), "simulate");
    EXPECT_FALSE(embedded.contains("report_samples"));  // 200 Hz for a few seconds: not thinned
    ExpectEmbeddedMatches(embedded, payload);
    EXPECT_LT(html.size(), 2u * 1024 * 1024);
  }
}

TEST(ReportHtml, ExactWhenDigitsIsZero) {
  const json payload = SimulatePayload("climbing");
  ReportOptions exact;
  exact.digits = 0;
  const json embedded = ExtractReportPayload(RenderReportHtml(payload, exact));
  EXPECT_EQ(embedded.at("trajectory"), payload.at("trajectory"));
}

TEST(ReportHtml, PlainResultReadsAsSimulate) {
  const json& result = ExampleResult("climbing");
  EXPECT_EQ(ReportKind(result), "simulate");
  EXPECT_EQ(ExtractReportPayload(RenderReportHtml(result)).at("kind"), "simulate");
}

TEST(ReportHtml, SelfContained) {
  const std::string html = RenderReportHtml(SimulatePayload("thesis_final"));
  // Nothing loaded from elsewhere: no src/href attributes, imports or remote urls in CSS.
  EXPECT_EQ(Count(html, " src="), 0u);
  EXPECT_EQ(Count(html, "<link"), 0u);
  EXPECT_EQ(Count(html, "@import"), 0u);
  EXPECT_EQ(Count(html, "url(http"), 0u);
  EXPECT_NE(html.find("Content-Security-Policy"), std::string::npos);
  // Exactly the page's two scripts (payload, code) and one style element.
  EXPECT_EQ(Count(html, "</script>"), 2u);
  EXPECT_EQ(Count(html, "</style>"), 1u);
  EXPECT_NE(html.find("uPlot"), std::string::npos);  // the vendored library is inlined
}

TEST(ReportHtml, ScriptSafeAgainstHostileText) {
  json payload = SimulatePayload("climbing");
  payload["title"] = "</script><script>alert(1)</script> & <b>";
  payload["scenario"]["name"] = "a</script>b";
  const std::string html = RenderReportHtml(payload);
  EXPECT_EQ(Count(html, "</script>"), 2u);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  const json embedded = ExtractReportPayload(html);
  EXPECT_EQ(embedded.at("title"), payload.at("title"));
  EXPECT_EQ(embedded.at("scenario").at("name"), "a</script>b");
  EXPECT_NE(html.find("<title>&lt;/script&gt;"), std::string::npos);
}

/// A long synthetic trajectory: 20000 samples, phases changing, events between samples.
json LongResult() {
  json r = ExampleResult("climbing");
  const std::size_t n = 20000;
  json traj = json::object();
  for (const auto& [name, column] : r["trajectory"].items()) traj[name] = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 3.0 * static_cast<double>(i) / (n - 1);
    for (auto& [name, column] : traj.items()) {
      if (name == "phase") column.push_back(t < 0.5 ? "BOTH_DOWN" : t < 1.234 ? "REAR_PIVOT" : "STRADDLE");
      else if (name == "t") column.push_back(t);
      else column.push_back(std::sin(t * 7.0) + 0.1234567891234);
    }
  }
  r["trajectory"] = traj;
  r["events"] = json::array({{{"t", 0.5}, {"kind", "front_liftoff"}, {"from", "BOTH_DOWN"}, {"to", "REAR_PIVOT"}, {"energy_loss", 0.0}},
                             {{"t", 2.00001}, {"kind", "made_up"}, {"from", "STRADDLE"}, {"to", "STRADDLE"}, {"energy_loss", 0.1}}});
  return r;
}

TEST(ReportHtml, ThinsLongTrajectoriesKeepingPhasesAndEvents) {
  json payload = LongResult();
  payload["kind"] = "simulate";
  ReportOptions options;
  options.max_samples = 500;
  const json embedded = PrepareReportPayload(payload, options);
  const json& te = embedded.at("trajectory");
  const std::size_t m = te.at("t").size();
  EXPECT_LE(m, 510u);
  EXPECT_GE(m, 490u);
  EXPECT_EQ(embedded.at("report_samples").at("original"), 20000);
  EXPECT_EQ(embedded.at("report_samples").at("embedded"), m);
  EXPECT_EQ(embedded.at("events"), payload.at("events"));  // events exact
  const json& to = payload.at("trajectory");
  EXPECT_EQ(te["t"].front(), to["t"].front());
  EXPECT_EQ(te["t"].back(), to["t"].back());
  // Each phase change is there with the samples on both sides of it.
  std::size_t changes = 0;
  for (std::size_t i = 1; i < m; ++i) {
    if (te["phase"][i] != te["phase"][i - 1]) {
      ++changes;
      const double t0 = te["t"][i - 1].get<double>(), t1 = te["t"][i].get<double>();
      EXPECT_LT(t1 - t0, 3.0 / 19999 * 1.01) << "the samples around a phase change are adjacent originals";
    }
  }
  EXPECT_EQ(changes, 2u);
  // The samples bracketing each event time are kept.
  for (double te_event : {0.5, 2.00001}) {
    bool before = false, after = false;
    for (const json& t : te["t"]) {
      const double v = t.get<double>();
      before = before || (v < te_event && te_event - v < 3.0 / 19999);
      after = after || (v >= te_event && v - te_event < 3.0 / 19999);
    }
    EXPECT_TRUE(before && after) << te_event;
  }
  // Columns stay aligned: every embedded row is an original row.
  for (std::size_t i = 0; i < m; i += 37) {
    const double t = te["t"][i].get<double>();
    const std::size_t k = static_cast<std::size_t>(std::llround(t / 3.0 * 19999));
    EXPECT_EQ(to["t"][k].get<double>(), t);
    EXPECT_NEAR(te["theta"][i].get<double>(), to["theta"][k].get<double>(), 1e-5);
    EXPECT_EQ(te["phase"][i], to["phase"][k]);
  }
}

TEST(ReportHtml, ManyResultsShareTheSampleBudget) {
  json sweep = {{"kind", "sweep"}, {"frontier", json::array()}};
  for (int i = 0; i < 30; ++i) {
    sweep["frontier"].push_back({{"step_height", 0.03 + 0.001 * i}, {"slider_height", 0.2}, {"peak_accel", 6.0},
                                 {"result", ExampleResult("thesis_final")}});
  }
  const std::string html = RenderReportHtml(sweep);
  EXPECT_LT(html.size(), 2u * 1024 * 1024) << "30 climbs";
  const json embedded = ExtractReportPayload(html);
  ASSERT_EQ(embedded["frontier"].size(), 30u);
  for (const json& pt : embedded["frontier"]) {
    EXPECT_EQ(pt["result"]["events"], ExampleResult("thesis_final")["events"]);
  }
}

TEST(ReportHtml, EveryKindRenders) {
  const json a = ExampleResult("climbing"), b = ExampleResult("thesis_final");
  const json compare = {{"kind", "compare"}, {"results", {a, b}}, {"requirements", {{"climb_margin", 0.002}}}};
  const json sweep = {{"kind", "sweep"},
                      {"frontier", {{{"step_height", 0.04}, {"slider_height", 0.2}, {"peak_accel", 6.9}, {"result", a}},
                                    {{"step_height", 0.05}, {"slider_height", nullptr}, {"peak_accel", nullptr}}}}};
  const json optimise = {
      {"kind", "optimize"},  // the American spelling is accepted
      {"history", {{{"evaluation", 0}, {"objective", 0.3}, {"worst_constraint", -0.01}},
                   {{"evaluation", 1}, {"objective", 0.25}, {"worst_constraint", 0.0}}}},
      {"designs", {{{"label", "best"}, {"result", a},
                    {"variables", {{{"name", "slider.height"}, {"unit", "m"}, {"initial", 0.3}, {"value", 0.25}}}},
                    {"constraints", {{{"name", "climb_margin"}, {"value", 0.0}}}}}}}};
  for (const json& p : {compare, sweep, optimise}) {
    const json e = ExtractReportPayload(RenderReportHtml(p));
    EXPECT_EQ(e.at("kind"), p.at("kind") == "optimize" ? "optimise" : p.at("kind"));
  }
  const json ec = ExtractReportPayload(RenderReportHtml(compare));
  ExpectEmbeddedMatches(ec["results"][0], a);
  ExpectEmbeddedMatches(ec["results"][1], b);
  ExpectEmbeddedMatches(ExtractReportPayload(RenderReportHtml(sweep))["frontier"][0]["result"], a);
  ExpectEmbeddedMatches(ExtractReportPayload(RenderReportHtml(optimise))["designs"][0]["result"], a);
}

TEST(ReportHtml, CrosscheckRendersBothVerdicts) {
  // The shape of `stepsynth crosscheck --json` (mujoco/crosscheck.hpp), trimmed.
  const json verdict = {{"outcome", "climbed"}, {"message", "at rest"}, {"end_time", 3.86},
                        {"events", {{"front_liftoff", 0.13}, {"front_on_top", 0.369}, {"rear_liftoff", 0.369},
                                    {"rear_on_top", nullptr}}},
                        {"peaks", {{"theta_max", 0.27}}}, {"margins", {{"climb_margin", 0.0024}}}};
  json mujoco = verdict;
  mujoco["outcome"] = "flipped_forward";
  mujoco["trajectory"] = {{"t", {0.0, 0.005}}, {"theta", {0.0, 0.01}}, {"speed", {0.1, 0.11}}};
  const json cc = {{"kind", "crosscheck"}, {"scenario_name", "climbing"}, {"same_outcome", false},
                   {"stepsynth_model", "rigid"}, {"rigid", verdict}, {"mujoco", mujoco}};
  const std::string html = RenderReportHtml(cc);
  const json e = ExtractReportPayload(html);
  EXPECT_EQ(e.at("kind"), "crosscheck");
  EXPECT_EQ(e.at("mujoco").at("outcome"), "flipped_forward");
  EXPECT_EQ(e.at("rigid").at("events").at("rear_liftoff"), 0.369);
  EXPECT_NE(html.find("crosscheckView"), std::string::npos);  // the page's view of this kind
  json no_mujoco = cc;
  no_mujoco.erase("mujoco");
  try {
    RenderReportHtml(no_mujoco);
    ADD_FAILURE() << "a crosscheck without its MuJoCo verdict rendered";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("\"mujoco\""), std::string::npos) << err.what();
  }
}

TEST(ReportHtml, SensitivitiesRenderTheirRankedTable) {
  // The shape of `stepsynth sensitivities --json` (commands/sensitivity_run.hpp), trimmed.
  const json s = {{"kind", "sensitivities"},
                  {"outcome", "climbed"},
                  {"keys", {{{"key", "step.gap"}, {"value", 0.3825}, {"unit", "m"}, {"range", 0.0765}},
                            {{"key", "slider.mass"}, {"value", 1.2}, {"unit", "kg"}, {"range", 0.24}}}},
                  {"outputs", {{"climb_margin", {{"value", 0.0024}, {"unit", "m"},
                                                 {"gradient", {{"step.gap", -0.11}, {"slider.mass", 0.004}}}}},
                               {"tip_margin", {{"value", 1.13}, {"unit", "rad"}, {"unknown", true},
                                               {"gradient", {{"step.gap", nullptr}, {"slider.mass", nullptr}}}}}}},
                  {"event_sequence", {{{"index", 0}, {"name", "front_liftoff"}, {"t", 0.13}}}},
                  {"warnings", json::array()}};
  const std::string html = RenderReportHtml(s);
  const json e = ExtractReportPayload(html);
  EXPECT_EQ(e.at("kind"), "sensitivities");
  EXPECT_EQ(e.at("outputs"), s.at("outputs"));
  EXPECT_NE(html.find("sensitivitiesView"), std::string::npos);  // the page's view of this kind
  for (const char* key : {"keys", "outputs"}) {
    json bad = s;
    bad.erase(key);
    try {
      RenderReportHtml(bad);
      ADD_FAILURE() << "a sensitivities payload without " << key << " rendered";
    } catch (const std::invalid_argument& err) {
      EXPECT_NE(std::string(err.what()).find(key), std::string::npos) << err.what();
    }
  }
  json no_gradient = s;
  no_gradient["outputs"]["climb_margin"].erase("gradient");
  EXPECT_THROW(RenderReportHtml(no_gradient), std::invalid_argument);
}

TEST(ReportHtml, RejectsMalformedPayloads) {
  const json a = ExampleResult("climbing");
  json no_traj = a;
  no_traj.erase("trajectory");
  json ragged = a;
  ragged["trajectory"]["theta"].erase(0);
  for (const json& bad : {json::array(), json{{"kind", "nope"}}, json{{"kind", "compare"}},
                          json{{"kind", "compare"}, {"results", json::array()}},
                          json{{"kind", "compare"}, {"results", {no_traj}}},
                          json{{"kind", "sweep"}, {"frontier", {{{"slider_height", 0.1}}}}},
                          json{{"kind", "optimise"}, {"history", {1, 2}}}, json{{"no", "kind"}}, ragged}) {
    EXPECT_THROW(RenderReportHtml(bad), std::invalid_argument) << bad.dump().substr(0, 80);
  }
}

TEST(ReportHtml, EveryScenarioKeyHasAUnitInThePage) {
  const std::string units = ReadText(fs::path(STEPSYNTH_SOURCE_DIR) / "report/web/format.js");
  const json scenario = ScenarioToJson(Scenario{});
  for (const auto& [table, value] : scenario.items()) {
    if (value.is_object()) {
      for (const auto& [key, v] : value.items()) {
        EXPECT_NE(units.find("\"" + table + "." + key + "\":"), std::string::npos)
            << table << "." << key << " has no unit in report/web/format.js SCENARIO_UNITS";
      }
    } else {
      EXPECT_NE(units.find("\"" + table + "\":"), std::string::npos) << table;
    }
  }
}

int RunCommand(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReportCli, SimulateWritesTheReportOfItsJson) {
  const fs::path dir = fs::temp_directory_path() / "stepsynth_report_cli_test";
  fs::remove_all(dir);
  const std::string cli = STEPSYNTH_CLI;
  const std::string scenario = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  ASSERT_EQ(RunCommand(cli + " simulate " + scenario + " --json " + (dir / "r.json").string() + " --report " +
                (dir / "sub/r.html").string() + " > /dev/null"),
            0);
  const json result = json::parse(ReadText(dir / "r.json"));
  const json embedded = ExtractReportPayload(ReadText(dir / "sub/r.html"));
  EXPECT_EQ(embedded.at("kind"), "simulate");
  ExpectEmbeddedMatches(embedded, result);

  // `stepsynth report` renders a payload file the same way.
  ASSERT_EQ(RunCommand(cli + " report " + (dir / "r.json").string() + " -o " + (dir / "again.html").string() + " > /dev/null"), 0);
  ExpectEmbeddedMatches(ExtractReportPayload(ReadText(dir / "again.html")), result);

  // Bad input: the same file twice, or a payload that is not one; nothing written.
  EXPECT_EQ(RunCommand(cli + " simulate " + scenario + " --json " + (dir / "x.html").string() + " --report " +
                (dir / "x.html").string() + " 2> /dev/null"),
            2);
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  std::ofstream(dir / "bad.json") << R"({"kind": "compare"})";
  EXPECT_EQ(RunCommand(cli + " report " + (dir / "bad.json").string() + " -o " + (dir / "bad.html").string() + " 2> /dev/null"), 2);
  EXPECT_FALSE(fs::exists(dir / "bad.html"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stepsynth
