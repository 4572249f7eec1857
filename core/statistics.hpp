// Statistics for paired experiments: summaries with 95 % confidence intervals, the paired
// t-test and the Wilcoxon signed-rank test. Pure math, no simulator.
#pragma once

#include <cstddef>
#include <span>

namespace aspomdp {

struct Summary {
  size_t n = 0;
  double mean = 0;
  double std = 0;       // sample standard deviation (n - 1); 0 when n < 2
  double ci_low = 0;    // 95 % CI of the mean: mean -/+ t_{0.975, n-1} * std / sqrt(n)
  double ci_high = 0;   // (both equal to the mean when n < 2)
};

Summary summarize(std::span<const double> values);

struct PairedTest {
  size_t n = 0;            // pairs
  double mean_diff = 0;    // mean of a - b
  double ci_low = 0;       // 95 % CI of the mean difference (t-based)
  double ci_high = 0;
  double t = 0;            // paired t statistic; 0 when all differences are equal
  double p_t = 1;          // two-sided p of the paired t-test
  double wilcoxon_w = 0;   // min(W+, W-), zero differences dropped (scipy's "wilcox")
  double p_wilcoxon = 1;   // two-sided p of the Wilcoxon signed-rank test
};

// a[i] and b[i] are one pair (the same trial under two strategies). Throws
// std::invalid_argument when the sizes differ.
PairedTest paired_test(std::span<const double> a, std::span<const double> b);

// Two-sided p-value of the Wilcoxon signed-rank test for the differences d (zeros dropped):
// exact distribution when at most 50 non-zero differences remain and there are no ties,
// otherwise the normal approximation with the tie correction (no continuity correction) --
// the choices of scipy.stats.wilcoxon's defaults.
double wilcoxon_signed_rank_p(std::span<const double> differences, double* statistic = nullptr);

}  // namespace aspomdp
