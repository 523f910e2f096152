#include "problems/compare_gap_sweep.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sim/batch_simulator.hpp"
#include "problems/questions.hpp"

namespace stepsynth::problems {

std::vector<double> GapSweepSpec::Gaps() const {
  std::vector<double> gaps;
  if (!enabled()) return gaps;
  // i step from `from`, not repeated additions: no drift over a long grid.
  for (long i = 0;; ++i) {
    const double g = from_m + static_cast<double>(i) * step_m;
    if (g > to_m + 1e-9 * step_m) break;
    gaps.push_back(g);
  }
  return gaps;
}

GapSweepSpec ReadGapSweep(const Section& common) {
  GapSweepSpec spec;
  const toml::node* node = common.Find("gap_sweep");
  if (!node) return spec;
  const std::string key = common.Key("gap_sweep");
  const Locator& loc = common.locator();
  const toml::array* a = node->as_array();
  if (!a || a->size() != 3)
    loc.Fail(node, key + ": expected [from, to, step], three lengths (e.g. [\"0.3 m\", \"1.2 m\", \"5 mm\"])");
  spec.from_m = QuantityOf(loc, *a->get(0), Dimension::kLength, key + "[0]");
  spec.to_m = QuantityOf(loc, *a->get(1), Dimension::kLength, key + "[1]");
  spec.step_m = QuantityOf(loc, *a->get(2), Dimension::kLength, key + "[2]");
  if (!(spec.from_m >= 0.0 && spec.to_m >= spec.from_m))
    loc.Fail(node, fmt::format("{} = [{:g}, {:g}, ...] m: need 0 <= from <= to", key, spec.from_m, spec.to_m));
  if (!(spec.step_m > 0.0))
    loc.Fail(a->get(2), fmt::format("{}[2] = {:g} m: the step must be > 0", key, spec.step_m));
  const double points = std::floor((spec.to_m - spec.from_m) / spec.step_m) + 1.0;
  if (!(points <= static_cast<double>(kMaxGapSweepPoints)))
    loc.Fail(node, fmt::format("{}: {:.0f} gaps, more than {}: take a larger step", key, points, kMaxGapSweepPoints));
  return spec;
}

std::optional<GapRange> GapSweep::Widest() const {
  std::optional<GapRange> best;
  for (const GapRange& r : climbs)
    if (!best || r.Width() > best->Width()) best = r;
  return best;
}

GapSweep SweepStartGap(const Scenario& design, const GapSweepSpec& spec, int threads) {
  GapSweep s;
  s.gaps_m = spec.Gaps();
  std::vector<Scenario> runs(s.gaps_m.size(), design);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].step.gap_m = s.gaps_m[i];
    runs[i].simulation.sample_rate_hz = 0.0;  // outcomes only
    FieldError error;
    if (!IsValid(runs[i], &error))
      throw std::invalid_argument(fmt::format("common.gap_sweep: design '{}' at the start gap {:g} m: {}", design.name,
                                              s.gaps_m[i], error.message));
  }
  BatchOptions batch;
  batch.threads = threads;
  const std::vector<Result> results = SimulateBatch(runs, batch);
  for (std::size_t i = 0; i < results.size(); ++i) {
    s.outcomes.push_back(results[i].outcome);
    if (!results[i].Climbed()) continue;
    ++s.climbed;
    const bool continues = i > 0 && results[i - 1].Climbed();
    if (continues) s.climbs.back().to_m = s.gaps_m[i];
    else s.climbs.push_back({s.gaps_m[i], s.gaps_m[i]});
  }
  return s;
}

void AddGapSweeps(std::span<ComparedDesign> designs, const GapSweepSpec& spec) {
  if (!spec.enabled()) return;
  for (ComparedDesign& d : designs) d.gap_sweep = SweepStartGap(d.scenario, spec);
}

std::string GapRangesText(const GapSweep& sweep) {
  if (sweep.climbs.empty()) return "none";
  std::string out;
  for (const GapRange& r : sweep.climbs) {
    if (!out.empty()) out += ", ";
    out += r.from_m == r.to_m ? fmt::format("{:.3f}", r.from_m) : fmt::format("{:.3f}-{:.3f}", r.from_m, r.to_m);
  }
  return out + " m";
}

std::string GapSweepTable(const std::vector<ComparedDesign>& designs) {
  const GapSweep* first = nullptr;
  for (const ComparedDesign& d : designs)
    if (d.gap_sweep && !first) first = &*d.gap_sweep;
  if (!first || first->gaps_m.empty()) return "";
  const double step = first->gaps_m.size() > 1 ? first->gaps_m[1] - first->gaps_m[0] : 0.0;
  std::string out = fmt::format(
      "\nstart gaps that climb (gap_sweep {:.3f} to {:.3f} m, step {:.1f} mm; the same grid for every design):\n",
      first->gaps_m.front(), first->gaps_m.back(), step * 1e3);
  out += fmt::format("{:34s} {:>9s}  {:40s} {:>12s} {:>10s}  {}\n", "design", "its gap", "climbs at", "widest [mm]",
                     "climbed", "elsewhere");
  for (const ComparedDesign& d : designs) {
    if (!d.gap_sweep) continue;
    const GapSweep& s = *d.gap_sweep;
    std::map<std::string, int> elsewhere;
    for (Outcome o : s.outcomes)
      if (o != Outcome::kClimbed) ++elsewhere[ToString(o)];
    std::string others;
    for (const auto& [name, n] : elsewhere) others += fmt::format("{}{} {}", others.empty() ? "" : ", ", name, n);
    const std::optional<GapRange> w = s.Widest();
    out += fmt::format("{:34.34s} {:>7.4f} m  {:40s} {:>12s} {:>10s}  {}\n", d.name, d.scenario.step.gap_m,
                       GapRangesText(s), w ? fmt::format("{:.1f}", w->Width() * 1e3) : "-",
                       fmt::format("{} of {}", s.climbed, s.gaps_m.size()), others);
  }
  return out;
}

nlohmann::json GapSweepToJson(const GapSweep& sweep) {
  nlohmann::json climbs = nlohmann::json::array(), outcomes = nlohmann::json::array();
  for (const GapRange& r : sweep.climbs) climbs.push_back({r.from_m, r.to_m});
  for (Outcome o : sweep.outcomes) outcomes.push_back(ToString(o));
  const std::optional<GapRange> w = sweep.Widest();
  return {{"climbs", climbs},
          {"widest", w ? nlohmann::json{w->from_m, w->to_m} : nlohmann::json(nullptr)},
          {"climbed", sweep.climbed},
          {"gaps", sweep.gaps_m},
          {"outcomes", outcomes}};
}

}  // namespace stepsynth::problems
