#include "eval/stats.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "sim/error.h"

namespace tudp::eval {
namespace {

// the 0.975 quantile of Student's t for 1..30 degrees of freedom (checked in the test against a
// numerical integration of the density)
constexpr std::array<double, 30> kT975 = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060,
                                          2.2622,  2.2281, 2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199,
                                          2.1098,  2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687, 2.0639,
                                          2.0595,  2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
constexpr double kZ975 = 1.959964;

// log of the hypergeometric probability of x successes on side a, given the margins
double log_hypergeometric(int x, int a_n, int b_n, int successes) {
  auto log_choose = [](int n, int k) {
    return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  };
  return log_choose(a_n, x) + log_choose(b_n, successes - x) - log_choose(a_n + b_n, successes);
}

}  // namespace

double mean(std::span<const double> v) {
  if (v.empty()) return 0;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sample_std(std::span<const double> v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

double t_quantile_975(int df) {
  TUDP_DEMAND(df >= 1, "t quantile needs at least one degree of freedom");
  return df <= static_cast<int>(kT975.size()) ? kT975[static_cast<std::size_t>(df - 1)] : kZ975;
}

std::optional<Interval> ci95_of_mean(std::span<const double> v) {
  if (v.size() < 2) return std::nullopt;
  const double m = mean(v);
  const double half = t_quantile_975(static_cast<int>(v.size()) - 1) * sample_std(v) /
                      std::sqrt(static_cast<double>(v.size()));
  return Interval{m - half, m + half};
}

Interval wilson_ci95(int successes, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(successes) / n, nn = static_cast<double>(n);
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<double> fractional_ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  std::vector<double> ranks(values.size());
  // each run of equal values shares the mean of ranks i+1 .. j
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && values[order[j]] == values[order[i]]) ++j;
    const double shared = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = shared;
    i = j;
  }
  return ranks;
}

std::vector<int> competition_places(std::span<const double> values) {
  std::vector<int> places(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    places[i] = 1 + static_cast<int>(
                        std::count_if(values.begin(), values.end(), [&](double v) { return v > values[i]; }));
  return places;
}

double fisher_exact_p(int a_success, int a_n, int b_success, int b_n) {
  TUDP_DEMAND(a_success >= 0 && a_success <= a_n && b_success >= 0 && b_success <= b_n,
              "successes must lie within the trials");
  if (a_n == 0 || b_n == 0) return 1.0;
  const int successes = a_success + b_success;
  const int lo = std::max(0, successes - b_n), hi = std::min(a_n, successes);
  const double observed = log_hypergeometric(a_success, a_n, b_n, successes);
  // tables no more probable than the observed one, with R's relative tolerance for ties
  double p = 0;
  for (int x = lo; x <= hi; ++x) {
    const double lp = log_hypergeometric(x, a_n, b_n, successes);
    if (lp <= observed + 1e-7) p += std::exp(lp);
  }
  return std::min(1.0, p);
}

double cmh_p(std::span<const Stratum> strata) {
  double deviation = 0, variance = 0;
  for (const Stratum& s : strata) {
    const double n = s.a_n + s.b_n;
    if (n < 2) continue;
    const double successes = s.a_success + s.b_success;
    deviation += s.a_success - s.a_n * successes / n;
    variance += s.a_n * s.b_n * successes * (n - successes) / (n * n * (n - 1));
  }
  if (variance <= 0) return 1.0;
  const double corrected = std::max(0.0, std::abs(deviation) - 0.5);
  const double chi2 = corrected * corrected / variance;
  // the upper tail of chi-square with one degree of freedom
  return std::erfc(std::sqrt(chi2 / 2.0));
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string p_value_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 1e-4 ? "%.1e" : "%.4f", p);
  return buf;
}

}  // namespace tudp::eval
