#include "fuzz/entry_points.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/json_input.hpp"
#include "mujoco/mjcf_export.hpp"
#include "robust/shards.hpp"
#include "robust/summary.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "problems/report_payloads.hpp"
#include "problems/problem_spec.hpp"
#include "problems/questions.hpp"
#include "report/report_html.hpp"
#include "report/svg_plot.hpp"

namespace stepsynth::fuzz {
namespace {

namespace fs = std::filesystem;

/// A private directory holding copies of examples/*.toml and
/// examples/problems/*.toml, removed at exit; inputs go to its problems/.
class Sandbox {
 public:
  static const Sandbox& Get() {
    static const Sandbox sandbox;
    return sandbox;
  }
  fs::path problems() const { return dir_ / "problems"; }

 private:
  Sandbox() {
    std::string pattern = (fs::temp_directory_path() / "stepsynth_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("fuzz: mkdtemp failed");
    dir_ = pattern;
    const fs::path examples = fs::path(STEPSYNTH_SOURCE_DIR) / "examples";
    fs::create_directories(problems());
    for (const fs::path& sub : {fs::path(), fs::path("problems")}) {
      for (const auto& entry : fs::directory_iterator(examples / sub)) {
        if (entry.is_regular_file()) fs::copy_file(entry.path(), dir_ / sub / entry.path().filename());
      }
    }
    owner_ = ::getpid();
  }
  ~Sandbox() {
    std::error_code ec;
    if (::getpid() == owner_) fs::remove_all(dir_, ec);  // not from a forked child
  }
  fs::path dir_;
  pid_t owner_ = 0;
};

fs::path WriteInput(std::string_view data, const char* name) {
  const fs::path path = Sandbox::Get().problems() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw std::logic_error("fuzz: cannot write " + path.string());
  return path;
}

/// Runs `read`, letting through only the exceptions that are a reader's clean
/// rejection of bad input.
template <typename F>
void Cleanly(F&& read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

void ReadScenario(std::string_view data) {
  Cleanly([&] { (void)ParseScenarioToml(data, "fuzz.toml"); });
}

void ReadProblem(std::string_view data) {
  const fs::path path = WriteInput(data, "fuzz_problem.toml");
  Cleanly([&] { (void)problems::LoadProblemToml(path, problems::Question::kShortestSlider); });
  Cleanly([&] { (void)problems::LoadProblemToml(path, problems::Question::kMinAccel); });
}

void ReadDesigns(std::string_view data) {
  // A design given by a method (thesis_procedure = / synthesis = PROBLEM.toml)
  // runs that optimisation: a legitimate computation of minutes, not the
  // reader. Those keys are checked by tests/problems/questions_test.cpp. So
  // does [common] robustness_samples (up to 10^7 simulations per design;
  // tests/problems/compare_robustness_test.cpp checks the key).
  if (data.find("thesis_procedure") != std::string_view::npos || data.find("synthesis") != std::string_view::npos ||
      data.find("robustness_samples") != std::string_view::npos)
    return;
  const fs::path path = WriteInput(data, "fuzz_designs.toml");
  Cleanly([&] { (void)problems::LoadAndCompare(path.string()); });
}

void ReadReportPayload(std::string_view data) {
  Cleanly([&] {
    try {
      // As `stepsynth report` and `plot` read it: any JSON stepsynth writes.
      const nlohmann::json payload = problems::ReportPayloadOf(ParseJsonInput(data, "fuzz.json"), "fuzz.json");
      (void)PrepareReportPayload(payload);
      (void)ResultFigures(payload);
    } catch (const nlohmann::json::exception&) {
      // A key of the wrong type: the commands report it as bad input (exit 2).
    }
  });
}

void ReadShards(std::string_view data) {
  std::vector<std::string> texts(1);
  std::size_t start = 0;
  while (start <= data.size()) {
    const std::size_t end = data.find("\n---\n", start);
    texts.back() = std::string(data.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    texts.emplace_back();
    start = end + 5;
  }
  Cleanly([&] {
    const robust::MergedRun run = robust::MergeShards(texts, std::vector<std::string>(texts.size(), "fuzz.jsonl"));
    const nlohmann::json summary = robust::Summarize(run.header, run.records, run.worst_toml, false);
    (void)robust::SummaryText(summary, UnitSystem::kSi);
  });
}

void ExportMjcfNamed(std::string_view data) {
  static const Scenario climbing = LoadScenarioToml(fs::path(STEPSYNTH_SOURCE_DIR) / "examples" / "climbing.toml");
  Scenario s = climbing;
  s.name = std::string(data);
  try {
    const mujoco::MjcfExport out = mujoco::ExportMjcf(s);
    if (out.xml.find("<include") != std::string::npos) {
      std::fprintf(stderr, "fuzz mjcf: the scenario name wrote an <include>\n");
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz mjcf: the scenario name broke the model: %s\n", e.what());
    std::abort();
  }
}

EntryPoint EntryPointNamed(std::string_view target) {
  if (target == "scenario") return &ReadScenario;
  if (target == "problem") return &ReadProblem;
  if (target == "designs") return &ReadDesigns;
  if (target == "payload") return &ReadReportPayload;
  if (target == "merge") return &ReadShards;
  if (target == "mjcf") return &ExportMjcfNamed;
  return nullptr;
}

}  // namespace stepsynth::fuzz
