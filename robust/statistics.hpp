// Small, deterministic statistics for the robustness analysis: the Wilson
// score interval of a binomial proportion, sample quantiles, ranks and rank
// correlation, and the Harrell-Davis quantile (a smooth function of the data).
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace stepsynth::robust {

/// z of a two-sided 95 % normal interval.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval (no continuity correction) of `successes` out of
/// `trials`: {lower, upper}, both in [0, 1]. trials = 0 gives {0, 1}.
std::pair<double, double> WilsonInterval(long successes, long trials, double z = kZ95);

/// Quantile p in [0, 1] of an ascending `sorted` sample by linear
/// interpolation between order statistics (Hyndman-Fan type 7, R's default).
/// NaN for an empty sample.
double SortedQuantile(std::span<const double> sorted, double p);

/// Ranks 1..n of `values`, ties given their average rank.
std::vector<double> AverageRanks(std::span<const double> values);

/// Spearman's rank correlation of x and y (same length): Pearson's
/// correlation of their average ranks. 0 when either is constant or n < 2.
double SpearmanCorrelation(std::span<const double> x, std::span<const double> y);

/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double RegularizedIncompleteBeta(double a, double b, double x);

/// Harrell-Davis estimate of quantile p in (0, 1) of an ascending `sorted`
/// sample: a Beta-weighted mean of all order statistics, hence continuous
/// (and piecewise smooth) in every sample value, unlike an order statistic.
double HarrellDavisQuantile(std::span<const double> sorted, double p);

}  // namespace stepsynth::robust
