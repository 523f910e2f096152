// The start-gap column of `stepsynth compare` (issue 12, "Compared"): every
// design simulated at each start gap of a grid ([common] gap_sweep = [from,
// to, step], README: Designs files) and the ranges of gaps over which it
// climbs. A clock-timed profile climbs in a narrow window around the gap it
// was tuned for; a profile started by a range sensor over the whole range the
// sensor covers. The gaps are absolute: every design sees the same grid.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/result.hpp"
#include "io/toml_reader.hpp"

namespace stepsynth::problems {

struct ComparedDesign;

/// [common] gap_sweep of a designs file: the gaps from, from + step, ... up to to (m).
struct GapSweepSpec {
  double from_m = 0.0;
  double to_m = 0.0;
  double step_m = 0.0;  ///< 0: no gap sweep (the default)
  bool enabled() const { return step_m > 0.0; }
  /// from + i step for i = 0, 1, ... while <= to (to within 1e-9 step, so
  /// that a `to` on the grid is included despite rounding).
  std::vector<double> Gaps() const;
};
/// The largest grid accepted (gaps per design).
inline constexpr long kMaxGapSweepPoints = 100000;

/// Reads common.gap_sweep = [from, to, step] (lengths; numbers are m, strings
/// carry units, e.g. ["0.3 m", "1.2 m", "5 mm"]); absent: disabled. Errors
/// name common.gap_sweep and the allowed range (0 <= from <= to, step > 0, at
/// most kMaxGapSweepPoints gaps).
GapSweepSpec ReadGapSweep(const Section& common);

/// A closed interval of start gaps on the grid, m.
struct GapRange {
  double from_m = 0.0;
  double to_m = 0.0;
  double Width() const { return to_m - from_m; }
};

/// One design's sweep over the grid.
struct GapSweep {
  std::vector<double> gaps_m;     ///< the grid
  std::vector<Outcome> outcomes;  ///< the outcome at each gap
  std::vector<GapRange> climbs;   ///< maximal runs of consecutive grid gaps that climb, in order
  long climbed = 0;               ///< grid gaps that climb
  /// The widest run (the first of equal ones); nullopt if no gap climbs.
  std::optional<GapRange> Widest() const;
};

/// `design` simulated at every gap of the grid (trajectory samples off),
/// `threads` worker threads (0: all cores). Throws std::invalid_argument
/// naming common.gap_sweep and the gap if the design is invalid at one.
GapSweep SweepStartGap(const Scenario& design, const GapSweepSpec& spec, int threads = 0);

/// Fills each design's `gap_sweep` (nothing when the spec is disabled).
void AddGapSweeps(std::span<ComparedDesign> designs, const GapSweepSpec& spec);

/// "0.380-0.790 m, 0.830-0.835 m" (a single gap: "0.435 m"; "none" if none climbs).
std::string GapRangesText(const GapSweep& sweep);

/// The text table of `stepsynth compare`: per design its own gap, the ranges
/// that climb, the widest one's width, the count, and the outcomes elsewhere
/// ("" if no design has a sweep).
std::string GapSweepTable(const std::vector<ComparedDesign>& designs);

/// {"climbs": [[from, to], ...], "widest": [from, to] or null, "climbed", "gaps",
///  "outcomes": [outcome name per gap]} (m).
nlohmann::json GapSweepToJson(const GapSweep& sweep);

}  // namespace stepsynth::problems
