#include "robust/summary.hpp"

#include <algorithm>
#include <tuple>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/scenario/scenario_json.hpp"
#include "core/version.hpp"
#include "io/digest.hpp"
#include "io/unit_system.hpp"
#include "robust/robust_margin.hpp"
#include "robust/statistics.hpp"

namespace stepsynth::robust {

namespace {

using nlohmann::json;

/// The margins of Margins, in the order of core/sim/result.hpp.
struct MarginField {
  const char* name;
  double Margins::*member;
};
constexpr MarginField kMarginFields[] = {
    {"climb_margin", &Margins::climb_margin_m},   {"front_clearance", &Margins::front_clearance_m},
    {"rear_clearance", &Margins::rear_clearance_m}, {"tip_margin", &Margins::tip_margin_rad},
    {"nose_margin", &Margins::nose_margin_rad},   {"travel_margin", &Margins::travel_margin_m},
    {"traction_margin", &Margins::traction_margin}};

json DistributionToJson(const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::kUniform:
      return {{"kind", "uniform"}, {"lower", d.lower}, {"upper", d.upper}};
    case Distribution::Kind::kNormal:
      return {{"kind", "normal"}, {"mean", d.mean}, {"sd", d.sd},
              {"lower", NumberToJson(d.lower)}, {"upper", NumberToJson(d.upper)}};
    case Distribution::Kind::kDiscrete:
      return {{"kind", "discrete"}, {"values", d.values}};
  }
  return {};
}

json Quantiles(std::vector<double> v) {
  std::erase_if(v, [](double x) { return std::isnan(x); });
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  long finite = 0;
  for (double x : v) {
    if (std::isfinite(x)) sum += x, ++finite;
  }
  json q = {{"count", v.size()}, {"mean", finite > 0 ? sum / finite : std::nan("")}};
  for (const auto& [key, p] : {std::pair{"min", 0.0}, {"q05", 0.05}, {"q25", 0.25}, {"q50", 0.5},
                               {"q75", 0.75}, {"q95", 0.95}, {"max", 1.0}}) {
    q[key] = SortedQuantile(v, p);
  }
  return q;
}

json Sensitivity(const json& header, std::span<const SampleRecord> valid) {
  std::vector<double> margin, climbed;
  for (const SampleRecord& r : valid) {
    // A NaN margin ranks as the lowest: it belongs to no climb.
    const double m = r.margins.climb_margin_m;
    margin.push_back(std::isnan(m) ? -std::numeric_limits<double>::infinity() : m);
    climbed.push_back(r.climbed ? 1.0 : 0.0);
  }
  json out = json::array();
  const std::size_t n = header["parameters"].size();
  for (std::size_t p = 0; p < n; ++p) {
    std::vector<double> x;
    for (const SampleRecord& r : valid) x.push_back(r.values[p]);
    out.push_back({{"parameter", header["parameters"][p]["name"]},
                   {"spearman_climb_margin", SpearmanCorrelation(x, margin)},
                   {"spearman_climbed", SpearmanCorrelation(x, climbed)}});
  }
  std::stable_sort(out.begin(), out.end(), [](const json& a, const json& b) {
    return std::fabs(a["spearman_climb_margin"].get<double>()) >
           std::fabs(b["spearman_climb_margin"].get<double>());
  });
  return out;
}

/// Cell edges over the values of parameter p: `bins` equal cells over the
/// range, or, for a discrete input with at most `bins` values, one cell per
/// value (edges half-way between neighbours).
std::vector<double> Edges(std::span<const SampleRecord> records, std::size_t p, int bins, bool discrete) {
  std::vector<double> v;
  for (const SampleRecord& r : records) v.push_back(r.values[p]);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  std::vector<double> e;
  if (discrete && static_cast<int>(v.size()) <= bins) {
    const double pad = v.size() > 1 ? 0.5 * (v[1] - v[0]) : 0.5;
    e.push_back(v.front() - pad);
    for (std::size_t i = 1; i < v.size(); ++i) e.push_back(0.5 * (v[i - 1] + v[i]));
    e.push_back(v.back() + (v.size() > 1 ? 0.5 * (v.back() - v[v.size() - 2]) : 0.5));
    return e;
  }
  const double lo = v.front();
  const double hi = lo < v.back() ? v.back() : lo + 1.0;  // a constant input: one populated cell
  for (int i = 0; i <= bins; ++i) e.push_back(lo + (hi - lo) * i / bins);
  return e;
}

int Bin(const std::vector<double>& edges, double v) {
  const int cells = static_cast<int>(edges.size()) - 1;
  const auto it = std::upper_bound(edges.begin(), edges.end(), v);
  return std::clamp(static_cast<int>(it - edges.begin()) - 1, 0, cells - 1);
}

json OutcomeMap(const json& header, std::span<const SampleRecord> records, const json& sensitivity) {
  const json& params = header["parameters"];
  std::vector<std::string> names = header["map_inputs"].get<std::vector<std::string>>();
  for (std::size_t i = 0; names.size() < 2 && i < sensitivity.size(); ++i) {
    const std::string n = sensitivity[i]["parameter"];
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  if (names.size() < 2 || records.empty()) return nullptr;
  auto index_of = [&](const std::string& n) {
    for (std::size_t p = 0; p < params.size(); ++p) {
      if (params[p]["name"] == n) return p;
    }
    throw std::invalid_argument(fmt::format("--map: no uncertain parameter '{}'", n));
  };
  const std::size_t px = index_of(names[0]), py = index_of(names[1]);
  const int bins = header["map_bins"];
  auto discrete = [&](std::size_t p) { return params[p]["distribution"]["kind"] == "discrete"; };
  const auto ex = Edges(records, px, bins, discrete(px)), ey = Edges(records, py, bins, discrete(py));
  std::vector<std::vector<long>> count(ex.size() - 1, std::vector<long>(ey.size() - 1, 0)), climbed = count;
  for (const SampleRecord& r : records) {
    const int ix = Bin(ex, r.values[px]), iy = Bin(ey, r.values[py]);
    ++count[ix][iy];
    if (r.climbed) ++climbed[ix][iy];
  }
  return {{"x", names[0]}, {"y", names[1]}, {"x_edges", ex}, {"y_edges", ey},
          {"samples", count}, {"climbed", climbed}};
}

}  // namespace

json NumberToJson(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double NumberFromJson(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  throw std::invalid_argument(fmt::format("expected a number, got {}", j.dump()));
}

json MarginsToJson(const Margins& m) {
  json j = json::object();
  for (const MarginField& f : kMarginFields) j[f.name] = NumberToJson(m.*f.member);
  return j;
}

Margins MarginsFromJson(const json& j) {
  Margins m;
  for (const MarginField& f : kMarginFields) m.*f.member = NumberFromJson(j.at(f.name));
  return m;
}

json MakeRunHeader(const SampleSpace& space, const Scenario& nominal, const Result& nominal_result,
                   std::uint64_t seed, long samples, const SummaryOptions& options) {
  json params = json::array();
  for (const Parameter& p : space.parameters()) {
    // Values and nominal are SI in `unit`; a fraction-mode distribution is of
    // plain fractions of the nominal.
    json entry = {{"name", p.name}, {"key", KeyOf(p.target)}, {"unit", SiUnit(DimensionOf(p.target))},
                  {"mode", ToString(p.mode)}, {"nominal", p.nominal},
                  {"distribution", DistributionToJson(p.distribution)}};
    if (p.target == Target::kImpactLaw) {
      json labels = json::array();
      for (ImpactModel m : ImpactLaws()) labels.push_back(ToString(m));
      entry["labels"] = labels;  // the value is an index into these
    }
    params.push_back(std::move(entry));
  }
  // The digest of everything the samples depend on: the whole effective
  // scenario (a different duration under the same name is another run) and
  // the uncertainty set as sampled.
  const std::string digest =
      DigestHex(Fnv1a64(params.dump(), Fnv1a64(ScenarioToJson(nominal).dump())));
  return {{"scenario", nominal.name},
          {"digest", digest},
          {"seed", seed},
          {"samples", samples},
          {"parameters", params},
          {"nominal", {{"outcome", ToString(nominal_result.outcome)},
                       {"climbed", nominal_result.Climbed()},
                       {"margins", MarginsToJson(nominal_result.margins)}}},
          {"worst_count", options.worst_count},
          {"map_inputs", options.map_inputs},
          {"map_bins", options.map_bins}};
}

std::vector<long> WorstIndices(std::span<const SampleRecord> records, long count) {
  // Failures first, then climbs; within each, by climb margin (an unknown
  // margin as 0), ties by index. SampleScore orders the same way between
  // failures and climbs but scores every failure alike.
  std::vector<std::tuple<bool, double, long>> ranked;
  for (const SampleRecord& r : records) {
    // An invalid sample has no run to reproduce: it is listed apart.
    const double m = r.margins.climb_margin_m;
    if (r.valid) ranked.emplace_back(r.climbed, std::isnan(m) ? 0.0 : m, r.index);
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<long> out;
  for (std::size_t i = 0; i < ranked.size() && static_cast<long>(i) < count; ++i) {
    out.push_back(std::get<2>(ranked[i]));
  }
  return out;
}

json Summarize(const json& header, std::span<const SampleRecord> records,
               const std::map<long, std::string>& worst_toml, bool interrupted) {
  std::vector<SampleRecord> valid;
  std::map<std::string, long> outcomes;
  long climbed = 0, clear = 0;
  const ClimbCounting counting = DefaultClimbCounting();
  for (const SampleRecord& r : records) {
    ++outcomes[r.outcome];
    climbed += r.climbed ? 1 : 0;
    clear += counting.Counts(r.climbed, r.margins) ? 1 : 0;
    if (r.valid) valid.push_back(r);
  }
  const long n = static_cast<long>(records.size());
  const auto [lo, hi] = WilsonInterval(climbed, n);
  const auto [clear_lo, clear_hi] = WilsonInterval(clear, n);
  json margins = json::object();
  for (const MarginField& f : kMarginFields) {
    std::vector<double> v;
    for (const SampleRecord& r : valid) v.push_back(r.margins.*f.member);
    margins[f.name] = Quantiles(std::move(v));
  }
  const json sensitivity = Sensitivity(header, valid);
  const json& params = header["parameters"];
  json worst = json::array();
  for (long index : WorstIndices(records, header["worst_count"].get<long>())) {
    const auto it = std::find_if(records.begin(), records.end(),
                                 [&](const SampleRecord& r) { return r.index == index; });
    json values = json::object();
    for (std::size_t p = 0; p < params.size(); ++p) values[params[p]["name"].get<std::string>()] = it->values[p];
    const auto toml = worst_toml.find(index);
    worst.push_back({{"sample", index}, {"outcome", it->outcome}, {"climbed", it->climbed},
                     {"climb_margin", NumberToJson(it->margins.climb_margin_m)}, {"values", values},
                     {"scenario_toml", toml == worst_toml.end() ? json(nullptr) : json(toml->second)}});
  }
  json invalid = json::array();
  for (const SampleRecord& r : records) {
    if (!r.valid && invalid.size() < 5) invalid.push_back({{"sample", r.index}, {"message", r.message}});
  }
  return {{"kind", "robustness"},
          {"title", fmt::format("robustness of {}", header["scenario"].get<std::string>())},
          {"scenario", header["scenario"]},
          {"seed", header["seed"]},
          {"samples", n},
          {"interrupted", interrupted},
          {"parameters", params},
          {"nominal", header["nominal"]},
          {"climbed", climbed},
          {"probability", n > 0 ? static_cast<double>(climbed) / n : 0.0},
          {"wilson95", {lo, hi}},
          // What the design questions count by default (robust/climb_counting.hpp).
          {"clear_climbs",
           {{"counting", ClimbCountingToJson(counting)},
            {"climbed", clear},
            {"probability", n > 0 ? static_cast<double>(clear) / n : 0.0},
            {"wilson95", {clear_lo, clear_hi}}}},
          {"outcomes", outcomes},
          {"invalid_samples", outcomes.contains(kInvalidSample) ? outcomes[kInvalidSample] : 0},
          {"invalid_examples", invalid},
          {"margins", margins},
          {"sensitivity", sensitivity},
          {"map", OutcomeMap(header, records, sensitivity)},
          {"worst", worst},
          {"stepsynth_version", kVersion}};
}

std::string SummaryText(const json& s, UnitSystem units) {
  std::string out = fmt::format("{}: {} samples (seed {}){}\n", s["title"].get<std::string>(),
                                s["samples"].get<long>(), s["seed"].get<std::uint64_t>(),
                                s["interrupted"].get<bool>() ? ", INTERRUPTED" : "");
  out += fmt::format("nominal: {}\n", s["nominal"]["outcome"].get<std::string>());
  out += fmt::format("P(climbed) = {:.4f}  ({} of {}; 95 % Wilson interval {:.4f} .. {:.4f})\n",
                     s["probability"].get<double>(), s["climbed"].get<long>(), s["samples"].get<long>(),
                     s["wilson95"][0].get<double>(), s["wilson95"][1].get<double>());
  if (s.contains("clear_climbs")) {
    const json& c = s["clear_climbs"];
    out += fmt::format("P(climbed, {}) = {:.4f}  ({} of {}; 95 % {:.4f} .. {:.4f}; what optimise counts)\n",
                       ClimbCountingFromJson(c["counting"]).Describe(units), c["probability"].get<double>(), c["climbed"].get<long>(),
                       s["samples"].get<long>(), c["wilson95"][0].get<double>(), c["wilson95"][1].get<double>());
  }
  out += "outcomes:";
  for (const auto& [k, v] : s["outcomes"].items()) out += fmt::format(" {} {}", k, v.get<long>());
  out += fmt::format("\nclimb_margin ({}): ", LengthUnit(units));
  const json& q = s["margins"]["climb_margin"];
  const int digits = units == UnitSystem::kImperial ? 3 : 2;
  for (const char* k : {"min", "q05", "q25", "q50", "q75", "q95", "max"}) {
    out += q[k].is_number() ? fmt::format(" {} {:.{}f}", k, LengthIn(q[k].get<double>(), units), digits) : fmt::format(" {} -", k);
  }
  out += "\nsensitivity (Spearman rho with climb_margin, with climbed):\n";
  for (const json& e : s["sensitivity"]) {
    out += fmt::format("  {:<24} {:+.3f} {:+.3f}\n", e["parameter"].get<std::string>(),
                       e["spearman_climb_margin"].get<double>(), e["spearman_climbed"].get<double>());
  }
  out += "worst samples:\n";
  for (const json& w : s["worst"]) {
    out += fmt::format("  #{:<6} {:<16} climb_margin {}\n", w["sample"].get<long>(),
                       w["outcome"].get<std::string>(),
                       w["climb_margin"].is_number() ? ShowLength(w["climb_margin"].get<double>(), units, true)
                                                     : w["climb_margin"].dump());
  }
  return out;
}

}  // namespace stepsynth::robust
