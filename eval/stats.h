// The statistics of the report and of compare. Free functions over plain numbers; no state.
//
// - mean, sample standard deviation (n - 1) and the 95 % confidence interval of a mean over repeats
//   (Student's t for n - 1 = 1..30 from a table written here, the normal quantile 1.96 beyond);
// - fractional ranks (1 = best, ties share the mean of the ranks they span) and competition places
//   (1 + the number of strictly better values: the "bold" and "underlined" of a table);
// - significance for `compare`: Fisher's exact test per task on success counts (two-sided; exact, so
//   valid for 25 episodes) and, for the average over tasks, the Cochran-Mantel-Haenszel test stratified
//   by task (each task's base and new episodes form one 2 x 2 table; it tests the pooled difference
//   while pairing base and new within each task, with continuity correction).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tudp::eval {

double mean(std::span<const double> v);        // 0 for an empty span
double sample_std(std::span<const double> v);  // with n - 1; 0 for fewer than two values

// The two-sided 95 % quantile of Student's t with `df` >= 1 degrees of freedom (12.706 at 1, 2.042 at
// 30, 1.960 beyond 30).
double t_quantile_975(int df);

struct Interval {
  double low = 0, high = 0;
};
// The 95 % confidence interval of the mean of `v` (mean -+ t * s / sqrt(n)); none for fewer than two
// values.
std::optional<Interval> ci95_of_mean(std::span<const double> v);

// Wilson's 95 % score interval of a success probability from `successes` of `n` trials (in [0, 1]);
// [0, 1] for no trials. What a row with one repeat has for an interval: its episodes are the trials.
Interval wilson_ci95(int successes, int n);

// Ranks of `values` where higher is better: the best gets 1; tied values share the mean of the ranks
// they span ({9, 9, 5} -> {1.5, 1.5, 3}).
std::vector<double> fractional_ranks(std::span<const double> values);
// Places where higher is better: 1 + the number of strictly higher values ({9, 9, 5} -> {1, 1, 3}).
std::vector<int> competition_places(std::span<const double> values);

// The two-sided p-value of Fisher's exact test of equal success probabilities from `a_success` of
// `a_n` and `b_success` of `b_n` trials (the sum over tables with the same margins no more probable
// than the observed one). 1 when a side has no trials.
double fisher_exact_p(int a_success, int a_n, int b_success, int b_n);

// One stratum (a task) of the Cochran-Mantel-Haenszel test: successes and trials of each side.
struct Stratum {
  int a_success = 0, a_n = 0;
  int b_success = 0, b_n = 0;
};
// The p-value of the Cochran-Mantel-Haenszel test (chi-square with 1 degree of freedom, continuity
// corrected) that the success probabilities of a and b are equal in every stratum. 1 when no stratum
// carries information (every trial succeeded or every trial failed).
double cmh_p(std::span<const Stratum> strata);

// v with `digits` decimals ("%.*f"): the one number format of the tables, plots and messages
std::string fixed(double v, int digits);
// a p-value as the reports print it: 4 decimals, or as "1.2e-05" below 1e-4
std::string p_value_text(double p);

}  // namespace tudp::eval
